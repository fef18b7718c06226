//! The error type of the crate.

use stewart_kinematics::GeometryError;
use stewart_multibody::MultibodyError;
use thiserror::Error;

/// Everything that can go wrong while building, exporting or simulating a model. Each
/// variant names the offending input.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MjcfError {
    /// A number outside the range it must lie in.
    #[error("{field} = {} {why}", stewart_kinematics::fmt::number(*value))]
    Invalid {
        /// The input that holds the value, e.g. `platform.mass`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must be.
        why: String,
    },
    /// An invalid joint layout.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// The multibody formulation refused the mechanism or a state of it.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// No pose could be drawn that meets the requirements of a reference case.
    #[error("no usable {what} found in {attempts} draws")]
    NoSample {
        /// What was looked for.
        what: &'static str,
        /// How many draws were made.
        attempts: usize,
    },
    /// A state the mechanism cannot take (legs outside their joints' range).
    #[error("{what}")]
    Unreachable {
        /// What is wrong.
        what: String,
    },
}

/// `Ok` when `value` is finite and `> 0`, else an error naming `field`.
pub(crate) fn positive(field: &str, value: f64) -> Result<(), MjcfError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MjcfError::Invalid {
            field: field.to_string(),
            value,
            why: "must be a finite number > 0".to_string(),
        })
    }
}

/// `Ok` when every component is finite, else an error naming `field[k]`.
pub(crate) fn finite(field: &str, values: &[f64]) -> Result<(), MjcfError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(MjcfError::Invalid {
            field: format!("{field}[{k}]"),
            value: values[k],
            why: "must be a finite number".to_string(),
        }),
    }
}
