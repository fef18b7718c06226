//! Singularity measures of the CPR's constraint Jacobian `φ_q` (seed, step 5 of the
//! algorithm: a singular configuration is detected by the determinant of `φ_q`).

use nalgebra::{DMatrix, SMatrix, SVector};

use super::equations::{leg_equations, ring_normalization, Ring, DRIVER_ROWS, N, NORM_ROWS};
use super::model::CprModel;
use super::schur::{eliminate_leg, leg_determinant};

/// Condition number of `φ_q` above which a configuration counts as near-singular
/// ([`SingularityMeasure::is_near_singular`]). It grows as the inverse of the distance to
/// a singularity. For the hexagonal reference robot (rings 0.30 m / 0.25 m, joint pairs
/// ±0.2 rad, ring 2 at 0.5 m) it is 29 at home, 4.6·10² at 4° of yaw from the 90°
/// singularity, 3.1·10³ at 0.6° and 3.3·10⁴ at 1 mrad; with both rings in one plane it is
/// 2.6·10³ at 1 mm above it. 10⁴ thus flags about 3 mrad from that singularity.
///
/// `φ_q` mixes rows in metres (joint coincidences, drivers) with dimensionless ones (Euler
/// normalizations, perpendicularity) and columns in metres with Euler-parameter columns,
/// so its condition number depends on the unit of length: the threshold is calibrated for
/// robots of metre size, in metres. The leg Jacobian's measure in `stewart-kinematics`
/// (`conditioning`) is the dimensionless one.
pub const SINGULAR_CONDITION: f64 = 1e4;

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

    /// `det φ_q` by block elimination (the product of the legs' `det D_k` and of the 7×7
    /// Schur complement, with the sign of the row reordering): a few microseconds, no
    /// allocation; falls back to a dense LU when a leg block is singular.
    pub fn determinant(&self, q: &SVector<f64, N>) -> f64 {
        let ring = Ring::read(q);
        let mut det = ROW_ORDER_SIGN;
        let mut schur = SMatrix::<f64, 7, 7>::zeros();
        for k in 0..6 {
            let leg = leg_equations(self, k, q, &ring, 0.0);
            match eliminate_leg(&leg) {
                Some(elim) => schur.set_row(k, &elim.schur_row),
                None => {
                    return DMatrix::from_column_slice(N, N, self.phi_q(q).as_slice())
                        .lu()
                        .determinant()
                }
            }
            det *= leg_determinant(&leg);
        }
        schur.set_row(6, &ring_normalization(&ring).1);
        det * schur.determinant()
    }
}

/// The φ row of each row of the block-ordered matrix: per leg its seven own rows (joint,
/// perpendicularity, normalization, point on axis), then the six drivers and ring 2's
/// normalization.
const fn block_row_order() -> [usize; N] {
    let mut order = [0; N];
    let mut k = 0;
    while k < 6 {
        let own = [
            6 * k,
            6 * k + 1,
            6 * k + 2,
            6 * k + 3,
            NORM_ROWS + k,
            6 * k + 4,
            6 * k + 5,
        ];
        let mut r = 0;
        while r < 7 {
            order[7 * k + r] = own[r];
            r += 1;
        }
        order[42 + k] = DRIVER_ROWS + k;
        k += 1;
    }
    order[48] = NORM_ROWS + 6;
    order
}

/// Sign of the permutation [`block_row_order`] (parity of its inversions).
const ROW_ORDER_SIGN: f64 = {
    let order = block_row_order();
    let mut inversions = 0;
    let mut i = 0;
    while i < N {
        let mut j = i + 1;
        while j < N {
            if order[i] > order[j] {
                inversions += 1;
            }
            j += 1;
        }
        i += 1;
    }
    if inversions % 2 == 0 {
        1.0
    } else {
        -1.0
    }
};
