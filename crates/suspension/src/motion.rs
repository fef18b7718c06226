//! A prescribed sinusoidal motion of the car (a shaker test of the Stewart platform).

use crate::body::BodyState;
use nalgebra::{Isometry3, SVector, Vector3};
use std::f64::consts::PI;

/// `r(t) = r₀ + a sin(2πft)`, `R(t) = R₀ exp(θ̂ sin(2πft))` with `θ` a fixed rotation
/// vector about the car's body axes.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use stewart_suspension::motion::BaseMotion;
/// let m = BaseMotion { center: Isometry3::identity(), amplitude: Vector3::new(0.5, 0.0, 0.0),
///                      rotation: Vector3::zeros(), frequency: 0.2 };
/// let k = m.at(1.25); // a quarter period: at the crest, at rest
/// assert!((k.state.position.x - 0.5).abs() < 1e-12 && k.state.velocity.norm() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseMotion {
    /// The car's pose at `sin = 0`.
    pub center: Isometry3<f64>,
    /// Translation amplitude (global), m.
    pub amplitude: Vector3<f64>,
    /// Rotation amplitude (rotation vector, body axes), rad.
    pub rotation: Vector3<f64>,
    /// Frequency, Hz.
    pub frequency: f64,
}

/// The car's state and acceleration `[r̈; ω̇']` at one instant of a prescribed motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Position and velocity.
    pub state: BodyState,
    /// `[r̈; ω̇']`.
    pub acceleration: SVector<f64, 6>,
}

impl BaseMotion {
    /// The motion at time `t`.
    pub fn at(&self, t: f64) -> Kinematics {
        let w = 2.0 * PI * self.frequency;
        let (s, c) = (w * t).sin_cos();
        let pose = Isometry3::from_parts(
            (self.center.translation.vector + self.amplitude * s).into(),
            self.center.rotation * nalgebra::UnitQuaternion::from_scaled_axis(self.rotation * s),
        );
        let mut state = BodyState::at_rest(&pose);
        state.velocity = self.amplitude * (w * c);
        state.omega = self.rotation * (w * c);
        let mut acceleration = SVector::<f64, 6>::zeros();
        acceleration
            .fixed_rows_mut::<3>(0)
            .copy_from(&(self.amplitude * (-w * w * s)));
        acceleration
            .fixed_rows_mut::<3>(3)
            .copy_from(&(self.rotation * (-w * w * s)));
        Kinematics {
            state,
            acceleration,
        }
    }
}
