//! Energy and constraint checks of the undamped, unforced, locked system, and the
//! linearization against the free vibration.

mod common;

use nalgebra::Vector3;
use stewart_suspension::body::BodyState;
use stewart_suspension::dynamics::{mechanical_energy, Actuation, Drive};
use stewart_suspension::integrator::step;
use stewart_suspension::leg::Leg;
use stewart_suspension::state::State;
use stewart_suspension::wind::WindField;

/// The locked system displaced from equilibrium by `d = [δr; δθ']` of the car.
fn displaced_state(
    sys: &stewart_suspension::build::System,
    d: &nalgebra::SVector<f64, 6>,
) -> State {
    let car0 = sys.design.car;
    let rel = car0.inverse() * sys.design.platform;
    let car = BodyState::at_rest(&car0).displaced(
        &d.fixed_rows::<3>(0).into_owned(),
        &d.fixed_rows::<3>(3).into_owned(),
    );
    let platform = BodyState::at_rest(&(car.pose() * rel));
    State {
        car,
        platform,
        work: 0.0,
    }
}

/// One integration step of the system with its legs locked at the nominal lengths, in
/// calm air: a free vibration.
fn free_step(
    sys: &stewart_suspension::build::System,
    s: &State,
    t: f64,
    h: f64,
) -> (State, stewart_suspension::integrator::StepReport) {
    let locked = Actuation::Locked(sys.nominal_lengths);
    step(
        &sys.model,
        s,
        t,
        h,
        &locked,
        &WindField::calm(),
        &Drive::Suspended,
    )
    .unwrap()
}

#[test]
fn undamped_locked_system_conserves_energy_and_constraints_over_100_s() {
    let sys = common::system(&common::undamped());
    let d = nalgebra::SVector::<f64, 6>::new(0.3, -0.2, 0.1, 0.01, -0.015, 0.02);
    let mut s = displaced_state(&sys, &d);
    let (k0, p0) = mechanical_energy(&sys.model, &s).unwrap();
    let e0 = k0 + p0;
    let eq = displaced_state(&sys, &nalgebra::SVector::zeros());
    let (_, p_eq) = mechanical_energy(&sys.model, &eq).unwrap();
    let vibration = e0 - p_eq;
    assert!(vibration > 1e3, "vibration energy {vibration} J");
    let h = 1.0 / sys.scenario.control.rate_hz;
    let (mut worst_e, mut worst_l, mut worst_p) = (0.0f64, 0.0f64, 0.0f64);
    let steps = (100.0 / h).round() as usize;
    for k in 0..steps {
        let (next, rep) = free_step(&sys, &s, k as f64 * h, h);
        s = next;
        worst_l = worst_l.max(rep.length_drift);
        worst_p = worst_p.max(rep.euler_drift);
        if k % 50 == 0 || k + 1 == steps {
            let (kin, pot) = mechanical_energy(&sys.model, &s).unwrap();
            worst_e = worst_e.max((kin + pot - e0).abs());
        }
    }
    let rel = worst_e / vibration;
    println!("energy drift {rel:.3e} of {vibration:.1} J, length drift {worst_l:.3e} m, |p|-1 drift {worst_p:.3e}");
    assert!(rel < 1e-6, "energy drift {rel:e}");
    assert!(worst_l < 1e-9, "constraint drift {worst_l:e} m");
    // The leg joints (seed eq. 4, φ^K) hold exactly at the closed-form leg placement.
    let b = sys.model.leg_bodies.unwrap();
    let (cs, ps) = (s.car.snapshot(), s.platform.snapshot());
    for leg in &sys.model.legs {
        let pl = leg.place(&cs, &ps).unwrap();
        let (cyl, rod) = Leg::body_positions(&pl, &b);
        for r in leg.joint_rows(&b, &cs, &cyl, &rod, &ps) {
            assert!(r.value.abs() < 1e-12, "joint residual {}", r.value);
        }
    }
}

#[test]
fn lowest_natural_frequency_matches_the_free_vibration_period() {
    let sys = common::system(&common::undamped());
    let f1 = sys.modes.frequencies[0];
    let shape = sys.modes.shapes[0];
    let scale = 0.05
        / shape
            .fixed_rows::<3>(0)
            .norm()
            .max(shape.fixed_rows::<3>(3).norm() * 5.0);
    let mut s = displaced_state(&sys, &(shape * scale));
    let axis: Vector3<f64> = shape.fixed_rows::<3>(0).into_owned().normalize();
    let r_eq = sys.design.car.translation.vector;
    let h = 1.0 / sys.scenario.control.rate_hz;
    let mut crossings = Vec::new();
    let mut prev = axis.dot(&(s.car.position - r_eq));
    let periods = 6.0;
    let steps = (periods / f1 / h).ceil() as usize;
    for k in 0..steps {
        let (next, _) = free_step(&sys, &s, k as f64 * h, h);
        s = next;
        let x = axis.dot(&(s.car.position - r_eq));
        if prev > 0.0 && x <= 0.0 || prev < 0.0 && x >= 0.0 {
            let frac = prev / (prev - x);
            crossings.push((k as f64 + frac) * h);
        }
        prev = x;
    }
    assert!(crossings.len() >= 8, "{} crossings", crossings.len());
    let n = crossings.len() - 1;
    let period = 2.0 * (crossings[n] - crossings[0]) / n as f64;
    let measured = 1.0 / period;
    println!("linearized {f1:.6} Hz, time domain {measured:.6} Hz");
    assert!(
        (measured / f1 - 1.0).abs() < 2e-3,
        "linearized {f1} Hz, measured {measured} Hz"
    );
    assert!(
        (0.1..=0.3).contains(&f1),
        "lowest frequency {f1} Hz outside 0.1-0.3 Hz"
    );
}
