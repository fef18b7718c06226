//! The error type of the crate.

use thiserror::Error;

/// Everything that can go wrong in this crate. Each variant names the offending input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MultibodyError {
    /// An input number is NaN or infinite.
    #[error("{field} is not a finite number")]
    NonFinite {
        /// The input that holds the value.
        field: String,
    },
    /// An input is outside the range it must lie in.
    #[error("{field} = {} is out of range: {reason}", crate::fmt::number(*value))]
    OutOfRange {
        /// The input that holds the value.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A vector or set of points that must span something does not.
    #[error("{field} is degenerate: {reason}")]
    Degenerate {
        /// The input that is degenerate.
        field: String,
        /// Why it is degenerate.
        reason: &'static str,
    },
    /// A vector or matrix has the wrong length.
    #[error("{field} has length {got}, expected {expected}")]
    WrongSize {
        /// The input with the wrong size.
        field: String,
        /// The size received.
        got: usize,
        /// The size required.
        expected: usize,
    },
    /// A joint refers to a body that the system does not have.
    #[error("{field} refers to body {index}, but the system has {count} bodies")]
    UnknownBody {
        /// The joint field holding the reference.
        field: String,
        /// The body index referred to.
        index: usize,
        /// How many bodies the system has.
        count: usize,
    },
    /// Newton–Raphson did not reach the tolerance within the allowed iterations.
    #[error(
        "Newton-Raphson did not converge in {iterations} iterations (max |phi| = {residual:e})"
    )]
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Largest constraint violation at the last iterate.
        residual: f64,
    },
    /// A matrix that must be inverted is singular (a singular configuration).
    #[error("{matrix} is singular at iteration {iteration}")]
    Singular {
        /// Which matrix could not be factored.
        matrix: &'static str,
        /// Newton iteration (or 0 outside Newton) where it happened.
        iteration: usize,
    },
}

/// Checks that every component of a slice is finite, naming `field` otherwise.
pub(crate) fn check_all_finite(field: &str, values: &[f64]) -> Result<(), MultibodyError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(MultibodyError::NonFinite {
            field: format!("{field}[{k}]"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::MultibodyError;

    #[test]
    fn huge_values_print_in_scientific_notation() {
        let e = MultibodyError::OutOfRange {
            field: "body.mass".into(),
            value: 1e300,
            reason: "must be below 1e12 kg",
        };
        assert_eq!(
            e.to_string(),
            "body.mass = 1e300 is out of range: must be below 1e12 kg"
        );
    }
}
