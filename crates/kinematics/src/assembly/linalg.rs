//! LU factorization with partial pivoting of the 7×7 complex Jacobian, on the stack.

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
    pub fn factor(m: &Jacobian) -> Option<Lu> {
        let mut a = *m;
        let mut perm = [0, 1, 2, 3, 4, 5, 6];
        for k in 0..N {
            let mut p = k;
            let mut best = a[k][k].norm_sqr();
            for (i, row) in a.iter().enumerate().skip(k + 1) {
                let v = row[k].norm_sqr();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return None;
            }
            a.swap(k, p);
            perm.swap(k, p);
            let inv = a[k][k].inv();
            a[k][k] = inv;
            let (top, rest) = a.split_at_mut(k + 1);
            let pivot_row = &top[k];
            for row in rest.iter_mut() {
                let f = row[k] * inv;
                row[k] = f;
                for j in k + 1..N {
                    row[j] -= f * pivot_row[j];
                }
            }
        }
        Some(Lu { a, perm })
    }

    /// Solves `J x = b`.
    pub fn solve(&self, b: &Point) -> Point {
        let mut y = [Complex64::new(0.0, 0.0); N];
        for i in 0..N {
            let mut s = b[self.perm[i]];
            for (j, yj) in y.iter().enumerate().take(i) {
                s -= self.a[i][j] * yj;
            }
            y[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = y[i];
            for (aij, yj) in self.a[i].iter().zip(y.iter()).skip(i + 1) {
                s -= aij * yj;
            }
            y[i] = s * self.a[i][i];
        }
        Point::from(y)
    }
}
