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

use super::linalg::Lu;
use super::study::{apply_k, dot, leg_u, Params, Patch, Point, Quat, ZERO};
use num_complex::Complex64;

/// Number of Taylor coefficients computed, `x₀ … x₅`.
pub const TERMS: usize = 6;

/// `Σ_{j=lo}^{k−lo} a_j·a_{k−j}`, summed over each unordered pair once and doubled.
#[inline(always)]
fn self_convolution(a: &[Quat; TERMS], lo: usize, k: usize) -> Complex64 {
    let mut s = ZERO;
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

/// The Taylor coefficients `x₀ … x₅` of the path through `x` at parameters `p`, moving
/// along `delta`; `lu` factors the Jacobian at `x`.
pub fn coefficients(
    p: &Params,
    delta: &Params,
    patch: &Patch,
    x: &Point,
    lu: &Lu,
) -> [Point; TERMS] {
    let w = patch.e3_slopes();
    let mut xs = [Point::zeros(); TERMS];
    let mut e: [Quat; TERMS] = [[ZERO; 4]; TERMS];
    let mut g: [Quat; TERMS] = [[ZERO; 4]; TERMS];
    let mut u: [[Quat; TERMS]; 6] = [[[ZERO; 4]; TERMS]; 6];
    let mut dke: [Quat; 6] = [[ZERO; 4]; 6];
    xs[0] = *x;
    (e[0], g[0]) = patch.expand(x);
    for (i, ui) in u.iter_mut().enumerate() {
        ui[0] = leg_u(p, i, &e[0], &g[0]);
    }
    for k in 1..TERMS {
        let mut r = Point::zeros();
        for j in 1..k {
            r[0] += dot(&e[j], &g[k - j]);
        }
        let ee_inner = self_convolution(&e, 1, k);
        let ee_prev = self_convolution(&e, 0, k - 1);
        for i in 0..6 {
            dke[i] = apply_k(&delta.d[i], &delta.s[i], &e[k - 1]);
            r[1 + i] = dot(&u[i][0], &dke[i]) * 2.0 + self_convolution(&u[i], 1, k)
                - p.lambda[i] * ee_inner
                - delta.lambda[i] * ee_prev;
        }
        let y = -lu.solve(&r);
        xs[k] = y;
        let mut e3 = ZERO;
        for (wj, yj) in w.iter().zip(y.iter()) {
            e3 += wj * yj;
        }
        e[k] = [y[0], y[1], y[2], e3];
        g[k] = [y[3], y[4], y[5], y[6]];
        if k + 1 < TERMS {
            for i in 0..6 {
                let ke = apply_k(&p.d[i], &p.s[i], &e[k]);
                let (gk, dk) = (&g[k], &dke[i]);
                u[i][k] = [
                    gk[0] * 2.0 + ke[0] + dk[0],
                    gk[1] * 2.0 + ke[1] + dk[1],
                    gk[2] * 2.0 + ke[2] + dk[2],
                    gk[3] * 2.0 + ke[3] + dk[3],
                ];
            }
        }
    }
    xs
}
