//! The CPR model: the joint layout and the universal-joint axes.

use nalgebra::Vector3;

use crate::error::{check_all_finite, MultibodyError};

/// The seed's 6-UPS robot in the 7-body constraint formulation: ring 1 is the ground,
/// bodies 0–5 are the merged legs (cylinder and rod as one body, its origin at the
/// universal joint `A_i`, its local `z'` axis along the leg) and body 6 is ring 2.
///
/// Universal joint `i` has its first cross axis `h_i` fixed in ring 1 and its second
/// cross axis along the leg body's local `x'`, perpendicular to `h_i` (constraint
/// `h_i · A_leg x' = 0`). The joint is locked (gimbal lock, `φ_q` singular) when the leg
/// points along `h_i`. [`CprModel::new`] chooses `h_i` horizontal (perpendicular to the
/// ring-1 `z` axis) and perpendicular to the leg's lean `b_i − a_i` at the home
/// orientation: the plane holding the home leg for any ring separation is then normal to
/// `h_i`, so the leg is 90° from the lock at home and stays far from it for any tilt a
/// real stroke allows. When `b_i − a_i` is vertical the axis is tangent to the base
/// circle instead.
///
/// ```
/// use nalgebra::Vector3;
/// use stewart_multibody::cpr::CprModel;
///
/// let (base, platform) = stewart_multibody::cpr::hexagonal_layout(0.3, 0.25, 0.2, 0.2);
/// let model = CprModel::new(&base, &platform).unwrap();
/// for i in 0..6 {
///     assert!(model.universal_axes()[i].z.abs() < 1e-15);
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CprModel {
    pub(crate) base: [Vector3<f64>; 6],
    pub(crate) platform: [Vector3<f64>; 6],
    pub(crate) axes: [Vector3<f64>; 6],
}

impl CprModel {
    /// A model of base joints `a_i` (ring-1 frame) and platform joints `b_i` (ring-2
    /// frame), with the default universal-joint axes described on [`CprModel`]. Fails on
    /// non-finite points or a layout whose points are (nearly) collinear.
    pub fn new(
        base: &[Vector3<f64>; 6],
        platform: &[Vector3<f64>; 6],
    ) -> Result<Self, MultibodyError> {
        check_layout("base", base)?;
        check_layout("platform", platform)?;
        let axes = std::array::from_fn(|i| default_axis(base, &base[i], &platform[i]));
        Ok(Self {
            base: *base,
            platform: *platform,
            axes,
        })
    }

    /// A model with explicit first cross axes `h_i` of the universal joints (ring-1
    /// frame; normalized here). Fails on non-finite or zero axes.
    pub fn with_universal_axes(
        base: &[Vector3<f64>; 6],
        platform: &[Vector3<f64>; 6],
        axes: &[Vector3<f64>; 6],
    ) -> Result<Self, MultibodyError> {
        let mut model = Self::new(base, platform)?;
        for (i, h) in axes.iter().enumerate() {
            let field = format!("universal_axes[{i}]");
            check_all_finite(&field, h.as_slice())?;
            let n = h.norm();
            if n < 1e-12 {
                return Err(MultibodyError::Degenerate {
                    field,
                    reason: "zero vector",
                });
            }
            model.axes[i] = h / n;
        }
        Ok(model)
    }

    /// Base (universal) joints `a_i`, ring-1 frame.
    pub fn base(&self) -> &[Vector3<f64>; 6] {
        &self.base
    }

    /// Platform (spherical) joints `b_i`, ring-2 frame.
    pub fn platform(&self) -> &[Vector3<f64>; 6] {
        &self.platform
    }

    /// First cross axes `h_i` of the universal joints, ring-1 frame (unit).
    pub fn universal_axes(&self) -> &[Vector3<f64>; 6] {
        &self.axes
    }
}

/// Two regular hexagonal rings: base joints at radius `base_radius` and angles
/// `120° k ± base_half_angle`, platform joints at radius `platform_radius` and angles
/// `60° + 120° k ∓ platform_half_angle`, numbered so that leg `2k` and `2k+1` start at
/// the pair around `120° k`, all in the `z = 0` plane of their ring. The layout is
/// symmetric under the three-fold rotation and the mirror `y → −y`.
pub fn hexagonal_layout(
    base_radius: f64,
    platform_radius: f64,
    base_half_angle: f64,
    platform_half_angle: f64,
) -> ([Vector3<f64>; 6], [Vector3<f64>; 6]) {
    use std::f64::consts::PI;
    let at = |r: f64, angle: f64| Vector3::new(r * angle.cos(), r * angle.sin(), 0.0);
    let base = std::array::from_fn(|i| {
        let k = (i / 2) as f64;
        let sign = if i % 2 == 0 { -1.0 } else { 1.0 };
        at(base_radius, 2.0 * PI / 3.0 * k + sign * base_half_angle)
    });
    let platform = std::array::from_fn(|i| {
        let k = (i / 2) as f64;
        // leg 2k goes to the pair around −60° + 120° k, leg 2k+1 to the one around +60°.
        let center = if i % 2 == 0 { -PI / 3.0 } else { PI / 3.0 };
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        at(
            platform_radius,
            2.0 * PI / 3.0 * k + center + sign * platform_half_angle,
        )
    });
    (base, platform)
}

fn check_layout(name: &str, points: &[Vector3<f64>; 6]) -> Result<(), MultibodyError> {
    for (i, p) in points.iter().enumerate() {
        check_all_finite(&format!("{name}[{i}]"), p.as_slice())?;
    }
    // Farthest pair, then the largest distance of any point from their line.
    let mut best = (0, 0, 0.0);
    for i in 0..6 {
        for j in i + 1..6 {
            let d = (points[j] - points[i]).norm();
            if d > best.2 {
                best = (i, j, d);
            }
        }
    }
    let (i, j, span) = best;
    let dir = if span > 0.0 {
        (points[j] - points[i]) / span
    } else {
        Vector3::zeros()
    };
    let spread = points
        .iter()
        .map(|p| (p - points[i]).cross(&dir).norm())
        .fold(0.0, f64::max);
    if span <= 1e-9 || spread <= 1e-6 * span {
        return Err(MultibodyError::Degenerate {
            field: name.to_string(),
            reason: "joint points are collinear or coincident",
        });
    }
    Ok(())
}

/// The default first cross axis of a universal joint (see [`CprModel`]).
fn default_axis(base: &[Vector3<f64>; 6], a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    let lean = (b - a).cross(&Vector3::z());
    if lean.norm() > 1e-9 * (b - a).norm().max(1e-300) && lean.norm() > 1e-12 {
        return lean.normalize();
    }
    let centroid = base.iter().sum::<Vector3<f64>>() / 6.0;
    let tangent = Vector3::z().cross(&(a - centroid));
    if tangent.norm() > 1e-12 {
        tangent.normalize()
    } else {
        Vector3::x()
    }
}
