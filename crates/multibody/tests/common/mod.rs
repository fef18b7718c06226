//! Shared test fixtures: a reference robot and inverse kinematics
//! written out by hand from seed eqs. (2)–(3).

#![allow(dead_code)]

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use stewart_multibody::cpr::{hexagonal_layout, CprModel};

/// Ring radii 0.30 m / 0.25 m, joint pairs ±0.2 rad about their centres.
pub fn layout() -> ([Vector3<f64>; 6], [Vector3<f64>; 6]) {
    hexagonal_layout(0.30, 0.25, 0.2, 0.2)
}

pub fn model() -> CprModel {
    let (base, platform) = layout();
    CprModel::new(&base, &platform).unwrap()
}

pub const HOME_HEIGHT: f64 = 0.5;

pub fn pose(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// Seed eqs. (2)–(3): `r_ABi = r_1 + A_1 s_1^Bi − s_0^Ai`, `C_i = |r_ABi|`, with
/// `A_1` written from the Euler parameters by the seed's relation.
pub fn ik(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    pose: &Isometry3<f64>,
) -> [f64; 6] {
    let q = pose.rotation;
    let (e0, e) = (q.w, Vector3::new(q.i, q.j, q.k));
    let skew = nalgebra::Matrix3::new(0.0, -e.z, e.y, e.z, 0.0, -e.x, -e.y, e.x, 0.0);
    let a = nalgebra::Matrix3::identity() * (2.0 * e0 * e0 - 1.0)
        + (e * e.transpose() + skew * e0) * 2.0;
    std::array::from_fn(|i| (pose.translation.vector + a * platform[i] - base[i]).norm())
}

/// `pose` moved by `dx` metres along a unit direction and turned by `dtheta` radians
/// about a unit axis.
pub fn perturbed(
    pose: &Isometry3<f64>,
    dir: Vector3<f64>,
    axis: Vector3<f64>,
    dx: f64,
    dtheta: f64,
) -> Isometry3<f64> {
    let t = pose.translation.vector + dir.normalize() * dx;
    let r = UnitQuaternion::from_scaled_axis(axis.normalize() * dtheta) * pose.rotation;
    Isometry3::from_parts(t.into(), r)
}

/// Position and rotation-angle differences of two poses.
pub fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}
