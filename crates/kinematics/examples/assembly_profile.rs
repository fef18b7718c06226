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

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Instant;
use stewart_kinematics::assembly::path::ParameterPath;
use stewart_kinematics::assembly::start::StartSystem;
use stewart_kinematics::assembly::study::Params;
use stewart_kinematics::assembly::tracker::{track, PathEnd};
use stewart_kinematics::assembly::{gamma, solve_all, AllOptions};

type Instance = ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]);

/// The `fk_all` benchmark's instances.
fn instances(n: usize) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut disc = |r: f64| loop {
        let (x, y) = (rng.random_range(-r..r), rng.random_range(-r..r));
        if x * x + y * y <= r * r {
            break Vector3::new(x, y, rng.random_range(-0.2..0.2));
        }
    };
    let mut rings = Vec::with_capacity(n);
    for _ in 0..n {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(1.0));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(0.7));
        rings.push((base, platform));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    rings
        .into_iter()
        .map(|(base, platform)| {
            let t = Vector3::new(
                rng.random_range(-0.2..0.2),
                rng.random_range(-0.2..0.2),
                rng.random_range(0.5..1.0),
            );
            let r = Vector3::new(
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
            );
            let pose = Isometry3::new(t, r);
            let lengths = std::array::from_fn(|i| {
                (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm()
            });
            (base, platform, lengths)
        })
        .collect()
}

/// Centre and scale like the solver does, so that the step counts are those it sees.
fn scaled_params(inst: &Instance) -> Params {
    let (base, platform, lengths) = inst;
    let ca = base.iter().fold(Vector3::zeros(), |s, p| s + p) / 6.0;
    let cb = platform.iter().fold(Vector3::zeros(), |s, p| s + p) / 6.0;
    let a = base.map(|v| v - ca);
    let b = platform.map(|v| v - cb);
    let scale = a
        .iter()
        .chain(b.iter())
        .map(|v| v.norm())
        .chain(lengths.iter().copied())
        .fold(0.0, f64::max);
    Params::from_real(
        &a.map(|v| v / scale),
        &b.map(|v| v / scale),
        &lengths.map(|l| l / scale),
    )
}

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
            &scaled_params(inst),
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
