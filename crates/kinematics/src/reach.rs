//! Reachability along a straight path: how far ring 2 gets from a reachable pose towards
//! a target before a limit stops it.

use crate::workspace::{first_crossing, Checker, Limit, Limits, LimitsError};
use crate::Geometry;
use nalgebra::{Isometry3, Translation3};

/// What [`farthest_along`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReachStatus {
    /// The whole path, target included, is reachable.
    Ok,
    /// A limit stops the path before the target.
    Clamped(Limit),
    /// The start itself violates a limit.
    Unreachable(Limit),
}

impl ReachStatus {
    /// `ok`, `clamped` or `unreachable`.
    pub fn name(&self) -> &'static str {
        match self {
            ReachStatus::Ok => "ok",
            ReachStatus::Clamped(_) => "clamped",
            ReachStatus::Unreachable(_) => "unreachable",
        }
    }

    /// The limit that clamps the path or makes the start unreachable.
    pub fn limit(&self) -> Option<Limit> {
        match self {
            ReachStatus::Ok => None,
            ReachStatus::Clamped(l) | ReachStatus::Unreachable(l) => Some(*l),
        }
    }
}

/// The farthest reachable pose along a path ([`farthest_along`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// `ok`, `clamped` or `unreachable`.
    pub status: ReachStatus,
    /// The path parameter reached, in `[0, 1]` (0 for an unreachable start).
    pub fraction: f64,
    /// The pose at that parameter (the start for an unreachable start).
    pub pose: Isometry3<f64>,
}

/// Scan and bisection settings of [`farthest_along`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachOptions {
    /// Scan steps over the whole path: a stretch of the path shorter than `1 / steps`
    /// where a limit is violated can be missed.
    pub steps: usize,
    /// Bisection tolerance, m: the pose is within this distance of the path's first
    /// limit, rotations counted as the displacement they cause at ring 2's mean joint
    /// radius.
    pub tolerance: f64,
}

impl Default for ReachOptions {
    /// 1000 scan steps, 1e-9 m.
    fn default() -> Self {
        ReachOptions {
            steps: 1000,
            tolerance: 1e-9,
        }
    }
}

/// The pose at parameter `s` of the straight path from `from` to `to`: the position
/// interpolated linearly, the orientation by spherical linear interpolation (the shorter
/// arc).
pub fn interpolate(from: &Isometry3<f64>, to: &Isometry3<f64>, s: f64) -> Isometry3<f64> {
    let t = from.translation.vector.lerp(&to.translation.vector, s);
    let q = from
        .rotation
        .try_slerp(&to.rotation, s, 1e-12)
        .unwrap_or_else(|| from.rotation.nlerp(&to.rotation, s));
    Isometry3::from_parts(Translation3::from(t), q)
}

/// The farthest pose reachable along the straight path ([`interpolate`]) from the
/// reachable pose `from` towards `to`, and what stops it.
///
/// The path is scanned in [`ReachOptions::steps`] steps; the first step that violates a
/// limit is bisected until the pose moves by at most [`ReachOptions::tolerance`].
///
/// ```
/// use stewart_kinematics::{builtin_cpr, reach::{farthest_along, ReachOptions, ReachStatus},
///                          workspace::{Limit, Limits}};
/// let g = builtin_cpr();
/// let home = g.home_pose();
/// let mut up = home;
/// up.translation.vector.z += 1.0;
/// let r = farthest_along(&g, &Limits::for_geometry(&g), &home, &up, &ReachOptions::default()).unwrap();
/// assert_eq!(r.status, ReachStatus::Clamped(Limit::Stroke));
/// // Level rings, every leg 30° of arc long on 0.5 m radii: full stroke at this height.
/// let chord = 2.0 * 0.5 * 15f64.to_radians().sin();
/// let z = (0.85f64 * 0.85 - chord * chord).sqrt();
/// assert!((r.pose.translation.vector.z - z).abs() < 1e-9);
/// ```
pub fn farthest_along(
    g: &Geometry,
    limits: &Limits,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    opts: &ReachOptions,
) -> Result<Reach, LimitsError> {
    limits.validate()?;
    let checker = Checker::new(g, limits);
    if let Some(l) = checker.check(from) {
        return Ok(Reach {
            status: ReachStatus::Unreachable(l),
            fraction: 0.0,
            pose: *from,
        });
    }
    let span = (to.translation.vector - from.translation.vector)
        .norm()
        .max(from.rotation.angle_to(&to.rotation) * g.characteristic_length());
    let steps = opts.steps.max(1) as f64;
    let tol = if span > 0.0 {
        (opts.tolerance / span).max(f64::EPSILON)
    } else {
        1.0
    };
    let (s, limit) = first_crossing(1.0, 1.0 / steps, tol, |s| {
        checker.check(&interpolate(from, to, s))
    });
    Ok(Reach {
        status: limit.map_or(ReachStatus::Ok, ReachStatus::Clamped),
        fraction: s,
        pose: if limit.is_some() {
            interpolate(from, to, s)
        } else {
            *to
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{builtin_cpr, pose::from_xyz_rpy_deg};
    use nalgebra::{UnitQuaternion, Vector3};

    const CHORD: f64 = 0.258_819_045_102_520_74; // 2 · 0.5 · sin 15°

    #[test]
    fn a_vertical_path_stops_where_the_legs_reach_their_stroke() {
        // Level, centred rings: every leg is √(z² + c²) long, c the chord of its 30° of
        // azimuth, so the stroke ends at z = √(l² − c²) for l = min and max.
        let g = builtin_cpr();
        let limits = Limits::for_geometry(&g);
        let home = g.home_pose();
        assert!((CHORD - 2.0 * 0.5 * 15f64.to_radians().sin()).abs() < 1e-16);
        for (dz, l) in [(1.0, 0.85f64), (-1.0, 0.45f64)] {
            let mut to = home;
            to.translation.vector.z += dz;
            let r = farthest_along(&g, &limits, &home, &to, &ReachOptions::default()).unwrap();
            assert_eq!(r.status, ReachStatus::Clamped(Limit::Stroke));
            let z = (l * l - CHORD * CHORD).sqrt();
            let got = r.pose.translation.vector.z;
            // On the reachable side of the bound, within the tolerance.
            let gap = dz * (z - got);
            assert!((-1e-15..=1e-9).contains(&gap), "{got} vs {z}");
            assert!((r.fraction - (z - home.translation.vector.z) / dz).abs() < 1e-9);
        }
    }

    #[test]
    fn a_twist_stops_at_the_torsion_closed_form() {
        // At home, twisting ring 2 by σ turns leg i's azimuth span from ±30° to ±30° + σ;
        // l² = z² + 2 r² (1 − cos Δ) reaches max_length on the odd legs at
        // Δmax = acos(1 − (l_max² − z²) / (2 r²)) and min_length on the even ones at Δmin:
        // σ = min(Δmax − 30°, 30° − Δmin). The slerp from R = I to Rz(90°) is Rz(90° s).
        // The stroke alone: the closed form knows nothing of the joints' cones or the legs'
        // bodies (with the built-in robot's 40° joints the twist stops earlier).
        let g = builtin_cpr();
        let limits = Limits {
            max_condition: f64::INFINITY,
            max_joint_angle: None,
            leg_radius: None,
            ..Limits::for_geometry(&g)
        };
        let home = g.home_pose();
        let z = home.translation.vector.z;
        let delta = |l: f64| (1.0 - (l * l - z * z) / (2.0 * 0.25)).acos();
        let d0 = 30f64.to_radians();
        let sigma = (delta(0.85) - d0).min(d0 - delta(0.45));
        let mut to = home;
        to.rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians());
        let r = farthest_along(&g, &limits, &home, &to, &ReachOptions::default()).unwrap();
        assert_eq!(r.status, ReachStatus::Clamped(Limit::Stroke));
        let got = r.pose.rotation.angle();
        assert!(
            (got - sigma).abs() < 1e-9 / 0.5 && got <= sigma + 1e-15,
            "{got} vs {sigma}"
        );
    }

    #[test]
    fn reachable_targets_and_unreachable_starts() {
        let g = builtin_cpr();
        let limits = Limits::for_geometry(&g);
        let home = g.home_pose();
        let near = from_xyz_rpy_deg([0.02, -0.01, 0.62, 2.0, 1.0, 3.0]);
        let r = farthest_along(&g, &limits, &home, &near, &ReachOptions::default()).unwrap();
        assert_eq!((r.status, r.fraction, r.pose), (ReachStatus::Ok, 1.0, near));
        let far = from_xyz_rpy_deg([0.0, 0.0, 2.0, 0.0, 0.0, 0.0]);
        let r = farthest_along(&g, &limits, &far, &home, &ReachOptions::default()).unwrap();
        assert_eq!(r.status, ReachStatus::Unreachable(Limit::Stroke));
        assert_eq!(r.pose, far);
        // The same pose as start and target.
        let r = farthest_along(&g, &limits, &home, &home, &ReachOptions::default()).unwrap();
        assert_eq!(r.status, ReachStatus::Ok);
    }
}
