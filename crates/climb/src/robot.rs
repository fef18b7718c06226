//! The climbing robot's description: joint layout (from the kinematics crate), the rings'
//! inner opening, the ultrasonic rangers, the encoders and the actuator drive.

use crate::error::ClimbError;
use crate::params::*;
use stewart_kinematics::fmt::number;
use stewart_kinematics::{builtin_cpr, Geometry, JointAngles, LegLimits};

/// The body of a ring around the structure: an annulus whose inner opening must clear the
/// surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingBody {
    /// Radius of the inner opening, m.
    pub inner_radius: f64,
    /// Axial thickness of the ring at the opening, m (centred on the ring's plane).
    pub thickness: f64,
    /// The clamp's pads close from the opening down to a structure of this radius, m: a
    /// thinner structure cannot be clamped.
    pub clamp_min_radius: f64,
}

/// The angular range of the joints, each mounted square to its ring: the largest angle a
/// leg may lean from the ring's normal at its universal joint (ring 1) and at its spherical
/// joint (ring 2), degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Universal joints `a_i`, degrees.
    pub universal_deg: f64,
    /// Spherical joints `b_i`, degrees.
    pub spherical_deg: f64,
}

impl JointLimits {
    /// Whether every joint of a pose is within its range.
    pub fn admit(&self, a: &JointAngles) -> bool {
        a.max_universal() <= self.universal_deg.to_radians()
            && a.max_spherical() <= self.spherical_deg.to_radians()
    }
}

/// Three ultrasonic rangers on a ring, in the ring's plane, looking at the ring's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rangers {
    /// Distance of each transducer face from the ring's centre, m.
    pub mount_radius: f64,
    /// Azimuths of the three rangers in the ring frame, degrees (120° apart in the seed).
    pub azimuths_deg: [f64; 3],
    /// Standard deviation of the range noise, m.
    pub noise_sigma: f64,
    /// Resolution: readings are rounded to multiples of it, m (0 = no quantization).
    pub resolution: f64,
    /// Blind zone: echoes nearer than this are not reported, m.
    pub min_range: f64,
    /// Echoes farther than this are not reported, m.
    pub max_range: f64,
    /// Half-angle of the beam cone, degrees (0 = a single ray); the first echo inside the
    /// cone is reported.
    pub beam_half_angle_deg: f64,
    /// Probability that a reading returns no echo at all.
    pub lost_echo_probability: f64,
    /// A fourth ranger under ring 1 that looks down its axis at the ground (an addition to
    /// the seed's three per ring; off by default). It shares the others' noise, resolution,
    /// blind zone and dropouts, and reads up to [`Rangers::ground_max_range`].
    pub ground: bool,
    /// The ground ranger's maximum range, m.
    pub ground_max_range: f64,
}

/// Linear encoders on the six actuators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoders {
    /// Standard deviation of the length noise, m.
    pub noise_sigma: f64,
    /// Resolution (quantization step), m (0 = none).
    pub resolution: f64,
}

/// The actuator drive and the clamps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Largest actuator speed, m/s.
    pub max_velocity: f64,
    /// Largest actuator acceleration, m/s².
    pub max_acceleration: f64,
    /// Largest actuator jerk, m/s³ (the S-curve moves keep within it; see
    /// [`DEFAULT_MAX_JERK`]).
    pub max_jerk: f64,
    /// Rate of the command vectors sent to the actuators, Hz.
    pub control_rate_hz: f64,
    /// Time to clamp one ring and release the other, s.
    pub clamp_swap_s: f64,
    /// Standard deviation of the actuators' positioning error (achieved − commanded), m.
    pub tracking_sigma: f64,
}

/// The built-in drive's jerk limit, m/s³: the acceleration ramps of an S-curve move take
/// `max_acceleration / max_jerk` = 0.1 s, five control periods at 50 Hz, so a move from
/// rest costs 0.1 s more than the trapezoid while its acceleration never steps (a
/// trapezoid sampled at 50 Hz steps it by 0.1 m/s² in one period: 5 m/s³, up to 7.5 m/s³
/// once stretched to whole periods).
pub const DEFAULT_MAX_JERK: f64 = 1.0;

/// Everything the climb simulator needs to know about the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Joint layout and actuator limits (limits are required for climbing).
    pub geometry: Geometry,
    /// Ring body around the structure (both rings alike).
    pub ring: RingBody,
    /// Actuator body radius, for the leg-to-surface clearance, m.
    pub leg_radius: f64,
    /// Angular range of the universal and spherical joints.
    pub joints: JointLimits,
    /// The rangers (both rings alike).
    pub rangers: Rangers,
    /// The encoders.
    pub encoders: Encoders,
    /// The drive.
    pub drive: Drive,
    /// Masses, clamp friction and stiffnesses (for the forces; the kinematic climb does not
    /// depend on them).
    pub mechanics: crate::statics::Mechanics,
}

impl Robot {
    /// The built-in climbing robot: [`stewart_kinematics::builtin_cpr`] joints and limits,
    /// with the ring opening, sensors and drive chosen to pass the palm envelope (trunks of
    /// 0.25–0.50 m diameter ±10 %, bend radius ≥ 4 m; see `docs/climb.md`).
    ///
    /// ```
    /// let robot = stewart_climb::Robot::builtin();
    /// robot.validate().unwrap();
    /// // The opening clears the thickest trunk of the envelope (0.50 m + 10 %) by 4 cm.
    /// assert!(robot.ring.inner_radius - 0.275 >= 0.04);
    /// ```
    pub fn builtin() -> Robot {
        Robot {
            geometry: builtin_cpr(),
            // Thickest trunk of the envelope: 0.25 m radius + 10 % swelling = 0.275 m, plus
            // up to 12 mm of bark peaks: a 0.33 m opening leaves 43 mm for centring errors
            // and the tilt of a ring in a 4 m bend.
            ring: RingBody {
                inner_radius: 0.33,
                thickness: 0.06,
                // The thinnest trunk of the envelope is 0.25 m − 10 % = 0.1125 m in radius,
                // less up to 8 mm of bark valleys: pads reaching 0.09 m leave 14 mm more.
                clamp_min_radius: 0.09,
            },
            leg_radius: stewart_kinematics::CPR_LEG_RADIUS,
            // Wide-angle joints (±40°): the envelope's climbs lean the legs by up to 36.2°
            // (1,000 random palms; 35.2° on the default palm, 23.5° at home); see
            // docs/climb.md.
            joints: JointLimits {
                universal_deg: stewart_kinematics::CPR_MAX_JOINT_ANGLE_DEG,
                spherical_deg: stewart_kinematics::CPR_MAX_JOINT_ANGLE_DEG,
            },
            rangers: Rangers {
                // Recessed 3 cm into the ring so that the thickest trunk stays outside the
                // blind zone (0.36 − 0.287 = 73 mm > 30 mm) and the thinnest inside the
                // maximum range (0.36 − 0.1125 = 0.25 m < 0.50 m).
                mount_radius: 0.36,
                azimuths_deg: [90.0, 210.0, 330.0],
                noise_sigma: 0.002,
                resolution: 0.001,
                min_range: 0.03,
                max_range: 0.50,
                beam_half_angle_deg: 7.5,
                lost_echo_probability: 0.02,
                ground: false,
                ground_max_range: 5.0,
            },
            encoders: Encoders {
                noise_sigma: 2e-5,
                resolution: 1e-5,
            },
            drive: Drive {
                max_velocity: 0.05,
                max_acceleration: 0.10,
                max_jerk: DEFAULT_MAX_JERK,
                control_rate_hz: 50.0,
                clamp_swap_s: 2.0,
                tracking_sigma: 0.0,
            },
            mechanics: crate::statics::Mechanics::builtin(),
        }
    }

    /// The actuator limits (validated to exist by [`Robot::validate`]).
    pub fn limits(&self) -> Result<LegLimits, ClimbError> {
        self.geometry.limits().ok_or_else(|| {
            ClimbError::invalid(
                "robot.actuators",
                "min_length and max_length are required to climb",
            )
        })
    }

    /// Checks every field; names the first offending one.
    pub fn validate(&self) -> Result<(), ClimbError> {
        self.limits()?;
        self.mechanics.validate()?;
        self.validate_ring()?;
        self.validate_rangers()?;
        self.encoders.validate()?;
        self.drive.validate()
    }

    /// Checks that the structure can pass through the rings at all: its thickest section,
    /// bark included, inside the rings' opening (`ring.inner_radius`). A structure that fails
    /// this is bad input for this robot, refused before a climb starts.
    ///
    /// ```
    /// use stewart_climb::{structure::Structure, Robot};
    /// let robot = Robot::builtin();
    /// assert!(robot.check_structure(&Structure::straight(3.0, 0.2).unwrap()).is_ok());
    /// let e = robot.check_structure(&Structure::straight(3.0, 0.5).unwrap()).unwrap_err();
    /// assert!(e.to_string().starts_with("structure.radius = 0.5 with bark up to 0 m must be <"));
    /// ```
    pub fn check_structure(&self, s: &crate::structure::Structure) -> Result<(), ClimbError> {
        let (_, r_max) = s.radius_range();
        let thickest = r_max + s.bark().bound();
        if thickest < self.ring.inner_radius {
            return Ok(());
        }
        Err(ClimbError::param(
            "structure.radius",
            r_max,
            format!(
                "with bark up to {} m must be < ring.inner_radius = {} m (the rings' opening)",
                number(s.bark().bound()),
                number(self.ring.inner_radius)
            ),
        ))
    }

    fn validate_ring(&self) -> Result<(), ClimbError> {
        RING_INNER_RADIUS.check_as("robot.ring.inner_radius", self.ring.inner_radius)?;
        RING_THICKNESS.check_as("robot.ring.thickness", self.ring.thickness)?;
        RING_CLAMP_MIN_RADIUS
            .check_as("robot.ring.clamp_min_radius", self.ring.clamp_min_radius)?;
        if self.ring.clamp_min_radius >= self.ring.inner_radius {
            return Err(ClimbError::param(
                "robot.ring.clamp_min_radius",
                self.ring.clamp_min_radius,
                format!(
                    "must be < robot.ring.inner_radius = {}",
                    number(self.ring.inner_radius)
                ),
            ));
        }
        RING_LEG_RADIUS.check_as("robot.leg_radius", self.leg_radius)?;
        JOINT_LIMIT_DEG.check_as("joint_limits.universal_deg", self.joints.universal_deg)?;
        JOINT_LIMIT_DEG.check_as("joint_limits.spherical_deg", self.joints.spherical_deg)?;
        Ok(())
    }

    fn validate_rangers(&self) -> Result<(), ClimbError> {
        let r = &self.rangers;
        SENSOR_MOUNT_RADIUS.check(r.mount_radius)?;
        if r.mount_radius < self.ring.inner_radius {
            return Err(ClimbError::param(
                "sensors.mount_radius",
                r.mount_radius,
                format!(
                    "must be >= robot.ring.inner_radius = {}",
                    number(self.ring.inner_radius)
                ),
            ));
        }
        for (k, a) in r.azimuths_deg.iter().enumerate() {
            SENSOR_AZIMUTH_DEG.check_as(&format!("sensors.azimuths_deg[{k}]"), *a)?;
        }
        if !spread_enough(&r.azimuths_deg) {
            return Err(ClimbError::invalid(
                "sensors.azimuths_deg",
                "the three rangers must be at least 30° apart from each other",
            ));
        }
        SENSOR_NOISE_SIGMA.check(r.noise_sigma)?;
        SENSOR_RESOLUTION.check(r.resolution)?;
        SENSOR_MIN_RANGE.check(r.min_range)?;
        SENSOR_MAX_RANGE.check(r.max_range)?;
        if r.max_range <= r.min_range {
            return Err(ClimbError::param(
                "sensors.max_range",
                r.max_range,
                format!("must be > sensors.min_range = {}", number(r.min_range)),
            ));
        }
        SENSOR_BEAM_HALF_ANGLE_DEG.check(r.beam_half_angle_deg)?;
        SENSOR_LOST_ECHO_PROBABILITY.check(r.lost_echo_probability)?;
        SENSOR_GROUND_MAX_RANGE.check(r.ground_max_range)?;
        Ok(())
    }
}

impl Encoders {
    /// Checks both fields through their declared ranges ([`crate::params`]).
    pub fn validate(&self) -> Result<(), ClimbError> {
        ENCODER_NOISE_SIGMA.check(self.noise_sigma)?;
        ENCODER_RESOLUTION.check(self.resolution)?;
        Ok(())
    }
}

impl Drive {
    /// Checks every field through its declared range ([`crate::params`]).
    pub fn validate(&self) -> Result<(), ClimbError> {
        DRIVE_MAX_VELOCITY.check(self.max_velocity)?;
        DRIVE_MAX_ACCELERATION.check(self.max_acceleration)?;
        DRIVE_MAX_JERK.check(self.max_jerk)?;
        DRIVE_CONTROL_RATE_HZ.check(self.control_rate_hz)?;
        DRIVE_CLAMP_SWAP_S.check(self.clamp_swap_s)?;
        DRIVE_TRACKING_SIGMA.check(self.tracking_sigma)?;
        Ok(())
    }
}

fn spread_enough(az: &[f64; 3]) -> bool {
    let sep = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(360.0);
        d.min(360.0 - d)
    };
    sep(az[0], az[1]) >= 30.0 && sep(az[1], az[2]) >= 30.0 && sep(az[0], az[2]) >= 30.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_fields() {
        let mut r = Robot::builtin();
        r.rangers.noise_sigma = -1.0;
        assert_eq!(
            r.validate().unwrap_err().to_string(),
            "sensors.noise_sigma = -1 must be a finite number in [0, 0.05] m"
        );
        let mut r = Robot::builtin();
        r.rangers.azimuths_deg = [0.0, 10.0, 200.0];
        assert!(r
            .validate()
            .unwrap_err()
            .to_string()
            .contains("sensors.azimuths_deg"));
        let mut r = Robot::builtin();
        r.drive.max_velocity = f64::NAN;
        assert!(r
            .validate()
            .unwrap_err()
            .to_string()
            .contains("drive.max_velocity = NaN"));
        let mut r = Robot::builtin();
        r.geometry = r.geometry.with_limits(None).unwrap();
        assert!(r
            .validate()
            .unwrap_err()
            .to_string()
            .contains("robot.actuators"));
    }
}
