//! Joint layout of a 6-UPS platform and its validation.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

/// Length limits of the six identical linear actuators, in metres (joint centre to joint
/// centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegLimits {
    /// Shortest length (fully retracted).
    pub min: f64,
    /// Longest length (fully extended).
    pub max: f64,
}

impl LegLimits {
    /// Validated limits: finite, `0 < min < max`.
    pub fn new(min: f64, max: f64) -> Result<Self, GeometryError> {
        if !(min.is_finite() && min > 0.0) {
            return Err(GeometryError::Invalid {
                field: "actuators.min_length".into(),
                value: min,
                why: "must be a finite number > 0".into(),
            });
        }
        if !(max.is_finite() && max > min) {
            return Err(GeometryError::Invalid {
                field: "actuators.max_length".into(),
                value: max,
                why: format!("must be a finite number > min_length = {min}"),
            });
        }
        if max > MAX_SIZE {
            return Err(GeometryError::Invalid {
                field: "actuators.max_length".into(),
                value: max,
                why: format!("must be at most {MAX_SIZE:e} m"),
            });
        }
        Ok(LegLimits { min, max })
    }

    /// The stroke `max − min`.
    pub fn stroke(&self) -> f64 {
        self.max - self.min
    }

    /// Whether `l` lies within `[min, max]`.
    pub fn contains(&self, l: f64) -> bool {
        l >= self.min && l <= self.max
    }
}

/// An invalid geometry, naming the offending field.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum GeometryError {
    /// A value out of its range.
    #[error("{field} = {} {why}", crate::fmt::number(*value))]
    Invalid {
        /// Field name, e.g. `joints.base[2][1]`.
        field: String,
        /// The offending value.
        value: f64,
        /// What the value must be.
        why: String,
    },
    /// A layout that no platform can have.
    #[error("{field}: {why}")]
    Degenerate {
        /// Field name, e.g. `joints.platform`.
        field: String,
        /// What is wrong.
        why: String,
    },
}

/// Limits of a design besides the actuators' stroke: how far its joints turn and how thick
/// its legs are. Both are optional; the workspace and reachability analyses
/// (`workspace::Limits::for_geometry`) use them when the geometry gives them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DesignLimits {
    /// Largest angle between a leg and its ring's normal at either joint, rad (the cone of
    /// the universal and spherical joints), in (0, π].
    pub max_joint_angle: Option<f64>,
    /// Radius of the legs taken as cylinders, for leg–leg interference, m (≥ 0).
    pub leg_radius: Option<f64>,
}

impl DesignLimits {
    /// Checks the values through their declared ranges
    /// ([`crate::param::geometry::MAX_JOINT_ANGLE_DEG`], [`crate::param::geometry::LEG_RADIUS`]).
    pub fn validate(&self) -> Result<(), GeometryError> {
        use crate::param::geometry::{LEG_RADIUS, MAX_JOINT_ANGLE_DEG};
        let out = |e: crate::param::OutOfRange| GeometryError::Invalid {
            field: e.field,
            value: e.value,
            why: e.requirement,
        };
        if let Some(a) = self.max_joint_angle {
            MAX_JOINT_ANGLE_DEG.check(a.to_degrees()).map_err(out)?;
        }
        if let Some(r) = self.leg_radius {
            LEG_RADIUS.check(r).map_err(out)?;
        }
        Ok(())
    }
}

/// The shorthand for two regular hexagonal rings: joints in pairs on a circle.
///
/// Ring 1 carries its universal joints in pairs centred at 0°, 120° and 240°, each pair
/// spread by `± base_half_angle_deg`; ring 2 carries its spherical joints in pairs centred at
/// 60°, 180° and 300°, spread by `± platform_half_angle_deg`. Leg `2k` (base joint at
/// `120k − α`) meets the platform joint at `120k − 60 + β`, leg `2k + 1` (base joint at
/// `120k + α`) the one at `120k + 60 − β`: the classic zig-zag of a 6-6 Gough platform.
/// Both rings lie in their own `z = 0` plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HexRings {
    /// Radius of the circle through ring 1's universal joints, m.
    pub base_radius: f64,
    /// Radius of the circle through ring 2's spherical joints, m.
    pub platform_radius: f64,
    /// Half the angular spacing of a joint pair on ring 1, degrees (0 < α < 60).
    pub base_half_angle_deg: f64,
    /// Half the angular spacing of a joint pair on ring 2, degrees (0 < β < 60).
    pub platform_half_angle_deg: f64,
}

/// A validated 6-6 joint layout with optional actuator limits.
///
/// ```
/// use stewart_kinematics::{Geometry, HexRings, LegLimits};
/// let rings = HexRings { base_radius: 0.5, platform_radius: 0.4,
///                        base_half_angle_deg: 10.0, platform_half_angle_deg: 20.0 };
/// let g = Geometry::hexagonal(&rings, Some(LegLimits::new(0.5, 0.9).unwrap())).unwrap();
/// assert!((g.base()[0].norm() - 0.5).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    base: [Vector3<f64>; 6],
    platform: [Vector3<f64>; 6],
    limits: Option<LegLimits>,
    design: DesignLimits,
    /// The largest joint coordinate magnitude, m.
    size: f64,
    /// The height of [`Geometry::home_pose`], found once by [`Geometry::new`], m.
    home_height: f64,
}

/// Joints closer than this are taken as coincident, m.
const MIN_JOINT_SPACING: f64 = 1e-9;

/// Largest joint coordinate, ring radius or actuator length accepted, m (1000 km): far
/// beyond any platform, and far from the floating-point overflow of squared distances.
pub const MAX_SIZE: f64 = 1e6;

impl Geometry {
    /// A geometry from explicit joint positions: `base[i]` is `a_i` in the ring-1 frame,
    /// `platform[i]` is `b_i` in the ring-2 frame.
    ///
    /// Rejects non-finite coordinates, coincident joints on one ring and joints that are
    /// all on one line (such a ring cannot hold the platform in six degrees of freedom).
    pub fn new(
        base: [Vector3<f64>; 6],
        platform: [Vector3<f64>; 6],
        limits: Option<LegLimits>,
    ) -> Result<Self, GeometryError> {
        check_ring(&base, "joints.base")?;
        check_ring(&platform, "joints.platform")?;
        let size = base
            .iter()
            .chain(&platform)
            .map(|p| p.amax())
            .fold(0.0, f64::max);
        let mut g = Geometry {
            base,
            platform,
            limits,
            design: DesignLimits::default(),
            size,
            home_height: 0.0,
        };
        if let Some(l) = limits {
            LegLimits::new(l.min, l.max)?;
            // The home pose needs a level ring 2 above ring 1 with mid-stroke legs.
            let shortest = g.mean_length_at(g.lowest_height());
            if 0.5 * (l.min + l.max) <= shortest {
                return Err(GeometryError::Invalid {
                    field: "actuators.max_length".into(),
                    value: l.max,
                    why: format!(
                        "is too short: mid-stroke (min_length + max_length) / 2 must exceed {shortest:.6} m, \
                         the mean leg length with ring 2 level in ring 1's plane"
                    ),
                });
            }
        }
        g.home_height = g.find_home_height();
        Ok(g)
    }

    /// Two regular hexagonal rings, see [`HexRings`].
    pub fn hexagonal(rings: &HexRings, limits: Option<LegLimits>) -> Result<Self, GeometryError> {
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v <= MAX_SIZE {
                Ok(())
            } else {
                Err(GeometryError::Invalid {
                    field: field.into(),
                    value: v,
                    why: format!("must be a finite number in (0, {MAX_SIZE:e}] m"),
                })
            }
        };
        let half = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v < 60.0 {
                Ok(())
            } else {
                Err(GeometryError::Invalid {
                    field: field.into(),
                    value: v,
                    why: "must lie strictly between 0 and 60 degrees".into(),
                })
            }
        };
        positive("rings.base_radius", rings.base_radius)?;
        positive("rings.platform_radius", rings.platform_radius)?;
        half("rings.base_half_angle_deg", rings.base_half_angle_deg)?;
        half(
            "rings.platform_half_angle_deg",
            rings.platform_half_angle_deg,
        )?;
        let on_circle = |r: f64, deg: f64| {
            let a = deg.to_radians();
            Vector3::new(r * a.cos(), r * a.sin(), 0.0)
        };
        let (alpha, beta) = (rings.base_half_angle_deg, rings.platform_half_angle_deg);
        let mut base = [Vector3::zeros(); 6];
        let mut platform = [Vector3::zeros(); 6];
        for k in 0..3 {
            let c = 120.0 * k as f64;
            base[2 * k] = on_circle(rings.base_radius, c - alpha);
            base[2 * k + 1] = on_circle(rings.base_radius, c + alpha);
            platform[2 * k] = on_circle(rings.platform_radius, c - 60.0 + beta);
            platform[2 * k + 1] = on_circle(rings.platform_radius, c + 60.0 - beta);
        }
        Geometry::new(base, platform, limits)
    }

    /// Universal joints `a_i` in the ring-1 frame.
    pub fn base(&self) -> &[Vector3<f64>; 6] {
        &self.base
    }

    /// Spherical joints `b_i` in the ring-2 frame.
    pub fn platform(&self) -> &[Vector3<f64>; 6] {
        &self.platform
    }

    /// Actuator length limits, if the geometry has them.
    pub fn limits(&self) -> Option<LegLimits> {
        self.limits
    }

    /// The same joints with other limits.
    pub fn with_limits(&self, limits: Option<LegLimits>) -> Result<Self, GeometryError> {
        Ok(Geometry {
            design: self.design,
            ..Geometry::new(self.base, self.platform, limits)?
        })
    }

    /// The joint-angle and leg-size limits of the design, if it gives them.
    pub fn design_limits(&self) -> DesignLimits {
        self.design
    }

    /// The same geometry with these joint-angle and leg-size limits, checked
    /// ([`DesignLimits::validate`]).
    ///
    /// ```
    /// use stewart_kinematics::{builtin_cpr, DesignLimits};
    /// let d = DesignLimits { max_joint_angle: Some(40f64.to_radians()), leg_radius: Some(0.02) };
    /// let g = builtin_cpr().with_design_limits(d).unwrap();
    /// assert_eq!(g.design_limits().leg_radius, Some(0.02));
    /// assert!(builtin_cpr().with_design_limits(DesignLimits { leg_radius: Some(-1.0), ..d }).is_err());
    /// ```
    pub fn with_design_limits(&self, design: DesignLimits) -> Result<Self, GeometryError> {
        design.validate()?;
        Ok(Geometry {
            design,
            ..self.clone()
        })
    }

    /// The largest magnitude of a joint coordinate, m: the scale of the rounding errors of
    /// the leg vectors.
    #[inline]
    pub fn size(&self) -> f64 {
        self.size
    }

    /// Mean distance of ring 2's joints from its origin: the length that makes rotations
    /// and translations comparable in [`crate::conditioning`].
    pub fn characteristic_length(&self) -> f64 {
        let r: f64 = self.platform.iter().map(|b| b.norm()).sum::<f64>() / 6.0;
        if r > 0.0 {
            r
        } else {
            1.0
        }
    }

    /// The home pose: ring 2 parallel to ring 1, its origin on ring 1's z axis, above
    /// ring 1, at the height where the mean leg length is mid-stroke (or, without limits,
    /// where it equals the mean joint-circle radius, or exceeds the level-pose length by
    /// that radius when the rings are far apart). [`Geometry::new`] refuses limits
    /// whose mid-stroke is too short for such a pose.
    pub fn home_pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(0.0, 0.0, self.home_height),
            UnitQuaternion::identity(),
        )
    }
}

impl Geometry {
    /// The height of the home pose ([`Geometry::home_pose`]), by bisection on the mean leg
    /// length (200 halvings: to the last bit).
    fn find_home_height(&self) -> f64 {
        let target = match self.limits {
            Some(l) => 0.5 * (l.min + l.max),
            None => {
                let rb: f64 = self.base.iter().map(|a| a.norm()).sum::<f64>() / 6.0;
                let r = 0.5 * (rb + self.characteristic_length());
                let shortest = self.mean_length_at(self.lowest_height());
                if r > shortest {
                    r
                } else {
                    shortest + r
                }
            }
        };
        // Mean length grows monotonically with height z >= z_min; bisect on it.
        let mean_at = |z: f64| -> f64 {
            (0..6)
                .map(|i| (Vector3::new(0.0, 0.0, z) + self.platform[i] - self.base[i]).norm())
                .sum::<f64>()
                / 6.0
        };
        let z_offset = (0..6)
            .map(|i| self.platform[i].z - self.base[i].z)
            .sum::<f64>()
            / 6.0;
        let mut lo = -z_offset;
        let mut hi = lo + target.max(1e-3) * 2.0 + 1.0;
        while mean_at(hi) < target {
            hi += hi - lo;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mean_at(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Mean leg length with ring 2 level and its origin at height `z` on ring 1's z axis.
    fn mean_length_at(&self, z: f64) -> f64 {
        (0..6)
            .map(|i| (Vector3::new(0.0, 0.0, z) + self.platform[i] - self.base[i]).norm())
            .sum::<f64>()
            / 6.0
    }

    /// The height at which ring 2's joints are, on average, level with ring 1's.
    fn lowest_height(&self) -> f64 {
        -(0..6)
            .map(|i| self.platform[i].z - self.base[i].z)
            .sum::<f64>()
            / 6.0
    }
}

fn check_ring(points: &[Vector3<f64>; 6], field: &str) -> Result<(), GeometryError> {
    for (i, p) in points.iter().enumerate() {
        for (k, v) in p.iter().enumerate() {
            if !(v.is_finite() && v.abs() <= MAX_SIZE) {
                return Err(GeometryError::Invalid {
                    field: format!("{field}[{i}][{k}]"),
                    value: *v,
                    why: format!("must be a finite number of at most {MAX_SIZE:e} m in size"),
                });
            }
        }
    }
    for i in 0..6 {
        for j in (i + 1)..6 {
            if (points[i] - points[j]).norm() < MIN_JOINT_SPACING {
                return Err(GeometryError::Degenerate {
                    field: field.into(),
                    why: format!("joints {i} and {j} coincide"),
                });
            }
        }
    }
    // All six on one line? Find the farthest pair, then the largest distance from that line.
    let (mut i0, mut j0, mut dmax) = (0, 1, 0.0);
    for i in 0..6 {
        for j in (i + 1)..6 {
            let d = (points[i] - points[j]).norm();
            if d > dmax {
                (i0, j0, dmax) = (i, j, d);
            }
        }
    }
    let axis = (points[j0] - points[i0]) / dmax;
    let off_line = points
        .iter()
        .map(|p| (p - points[i0]).cross(&axis).norm())
        .fold(0.0, f64::max);
    if off_line < 1e-6 * dmax {
        return Err(GeometryError::Degenerate {
            field: field.into(),
            why: "all six joints lie on one line".into(),
        });
    }
    Ok(())
}
