//! The car on moving cables (`[cable_dynamics] model = "chain"`): the coupled energy
//! balance, the coupled static state against the catenaries, the coupled modes against
//! the quasi-static model in the massless-cable limit, and the scenario's validation.

mod common;

use nalgebra::Vector3;
use stewart_suspension::build::{build, System};
use stewart_suspension::config::{CableModel, ControllerKind, Scenario};
use stewart_suspension::sim::{simulate, RunOptions};

/// The reference scenario with moving cables of `nodes` nodes and drag diameters.
fn chained(mut s: Scenario, nodes: usize) -> Scenario {
    s.cable_dynamics.model = CableModel::Chain;
    s.cable_dynamics.nodes = nodes;
    s
}

fn chain_system(s: &Scenario) -> System {
    build(s).expect("chain scenario builds")
}

#[test]
fn undamped_coupled_energy_is_conserved() {
    // No damping, no drag, no wind, legs locked: the car starts at the equilibrium of a
    // car 1 t lighter and falls onto its chains, swinging them; E (kinetic, gravity,
    // the chains' strain, kinetic and gravity) must stay E₀ (the locked legs do no work)
    // up to the staggered coupling's gap and the Newton tolerances.
    let s = chained(common::undamped(), 8);
    let mut sys = chain_system(&s);
    sys.chains.as_mut().unwrap().model.car.mass += 1000.0;
    let run = simulate(
        &sys,
        &RunOptions {
            controller: ControllerKind::None,
            duration: 30.0,
            seed: 1,
            settle: 0.0,
        },
        &mut |_| {},
    )
    .expect("runs");
    let drift = run.summary.energy_drift_relative.unwrap();
    let c = &sys.chains.as_ref().unwrap().design.car;
    let fall = run.summary.base.peak_position_m
        - (c.translation.vector - sys.design.car.translation.vector).norm();
    println!("undamped: fall {fall} m, energy residual {drift:e}");
    assert!(fall > 0.05, "the car fell {fall} m");
    assert!(drift < 1e-8, "energy balance off by {drift:e}");
}

#[test]
fn damped_windy_coupled_run_closes_its_energy_balance() {
    // Dampers, drag on the car and on every cable element, turbulent wind: the balance
    // E − E₀ = W_nc,car + Σ (W_end + W_nc,chain) over 20 s.
    let mut s = chained(common::reference(), 8);
    s.sensor.imu = s.sensor.imu.take();
    let sys = chain_system(&s);
    let run = simulate(
        &sys,
        &RunOptions {
            controller: ControllerKind::None,
            duration: 20.0,
            seed: 1,
            settle: 0.0,
        },
        &mut |_| {},
    )
    .expect("runs");
    let drift = run.summary.energy_drift_relative.unwrap();
    assert!(drift < 1e-8, "energy balance off by {drift:e}");
    println!("damped, windy: energy residual {drift:e}");
    assert!(run.summary.base.peak_position_m > 0.01);
    assert_eq!(run.summary.slack_events, 0);
}

#[test]
fn coupled_static_state_converges_to_the_catenary_equilibrium() {
    // The chains' equilibrium tends to the catenaries' as the lumping error, O(N⁻²): the
    // car's offset from the quasi-static design position falls four-fold per doubling.
    let offset = |n: usize| {
        let sys = chain_system(&chained(common::reference(), n));
        let c = sys.chains.as_ref().unwrap();
        // The car on its chains is in equilibrium: the chains' end forces and the
        // weights of the rigid assembly and of the end half segments balance.
        let total: Vector3<f64> = c
            .model
            .point_loads
            .iter()
            .map(|p| p.force)
            .sum::<Vector3<f64>>()
            + c.model.gravity * c.model.total_mass();
        assert!(
            total.norm() < 1e-6 * c.model.total_mass() * 9.81,
            "N = {n}: net force {total:?}"
        );
        (c.design.car.translation.vector - sys.design.car.translation.vector).norm()
    };
    let d: Vec<f64> = [6, 12, 24].iter().map(|&n| offset(n)).collect();
    println!("offsets from the catenary equilibrium {d:?}");
    for w in d.windows(2) {
        let r = w[0] / w[1];
        assert!((3.3..4.7).contains(&r), "offsets {d:?}: ratio {r}");
    }
    assert!(d[2] < 0.01, "offsets {d:?}");
}

#[test]
fn coupled_modes_tend_to_the_quasi_static_modes_as_the_cables_lose_their_mass() {
    // Cables of 0.01 kg/m (3.5 kg each against the 30 t car): the chains' own modes
    // are far above the car's, and the car's six modes on them are the quasi-static
    // model's (the same catenaries, their inertia neglected) to the mass ratio.
    let mut s = common::undamped();
    for c in &mut s.cables {
        c.mass_per_length = 0.01;
    }
    let qs = common::system(&s);
    let sys = chain_system(&chained(s, 8));
    let m = &sys.chains.as_ref().unwrap().modes;
    for k in 0..6 {
        let (f, f0) = (m.frequencies[k], qs.modes.frequencies[k]);
        println!(
            "mode {k}: coupled {f} Hz, quasi-static {f0} Hz, share {}",
            m.cabin_share[k]
        );
        assert!(
            (f - f0).abs() < 1e-3 * f0,
            "mode {k}: coupled {f} Hz, quasi-static {f0} Hz"
        );
        assert!(
            m.cabin_share[k] > 0.999,
            "mode {k} share {}",
            m.cabin_share[k]
        );
    }
    assert!(
        m.frequencies[6] > 2.0,
        "first cable mode {} Hz",
        m.frequencies[6]
    );
}

#[test]
fn chain_model_is_validated() {
    let mut s = chained(common::reference(), 1);
    let e = build(&s).unwrap_err().to_string();
    assert!(e.contains("cable_dynamics.nodes") && e.contains('1'), "{e}");
    s.cable_dynamics.nodes = 10;
    s.cable_dynamics.drag_coefficient = -1.0;
    let e = build(&s).unwrap_err().to_string();
    assert!(e.contains("cable_dynamics.drag_coefficient"), "{e}");
    s.cable_dynamics.drag_coefficient = 1.2;
    s.cables[3].mass_per_length = 0.0;
    let e = build(&s).unwrap_err().to_string();
    assert!(e.contains("cables[3].mass_per_length"), "{e}");
    s.cables[3].mass_per_length = 30.0;
    s.cables[2].diameter = f64::NAN;
    let e = build(&s).unwrap_err().to_string();
    assert!(e.contains("cables[2].diameter"), "{e}");
}

#[test]
fn fast_feed_chain_has_its_cabin_cable_modes_in_the_measured_band() {
    // FAST's measured cabin–cable modes: 0.12–0.2 Hz. The cables' own modes (under 5 %
    // of the energy on the car) may lie below.
    let sys = chain_system(&common::parse(common::FAST_FEED_CHAIN));
    let m = &sys.chains.as_ref().unwrap().modes;
    let cabin: Vec<f64> = m
        .frequencies
        .iter()
        .zip(&m.cabin_share)
        .filter(|(_, s)| **s >= 0.05)
        .map(|(f, _)| *f)
        .collect();
    println!("cabin-cable modes {cabin:?}");
    assert!((0.12..=0.2).contains(&cabin[0]), "{cabin:?}");
    // Sway (a pair) and heave.
    assert!(
        cabin[..3].iter().all(|f| (0.12..=0.2).contains(f)),
        "{cabin:?}"
    );
    // The same scenario on quasi-static cables misses them.
    let mut qs = common::parse(common::FAST_FEED_CHAIN);
    qs.cable_dynamics.model = CableModel::QuasiStatic;
    assert!(common::system(&qs).modes.frequencies[0] > 0.25);
}

#[test]
#[ignore]
fn fast_feed_chain_reference_runs() {
    // 600 s, seed 1 (release, about 3 min): the uncontrolled car moves about 0.5 m and 3°
    // at peak (the calibration's targets), `fused` meets the 4 mm / 0.1° specification,
    // no cable goes slack, the energy balance closes.
    let sys = chain_system(&common::parse(common::FAST_FEED_CHAIN));
    let run = |controller| {
        simulate(
            &sys,
            &RunOptions {
                controller,
                duration: 600.0,
                seed: 1,
                settle: 0.0,
            },
            &mut |_| {},
        )
        .expect("runs")
        .summary
    };
    let none = run(ControllerKind::None);
    println!("none {:?}", none.base);
    assert!(
        (0.45..0.55).contains(&none.base.peak_position_m),
        "{:?}",
        none.base
    );
    assert!(
        (2.7..3.3).contains(&none.base.peak_orientation_deg),
        "{:?}",
        none.base
    );
    assert!(none.energy_drift_relative.unwrap() < 1e-9);
    assert_eq!(none.slack_events, 0);
    let fused = run(ControllerKind::Fused);
    println!("fused {:?}", fused.platform);
    assert!(fused.meets_spec, "{:?}", fused.platform);
    assert!(fused.energy_drift_relative.unwrap() < 1e-4);
    assert_eq!(fused.slack_events, 0);
}
