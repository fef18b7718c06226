//! The climbing robot's, its climb's and its structures' declared parameters: every
//! numeric input with its unit and physical range ([`stewart_kinematics::param::Param`]).
//!
//! [`crate::Robot::validate`], [`crate::ClimbConfig::validate`], the structure builders and
//! the protocol's `hello` all check through these entries, and the scenario reader, the
//! command line and Python reach them through those, so a value means the same on every
//! front. Relations between values (the clamp's reach inside the opening, the rangers on
//! the ring, the structure inside the ring) are checked beside them, by the same methods.
//!
//! ```
//! use stewart_climb::params;
//! assert!(params::SENSOR_NOISE_SIGMA.check(0.002).is_ok());
//! assert!(params::SENSOR_NOISE_SIGMA.check(1e300).is_err());
//! assert!(params::ALL.iter().all(|p| p.min < p.max));
//! ```

stewart_kinematics::declare_params! {
    "Every declared parameter of the climbing robot, its climb and its structures.";
    /// `ring.inner_radius`: the ring's opening.
    RING_INNER_RADIUS = above("ring.inner_radius", "m", 0.0, 2.0,
        "an opening up to 4 m across: the trunks, pipes and poles a climbing ring is built for");
    /// `ring.thickness`: the ring's axial thickness at the opening.
    RING_THICKNESS = above("ring.thickness", "m", 0.0, 0.5,
        "a ring, not a tube (the built-in's is 0.06 m)");
    /// `ring.clamp_min_radius`: how far the pads close.
    RING_CLAMP_MIN_RADIUS = above("ring.clamp_min_radius", "m", 0.0, 2.0,
        "inside the opening (checked against ring.inner_radius)");
    /// `ring.leg_radius`: the actuators' body radius (leg-to-structure clearance).
    RING_LEG_RADIUS = closed("ring.leg_radius", "m", 0.0, 0.25,
        "an actuator body up to 0.5 m across (the built-in's: 0.025 m)");
    /// `joint_limits.universal_deg` and `joint_limits.spherical_deg`.
    JOINT_LIMIT_DEG = closed("joint_limits.deg", "deg", 1.0, 90.0,
        "a joint's largest angle from its axis, square to its ring");
    /// `sensors.mount_radius`: the rangers' radius on the ring.
    SENSOR_MOUNT_RADIUS = above("sensors.mount_radius", "m", 0.0, 5.0,
        "on the ring, outside its opening (checked against ring.inner_radius)");
    /// `sensors.azimuths_deg[k]`.
    SENSOR_AZIMUTH_DEG = closed("sensors.azimuths_deg", "deg", -360.0, 360.0, "one turn either way");
    /// `sensors.noise_sigma`: the rangers' noise (one standard deviation).
    SENSOR_NOISE_SIGMA = closed("sensors.noise_sigma", "m", 0.0, 0.05,
        "ultrasonic rangers read to millimetres; 5 cm of noise exceeds the ring's centring margin");
    /// `sensors.resolution`: readings rounded to multiples of it.
    SENSOR_RESOLUTION = closed("sensors.resolution", "m", 0.0, 0.05,
        "as the noise: a 5 cm step cannot centre the ring");
    /// `sensors.min_range`: the blind zone.
    SENSOR_MIN_RANGE = closed("sensors.min_range", "m", 0.0, 10.0,
        "an ultrasonic ranger's blind zone is centimetres");
    /// `sensors.max_range`.
    SENSOR_MAX_RANGE = above("sensors.max_range", "m", 0.0, 20.0,
        "ultrasonic rangers in air reach a few metres");
    /// `sensors.beam_half_angle_deg`.
    SENSOR_BEAM_HALF_ANGLE_DEG = closed("sensors.beam_half_angle_deg", "deg", 0.0, 45.0,
        "the half-angle of an ultrasonic beam");
    /// `sensors.lost_echo_probability`.
    SENSOR_LOST_ECHO_PROBABILITY = closed("sensors.lost_echo_probability", "", 0.0, 1.0,
        "a probability");
    /// `sensors.ground_max_range`: the ground ranger's range.
    SENSOR_GROUND_MAX_RANGE = closed("sensors.ground_max_range", "m", 0.1, 100.0,
        "a downward ranger's reach");
    /// `encoders.noise_sigma`.
    ENCODER_NOISE_SIGMA = closed("encoders.noise_sigma", "m", 0.0, 0.01,
        "an actuator's encoder reads to micrometres; a centimetre of noise is no encoder");
    /// `encoders.resolution`.
    ENCODER_RESOLUTION = closed("encoders.resolution", "m", 0.0, 0.01, "as the noise");
    /// `drive.max_velocity`.
    DRIVE_MAX_VELOCITY = closed("drive.max_velocity", "m/s", 1e-4, 10.0,
        "electric linear actuators: 0.1 mm/s to 10 m/s");
    /// `drive.max_acceleration`.
    DRIVE_MAX_ACCELERATION = closed("drive.max_acceleration", "m/s²", 1e-4, 100.0,
        "up to 10 g");
    /// `drive.max_jerk`.
    DRIVE_MAX_JERK = closed("drive.max_jerk", "m/s³", 1e-3, 1e4, "an S-curve's jerk");
    /// `drive.control_rate_hz`.
    DRIVE_CONTROL_RATE_HZ = closed("drive.control_rate_hz", "Hz", 1.0, 10_000.0,
        "a multiaxis card's set-point rate");
    /// `drive.clamp_swap_s`: the time to open one clamp and close the other.
    DRIVE_CLAMP_SWAP_S = closed("drive.clamp_swap_s", "s", 0.0, 60.0,
        "a clamp that takes a minute is out of order");
    /// `drive.tracking_sigma`: the drive's tracking error.
    DRIVE_TRACKING_SIGMA = closed("drive.tracking_sigma", "m", 0.0, 0.01,
        "a servo drive follows to well under a centimetre");
    /// `mechanics.ring_kg[k]`.
    MECH_RING_KG = closed("mechanics.ring_kg", "kg", 0.0, 1e4, "a ring a crane lifts");
    /// `mechanics.leg_kg`.
    MECH_LEG_KG = closed("mechanics.leg_kg", "kg", 0.0, 1e3, "one actuator");
    /// `mechanics.leg_com_fraction`: the leg's centre of mass along it.
    MECH_LEG_COM_FRACTION = closed("mechanics.leg_com_fraction", "", 0.0, 1.0,
        "a point of the leg, from its ring-1 joint");
    /// `mechanics.payload_kg`.
    MECH_PAYLOAD_KG = closed("mechanics.payload_kg", "kg", 0.0, 1e5,
        "with the rest under 100 t (checked)");
    /// `mechanics.payload_offset[k]`.
    MECH_PAYLOAD_OFFSET = closed("mechanics.payload_offset", "m", -10.0, 10.0,
        "on or near its ring");
    /// `mechanics.clamp_friction`.
    MECH_CLAMP_FRICTION = closed("mechanics.clamp_friction", "", 0.01, 5.0,
        "a static friction coefficient");
    /// `mechanics.clamp_stiffness`.
    MECH_CLAMP_STIFFNESS = above("mechanics.clamp_stiffness", "N/m", 0.0, 1e10,
        "pads on a structure; 1e10 N/m is a steel bar 0.1 m thick and 8 cm long");
    /// `mechanics.leg_stiffness`.
    MECH_LEG_STIFFNESS = above("mechanics.leg_stiffness", "N/m", 0.0, 1e10,
        "one actuator's axial stiffness (the built-in's: 2e7 N/m)");
    /// `climb.delta`: the step.
    CLIMB_DELTA = closed("climb.delta", "m", 1e-3, 1.0, "a millimetre to a metre");
    /// `climb.min_delta`: the adaptive step's smallest (at most `climb.delta`).
    CLIMB_MIN_DELTA = closed("climb.min_delta", "m", 1e-3, 1.0, "as climb.delta");
    /// `climb.reference_bend_radius`: the bend at which the adaptive step is halved.
    CLIMB_REFERENCE_BEND_RADIUS = above("climb.reference_bend_radius", "m", 0.0, 1e4,
        "a bend of 10 km is straight at a robot's scale");
    /// `climb.top_margin`.
    CLIMB_TOP_MARGIN = closed("climb.top_margin", "m", 0.0, 100.0, "below the top");
    /// `climb.ground_clearance_m`.
    CLIMB_GROUND_CLEARANCE = closed("climb.ground_clearance_m", "m", 0.05, 100.0,
        "above the ground");
    /// `climb.ring1_offset_m` and `climb.ring2_offset_m` entries.
    CLIMB_RING_OFFSET = closed("climb.ring_offset_m", "m", -0.2, 0.2,
        "an installation off the axis by up to 0.2 m");
    /// `climb.ring1_tilt_deg` and `climb.ring2_tilt_deg` entries.
    CLIMB_RING_TILT_DEG = closed("climb.ring_tilt_deg", "deg", -20.0, 20.0,
        "an installation tilted by up to 20°");
    /// `climb.max_condition`: the legs' Jacobian's singularity threshold.
    CLIMB_MAX_CONDITION = closed("climb.max_condition", "", 1.0, 1e12, "a condition number");
    /// `climb.max_phi_q_condition`: the constraint Jacobian's singularity threshold.
    CLIMB_MAX_PHI_Q_CONDITION = closed("climb.max_phi_q_condition", "", 1.0, 1e12,
        "a condition number");
    /// `climb.turn_deg`.
    CLIMB_TURN_DEG = closed("climb.turn_deg", "deg", -3600.0, 3600.0, "ten turns either way");
    /// `climb.turn_step_deg`.
    CLIMB_TURN_STEP_DEG = closed("climb.turn_step_deg", "deg", 0.1, 45.0, "a step of the turn");
    /// `climb.clearance_step`.
    CLIMB_CLEARANCE_STEP = closed("climb.clearance_step", "m", 1e-4, 0.5,
        "the clearance check's sampling along a leg");
    /// `structure.length`, `structure.height`-like lengths along a structure.
    STRUCTURE_LENGTH = above("structure.length", "m", 0.0, 1e4,
        "palms stand up to 60 m, towers a few hundred metres");
    /// `structure.radius` and `structure.radii[k]`.
    STRUCTURE_RADIUS = above("structure.radius", "m", 0.0, 2.0,
        "the largest ring opening (ring.inner_radius)");
    /// `structure.lead_in` and `structure.lead_out` of an elbow.
    STRUCTURE_LEAD = closed("structure.lead", "m", 0.0, 1e4, "as structure.length");
    /// `structure.bend_radius` of an elbow.
    STRUCTURE_BEND_RADIUS = above("structure.bend_radius", "m", 0.0, 1e4,
        "checked against the tube's radius");
    /// `structure.angle_deg` of an elbow.
    STRUCTURE_ANGLE_DEG = closed("structure.angle_deg", "deg", 0.0, 180.0, "a bend");
    /// `structure.helix_radius`.
    STRUCTURE_HELIX_RADIUS = above("structure.helix_radius", "m", 0.0, 100.0,
        "a coiled pipe, checked against the tube's radius");
    /// `structure.pitch` of a helix.
    STRUCTURE_PITCH = above("structure.pitch", "m", 0.0, 1e3,
        "the rise per turn, more than the tube's diameter (checked)");
    /// A coordinate of a polyline's `structure.centerline` point.
    STRUCTURE_COORDINATE = closed("structure.centerline", "m", -1e4, 1e4,
        "within 10 km of the origin");
    /// `structure.roughness_rms`.
    STRUCTURE_ROUGHNESS_RMS = closed("structure.roughness_rms", "m", 0.0, 0.05, "bark");
    /// `structure.height` of a palm.
    PALM_HEIGHT = closed("structure.height", "m", 2.0, 100.0, "palms stand up to 60 m");
    /// `structure.diameter` of a palm.
    PALM_DIAMETER = closed("structure.diameter", "m", 0.02, 5.0, "a trunk");
    /// `structure.taper` of a palm.
    PALM_TAPER = closed("structure.taper", "", 0.0, 0.9, "relative loss of radius");
    /// `structure.lean_deg` of a palm.
    PALM_LEAN_DEG = closed("structure.lean_deg", "deg", 0.0, 80.0, "from vertical");
    /// `structure.lean_azimuth_deg` of a palm.
    PALM_LEAN_AZIMUTH_DEG = closed("structure.lean_azimuth_deg", "deg", -360.0, 360.0,
        "one turn either way");
    /// `structure.sweep_amplitude` of a palm.
    PALM_SWEEP_AMPLITUDE = closed("structure.sweep_amplitude", "m", 0.0, 10.0, "a sway");
    /// `structure.sweep_wavelength` of a palm.
    PALM_SWEEP_WAVELENGTH = closed("structure.sweep_wavelength", "m", 0.5, 1000.0, "a sway");
    /// `structure.min_bend_radius` of a palm.
    PALM_MIN_BEND_RADIUS = above("structure.min_bend_radius", "m", 0.0, 1e4,
        "more than the trunk's diameter (checked)");
    /// `structure.narrowing_depth` of a palm.
    PALM_NARROWING_DEPTH = closed("structure.narrowing_depth", "", 0.0, 0.5,
        "relative change of radius");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_is_finite_ordered_and_explained() {
        for p in ALL {
            assert!(
                p.min.is_finite() && p.max.is_finite() && p.min < p.max,
                "{p:?}"
            );
            assert!(!p.why.is_empty(), "{}", p.field);
        }
    }

    #[test]
    fn the_builtin_robot_is_inside_every_range() {
        let r = crate::Robot::builtin();
        for (p, v) in [
            (RING_INNER_RADIUS, r.ring.inner_radius),
            (RING_THICKNESS, r.ring.thickness),
            (SENSOR_NOISE_SIGMA, r.rangers.noise_sigma),
            (SENSOR_MAX_RANGE, r.rangers.max_range),
            (MECH_CLAMP_STIFFNESS, r.mechanics.clamp_stiffness),
            (MECH_LEG_STIFFNESS, r.mechanics.leg_stiffness),
        ] {
            assert!(p.contains(v), "{} = {v}", p.field);
        }
    }
}
