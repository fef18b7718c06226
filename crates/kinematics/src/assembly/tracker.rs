//! Path tracking: a Taylor predictor and a Newton corrector with adaptive steps.
//!
//! At each accepted point the Taylor coefficients `x₀ … x₅` of the path in the complex
//! homotopy parameter `τ` are computed exactly from the factorization already at hand
//! (see [`super::taylor`]); the predictor evaluates the polynomial at the next `τ`. The
//! step is chosen so that the first omitted term, estimated by the last one kept, stays
//! below a tolerance, and it is halved whenever the corrector fails. The corrector runs at
//! most three Newton iterations and must contract at every one of them.
//!
//! Everything is fixed-size: a step allocates nothing.

use super::chart::{norm_sqr, to_array, Chart, Vec7};
use super::error::AssemblyError;
use super::field::Field;
use super::linalg::{Lu, Solve};
use super::path::ParameterPath;
use super::study::{Params, Patch, Point};
use super::taylor::{series, TERMS};
use num_complex::Complex64;

/// Settings of the path tracker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackSettings {
    /// Predictor error aimed at by the step-size control, relative to `1 + |x|`.
    pub predictor_tolerance: f64,
    /// The corrector stops when the error left, estimated from the last correction and
    /// the observed contraction (relative to `1 + |x|`), is below this.
    pub corrector_tolerance: f64,
    /// Largest allowed ratio of two successive Newton corrections.
    pub max_contraction: f64,
    /// Shortest step in `t` before the path is declared failed.
    pub min_step: f64,
    /// Longest step in `t`.
    pub max_step: f64,
    /// Largest number of steps (accepted or not) per path.
    pub max_steps: usize,
    /// A path whose `|x|` exceeds this is declared to go to infinity.
    pub divergence_bound: f64,
    /// A path that stops near the target with `|e| < infinity_ratio·|x|` goes to infinity
    /// (for a finite pose of a scaled instance `|g| ≈ |t| |e| / 2` with `|t| ≤ 3`).
    pub infinity_ratio: f64,
    /// Paths that stop at `t` below this may be declared to go to infinity; earlier stops
    /// are failures.
    pub infinity_zone: f64,
    /// Lets [`super::bundle::track_all`] use fused multiply-add on x86-64 processors with
    /// AVX2 and FMA (faster; the ends then agree with [`track`]'s to rounding instead of
    /// bit for bit, and their last bits depend on the processor).
    pub fused_multiply_add: bool,
}

impl Default for TrackSettings {
    fn default() -> Self {
        TrackSettings {
            predictor_tolerance: 1e-2,
            corrector_tolerance: 1e-6,
            max_contraction: 0.125,
            min_step: 1e-14,
            max_step: 0.2,
            max_steps: 4000,
            divergence_bound: 1e8,
            infinity_ratio: 1e-2,
            infinity_zone: 1e-4,
            fused_multiply_add: true,
        }
    }
}

impl TrackSettings {
    /// Checks every setting is in range (all of them finite, tolerances and ratios in
    /// `(0, 1)`, `0 < min_step < max_step ≤ 1`, `1 ≤ max_steps ≤ 10⁶`).
    pub fn validate(&self) -> Result<(), AssemblyError> {
        let unit = [
            ("tracking.predictor_tolerance", self.predictor_tolerance),
            ("tracking.corrector_tolerance", self.corrector_tolerance),
            ("tracking.max_contraction", self.max_contraction),
            ("tracking.infinity_ratio", self.infinity_ratio),
            ("tracking.infinity_zone", self.infinity_zone),
        ];
        for (field, value) in unit {
            if !(value > 0.0 && value < 1.0) {
                return Err(AssemblyError::InvalidOption {
                    field,
                    value,
                    why: "must lie strictly between 0 and 1",
                });
            }
        }
        if !(self.min_step > 0.0 && self.min_step < self.max_step && self.max_step <= 1.0) {
            return Err(AssemblyError::InvalidOption {
                field: "tracking.min_step",
                value: self.min_step,
                why: "must satisfy 0 < min_step < max_step <= 1",
            });
        }
        if !(1..=1_000_000).contains(&self.max_steps) {
            return Err(AssemblyError::InvalidOption {
                field: "tracking.max_steps",
                value: self.max_steps as f64,
                why: "must lie between 1 and 1e6",
            });
        }
        if !(self.divergence_bound > 1.0 && self.divergence_bound.is_finite()) {
            return Err(AssemblyError::InvalidOption {
                field: "tracking.divergence_bound",
                value: self.divergence_bound,
                why: "must be a finite number > 1",
            });
        }
        Ok(())
    }
}

/// How a tracked path ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathEnd {
    /// The path reached `t = 0` and Newton converged there.
    Finite {
        /// The endpoint, refined at the target parameters.
        x: Point,
        /// Accepted steps.
        steps: usize,
    },
    /// The path went to infinity: `|x|` grew past [`TrackSettings::divergence_bound`], or
    /// it stopped with `e` negligible next to `g` ([`TrackSettings::infinity_ratio`]).
    Diverged {
        /// Where `t` was when the path left the bound.
        t: f64,
    },
    /// The step size fell below [`TrackSettings::min_step`], the step budget ran out, a
    /// Jacobian was singular, or Newton did not converge at the end.
    Failed {
        /// Where `t` was when tracking stopped.
        t: f64,
    },
}

pub(super) fn norm(x: &Vec7) -> f64 {
    norm_sqr(x).sqrt()
}

fn rel_norm(dx: &Vec7, x: &Vec7) -> f64 {
    norm(dx) / (1.0 + norm(x))
}

/// `Σ c_k σ^k` by Horner's rule.
#[inline(always)]
pub(super) fn horner<T: Field>(c: &[Vec7<T>; TERMS], sigma: T) -> Vec7<T> {
    let mut x = c[TERMS - 1];
    for k in (0..TERMS - 1).rev() {
        for (xi, ci) in x.iter_mut().zip(c[k].iter()) {
            *xi = ci.add_mul(*xi, sigma);
        }
    }
    x
}

/// Tracks one solution `x_start` of the start parameters (`t = 1`) to the target (`t = 0`).
pub fn track(path: &ParameterPath, patch: &Patch, x_start: &Point, s: &TrackSettings) -> PathEnd {
    let chart = Chart::new(patch);
    let mut t = 1.0;
    let mut x = to_array(x_start);
    let mut p = path.params_at(t);
    // Two factorizations: the one at the current point (`lus[cur]`, used by the Taylor
    // series) and the corrector's work space.
    let mut lus = [Lu::empty(), Lu::empty()];
    let mut cur = 0;
    chart.evaluate_into(&p, &x, lus[cur].matrix_mut());
    if !lus[cur].factor_in_place() {
        return PathEnd::Failed { t };
    }
    let mut h_limit = s.max_step;
    let mut steps = 0;
    let mut tries = 0;
    while t > 0.0 {
        let c = series(&p, path.direction(), &chart, &x, &lus[cur]);
        let (tau0, dtau) = path.tau(t);
        let mut h = step_size(&c[TERMS - 1], &x, dtau, h_limit, s);
        loop {
            tries += 1;
            if tries > s.max_steps || h < s.min_step {
                return stopped(&chart, &x, t, s);
            }
            let t1 = if h >= t { 0.0 } else { t - h };
            let mut x1 = horner(&c, path.tau(t1).0 - tau0);
            let p1 = path.params_at(t1);
            if correct(&p1, &chart, &mut x1, &mut lus[1 - cur], s) {
                cur = 1 - cur;
                (t, x, p) = (t1, x1, p1);
                h_limit = (2.0 * h).min(s.max_step);
                break;
            }
            h *= 0.5;
        }
        steps += 1;
        if norm(&x) > s.divergence_bound {
            return PathEnd::Diverged { t };
        }
    }
    end_at_target(path, &chart, &x, steps, s)
}

/// The step in `t` the predictor aims at: the first omitted Taylor term, estimated by the
/// last one kept (`last`), stays below the tolerance relative to `1 + |x|`; at most
/// `h_limit`. `dtau` is `dτ/dt` at the current point.
#[inline(always)]
pub(super) fn step_size(
    last: &Vec7,
    x: &Vec7,
    dtau: Complex64,
    h_limit: f64,
    s: &TrackSettings,
) -> f64 {
    let last = norm(last);
    let scale = 1.0 + norm(x);
    let sigma = if last > 0.0 {
        0.9 * (s.predictor_tolerance * scale / last).powf(1.0 / (TERMS - 1) as f64)
    } else {
        f64::INFINITY
    };
    (sigma / dtau.norm()).min(h_limit)
}

/// What one Newton correction of relative size `n` (the previous one `last`, infinite at
/// the first) says about the corrector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Verdict {
    /// Not contracting (or not finite): the step is rejected.
    Rejected,
    /// The error left is below the tolerance: the step is accepted.
    Converged,
    /// Contracting, not yet converged: correct again.
    Again,
}

/// The [`Verdict`] on a correction of relative size `n` after one of size `last`.
#[inline(always)]
pub(super) fn verdict(n: f64, last: f64, s: &TrackSettings) -> Verdict {
    if !n.is_finite() || n > s.max_contraction * last {
        return Verdict::Rejected;
    }
    // The error left after this correction: about `θ n` with `θ = n / last` the observed
    // contraction (quadratic convergence makes θ itself of order n).
    let left = if last.is_finite() { n * n / last } else { n };
    if left <= s.corrector_tolerance {
        Verdict::Converged
    } else {
        Verdict::Again
    }
}

/// The end of a path that reached `t = 0` at `x` after `steps` steps: refined by Newton at
/// the target, or [`stopped`] if that does not converge.
pub(super) fn end_at_target(
    path: &ParameterPath,
    chart: &Chart,
    x: &Vec7,
    steps: usize,
    s: &TrackSettings,
) -> PathEnd {
    match refine_array(path.target(), chart, x, 8) {
        Some(x) => PathEnd::Finite {
            x: Point::from(x),
            steps,
        },
        None => stopped(chart, x, 0.0, s),
    }
}

/// The end of a path that could not go on: at infinity when it stopped near the target
/// (`t <` [`TrackSettings::infinity_zone`]) with `e` negligible next to `g` (the translation
/// `t = 2 g e* / e·e` grows without bound), failed otherwise.
pub(super) fn stopped(chart: &Chart, x: &Vec7, t: f64, s: &TrackSettings) -> PathEnd {
    let (e, _) = chart.expand(x);
    let e_norm = e.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if t < s.infinity_zone && e_norm < s.infinity_ratio * norm(x) {
        PathEnd::Diverged { t }
    } else {
        PathEnd::Failed { t }
    }
}

/// Newton's corrector at parameters `p` from the predicted point `x`, in place. On
/// success `lu` holds the factorization of the last iteration's Jacobian (on failure its
/// contents are unusable).
#[inline(always)]
fn correct(p: &Params, chart: &Chart, x: &mut Vec7, lu: &mut Lu, s: &TrackSettings) -> bool {
    let mut last = f64::INFINITY;
    for _ in 0..3 {
        let f = chart.evaluate_into(p, x, lu.matrix_mut());
        if !lu.factor_in_place() {
            return false;
        }
        let dx = lu.solve_array(&f);
        for (xi, di) in x.iter_mut().zip(dx.iter()) {
            *xi -= di;
        }
        let n = rel_norm(&dx, x);
        match verdict(n, last, s) {
            Verdict::Rejected => return false,
            Verdict::Converged => return true,
            Verdict::Again => last = n,
        }
    }
    false
}

/// Newton's method at fixed parameters until the correction stops shrinking; `None` when
/// it does not converge to a correction below `1e-7` (relative: the accuracy an endpoint
/// with a Jacobian condition number near `1e8` still reaches) within `max_iter`.
pub fn refine(p: &Params, patch: &Patch, x0: &Point, max_iter: usize) -> Option<Point> {
    refine_array(p, &Chart::new(patch), &to_array(x0), max_iter).map(Point::from)
}

pub(super) fn refine_array(p: &Params, chart: &Chart, x0: &Vec7, max_iter: usize) -> Option<Vec7> {
    let mut x = *x0;
    let mut last = f64::INFINITY;
    let mut converged = false;
    for _ in 0..max_iter {
        let (f, jac) = chart.evaluate(p, &x);
        let dx = Lu::factor(&jac)?.solve_array(&f);
        let n = rel_norm(&dx, &x);
        if !n.is_finite() {
            return None;
        }
        if n >= last {
            break;
        }
        for (xi, di) in x.iter_mut().zip(dx.iter()) {
            *xi -= di;
        }
        converged = n <= 1e-7;
        if n <= 1e-15 {
            break;
        }
        last = n;
    }
    if converged && chart.residual(p, &x).iter().all(|f| f.is_finite()) {
        Some(x)
    } else {
        None
    }
}
