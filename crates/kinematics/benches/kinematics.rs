//! Criterion benches of inverse kinematics and both forward-kinematics formulations on the built-in
//! climbing robot, over a fixed seeded set of workspace poses.

use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, rows, sample, Isometry3};

fn poses(n: usize) -> Vec<Isometry3<f64>> {
    let g = builtin_cpr();
    let bx = sample::PoseBox::for_geometry(&g);
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    (0..n)
        .map(|_| sample::workspace_pose(&g, &bx, &mut rng).unwrap())
        .collect()
}

/// Rows of the IK batch.
const BATCH: usize = 1_000_000;

/// `n` rows `[x, y, z, qw, qx, qy, qz]` cycling through `ps`.
fn pose_rows(ps: &[Isometry3<f64>], n: usize) -> Vec<f64> {
    ps.iter()
        .cycle()
        .take(n)
        .flat_map(rows::quaternion_row)
        .collect()
}

/// Size of the pose set, a power of two so that cycling through it costs a mask, not a
/// division, inside the timed loop.
const SET: usize = 256;

fn bench(c: &mut Criterion) {
    let g = builtin_cpr();
    let ps = poses(SET);
    let ls: Vec<[f64; 6]> = ps.iter().map(|p| leg_lengths(&g, p)).collect();
    let warm: Vec<Isometry3<f64>> = ps.iter().map(|p| sample::nudged(p, 1e-3, 1e-3)).collect();
    let opts = fk::NewtonOptions::default();
    let home = g.home_pose();
    let mut k = 0usize;
    c.bench_function("ik", |b| {
        b.iter(|| {
            k = (k + 1) & (SET - 1);
            black_box(leg_lengths(&g, black_box(&ps[k])))
        })
    });
    // The batch: 10^6 pose rows in memory (the set tiled), lengths and limit mask written
    // into arrays allocated once, in parallel blocks; time per row = time / 10^6.
    let rows = pose_rows(&ps, BATCH);
    let mut lengths = vec![0.0; 6 * BATCH];
    let mut within = vec![false; BATCH];
    let mut group = c.benchmark_group("ik_batch");
    group.sample_size(20);
    group.throughput(criterion::Throughput::Elements(BATCH as u64));
    group.bench_function("quaternion_rows_1e6", |b| {
        b.iter(|| {
            rows::ik_batch(
                &g,
                rows::PoseLayout::Quaternion,
                black_box(&rows),
                &mut lengths,
                &mut within,
            )
            .unwrap()
        })
    });
    group.finish();
    c.bench_function("fk_newton_warm", |b| {
        b.iter(|| {
            k = (k + 1) & (SET - 1);
            black_box(fk::newton(&g, black_box(&ls[k]), black_box(&warm[k]), &opts).unwrap())
        })
    });
    let model = fk::ConstraintFk::new(&g).unwrap();
    c.bench_function("fk_constraints_warm", |b| {
        b.iter(|| {
            k = (k + 1) & (SET - 1);
            black_box(
                model
                    .solve(black_box(&ls[k]), black_box(&warm[k]), &opts)
                    .unwrap(),
            )
        })
    });
    // A block of a batch: 1,024 rows along a smooth path, solved as one warm-started
    // sequence row by row (`fk::newton`) and as `fk::solve_block` does (four sequences,
    // four rows at a time through `fk::newton4`); time per block.
    let path: Vec<fk::BatchRow> = (0..1024)
        .map(|k| fk::BatchRow {
            lengths: leg_lengths(&g, &sample::smooth_path(&g, k as f64 * 1e-3)),
            guess: None,
        })
        .collect();
    let mut out = Vec::with_capacity(path.len());
    let mut group = c.benchmark_group("fk_block");
    group.throughput(criterion::Throughput::Elements(path.len() as u64));
    group.bench_function("warm_sequence_1024", |b| {
        b.iter(|| {
            let mut w = fk::WarmStart::new(&g, home);
            out.clear();
            for r in black_box(&path) {
                out.push(w.solve(None, |p| fk::newton(&g, &r.lengths, p, &opts)));
            }
            black_box(&out);
        })
    });
    group.bench_function("solve_block_1024", |b| {
        b.iter(|| {
            let newton = fk::BlockSolver::Newton(opts);
            fk::solve_block(&g, &home, black_box(&path), newton, &mut out);
            black_box(&out);
        })
    });
    group.finish();
    c.bench_function("fk_newton_cold", |b| {
        b.iter(|| {
            k = (k + 1) & (SET - 1);
            black_box(fk::newton(&g, black_box(&ls[k]), black_box(&home), &opts).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
