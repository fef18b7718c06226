//! `stewart bench`: times the library on a fixed seeded set of poses.
//!
//! Each figure is the median of five timed passes over the set (after one untimed pass
//! that warms the caches and the thread pool), a pass being the mean over many calls of the
//! same library functions the commands use, timed around the calls alone. Criterion benches (`cargo bench`) give the same figures
//! with confidence intervals.

use crate::error::{CliError, CliResult};
use crate::output::{self, json_string};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;
use stewart_kinematics::{
    assembly, builtin_cpr, fk, leg_lengths, rows, sample, Geometry, Isometry3, Vector3,
};

/// Arguments of `stewart bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Number of poses in the seeded set.
    #[arg(long, default_value_t = 2000)]
    poses: usize,
    /// Seed of the pose set.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct BenchOutput {
    poses: usize,
    ik_ns: f64,
    ik_batch_rows: usize,
    ik_batch_ns: f64,
    fk_newton_warm_ns: f64,
    /// The same warm solves four rows at a time (`fk::newton4`), per row.
    fk_newton4_warm_ns: f64,
    fk_newton_cold_ns: f64,
    fk_constraints_us: f64,
    fk_all_ms: f64,
}

/// Runs `stewart bench`.
pub fn run(args: &BenchArgs) -> CliResult {
    if args.poses == 0 || args.poses > 1_000_000 {
        return Err(CliError::input(format!(
            "--poses {} must lie between 1 and 1000000",
            args.poses
        )));
    }
    let g = builtin_cpr();
    let bx = sample::PoseBox::for_geometry(&g);
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let poses: Vec<Isometry3<f64>> = (0..args.poses)
        .map(|_| {
            sample::workspace_pose(&g, &bx, &mut rng)
                .ok_or_else(|| CliError::compute("cannot sample the workspace"))
        })
        .collect::<CliResult<_>>()?;
    let lengths: Vec<[f64; 6]> = poses.iter().map(|p| leg_lengths(&g, p)).collect();
    // Warm guesses 1 mm and 1 mrad away from the truth.
    let warm: Vec<Isometry3<f64>> = poses
        .iter()
        .map(|p| sample::nudged(p, 1e-3, 1e-3))
        .collect();
    let opts = fk::NewtonOptions::default();
    let home = g.home_pose();

    let reps = (200_000 / args.poses).max(1);
    let ik_ns = median_pass(|| {
        time_per_item(reps * 4, &poses, |p| {
            black_box(leg_lengths(&g, black_box(p)));
        })
    });
    // The batch: `IK_BATCH_ROWS` pose rows in memory, in the layout of a numpy `(N, 7)`
    // array, through the library's batch (checks, lengths, limit mask; parallel blocks).
    let rows: Vec<f64> = poses
        .iter()
        .cycle()
        .take(IK_BATCH_ROWS)
        .flat_map(rows::quaternion_row)
        .collect();
    let mut batch_lengths = vec![0.0; 6 * IK_BATCH_ROWS];
    let mut within = vec![false; IK_BATCH_ROWS];
    let mut batch_error = None;
    let ik_batch_ns = median_pass(|| {
        let start = Instant::now();
        if let Err(e) = rows::ik_batch(
            &g,
            rows::PoseLayout::Quaternion,
            black_box(&rows),
            &mut batch_lengths,
            &mut within,
        ) {
            batch_error = Some(e);
        }
        start.elapsed().as_nanos() as f64 / IK_BATCH_ROWS as f64
    });
    if let Some(e) = batch_error {
        return Err(CliError::compute(format!("the IK batch failed: {e}")));
    }
    drop((rows, batch_lengths, within));
    let mut failed = 0usize;
    let fk_newton_warm_ns = median_pass(|| {
        time_per_item_zip(reps, &lengths, &warm, |l, w| {
            if fk::newton(&g, black_box(l), black_box(w), &opts).is_err() {
                failed += 1;
            }
        })
    });
    let fk_newton4_warm_ns = median_pass(|| {
        let start = Instant::now();
        for _ in 0..reps {
            for (l, w) in lengths.chunks(fk::LANES).zip(warm.chunks(fk::LANES)) {
                let lanes = std::array::from_fn(|k| l.get(k).zip(w.get(k)));
                for r in fk::newton4(&g, black_box(lanes), &opts)
                    .into_iter()
                    .flatten()
                {
                    if r.is_err() {
                        failed += 1;
                    }
                }
            }
        }
        start.elapsed().as_nanos() as f64 / (reps * lengths.len()) as f64
    });
    let fk_newton_cold_ns = median_pass(|| {
        time_per_item_zip(reps.div_ceil(4), &lengths, &poses, |l, _| {
            if fk::newton(&g, black_box(l), black_box(&home), &opts).is_err() {
                failed += 1;
            }
        })
    });
    if failed > 0 {
        return Err(CliError::compute(format!(
            "{failed} forward-kinematics solves failed during the benchmark"
        )));
    }
    let model = fk::ConstraintFk::new(&g).map_err(|e| CliError::compute(e.to_string()))?;
    let fk_constraints_us = 1e-3
        * median_pass(|| {
            time_per_item_zip(1, &lengths, &warm, |l, w| {
                if model.solve(black_box(l), black_box(w), &opts).is_err() {
                    failed += 1;
                }
            })
        });
    if failed > 0 {
        return Err(CliError::compute(format!(
            "{failed} constraint-formulation solves failed during the benchmark"
        )));
    }
    // Every assembly mode: timed on a generic geometry (the built-in robot's two equal
    // rings are a special case with fewer than 40 finite solutions), the same seeded
    // joints perturbed off the rings' symmetry.
    let generic = generic_geometry(&g, &mut rng)?;
    let all_opts = assembly::AllOptions::default();
    let all_lengths: Vec<[f64; 6]> = poses
        .iter()
        .take(50)
        .map(|p| leg_lengths(&generic, p))
        .collect();
    let fk_all_ms = 1e-6
        * median_pass(|| {
            time_per_item(1, &all_lengths, |l| {
                match assembly::solve_all(
                    generic.base(),
                    generic.platform(),
                    black_box(l),
                    &all_opts,
                ) {
                    Ok(s) if s.finite_solutions == 40 => {}
                    _ => failed += 1,
                }
            })
        });
    if failed > 0 {
        return Err(CliError::compute(format!(
            "{failed} of {} all-modes solves did not find 40 solutions",
            all_lengths.len()
        )));
    }
    let out = BenchOutput {
        poses: args.poses,
        ik_ns,
        ik_batch_rows: IK_BATCH_ROWS,
        ik_batch_ns,
        fk_newton_warm_ns,
        fk_newton4_warm_ns,
        fk_newton_cold_ns,
        fk_constraints_us,
        fk_all_ms,
    };
    if args.json {
        output::print(&json_string(&out)?)
    } else {
        output::print(&format!(
            "built-in robot, {} seeded poses (seed {})\n\
             ik                      {:>10.1} ns\n\
             ik batch, 10^6 rows     {:>10.1} ns per row\n\
             fk newton, warm start   {:>10.1} ns\n\
             fk newton, 4 at a time  {:>10.1} ns per row\n\
             fk newton, cold (home)  {:>10.1} ns\n\
             fk constraints (eq. 4)  {:>10.2} us\n\
             fk all assembly modes   {:>10.3} ms\n",
            args.poses,
            args.seed,
            out.ik_ns,
            out.ik_batch_ns,
            out.fk_newton_warm_ns,
            out.fk_newton4_warm_ns,
            out.fk_newton_cold_ns,
            out.fk_constraints_us,
            out.fk_all_ms
        ))
    }
}

/// The built-in robot's joints moved randomly by up to 10 % of the ring radius in every
/// direction: a generic 6-6 geometry near it.
fn generic_geometry(g: &Geometry, rng: &mut ChaCha8Rng) -> CliResult<Geometry> {
    use rand::Rng;
    let r = g.characteristic_length();
    let mut jitter = |p: &Vector3<f64>| {
        p + Vector3::new(
            rng.random_range(-0.1..0.1),
            rng.random_range(-0.1..0.1),
            rng.random_range(-0.1..0.1),
        ) * r
    };
    let base = g.base().map(|p| jitter(&p));
    let platform = g.platform().map(|p| jitter(&p));
    Geometry::new(base, platform, g.limits()).map_err(|e| CliError::compute(e.to_string()))
}

/// Rows of the IK batch figure (`ik_batch_ns`): the seeded set tiled.
const IK_BATCH_ROWS: usize = 1_000_000;

/// Timed passes per figure.
const PASSES: usize = 5;

/// The median of [`PASSES`] runs of `pass` (each returning a time per item), after one
/// untimed run: robust to a pass slowed by something else on the machine.
fn median_pass(mut pass: impl FnMut() -> f64) -> f64 {
    pass();
    let mut t: [f64; PASSES] = std::array::from_fn(|_| pass());
    t.sort_by(f64::total_cmp);
    t[PASSES / 2]
}

fn time_per_item<T>(reps: usize, items: &[T], mut f: impl FnMut(&T)) -> f64 {
    let start = Instant::now();
    for _ in 0..reps {
        for it in items {
            f(it);
        }
    }
    start.elapsed().as_nanos() as f64 / (reps * items.len()) as f64
}

fn time_per_item_zip<A, B>(reps: usize, a: &[A], b: &[B], mut f: impl FnMut(&A, &B)) -> f64 {
    let start = Instant::now();
    for _ in 0..reps {
        for (x, y) in a.iter().zip(b) {
            f(x, y);
        }
    }
    start.elapsed().as_nanos() as f64 / (reps * a.len()) as f64
}
