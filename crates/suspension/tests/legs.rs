//! The leg bodies: closed-form placement against the joint equations, the velocity map
//! against finite differences, and the block elimination against the dense
//! Lagrange-multiplier equations of all 14 bodies.

mod common;

use nalgebra::{DMatrix, DVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_suspension::body::{BodyState, Snapshot};
use stewart_suspension::dynamics::{assemble, evaluate, Actuation, Drive};
use stewart_suspension::leg::Leg;
use stewart_suspension::state::State;

fn moved(s: &BodyState, dt: f64) -> Snapshot {
    s.displaced(&(s.velocity * dt), &(s.omega * dt)).snapshot()
}

#[test]
fn closed_form_legs_satisfy_the_joint_equations_and_velocity_map() {
    let sys = common::system(&common::reference());
    let b = sys.model.leg_bodies.unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..20 {
        let s = common::moving_state(&sys, &mut rng);
        let (cs, ps) = (s.car.snapshot(), s.platform.snapshot());
        let dt = 1e-6;
        let (cp, pp) = (moved(&s.car, dt), moved(&s.platform, dt));
        let (cm, pm) = (moved(&s.car, -dt), moved(&s.platform, -dt));
        for leg in &sys.model.legs {
            let red = leg.reduce(&b, &cs, &ps).unwrap();
            for r in leg.joint_rows(&b, &cs, &red.cylinder, &red.rod, &ps) {
                assert!(r.value.abs() < 1e-12, "joint residual {}", r.value);
            }
            let (c1, r1) = Leg::body_positions(&leg.place(&cp, &pp).unwrap(), &b);
            let (c0, r0) = Leg::body_positions(&leg.place(&cm, &pm).unwrap(), &b);
            let v_fd = (c1.r - c0.r) / (2.0 * dt);
            // Body-frame rotation from c0 to c1: its skew part (acos of the trace would lose
            // the digits of such a small angle).
            let dr = c0.a.transpose() * c1.a;
            let w_fd = Vector3::new(
                dr[(2, 1)] - dr[(1, 2)],
                dr[(0, 2)] - dr[(2, 0)],
                dr[(1, 0)] - dr[(0, 1)],
            ) / (4.0 * dt);
            let vr_fd = (r1.r - r0.r) / (2.0 * dt);
            assert!(
                (red.cylinder.v - v_fd).norm() < 1e-6,
                "{} vs {}",
                red.cylinder.v,
                v_fd
            );
            assert!(
                (red.cylinder.w - w_fd).norm() < 1e-6,
                "{} vs {}",
                red.cylinder.w,
                w_fd
            );
            assert!((red.rod.v - vr_fd).norm() < 1e-6);
            assert!(
                (red.rod.w - red.cylinder.w).norm() < 1e-12,
                "prismatic joint: equal rotation"
            );
        }
    }
}

/// Car and platform accelerations from the dense 14-body equations
/// `[M Φ_qᵀ; Φ_q 0] [q̈; λ] = [Q; γ]`.
fn dense_accelerations(
    sys: &stewart_suspension::build::System,
    s: &State,
    forces: &[f64; 6],
    wind: &Vector3<f64>,
) -> DVector<f64> {
    let model = &sys.model;
    let b = model.leg_bodies.unwrap();
    let (cs, ps) = (s.car.snapshot(), s.platform.snapshot());
    let mut massless = model.clone();
    massless.leg_bodies = None;
    massless.end_stops = None;
    let base = assemble(&massless, &cs, &ps, &[0.0; 6], wind).unwrap();
    let n = 14 * 6;
    let nc = 6 * 12;
    let mut kkt = DMatrix::<f64>::zeros(n + nc, n + nc);
    let mut rhs = DVector::<f64>::zeros(n + nc);
    for k in 0..12 {
        kkt[(k, k)] = base.m[(k, k)];
        rhs[k] = base.f[k];
    }
    for (i, leg) in model.legs.iter().enumerate() {
        let red = leg.reduce(&b, &cs, &ps).unwrap();
        let (cyl, rod) = (red.cylinder, red.rod);
        let off = 12 + 12 * i;
        let push = red.placement.axis * forces[i];
        for (o, body, inertia, f) in [
            (off, &cyl, &b.cylinder, -push),
            (off + 6, &rod, &b.rod, push),
        ] {
            for k in 0..3 {
                kkt[(o + k, o + k)] = inertia.mass;
                kkt[(o + 3 + k, o + 3 + k)] = inertia.moments[k];
            }
            let g = model.gravity * inertia.mass + f;
            let gyro = -body.w.cross(&inertia.moments.component_mul(&body.w));
            for k in 0..3 {
                rhs[o + k] = g[k];
                rhs[o + 3 + k] = gyro[k];
            }
        }
        let rows = leg.joint_rows(&b, &cs, &cyl, &rod, &ps);
        for (r, row) in rows.iter().enumerate() {
            let ci = n + 12 * i + r;
            let (bi, bj) = match r {
                0..=3 => (0, off),
                4..=8 => (off, off + 6),
                _ => (off + 6, 6),
            };
            for k in 0..6 {
                kkt[(ci, bi + k)] += row.row_i[k];
                kkt[(ci, bj + k)] += row.row_j[k];
                kkt[(bi + k, ci)] += row.row_i[k];
                kkt[(bj + k, ci)] += row.row_j[k];
            }
            rhs[ci] = row.gamma;
        }
    }
    let x = kkt.lu().solve(&rhs).expect("KKT solvable");
    x.rows(0, 12).into_owned()
}

#[test]
fn block_elimination_matches_the_dense_multiplier_equations() {
    let sys = common::system(&common::reference());
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let wind = Vector3::new(8.0, -3.0, 1.0);
    for _ in 0..10 {
        let s = common::moving_state(&sys, &mut rng);
        let forces: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2e4..2e4));
        let mut model = sys.model.clone();
        model.end_stops = None;
        let e = evaluate(
            &model,
            &s,
            0.0,
            &Actuation::Forces(forces),
            &wind,
            &Drive::Suspended,
        )
        .unwrap();
        let dense = dense_accelerations(&sys, &s, &forces, &wind);
        let mine = [
            e.rate.car.velocity,
            e.rate.car.omega,
            e.rate.platform.velocity,
            e.rate.platform.omega,
        ];
        for (k, v) in mine.iter().enumerate() {
            let d = dense.rows(3 * k, 3).into_owned();
            let scale = d.norm().max(1.0);
            assert!((v - &d).norm() < 1e-9 * scale, "block {k}: {v} vs {d}");
        }
    }
}

#[test]
fn light_legs_tend_to_the_massless_model() {
    let sys = common::system(&common::reference());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let s = common::moving_state(&sys, &mut rng);
    let forces = [1.0e4, -5.0e3, 8.0e3, 2.0e3, -1.0e4, 4.0e3];
    let mut light = sys.model.clone();
    let mut b = light.leg_bodies.unwrap();
    let eps = 1e-9;
    b.cylinder.mass *= eps;
    b.cylinder.moments *= eps;
    b.rod.mass *= eps;
    b.rod.moments *= eps;
    light.leg_bodies = Some(b);
    let mut massless = sys.model.clone();
    massless.leg_bodies = None;
    let w = Vector3::new(5.0, 0.0, 0.0);
    let rates = |model| {
        evaluate(
            model,
            &s,
            0.0,
            &Actuation::Forces(forces),
            &w,
            &Drive::Suspended,
        )
        .unwrap()
    };
    let (a, m) = (rates(&light), rates(&massless));
    let d = (a.rate.platform.velocity - m.rate.platform.velocity).norm()
        + (a.rate.car.omega - m.rate.car.omega).norm();
    assert!(d < 1e-6, "difference {d}");
    // And real legs do matter: the heavy legs change the platform's acceleration.
    let h = rates(&sys.model);
    assert!((h.rate.platform.velocity - m.rate.platform.velocity).norm() > 1e-3);
}
