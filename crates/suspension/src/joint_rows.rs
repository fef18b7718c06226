//! Constraint rows of the spatial formulation in body-frame angular velocities.
//!
//! For a body with snapshot `(r, A, ṙ, ω')` the velocity coordinates are `[ṙ; ω']`.
//! A body point `s'` and a body vector `a'` give
//!
//! ```text
//! P = r + A s'     Ṗ = [I, −A s̃'] [ṙ; ω']     P̈ = [I, −A s̃'] [r̈; ω̇'] + A ω̃'ω̃' s'
//! a = A a'         ȧ = [0, −A ã'] [ṙ; ω']     ä = [0, −A ã'] [r̈; ω̇'] + A ω̃'ω̃' a'
//! ```
//!
//! and from them the rows `Φ_q` and right-hand sides `γ = −(Φ_q q̇)_q q̇` of the joints
//! used by a U–P–S leg: spherical (point coincidence), dot-1 (two body vectors
//! perpendicular) and dot-2 (a body vector perpendicular to the vector between two
//! points), as in the seed's constraint formulation (seed eq. 4, `φ^K`).

use crate::body::Snapshot;
use nalgebra::{SMatrix, Vector3};
use stewart_multibody::euler::skew;

/// One 1×6 block of a constraint row (the columns of one body).
pub type Row6 = SMatrix<f64, 1, 6>;

/// A point's position, velocity, Jacobian and quadratic acceleration term.
#[derive(Clone, Copy, Debug)]
pub struct PointTerm {
    /// Global position.
    pub pos: Vector3<f64>,
    /// Global velocity.
    pub vel: Vector3<f64>,
    /// `∂Ṗ/∂[ṙ; ω']` = `[I, −A s̃']`.
    pub jac: SMatrix<f64, 3, 6>,
    /// `A ω̃'ω̃' s'`.
    pub bias: Vector3<f64>,
}

/// A body-fixed vector's value, rate, Jacobian and quadratic acceleration term.
#[derive(Clone, Copy, Debug)]
pub struct VectorTerm {
    /// Global value `A a'`.
    pub val: Vector3<f64>,
    /// Rate `A(ω' × a')`.
    pub rate: Vector3<f64>,
    /// `∂ȧ/∂[ṙ; ω']` = `[0, −A ã']`.
    pub jac: SMatrix<f64, 3, 6>,
    /// `A ω̃'ω̃' a'`.
    pub bias: Vector3<f64>,
}

/// The point `s'` of a body.
#[inline]
pub fn point(b: &Snapshot, s: &Vector3<f64>) -> PointTerm {
    let mut jac = SMatrix::<f64, 3, 6>::zeros();
    jac.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
    jac.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-b.a * skew(s)));
    let ws = b.w.cross(s);
    PointTerm {
        pos: b.r + b.a * s,
        vel: b.v + b.a * ws,
        jac,
        bias: b.a * b.w.cross(&ws),
    }
}

/// The body vector `a'` of a body.
#[inline]
pub fn vector(b: &Snapshot, a: &Vector3<f64>) -> VectorTerm {
    let mut jac = SMatrix::<f64, 3, 6>::zeros();
    jac.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&(-b.a * skew(a)));
    let wa = b.w.cross(a);
    VectorTerm {
        val: b.a * a,
        rate: b.a * wa,
        jac,
        bias: b.a * b.w.cross(&wa),
    }
}

/// One scalar constraint between bodies `i` and `j`: its position value, the two row
/// blocks and `γ`.
#[derive(Clone, Copy, Debug)]
pub struct ScalarRow {
    /// `Φ` at the current positions.
    pub value: f64,
    /// Row block on body `i`.
    pub row_i: Row6,
    /// Row block on body `j`.
    pub row_j: Row6,
    /// Right-hand side of `Φ_q q̈ = γ`.
    pub gamma: f64,
}

/// Spherical joint, component `k` of `P_i − P_j = 0`.
#[inline]
pub fn spherical(pi: &PointTerm, pj: &PointTerm, k: usize) -> ScalarRow {
    ScalarRow {
        value: pi.pos[k] - pj.pos[k],
        row_i: pi.jac.row(k).into_owned(),
        row_j: -pj.jac.row(k).into_owned(),
        gamma: -(pi.bias[k] - pj.bias[k]),
    }
}

/// Dot-1 constraint `a_i · a_j = 0`.
#[inline]
pub fn dot1(ai: &VectorTerm, aj: &VectorTerm) -> ScalarRow {
    ScalarRow {
        value: ai.val.dot(&aj.val),
        row_i: aj.val.transpose() * ai.jac,
        row_j: ai.val.transpose() * aj.jac,
        gamma: -(aj.val.dot(&ai.bias) + ai.val.dot(&aj.bias) + 2.0 * ai.rate.dot(&aj.rate)),
    }
}

/// Dot-2 constraint `a_i · (P_j − P_i) = 0` with `a_i` and `P_i` on body `i`.
#[inline]
pub fn dot2(ai: &VectorTerm, pi: &PointTerm, pj: &PointTerm) -> ScalarRow {
    let d = pj.pos - pi.pos;
    let dd = pj.vel - pi.vel;
    ScalarRow {
        value: ai.val.dot(&d),
        row_i: d.transpose() * ai.jac - ai.val.transpose() * pi.jac,
        row_j: ai.val.transpose() * pj.jac,
        gamma: -(d.dot(&ai.bias) + ai.val.dot(&(pj.bias - pi.bias)) + 2.0 * ai.rate.dot(&dd)),
    }
}
