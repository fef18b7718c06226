//! The 6×6 leg Jacobian and singularity measures.

use crate::{leg_vectors, Geometry};
use nalgebra::{Isometry3, Matrix6};

/// Condition number above which a pose counts as near-singular in
/// [`is_near_singular`]: the relative error of the pose (in the dimensionless units of
/// [`conditioning`]) may then be up to a thousand times the relative error of the leg
/// lengths.
pub const DEFAULT_SINGULAR_CONDITION: f64 = 1.0e3;

/// The leg Jacobian: `δC = J [δt; δθ]`, with `δt` the change of ring 2's position and `δθ`
/// a small rotation vector in the ring-1 frame (`R ← exp(δθ) R`).
///
/// Row `i` is `[u_iᵀ, (R b_i × u_i)ᵀ]` with `u_i = r_ABi / C_i`, the derivative of seed
/// eq. (3). Its inverse is the Jacobian of the forward kinematics.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, jacobian};
/// let g = builtin_cpr();
/// let j = jacobian(&g, &g.home_pose());
/// assert!(j.determinant().abs() > 1e-6);
/// ```
pub fn jacobian(g: &Geometry, pose: &Isometry3<f64>) -> Matrix6<f64> {
    let r = leg_vectors(g, pose);
    let rot = pose.rotation.to_rotation_matrix();
    let mut j = Matrix6::zeros();
    for (i, (ri, bi)) in r.iter().zip(g.platform()).enumerate() {
        let u = ri / ri.norm();
        let m = (rot * bi).cross(&u);
        j.fixed_view_mut::<1, 3>(i, 0).copy_from(&u.transpose());
        j.fixed_view_mut::<1, 3>(i, 3).copy_from(&m.transpose());
    }
    j
}

/// 2-norm condition number `σ_max / σ_min` of a 6×6 matrix (infinite when singular or
/// when the matrix holds a non-finite entry, e.g. the Jacobian of a zero-length leg).
pub fn condition_number(j: &Matrix6<f64>) -> f64 {
    if !j.iter().all(|v| v.is_finite()) {
        return f64::INFINITY;
    }
    let sv = j.singular_values();
    let (max, min) = (sv.max(), sv.min());
    if min > 0.0 && min.is_finite() {
        max / min
    } else {
        f64::INFINITY
    }
}

/// Singularity measures of a pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioning {
    /// Determinant of the leg Jacobian [`jacobian`] (m³, it changes sign across a
    /// singularity).
    pub determinant: f64,
    /// Condition number of the dimensionless Jacobian `J diag(1, 1, 1, 1/L, 1/L, 1/L)`, with
    /// `L` the [`Geometry::characteristic_length`], so that rotations count as the
    /// displacement they cause at the joints.
    pub condition_number: f64,
}

/// Determinant and dimensionless condition number of the leg Jacobian at `pose`.
pub fn conditioning(g: &Geometry, pose: &Isometry3<f64>) -> Conditioning {
    let mut j = jacobian(g, pose);
    let determinant = if j.iter().all(|v| v.is_finite()) {
        j.determinant()
    } else {
        f64::NAN
    };
    let inv_l = 1.0 / g.characteristic_length();
    for c in 3..6 {
        j.column_mut(c).scale_mut(inv_l);
    }
    Conditioning {
        determinant,
        condition_number: condition_number(&j),
    }
}

/// Whether `pose` is near a singularity: the dimensionless condition number exceeds
/// `max_condition` (use [`DEFAULT_SINGULAR_CONDITION`] unless the application knows
/// better).
pub fn is_near_singular(g: &Geometry, pose: &Isometry3<f64>, max_condition: f64) -> bool {
    let c = conditioning(g, pose).condition_number;
    c.is_nan() || c > max_condition
}
