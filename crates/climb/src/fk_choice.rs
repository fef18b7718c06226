//! The planner's second forward kinematics: the seed's 49-equation constraint formulation.

use crate::error::ClimbError;
use nalgebra::Isometry3;
use stewart_kinematics::Geometry;

/// Whether the constraint formulation can be used in this build.
pub fn available() -> Result<(), ClimbError> {
    Err(ClimbError::invalid(
        "climb.fk",
        "the constraint formulation (fk = \"constraints\") is not available yet",
    ))
}

/// Forward kinematics by the constraint formulation (seed eq. 4), warm-started at `guess`.
pub fn constraints(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
) -> Result<Isometry3<f64>, ClimbError> {
    let _ = (g, lengths, guess);
    available().map(|_| *guess)
}
