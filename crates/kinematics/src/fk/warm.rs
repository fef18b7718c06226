//! Warm-started sequences of solves: the guess of each row predicted from the rows before.

use super::FkSolution;
use crate::Geometry;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Largest step between the solutions of two consecutive rows, in characteristic lengths
/// of ring 2 ([`Geometry::characteristic_length`]; see [`WarmStart`] for the measure),
/// for which the next row's guess is extrapolated from them.
pub const PREDICT_MAX_STEP: f64 = 0.1;
/// Smallest such step, in the same unit: below it the rows repeat (to rounding) and the
/// last solution is the guess.
pub const PREDICT_MIN_STEP: f64 = 1e-9;

/// The guesses of a warm-started sequence of forward-kinematics solves (a batch of rows
/// in their order), and their fallbacks.
///
/// A row is solved from, in turn, until one attempt converges:
///
/// 1. its own guess, when it has one;
/// 2. else, when the two rows before it were solved and their solutions `x₋₂`, `x₋₁` are
///    a step `s` apart with [`PREDICT_MIN_STEP`] `· L < s ≤` [`PREDICT_MAX_STEP`] `· L`,
///    the linear extrapolation `x₋₁ + (x₋₁ − x₋₂)`: position `2 t₋₁ − t₋₂`, rotation
///    `(R₋₁ R₋₂ᵀ) R₋₁`. Its result is kept only when it lies within `s / 2` of the
///    prediction (on a smooth sequence it lies within `O(s²)`); else (a jump in the
///    lengths, a stop, a turn, another branch) the attempt is dropped;
/// 3. the solution of the row before (or the sequence's first guess for its first row);
/// 4. the home pose, when it differs from the guess of the attempt before.
///
/// Without step 2 this is the plain warm start, each row from the solution of the row
/// before: the prediction only adds an attempt, so a row that converged without it
/// converges with it. On smooth sequences the prediction's error is of the second order
/// in the step and a row typically converges in one Newton iteration instead of two.
///
/// Distances between poses are `√(|t − t'|² + (L · 2 |q − q'|)²)` (`q` and `q'` unit
/// quaternions of the same hemisphere; `2 |q − q'|` is within 1 % of the angle between
/// the rotations below 0.5 rad), `L` the characteristic length of ring 2; they are
/// compared squared, without a square root.
#[derive(Clone, Debug)]
pub struct WarmStart {
    home: Isometry3<f64>,
    length: f64,
    /// The guess of the next row without one: the last solution, or the first guess.
    last: Isometry3<f64>,
    /// Whether `last` is the solution of the row just solved.
    last_solved: bool,
    /// The solution of the row before `last`'s, when both were solved.
    before: Option<Isometry3<f64>>,
}

/// `(2 |q − ±q'|)²`, the sign making the quaternions of the same hemisphere.
#[inline(always)]
fn rotation_distance2(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let (a, b) = (a.coords, b.coords);
    let d = if a.dot(&b) >= 0.0 { a - b } else { a + b };
    4.0 * d.norm_squared()
}

impl WarmStart {
    /// A sequence of `g` whose first row (without a guess of its own) starts from
    /// `first_guess`.
    pub fn new(g: &Geometry, first_guess: Isometry3<f64>) -> Self {
        WarmStart {
            home: g.home_pose(),
            length: g.characteristic_length(),
            last: first_guess,
            last_solved: false,
            before: None,
        }
    }

    /// The distance between two poses (see [`WarmStart`]), m.
    pub fn distance(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        self.distance2(a, b).sqrt()
    }

    /// The square of [`WarmStart::distance`], m².
    #[inline(always)]
    fn distance2(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        (a.translation.vector - b.translation.vector).norm_squared()
            + self.length * self.length * rotation_distance2(&a.rotation, &b.rotation)
    }

    /// The extrapolated guess of the next row and the square of the step it
    /// extrapolates, when the two rows before were solved and their step is within the
    /// bounds.
    pub fn prediction(&self) -> Option<(Isometry3<f64>, f64)> {
        let before = self.before.as_ref().filter(|_| self.last_solved)?;
        self.prediction_of(before, &self.last)
    }

    /// The extrapolation of the solutions `before`, `last` of two consecutive rows and
    /// the square of their step, when the step is within the bounds.
    #[inline]
    pub fn prediction_of(
        &self,
        before: &Isometry3<f64>,
        last: &Isometry3<f64>,
    ) -> Option<(Isometry3<f64>, f64)> {
        let step2 = self.distance2(last, before);
        let (lo, hi) = (
            PREDICT_MIN_STEP * self.length,
            PREDICT_MAX_STEP * self.length,
        );
        if !(step2 > lo * lo && step2 <= hi * hi) {
            return None;
        }
        let t = last.translation.vector * 2.0 - before.translation.vector;
        let q = last.rotation * before.rotation.inverse() * last.rotation;
        Some((Isometry3::from_parts(Translation3::from(t), q), step2))
    }

    /// Solves the next row with `solve` (a solve from a guess) and records its solution;
    /// `own_guess` is the row's own guess, if it has one. The error is that of the last
    /// attempt.
    pub fn solve<E>(
        &mut self,
        own_guess: Option<&Isometry3<f64>>,
        mut solve: impl FnMut(&Isometry3<f64>) -> Result<FkSolution, E>,
    ) -> Result<FkSolution, E> {
        let attempt = self.attempt(own_guess);
        let first = solve(&attempt.guess);
        self.record(&attempt, first, solve)
    }

    /// The first attempt at the next row: its own guess, else the prediction, else the
    /// last solution (steps 1–3 of [`WarmStart`]). With [`WarmStart::record`] this is
    /// [`WarmStart::solve`] in two halves, so that the first attempts of several sequences
    /// can be solved together ([`super::newton4`]).
    pub(crate) fn attempt(&self, own_guess: Option<&Isometry3<f64>>) -> Attempt {
        match own_guess {
            Some(g) => Attempt {
                guess: *g,
                predicted_step2: None,
            },
            None => match self.prediction() {
                Some((guess, step2)) => Attempt {
                    guess,
                    predicted_step2: Some(step2),
                },
                None => Attempt {
                    guess: self.last,
                    predicted_step2: None,
                },
            },
        }
    }

    /// Finishes the row begun by `attempt`, whose solve gave `first`: keeps it, or makes
    /// the later attempts with `solve`, and records the row's solution. The error is that
    /// of the last attempt. `attempt` must be this sequence's latest
    /// [`WarmStart::attempt`], with no `record` since.
    pub(crate) fn record<E>(
        &mut self,
        attempt: &Attempt,
        first: Result<FkSolution, E>,
        mut solve: impl FnMut(&Isometry3<f64>) -> Result<FkSolution, E>,
    ) -> Result<FkSolution, E> {
        let (guess, first) = match attempt.predicted_step2 {
            Some(step2) => match first {
                // Within half the step: a quarter of its square.
                Ok(s) if self.distance2(&s.pose, &attempt.guess) <= 0.25 * step2 => (None, Ok(s)),
                _ => (Some(self.last), solve(&self.last)),
            },
            None => (Some(attempt.guess), first),
        };
        let r = match guess {
            Some(guess) if first.is_err() && guess != self.home => solve(&self.home),
            _ => first,
        };
        match &r {
            Ok(s) => {
                self.before = self.last_solved.then_some(self.last);
                self.last = s.pose;
                self.last_solved = true;
            }
            Err(_) => {
                self.before = None;
                self.last_solved = false;
            }
        }
        r
    }
}

/// The first attempt at a row of a [`WarmStart`] sequence ([`WarmStart::attempt`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Attempt {
    /// The guess to solve from.
    pub(crate) guess: Isometry3<f64>,
    /// When the guess is the prediction: the square of the step it extrapolates, m².
    predicted_step2: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::{WarmStart, PREDICT_MAX_STEP};
    use crate::{builtin_cpr, fk, leg_lengths, sample, Geometry, Isometry3};

    fn opts() -> fk::NewtonOptions {
        fk::NewtonOptions::default()
    }

    /// Solves `rows` as one warm-started sequence from home; the solutions and how many
    /// attempts each took.
    fn run(g: &Geometry, rows: &[[f64; 6]]) -> Vec<(Result<fk::FkSolution, fk::FkError>, usize)> {
        let mut w = WarmStart::new(g, g.home_pose());
        rows.iter()
            .map(|l| {
                let mut attempts = 0;
                let r = w.solve(None, |guess| {
                    attempts += 1;
                    fk::newton(g, l, guess, &opts())
                });
                (r, attempts)
            })
            .collect()
    }

    /// The poses agree with a cold solve from home to 1e-10 m and reproduce the lengths to
    /// 1e-9 m.
    fn check_against_cold(g: &Geometry, rows: &[[f64; 6]], got: &[Isometry3<f64>]) {
        for (k, (l, p)) in rows.iter().zip(got).enumerate() {
            let cold = fk::newton(g, l, &g.home_pose(), &opts()).unwrap().pose;
            let w = WarmStart::new(g, g.home_pose());
            assert!(w.distance(p, &cold) < 1e-10, "row {k}");
            for (a, b) in leg_lengths(g, p).iter().zip(l) {
                assert!((a - b).abs() < 1e-9, "row {k}");
            }
        }
    }

    #[test]
    fn smooth_rows_converge_in_one_iteration_from_the_prediction() {
        let g = builtin_cpr();
        let rows: Vec<[f64; 6]> = (0..2000)
            .map(|k| leg_lengths(&g, &sample::smooth_path(&g, k as f64 * 1e-3)))
            .collect();
        let out = run(&g, &rows);
        let poses: Vec<_> = out.iter().map(|(r, _)| r.as_ref().unwrap().pose).collect();
        check_against_cold(&g, &rows, &poses);
        // From the third row on, the prediction is taken at its first attempt.
        assert!(out[2..].iter().all(|(_, a)| *a == 1));
        let one = out[2..]
            .iter()
            .filter(|(r, _)| r.as_ref().unwrap().iterations <= 1)
            .count();
        assert!(
            one * 10 >= 9 * (rows.len() - 2),
            "{one} rows in one iteration"
        );
        // And the plain warm start takes two.
        let mut guess = g.home_pose();
        let mut two = 0;
        for l in &rows[2..] {
            let s = fk::newton(&g, l, &guess, &opts()).unwrap();
            two += usize::from(s.iterations >= 2);
            guess = s.pose;
        }
        assert!(
            two * 10 >= 9 * (rows.len() - 2),
            "{two} rows in two iterations"
        );
    }

    #[test]
    fn a_jump_or_a_stop_falls_back_to_the_previous_solution_and_converges() {
        let g = builtin_cpr();
        // Smooth, then the path jumps ahead and runs back, jumps again and stops there,
        // and jumps back to its start.
        let mut times: Vec<f64> = (0..50).map(|k| k as f64 * 2e-3).collect();
        times.extend((0..50).map(|k| 3.0 - k as f64 * 2e-3));
        times.extend([2.95; 5]);
        times.push(0.0);
        let rows: Vec<[f64; 6]> = times
            .iter()
            .map(|&t| leg_lengths(&g, &sample::smooth_path(&g, t)))
            .collect();
        let out = run(&g, &rows);
        let poses: Vec<_> = out.iter().map(|(r, _)| r.as_ref().unwrap().pose).collect();
        check_against_cold(&g, &rows, &poses);
        let w = WarmStart::new(&g, g.home_pose());
        // The rows after a jump: the prediction refused, the last solution taken.
        for k in [50, 100] {
            let jump = w.distance(&poses[k], &poses[k - 1]);
            assert!(jump > 10.0 * w.distance(&poses[k - 1], &poses[k - 2]));
            assert!(w.prediction_of(&poses[k - 2], &poses[k - 1]).is_some());
            assert_eq!(
                out[k].1, 2,
                "row {k}: the prediction, then the last solution"
            );
        }
        // The first row of the stop: the prediction overshoots and is refused.
        assert_eq!(out[101].1, 2);
        // The rows repeated: no step to extrapolate, solved in no iteration.
        for (r, a) in &out[102..105] {
            assert_eq!((r.as_ref().unwrap().iterations, *a), (0, 1));
        }
        // Within the smooth runs, the prediction.
        for k in (2..50).chain(52..100) {
            assert_eq!(out[k].1, 1, "row {k}");
        }
        assert!(PREDICT_MAX_STEP * w.length > 10.0 * w.distance(&poses[1], &poses[0]));
    }

    #[test]
    fn a_failed_row_breaks_the_prediction_and_home_is_the_last_resort() {
        let g = builtin_cpr();
        let mut rows: Vec<[f64; 6]> = (0..10)
            .map(|k| leg_lengths(&g, &sample::smooth_path(&g, k as f64 * 1e-3)))
            .collect();
        rows.insert(5, [0.45, 0.85, 0.45, 0.85, 0.45, 0.85]);
        let out = run(&g, &rows);
        assert!(out[5].0.is_err());
        assert_eq!(out[5].1, 3, "prediction, last solution, home");
        // After the failure: the last solution (the row before the failed one), no
        // prediction until two rows in a row are solved again.
        assert_eq!(out[6].1, 1);
        assert_eq!(out[7].1, 1);
        let poses: Vec<_> = out
            .iter()
            .filter_map(|(r, _)| r.as_ref().ok().map(|s| s.pose))
            .collect();
        let solved: Vec<[f64; 6]> = rows
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != 5)
            .map(|(_, l)| *l)
            .collect();
        check_against_cold(&g, &solved, &poses);
    }

    #[test]
    fn a_row_of_its_own_guess_is_solved_from_it() {
        let g = builtin_cpr();
        let truth = sample::smooth_path(&g, 0.5);
        let l = leg_lengths(&g, &truth);
        let mut w = WarmStart::new(&g, g.home_pose());
        let mut seen = Vec::new();
        let s = w
            .solve(Some(&truth), |guess| {
                seen.push(*guess);
                fk::newton(&g, &l, guess, &opts())
            })
            .unwrap();
        assert_eq!(seen, [truth]);
        assert_eq!(s.iterations, 0);
    }
}
