//! Numbers in messages.

/// A number as a person reads it in an error message: plain decimal for everyday
/// magnitudes (1e-4 up to a million), scientific notation for huge and tiny ones (`1e300`, not three hundred
/// digits).
///
/// ```
/// use stewart_multibody::fmt::number;
/// assert_eq!(number(-3.0), "-3");
/// assert_eq!(number(0.45), "0.45");
/// assert_eq!(number(1e300), "1e300");
/// assert_eq!(number(1e6), "1e6");
/// assert_eq!(number(250000.0), "250000");
/// assert_eq!(number(2.5e-9), "2.5e-9");
/// assert_eq!(number(f64::NAN), "NaN");
/// ```
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
