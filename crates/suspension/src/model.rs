//! The coupled model: cable car, six legs, receiver platform, cables, drag, gravity.

use crate::body::{Inertia, Snapshot};
use crate::cable::Cable;
use crate::leg::{Leg, LegBodies};
use crate::wind::Drag;
use nalgebra::{Isometry3, Vector3};
use stewart_kinematics::Geometry;

/// Hard stops at the ends of the actuator stroke: a stiff spring beyond each limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndStops {
    /// Shortest length, m.
    pub min: f64,
    /// Longest length, m.
    pub max: f64,
    /// Spring rate beyond the limits, N/m.
    pub stiffness: f64,
}

impl EndStops {
    /// Force of the stops at length `l` (positive extends the leg), N.
    ///
    /// ```
    /// use stewart_suspension::model::EndStops;
    /// let s = EndStops { min: 2.3, max: 4.1, stiffness: 1e7 };
    /// assert_eq!(s.force(3.0), 0.0);
    /// assert!((s.force(4.1001) + 1e3).abs() < 1e-6);
    /// assert!(s.force(2.2) > 0.0);
    /// ```
    #[inline]
    pub fn force(&self, l: f64) -> f64 {
        if l > self.max {
            -self.stiffness * (l - self.max)
        } else if l < self.min {
            self.stiffness * (self.min - l)
        } else {
            0.0
        }
    }
}

/// Everything that defines the mechanics of the suspended Stewart platform.
#[derive(Clone, Debug)]
pub struct Model {
    /// Gravity, m/s² (global).
    pub gravity: Vector3<f64>,
    /// Cable car inertia (body frame at its centre of mass).
    pub car: Inertia,
    /// Receiver platform inertia (body frame at its centre of mass).
    pub platform: Inertia,
    /// The six legs, joints in the car and platform body frames.
    pub legs: [Leg; 6],
    /// Leg bodies, or `None` for massless legs.
    pub leg_bodies: Option<LegBodies>,
    /// Suspension and stabilizing cables.
    pub cables: Vec<Cable>,
    /// Drag of the car.
    pub car_drag: Drag,
    /// Drag of the receiver platform.
    pub platform_drag: Drag,
    /// The Stewart platform's joints, ring-1 and ring-2 frames.
    pub geometry: Geometry,
    /// Ring-1 frame in the car's body frame.
    pub mount: Isometry3<f64>,
    /// Ring-2 frame in the platform's body frame.
    pub ring2: Isometry3<f64>,
    /// Actuator end stops, if the geometry has limits.
    pub end_stops: Option<EndStops>,
    /// Friction in the actuators (none when both coefficients are zero).
    pub friction: Option<Friction>,
    /// Forces held constant over an evaluation at points of the car (the moving cables'
    /// end forces, [`crate::chain_coupling`]); their power is counted with the
    /// non-conservative work.
    pub point_loads: Vec<PointLoad>,
}

/// A global force applied at a point of the car.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLoad {
    /// The point, car body frame, m.
    pub attachment: Vector3<f64>,
    /// The force, global, N.
    pub force: Vector3<f64>,
}

/// Speed over which the Coulomb friction of the actuators is smoothed, m/s: the 5 ms
/// control step resolves the slope `F_c / v_s` of the smoothed friction for the
/// `fast-feed` legs (about 600 kg each moving with the platform).
pub const FRICTION_SMOOTHING: f64 = 0.01;

/// Actuator friction `F = −(F_c tanh(v / v_s) + c v)` on the leg's extension rate `v`,
/// acting between the cylinder and the rod (so its work is part of the actuators').
///
/// ```
/// use stewart_suspension::model::Friction;
/// let f = Friction { coulomb: 1500.0, viscous: 2000.0 };
/// assert_eq!(f.force(0.0), 0.0);
/// assert!((f.force(1.0) + 3500.0).abs() < 1e-6);
/// assert!((f.force(-1.0) - 3500.0).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coulomb friction, N.
    pub coulomb: f64,
    /// Viscous coefficient, N·s/m.
    pub viscous: f64,
}

impl Friction {
    /// The friction force at extension rate `v` (opposes it), N.
    #[inline]
    pub fn force(&self, v: f64) -> f64 {
        -(self.coulomb * (v / FRICTION_SMOOTHING).tanh() + self.viscous * v)
    }
}

impl Model {
    /// Global pose of ring 2 (the receivers' reference frame) for a platform pose.
    pub fn ring2_pose(&self, platform: &Isometry3<f64>) -> Isometry3<f64> {
        platform * self.ring2
    }

    /// Platform body pose that puts ring 2 at `ring2` (global).
    pub fn platform_pose_for_ring2(&self, ring2: &Isometry3<f64>) -> Isometry3<f64> {
        ring2 * self.ring2.inverse()
    }

    /// Platform body pose for the car at `car` and ring 2 at `rel` in the ring-1 frame.
    pub fn platform_pose_from_relative(
        &self,
        car: &Isometry3<f64>,
        rel: &Isometry3<f64>,
    ) -> Isometry3<f64> {
        car * self.mount * rel * self.ring2.inverse()
    }

    /// Pose of ring 2 in the ring-1 frame (the Stewart platform's own pose).
    pub fn relative_pose(&self, car: &Isometry3<f64>, platform: &Isometry3<f64>) -> Isometry3<f64> {
        (car * self.mount).inverse() * platform * self.ring2
    }

    /// Joint-to-joint actuator lengths `C_i = |B_i − A_i|` (seed eq. 3), m.
    pub fn leg_lengths(&self, car: &Snapshot, plat: &Snapshot) -> [f64; 6] {
        std::array::from_fn(|i| {
            (plat.point(&self.legs[i].platform) - car.point(&self.legs[i].base)).norm()
        })
    }

    /// Total mass of the system, kg.
    pub fn total_mass(&self) -> f64 {
        let legs = self
            .leg_bodies
            .map(|b| 6.0 * (b.cylinder.mass + b.rod.mass))
            .unwrap_or(0.0);
        self.car.mass + self.platform.mass + legs
    }

    /// Legs from a geometry: joints mapped into the body frames, universal-joint axes
    /// perpendicular to the legs at `home` and tangent to ring 1.
    pub fn legs_from_geometry(
        geometry: &Geometry,
        mount: &Isometry3<f64>,
        ring2: &Isometry3<f64>,
        home: &Isometry3<f64>,
    ) -> [Leg; 6] {
        let normal = mount.rotation * Vector3::z();
        std::array::from_fn(|i| {
            let a_ring = geometry.base()[i];
            let b_ring = geometry.platform()[i];
            let base = mount * nalgebra::Point3::from(a_ring);
            let tip = mount * (home * nalgebra::Point3::from(b_ring));
            let u0 = (tip - base).normalize();
            let mut h1 = normal.cross(&u0);
            if h1.norm() < 1e-6 {
                h1 = u0.cross(&Vector3::x());
            }
            Leg {
                base: base.coords,
                platform: (ring2 * nalgebra::Point3::from(b_ring)).coords,
                u_axis: h1.normalize(),
            }
        })
    }
}
