//! A run's scene in 3D, rebuilt from its recorded columns: the car, both rings' joints
//! (so the legs between them) and every cable's shape at one instant.
//!
//! The time series records the car's displacement from its design pose and ring 2's
//! error from its target ([`crate::sim::Record`]: a position difference and the rotation
//! vector of `a⁻¹ b`, in degrees); [`car_pose`] and [`ring2_pose`] invert them, and
//! [`scene`] places the joints and solves each cable's catenary for its shape
//! ([`crate::cable::Cable::shape`]). Coordinates are global, metres.
//!
//! A tracked run ([`crate::tracking`]) records the car about its planned pose and ring 2
//! about its moving target, and its winches change the cables' lengths: [`Frames`]
//! rebuilds its scenes from the record's time as well (and a fixed pointing's alike).

use crate::build::System;
use crate::error::SuspensionError;
use crate::tracking::Track;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The pose `b` with `b.t − a.t = dp` and `a.R⁻¹ b.R = exp(dr)` (`dr` in degrees).
fn displaced(a: &Isometry3<f64>, dp: [f64; 3], dr_deg: [f64; 3]) -> Isometry3<f64> {
    let dr = Vector3::from(dr_deg).map(f64::to_radians);
    Isometry3::from_parts(
        Translation3::from(a.translation.vector + Vector3::from(dp)),
        a.rotation * UnitQuaternion::from_scaled_axis(dr),
    )
}

/// The car's pose from a record's `base_offset` (m) and `base_rotation_deg`, for a run
/// with a fixed pointing ([`Frames`] for any run).
pub fn car_pose(sys: &System, offset: [f64; 3], rotation_deg: [f64; 3]) -> Isometry3<f64> {
    displaced(&sys.design.car, offset, rotation_deg)
}

/// Ring 2's global pose from a record's `platform_error` (m) and
/// `platform_rotation_error_deg`, for a run with a fixed pointing ([`Frames`] for any
/// run).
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

/// The scene with the car at `car` and ring 2 at `ring2`, cables of `points` points
/// (the cables as cut for the design pose: a fixed pointing; [`Frames`] for any run).
pub fn scene(sys: &System, car: &Isometry3<f64>, ring2: &Isometry3<f64>, points: usize) -> Scene {
    scene_with(sys, &sys.model.cables, car, ring2, points)
}

fn scene_with(
    sys: &System,
    cables: &[crate::cable::Cable],
    car: &Isometry3<f64>,
    ring2: &Isometry3<f64>,
    points: usize,
) -> Scene {
    let m = &sys.model;
    let ring1 = car * m.mount;
    let (a, b) = (m.geometry.base(), m.geometry.platform());
    Scene {
        ring1_joints: std::array::from_fn(|i| ring1 * nalgebra::Point3::from(a[i]))
            .map(|p| p.coords),
        ring2_joints: std::array::from_fn(|i| ring2 * nalgebra::Point3::from(b[i]))
            .map(|p| p.coords),
        cables: cables
            .iter()
            .map(|c| {
                let p = car * nalgebra::Point3::from(c.attachment);
                c.shape(&p.coords, points).unwrap_or_default()
            })
            .collect(),
    }
}

/// The scenes of a run's records, fixed pointing or tracked: the poses about the planned
/// car pose and the moving target at the record's time, the cables at the lengths the
/// winches held over the control period that ended then.
#[derive(Clone, Debug)]
pub struct Frames<'a> {
    sys: &'a System,
    track: Option<Track>,
}

impl<'a> Frames<'a> {
    /// The frames of a run of `sys` lasting `duration` seconds (its track rebuilt, if the
    /// scenario tracks a source).
    pub fn new(sys: &'a System, duration: f64) -> Result<Self, SuspensionError> {
        let track = match &sys.scenario.tracking {
            Some(spec) => Some(Track::new(sys, spec, duration.max(0.0))?),
            None => None,
        };
        Ok(Frames { sys, track })
    }

    /// The car's pose at `time` from a record's `base_offset` (m) and `base_rotation_deg`.
    pub fn car_pose(&self, time: f64, offset: [f64; 3], rotation_deg: [f64; 3]) -> Isometry3<f64> {
        match &self.track {
            Some(t) => displaced(&t.path.car(time), offset, rotation_deg),
            None => car_pose(self.sys, offset, rotation_deg),
        }
    }

    /// Ring 2's pose at `time` from a record's `platform_error` (m) and
    /// `platform_rotation_error_deg`.
    pub fn ring2_pose(&self, time: f64, error: [f64; 3], rotation_deg: [f64; 3]) -> Isometry3<f64> {
        match &self.track {
            Some(t) => displaced(&t.path.target(time), error, rotation_deg),
            None => ring2_pose(self.sys, error, rotation_deg),
        }
    }

    /// The scene at `time` with the car at `car` and ring 2 at `ring2`.
    pub fn scene(
        &self,
        time: f64,
        car: &Isometry3<f64>,
        ring2: &Isometry3<f64>,
        points: usize,
    ) -> Scene {
        let Some(track) = &self.track else {
            return scene(self.sys, car, ring2, points);
        };
        let h = 1.0 / self.sys.scenario.control.rate_hz;
        let cables = track.cables_at(&self.sys.model.cables, time, h);
        scene_with(self.sys, &cables, car, ring2, points)
    }
}
