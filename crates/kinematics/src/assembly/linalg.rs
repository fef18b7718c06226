//! LU factorization with partial pivoting of the 7×7 complex Jacobian, on the stack.
//!
//! The factorization and the two triangular solves are written as one const-generic step
//! per column, so that every loop has constant bounds and unrolls into straight-line code
//! (the tracker factors a Jacobian and solves with it several times per step).

// Index loops with constant bounds are the clearest form of the elimination.
#![allow(clippy::needless_range_loop)]

use super::study::{Jacobian, Point, UNKNOWNS};
use num_complex::Complex64;

const N: usize = UNKNOWNS;

/// `P J = L U`, stored in place (`L` unit lower triangular below the diagonal, `U` with
/// its diagonal inverted).
#[derive(Clone, Copy, Debug)]
pub struct Lu {
    a: Jacobian,
    perm: [usize; N],
}

impl Lu {
    /// Factors `m`; `None` when a pivot is zero or not finite.
    ///
    /// ```
    /// use num_complex::Complex64;
    /// use stewart_kinematics::assembly::linalg::Lu;
    /// use stewart_kinematics::assembly::study::{Jacobian, Point};
    /// let mut m: Jacobian = [[Complex64::new(0.0, 0.0); 7]; 7];
    /// for i in 0..7 {
    ///     m[i][i] = Complex64::new(2.0, 1.0);
    ///     m[i][(i + 1) % 7] = Complex64::new(1.0, 0.0);
    /// }
    /// let b = Point::from_fn(|i, _| Complex64::new(i as f64, -1.0));
    /// let x = Lu::factor(&m).unwrap().solve(&b);
    /// for i in 0..7 {
    ///     let r = m[i][i] * x[i] + m[i][(i + 1) % 7] * x[(i + 1) % 7] - b[i];
    ///     assert!(r.norm() < 1e-14);
    /// }
    /// ```
    #[inline]
    pub fn factor(m: &Jacobian) -> Option<Lu> {
        let mut lu = Lu {
            a: *m,
            perm: [0; N],
        };
        lu.factor_in_place().then_some(lu)
    }

    /// A factorization of the zero matrix, to be overwritten through
    /// [`Lu::matrix_mut`] and [`Lu::factor_in_place`].
    pub(super) fn empty() -> Lu {
        Lu {
            a: [[Complex64::new(0.0, 0.0); N]; N],
            perm: [0; N],
        }
    }

    /// The stored matrix, to write a new one into before [`Lu::factor_in_place`].
    #[inline(always)]
    pub(super) fn matrix_mut(&mut self) -> &mut Jacobian {
        &mut self.a
    }

    /// Factors the stored matrix in place; `false` when a pivot is zero or not finite
    /// (the contents are then unusable).
    #[inline]
    pub(super) fn factor_in_place(&mut self) -> bool {
        self.perm = [0, 1, 2, 3, 4, 5, 6];
        self.eliminate::<0>()
            && self.eliminate::<1>()
            && self.eliminate::<2>()
            && self.eliminate::<3>()
            && self.eliminate::<4>()
            && self.eliminate::<5>()
            && self.eliminate::<6>()
    }

    /// Column `K` of the elimination: pivot search, row swap, multipliers, update.
    #[inline(always)]
    fn eliminate<const K: usize>(&mut self) -> bool {
        let a = &mut self.a;
        let mut p = K;
        let mut best = a[K][K].norm_sqr();
        for i in K + 1..N {
            let v = a[i][K].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return false;
        }
        if p != K {
            a.swap(K, p);
            self.perm.swap(K, p);
        }
        let inv = a[K][K].conj() / best;
        a[K][K] = inv;
        let pivot = a[K];
        for i in K + 1..N {
            let f = a[i][K] * inv;
            a[i][K] = f;
            for j in K + 1..N {
                a[i][j] -= f * pivot[j];
            }
        }
        true
    }

    /// Solves `J x = b`.
    #[inline]
    pub fn solve(&self, b: &Point) -> Point {
        Point::from(self.solve_array(&std::array::from_fn(|i| b[i])))
    }

    /// Solves `J x = b` for plain arrays.
    #[inline(always)]
    pub(super) fn solve_array(&self, b: &[Complex64; N]) -> [Complex64; N] {
        let mut y: [Complex64; N] = std::array::from_fn(|i| b[self.perm[i]]);
        self.forward::<1>(&mut y);
        self.forward::<2>(&mut y);
        self.forward::<3>(&mut y);
        self.forward::<4>(&mut y);
        self.forward::<5>(&mut y);
        self.forward::<6>(&mut y);
        self.backward::<6>(&mut y);
        self.backward::<5>(&mut y);
        self.backward::<4>(&mut y);
        self.backward::<3>(&mut y);
        self.backward::<2>(&mut y);
        self.backward::<1>(&mut y);
        self.backward::<0>(&mut y);
        y
    }

    /// Row `I` of `L y = P b`.
    #[inline(always)]
    fn forward<const I: usize>(&self, y: &mut [Complex64; N]) {
        let mut s = y[I];
        for j in 0..I {
            s -= self.a[I][j] * y[j];
        }
        y[I] = s;
    }

    /// Row `I` of `U x = y`.
    #[inline(always)]
    fn backward<const I: usize>(&self, y: &mut [Complex64; N]) {
        let mut s = y[I];
        for j in I + 1..N {
            s -= self.a[I][j] * y[j];
        }
        y[I] = s * self.a[I][I];
    }
}
