//! Speed of the suspension simulation: one control period (one RK4 step, four
//! evaluations of the 14-body dynamics) with heavy and with massless legs, and a 10 s run
//! of the reference scenario; with moving cables, one step of a 20-node suspension cable
//! chain and a 2 s run of the reference scenario on chains (`fused`). 600 s of simulated
//! time at the 200 Hz control rate is 120 000 steps.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use stewart_suspension::body::BodyState;
use stewart_suspension::build::System;
use stewart_suspension::config::{CableModel, ControllerKind};
use stewart_suspension::dynamics::{Actuation, Drive};
use stewart_suspension::integrator::step;
use stewart_suspension::sim::{simulate, wind_field, RunOptions};
use stewart_suspension::state::State;

fn steps(c: &mut Criterion) {
    for massless in [false, true] {
        let mut s = common::reference();
        s.legs.massless = massless;
        let sys = common::system(&s);
        let wind = wind_field(&sys, 20.0, 1);
        let state = State {
            car: BodyState::at_rest(&sys.design.car),
            platform: BodyState::at_rest(&sys.design.platform),
            work: 0.0,
        };
        let act = Actuation::Forces(sys.design.leg_forces);
        let h = 1.0 / sys.scenario.control.rate_hz;
        let name = if massless {
            "rk4 step, massless legs"
        } else {
            "rk4 step, legs as bodies"
        };
        c.bench_function(name, |b| {
            b.iter(|| {
                step(
                    &sys.model,
                    black_box(&state),
                    1.0,
                    h,
                    &act,
                    &wind,
                    &Drive::Suspended,
                )
                .unwrap()
            })
        });
    }
}

/// Times a whole run of `sys` (`duration` s of `controller`, seed 1) in the `simulate`
/// group, ten samples.
fn bench_run(
    c: &mut Criterion,
    name: &str,
    sys: &System,
    controller: ControllerKind,
    duration: f64,
) {
    let opts = RunOptions {
        controller,
        duration,
        seed: 1,
        settle: 0.0,
    };
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    g.bench_function(name, |b| {
        b.iter(|| simulate(sys, &opts, &mut |_| {}).unwrap())
    });
    g.finish();
}

fn run(c: &mut Criterion) {
    let sys = common::system(&common::reference());
    bench_run(
        c,
        "fast-feed 10 s pd-predict",
        &sys,
        ControllerKind::PdPredict,
        10.0,
    );
}

fn chains(c: &mut Criterion) {
    let mut s = common::reference();
    s.cable_dynamics.model = CableModel::Chain;
    let sys = common::system(&s);
    let cs = sys.chains.as_ref().unwrap();
    let chain = cs.chains[0].clone();
    let end = chain.end() + Vector3::new(0.001, 0.0005, -0.0002);
    let wind = Vector3::new(17.3, 10.0, 0.0);
    c.bench_function("chain step, 20 nodes", |b| {
        b.iter_batched_ref(
            || chain.clone(),
            |ch| ch.step(0.005, black_box(&end), &wind).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
    bench_run(
        c,
        "fast-feed on chains 2 s fused",
        &sys,
        ControllerKind::Fused,
        2.0,
    );
}

criterion_group!(benches, steps, run, chains);
criterion_main!(benches);
