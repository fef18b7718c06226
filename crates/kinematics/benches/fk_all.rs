//! Criterion benchmarks of the all-modes forward kinematics (`assembly::solve_all`).
//!
//! ```text
//! cargo bench -p stewart-kinematics --bench fk_all
//! ```
//!
//! The instances are random general 6-6 robots (joints in discs of radius 1 m and 0.7 m,
//! ±0.2 m out of plane) with a random pose above the base, drawn from a fixed seed; each
//! iteration solves one instance completely (40 paths, polish of every real mode).
#![cfg_attr(test, allow(dead_code))]

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use stewart_kinematics::assembly::{published::dietmaier, solve_all, AllOptions};

type Instance = ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]);

fn instances(n: usize) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut disc = |r: f64| loop {
        let (x, y) = (rng.random_range(-r..r), rng.random_range(-r..r));
        if x * x + y * y <= r * r {
            break Vector3::new(x, y, rng.random_range(-0.2..0.2));
        }
    };
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(1.0));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(0.7));
        out.push((base, platform));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    out.into_iter()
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

fn bench(c: &mut Criterion) {
    let set = instances(32);
    for (name, parallel) in [
        ("fk_all_random_parallel", true),
        ("fk_all_random_sequential", false),
    ] {
        let opts = AllOptions {
            parallel,
            ..AllOptions::default()
        };
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter_batched(
                || {
                    k = (k + 1) % set.len();
                    set[k]
                },
                |(base, platform, lengths)| {
                    black_box(solve_all(&base, &platform, &lengths, &opts).unwrap())
                },
                BatchSize::SmallInput,
            )
        });
    }
    let (base, platform, lengths) = dietmaier();
    c.bench_function("fk_all_dietmaier_40_real", |b| {
        b.iter(|| black_box(solve_all(&base, &platform, &lengths, &AllOptions::default()).unwrap()))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench
}
criterion_main!(benches);
