//! The Newton system of the six leg equations, solved by eliminating the translation.
//!
//! Row `i` of the system is `r_i · δt + m_i · δθ = y_i` with `r_i` the leg vector and
//! `m_i = R b_i × r_i` (the leg Jacobian of [`crate::jacobian`] with its rows scaled by the
//! leg lengths). Three legs `S = {a, b, e}` whose directions span space determine `δt`
//! from `δθ`:
//!
//! `δt = A⁻¹ (y_S − B δθ)`, with `A` the rows `r_S`, `B` the rows `m_S`,
//!
//! and the other three legs `T` then give a 3×3 system in `δθ` alone (the Schur
//! complement of `A`):
//!
//! `(m_t − Σ_k λ_tk m_k) · δθ = y_t − Σ_k λ_tk y_k`, `λ_t = r_t A⁻¹`, `t ∈ T`,
//!
//! where `λ_t` writes leg `t`'s vector in terms of the three legs of `S`. Both 3×3
//! inverses are adjugates (cross products over a determinant), so the whole solve is two
//! divisions and independent multiply–adds, with no pivot search or row exchange on the
//! critical path. Of the two alternating triples `{0, 2, 4}` and `{1, 3, 5}` the one whose
//! leg directions enclose the larger volume is used; when even that volume is below
//! [`MIN_VOLUME`] the caller falls back to pivoted elimination.

use crate::Vector3;

/// Smallest volume `|det[r̂_a, r̂_b, r̂_e]|` of the chosen triple's unit leg directions
/// for which the translation block is eliminated; below it, the 3×3 block is too close to
/// singular to be used as a pivot and the full pivoted elimination is used instead.
pub(crate) const MIN_VOLUME: f64 = 1e-3;

/// Solves the six rows `r_i · δt + m_i · δθ = y_i` for `[δt, δθ]`, given the leg lengths
/// `c_i = |r_i|`. `None` when neither triple is well enough conditioned to be eliminated
/// or the result is not finite (a singular system); the caller then uses pivoted
/// elimination.
#[inline(always)]
pub(crate) fn solve_legs(
    r: &[Vector3<f64>; 6],
    m: &[Vector3<f64>; 6],
    c: &[f64; 6],
    y: &[f64; 6],
) -> Option<[f64; 6]> {
    let even = r[2].cross(&r[4]);
    let odd = r[3].cross(&r[5]);
    let (det_even, det_odd) = (r[0].dot(&even), r[1].dot(&odd));
    let (scale_even, scale_odd) = (c[0] * c[2] * c[4], c[1] * c[3] * c[5]);
    // The larger of the two normalized volumes, compared without dividing.
    // `is_well_posed` is false for NaN too.
    let is_well_posed = |det: f64, scale: f64| det.abs() >= MIN_VOLUME * scale;
    let x = if det_even.abs() * scale_odd >= det_odd.abs() * scale_even {
        if !is_well_posed(det_even, scale_even) {
            return None;
        }
        eliminate_through::<0>(r, m, y, &even, det_even)
    } else {
        if !is_well_posed(det_odd, scale_odd) {
            return None;
        }
        eliminate_through::<1>(r, m, y, &odd, det_odd)
    };
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The solve with `S = {O, O + 2, O + 4}` and `T` the other three legs, given
/// `k0 = r_{O+2} × r_{O+4}` and `det = r_O · k0`.
#[inline(always)]
fn eliminate_through<const O: usize>(
    r: &[Vector3<f64>; 6],
    m: &[Vector3<f64>; 6],
    y: &[f64; 6],
    k0: &Vector3<f64>,
    det: f64,
) -> [f64; 6] {
    let (a, b, e) = (O, O + 2, O + 4);
    // A⁻¹ = [k0 k1 k2] / det, the adjugate's columns.
    let k1 = r[e].cross(&r[a]);
    let k2 = r[a].cross(&r[b]);
    let inv_det = 1.0 / det;
    let k = [*k0, k1, k2];
    let (s0, g0) = schur_row::<O>(r, m, y, &k, inv_det, (O + 1) % 6);
    let (s1, g1) = schur_row::<O>(r, m, y, &k, inv_det, (O + 3) % 6);
    let (s2, g2) = schur_row::<O>(r, m, y, &k, inv_det, (O + 5) % 6);
    let e0 = s1.cross(&s2);
    let dtheta = (e0 * g0 + s2.cross(&s0) * g1 + s0.cross(&s1) * g2) * (1.0 / s0.dot(&e0));
    let v0 = y[a] - m[a].dot(&dtheta);
    let v1 = y[b] - m[b].dot(&dtheta);
    let v2 = y[e] - m[e].dot(&dtheta);
    let dt = (k0 * v0 + k1 * v1 + k2 * v2) * inv_det;
    [dt.x, dt.y, dt.z, dtheta.x, dtheta.y, dtheta.z]
}

/// Row `t` of the Schur complement of the block `S = {O, O + 2, O + 4}` and its
/// right-hand side, with `λ_t = r_t A⁻¹ = r_t [k0 k1 k2] / det`.
#[inline(always)]
fn schur_row<const O: usize>(
    r: &[Vector3<f64>; 6],
    m: &[Vector3<f64>; 6],
    y: &[f64; 6],
    k: &[Vector3<f64>; 3],
    inv_det: f64,
    t: usize,
) -> (Vector3<f64>, f64) {
    let (a, b, e) = (O, O + 2, O + 4);
    let l0 = r[t].dot(&k[0]) * inv_det;
    let l1 = r[t].dot(&k[1]) * inv_det;
    let l2 = r[t].dot(&k[2]) * inv_det;
    let row = m[t] - m[a] * l0 - m[b] * l1 - m[e] * l2;
    (row, y[t] - l0 * y[a] - l1 * y[b] - l2 * y[e])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};

    /// A system from leg-like rows: `r_i` around a cone, `m_i` arbitrary.
    fn system(seed: u64) -> ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]) {
        let mut x = seed as f64 * 0.618_033_988_75;
        let mut next = move || {
            x = (x * 9.869_604_401 + 0.137).fract();
            x - 0.5
        };
        let r = std::array::from_fn(|i| {
            let a = i as f64 * 1.047 + next() * 0.4;
            Vector3::new(
                0.3 * a.cos() + 0.1 * next(),
                0.3 * a.sin(),
                0.7 + 0.2 * next(),
            )
        });
        let m = std::array::from_fn(|_| Vector3::new(next(), next(), next()) * 0.5);
        let y = std::array::from_fn(|_| next() * 1e-3);
        (r, m, y)
    }

    #[test]
    fn agrees_with_lu_on_leg_like_systems() {
        for seed in 1..200 {
            let (r, m, y) = system(seed);
            let c = r.map(|v| v.norm());
            let x = solve_legs(&r, &m, &c, &y).expect("well-conditioned triple");
            let a = Matrix6::from_fn(|i, j| if j < 3 { r[i][j] } else { m[i][j - 3] });
            let expected = a.lu().solve(&Vector6::from_column_slice(&y)).unwrap();
            let scale = expected.amax();
            for k in 0..6 {
                assert!((x[k] - expected[k]).abs() <= 1e-12 * scale, "seed {seed}");
            }
        }
    }

    #[test]
    fn coplanar_leg_directions_are_left_to_pivoted_elimination() {
        let (mut r, m, y) = system(7);
        for v in r.iter_mut() {
            v.z = 0.0; // all six leg vectors in one plane: no triple spans space
        }
        let c = r.map(|v| v.norm());
        assert_eq!(solve_legs(&r, &m, &c, &y), None);
    }

    #[test]
    fn singular_rotation_block_is_refused() {
        let (r, mut m, y) = system(3);
        m = m.map(|_| Vector3::new(1.0, 0.0, 0.0)); // δθ_y, δθ_z undetermined
        let c = r.map(|v| v.norm());
        assert_eq!(solve_legs(&r, &m, &c, &y), None);
    }
}
