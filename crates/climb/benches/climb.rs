//! Speed of the climb simulator: a whole 15 m palm climb, and its inner parts.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Vector2};
use std::hint::black_box;
use stewart_climb::clearance::ring_clearance;
use stewart_climb::correction::circle_through;
use stewart_climb::structure::{PalmParams, Structure};
use stewart_climb::{climb, ClimbConfig, Robot};

fn bench(c: &mut Criterion) {
    let palm = Structure::palm(&PalmParams::default()).unwrap();
    let robot = Robot::builtin();
    let quiet = ClimbConfig {
        record: false,
        ..ClimbConfig::default()
    };
    let mut g = c.benchmark_group("climb");
    g.sample_size(10);
    g.bench_function("palm_15m", |b| {
        b.iter(|| climb(black_box(&palm), &robot, &quiet).unwrap())
    });
    g.bench_function("palm_15m_recorded", |b| {
        b.iter(|| climb(black_box(&palm), &robot, &ClimbConfig::default()).unwrap())
    });
    g.bench_function("build_default_palm", |b| {
        b.iter(|| Structure::palm(black_box(&PalmParams::default())).unwrap())
    });
    g.finish();

    let ring = palm.frame_at(palm.param_at(7.0)) * Isometry3::translation(0.004, -0.003, 0.0);
    let hint = palm.param_at(7.0);
    c.bench_function("ring_clearance", |b| {
        b.iter(|| ring_clearance(&palm, black_box(&ring), &robot.ring, hint))
    });
    c.bench_function("ranger_reading", |b| {
        b.iter(|| {
            stewart_climb::sensor::true_range(&palm, black_box(&ring), &robot.rangers, 1, 0.6, hint)
        })
    });
    // The controller's own work for one step (seed steps 1–5): forward kinematics of the
    // encoder lengths, the correction (eq. 5), the prediction, the inverse kinematics and
    // the singularity, stroke and joint checks along the move; a 0.20 m pipe, ring 2 free,
    // readings of a ring 3 mm off the axis. `planner_step` is the default (the legs'
    // test; what `stewart climb serve` runs, the φ_q condition being left to the log),
    // `planner_step_phi_q` step 5 with the paper's `φ_q` along the move.
    let pipe = Structure::straight(6.0, 0.2).unwrap();
    for (name, singularity) in [
        ("planner_step", stewart_climb::config::Singularity::Legs),
        (
            "planner_step_phi_q",
            stewart_climb::config::Singularity::PhiQ,
        ),
    ] {
        let cfg = ClimbConfig {
            singularity,
            ..ClimbConfig::default()
        };
        let sim = stewart_climb::SimRobot::install(&pipe, &robot, &cfg).unwrap();
        let setup = sim.hello().setup().unwrap();
        let encoders = sim.lengths();
        use stewart_climb::sensor::Echo;
        let clamped = [Echo::Range(0.16); 3];
        let moving = [Echo::Range(0.163), Echo::Range(0.1585), Echo::Range(0.1585)];
        let mut planner = stewart_climb::planner::Planner::for_setup(&setup).unwrap();
        c.bench_function(name, |b| {
            b.iter(|| {
                planner.begin_semicycle(stewart_climb::rings::Ring::Two, &clamped);
                let estimate = planner.estimate(black_box(&encoders)).unwrap();
                black_box(planner.plan(&estimate, black_box(&moving), 1.0, 0.0))
            })
        });
    }
    let (p1, p2, p3) = (
        Vector2::new(0.0, 0.2),
        Vector2::new(-0.17, -0.1),
        Vector2::new(0.18, -0.09),
    );
    c.bench_function("correction_circle", |b| {
        b.iter(|| circle_through(black_box(&p1), &p2, &p3))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
