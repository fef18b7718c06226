//! Cables: tension-only axial spring-dampers from a fixed anchor to a point of the car.
//!
//! A taut cable of unstretched length `L_u` and stiffness `k = EA_eff / L_u` carries
//!
//! ```text
//! T = max(0, k (L − L_u) + c L̇)   when L > L_u,     T = 0 (slack) otherwise,
//! ```
//!
//! pulling the car towards the anchor. Its elastic energy is `½ k (L − L_u)²` when taut.

use crate::body::Snapshot;
use nalgebra::Vector3;

/// What a cable is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CableKind {
    /// A load-carrying suspension cable from a tower top.
    Suspension,
    /// A pretension stabilizing cable, usually pulling down and out.
    Stabilizing,
}

/// One cable of the built model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cable {
    /// What the cable is for.
    pub kind: CableKind,
    /// Fixed anchor, global, m.
    pub anchor: Vector3<f64>,
    /// Attachment point on the car, car body frame, m.
    pub attachment: Vector3<f64>,
    /// Unstretched length `L_u`, m.
    pub unstretched: f64,
    /// Axial stiffness `EA_eff / L_u`, N/m.
    pub stiffness: f64,
    /// Axial viscous damping `c`, N·s/m.
    pub damping: f64,
}

/// A cable's state at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableState {
    /// Chord length `L`, m.
    pub length: f64,
    /// `L̇`, m/s.
    pub rate: f64,
    /// Unit vector from the attachment towards the anchor.
    pub pull: Vector3<f64>,
    /// Elastic part of the tension (zero when slack), N.
    pub elastic: f64,
    /// Tension `T >= 0`, N.
    pub tension: f64,
}

impl Cable {
    /// Length, rate and tension for the car snapshot.
    #[inline]
    pub fn state(&self, car: &Snapshot) -> CableState {
        let p = car.point(&self.attachment);
        let d = self.anchor - p;
        let length = d.norm();
        let pull = d / length;
        let rate = -pull.dot(&car.point_velocity(&self.attachment));
        let stretch = length - self.unstretched;
        let (elastic, tension) = if stretch > 0.0 {
            let e = self.stiffness * stretch;
            (e, (e + self.damping * rate).max(0.0))
        } else {
            (0.0, 0.0)
        };
        CableState {
            length,
            rate,
            pull,
            elastic,
            tension,
        }
    }

    /// Elastic energy `½ k (L − L_u)²` (zero when slack), J.
    #[inline]
    pub fn energy(&self, car: &Snapshot) -> f64 {
        let stretch = (self.anchor - car.point(&self.attachment)).norm() - self.unstretched;
        if stretch > 0.0 {
            0.5 * self.stiffness * stretch * stretch
        } else {
            0.0
        }
    }
}

/// Ernst's equivalent axial stiffness of a sagging cable, `EA_eff = EA / (1 + (w g l)² EA /
/// (12 T³))`, with `w` the mass per length, `l` the horizontal span and `T` the tension.
///
/// ```
/// use stewart_suspension::cable::ernst_stiffness;
/// // No weight: the elastic stiffness itself.
/// assert_eq!(ernst_stiffness(4e8, 0.0, 9.81, 300.0, 1e5), 4e8);
/// // A heavy, long, lightly loaded cable is far softer than its steel.
/// assert!(ernst_stiffness(4e8, 20.0, 9.81, 300.0, 1e5) < 1e7);
/// ```
pub fn ernst_stiffness(ea: f64, mass_per_length: f64, g: f64, span: f64, tension: f64) -> f64 {
    let wl = mass_per_length * g * span;
    ea / (1.0 + wl * wl * ea / (12.0 * tension * tension * tension))
}
