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

#[path = "support/instances.rs"]
mod instances;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use instances::instances;
use std::hint::black_box;
use stewart_kinematics::assembly::{published::dietmaier, solve_all, AllOptions};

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
