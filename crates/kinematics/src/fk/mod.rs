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
#[inline]
pub(crate) fn effective_tolerance(joint_scale: f64, tolerance: f64, lengths: &[f64; 6]) -> f64 {
    // The larger by a comparison, not `f64::max`: the same for the finite positive lengths
    // a solve takes (a NaN is passed over by both), in fewer instructions.
    let scale = lengths
        .iter()
        .fold(joint_scale, |a, &b| if b > a { b } else { a });
    tolerance.max(8.0 * f64::EPSILON * scale)
}

/// Every length finite and > 0, else the first that is not.
#[inline]
pub(crate) fn check_lengths(lengths: &[f64; 6]) -> Result<(), FkError> {
    // One pass without branches for the rows that pass (`x <= f64::MAX` refuses +∞, and
    // NaN fails both comparisons); the loop below names the first fault.
    if lengths
        .iter()
        .fold(true, |ok, &x| ok & (x > 0.0) & (x <= f64::MAX))
    {
        return Ok(());
    }
    for (index, &value) in lengths.iter().enumerate() {
        if !(value.is_finite() && value > 0.0) {
            return Err(FkError::InvalidLength { index, value });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn edge_value() -> impl Strategy<Value = f64> {
        prop_oneof![
            proptest::sample::select(vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                -1.0,
                5e-324,
                f64::MIN_POSITIVE,
                f64::MAX,
                0.6,
            ]),
            any::<f64>(),
            0.0f64..2.0,
        ]
    }

    proptest! {
        /// The one-pass checks give what the plain loop and `f64::max` give: the first
        /// length that is not finite and > 0, and the same tolerance.
        #[test]
        fn length_checks_and_tolerance_match_their_plain_forms(
            l in proptest::array::uniform6(edge_value()),
            scale in 0.0f64..1e6,
        ) {
            let first_bad = l.iter().position(|x| !(x.is_finite() && *x > 0.0));
            match (check_lengths(&l), first_bad) {
                (Ok(()), None) => {}
                (Err(FkError::InvalidLength { index, value }), Some(k)) => {
                    prop_assert_eq!(index, k);
                    prop_assert_eq!(value.to_bits(), l[k].to_bits());
                }
                (got, want) => prop_assert!(false, "{got:?} against {want:?}"),
            }
            if first_bad.is_none() {
                let plain = 1e-12f64.max(8.0 * f64::EPSILON * l.iter().copied().fold(scale, f64::max));
                prop_assert_eq!(effective_tolerance(scale, 1e-12, &l).to_bits(), plain.to_bits());
            }
        }
    }
}
