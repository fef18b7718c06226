//! Input checks and the similarity that brings an instance to unit size.
//!
//! The joints of each ring are moved to their centroid and all lengths divided by one
//! scale `L`, the largest of the centred joint distances and the leg lengths. With
//! `a_i = L a'_i + c_a`, `b_i = L b'_i + c_b`, a pose `(R, t')` of the scaled instance is the
//! pose `(R, t = L t' + c_a − R c_b)` of the original one, since
//! `t + R b_i − a_i = L (t' + R b'_i − a'_i)`.

use super::error::AssemblyError;
use super::study::Params;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Largest magnitude accepted for a coordinate or a length.
const MAX_MAGNITUDE: f64 = 1e100;

/// Relative distance below which joints count as coincident or collinear.
const DEGENERATE: f64 = 1e-12;

/// An instance brought to unit size, with the similarity that undoes it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Scaled {
    pub base: [Vector3<f64>; 6],
    pub platform: [Vector3<f64>; 6],
    pub lengths: [f64; 6],
    pub scale: f64,
    base_centre: Vector3<f64>,
    platform_centre: Vector3<f64>,
}

impl Scaled {
    /// Checks the input and scales it.
    pub fn new(
        base: &[Vector3<f64>; 6],
        platform: &[Vector3<f64>; 6],
        lengths: &[f64; 6],
    ) -> Result<Scaled, AssemblyError> {
        check_points("base", base)?;
        check_points("platform", platform)?;
        for (index, &value) in lengths.iter().enumerate() {
            if !value.is_finite() {
                return Err(AssemblyError::NotFinite {
                    field: "lengths",
                    index,
                });
            }
            if value <= 0.0 {
                return Err(AssemblyError::NonPositiveLength { index, value });
            }
            if value > MAX_MAGNITUDE {
                return Err(AssemblyError::TooLarge {
                    field: "lengths",
                    index,
                    value,
                });
            }
        }
        let base_centre = centroid(base);
        let platform_centre = centroid(platform);
        let a = base.map(|v| v - base_centre);
        let b = platform.map(|v| v - platform_centre);
        let scale = a
            .iter()
            .chain(b.iter())
            .map(|v| v.norm())
            .chain(lengths.iter().copied())
            .fold(0.0, f64::max);
        check_legs(&a, &b, scale)?;
        check_collinear("base", &a, scale)?;
        check_collinear("platform", &b, scale)?;
        Ok(Scaled {
            base: a.map(|v| v / scale),
            platform: b.map(|v| v / scale),
            lengths: lengths.map(|l| l / scale),
            scale,
            base_centre,
            platform_centre,
        })
    }

    /// The homotopy's target parameters: the scaled instance's.
    pub fn params(&self) -> Params {
        Params::from_real(&self.base, &self.platform, &self.lengths)
    }

    /// The pose of the original instance from a pose of the scaled one.
    pub fn unscale(&self, rotation: &UnitQuaternion<f64>, t: &Vector3<f64>) -> Isometry3<f64> {
        let t = t * self.scale + self.base_centre - rotation * self.platform_centre;
        Isometry3::from_parts(Translation3::from(t), *rotation)
    }

    /// Centre of the base joints, which the scaled instance puts at the origin.
    pub fn base_centre(&self) -> Vector3<f64> {
        self.base_centre
    }

    /// Centre of the platform joints, which the scaled instance puts at the origin.
    pub fn platform_centre(&self) -> Vector3<f64> {
        self.platform_centre
    }
}

fn check_points(field: &'static str, pts: &[Vector3<f64>; 6]) -> Result<(), AssemblyError> {
    for (index, p) in pts.iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(AssemblyError::NotFinite { field, index });
        }
        let value = p.amax();
        if value > MAX_MAGNITUDE {
            return Err(AssemblyError::TooLarge {
                field,
                index,
                value,
            });
        }
    }
    Ok(())
}

fn centroid(pts: &[Vector3<f64>; 6]) -> Vector3<f64> {
    pts.iter().fold(Vector3::zeros(), |s, p| s + p) / 6.0
}

fn check_legs(
    a: &[Vector3<f64>; 6],
    b: &[Vector3<f64>; 6],
    scale: f64,
) -> Result<(), AssemblyError> {
    let tol = DEGENERATE * scale;
    for second in 0..6 {
        for first in 0..second {
            if (a[first] - a[second]).norm() <= tol && (b[first] - b[second]).norm() <= tol {
                return Err(AssemblyError::DuplicateLeg { first, second });
            }
        }
    }
    Ok(())
}

/// All points within `DEGENERATE·scale` of the line through the two farthest apart.
fn check_collinear(
    field: &'static str,
    p: &[Vector3<f64>; 6],
    scale: f64,
) -> Result<(), AssemblyError> {
    let tol = DEGENERATE * scale;
    let (mut i0, mut j0, mut far) = (0, 0, 0.0);
    for j in 0..6 {
        for i in 0..j {
            let d = (p[i] - p[j]).norm();
            if d > far {
                (i0, j0, far) = (i, j, d);
            }
        }
    }
    if far <= tol {
        return Err(AssemblyError::CollinearJoints { field });
    }
    let axis = (p[j0] - p[i0]) / far;
    let off_line = p
        .iter()
        .map(|q| (q - p[i0]).cross(&axis).norm())
        .fold(0.0, f64::max);
    if off_line <= tol {
        return Err(AssemblyError::CollinearJoints { field });
    }
    Ok(())
}

/// The parameters [`super::solve_all`] tracks its paths to for an instance: checked, centred
/// and scaled to unit size (module documentation), as the equations of [`super::study`]
/// take them. For profiling and tests of the tracker itself.
///
/// ```
/// use nalgebra::Vector3;
/// use stewart_kinematics::assembly::{published::dietmaier, target_params};
/// let (base, platform, lengths) = dietmaier();
/// assert!(target_params(&base, &platform, &lengths).is_ok());
/// let mut bad = lengths;
/// bad[2] = -1.0;
/// assert!(target_params(&base, &platform, &bad).is_err());
/// ```
pub fn target_params(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
) -> Result<Params, AssemblyError> {
    Scaled::new(base, platform, lengths).map(|s| s.params())
}
