//! A run's scene in 3D, rebuilt from its recorded columns: the car, both rings' joints
//! (so the legs between them) and every cable's shape at one instant.
//!
//! The time series records the car's displacement from its design pose and ring 2's
//! error from its target ([`crate::sim::Record`]: a position difference and the rotation
//! vector of `a⁻¹ b`, in degrees); [`car_pose`] and [`ring2_pose`] invert them, and
//! [`scene`] places the joints and solves each cable's catenary for its shape
//! ([`crate::cable::Cable::shape`]). Coordinates are global, metres.

use crate::build::System;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The pose `b` with `b.t − a.t = dp` and `a.R⁻¹ b.R = exp(dr)` (`dr` in degrees).
fn displaced(a: &Isometry3<f64>, dp: [f64; 3], dr_deg: [f64; 3]) -> Isometry3<f64> {
    let dr = Vector3::from(dr_deg).map(f64::to_radians);
    Isometry3::from_parts(
        Translation3::from(a.translation.vector + Vector3::from(dp)),
        a.rotation * UnitQuaternion::from_scaled_axis(dr),
    )
}

/// The car's pose from a record's `base_offset` (m) and `base_rotation_deg`.
pub fn car_pose(sys: &System, offset: [f64; 3], rotation_deg: [f64; 3]) -> Isometry3<f64> {
    displaced(&sys.design.car, offset, rotation_deg)
}

/// Ring 2's global pose from a record's `platform_error` (m) and
/// `platform_rotation_error_deg`.
pub fn ring2_pose(sys: &System, error: [f64; 3], rotation_error_deg: [f64; 3]) -> Isometry3<f64> {
    displaced(&sys.target, error, rotation_error_deg)
}

/// What a viewer draws at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The six joints of ring 1 (on the car), global, m.
    pub ring1_joints: [Vector3<f64>; 6],
    /// The six joints of ring 2 (the receivers), global, m.
    pub ring2_joints: [Vector3<f64>; 6],
    /// Each cable's shape from the car to its anchor, `points` points (empty when its
    /// catenary has no solution at this pose).
    pub cables: Vec<Vec<Vector3<f64>>>,
}

/// The scene with the car at `car` and ring 2 at `ring2`, cables of `points` points.
pub fn scene(sys: &System, car: &Isometry3<f64>, ring2: &Isometry3<f64>, points: usize) -> Scene {
    let m = &sys.model;
    let ring1 = car * m.mount;
    let (a, b) = (m.geometry.base(), m.geometry.platform());
    Scene {
        ring1_joints: std::array::from_fn(|i| ring1 * nalgebra::Point3::from(a[i]))
            .map(|p| p.coords),
        ring2_joints: std::array::from_fn(|i| ring2 * nalgebra::Point3::from(b[i]))
            .map(|p| p.coords),
        cables: m
            .cables
            .iter()
            .map(|c| {
                let p = car * nalgebra::Point3::from(c.attachment);
                c.shape(&p.coords, points).unwrap_or_default()
            })
            .collect(),
    }
}
