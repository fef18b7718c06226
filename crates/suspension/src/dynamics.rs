//! Forward dynamics of the coupled car–legs–platform system with Lagrange multipliers.
//!
//! The equations of motion of all 14 bodies in the spatial formulation are
//!
//! ```text
//! M v̇ + Φ_qᵀ λ = Q,        Φ_q v̇ = γ
//! ```
//!
//! with `v = [ṙ; ω']` per body, `Q` the applied forces plus the gyroscopic terms
//! `−ω̃'J'ω'`. Every leg couples only to the car and the platform, so its multipliers and
//! accelerations are eliminated leg by leg ([`crate::leg`]): with `q̇_leg = T ẋ`,
//! `q̈_leg = T ẍ + g` and `ẋ = [ṙ_car; ω'_car; ṙ_plat; ω'_plat]`,
//!
//! ```text
//! (M_cp + Σ Tᵀ M_leg T) ẍ = Q_cp + Σ Tᵀ (Q_leg − M_leg g)
//! ```
//!
//! a 12×12 symmetric positive definite system (the Schur complement of the leg blocks).
//! With massless legs the sums reduce to the actuator forces at the joints. Locked
//! actuators add six length constraints `|B_i − A_i| = C_i⁰` whose multipliers are found
//! from the 6×6 Schur complement `Φ_q M⁻¹ Φ_qᵀ`.

use crate::body::Snapshot;
use crate::error::SuspensionError;
use crate::joint_rows::point;
use crate::model::Model;
use crate::motion::BaseMotion;
use crate::state::{BodyRate, Rate, State};
use nalgebra::{SMatrix, SVector, Vector3};

/// 12×12 matrix of the reduced equations.
pub type Mat12 = SMatrix<f64, 12, 12>;
/// 12-vector of the reduced coordinates `[ṙ_car; ω'_car; ṙ_plat; ω'_plat]`.
pub type Vec12 = SVector<f64, 12>;

/// What the actuators do during a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Actuation {
    /// Axial forces (positive extends the leg), N.
    Forces([f64; 6]),
    /// Lengths held exactly (locked actuators), m.
    Locked([f64; 6]),
}

/// How the car moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// Hung from its cables, driven by the forces on it.
    Suspended,
    /// Moved along a prescribed motion (a shaker test of the platform alone).
    Prescribed(BaseMotion),
}

/// The reduced equations at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Assembled {
    /// Reduced mass matrix.
    pub m: Mat12,
    /// Reduced forces.
    pub f: Vec12,
    /// Power of the non-conservative forces, W.
    pub power: f64,
    /// Leg lengths, m.
    pub lengths: [f64; 6],
    /// Leg length rates, m/s.
    pub rates: [f64; 6],
}

/// The reduced velocity vector of two snapshots.
#[inline]
pub fn velocity_vector(car: &Snapshot, plat: &Snapshot) -> Vec12 {
    let mut x = Vec12::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&car.v);
    x.fixed_rows_mut::<3>(3).copy_from(&car.w);
    x.fixed_rows_mut::<3>(6).copy_from(&plat.v);
    x.fixed_rows_mut::<3>(9).copy_from(&plat.w);
    x
}

#[inline]
fn add_wrench(f: &mut Vec12, offset: usize, force: &Vector3<f64>, moment: &Vector3<f64>) {
    let mut a = f.fixed_rows_mut::<3>(offset);
    a += force;
    let mut b = f.fixed_rows_mut::<3>(offset + 3);
    b += moment;
}

/// Assembles the reduced mass matrix and forces for actuator forces `forces` (the end
/// stops are added here) and the wind velocity `wind`.
pub fn assemble(
    model: &Model,
    car: &Snapshot,
    plat: &Snapshot,
    forces: &[f64; 6],
    wind: &Vector3<f64>,
) -> Option<Assembled> {
    let mut m = Mat12::zeros();
    let mut f = Vec12::zeros();
    let mut power = 0.0;
    for (off, body, inertia) in [(0, car, &model.car), (6, plat, &model.platform)] {
        for k in 0..3 {
            m[(off + k, off + k)] = inertia.mass;
            m[(off + 3 + k, off + 3 + k)] = inertia.moments[k];
        }
        let gyro = -body.w.cross(&inertia.moments.component_mul(&body.w));
        add_wrench(&mut f, off, &(model.gravity * inertia.mass), &gyro);
    }
    for (off, body, drag) in [(0, car, &model.car_drag), (6, plat, &model.platform_drag)] {
        let (force, p) = drag.force(body, wind);
        let (fw, nw) = body.wrench_of(&drag.center, &force);
        add_wrench(&mut f, off, &fw, &nw);
        power += p;
    }
    for c in &model.cables {
        let st = c.state(car)?;
        let (fw, nw) = car.wrench_of(&c.attachment, &st.force);
        add_wrench(&mut f, 0, &fw, &nw);
        power += st.damping_power;
    }
    for pl in &model.point_loads {
        let (fw, nw) = car.wrench_of(&pl.attachment, &pl.force);
        add_wrench(&mut f, 0, &fw, &nw);
        power += pl.force.dot(&car.point_velocity(&pl.attachment));
    }
    let mut lengths = [0.0; 6];
    let mut rates = [0.0; 6];
    for (i, leg) in model.legs.iter().enumerate() {
        let (pl, red) = match &model.leg_bodies {
            None => (leg.place(car, plat)?, None),
            Some(b) => {
                let r = leg.reduce(b, car, plat)?;
                (r.placement, Some((r, b)))
            }
        };
        lengths[i] = pl.length;
        rates[i] = pl.rate;
        let stop = model.end_stops.map(|s| s.force(pl.length)).unwrap_or(0.0);
        let fric = model.friction.map(|f| f.force(pl.rate)).unwrap_or(0.0);
        let fa = forces[i] + stop + fric;
        power += fa * pl.rate;
        match red {
            None => {
                let push = pl.axis * fa;
                let (fc, nc) = car.wrench_of(&leg.base, &(-push));
                add_wrench(&mut f, 0, &fc, &nc);
                let (fp, np) = plat.wrench_of(&leg.platform, &push);
                add_wrench(&mut f, 6, &fp, &np);
            }
            Some((r, b)) => {
                let diag = SVector::<f64, 12>::from_fn(|k, _| match k {
                    0..=2 => b.cylinder.mass,
                    3..=5 => b.cylinder.moments[k - 3],
                    6..=8 => b.rod.mass,
                    _ => b.rod.moments[k - 9],
                });
                let mut fl = SVector::<f64, 12>::zeros();
                let push = pl.axis * fa;
                let cyl_f = model.gravity * b.cylinder.mass - push;
                let rod_f = model.gravity * b.rod.mass + push;
                let cyl_n = -r
                    .cylinder
                    .w
                    .cross(&b.cylinder.moments.component_mul(&r.cylinder.w));
                let rod_n = -r.rod.w.cross(&b.rod.moments.component_mul(&r.rod.w));
                fl.fixed_rows_mut::<3>(0).copy_from(&cyl_f);
                fl.fixed_rows_mut::<3>(3).copy_from(&cyl_n);
                fl.fixed_rows_mut::<3>(6).copy_from(&rod_f);
                fl.fixed_rows_mut::<3>(9).copy_from(&rod_n);
                let mut mt = r.t;
                for k in 0..12 {
                    let mut row = mt.row_mut(k);
                    row *= diag[k];
                }
                m += r.t.transpose() * mt;
                f += r.t.transpose() * (fl - r.g.component_mul(&diag));
            }
        }
    }
    Some(Assembled {
        m,
        f,
        power,
        lengths,
        rates,
    })
}

/// Rows `Φ_q` (6×12), right-hand sides `γ` and current lengths of the six actuator
/// lengths `C_i = |B_i − A_i|` as functions of the car and platform.
pub fn length_rows(
    model: &Model,
    car: &Snapshot,
    plat: &Snapshot,
) -> (SMatrix<f64, 6, 12>, SVector<f64, 6>, [f64; 6]) {
    let mut j = SMatrix::<f64, 6, 12>::zeros();
    let mut gamma = SVector::<f64, 6>::zeros();
    let mut lengths = [0.0; 6];
    for (i, leg) in model.legs.iter().enumerate() {
        let pa = point(car, &leg.base);
        let pb = point(plat, &leg.platform);
        let d = pb.pos - pa.pos;
        let l = d.norm();
        let u = d / l;
        let dd = pb.vel - pa.vel;
        let ra = -(u.transpose() * pa.jac);
        let rb = u.transpose() * pb.jac;
        j.fixed_view_mut::<1, 6>(i, 0).copy_from(&ra);
        j.fixed_view_mut::<1, 6>(i, 6).copy_from(&rb);
        let ud = u.dot(&dd);
        gamma[i] = -(u.dot(&(pb.bias - pa.bias)) + (dd.norm_squared() - ud * ud) / l);
        lengths[i] = l;
    }
    (j, gamma, lengths)
}

/// Accelerations and actuator forces of one evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation {
    /// The state's time derivative.
    pub rate: Rate,
    /// Actuator forces (commanded plus end stops, or the locking forces), N.
    pub leg_forces: [f64; 6],
}

/// Time derivative of `state` at time `t`.
pub fn evaluate(
    model: &Model,
    state: &State,
    t: f64,
    act: &Actuation,
    wind: &Vector3<f64>,
    drive: &Drive,
) -> Result<Evaluation, SuspensionError> {
    let fail = |why: &str| SuspensionError::Diverged {
        time: t,
        why: why.to_string(),
    };
    let (car, car_acc) = match drive {
        Drive::Suspended => (state.car.snapshot(), None),
        Drive::Prescribed(m) => {
            let k = m.at(t);
            (k.state.snapshot(), Some(k.acceleration))
        }
    };
    let plat = state.platform.snapshot();
    let commanded = match act {
        Actuation::Forces(f) => *f,
        Actuation::Locked(_) => [0.0; 6],
    };
    let a = assemble(model, &car, &plat, &commanded, wind).ok_or_else(|| {
        fail("a leg reached a degenerate configuration or a cable has no catenary solution")
    })?;
    let mut leg_forces = commanded;
    for (i, lf) in leg_forces.iter_mut().enumerate() {
        *lf += model
            .end_stops
            .map(|s| s.force(a.lengths[i]))
            .unwrap_or(0.0)
            + model.friction.map(|f| f.force(a.rates[i])).unwrap_or(0.0);
    }
    let xdd: Vec12 = match (act, car_acc) {
        (Actuation::Forces(_), None) => {
            let chol =
                a.m.cholesky()
                    .ok_or_else(|| fail("mass matrix not positive definite"))?;
            chol.solve(&a.f)
        }
        (Actuation::Locked(_), None) => {
            let chol =
                a.m.cholesky()
                    .ok_or_else(|| fail("mass matrix not positive definite"))?;
            let (j, gamma, _) = length_rows(model, &car, &plat);
            let y = chol.solve(&j.transpose());
            let s = j * y;
            let free = chol.solve(&a.f);
            let lambda = s
                .lu()
                .solve(&(j * free - gamma))
                .ok_or_else(|| fail("locked legs at a singular configuration"))?;
            for (i, lf) in leg_forces.iter_mut().enumerate() {
                *lf = -lambda[i];
            }
            free - y * lambda
        }
        (_, Some(acc)) => {
            let mpp = a.m.fixed_view::<6, 6>(6, 6).into_owned();
            let mpc = a.m.fixed_view::<6, 6>(6, 0).into_owned();
            let rhs = a.f.fixed_rows::<6>(6).into_owned() - mpc * acc;
            let pa = match act {
                Actuation::Forces(_) => mpp
                    .cholesky()
                    .ok_or_else(|| fail("mass matrix not positive definite"))?
                    .solve(&rhs),
                Actuation::Locked(_) => {
                    return Err(fail("locked legs need a suspended car"));
                }
            };
            let mut x = Vec12::zeros();
            x.fixed_rows_mut::<6>(0).copy_from(&acc);
            x.fixed_rows_mut::<6>(6).copy_from(&pa);
            x
        }
    };
    if !xdd.iter().all(|v| v.is_finite()) {
        return Err(fail("non-finite accelerations"));
    }
    let car_rate = match drive {
        Drive::Suspended => BodyRate::new(
            &state.car,
            xdd.fixed_rows::<3>(0).into_owned(),
            xdd.fixed_rows::<3>(3).into_owned(),
        ),
        Drive::Prescribed(_) => BodyRate::zero(),
    };
    let rate = Rate {
        car: car_rate,
        platform: BodyRate::new(
            &state.platform,
            xdd.fixed_rows::<3>(6).into_owned(),
            xdd.fixed_rows::<3>(9).into_owned(),
        ),
        power: a.power,
    };
    Ok(Evaluation { rate, leg_forces })
}

/// Kinetic and potential (gravity, and the cables' strain and weight) energy, J.
pub fn mechanical_energy(model: &Model, state: &State) -> Option<(f64, f64)> {
    let car = state.car.snapshot();
    let plat = state.platform.snapshot();
    let a = assemble(model, &car, &plat, &[0.0; 6], &Vector3::zeros())?;
    let x = velocity_vector(&car, &plat);
    let kinetic = 0.5 * x.dot(&(a.m * x));
    let g = model.gravity;
    let mut potential = -(model.car.mass * g.dot(&car.r) + model.platform.mass * g.dot(&plat.r));
    if let Some(b) = &model.leg_bodies {
        for leg in &model.legs {
            let pl = leg.place(&car, &plat)?;
            let (cyl, rod) = crate::leg::Leg::body_positions(&pl, b);
            potential -= b.cylinder.mass * g.dot(&cyl.r) + b.rod.mass * g.dot(&rod.r);
        }
    }
    for c in &model.cables {
        potential += c.energy(&car)?;
    }
    Some((kinetic, potential))
}
