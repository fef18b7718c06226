//! The integrated state of the coupled system and its time derivative.

use crate::body::BodyState;
use nalgebra::{Vector3, Vector4};
use stewart_multibody::euler;

/// Car, receiver platform, and the work done on the system by non-conservative forces
/// (integrated alongside so that the energy balance can be checked).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// The cable car (the Stewart platform's base).
    pub car: BodyState,
    /// The receiver platform (the Stewart platform's moving ring).
    pub platform: BodyState,
    /// Work of drag, cable damping and actuators since the start, J.
    pub work: f64,
}

/// Time derivative of one body's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyRate {
    /// `ṙ`.
    pub position: Vector3<f64>,
    /// `ṗ = ½ Lᵀ(p) ω'`.
    pub euler: Vector4<f64>,
    /// `r̈`.
    pub velocity: Vector3<f64>,
    /// `ω̇'`.
    pub omega: Vector3<f64>,
}

impl BodyRate {
    /// The kinematic part of the rate plus the given accelerations.
    pub fn new(s: &BodyState, accel: Vector3<f64>, alpha: Vector3<f64>) -> Self {
        BodyRate {
            position: s.velocity,
            euler: euler::p_dot_from_omega_body(&s.euler, &s.omega),
            velocity: accel,
            omega: alpha,
        }
    }

    /// No motion at all (a body held by a prescribed motion).
    pub fn zero() -> Self {
        BodyRate {
            position: Vector3::zeros(),
            euler: Vector4::zeros(),
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        }
    }
}

/// Time derivative of [`State`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    /// Car.
    pub car: BodyRate,
    /// Platform.
    pub platform: BodyRate,
    /// Power of the non-conservative forces, W.
    pub power: f64,
}

fn advance_body(s: &BodyState, r: &BodyRate, h: f64) -> BodyState {
    BodyState {
        position: s.position + r.position * h,
        euler: s.euler + r.euler * h,
        velocity: s.velocity + r.velocity * h,
        omega: s.omega + r.omega * h,
    }
}

impl State {
    /// `self + h·rate` (an explicit Euler sub-step, used by the Runge–Kutta stages).
    pub fn advanced(&self, rate: &Rate, h: f64) -> State {
        State {
            car: advance_body(&self.car, &rate.car, h),
            platform: advance_body(&self.platform, &rate.platform, h),
            work: self.work + rate.power * h,
        }
    }
}

/// `(k1 + 2k2 + 2k3 + k4) / 6`, the classical Runge–Kutta average.
pub fn rk4_average(k: &[Rate; 4]) -> Rate {
    let body = |f: fn(&Rate) -> &BodyRate| BodyRate {
        position: (f(&k[0]).position
            + 2.0 * f(&k[1]).position
            + 2.0 * f(&k[2]).position
            + f(&k[3]).position)
            / 6.0,
        euler: (f(&k[0]).euler + 2.0 * f(&k[1]).euler + 2.0 * f(&k[2]).euler + f(&k[3]).euler)
            / 6.0,
        velocity: (f(&k[0]).velocity
            + 2.0 * f(&k[1]).velocity
            + 2.0 * f(&k[2]).velocity
            + f(&k[3]).velocity)
            / 6.0,
        omega: (f(&k[0]).omega + 2.0 * f(&k[1]).omega + 2.0 * f(&k[2]).omega + f(&k[3]).omega)
            / 6.0,
    };
    Rate {
        car: body(|r| &r.car),
        platform: body(|r| &r.platform),
        power: (k[0].power + 2.0 * k[1].power + 2.0 * k[2].power + k[3].power) / 6.0,
    }
}
