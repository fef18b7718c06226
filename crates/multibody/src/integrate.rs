//! Time integration of the forward dynamics: classical Runge–Kutta (RK4) on `(q, q̇)`
//! followed by coordinate projection back onto `φ(q) = 0` and `φ_q q̇ = 0`.

use nalgebra::DVector;

use crate::dynamics::Baumgarte;
use crate::error::{check_all_finite, MultibodyError};
use crate::position::least_norm_solve;
use crate::system::System;

/// Time, coordinates and rates of a system.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// Generalized coordinates.
    pub q: DVector<f64>,
    /// Their rates.
    pub q_dot: DVector<f64>,
}

/// Extra generalized forces as a function of time, coordinates and rates.
pub type AppliedForces<'a> = &'a dyn Fn(f64, &DVector<f64>, &DVector<f64>) -> DVector<f64>;

/// Largest projection iterations, and the constraint tolerance they aim at.
const PROJECTION_ITERATIONS: usize = 10;
const PROJECTION_TOLERANCE: f64 = 1e-13;

impl System {
    /// Advances `state` by one RK4 step of `dt` seconds under gravity, the gyroscopic
    /// terms and the extra generalized forces `applied(t, q, q̇)`, then projects `q` and
    /// `q̇` onto the constraints (least-norm corrections).
    ///
    /// ```
    /// use nalgebra::{DVector, Matrix3, Vector3};
    /// use stewart_multibody::{dynamics::Baumgarte, integrate::State, Body, System};
    ///
    /// // A free body falls: z = −g t²/2.
    /// let mut sys = System::new(Vector3::new(0.0, 0.0, -9.81));
    /// sys.add_body(Body::new(1.0, Matrix3::identity()).unwrap());
    /// let mut s = State { t: 0.0, q: DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
    ///     q_dot: DVector::zeros(7) };
    /// let none = |_: f64, _: &DVector<f64>, _: &DVector<f64>| DVector::zeros(7);
    /// for _ in 0..100 {
    ///     sys.step_rk4(&mut s, 0.01, &Baumgarte::default(), &none).unwrap();
    /// }
    /// assert!((s.q[2] + 0.5 * 9.81).abs() < 1e-12);
    /// ```
    pub fn step_rk4(
        &self,
        state: &mut State,
        dt: f64,
        baumgarte: &Baumgarte,
        applied: AppliedForces<'_>,
    ) -> Result<(), MultibodyError> {
        check_all_finite("dt", &[dt])?;
        if dt <= 0.0 {
            return Err(MultibodyError::OutOfRange {
                field: "dt".to_string(),
                value: dt,
                reason: "must be > 0",
            });
        }
        let derivative = |t: f64, q: &DVector<f64>, v: &DVector<f64>| {
            self.accelerations(q, v, &applied(t, q, v), baumgarte)
                .map(|a| a.q_ddot)
        };
        let (t, q, v) = (state.t, &state.q, &state.q_dot);
        let a1 = derivative(t, q, v)?;
        let (q2, v2) = (q + v * (dt / 2.0), v + &a1 * (dt / 2.0));
        let a2 = derivative(t + dt / 2.0, &q2, &v2)?;
        let (q3, v3) = (q + &v2 * (dt / 2.0), v + &a2 * (dt / 2.0));
        let a3 = derivative(t + dt / 2.0, &q3, &v3)?;
        let (q4, v4) = (q + &v3 * dt, v + &a3 * dt);
        let a4 = derivative(t + dt, &q4, &v4)?;
        let q_new = q + (v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (dt / 6.0);
        let v_new = v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        state.t += dt;
        state.q = q_new;
        state.q_dot = v_new;
        self.project(state)
    }

    /// Projects `state.q` onto `φ(q) = 0` (Newton with least-norm steps) and then
    /// `state.q_dot` onto `φ_q q̇ = 0`.
    pub fn project(&self, state: &mut State) -> Result<(), MultibodyError> {
        for iteration in 0..PROJECTION_ITERATIONS {
            let phi = self.phi(&state.q)?;
            if phi.amax() <= PROJECTION_TOLERANCE {
                break;
            }
            let step = least_norm_solve(&self.jacobian(&state.q)?, &phi).ok_or(
                MultibodyError::Singular {
                    matrix: "phi_q (projection)",
                    iteration,
                },
            )?;
            state.q -= step;
        }
        let jac = self.jacobian(&state.q)?;
        let drift = &jac * &state.q_dot;
        let correction = least_norm_solve(&jac, &drift).ok_or(MultibodyError::Singular {
            matrix: "phi_q (velocity projection)",
            iteration: 0,
        })?;
        state.q_dot -= correction;
        Ok(())
    }
}
