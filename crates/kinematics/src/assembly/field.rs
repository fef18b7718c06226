//! The complex scalars the tracker computes with: one number ([`Complex64`]) or one number
//! per SIMD lane ([`Lanes`]).
//!
//! The equations, their Jacobian, the Taylor coefficients and the triangular solves are
//! written once, generic over [`Field`]. With `Complex64` they track one path; with
//! [`Lanes`] they track [`LANES`] paths at once. `Lanes<false>` does in each lane exactly
//! the floating-point operations of the one-path code in the same order (the formulas of
//! `num_complex`), so that a lane's results equal the one-path tracker's bit for bit.
//! `Lanes<true>` fuses each product with the sum it feeds (`a b + c` rounded once, for
//! processors with fused multiply-add): fewer instructions and, if anything, smaller
//! rounding errors, but no longer the same bits.

// Lane loops with constant bounds are the form the compiler turns into vector code.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A complex field element as the tracker's formulas need it.
pub trait Field:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
{
    /// `0`.
    const ZERO: Self;

    /// `self + a b`.
    #[inline(always)]
    fn add_mul(self, a: Self, b: Self) -> Self {
        self + a * b
    }

    /// `self − a b`.
    #[inline(always)]
    fn sub_mul(self, a: Self, b: Self) -> Self {
        self - a * b
    }
}

impl Field for Complex64 {
    const ZERO: Self = Complex64::new(0.0, 0.0);
}

/// Paths tracked side by side in [`Lanes`]: four `f64` fill one 256-bit register.
pub const LANES: usize = 4;

/// A per-lane flag.
pub type Mask = [bool; LANES];

/// One lane's real numbers.
pub type Reals = [f64; LANES];

/// [`LANES`] complex numbers, real and imaginary parts in separate arrays so that a
/// complex product is four vector multiplications and two additions (two multiplications
/// and two fused multiply-adds when `FUSED`).
///
/// ```
/// use num_complex::Complex64;
/// use stewart_kinematics::assembly::field::Lanes;
/// let a: Lanes = Lanes::from_fn(|l| Complex64::new(l as f64, 1.0));
/// let b: Lanes = Lanes::splat(Complex64::new(0.5, -2.0));
/// let c = a * b;
/// for l in 0..4 {
///     assert_eq!(c.lane(l), a.lane(l) * b.lane(l));
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes<const FUSED: bool = false> {
    /// Real parts.
    pub re: Reals,
    /// Imaginary parts.
    pub im: Reals,
}

impl<const FUSED: bool> Lanes<FUSED> {
    /// The same number in every lane.
    #[inline(always)]
    pub fn splat(z: Complex64) -> Self {
        Lanes {
            re: [z.re; LANES],
            im: [z.im; LANES],
        }
    }

    /// Lane `l` is `f(l)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> Complex64) -> Self {
        let mut z = Self::ZERO;
        for l in 0..LANES {
            z.set_lane(l, f(l));
        }
        z
    }

    /// Lane `l`.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Complex64 {
        Complex64::new(self.re[l], self.im[l])
    }

    /// Sets lane `l`.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, z: Complex64) {
        self.re[l] = z.re;
        self.im[l] = z.im;
    }

    /// `|z|²` per lane (`re² + im²`, as [`Complex64::norm_sqr`]).
    #[inline(always)]
    pub fn norm_sqr(&self) -> Reals {
        let mut n = [0.0; LANES];
        for l in 0..LANES {
            n[l] = self.re[l] * self.re[l] + self.im[l] * self.im[l];
        }
        n
    }

    /// The complex conjugate divided by a real number per lane, `z̄ / d`.
    #[inline(always)]
    pub fn conj_div(&self, d: &Reals) -> Self {
        let mut z = *self;
        for l in 0..LANES {
            z.re[l] /= d[l];
            z.im[l] = -z.im[l] / d[l];
        }
        z
    }

    /// `if m { a } else { b }` per lane.
    #[inline(always)]
    pub fn select(m: &Mask, a: &Self, b: &Self) -> Self {
        let mut z = *b;
        for l in 0..LANES {
            if m[l] {
                z.re[l] = a.re[l];
                z.im[l] = a.im[l];
            }
        }
        z
    }
}

impl<const FUSED: bool> Field for Lanes<FUSED> {
    const ZERO: Self = Lanes {
        re: [0.0; LANES],
        im: [0.0; LANES],
    };

    #[inline(always)]
    fn add_mul(self, a: Self, b: Self) -> Self {
        if !FUSED {
            return self + a * b;
        }
        let mut z = self;
        for l in 0..LANES {
            z.re[l] = (-a.im[l]).mul_add(b.im[l], a.re[l].mul_add(b.re[l], self.re[l]));
            z.im[l] = a.im[l].mul_add(b.re[l], a.re[l].mul_add(b.im[l], self.im[l]));
        }
        z
    }

    #[inline(always)]
    fn sub_mul(self, a: Self, b: Self) -> Self {
        if !FUSED {
            return self - a * b;
        }
        let mut z = self;
        for l in 0..LANES {
            z.re[l] = a.im[l].mul_add(b.im[l], (-a.re[l]).mul_add(b.re[l], self.re[l]));
            z.im[l] = (-a.im[l]).mul_add(b.re[l], (-a.re[l]).mul_add(b.im[l], self.im[l]));
        }
        z
    }
}

impl<const FUSED: bool> Add for Lanes<FUSED> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, o: Self) -> Self {
        self += o;
        self
    }
}

impl<const FUSED: bool> Sub for Lanes<FUSED> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, o: Self) -> Self {
        self -= o;
        self
    }
}

impl<const FUSED: bool> AddAssign for Lanes<FUSED> {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        for l in 0..LANES {
            self.re[l] += o.re[l];
            self.im[l] += o.im[l];
        }
    }
}

impl<const FUSED: bool> SubAssign for Lanes<FUSED> {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        for l in 0..LANES {
            self.re[l] -= o.re[l];
            self.im[l] -= o.im[l];
        }
    }
}

impl<const FUSED: bool> Mul for Lanes<FUSED> {
    type Output = Self;
    /// `(a + ib)(c + id) = (ac − bd) + i(ad + bc)`, as `num_complex`.
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut z = Self::ZERO;
        for l in 0..LANES {
            if FUSED {
                z.re[l] = self.re[l].mul_add(o.re[l], -(self.im[l] * o.im[l]));
                z.im[l] = self.re[l].mul_add(o.im[l], self.im[l] * o.re[l]);
            } else {
                z.re[l] = self.re[l] * o.re[l] - self.im[l] * o.im[l];
                z.im[l] = self.re[l] * o.im[l] + self.im[l] * o.re[l];
            }
        }
        z
    }
}

impl<const FUSED: bool> Mul<f64> for Lanes<FUSED> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, k: f64) -> Self {
        self *= k;
        self
    }
}

impl<const FUSED: bool> MulAssign<f64> for Lanes<FUSED> {
    #[inline(always)]
    fn mul_assign(&mut self, k: f64) {
        for l in 0..LANES {
            self.re[l] *= k;
            self.im[l] *= k;
        }
    }
}

impl<const FUSED: bool> Neg for Lanes<FUSED> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut z = self;
        for l in 0..LANES {
            z.re[l] = -z.re[l];
            z.im[l] = -z.im[l];
        }
        z
    }
}

/// `[f(0), …, f(N − 1)]` with a plain loop, which is always inlined into the vector code
/// (`std::array::from_fn` may leave a call behind, compiled without the vector
/// instructions).
#[inline(always)]
pub fn build<T: Copy, const N: usize>(zero: T, mut f: impl FnMut(usize) -> T) -> [T; N] {
    let mut a = [zero; N];
    for (i, v) in a.iter_mut().enumerate() {
        *v = f(i);
    }
    a
}

/// `true` in some lane.
#[inline(always)]
pub fn any(m: &Mask) -> bool {
    let mut a = false;
    for &b in m {
        a |= b;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn c() -> impl Strategy<Value = Complex64> {
        (-1e3..1e3f64, -1e3..1e3f64).prop_map(|(re, im)| Complex64::new(re, im))
    }

    fn lanes() -> impl Strategy<Value = Lanes> {
        proptest::array::uniform4(c()).prop_map(|z| Lanes::<false>::from_fn(|l| z[l]))
    }

    proptest! {
        /// Every operation does in each lane exactly what `num_complex` does.
        #[test]
        fn lanes_match_complex64_bit_for_bit(a in lanes(), b in lanes(), k in -1e3..1e3f64) {
            for l in 0..LANES {
                let (x, y) = (a.lane(l), b.lane(l));
                prop_assert_eq!((a + b).lane(l), x + y);
                prop_assert_eq!((a - b).lane(l), x - y);
                prop_assert_eq!((a * b).lane(l), x * y);
                prop_assert_eq!((a * k).lane(l), x * k);
                prop_assert_eq!((-a).lane(l), -x);
                prop_assert_eq!(a.norm_sqr()[l], x.norm_sqr());
                let d = y.norm_sqr();
                prop_assert_eq!(a.conj_div(&b.norm_sqr()).lane(l), x.conj() / d);
                prop_assert_eq!(a.add_mul(b, a).lane(l), x + y * x);
                prop_assert_eq!(a.sub_mul(b, a).lane(l), x - y * x);
            }
        }

        /// The fused lanes round each result once: they differ from the plain products
        /// by no more than the plain products' own rounding.
        #[test]
        fn fused_lanes_agree_with_plain_products(a in lanes(), b in lanes(), c in lanes()) {
            let f = |z: Lanes| Lanes::<true> { re: z.re, im: z.im };
            let (fa, fb, fc) = (f(a), f(b), f(c));
            for l in 0..LANES {
                let (x, y, z) = (a.lane(l), b.lane(l), c.lane(l));
                let bound = 4.0 * f64::EPSILON * (x.norm() * y.norm() + z.norm());
                prop_assert!(((fa * fb).lane(l) - x * y).norm() <= bound);
                prop_assert!((fc.add_mul(fa, fb).lane(l) - (z + x * y)).norm() <= bound);
                prop_assert!((fc.sub_mul(fa, fb).lane(l) - (z - x * y)).norm() <= bound);
            }
        }
    }

    #[test]
    fn select_takes_lanes_by_mask() {
        let a: Lanes = Lanes::splat(Complex64::new(1.0, 2.0));
        let b: Lanes = Lanes::splat(Complex64::new(3.0, 4.0));
        let m = [true, false, false, true];
        let z = Lanes::select(&m, &a, &b);
        assert_eq!(z.lane(0), a.lane(0));
        assert_eq!(z.lane(1), b.lane(1));
        assert_eq!(z.lane(2), b.lane(2));
        assert_eq!(z.lane(3), a.lane(3));
        assert!(super::any(&m) && !super::any(&[false; LANES]));
    }
}
