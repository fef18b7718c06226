//! The built-in climbing parallel robot (CPR).

use crate::{DesignLimits, Geometry, HexRings, LegLimits};

/// Joint layout of the built-in climbing robot: two equal hexagonal rings.
///
/// Chosen for the palm envelope of the climbing scenarios (trunks 0.25–0.50 m across,
/// ±10 %, bend radius down to 4 m; see `docs/climb.md`): each leg spans 30° of azimuth
/// between joint circles of 0.50 m, so it passes at least 0.50 cos 15° = 0.48 m from the ring
/// axis, 0.2 m outside the thickest trunk (0.275 m), and the ring body between its 0.33 m
/// opening and the joints has room for the rangers and the clamps.
pub const CPR_RINGS: HexRings = HexRings {
    base_radius: 0.50,
    platform_radius: 0.50,
    base_half_angle_deg: 15.0,
    platform_half_angle_deg: 15.0,
};

/// Shortest actuator length of the built-in climbing robot, m.
///
/// With the legs' 0.26 m horizontal reach between joints, 0.45–0.85 m gives ring spacings of
/// 0.37–0.81 m: about 0.35 m of climb per semicycle, and at most 12° of relative rotation of
/// the rings in a 4 m bend, far from singular poses (condition number ≤ 4.6 over 1,000
/// random palms).
pub const CPR_MIN_LENGTH: f64 = 0.45;
/// Longest actuator length of the built-in climbing robot, m.
pub const CPR_MAX_LENGTH: f64 = 0.85;

/// Largest joint angle of the built-in climbing robot from its ring's normal, degrees: the
/// cone of its universal and spherical joints (the climbing scenarios' `joint_limits`).
pub const CPR_MAX_JOINT_ANGLE_DEG: f64 = 40.0;
/// Radius of the built-in climbing robot's actuator bodies, m (the climbing scenarios'
/// `ring.leg_radius`): the leg–leg interference check.
pub const CPR_LEG_RADIUS: f64 = 0.025;

/// The built-in climbing robot: the geometry `stewart` uses when no `--geometry` is given,
/// and the robot of the built-in climbing scenarios, with its design limits (40° joints,
/// legs of 0.025 m radius), so that every command checks the robot the climb uses.
///
/// ```
/// let g = stewart_kinematics::builtin_cpr();
/// assert_eq!(g.limits().unwrap().max, 0.85);
/// assert_eq!(g.design_limits().max_joint_angle, Some(40f64.to_radians()));
/// assert_eq!(g.design_limits().leg_radius, Some(0.025));
/// ```
pub fn builtin_cpr() -> Geometry {
    Geometry::hexagonal(
        &CPR_RINGS,
        Some(LegLimits {
            min: CPR_MIN_LENGTH,
            max: CPR_MAX_LENGTH,
        }),
    )
    .and_then(|g| {
        g.with_design_limits(DesignLimits {
            max_joint_angle: Some(CPR_MAX_JOINT_ANGLE_DEG.to_radians()),
            leg_radius: Some(CPR_LEG_RADIUS),
        })
    })
    .expect("the built-in robot's constants are valid")
}
