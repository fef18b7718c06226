//! Typed errors of the climbing crate.

use thiserror::Error;

/// Everything that can go wrong when building a structure, a robot or a climb.
///
/// Messages name the offending field with the same dotted names the scenario files use
/// (`sensors.noise_sigma`, `structure.radius`, ...), so a caller can prefix the file name
/// and show the message as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClimbError {
    /// A numeric parameter outside its allowed range (or not finite).
    #[error("{field} = {} {requirement}", stewart_kinematics::fmt::number(*value))]
    InvalidParameter {
        /// Dotted field name, e.g. `sensors.noise_sigma`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must satisfy, e.g. `must be >= 0`.
        requirement: String,
    },
    /// A structural problem with a parameter that is not a single number.
    #[error("{field}: {message}")]
    Invalid {
        /// Dotted field name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The robot cannot be installed around the structure at its first point.
    #[error("cannot install the robot: {0}")]
    Installation(String),
}

impl ClimbError {
    /// A number outside its range.
    pub fn param(field: impl Into<String>, value: f64, requirement: impl Into<String>) -> Self {
        ClimbError::InvalidParameter {
            field: field.into(),
            value,
            requirement: requirement.into(),
        }
    }

    /// A non-numeric problem with a field.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        ClimbError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

impl From<stewart_kinematics::param::OutOfRange> for ClimbError {
    fn from(e: stewart_kinematics::param::OutOfRange) -> Self {
        ClimbError::param(e.field, e.value, e.requirement)
    }
}

/// Checks that `lo <= value <= hi` (and finite).
pub(crate) fn in_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64, ClimbError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ClimbError::param(
            field,
            value,
            format!(
                "must be a finite number in [{}, {}]",
                stewart_kinematics::fmt::number(lo),
                stewart_kinematics::fmt::number(hi)
            ),
        ))
    }
}
