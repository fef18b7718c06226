//! Static equilibrium of the suspended system by Newton–Raphson.
//!
//! The unknowns are small displacements of the car and the platform from the current
//! iterate (translation and rotation about body axes) and the six actuator forces; the
//! equations are the 12 reduced equations of motion at rest plus six conditions on the
//! legs: either locked lengths or ring 2 held at a given pose. The Jacobian is taken by
//! central differences.

use crate::body::BodyState;
use crate::dynamics::assemble;
use crate::error::SuspensionError;
use crate::model::Model;
use nalgebra::{Isometry3, SMatrix, SVector, Vector3};

/// The six conditions that complete the equilibrium equations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hold {
    /// Actuator lengths held at these values, m.
    Locked([f64; 6]),
    /// Ring 2 held at this global pose (the actuators find the lengths).
    Ring2(Isometry3<f64>),
}

/// A static equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// Car pose.
    pub car: Isometry3<f64>,
    /// Platform pose (body frame at its centre of mass).
    pub platform: Isometry3<f64>,
    /// Actuator forces, N.
    pub leg_forces: [f64; 6],
    /// Actuator lengths, m.
    pub lengths: [f64; 6],
    /// Largest residual force relative to the total weight.
    pub residual: f64,
}

type V18 = SVector<f64, 18>;

fn residual(
    model: &Model,
    car: &BodyState,
    plat: &BodyState,
    z: &V18,
    hold: &Hold,
    wind: &Vector3<f64>,
    weight: f64,
) -> Option<(V18, [f64; 6])> {
    let c = car.displaced(
        &z.fixed_rows::<3>(0).into_owned(),
        &z.fixed_rows::<3>(3).into_owned(),
    );
    let p = plat.displaced(
        &z.fixed_rows::<3>(6).into_owned(),
        &z.fixed_rows::<3>(9).into_owned(),
    );
    let forces: [f64; 6] = std::array::from_fn(|i| z[12 + i] * weight);
    let (cs, ps) = (c.snapshot(), p.snapshot());
    let a = assemble(model, &cs, &ps, &forces, wind)?;
    let mut r = V18::zeros();
    for k in 0..12 {
        r[k] = a.f[k] / weight;
    }
    match hold {
        Hold::Locked(target) => {
            for i in 0..6 {
                r[12 + i] = a.lengths[i] - target[i];
            }
        }
        Hold::Ring2(target) => {
            let now = model.ring2_pose(&p.pose());
            let dp = now.translation.vector - target.translation.vector;
            let dr = (target.rotation.inverse() * now.rotation).scaled_axis();
            for k in 0..3 {
                r[12 + k] = dp[k];
                r[15 + k] = dr[k];
            }
        }
    }
    Some((r, a.lengths))
}

/// Finds the equilibrium nearest the guess under gravity and a steady `wind`.
pub fn equilibrium(
    model: &Model,
    car_guess: &Isometry3<f64>,
    platform_guess: &Isometry3<f64>,
    hold: &Hold,
    wind: &Vector3<f64>,
) -> Result<Equilibrium, SuspensionError> {
    let weight = model.total_mass() * model.gravity.norm();
    let fail = |why: String| SuspensionError::Statics(why);
    let mut car = BodyState::at_rest(car_guess);
    let mut plat = BodyState::at_rest(platform_guess);
    // z = [δcar; δplatform; F / weight]; the displacements are applied to the iterate
    // after every step, so only the forces part of z carries over.
    let mut z = V18::zeros();
    let mut last = f64::INFINITY;
    for _ in 0..60 {
        let (r0, lengths) = residual(model, &car, &plat, &z, hold, wind, weight)
            .ok_or_else(|| fail("a leg is degenerate at the guess".into()))?;
        let norm = r0.amax();
        if norm < 1e-12 || (norm < 1e-9 && norm >= 0.5 * last) {
            let f: [f64; 6] = std::array::from_fn(|i| z[12 + i] * weight);
            return Ok(Equilibrium {
                car: car.pose(),
                platform: plat.pose(),
                leg_forces: f,
                lengths,
                residual: norm,
            });
        }
        last = norm;
        let mut jac = SMatrix::<f64, 18, 18>::zeros();
        for k in 0..18 {
            let h = 1e-6;
            let mut zp = z;
            zp[k] += h;
            let mut zm = z;
            zm[k] -= h;
            let (rp, _) = residual(model, &car, &plat, &zp, hold, wind, weight)
                .ok_or_else(|| fail("a leg is degenerate".into()))?;
            let (rm, _) = residual(model, &car, &plat, &zm, hold, wind, weight)
                .ok_or_else(|| fail("a leg is degenerate".into()))?;
            jac.set_column(k, &((rp - rm) / (2.0 * h)));
        }
        let dz = jac
            .lu()
            .solve(&(-r0))
            .ok_or_else(|| fail("singular equilibrium equations".into()))?;
        car = car.displaced(
            &dz.fixed_rows::<3>(0).into_owned(),
            &dz.fixed_rows::<3>(3).into_owned(),
        );
        plat = plat.displaced(
            &dz.fixed_rows::<3>(6).into_owned(),
            &dz.fixed_rows::<3>(9).into_owned(),
        );
        for k in 12..18 {
            z[k] += dz[k];
        }
        if !dz.iter().all(|v| v.is_finite()) {
            return Err(fail("Newton step is not finite".into()));
        }
    }
    Err(fail(format!(
        "no convergence in 60 iterations (residual {last:.3e})"
    )))
}
