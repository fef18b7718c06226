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
    // One elimination step per column, each with its column index as a constant so that
    // every loop has constant bounds and unrolls into straight-line code.
    let mut inv = [0.0; 6];
    eliminate::<0>(a, b, &mut inv)
        && eliminate::<1>(a, b, &mut inv)
        && eliminate::<2>(a, b, &mut inv)
        && eliminate::<3>(a, b, &mut inv)
        && eliminate::<4>(a, b, &mut inv)
        && eliminate::<5>(a, b, &mut inv)
        && {
            back_substitute::<5>(a, b, &inv);
            back_substitute::<4>(a, b, &inv);
            back_substitute::<3>(a, b, &inv);
            back_substitute::<2>(a, b, &inv);
            back_substitute::<1>(a, b, &inv);
            back_substitute::<0>(a, b, &inv);
            b.iter().all(|v| v.is_finite())
        }
}

/// Column `K` of the forward elimination with partial pivoting.
#[inline(always)]
fn eliminate<const K: usize>(a: &mut [[f64; 6]; 6], b: &mut [f64; 6], inv: &mut [f64; 6]) -> bool {
    let mut p = K;
    let mut best = a[K][K].abs();
    for i in (K + 1)..6 {
        let v = a[i][K].abs();
        if v > best {
            best = v;
            p = i;
        }
    }
    if !(best > 0.0 && best.is_finite()) {
        return false;
    }
    if p != K {
        a.swap(p, K);
        b.swap(p, K);
    }
    let d = 1.0 / a[K][K];
    inv[K] = d;
    let pivot = a[K];
    for i in (K + 1)..6 {
        let m = a[i][K] * d;
        for j in (K + 1)..6 {
            a[i][j] -= m * pivot[j];
        }
        b[i] -= m * b[K];
    }
    true
}

/// Row `K` of the back substitution.
#[inline(always)]
fn back_substitute<const K: usize>(a: &[[f64; 6]; 6], b: &mut [f64; 6], inv: &[f64; 6]) {
    let mut s = b[K];
    for j in (K + 1)..6 {
        s -= a[K][j] * b[j];
    }
    b[K] = s * inv[K];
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
