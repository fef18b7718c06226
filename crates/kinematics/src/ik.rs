//! Inverse kinematics, seed eqs. (2)–(3).

use crate::Geometry;
use nalgebra::{Isometry3, Vector3};

/// Leg vectors `r_ABi = t + R b_i − a_i` in the ring-1 frame (seed eq. 2).
///
/// ```
/// use stewart_kinematics::{builtin_cpr, leg_vectors};
/// let g = builtin_cpr();
/// let r = leg_vectors(&g, &g.home_pose());
/// assert!(r.iter().all(|v| v.z > 0.0));
/// ```
#[inline]
pub fn leg_vectors(g: &Geometry, pose: &Isometry3<f64>) -> [Vector3<f64>; 6] {
    let rot = pose.rotation.to_rotation_matrix();
    let t = pose.translation.vector;
    let (a, b) = (g.base(), g.platform());
    std::array::from_fn(|i| t + rot * b[i] - a[i])
}

/// Leg lengths `C_i = |r_ABi|` (seed eq. 3).
///
/// ```
/// use stewart_kinematics::{builtin_cpr, leg_lengths};
/// let g = builtin_cpr();
/// let l = leg_lengths(&g, &g.home_pose());
/// let lim = g.limits().unwrap();
/// let mean = l.iter().sum::<f64>() / 6.0;
/// assert!((mean - 0.5 * (lim.min + lim.max)).abs() < 1e-9);
/// ```
#[inline]
pub fn leg_lengths(g: &Geometry, pose: &Isometry3<f64>) -> [f64; 6] {
    let r = leg_vectors(g, pose);
    std::array::from_fn(|i| r[i].norm())
}

/// Whether every length lies within the geometry's actuator limits (true without limits).
pub fn within_limits(g: &Geometry, lengths: &[f64; 6]) -> bool {
    match g.limits() {
        Some(l) => lengths.iter().all(|&c| l.contains(c)),
        None => true,
    }
}

/// How far each leg leans from its ring's normal at a pose, rad: the angle the joint at
/// each end must make if it is mounted square to its ring.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles {
    /// At the universal joints `a_i`: the angle between leg `i` and ring 1's normal.
    pub universal: [f64; 6],
    /// At the spherical joints `b_i`: the angle between leg `i` and ring 2's normal.
    pub spherical: [f64; 6],
}

impl JointAngles {
    /// The largest universal-joint angle, rad.
    pub fn max_universal(&self) -> f64 {
        self.universal.iter().fold(0.0, |m: f64, &a| m.max(a))
    }

    /// The largest spherical-joint angle, rad.
    pub fn max_spherical(&self) -> f64 {
        self.spherical.iter().fold(0.0, |m: f64, &a| m.max(a))
    }
}

/// The joint angles of a pose ([`JointAngles`]), from the leg vectors of seed eq. (2).
///
/// Each angle is `atan2(|r_i × n|, r_i · n)` with `n` the ring's normal (ring 1's `z`,
/// ring 2's `R z`), accurate for small and large angles alike.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, joint_angles};
/// // At home the built-in robot's rings are parallel, 30° of arc apart on radius 0.5 m:
/// // every leg leans by atan(chord / height) at both ends.
/// let g = builtin_cpr();
/// let home = g.home_pose();
/// let chord = 2.0 * 0.5 * 15f64.to_radians().sin();
/// let expected = chord.atan2(home.translation.vector.z);
/// let a = joint_angles(&g, &home);
/// for i in 0..6 {
///     assert!((a.universal[i] - expected).abs() < 1e-12);
///     assert!((a.spherical[i] - expected).abs() < 1e-12);
/// }
/// ```
pub fn joint_angles(g: &Geometry, pose: &Isometry3<f64>) -> JointAngles {
    let r = leg_vectors(g, pose);
    let n1 = Vector3::z();
    let n2 = pose.rotation * Vector3::z();
    let angle = |r: &Vector3<f64>, n: &Vector3<f64>| r.cross(n).norm().atan2(r.dot(n));
    JointAngles {
        universal: std::array::from_fn(|i| angle(&r[i], &n1)),
        spherical: std::array::from_fn(|i| angle(&r[i], &n2)),
    }
}
