//! The 49 constraint equations of seed eq. (4) for the CPR, and their Jacobian.
//!
//! Coordinates: `q[7k..7k+7]` is leg `k` (`k = 0..5`), `q[42..49]` is ring 2.
//! Rows, in the seed's order `φ = [φ^K; φ^D; φ^P]`:
//!
//! * `φ^K`, rows `6k..6k+6`: the universal joint of leg `k` with ring 1,
//!   `r_k − a_k = 0` (3) and `h_k · A_k x' = 0` (1); then `B_k` of ring 2 on the leg
//!   axis, `(A_k x')·d_k = 0` and `(A_k y')·d_k = 0` (2), with `d_k = r + A b_k − r_k`;
//! * `φ^D`, row `36 + k`: `(A_k z')·d_k − C_k = 0`, the actuator length;
//! * `φ^P`, rows `42 + k` (legs) and 48 (ring 2): `pᵀp − 1 = 0`.

use nalgebra::{Matrix3, Matrix3x4, SMatrix, SVector, Vector3, Vector4};

use crate::euler::{b_matrix, rotation_matrix};
use crate::primitives::{Block3x7, Row7};

use super::model::CprModel;

/// Number of coordinates (and of equations).
pub const N: usize = 49;
/// First coordinate of ring 2.
pub const RING: usize = 42;
/// First row of the driving constraints `φ^D`.
pub const DRIVER_ROWS: usize = 36;
/// First row of the normalization constraints `φ^P`.
pub const NORM_ROWS: usize = 42;

/// The equations of one leg, split for block elimination: the seven that fix the leg
/// body once ring 2 is placed (joint, normalization, point on axis) and the driver.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LegEquations {
    /// `[r_k − a_k (3), h·A_k x', p_kᵀp_k − 1, (A_k x')·d, (A_k y')·d]`.
    pub own: SVector<f64, 7>,
    /// `∂own/∂q_k`.
    pub d_leg: SMatrix<f64, 7, 7>,
    /// `∂own[5..7]/∂q_ring` (the other rows do not depend on ring 2).
    pub d_ring: SMatrix<f64, 2, 7>,
    /// `(A_k z')·d − C_k`.
    pub driver: f64,
    /// `∂driver/∂q_k`.
    pub c_leg: Row7,
    /// `∂driver/∂q_ring`.
    pub c_ring: Row7,
}

/// Ring-2 quantities shared by the six legs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ring {
    pub r: Vector3<f64>,
    pub p: Vector4<f64>,
    pub a: Matrix3<f64>,
}

impl Ring {
    pub fn read(q: &SVector<f64, N>) -> Self {
        let r = q.fixed_rows::<3>(RING).into_owned();
        let p = q.fixed_rows::<4>(RING + 3).into_owned();
        Self {
            r,
            p,
            a: rotation_matrix(&p),
        }
    }
}

/// The equations of leg `k` at coordinates `q` and actuator length `length`.
pub(crate) fn leg_equations(
    model: &CprModel,
    k: usize,
    q: &SVector<f64, N>,
    ring: &Ring,
    length: f64,
) -> LegEquations {
    let o = 7 * k;
    let r_k = q.fixed_rows::<3>(o).into_owned();
    let p_k = q.fixed_rows::<4>(o + 3).into_owned();
    let a_k = rotation_matrix(&p_k);
    let (x, y, z) = (a_k.column(0), a_k.column(1), a_k.column(2));
    let (bx, by, bz): (Matrix3x4<f64>, Matrix3x4<f64>, Matrix3x4<f64>) = (
        b_matrix(&p_k, &Vector3::x()),
        b_matrix(&p_k, &Vector3::y()),
        b_matrix(&p_k, &Vector3::z()),
    );
    let b_local = model.platform[k];
    let d = ring.r + ring.a * b_local - r_k;
    // ∂(r + A b)/∂q_ring = [I, B(p, b)].
    let mut point_ring = Block3x7::zeros();
    point_ring
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    point_ring
        .fixed_view_mut::<3, 4>(0, 3)
        .copy_from(&b_matrix(&ring.p, &b_local));
    let h = model.axes[k];

    let mut own = SVector::<f64, 7>::zeros();
    own.fixed_rows_mut::<3>(0).copy_from(&(r_k - model.base[k]));
    own[3] = h.dot(&x);
    own[4] = p_k.dot(&p_k) - 1.0;
    own[5] = x.dot(&d);
    own[6] = y.dot(&d);

    let mut d_leg = SMatrix::<f64, 7, 7>::zeros();
    d_leg
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    d_leg
        .fixed_view_mut::<1, 4>(3, 3)
        .copy_from(&(h.transpose() * bx));
    d_leg
        .fixed_view_mut::<1, 4>(4, 3)
        .copy_from(&(p_k.transpose() * 2.0));
    for (row, axis, b) in [(5, &x, &bx), (6, &y, &by)] {
        d_leg
            .fixed_view_mut::<1, 3>(row, 0)
            .copy_from(&(-axis.transpose()));
        d_leg
            .fixed_view_mut::<1, 4>(row, 3)
            .copy_from(&(d.transpose() * b));
    }
    let mut d_ring = SMatrix::<f64, 2, 7>::zeros();
    d_ring.set_row(0, &(x.transpose() * point_ring));
    d_ring.set_row(1, &(y.transpose() * point_ring));

    let mut c_leg = Row7::zeros();
    c_leg
        .fixed_view_mut::<1, 3>(0, 0)
        .copy_from(&(-z.transpose()));
    c_leg
        .fixed_view_mut::<1, 4>(0, 3)
        .copy_from(&(d.transpose() * bz));
    LegEquations {
        own,
        d_leg,
        d_ring,
        driver: z.dot(&d) - length,
        c_leg,
        c_ring: z.transpose() * point_ring,
    }
}

/// Ring-2 normalization `pᵀp − 1` and its gradient on the ring's coordinates.
pub(crate) fn ring_normalization(ring: &Ring) -> (f64, Row7) {
    let mut row = Row7::zeros();
    row.fixed_view_mut::<1, 4>(0, 3)
        .copy_from(&(ring.p.transpose() * 2.0));
    (ring.p.dot(&ring.p) - 1.0, row)
}

impl CprModel {
    /// The 49 constraint equations of seed eq. (4), `φ = [φ^K; φ^D; φ^P]`, at
    /// coordinates `q` (`q[7k..7k+7]` leg `k`, `q[42..49]` ring 2) for actuator lengths
    /// `lengths`. With `A_k` the leg's rotation, `d_k = r + A b_k − r_k` and `h_k` the
    /// first universal-joint axis, the rows are:
    ///
    /// * rows `6k..6k+3`: `r_k − a_k` (universal joint centre on ring 1);
    /// * row `6k+3`: `h_k · A_k x'` (cross axes perpendicular);
    /// * rows `6k+4`, `6k+5`: `(A_k x')·d_k`, `(A_k y')·d_k` (`B_k` on the leg axis);
    /// * row `36+k` (`φ^D`): `(A_k z')·d_k − C_k` (actuator length);
    /// * rows `42+k` and 48 (`φ^P`): `pᵀp − 1` of leg `k` and of ring 2.
    ///
    /// No validation: non-finite input gives non-finite output.
    pub fn phi(&self, q: &SVector<f64, N>, lengths: &[f64; 6]) -> SVector<f64, N> {
        let ring = Ring::read(q);
        let mut phi = SVector::<f64, N>::zeros();
        for (k, &length) in lengths.iter().enumerate() {
            let leg = leg_equations(self, k, q, &ring, length);
            phi.fixed_rows_mut::<4>(6 * k)
                .copy_from(&leg.own.fixed_rows::<4>(0));
            phi.fixed_rows_mut::<2>(6 * k + 4)
                .copy_from(&leg.own.fixed_rows::<2>(5));
            phi[DRIVER_ROWS + k] = leg.driver;
            phi[NORM_ROWS + k] = leg.own[4];
        }
        phi[NORM_ROWS + 6] = ring_normalization(&ring).0;
        phi
    }

    /// The constraint Jacobian `φ_q` (49×49, analytic) at `q`; it does not depend on the
    /// actuator lengths. Its sparsity is an arrowhead: leg `k`'s rows touch only leg `k`'s
    /// columns and ring 2's.
    pub fn phi_q(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let ring = Ring::read(q);
        let mut jac = SMatrix::<f64, N, N>::zeros();
        for k in 0..6 {
            let leg = leg_equations(self, k, q, &ring, 0.0);
            let c = 7 * k;
            jac.fixed_view_mut::<4, 7>(6 * k, c)
                .copy_from(&leg.d_leg.fixed_rows::<4>(0));
            jac.fixed_view_mut::<2, 7>(6 * k + 4, c)
                .copy_from(&leg.d_leg.fixed_rows::<2>(5));
            jac.fixed_view_mut::<2, 7>(6 * k + 4, RING)
                .copy_from(&leg.d_ring);
            jac.fixed_view_mut::<1, 7>(DRIVER_ROWS + k, c)
                .copy_from(&leg.c_leg);
            jac.fixed_view_mut::<1, 7>(DRIVER_ROWS + k, RING)
                .copy_from(&leg.c_ring);
            jac.fixed_view_mut::<1, 7>(NORM_ROWS + k, c)
                .copy_from(&leg.d_leg.fixed_rows::<1>(4));
        }
        jac.fixed_view_mut::<1, 7>(NORM_ROWS + 6, RING)
            .copy_from(&ring_normalization(&ring).1);
        jac
    }
}
