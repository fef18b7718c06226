//! The built-in climbing parallel robot (CPR).

use crate::{Geometry, HexRings, LegLimits};

/// Joint layout of the built-in climbing robot: two equal hexagonal rings.
pub const CPR_RINGS: HexRings = HexRings {
    base_radius: 0.50,
    platform_radius: 0.50,
    base_half_angle_deg: 15.0,
    platform_half_angle_deg: 15.0,
};

/// Actuator lengths of the built-in climbing robot, m.
pub const CPR_MIN_LENGTH: f64 = 0.45;
/// Longest actuator length of the built-in climbing robot, m.
pub const CPR_MAX_LENGTH: f64 = 0.85;

/// The built-in climbing robot: the geometry `stewart` uses when no `--geometry` is given,
/// and the robot of the built-in climbing scenarios.
///
/// ```
/// let g = stewart_kinematics::builtin_cpr();
/// assert_eq!(g.limits().unwrap().max, 0.85);
/// ```
pub fn builtin_cpr() -> Geometry {
    Geometry::hexagonal(
        &CPR_RINGS,
        Some(LegLimits {
            min: CPR_MIN_LENGTH,
            max: CPR_MAX_LENGTH,
        }),
    )
    .expect("the built-in robot's constants are valid")
}
