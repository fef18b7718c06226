//! The fixed-step integrator: classical fourth-order Runge–Kutta on positions, Euler
//! parameters, velocities and the non-conservative work, followed by a projection.
//!
//! After every step the Euler parameters are normalized (`pᵀp = 1`, seed eq. 4, `φ^P`),
//! a prescribed car is put back on its motion, and with locked actuators the positions
//! and velocities are projected back onto `C_i = C_i⁰` and `Ċ_i = 0` (a mass-weighted,
//! minimum-norm Newton correction). The violations found before the projection are
//! reported: they measure the integrator's drift off the constraints.

use crate::dynamics::{evaluate, length_rows, velocity_vector, Actuation, Drive};
use crate::error::SuspensionError;
use crate::model::Model;
use crate::state::{rk4_average, Rate, State};
use crate::wind::WindField;
use nalgebra::{SMatrix, Vector3};

/// What one step found besides the new state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Actuator forces at the start of the step, N.
    pub leg_forces: [f64; 6],
    /// Largest `|C_i − C_i⁰|` before projection (locked actuators), m.
    pub length_drift: f64,
    /// Largest `||p| − 1|` before normalization.
    pub euler_drift: f64,
}

/// Advances `state` from `t` to `t + h`.
pub fn step(
    model: &Model,
    state: &State,
    t: f64,
    h: f64,
    act: &Actuation,
    wind: &WindField,
    drive: &Drive,
) -> Result<(State, StepReport), SuspensionError> {
    let w0 = wind.velocity(t);
    let wm = wind.velocity(t + 0.5 * h);
    let w1 = wind.velocity(t + h);
    let e1 = evaluate(model, state, t, act, &w0, drive)?;
    let k1 = e1.rate;
    let k2 = evaluate(
        model,
        &state.advanced(&k1, 0.5 * h),
        t + 0.5 * h,
        act,
        &wm,
        drive,
    )?
    .rate;
    let k3 = evaluate(
        model,
        &state.advanced(&k2, 0.5 * h),
        t + 0.5 * h,
        act,
        &wm,
        drive,
    )?
    .rate;
    let k4 = evaluate(model, &state.advanced(&k3, h), t + h, act, &w1, drive)?.rate;
    let avg: Rate = rk4_average(&[k1, k2, k3, k4]);
    let mut next = state.advanced(&avg, h);
    let euler_drift = (next.car.euler.norm() - 1.0)
        .abs()
        .max((next.platform.euler.norm() - 1.0).abs());
    next.car.euler = crate::body::normalized(&next.car.euler);
    next.platform.euler = crate::body::normalized(&next.platform.euler);
    if let Drive::Prescribed(m) = drive {
        next.car = m.at(t + h).state;
    }
    let mut length_drift = 0.0;
    if let Actuation::Locked(target) = act {
        length_drift = project_lengths(model, &mut next, target);
    }
    if !next
        .car
        .position
        .iter()
        .chain(next.platform.position.iter())
        .all(|v| v.is_finite())
    {
        return Err(SuspensionError::Diverged {
            time: t + h,
            why: "non-finite state".into(),
        });
    }
    Ok((
        next,
        StepReport {
            leg_forces: e1.leg_forces,
            length_drift,
            euler_drift,
        },
    ))
}

/// Inverse of the diagonal mass weights `[m, J'] ` of car and platform.
fn inverse_weights(model: &Model) -> SMatrix<f64, 12, 1> {
    SMatrix::<f64, 12, 1>::from_fn(|k, _| {
        let b = if k < 6 { &model.car } else { &model.platform };
        let j = k % 6;
        if j < 3 {
            1.0 / b.mass
        } else {
            1.0 / b.moments[j - 3]
        }
    })
}

/// Projects positions and velocities onto the locked lengths; returns the largest
/// violation found before the projection, m.
pub fn project_lengths(model: &Model, s: &mut State, target: &[f64; 6]) -> f64 {
    let winv = inverse_weights(model);
    let mut first = None;
    for _ in 0..6 {
        let (car, plat) = (s.car.snapshot(), s.platform.snapshot());
        let (j, _, lengths) = length_rows(model, &car, &plat);
        let phi = SMatrix::<f64, 6, 1>::from_fn(|i, _| lengths[i] - target[i]);
        let worst = phi.amax();
        first.get_or_insert(worst);
        if worst < 1e-14 {
            break;
        }
        let jw = SMatrix::<f64, 12, 6>::from_fn(|r, c| winv[r] * j[(c, r)]);
        let Some(mu) = (j * jw).lu().solve(&phi) else {
            break;
        };
        let dx = -(jw * mu);
        s.car = s.car.displaced(
            &dx.fixed_rows::<3>(0).into_owned(),
            &dx.fixed_rows::<3>(3).into_owned(),
        );
        s.platform = s.platform.displaced(
            &dx.fixed_rows::<3>(6).into_owned(),
            &dx.fixed_rows::<3>(9).into_owned(),
        );
    }
    let (car, plat) = (s.car.snapshot(), s.platform.snapshot());
    let (j, _, _) = length_rows(model, &car, &plat);
    let x = velocity_vector(&car, &plat);
    let jw = SMatrix::<f64, 12, 6>::from_fn(|r, c| winv[r] * j[(c, r)]);
    if let Some(mu) = (j * jw).lu().solve(&(j * x)) {
        let dx = x - jw * mu;
        s.car.velocity = Vector3::new(dx[0], dx[1], dx[2]);
        s.car.omega = Vector3::new(dx[3], dx[4], dx[5]);
        s.platform.velocity = Vector3::new(dx[6], dx[7], dx[8]);
        s.platform.omega = Vector3::new(dx[9], dx[10], dx[11]);
    }
    first.unwrap_or(0.0)
}
