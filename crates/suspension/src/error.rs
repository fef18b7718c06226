//! Typed errors of the suspension library.

use stewart_kinematics::param::OutOfRange;
use thiserror::Error;

/// Everything that can go wrong while building or running a suspension model.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SuspensionError {
    /// A scenario value out of range; `field` names it as in the scenario file.
    #[error("{field} = {} {why}", stewart_kinematics::fmt::number(*value))]
    Invalid {
        /// Dotted name of the offending field, e.g. `wind.mean_speed`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        why: String,
    },
    /// A layout that cannot work (e.g. cables that cannot hold the car).
    #[error("{field}: {why}")]
    Layout {
        /// Dotted name of the offending part of the scenario.
        field: String,
        /// Why it cannot work.
        why: String,
    },
    /// The static equilibrium could not be found.
    #[error("static equilibrium not found: {0}")]
    Statics(String),
    /// The linearized structure has no valid vibration modes.
    #[error("linearization failed: {0}")]
    Linearization(String),
    /// The simulation left the range of valid states.
    #[error("simulation failed at t = {time:.3} s: {why}")]
    Diverged {
        /// Simulated time of the failure, s.
        time: f64,
        /// What failed.
        why: String,
    },
}

/// Builds an [`SuspensionError::Invalid`].
pub(crate) fn invalid(field: &str, value: f64, why: &str) -> SuspensionError {
    SuspensionError::Invalid {
        field: field.to_string(),
        value,
        why: why.to_string(),
    }
}

/// A value outside its declared range ([`crate::params`]) is an
/// [`SuspensionError::Invalid`] naming the same field, value and requirement.
impl From<OutOfRange> for SuspensionError {
    fn from(e: OutOfRange) -> Self {
        SuspensionError::Invalid {
            field: e.field,
            value: e.value,
            why: e.requirement,
        }
    }
}
