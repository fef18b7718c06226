//! A 6×6 linear solve by Gaussian elimination with partial pivoting, on the stack.
//!
//! The Newton step of [`super::newton`] solves one 6×6 system per iteration; this
//! straight-line elimination is several times faster than a general LU factorization
//! object for that single use and allocates nothing.

// Index loops with constant bounds are the clearest form of the elimination.
#![allow(clippy::needless_range_loop)]

/// Solves `a x = b` in place: on return `b` holds `x`. `a` is row-major and destroyed.
/// Returns `false` when a pivot is zero or not finite (a singular matrix).
#[inline(always)]
pub(crate) fn solve6(a: &mut [[f64; 6]; 6], b: &mut [f64; 6]) -> bool {
    let mut inv_diag = [0.0; 6];
    // Every loop has a constant trip count so that the compiler unrolls it fully and the
    // array indices need no bounds checks; the `i > k` tests fold away once unrolled.
    for k in 0..6 {
        // Partial pivoting: the largest entry of column k at or below the diagonal.
        let mut p = k;
        let mut best = a[k][k].abs();
        for i in 0..6 {
            if i > k {
                let v = a[i][k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return false;
        }
        if p != k {
            a.swap(p, k);
            b.swap(p, k);
        }
        let inv = 1.0 / a[k][k];
        inv_diag[k] = inv;
        let pivot_row = a[k];
        for i in 0..6 {
            if i > k {
                let m = a[i][k] * inv;
                for j in 0..6 {
                    if j > k {
                        a[i][j] -= m * pivot_row[j];
                    }
                }
                b[i] -= m * b[k];
            }
        }
    }
    for kk in 0..6 {
        let k = 5 - kk;
        let mut s = b[k];
        for j in 0..6 {
            if j > k {
                s -= a[k][j] * b[j];
            }
        }
        b[k] = s * inv_diag[k];
    }
    b.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::solve6;
    use nalgebra::{Matrix6, Vector6};

    #[test]
    fn agrees_with_nalgebra_lu() {
        let m = Matrix6::from_fn(|i, j| {
            ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 0.5 } else { 0.0 }
        });
        let rhs = Vector6::from_fn(|i, _| i as f64 - 2.5);
        let expected = m.lu().solve(&rhs).unwrap();
        let mut a = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                a[i][j] = m[(i, j)];
            }
        }
        let mut b: [f64; 6] = std::array::from_fn(|i| rhs[i]);
        assert!(solve6(&mut a, &mut b));
        for i in 0..6 {
            assert!((b[i] - expected[i]).abs() < 1e-12 * expected.amax());
        }
        // The residual of the solution is at rounding level.
        let x = Vector6::from_column_slice(&b);
        assert!((m * x - rhs).amax() < 1e-12);
    }

    #[test]
    fn singular_matrix_is_refused() {
        let mut a = [[1.0; 6]; 6];
        let mut b = [1.0; 6];
        assert!(!solve6(&mut a, &mut b));
    }
}
