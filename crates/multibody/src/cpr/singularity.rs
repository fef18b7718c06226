//! Singularity measures of the CPR's constraint Jacobian `φ_q` (seed, step 5 of the
//! algorithm: a singular configuration is detected by the determinant of `φ_q`).

use nalgebra::{DMatrix, SVector};

use super::equations::N;
use super::model::CprModel;

/// Condition number of `φ_q` above which [`SingularityMeasure::is_near_singular`] says
/// yes. Away from singularities a well-proportioned robot has a condition number of a few
/// tens to a few hundreds; it grows as the inverse of the distance to a singularity
/// (1 mm or 1 mrad away gives about 10⁴–10⁵ for a robot of half-metre size).
pub const SINGULAR_CONDITION: f64 = 1e6;

/// How close a configuration is to a singularity of `φ_q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMeasure {
    /// `det φ_q` (rows and columns in the seed's order, see [`crate::cpr`]).
    pub determinant: f64,
    /// `log10 |det φ_q|` from the singular values (no overflow or underflow).
    pub log10_abs_det: f64,
    /// 2-norm condition number `σ_max / σ_min` (infinite when `σ_min = 0`).
    pub condition_number: f64,
    /// Smallest singular value of `φ_q`.
    pub min_singular_value: f64,
}

impl SingularityMeasure {
    /// Whether the condition number exceeds `threshold` (or is not finite).
    pub fn is_near_singular(&self, threshold: f64) -> bool {
        self.condition_number.is_nan() || self.condition_number > threshold
    }
}

impl CprModel {
    /// Determinant and conditioning of `φ_q` at coordinates `q` (a full SVD of the
    /// 49×49 matrix: for monitoring, not for the inner loop).
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use stewart_multibody::cpr::{hexagonal_layout, CprModel, SINGULAR_CONDITION};
    /// let (base, platform) = hexagonal_layout(0.3, 0.25, 0.2, 0.2);
    /// let model = CprModel::new(&base, &platform).unwrap();
    /// let q = model.initial_q(&Isometry3::translation(0.0, 0.0, 0.5)).unwrap();
    /// let m = model.singularity(&q);
    /// assert!(!m.is_near_singular(SINGULAR_CONDITION));
    /// ```
    pub fn singularity(&self, q: &SVector<f64, N>) -> SingularityMeasure {
        let jac = DMatrix::from_column_slice(N, N, self.phi_q(q).as_slice());
        let determinant = jac.clone().lu().determinant();
        let sv = jac.singular_values();
        let (smax, smin) = (sv.max(), sv.min());
        let log10_abs_det = sv.iter().map(|s| s.log10()).sum();
        let condition_number = if smin > 0.0 {
            smax / smin
        } else {
            f64::INFINITY
        };
        SingularityMeasure {
            determinant,
            log10_abs_det,
            condition_number,
            min_singular_value: smin,
        }
    }
}
