//! Errors of the all-modes forward kinematics.

/// Why [`super::solve_all`] refused its input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AssemblyError {
    /// A coordinate or length is NaN or infinite.
    #[error("{field}[{index}] is not a finite number")]
    NotFinite {
        /// `base`, `platform` or `lengths`.
        field: &'static str,
        /// Leg index, 0–5.
        index: usize,
    },
    /// A leg length is zero or negative.
    #[error("lengths[{index}] = {} must be > 0", crate::fmt::number(*value))]
    NonPositiveLength {
        /// Leg index, 0–5.
        index: usize,
        /// The offending length.
        value: f64,
    },
    /// A number is so large that its square would overflow.
    #[error("{field}[{index}] has magnitude {value:e}, above the supported 1e100")]
    TooLarge {
        /// `base`, `platform` or `lengths`.
        field: &'static str,
        /// Leg index, 0–5.
        index: usize,
        /// The offending magnitude.
        value: f64,
    },
    /// Two legs join the same pair of points: the instance has a continuum of solutions
    /// or none, and the method does not cover it.
    #[error("legs {first} and {second} join the same base and platform joints (not covered)")]
    DuplicateLeg {
        /// The first leg.
        first: usize,
        /// The second leg.
        second: usize,
    },
    /// All joints of one ring lie on a line: the platform turns freely about it, so the
    /// assembly modes form a continuum, which the method does not cover.
    #[error(
        "all {field} joints lie on one line: the assembly modes form a continuum (not covered)"
    )]
    CollinearJoints {
        /// `base` or `platform`.
        field: &'static str,
    },
    /// An option is out of range.
    #[error("option {field} = {} {why}", crate::fmt::number(*value))]
    InvalidOption {
        /// The option's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        why: &'static str,
    },
}
