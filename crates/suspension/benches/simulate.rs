//! Speed of the suspension simulation: one control period (one RK4 step, four
//! evaluations of the 14-body dynamics) with heavy and with massless legs, and a 10 s run
//! of the reference scenario. 600 s of simulated time at the 200 Hz control rate is
//! 120 000 steps.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use stewart_suspension::body::BodyState;
use stewart_suspension::config::ControllerKind;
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

fn run(c: &mut Criterion) {
    let sys = common::system(&common::reference());
    let opts = RunOptions {
        controller: ControllerKind::PdPredict,
        duration: 10.0,
        seed: 1,
        settle: 0.0,
    };
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    g.bench_function("fast-feed 10 s pd-predict", |b| {
        b.iter(|| simulate(&sys, &opts, &mut |_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, steps, run);
criterion_main!(benches);
