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
