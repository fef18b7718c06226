//! Work done by the all-modes forward kinematics on random generic robots: steps per path
//! and time per instance on one thread and on rayon's pool (for profiling, e.g. under
//! callgrind).
//!
//! ```text
//! cargo run --release -p stewart-kinematics --example assembly_profile -- [INSTANCES]
//! ```
//!
//! The instances are those of the `fk_all` benchmark (same seeds and distributions). Each
//! is solved on the calling thread (`parallel: false`), then on rayon's pool; the paths of the first homotopy
//! run are then tracked once more one by one to count their steps.

#[path = "../benches/support/instances.rs"]
mod instances;

use instances::instances;
use std::hint::black_box;
use std::time::Instant;
use stewart_kinematics::assembly::path::ParameterPath;
use stewart_kinematics::assembly::start::StartSystem;
use stewart_kinematics::assembly::tracker::{track, PathEnd};
use stewart_kinematics::assembly::{gamma, solve_all, target_params, AllOptions};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(32);
    let set = instances(n);
    let mut opts = AllOptions {
        parallel: false,
        ..AllOptions::default()
    };
    if let Some(v) = std::env::args().nth(2).and_then(|s| s.parse().ok()) {
        opts.tracking.predictor_tolerance = v;
    }
    if let Some(v) = std::env::args().nth(3).and_then(|s| s.parse().ok()) {
        opts.tracking.max_step = v;
    }
    let mut attempts = 0;
    let mut real = 0;
    let mut run = |opts: &AllOptions| {
        let clock = Instant::now();
        for (base, platform, lengths) in &set {
            let all = black_box(solve_all(base, platform, lengths, opts).expect("valid instance"));
            assert_eq!(
                all.finite_solutions, 40,
                "a generic instance has 40 solutions"
            );
            attempts += all.attempts;
            real += all.real.len();
        }
        clock.elapsed().as_secs_f64() / n as f64
    };
    let per_instance = run(&opts);
    let pooled = run(&AllOptions {
        parallel: true,
        ..opts
    });
    let (attempts, real) = (attempts / 2, real / 2);
    let start = StartSystem::builtin();
    let (mut steps, mut paths, mut most) = (0usize, 0usize, 0usize);
    for inst in &set {
        let path = ParameterPath::new(
            &start.params,
            &target_params(&inst.0, &inst.1, &inst.2).expect("valid instance"),
            gamma(opts.gamma_seed, 0),
        );
        for x in &start.solutions {
            if let PathEnd::Finite { steps: s, .. } = track(&path, &start.patch, x, &opts.tracking)
            {
                steps += s;
                paths += 1;
                most = most.max(s);
            }
        }
    }
    println!("instances            {n}");
    println!(
        "time per instance    {:.3} ms (one thread), {:.3} ms (rayon pool, {} threads)",
        per_instance * 1e3,
        pooled * 1e3,
        rayon::current_num_threads()
    );
    println!(
        "homotopy runs        {:.3} per instance",
        attempts as f64 / n as f64
    );
    println!(
        "real modes           {:.2} per instance",
        real as f64 / n as f64
    );
    println!(
        "steps per path       {:.2} (longest {most})",
        steps as f64 / paths as f64
    );
}
