//! Pose conversions: the contract's `x,y,z,roll,pitch,yaw` text form and Euler parameters.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// A pose from `[x, y, z, roll, pitch, yaw]`: metres and degrees, `R = Rz(yaw) Ry(pitch) Rx(roll)`.
///
/// ```
/// use stewart_kinematics::pose::{from_xyz_rpy_deg, to_xyz_rpy_deg};
/// let v = [0.1, -0.2, 0.6, 5.0, -10.0, 30.0];
/// let back = to_xyz_rpy_deg(&from_xyz_rpy_deg(v));
/// for k in 0..6 { assert!((back[k] - v[k]).abs() < 1e-12); }
/// ```
pub fn from_xyz_rpy_deg(v: [f64; 6]) -> Isometry3<f64> {
    let rot =
        UnitQuaternion::from_euler_angles(v[3].to_radians(), v[4].to_radians(), v[5].to_radians());
    Isometry3::from_parts(Translation3::new(v[0], v[1], v[2]), rot)
}

/// The `[x, y, z, roll, pitch, yaw]` form of a pose (degrees; pitch in [−90°, 90°]).
///
/// From the rotation matrix `R = Rz(yaw) Ry(pitch) Rx(roll)`: `pitch = −asin(r₃₁)`,
/// `roll = atan2(r₃₂, r₃₃)`, `yaw = atan2(r₂₁, r₁₁)`; at gimbal lock (`|r₃₁| = 1`) yaw is
/// 0 and roll carries the whole turn about the vertical, as in nalgebra's
/// `euler_angles`. nalgebra divides both arguments of each `atan2` by `cos(pitch)`, which
/// leaves the angle unchanged but costs a cosine and four divisions and rounds the
/// arguments once more; here they are taken as they are (a quarter faster, and never
/// less accurate: against a 200-bit reference the same largest errors and slightly
/// smaller mean ones; docs/performance.md).
///
/// ```
/// use stewart_kinematics::pose::{from_xyz_rpy_deg, to_xyz_rpy_deg};
/// let p = from_xyz_rpy_deg([0.0, 0.0, 0.6, 0.0, 90.0, 30.0]); // gimbal lock
/// let v = to_xyz_rpy_deg(&p);
/// assert!((v[4] - 90.0).abs() < 1e-6 && v[5] == 0.0 && (v[3] + 30.0).abs() < 1e-6);
/// ```
pub fn to_xyz_rpy_deg(p: &Isometry3<f64>) -> [f64; 6] {
    let (r, pi, y) = euler_angles(&p.rotation);
    let t = p.translation.vector;
    [
        t.x,
        t.y,
        t.z,
        r.to_degrees(),
        pi.to_degrees(),
        y.to_degrees(),
    ]
}

/// `(roll, pitch, yaw)` in radians of `R = Rz(yaw) Ry(pitch) Rx(roll)` (see
/// [`to_xyz_rpy_deg`]).
fn euler_angles(q: &UnitQuaternion<f64>) -> (f64, f64, f64) {
    let m = q.to_rotation_matrix().into_inner();
    let s = m[(2, 0)];
    if s.abs() < 1.0 {
        (
            m[(2, 1)].atan2(m[(2, 2)]),
            -s.asin(),
            m[(1, 0)].atan2(m[(0, 0)]),
        )
    } else if s <= -1.0 {
        (m[(0, 1)].atan2(m[(0, 2)]), std::f64::consts::FRAC_PI_2, 0.0)
    } else {
        (
            -m[(0, 1)].atan2(-m[(0, 2)]),
            -std::f64::consts::FRAC_PI_2,
            0.0,
        )
    }
}

/// Euler parameters `[e0, e1, e2, e3]` of a rotation, `e0 ≥ 0` (the contract's
/// quaternion `[w, x, y, z]`).
pub fn euler_parameters(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = q.quaternion().coords; // [x, y, z, w]
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    [s * c.w, s * c.x, s * c.y, s * c.z]
}

/// The rotation of Euler parameters `[e0, e1, e2, e3]` (normalized here).
pub fn from_euler_parameters(e: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(e[0], e[1], e[2], e[3]))
}

/// The rotation matrix of unit Euler parameters by the seed's relation (step 3 of the
/// algorithm): `A = (2e0² − 1) I + 2 (e eᵀ + e0 ẽ)`, with `e = [e1, e2, e3]` and `ẽ` its
/// skew-symmetric (cross-product) matrix.
///
/// ```
/// use stewart_kinematics::pose::{euler_parameters, rotation_from_euler_parameters};
/// use nalgebra::{UnitQuaternion, Vector3};
/// let q = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.7);
/// let a = rotation_from_euler_parameters(euler_parameters(&q));
/// assert!((a - q.to_rotation_matrix().into_inner()).norm() < 1e-15);
/// ```
pub fn rotation_from_euler_parameters(p: [f64; 4]) -> Matrix3<f64> {
    let e0 = p[0];
    let e = Vector3::new(p[1], p[2], p[3]);
    Matrix3::identity() * (2.0 * e0 * e0 - 1.0) + (e * e.transpose() + e.cross_matrix() * e0) * 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Angles against a 200-bit reference: the exact roll, pitch and yaw (degrees,
    /// rounded to f64) of the rotation of each unit quaternion below, normalized exactly
    /// (computed with mpmath from the quaternions' f64 values).
    #[test]
    fn angles_agree_with_a_high_precision_reference() {
        let cases: [([f64; 4], [f64; 3]); 5] = [
            (
                [
                    2.960661976661588e-1,
                    1.4056231989861878e-1,
                    1.099797819265829e-1,
                    9.383450795904471e-1,
                ],
                [17.188733853924695, -11.459155902616462, 143.2394487827058],
            ),
            (
                [
                    9.999982492510212e-1,
                    5.014991656671086e-4,
                    9.99248584021404e-4,
                    -1.5004984993339085e-3,
                ],
                [
                    0.057295779513082325,
                    0.11459155902616466,
                    -0.17188733853924695,
                ],
            ),
            (
                [
                    -8.277786721844765e-2,
                    5.601625618428264e-1,
                    -1.6498024446108897e-1,
                    -8.075563435117119e-1,
                ],
                [28.647889756541158, 68.75493541569878, -171.88733853924697],
            ),
            (
                [
                    1.0465254986875511e-1,
                    -9.332689915890738e-1,
                    -3.374631083188193e-1,
                    6.461798254419314e-2,
                ],
                [-166.15776058793872, 2.864788975654116, 40.10704565915763],
            ),
            (
                [
                    7.237225211743255e-1,
                    1.0435178928673829e-1,
                    -6.737349619271052e-1,
                    1.0685325214899265e-1,
                ],
                [5.729577951308232, -85.94366926962347, 11.459155902616464],
            ),
        ];
        for (e, exact) in cases {
            let p =
                Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0), from_euler_parameters(e));
            let v = to_xyz_rpy_deg(&p);
            for k in 0..3 {
                // The rounding of the rotation matrix (a few 1e-17 in each entry) bounds
                // what any formula can give; near pitch ±90° (the last case) asin's
                // slope amplifies it.
                let bound = if k == 1 && exact[1].abs() > 80.0 {
                    1e-12
                } else {
                    2e-14
                };
                assert!(
                    (v[3 + k] - exact[k]).abs() <= bound,
                    "{e:?} angle {k}: {} vs {}",
                    v[3 + k],
                    exact[k]
                );
            }
        }
    }

    proptest! {
        /// Any rotation: the angles are nalgebra's (which divides the `atan2` arguments
        /// by `cos(pitch)`, the same angle) to rounding, and they rebuild the rotation.
        #[test]
        fn angles_are_nalgebras_and_rebuild_the_rotation(
            w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        ) {
            let n = (w * w + x * x + y * y + z * z).sqrt();
            prop_assume!(n > 1e-3);
            let q = from_euler_parameters([w, x, y, z]);
            let p = Isometry3::from_parts(Translation3::new(0.1, 0.2, 0.3), q);
            let v = to_xyz_rpy_deg(&p);
            let (r, pi, ya) = q.euler_angles();
            prop_assert!(v[4] == pi.to_degrees());
            if pi.abs() < 1.5 {
                // Away from gimbal lock, where yaw and roll are well defined.
                let wrap = |a: f64| (a + 180.0).rem_euclid(360.0) - 180.0;
                prop_assert!(wrap(v[3] - r.to_degrees()).abs() < 1e-11);
                prop_assert!(wrap(v[5] - ya.to_degrees()).abs() < 1e-11);
            }
            let back = from_xyz_rpy_deg(v);
            prop_assert!(back.rotation.angle_to(&q) < 1e-7);
            prop_assert!((back.translation.vector - p.translation.vector).norm() == 0.0);
        }
    }

    /// At gimbal lock (`|r₃₁| ≥ 1` after rounding) the two branches give pitch ±90°,
    /// yaw 0 and the turn about the vertical in roll, bit for bit as nalgebra does.
    #[test]
    fn gimbal_lock_puts_the_whole_turn_in_roll() {
        let h = 0.5f64.sqrt();
        let mut hit = [false; 2];
        for (j, pitch) in [(h, 90.0), (-h, -90.0)] {
            for turn in [0.0, 0.3, -2.0] {
                // A turn about z after ±90° about y: r₃₁ = ∓2·h² = ∓(1 + 2⁻⁵²).
                let q = UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), turn)
                    * UnitQuaternion::new_unchecked(Quaternion::new(h, 0.0, j, 0.0));
                let s = q.to_rotation_matrix().into_inner()[(2, 0)];
                assert!(s.abs() >= 1.0, "{s}");
                hit[usize::from(s > 0.0)] = true;
                let (r, pi, y) = euler_angles(&q);
                assert_eq!((r, pi, y), q.euler_angles());
                assert_eq!((pi.to_degrees(), y), (pitch, 0.0));
                // The rotation is rebuilt from the angles.
                let back = UnitQuaternion::from_euler_angles(r, pi, y);
                assert!(back.angle_to(&q) < 1e-7, "{turn}: {}", back.angle_to(&q));
            }
        }
        assert_eq!(hit, [true, true]);
    }
}
