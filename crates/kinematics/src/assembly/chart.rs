//! The hot evaluations of the tracker on plain arrays: the patch with its slopes
//! precomputed, the residual and the Jacobian of the seven quadrics.
//!
//! Same equations as [`super::study`] (seed eqs. 2–3 in Study coordinates), written for
//! speed: `e₃` is the affine function `e₃ = e₃⁰ + w·x` of the seven patch coordinates
//! (no division per evaluation), and every loop has constant bounds.

// Index loops with constant bounds are the clearest form of these formulas.
#![allow(clippy::needless_range_loop)]

use super::field::{build, Field, Lanes};
use super::study::{apply_k, dot, Params, Patch, Point, UNKNOWNS};
use num_complex::Complex64;

/// Patch coordinates as a plain array (of one point, or of one point per lane).
pub(super) type Vec7<T = Complex64> = [T; UNKNOWNS];

/// A 7×7 matrix, row-major.
pub(super) type Mat7<T = Complex64> = [[T; UNKNOWNS]; UNKNOWNS];

/// The patch `c·(e, g) = 1` solved for `e₃`: `e₃ = e₃⁰ + Σ w_j x_j`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Chart<T = Complex64> {
    /// `∂e₃/∂x_j`.
    pub w: Vec7<T>,
    /// `e₃` at `x = 0`, `1/c₃`.
    pub e3_0: T,
}

impl Chart {
    pub fn new(patch: &Patch) -> Chart {
        Chart {
            w: patch.e3_slopes(),
            e3_0: patch.c[3].inv(),
        }
    }

    /// The same chart in every lane.
    pub fn splat<const FUSED: bool>(&self) -> Chart<Lanes<FUSED>> {
        Chart {
            w: self.w.map(Lanes::splat),
            e3_0: Lanes::splat(self.e3_0),
        }
    }
}

impl<T: Field> Chart<T> {
    /// `w·x`.
    #[inline(always)]
    fn slope(&self, x: &Vec7<T>) -> T {
        let mut s = T::ZERO;
        for j in 0..UNKNOWNS {
            s = s.add_mul(self.w[j], x[j]);
        }
        s
    }

    /// The full Study coordinates `(e, g)` of the point `x`.
    #[inline(always)]
    pub fn expand(&self, x: &Vec7<T>) -> ([T; 4], [T; 4]) {
        let e3 = self.e3_0 + self.slope(x);
        ([x[0], x[1], x[2], e3], [x[3], x[4], x[5], x[6]])
    }

    /// The linear part of [`Chart::expand`], for a tangent or a Taylor coefficient of
    /// order `≥ 1`: `e₃ = w·x`.
    #[inline(always)]
    pub fn expand_linear(&self, x: &Vec7<T>) -> ([T; 4], [T; 4]) {
        ([x[0], x[1], x[2], self.slope(x)], [x[3], x[4], x[5], x[6]])
    }

    /// Residual of the Study quadric and the six leg equations.
    #[inline(always)]
    pub fn residual(&self, p: &Params<T>, x: &Vec7<T>) -> Vec7<T> {
        let (e, g) = self.expand(x);
        let ee = dot(&e, &e);
        let mut f = [T::ZERO; UNKNOWNS];
        f[0] = dot(&e, &g);
        for i in 0..6 {
            let u = leg_u(p, i, &e, &g);
            f[1 + i] = dot(&u, &u).sub_mul(p.lambda[i], ee);
        }
        f
    }

    /// Residual and Jacobian with respect to the patch coordinates.
    #[inline(always)]
    pub fn evaluate(&self, p: &Params<T>, x: &Vec7<T>) -> (Vec7<T>, Mat7<T>) {
        let mut jac = [[T::ZERO; UNKNOWNS]; UNKNOWNS];
        let f = self.evaluate_into(p, x, &mut jac);
        (f, jac)
    }

    /// [`Chart::evaluate`] writing the Jacobian into `jac` (every entry is overwritten).
    #[inline(always)]
    pub fn evaluate_into(&self, p: &Params<T>, x: &Vec7<T>, jac: &mut Mat7<T>) -> Vec7<T> {
        let (e, g) = self.expand(x);
        let ee = dot(&e, &e);
        let mut f = [T::ZERO; UNKNOWNS];
        // Study quadric e·g: ∂/∂e = g, ∂/∂g = e.
        f[0] = dot(&e, &g);
        self.put_row(&mut jac[0], &g, &e);
        for i in 0..6 {
            let u = leg_u(p, i, &e, &g);
            let lam = p.lambda[i];
            f[1 + i] = dot(&u, &u).sub_mul(lam, ee);
            // ∂F/∂e = 2 Kᵀu − 2λe = −2 K u − 2λe (K is skew), ∂F/∂g = 4u.
            let ku = apply_k(&p.d[i], &p.s[i], &u);
            let de: [T; 4] = build(T::ZERO, |k| (ku[k] + lam * e[k]) * -2.0);
            let dg: [T; 4] = build(T::ZERO, |k| u[k] * 4.0);
            self.put_row(&mut jac[1 + i], &de, &dg);
        }
        f
    }

    /// One Jacobian row from the gradients in the full coordinates `(e, g)`.
    #[inline(always)]
    fn put_row(&self, r: &mut Vec7<T>, de: &[T; 4], dg: &[T; 4]) {
        for k in 0..3 {
            r[k] = de[k].add_mul(de[3], self.w[k]);
        }
        for k in 0..4 {
            r[3 + k] = dg[k].add_mul(de[3], self.w[3 + k]);
        }
    }
}

/// `u_i = 2g + K_i e`.
#[inline(always)]
pub(super) fn leg_u<T: Field>(p: &Params<T>, i: usize, e: &[T; 4], g: &[T; 4]) -> [T; 4] {
    let ke = apply_k(&p.d[i], &p.s[i], e);
    build(T::ZERO, |k| g[k] * 2.0 + ke[k])
}

/// A point as a plain array.
#[inline(always)]
pub(super) fn to_array(x: &Point) -> Vec7 {
    std::array::from_fn(|i| x[i])
}

/// `|x|²` summed over the real and imaginary parts.
#[inline(always)]
pub(super) fn norm_sqr(x: &Vec7) -> f64 {
    x.iter().map(|z| z.norm_sqr()).sum()
}
