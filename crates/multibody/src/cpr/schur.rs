//! Elimination of one leg's coordinates onto ring 2's: the building block of the Newton
//! step and of the fast determinant.
//!
//! The leg's seven own rows have the block `D_k = [[I, 0], [P_k, Q_k]]` on its
//! coordinates (the joint rows `r_k − a_k` fix the origin), so `D_k⁻¹` needs only the 4×4
//! inverse of `Q_k`, and `det D_k = det Q_k`.

use nalgebra::{Matrix4, SMatrix};

use crate::primitives::Row7;

use super::equations::LegEquations;

/// One leg eliminated: `Q_k⁻¹`, the columns `Y_k` of `D_k⁻¹` on the point-on-axis rows,
/// and the leg's row of the Schur complement, `e_k − c_k Y_k F_k`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegElimination {
    pub q_inv: Matrix4<f64>,
    pub y: SMatrix<f64, 7, 2>,
    pub schur_row: Row7,
}

/// Eliminates leg `leg`, or `None` when its block `Q_k` is singular (a universal-joint
/// lock or a zero-length leg).
pub(crate) fn eliminate_leg(leg: &LegEquations) -> Option<LegElimination> {
    let q_inv = leg
        .d_leg
        .fixed_view::<4, 4>(3, 3)
        .into_owned()
        .try_inverse()
        .filter(|m| m.iter().all(|v| v.is_finite()))?;
    let mut y = SMatrix::<f64, 7, 2>::zeros();
    y.fixed_view_mut::<4, 2>(3, 0)
        .copy_from(&q_inv.fixed_columns::<2>(2));
    let schur_row = leg.c_ring - (leg.c_leg * y) * leg.d_ring;
    Some(LegElimination {
        q_inv,
        y,
        schur_row,
    })
}

/// `det D_k = det Q_k`.
pub(crate) fn leg_determinant(leg: &LegEquations) -> f64 {
    leg.d_leg
        .fixed_view::<4, 4>(3, 3)
        .into_owned()
        .determinant()
}
