//! Singularity measures of the CPR's constraint Jacobian `φ_q` (seed, step 5 of the
//! algorithm: a singular configuration is detected by the determinant of `φ_q`).

use nalgebra::{DMatrix, SMatrix, SVector};

use super::equations::{leg_equations, ring_normalization, Ring, DRIVER_ROWS, N, NORM_ROWS};
use super::model::CprModel;
use super::schur::{eliminate_leg, leg_determinant};

/// Scaled condition number of `φ_q` ([`SingularityMeasure::scaled_condition_number`])
/// above which a configuration counts as near-singular
/// ([`SingularityMeasure::is_near_singular`]). It grows as the inverse of the distance to
/// a singularity. For the hexagonal reference robot (rings 0.30 m / 0.25 m, joint pairs
/// ±0.2 rad, ring 2 at 0.5 m) it is 94 at home, 1.0·10³ at 4° of yaw from the 90°
/// singularity, 6.8·10³ at 0.6°, 2.4·10⁴ at 3 mrad and 7.1·10⁴ at 1 mrad; with both rings
/// in one plane it is 2.4·10³ at 1 mm above it. 2·10⁴ thus flags about 3.5 mrad from that
/// singularity — and the same configurations of any scaled copy of the robot, in any unit
/// of length.
///
/// The unscaled [`SingularityMeasure::condition_number`] depends on the unit: `φ_q` mixes
/// rows in metres (joint coincidences, drivers) with dimensionless ones (Euler
/// normalizations, perpendicularity), and columns in metres with Euler-parameter columns.
/// For the reference robot at home it is 29 in metres, 4.9·10² for a copy ten times the
/// size and 1.8·10⁴ for a copy a thousand times smaller.
pub const SINGULAR_CONDITION: f64 = 2e4;

/// How close a configuration is to a singularity of `φ_q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMeasure {
    /// `det φ_q` (rows and columns in the seed's order, see [`crate::cpr`]).
    pub determinant: f64,
    /// `log10 |det φ_q|` from the singular values (no overflow or underflow).
    pub log10_abs_det: f64,
    /// 2-norm condition number `σ_max / σ_min` (infinite when `σ_min = 0`) of `φ_q` as
    /// it stands, lengths in metres: it changes with the unit of length.
    pub condition_number: f64,
    /// The condition number of `φ_q` with lengths counted in units of the robot's size `L`
    /// ([`CprModel::unit_length`]): rows in metres divided by `L`, translation columns
    /// multiplied by `L`. It is the same for a robot and any scaled copy of it, in any unit.
    pub scaled_condition_number: f64,
    /// Smallest singular value of `φ_q`.
    pub min_singular_value: f64,
}

impl SingularityMeasure {
    /// Whether the scaled condition number exceeds `threshold` (or is not finite).
    pub fn is_near_singular(&self, threshold: f64) -> bool {
        self.scaled_condition_number.is_nan() || self.scaled_condition_number > threshold
    }
}

/// Whether row `i` of `φ` is in metres (joint coincidences, points on the leg axes,
/// drivers); the others (perpendicularities, Euler normalizations) are dimensionless.
fn row_in_metres(i: usize) -> bool {
    (DRIVER_ROWS..NORM_ROWS).contains(&i) || (i < DRIVER_ROWS && i % 6 != 3)
}

/// Whether coordinate `j` is a translation (metres); the others are Euler parameters.
fn column_in_metres(j: usize) -> bool {
    j % 7 < 3
}

/// The 2-norm condition number from singular values (infinite when one is zero).
fn condition(sv: &nalgebra::DVector<f64>) -> f64 {
    let (smax, smin) = (sv.max(), sv.min());
    if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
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
        let l = self.unit_length();
        let scaled = DMatrix::from_fn(N, N, |i, j| {
            let r = if row_in_metres(i) { 1.0 / l } else { 1.0 };
            let c = if column_in_metres(j) { l } else { 1.0 };
            jac[(i, j)] * r * c
        });
        let sv = jac.singular_values();
        let log10_abs_det = sv.iter().map(|s| s.log10()).sum();
        SingularityMeasure {
            determinant,
            log10_abs_det,
            condition_number: condition(&sv),
            scaled_condition_number: condition(&scaled.singular_values()),
            min_singular_value: sv.min(),
        }
    }

    /// [`SingularityMeasure::scaled_condition_number`] alone (one SVD of the 49×49
    /// scaled `φ_q`, singular values only): the measure step 5's singularity test needs
    /// along a move.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use stewart_multibody::cpr::{hexagonal_layout, CprModel};
    /// let (base, platform) = hexagonal_layout(0.3, 0.25, 0.2, 0.2);
    /// let model = CprModel::new(&base, &platform).unwrap();
    /// let q = model.initial_q(&Isometry3::translation(0.0, 0.0, 0.5)).unwrap();
    /// let c = model.scaled_condition_number(&q);
    /// assert_eq!(c, model.singularity(&q).scaled_condition_number);
    /// ```
    pub fn scaled_condition_number(&self, q: &SVector<f64, N>) -> f64 {
        let jac = self.phi_q(q);
        let l = self.unit_length();
        let scaled = DMatrix::from_fn(N, N, |i, j| {
            let r = if row_in_metres(i) { 1.0 / l } else { 1.0 };
            let c = if column_in_metres(j) { l } else { 1.0 };
            jac[(i, j)] * r * c
        });
        condition(&scaled.singular_values())
    }

    /// The robot's size for [`SingularityMeasure::scaled_condition_number`]: the mean
    /// distance of ring 2's joints from its origin (as the dimensionless leg Jacobian of
    /// `stewart-kinematics`), or 1 m if they all sit at the origin.
    ///
    /// ```
    /// use stewart_multibody::cpr::{hexagonal_layout, CprModel};
    /// let (base, platform) = hexagonal_layout(0.3, 0.25, 0.2, 0.2);
    /// let model = CprModel::new(&base, &platform).unwrap();
    /// assert!((model.unit_length() - 0.25).abs() < 1e-15);
    /// ```
    pub fn unit_length(&self) -> f64 {
        let r = self.platform.iter().map(|b| b.norm()).sum::<f64>() / 6.0;
        if r > 0.0 {
            r
        } else {
            1.0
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
