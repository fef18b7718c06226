//! The car on moving cables (`[cable_dynamics] model = "chain"`).

mod common;

use stewart_suspension::config::{CableModel, ControllerKind};
use stewart_suspension::sim::{simulate, RunOptions};

#[test]
#[ignore]
fn explore() {
    let mut s = common::reference();
    s.cable_dynamics.model = CableModel::Chain;
    s.cable_dynamics.nodes = std::env::var("NODES").ok().and_then(|v| v.parse().ok()).unwrap_or(20);
    for c in &mut s.cables {
        c.diameter = if c.mass_per_length > 10.0 { 0.056 } else { 0.016 };
    }
    let t0 = std::time::Instant::now();
    let sys = common::system(&s);
    println!("build {:?}", t0.elapsed());
    println!("qs modes {:?}", sys.modes.frequencies);
    let c = sys.chains.as_ref().unwrap();
    for i in 0..c.modes.frequencies.len() {
        println!("{:2} {:.4} Hz share {:.3} zeta {:.4}", i, c.modes.frequencies[i], c.modes.cabin_share[i], c.modes.damping[i]);
    }
    println!("design qs {:?} chain {:?}", sys.design.car.translation.vector, c.design.car.translation.vector);
    let dur: f64 = std::env::var("DUR").ok().and_then(|v| v.parse().ok()).unwrap_or(20.0);
    let t0 = std::time::Instant::now();
    let run = simulate(&sys, &RunOptions { controller: ControllerKind::None, duration: dur, seed: 1, settle: 0.0 }, &mut |_| {}).unwrap();
    println!("run {:?}: {:?} drift {:?} tmin {}", t0.elapsed(), run.summary.base, run.summary.energy_drift_relative, run.summary.min_cable_tension_n);
}
