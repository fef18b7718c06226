//! Poses as rows of flat arrays, checked, and the inverse kinematics of a whole batch.
//!
//! A batch of poses is one flat array of `f64` in row order (what a C-contiguous numpy
//! array or a `.npy` file holds): rows of seven numbers `[x, y, z, qw, qx, qy, qz]`
//! (position in metres and a unit quaternion, [`PoseLayout::Quaternion`]) or of sixteen,
//! a homogeneous 4×4 matrix in row order ([`PoseLayout::Matrix`]). Every row is checked
//! before it is used: finite numbers, positions of magnitude at most [`MAX_SIZE`], a
//! quaternion of norm 1 or a rotation block orthonormal with a positive determinant, both
//! within [`ROTATION_TOLERANCE`] (a row within it is normalized, a row beyond it refused,
//! never silently turned into some other pose).
//!
//! [`ik_batch`] computes the leg lengths of seed eq. (3) and the actuator-limit mask of
//! every row, in parallel blocks, writing into arrays the caller owns: nothing is
//! allocated per row or per block.
//!
//! ```
//! use stewart_kinematics::rows::{ik_batch, PoseLayout};
//! use stewart_kinematics::{builtin_cpr, leg_lengths, Isometry3};
//! let g = builtin_cpr();
//! let poses = [0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0, 0.01, -0.02, 0.6, 1.0, 0.0, 0.0, 0.0];
//! let mut lengths = [0.0; 12];
//! let mut within = [false; 2];
//! ik_batch(&g, PoseLayout::Quaternion, &poses, &mut lengths, &mut within).unwrap();
//! let second = Isometry3::translation(0.01, -0.02, 0.6);
//! assert_eq!(lengths[6..], leg_lengths(&g, &second));
//! assert!(within[0]);
//!
//! // A quaternion that is not a rotation is refused with its row and its norm.
//! let bad = [0.0, 0.0, 0.62, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.62, 2.0, 0.0, 0.0, 0.0];
//! let e = ik_batch(&g, PoseLayout::Quaternion, &bad, &mut lengths, &mut within).unwrap_err();
//! assert_eq!(e.row, 1);
//! assert!(e.to_string().contains("norm 2"), "{e}");
//! ```

use crate::fmt::number;
use crate::{leg_lengths, within_limits, Geometry, MAX_SIZE};
use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

/// How far a quaternion's norm may be from 1, or a rotation block from orthonormal,
/// before the row is refused rather than normalized.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Rows per parallel block of [`ik_batch`].
pub const BLOCK: usize = 1024;

/// The layout of one pose row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoseLayout {
    /// Seven numbers `[x, y, z, qw, qx, qy, qz]`.
    Quaternion,
    /// Sixteen numbers: a homogeneous 4×4 matrix in row order.
    Matrix,
}

impl PoseLayout {
    /// Numbers per row.
    pub const fn width(self) -> usize {
        match self {
            PoseLayout::Quaternion => 7,
            PoseLayout::Matrix => 16,
        }
    }

    /// The name of each of the row's numbers, for messages.
    pub const fn columns(self) -> &'static [&'static str] {
        match self {
            PoseLayout::Quaternion => &QUATERNION_COLUMNS,
            PoseLayout::Matrix => &MATRIX_COLUMNS,
        }
    }
}

const QUATERNION_COLUMNS: [&str; 7] = ["x", "y", "z", "qw", "qx", "qy", "qz"];
const MATRIX_COLUMNS: [&str; 16] = [
    "[0, 0]", "[0, 1]", "[0, 2]", "[0, 3]", "[1, 0]", "[1, 1]", "[1, 2]", "[1, 3]", "[2, 0]",
    "[2, 1]", "[2, 2]", "[2, 3]", "[3, 0]", "[3, 1]", "[3, 2]", "[3, 3]",
];

/// Why a row is not a pose.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum RowError {
    /// A number is NaN or infinite.
    #[error("{column} = {} must be a finite number", number(*value))]
    NotFinite {
        /// The number's column.
        column: &'static str,
        /// The number.
        value: f64,
    },
    /// A position coordinate is beyond [`MAX_SIZE`].
    #[error("{column} = {} must be of magnitude at most {MAX_SIZE:e}", number(*value))]
    TooLarge {
        /// The number's column.
        column: &'static str,
        /// The number.
        value: f64,
    },
    /// The quaternion's norm is not 1 within [`ROTATION_TOLERANCE`].
    #[error(
        "quaternion [qw, qx, qy, qz] has norm {}, not 1 (within {ROTATION_TOLERANCE:e})",
        number(*norm)
    )]
    QuaternionNorm {
        /// The quaternion's norm.
        norm: f64,
    },
    /// A matrix's last row is not `[0, 0, 0, 1]`.
    #[error(
        "the last row [{}, {}, {}, {}] of a homogeneous matrix must be [0, 0, 0, 1]",
        number(last[0]), number(last[1]), number(last[2]), number(last[3])
    )]
    LastRow {
        /// The last row.
        last: [f64; 4],
    },
    /// A matrix's upper-left block is not a rotation within [`ROTATION_TOLERANCE`].
    #[error(
        "the upper-left 3x3 block is not a rotation (max |RᵀR − I| = {}, det = {}; tolerance {ROTATION_TOLERANCE:e})",
        number(*off), number(*det)
    )]
    NotRotation {
        /// The largest entry of `|RᵀR − I|`.
        off: f64,
        /// The block's determinant.
        det: f64,
    },
}

/// A bad row of a batch: its index (from 0) and why.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("row {row}: {error}")]
pub struct BatchError {
    /// The row, from 0.
    pub row: usize,
    /// Why it is not a pose.
    pub error: RowError,
}

fn check_finite(v: &[f64], cols: &[&'static str]) -> Result<(), RowError> {
    if v.iter().all(|x| x.is_finite()) {
        return Ok(());
    }
    match v.iter().zip(cols).find(|(x, _)| !x.is_finite()) {
        Some((&value, &column)) => Err(RowError::NotFinite { column, value }),
        None => Ok(()),
    }
}

fn check_position(v: [f64; 3], cols: [&'static str; 3]) -> Result<(), RowError> {
    if v.iter().all(|x| x.abs() <= MAX_SIZE) {
        return Ok(());
    }
    match v.iter().zip(cols).find(|(x, _)| x.abs() > MAX_SIZE) {
        Some((&value, column)) => Err(RowError::TooLarge { column, value }),
        None => Ok(()),
    }
}

/// The pose of one row of `layout` (`row.len()` is its width), checked.
///
/// ```
/// use stewart_kinematics::rows::{pose_from_row, PoseLayout, RowError};
/// let m = [1.0, 0.0, 0.0, 0.1, 0.0, 1.0, 0.0, 0.2, 0.0, 0.0, 1.0, 0.6, 0.0, 0.0, 0.0, 1.0];
/// let p = pose_from_row(PoseLayout::Matrix, &m).unwrap();
/// assert_eq!(p.translation.vector.z, 0.6);
/// let e = pose_from_row(PoseLayout::Quaternion, &[f64::NAN, 0.0, 0.6, 1.0, 0.0, 0.0, 0.0]);
/// assert!(matches!(e, Err(RowError::NotFinite { column: "x", .. })));
/// ```
pub fn pose_from_row(layout: PoseLayout, row: &[f64]) -> Result<Isometry3<f64>, RowError> {
    assert_eq!(row.len(), layout.width(), "a row of {layout:?} poses");
    check_finite(row, layout.columns())?;
    match layout {
        PoseLayout::Quaternion => {
            check_position([row[0], row[1], row[2]], ["x", "y", "z"])?;
            let q = Quaternion::new(row[3], row[4], row[5], row[6]);
            let norm = q.norm();
            if (norm - 1.0).abs() > ROTATION_TOLERANCE {
                return Err(RowError::QuaternionNorm { norm });
            }
            Ok(Isometry3::from_parts(
                Translation3::new(row[0], row[1], row[2]),
                UnitQuaternion::new_unchecked(q / norm),
            ))
        }
        PoseLayout::Matrix => {
            let v = row;
            check_position([v[3], v[7], v[11]], ["[0, 3]", "[1, 3]", "[2, 3]"])?;
            if v[12] != 0.0 || v[13] != 0.0 || v[14] != 0.0 || v[15] != 1.0 {
                return Err(RowError::LastRow {
                    last: [v[12], v[13], v[14], v[15]],
                });
            }
            let r = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
            let off = (r.transpose() * r - Matrix3::identity()).amax();
            let det = r.determinant();
            if off > ROTATION_TOLERANCE || det <= 0.0 {
                return Err(RowError::NotRotation { off, det });
            }
            let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
            Ok(Isometry3::from_parts(
                Translation3::from(Vector3::new(v[3], v[7], v[11])),
                UnitQuaternion::new_normalize(q.into_inner()),
            ))
        }
    }
}

/// The row `[x, y, z, qw, qx, qy, qz]` of a pose (`qw ≥ 0`), the inverse of
/// [`pose_from_row`] for [`PoseLayout::Quaternion`].
///
/// ```
/// use stewart_kinematics::rows::{pose_from_row, quaternion_row, PoseLayout};
/// use stewart_kinematics::Isometry3;
/// let p = Isometry3::translation(0.1, 0.0, 0.6);
/// assert_eq!(quaternion_row(&p), [0.1, 0.0, 0.6, 1.0, 0.0, 0.0, 0.0]);
/// assert_eq!(pose_from_row(PoseLayout::Quaternion, &quaternion_row(&p)).unwrap(), p);
/// ```
pub fn quaternion_row(p: &Isometry3<f64>) -> [f64; 7] {
    let t = p.translation.vector;
    let e = crate::pose::euler_parameters(&p.rotation);
    [t.x, t.y, t.z, e[0], e[1], e[2], e[3]]
}

/// The leg lengths (seed eq. 3) of every pose row and whether each lies within the
/// actuator limits, in parallel blocks of [`BLOCK`] rows.
///
/// `poses` holds `n` rows of `layout`, `lengths` receives `6 n` numbers (`l1..l6` per
/// row) and `within` `n` flags. On a bad row the error is that of the first bad row;
/// the outputs are then partly written and must not be used.
///
/// # Panics
/// If the three slices do not hold the same number of rows.
pub fn ik_batch(
    g: &Geometry,
    layout: PoseLayout,
    poses: &[f64],
    lengths: &mut [f64],
    within: &mut [bool],
) -> Result<(), BatchError> {
    let w = layout.width();
    let n = within.len();
    assert!(
        poses.len() == n * w && lengths.len() == n * 6,
        "ik_batch: {} pose numbers, {} lengths and {n} flags are not {n} rows",
        poses.len(),
        lengths.len()
    );
    let first = poses
        .par_chunks(BLOCK * w)
        .zip(lengths.par_chunks_mut(BLOCK * 6))
        .zip(within.par_chunks_mut(BLOCK))
        .enumerate()
        .map(|(b, ((p, l), ok))| {
            ik_rows(g, layout, p, l, ok).map_err(|mut e| {
                e.row += b * BLOCK;
                e
            })
        })
        .filter_map(Result::err)
        .min_by_key(|e| e.row);
    match first {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// [`ik_batch`] on one thread.
pub fn ik_rows(
    g: &Geometry,
    layout: PoseLayout,
    poses: &[f64],
    lengths: &mut [f64],
    within: &mut [bool],
) -> Result<(), BatchError> {
    let w = layout.width();
    for (row, ((p, l), ok)) in poses
        .chunks_exact(w)
        .zip(lengths.chunks_exact_mut(6))
        .zip(within.iter_mut())
        .enumerate()
    {
        let pose = pose_from_row(layout, p).map_err(|error| BatchError { row, error })?;
        let c = leg_lengths(g, &pose);
        l.copy_from_slice(&c);
        *ok = within_limits(g, &c);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{builtin_cpr, sample};
    use rand::SeedableRng;

    fn rows(n: usize) -> (Vec<Isometry3<f64>>, Vec<f64>, Vec<f64>) {
        let g = builtin_cpr();
        let bx = sample::PoseBox::for_geometry(&g);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let poses: Vec<_> = (0..n)
            .map(|_| sample::workspace_pose(&g, &bx, &mut rng).unwrap())
            .collect();
        let mut q = Vec::new();
        let mut m = Vec::new();
        for p in &poses {
            q.extend_from_slice(&quaternion_row(p));
            let h = p.to_homogeneous();
            for r in 0..4 {
                for c in 0..4 {
                    m.push(h[(r, c)]);
                }
            }
        }
        (poses, q, m)
    }

    #[test]
    fn batch_equals_one_pose_at_a_time_in_both_layouts() {
        let g = builtin_cpr();
        let n = 2 * BLOCK + 17;
        let (poses, q, m) = rows(n);
        for (layout, data) in [(PoseLayout::Quaternion, &q), (PoseLayout::Matrix, &m)] {
            let mut l = vec![0.0; 6 * n];
            let mut ok = vec![false; n];
            ik_batch(&g, layout, data, &mut l, &mut ok).unwrap();
            for (k, p) in poses.iter().enumerate() {
                let c = leg_lengths(&g, p);
                for i in 0..6 {
                    assert!((l[6 * k + i] - c[i]).abs() < 1e-14, "{layout:?} row {k}");
                }
                assert_eq!(ok[k], within_limits(&g, &c));
            }
        }
    }

    #[test]
    fn the_first_bad_row_is_reported_whichever_block_fails_first() {
        let g = builtin_cpr();
        let n = 3 * BLOCK;
        let (_, mut q, _) = rows(n);
        // Bad rows in the last block and in the second: the second's is reported.
        q[7 * (2 * BLOCK + 5) + 1] = f64::INFINITY;
        q[7 * (BLOCK + 3) + 4] += 0.01;
        let mut l = vec![0.0; 6 * n];
        let mut ok = vec![false; n];
        let e = ik_batch(&g, PoseLayout::Quaternion, &q, &mut l, &mut ok).unwrap_err();
        assert_eq!(e.row, BLOCK + 3);
        assert!(matches!(e.error, RowError::QuaternionNorm { .. }));
        assert!(e
            .to_string()
            .starts_with(&format!("row {}: quaternion", BLOCK + 3)));
    }

    #[test]
    fn matrices_that_are_not_rigid_motions_are_refused() {
        let mut m = [
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.6, 0.0, 0.0, 0.0, 1.0,
        ];
        assert!(pose_from_row(PoseLayout::Matrix, &m).is_ok());
        m[10] = -1.0; // a reflection
        assert!(matches!(
            pose_from_row(PoseLayout::Matrix, &m),
            Err(RowError::NotRotation { det, .. }) if det < 0.0
        ));
        m[10] = 1.0;
        m[14] = 0.5;
        assert!(matches!(
            pose_from_row(PoseLayout::Matrix, &m),
            Err(RowError::LastRow { .. })
        ));
        m[14] = 0.0;
        m[3] = 2.0 * MAX_SIZE;
        assert!(matches!(
            pose_from_row(PoseLayout::Matrix, &m),
            Err(RowError::TooLarge {
                column: "[0, 3]",
                ..
            })
        ));
    }
}
