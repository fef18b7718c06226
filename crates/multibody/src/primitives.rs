//! The basic constraint equations of the spatial formulation (Haug's dot-1, dot-2 and
//! point coincidence), each with its value `φ`, its Jacobian blocks `φ_q` (one 7-column
//! block per moving body) and its acceleration right-hand side
//! `γ = −(φ_q q̇)_q q̇`, so that `φ_q q̈ = γ`.
//!
//! Every quantity is built from vectors fixed in a body: a point `r + A(p) s'` or a
//! direction `A(p) s'`, whose derivatives are `[I, B(p, s')]` / `[0, B(p, s')]` and whose
//! velocity-quadratic second derivative is `B(ṗ, s') ṗ` (see [`crate::euler::b_matrix`]).

use nalgebra::{Matrix1x4, Matrix3, Matrix3x4, SMatrix, Vector3};

use crate::body::BodyState;
use crate::euler::{b_matrix, quadratic_term, rotation_matrix};

/// A 1×7 Jacobian block.
pub type Row7 = SMatrix<f64, 1, 7>;
/// A 3×7 Jacobian block.
pub type Block3x7 = SMatrix<f64, 3, 7>;

/// A vector fixed in a body (or in the ground), evaluated at a configuration.
#[derive(Debug, Clone, Copy)]
pub struct Attached {
    /// Its value in the global frame.
    pub value: Vector3<f64>,
    /// Derivative with respect to the body's 7 coordinates (zero for the ground).
    pub jacobian: Block3x7,
    /// Time derivative.
    pub velocity: Vector3<f64>,
    /// Velocity-quadratic part of the second time derivative.
    pub quadratic: Vector3<f64>,
}

impl Attached {
    /// A point or direction fixed in the ground: constant.
    pub fn ground(value: Vector3<f64>) -> Self {
        Self {
            value,
            jacobian: Block3x7::zeros(),
            velocity: Vector3::zeros(),
            quadratic: Vector3::zeros(),
        }
    }

    /// The point `r + A(p) s'` of a moving body.
    pub fn point(state: &BodyState, s: &Vector3<f64>) -> Self {
        let mut a = Self::direction(state, s);
        a.value += state.r;
        a.jacobian
            .fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&Matrix3::identity());
        a.velocity += state.r_dot;
        a
    }

    /// The direction `A(p) s'` of a moving body.
    pub fn direction(state: &BodyState, s: &Vector3<f64>) -> Self {
        let b: Matrix3x4<f64> = b_matrix(&state.p, s);
        let mut jacobian = Block3x7::zeros();
        jacobian.fixed_view_mut::<3, 4>(0, 3).copy_from(&b);
        Self {
            value: rotation_matrix(&state.p) * s,
            jacobian,
            velocity: b * state.p_dot,
            quadratic: quadratic_term(&state.p_dot, s),
        }
    }
}

/// A scalar constraint with its Jacobian blocks on bodies `i` and `j` and its `γ`.
#[derive(Debug, Clone, Copy)]
pub struct ScalarEquation {
    /// Value `φ`.
    pub phi: f64,
    /// `∂φ/∂q_i`.
    pub jac_i: Row7,
    /// `∂φ/∂q_j`.
    pub jac_j: Row7,
    /// Acceleration right-hand side.
    pub gamma: f64,
}

/// A three-component constraint with its Jacobian blocks and `γ`.
#[derive(Debug, Clone, Copy)]
pub struct VectorEquation {
    /// Value `φ`.
    pub phi: Vector3<f64>,
    /// `∂φ/∂q_i`.
    pub jac_i: Block3x7,
    /// `∂φ/∂q_j`.
    pub jac_j: Block3x7,
    /// Acceleration right-hand side.
    pub gamma: Vector3<f64>,
}

/// Dot-1: `φ = a_i · a_j − c` for directions `a_i` (body i) and `a_j` (body j).
pub fn dot1(a_i: &Attached, a_j: &Attached, c: f64) -> ScalarEquation {
    ScalarEquation {
        phi: a_i.value.dot(&a_j.value) - c,
        jac_i: a_j.value.transpose() * a_i.jacobian,
        jac_j: a_i.value.transpose() * a_j.jacobian,
        gamma: -(a_i.quadratic.dot(&a_j.value)
            + 2.0 * a_i.velocity.dot(&a_j.velocity)
            + a_i.value.dot(&a_j.quadratic)),
    }
}

/// Dot-2: `φ = a_i · (P_j − P_i) − c` for a direction `a_i` and a point `P_i` of body i
/// and a point `P_j` of body j.
pub fn dot2(a_i: &Attached, p_i: &Attached, p_j: &Attached, c: f64) -> ScalarEquation {
    let d = p_j.value - p_i.value;
    let d_dot = p_j.velocity - p_i.velocity;
    let d_quad = p_j.quadratic - p_i.quadratic;
    ScalarEquation {
        phi: a_i.value.dot(&d) - c,
        jac_i: d.transpose() * a_i.jacobian - a_i.value.transpose() * p_i.jacobian,
        jac_j: a_i.value.transpose() * p_j.jacobian,
        gamma: -(a_i.quadratic.dot(&d) + 2.0 * a_i.velocity.dot(&d_dot) + a_i.value.dot(&d_quad)),
    }
}

/// Point coincidence (spherical joint): `φ = P_j − P_i`.
pub fn coincidence(p_i: &Attached, p_j: &Attached) -> VectorEquation {
    VectorEquation {
        phi: p_j.value - p_i.value,
        jac_i: -p_i.jacobian,
        jac_j: p_j.jacobian,
        gamma: -(p_j.quadratic - p_i.quadratic),
    }
}

/// Euler normalization of one body (seed eq. (4), `φ^P`): `φ = pᵀp − 1`, Jacobian
/// `[0, 2pᵀ]`, `γ = −2 ṗᵀṗ`.
pub fn normalization(state: &BodyState) -> (f64, Row7, f64) {
    let mut jac = Row7::zeros();
    let row: Matrix1x4<f64> = state.p.transpose() * 2.0;
    jac.fixed_view_mut::<1, 4>(0, 3).copy_from(&row);
    (
        state.p.dot(&state.p) - 1.0,
        jac,
        -2.0 * state.p_dot.dot(&state.p_dot),
    )
}
