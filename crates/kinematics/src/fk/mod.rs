//! Forward kinematics: the pose of ring 2 from the six leg lengths.
//!
//! * [`newton`]: Newton–Raphson on the six leg equations with the analytic Jacobian and an
//!   exact update on SO(3), the fast real-time path.
//! * [`constraints`]: the seed's formulation, Newton–Raphson on the 49 constraint equations
//!   φ(q) = 0 of seed eq. (4) over 7 bodies in Euler parameters.
//! * [`WarmStart`]: the guesses of a warm-started sequence of rows (a batch), each
//!   extrapolated from the two rows before, with its fallbacks.
//! * [`newton4`]: four rows at once through [`newton`]'s iteration, and [`solve_block`]:
//!   a block of a batch as four warm-started sequences advancing together.
//!
//! Both find the assembly mode nearest their guess and agree to rounding;
//! [`crate::assembly`] finds them all.

mod block;
mod constraints;
mod lanes;
mod legsolve;
mod newton;
mod solve6;
mod warm;

pub use block::{sequences, solve_block, BatchRow, BlockSolver, RowSolve, RUN};
pub use constraints::{constraints, ConstraintFk};
pub use lanes::{newton4, LANES};
pub use newton::{newton, FkError, FkSolution, NewtonOptions};
pub use warm::{WarmStart, PREDICT_MAX_STEP, PREDICT_MIN_STEP};

/// The tolerance actually applied to a leg-length residual: the requested one, or the
/// rounding floor of the residual, `8 ε` times the largest length or joint coordinate
/// involved (`joint_scale`, [`crate::Geometry::size`]), if that is larger. It is for robots
/// kilometres in size: no pose of theirs can be computed to 1e-12 m.
pub(crate) fn effective_tolerance(joint_scale: f64, tolerance: f64, lengths: &[f64; 6]) -> f64 {
    let scale = lengths.iter().copied().fold(joint_scale, f64::max);
    tolerance.max(8.0 * f64::EPSILON * scale)
}

pub(crate) fn check_lengths(lengths: &[f64; 6]) -> Result<(), FkError> {
    for (index, &value) in lengths.iter().enumerate() {
        if !(value.is_finite() && value > 0.0) {
            return Err(FkError::InvalidLength { index, value });
        }
    }
    Ok(())
}
