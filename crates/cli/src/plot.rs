//! Helpers shared by the commands' SVG plots.

use crate::error::CliError;

/// A plotting-backend error as a failed computation (exit code 1).
pub fn plot_error<E: std::fmt::Debug>(e: E) -> CliError {
    CliError::compute(format!("cannot draw plot: {e:?}"))
}

/// The range of `values` widened on both sides by `fraction` of its span (at least
/// `min_pad`); `(-1, 1)` when there is no finite value.
pub fn padded_range(values: impl Iterator<Item = f64>, fraction: f64, min_pad: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * fraction).max(min_pad);
    (lo - pad, hi + pad)
}
