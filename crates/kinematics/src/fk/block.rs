//! A block of a batch: rows solved as [`LANES`] warm-started sequences side by side.

use super::lanes::{newton4_in, Workspace4, LANES};
use super::{newton, FkError, FkSolution, NewtonOptions, WarmStart};
use crate::Geometry;
use nalgebra::Isometry3;

/// One row of a batch: six leg lengths and, optionally, a guess of its own.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatchRow {
    /// `l1..l6`, m.
    pub lengths: [f64; 6],
    /// The row's own guess (else the warm start's).
    pub guess: Option<Isometry3<f64>>,
}

/// A solve of one row from a guess: `(lengths, guess) → solution`; `Sync`, so that one
/// [`BlockSolver`] serves the blocks of every thread.
pub type RowSolve<'a> =
    dyn Fn(&[f64; 6], &Isometry3<f64>) -> Result<FkSolution, FkError> + Sync + 'a;

/// How the rows of a block are solved.
#[derive(Clone, Copy)]
pub enum BlockSolver<'a> {
    /// [`newton`], four rows at a time ([`super::newton4`]): the same results, bit for bit.
    Newton(NewtonOptions),
    /// Any other solve of one row from a guess (the constraint formulation), row by row.
    Each(&'a RowSolve<'a>),
}

/// Rows of a warm-started sequence of a block: a new sequence begins every `RUN` rows
/// from the block's start (the batches' blocks of 1,024 rows are four of them).
pub const RUN: usize = 256;

/// The warm-started sequences of a block of `n` rows, [`LANES`] at a time: group `m`
/// holds the runs of [`RUN`] consecutive rows from row `m · LANES · RUN` (the last runs
/// shorter or empty). A block of at most [`RUN`] rows is one sequence.
pub fn sequences(n: usize, group: usize) -> [std::ops::Range<usize>; LANES] {
    let base = group * LANES * RUN;
    std::array::from_fn(|j| (base + j * RUN).min(n)..(base + (j + 1) * RUN).min(n))
}

/// Solves a block of a batch into `out` (cleared first; `out[i]` is row `i`'s result).
///
/// The block is cut into runs of [`RUN`] consecutive rows ([`sequences`]), each one
/// warm-started sequence ([`WarmStart`]) whose first row starts from `first_guess`;
/// [`LANES`] runs advance together, their rows' first attempts solved at once by
/// [`super::newton4`]. The results depend only on the rows and `first_guess`, not on how many
/// blocks run at once or where. Allocation-free once `out` has grown to the block's size.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, fk, leg_lengths, sample};
/// let g = builtin_cpr();
/// let rows: Vec<fk::BatchRow> = (0..100)
///     .map(|k| fk::BatchRow {
///         lengths: leg_lengths(&g, &sample::smooth_path(&g, k as f64 * 1e-3)),
///         guess: None,
///     })
///     .collect();
/// let mut out = Vec::new();
/// let newton = fk::BlockSolver::Newton(fk::NewtonOptions::default());
/// fk::solve_block(&g, &g.home_pose(), &rows, newton, &mut out);
/// assert!(out.iter().all(|r| r.as_ref().is_ok_and(|s| s.residual <= 1e-12)));
/// ```
pub fn solve_block(
    g: &Geometry,
    first_guess: &Isometry3<f64>,
    rows: &[BatchRow],
    solver: BlockSolver,
    out: &mut Vec<Result<FkSolution, FkError>>,
) {
    // Every row's result is written below, so rows left from an earlier call are only
    // overwritten (not cleared and refilled first: 80 bytes a row).
    out.truncate(rows.len());
    out.resize(rows.len(), Err(FkError::InvalidGuess));
    // One start cloned: `WarmStart::new` finds the home pose by bisection.
    let start = WarmStart::new(g, *first_guess);
    let mut work = Workspace4::new(g);
    for group in 0..rows.len().div_ceil(LANES * RUN) {
        let runs = sequences(rows.len(), group);
        let mut warm: [WarmStart; LANES] = std::array::from_fn(|_| start.clone());
        solve_runs(g, rows, &runs, &mut warm, solver, &mut work, out);
    }
}

/// Advances the sequences `runs` of `rows` together, each with its warm start.
fn solve_runs(
    g: &Geometry,
    rows: &[BatchRow],
    runs: &[std::ops::Range<usize>; LANES],
    warm: &mut [WarmStart; LANES],
    solver: BlockSolver,
    work: &mut Workspace4,
    out: &mut [Result<FkSolution, FkError>],
) {
    for k in 0..runs[0].len() {
        let index: [Option<usize>; LANES] =
            std::array::from_fn(|j| Some(runs[j].start + k).filter(|&i| i < runs[j].end));
        let attempt = std::array::from_fn::<_, LANES, _>(|j| {
            index[j].map(|i| warm[j].attempt(rows[i].guess.as_ref()))
        });
        match solver {
            BlockSolver::Newton(opts) => {
                let lanes = std::array::from_fn(|j| match (index[j], &attempt[j]) {
                    (Some(i), Some(a)) => Some((&rows[i].lengths, &a.guess)),
                    _ => None,
                });
                // What `newton4` returns, lane by lane, without building its array.
                let lane = newton4_in(work, lanes, &opts);
                for (j, lane) in lane.into_iter().enumerate() {
                    if let (Some(i), Some(a)) = (index[j], &attempt[j]) {
                        let l = &rows[i].lengths;
                        let first = lane.result(g, l, &a.guess, &opts);
                        out[i] = warm[j].record(a, first, |guess| newton(g, l, guess, &opts));
                    }
                }
            }
            BlockSolver::Each(solve) => {
                for j in 0..LANES {
                    if let (Some(i), Some(a)) = (index[j], &attempt[j]) {
                        let l = &rows[i].lengths;
                        let first = solve(l, &a.guess);
                        out[i] = warm[j].record(a, first, |guess| solve(l, guess));
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{builtin_cpr, leg_lengths, sample};

    #[test]
    fn a_block_is_cut_into_runs_of_256_rows() {
        assert_eq!(sequences(1024, 0), [0..256, 256..512, 512..768, 768..1024]);
        assert_eq!(sequences(300, 0), [0..256, 256..300, 300..300, 300..300]);
        assert_eq!(sequences(256, 0), [0..256, 256..256, 256..256, 256..256]);
        assert_eq!(sequences(3, 0), [0..3, 3..3, 3..3, 3..3]);
        assert_eq!(sequences(0, 0), [0..0, 0..0, 0..0, 0..0]);
        assert_eq!(
            sequences(1100, 1),
            [1024..1100, 1100..1100, 1100..1100, 1100..1100]
        );
        for n in [0usize, 1, 255, 256, 257, 1023, 1024, 1025, 3000] {
            let runs: Vec<_> = (0..n.div_ceil(LANES * RUN))
                .flat_map(|m| sequences(n, m))
                .collect();
            assert!(runs.windows(2).all(|w| w[0].end == w[1].start), "{n}");
            assert_eq!(runs.first().map_or(0, |r| r.start), 0);
            assert_eq!(runs.last().map_or(0, |r| r.end), n);
            assert!(runs.iter().all(|r| r.len() <= RUN));
        }
    }

    /// The rows of a smooth path, with a jump, a bad row, an unreachable row and rows of
    /// their own guesses in it.
    fn rows() -> Vec<BatchRow> {
        let g = builtin_cpr();
        let mut rows: Vec<BatchRow> = (0..1300)
            .map(|k| BatchRow {
                lengths: leg_lengths(&g, &sample::smooth_path(&g, k as f64 * 1e-3)),
                guess: None,
            })
            .collect();
        rows[100].lengths = leg_lengths(&g, &sample::smooth_path(&g, 40.0));
        rows[300].lengths[2] = f64::NAN;
        rows[301].lengths = [0.01, 3.0, 0.01, 3.0, 0.01, 3.0];
        rows[600].guess = Some(sample::smooth_path(&g, 0.6));
        rows[601].guess = Some(Isometry3::translation(f64::NAN, 0.0, 0.0));
        rows
    }

    #[test]
    fn each_run_is_the_warm_start_of_its_rows_bit_for_bit() {
        let g = builtin_cpr();
        let opts = NewtonOptions::default();
        let rows = rows();
        let mut out = Vec::new();
        solve_block(
            &g,
            &g.home_pose(),
            &rows,
            BlockSolver::Newton(opts),
            &mut out,
        );
        assert_eq!(out.len(), rows.len());
        for run in (0..rows.len()).step_by(RUN) {
            let mut warm = WarmStart::new(&g, g.home_pose());
            for i in run..(run + RUN).min(rows.len()) {
                let r = &rows[i];
                let want = warm.solve(r.guess.as_ref(), |p| newton(&g, &r.lengths, p, &opts));
                // By their debug text: every bit, NaN equal to NaN.
                assert_eq!(format!("{:?}", out[i]), format!("{want:?}"), "row {i}");
            }
        }
        assert!(out[300].is_err() && out[301].is_err());
        assert_eq!(out.iter().filter(|r| r.is_err()).count(), 2);
        // Into a vector that holds another block's results (longer, and shorter), every
        // row is this block's.
        let first = out.clone();
        let other: Vec<BatchRow> = rows.iter().rev().cloned().collect();
        let solve = |rows: &[BatchRow], out: &mut Vec<_>| {
            solve_block(&g, &g.home_pose(), rows, BlockSolver::Newton(opts), out)
        };
        for n in [rows.len(), 700, 5] {
            let mut reused = Vec::new();
            solve(&other[..n], &mut reused);
            solve(&rows, &mut reused);
            assert_eq!(format!("{reused:?}"), format!("{first:?}"), "{n}");
            solve(&rows[..300], &mut reused);
            assert_eq!(format!("{reused:?}"), format!("{:?}", &first[..300]), "{n}");
        }
    }

    #[test]
    fn the_constraint_formulation_runs_the_same_sequences() {
        let g = builtin_cpr();
        let opts = NewtonOptions::default();
        let model = super::super::ConstraintFk::new(&g).unwrap();
        let rows = &rows()[..300];
        let solve = |l: &[f64; 6], p: &Isometry3<f64>| model.solve(l, p, &opts);
        let mut out = Vec::new();
        solve_block(
            &g,
            &g.home_pose(),
            rows,
            BlockSolver::Each(&solve),
            &mut out,
        );
        for run in (0..rows.len()).step_by(RUN) {
            let mut warm = WarmStart::new(&g, g.home_pose());
            for i in run..(run + RUN).min(rows.len()) {
                let r = &rows[i];
                let want = warm.solve(r.guess.as_ref(), |p| solve(&r.lengths, p));
                assert_eq!(format!("{:?}", out[i]), format!("{want:?}"), "row {i}");
            }
        }
        let mut newton = Vec::new();
        solve_block(
            &g,
            &g.home_pose(),
            rows,
            BlockSolver::Newton(opts),
            &mut newton,
        );
        for (a, b) in out.iter().zip(&newton) {
            let (a, b) = (a.as_ref().unwrap().pose, b.as_ref().unwrap().pose);
            assert!((a.translation.vector - b.translation.vector).norm() < 1e-10);
            assert!(a.rotation.angle_to(&b.rotation) < 1e-10);
        }
    }
}
