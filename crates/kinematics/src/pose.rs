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
pub fn to_xyz_rpy_deg(p: &Isometry3<f64>) -> [f64; 6] {
    let (r, pi, y) = p.rotation.euler_angles();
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
