//! Taylor coefficients of a solution path `x(τ)` of `F(x; p₀ + σ δ) = 0`.
//!
//! Write `x(σ) = Σ x_k σ^k`. The equations are quadrics whose coefficients are linear in
//! `σ`, so the order-`k` coefficient of `F(x(σ); p₀ + σδ)` is `J x_k + r_k`, with `J` the
//! Jacobian at `x₀` and `r_k` a sum of products of lower-order coefficients (Cauchy
//! products). Setting it to zero gives `x_k = −J⁻¹ r_k`: every order costs one solve with
//! the factorization already at hand. For leg `i` (with `u = 2g + K e`, `F = u·u − λ e·e`):
//!
//! ```text
//! u_k = 2 g_k + K e_k + δK e_{k−1}
//! r_k = 2 u₀·(δK e_{k−1}) + Σ_{j=1}^{k−1} (u_j·u_{k−j} − λ₀ e_j·e_{k−j}) − δλ Σ_{j=0}^{k−1} e_j·e_{k−1−j}
//! ```
//!
//! and for the Study quadric `r_k = Σ_{j=1}^{k−1} e_j·g_{k−j}`.

// Index loops with constant bounds are the clearest form of the Cauchy products.
#![allow(clippy::needless_range_loop)]

use super::chart::{leg_u, to_array, Chart, Vec7};
use super::field::{build, Field};
use super::linalg::{Lu, Solve};
use super::study::{apply_k, dot, Params, Patch, Point};

/// Number of Taylor coefficients computed, `x₀ … x₅`.
pub const TERMS: usize = 6;

/// The Taylor coefficients `x₀ … x₅` of the path through `x` at parameters `p`, moving
/// along `delta`; `lu` factors the Jacobian at `x`.
pub fn coefficients(
    p: &Params,
    delta: &Params,
    patch: &Patch,
    x: &Point,
    lu: &Lu,
) -> [Point; TERMS] {
    series(p, delta, &Chart::new(patch), &to_array(x), lu).map(Point::from)
}

/// The series of the Study coordinates and of the legs' linear forms `u_i`, filled one
/// order at a time. A series is reused from step to step: every coefficient is written
/// before it is read, so nothing needs clearing in between.
pub(super) struct Series<T> {
    /// The coefficients `x₀ … x₅` in patch coordinates.
    pub x: [Vec7<T>; TERMS],
    e: [[T; 4]; TERMS],
    g: [[T; 4]; TERMS],
    u: [[[T; 4]; TERMS]; 6],
}

impl<T: Field> Series<T> {
    /// A series of zeros, to be filled by [`Series::compute`].
    pub fn new() -> Self {
        Series {
            x: [[T::ZERO; 7]; TERMS],
            e: [[T::ZERO; 4]; TERMS],
            g: [[T::ZERO; 4]; TERMS],
            u: [[[T::ZERO; 4]; TERMS]; 6],
        }
    }

    /// [`coefficients`] on plain arrays, for one path or one path per lane, into
    /// `self.x`.
    #[inline(always)]
    pub fn compute(
        &mut self,
        p: &Params<T>,
        delta: &Params<T>,
        chart: &Chart<T>,
        x: &Vec7<T>,
        lu: &impl Solve<T>,
    ) {
        let (e0, g0) = chart.expand(x);
        self.x[0] = *x;
        self.e[0] = e0;
        self.g[0] = g0;
        for i in 0..6 {
            self.u[i][0] = leg_u(p, i, &e0, &g0);
        }
        order::<T, 1>(self, p, delta, chart, lu);
        order::<T, 2>(self, p, delta, chart, lu);
        order::<T, 3>(self, p, delta, chart, lu);
        if TERMS > 4 {
            order::<T, 4>(self, p, delta, chart, lu);
        }
        if TERMS > 5 {
            order::<T, 5>(self, p, delta, chart, lu);
        }
        if TERMS > 6 {
            order::<T, 6>(self, p, delta, chart, lu);
        }
    }
}

/// [`Series::compute`] into a new series.
#[inline(always)]
pub(super) fn series<T: Field>(
    p: &Params<T>,
    delta: &Params<T>,
    chart: &Chart<T>,
    x: &Vec7<T>,
    lu: &impl Solve<T>,
) -> [Vec7<T>; TERMS] {
    let mut s = Series::new();
    s.compute(p, delta, chart, x, lu);
    s.x
}

/// `Σ_{j=lo}^{k−lo} a_j·a_{k−j}`, summed over each unordered pair once and doubled (called
/// with constant `lo`, `k`, so that it unrolls).
#[inline(always)]
fn self_convolution<T: Field>(a: &[[T; 4]; TERMS], lo: usize, k: usize) -> T {
    let mut s = T::ZERO;
    let mut j = lo;
    while 2 * j < k {
        s += dot(&a[j], &a[k - j]);
        j += 1;
    }
    s *= 2.0;
    if 2 * j == k {
        s += dot(&a[j], &a[j]);
    }
    s
}

/// The order-`K` coefficient (see the module documentation), from orders `0 … K−1`.
#[inline(always)]
fn order<T: Field, const K: usize>(
    s: &mut Series<T>,
    p: &Params<T>,
    delta: &Params<T>,
    chart: &Chart<T>,
    lu: &impl Solve<T>,
) {
    let mut r = [T::ZERO; 7];
    for j in 1..K {
        r[0] += dot(&s.e[j], &s.g[K - j]);
    }
    let ee_inner = self_convolution(&s.e, 1, K);
    let ee_prev = self_convolution(&s.e, 0, K - 1);
    let mut dke = [[T::ZERO; 4]; 6];
    for i in 0..6 {
        dke[i] = apply_k(&delta.d[i], &delta.s[i], &s.e[K - 1]);
        r[1 + i] = (dot(&s.u[i][0], &dke[i]) * 2.0 + self_convolution(&s.u[i], 1, K))
            .sub_mul(p.lambda[i], ee_inner)
            .sub_mul(delta.lambda[i], ee_prev);
    }
    let y = lu.solve_array(&r);
    let y = build(T::ZERO, |k| -y[k]);
    s.x[K] = y;
    let (ek, gk) = chart.expand_linear(&y);
    s.e[K] = ek;
    s.g[K] = gk;
    if K + 1 < TERMS {
        for i in 0..6 {
            let ke = apply_k(&p.d[i], &p.s[i], &ek);
            s.u[i][K] = build(T::ZERO, |c| gk[c] * 2.0 + ke[c] + dke[i][c]);
        }
    }
}
