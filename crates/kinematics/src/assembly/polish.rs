//! Real Newton polish of an assembly mode, and its Jacobian condition number.
//!
//! The unknowns are the pose `(t, R)`, updated as `t ← t + δt`, `R ← exp(δθ) R`; the leg
//! Jacobian row `i` is `[u_iᵀ, (R b_i × u_i)ᵀ]` with `u_i = r_ABi / C_i` (the derivative of
//! seed eqs. 2–3).

use nalgebra::{Isometry3, Matrix6, Translation3, UnitQuaternion, Vector3, Vector6};

/// Leg-length residuals `C_i − l_i` and the leg Jacobian at a pose.
fn legs(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    pose: &Isometry3<f64>,
) -> (Vector6<f64>, Matrix6<f64>) {
    let mut res = Vector6::zeros();
    let mut jac = Matrix6::zeros();
    for i in 0..6 {
        let rb = pose.rotation * platform[i];
        let r = pose.translation.vector + rb - base[i];
        let c = r.norm();
        res[i] = c - lengths[i];
        let u = r / c;
        let m = rb.cross(&u);
        for k in 0..3 {
            jac[(i, k)] = u[k];
            jac[(i, 3 + k)] = m[k];
        }
    }
    (res, jac)
}

/// Newton's method on the six leg equations from `pose`, until the residual stops
/// shrinking; returns the best pose met, its residual and the number of Newton steps that
/// led to it.
pub(super) fn polish(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    pose: &Isometry3<f64>,
) -> (Isometry3<f64>, f64, usize) {
    let mut best = (*pose, f64::INFINITY, 0);
    let mut cur = *pose;
    for steps in 0..12 {
        let (res, jac) = legs(base, platform, lengths, &cur);
        let r = res.amax();
        if !r.is_finite() {
            break;
        }
        let shrinking = r < 0.5 * best.1;
        if r < best.1 {
            best = (cur, r, steps);
        }
        if r == 0.0 || !shrinking {
            break;
        }
        let Some(step) = jac.lu().solve(&res) else {
            break;
        };
        let t = cur.translation.vector - step.fixed_rows::<3>(0);
        let dq = UnitQuaternion::from_scaled_axis(-step.fixed_rows::<3>(3).into_owned());
        cur = Isometry3::from_parts(Translation3::from(t), dq * cur.rotation);
    }
    best
}

/// Condition number of the dimensionless leg Jacobian `J diag(1, 1, 1, 1/L, 1/L, 1/L)`,
/// `L` the mean distance of the platform joints from ring 2's origin (1 if zero); the
/// same measure as [`crate::conditioning`]. Infinite at a singularity.
pub(super) fn condition_number(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    pose: &Isometry3<f64>,
) -> f64 {
    let (_, mut jac) = legs(base, platform, lengths, pose);
    let mean: f64 = platform.iter().map(|b| b.norm()).sum::<f64>() / 6.0;
    let l = if mean > 0.0 { mean } else { 1.0 };
    for c in 3..6 {
        jac.column_mut(c).scale_mut(1.0 / l);
    }
    crate::condition_number(&jac)
}
