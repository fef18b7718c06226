//! The suspension scenario's declared parameters: every numeric value of a scenario file
//! with its unit and range ([`stewart_kinematics::param::Param`]), and the run options
//! that stand for scenario values (`--duration`) or sweep them (the envelope's winds and
//! latencies).
//!
//! Each section's `validate` ([`crate::config`]) checks its values through these entries,
//! and the scenario reader, the command line, the MJCF export and Python reach them
//! through [`crate::config::Scenario::validate`], so a value means the same on every
//! front. An entry of an array (`car.inertia[1]`, `cables[3].anchor[2]`) is checked by
//! its array's entry under its own name ([`Param::check_as`](stewart_kinematics::param::Param::check_as)). Relations between values
//! (a rigid body's moments, the leg bodies on their legs, the sensors' rates against the
//! servo's, the run's size) are checked beside them, by the same methods.
//!
//! A few values are bounded by a relation checked beside them as much as by their range:
//! `sensor.rate_hz` and `sensor.tracker.rate_hz` at most `control.rate_hz`,
//! `sensor.latency_s` at most the run's duration, `wind.max_frequency_hz` by the wind
//! samples of the run. Their ranges are the widest those relations leave (the largest
//! servo rate, the longest run, the wind samples of a one-second run).
//!
//! ```
//! use stewart_suspension::params;
//! assert!(params::CAR_MASS.check(26180.0).is_ok());
//! let e = params::CAR_MASS.check(1e308).unwrap_err();
//! assert_eq!(e.to_string(), "car.mass = 1e308 must be a finite number in (0, 1e8] kg");
//! let e = params::CAR_INERTIA.check_as("car.inertia[1]", -1.0).unwrap_err();
//! assert_eq!(e.field, "car.inertia[1]");
//! assert!(params::DURATION.check(600.0).is_ok());
//! assert!(params::ALL.iter().all(|p| p.min < p.max));
//! ```

// The bounds several entries share: wide enough for any real installation, narrow enough
// that no product or square of the scenario's values overflows.

/// Largest mass of the car, kg (100,000 t).
const CAR_MASS_MAX: f64 = 1e8;
/// Largest mass of the platform and of a leg body, kg.
const BODY_MASS_MAX: f64 = 1e7;
/// Largest principal moment of inertia, kg·m².
const INERTIA_MAX: f64 = 1e12;
/// Largest coordinate of an anchor, an attachment, a position, m.
const POSITION_MAX: f64 = 1e5;
/// Largest drag area `C_d A`, m².
const DRAG_AREA_MAX: f64 = 1e5;
/// Largest coordinate of a body's centre of pressure from its centre of mass, m.
const CENTER_OF_PRESSURE_MAX: f64 = 100.0;
/// Largest force (pretension, actuator force, friction), N.
const FORCE_MAX: f64 = 1e10;
/// Largest gain or spring rate, N/m, and damping, N·s/m.
const GAIN_MAX: f64 = 1e12;
/// Longest latency of the inertial unit and the trackers, and longest prediction lead, s.
const LATENCY_MAX: f64 = 10.0;
/// Largest servo rate, Hz.
const CONTROL_RATE_MAX: f64 = 1e5;
/// Longest run, s.
const DURATION_MAX: f64 = 1e6;
/// Highest wind frequency a run can synthesize: 4 samples per period over a second.
const WIND_FREQUENCY_MAX: f64 = crate::sim::MAX_WIND_SAMPLES / 4.0;

stewart_kinematics::declare_params! {
    "Every declared parameter of the suspension scenario and of its run options.";
    /// `environment.gravity` (acts along −z).
    ENV_GRAVITY = above("environment.gravity", "m/s²", 0.0, 100.0,
        "ten times the Earth's; the car must hang, so gravity must pull");
    /// `environment.air_density`.
    ENV_AIR_DENSITY = closed("environment.air_density", "kg/m³", 0.0, 100.0,
        "0 is vacuum (no drag); sea-level air is 1.2");
    /// `environment.cable_damping_ratio`: the lowest suspension mode's damping ratio,
    /// below 1 (the largest double under 1: [`Param`](stewart_kinematics::param::Param) has no open upper edge).
    ENV_CABLE_DAMPING_RATIO = closed("environment.cable_damping_ratio", "", 0.0, 1.0f64.next_down(),
        "below critical damping (1): the lowest mode still oscillates");
    /// `car.mass`.
    CAR_MASS = above("car.mass", "kg", 0.0, CAR_MASS_MAX,
        "a body with mass; 100,000 t keeps products of the scenario's values finite");
    /// `car.inertia[k]`: the car's principal moments.
    CAR_INERTIA = above("car.inertia", "kg·m²", 0.0, INERTIA_MAX,
        "a rigid body's moment is positive (the three together are checked for the triangle inequality)");
    /// `car.position[k]`: the car's design position.
    CAR_POSITION = closed("car.position", "m", -POSITION_MAX, POSITION_MAX,
        "within 100 km of the origin");
    /// `car.drag_area[k]`: `C_d A` along the car's axes.
    CAR_DRAG_AREA = closed("car.drag_area", "m²", 0.0, DRAG_AREA_MAX,
        "a drag area is not negative; 0 is no drag");
    /// `car.center_of_pressure[k]`, from the car's centre of mass.
    CAR_CENTER_OF_PRESSURE = closed("car.center_of_pressure", "m",
        -CENTER_OF_PRESSURE_MAX, CENTER_OF_PRESSURE_MAX,
        "on the body (FAST's cabin is 13 m across)");
    /// `platform.mass`.
    PLATFORM_MASS = above("platform.mass", "kg", 0.0, BODY_MASS_MAX,
        "a body with mass, lighter than the largest car");
    /// `platform.inertia[k]`: the platform's principal moments.
    PLATFORM_INERTIA = above("platform.inertia", "kg·m²", 0.0, INERTIA_MAX,
        "a rigid body's moment is positive (the three together are checked for the triangle inequality)");
    /// `platform.com[k]`: the platform's centre of mass in the ring-2 frame.
    PLATFORM_COM = closed("platform.com", "m", -POSITION_MAX, POSITION_MAX,
        "as the positions");
    /// `platform.drag_area[k]`.
    PLATFORM_DRAG_AREA = closed("platform.drag_area", "m²", 0.0, DRAG_AREA_MAX,
        "a drag area is not negative; 0 is no drag");
    /// `platform.center_of_pressure[k]`.
    PLATFORM_CENTER_OF_PRESSURE = closed("platform.center_of_pressure", "m",
        -CENTER_OF_PRESSURE_MAX, CENTER_OF_PRESSURE_MAX,
        "on the body (a feed platform is a few metres across)");
    /// `mount.position[k]`: ring 1's origin in the car frame.
    MOUNT_POSITION = closed("mount.position", "m", -POSITION_MAX, POSITION_MAX,
        "as the positions");
    /// `mount.rpy_deg[k]`: ring 1's orientation on the car.
    MOUNT_RPY_DEG = closed("mount.rpy_deg", "deg", -360.0, 360.0, "one turn either way");
    /// `legs.cylinder_mass`.
    LEGS_CYLINDER_MASS = above("legs.cylinder_mass", "kg", 0.0, BODY_MASS_MAX,
        "a body with mass (set legs.massless for none)");
    /// `legs.rod_mass`.
    LEGS_ROD_MASS = above("legs.rod_mass", "kg", 0.0, BODY_MASS_MAX,
        "a body with mass (set legs.massless for none)");
    /// `legs.cylinder_inertia[k]`: `[transverse, axial]`.
    LEGS_CYLINDER_INERTIA = above("legs.cylinder_inertia", "kg·m²", 0.0, INERTIA_MAX,
        "a rigid body's moment is positive (the axial at most twice the transverse, checked)");
    /// `legs.rod_inertia[k]`: `[transverse, axial]`.
    LEGS_ROD_INERTIA = above("legs.rod_inertia", "kg·m²", 0.0, INERTIA_MAX,
        "a rigid body's moment is positive (the axial at most twice the transverse, checked)");
    /// `legs.cylinder_com`: from the universal joint.
    LEGS_CYLINDER_COM = closed("legs.cylinder_com", "m", 0.0, POSITION_MAX,
        "a point of the leg from its joint (at most the shortest leg length, checked)");
    /// `legs.rod_com`: from the spherical joint.
    LEGS_ROD_COM = closed("legs.rod_com", "m", 0.0, POSITION_MAX,
        "a point of the leg from its joint (at most the shortest leg length, checked)");
    /// `cables[i].anchor[k]`.
    CABLE_ANCHOR = closed("cables.anchor", "m", -POSITION_MAX, POSITION_MAX,
        "as the positions");
    /// `cables[i].attachment[k]`, car frame.
    CABLE_ATTACHMENT = closed("cables.attachment", "m", -POSITION_MAX, POSITION_MAX,
        "as the positions");
    /// `cables[i].ea`: the rope's axial stiffness.
    CABLE_EA = above("cables.ea", "N", 0.0, 1e13,
        "a rope stretches; 1e13 N is a steel bar 8 m across");
    /// `cables[i].mass_per_length`.
    CABLE_MASS_PER_LENGTH = closed("cables.mass_per_length", "kg/m", 0.0, 1e4,
        "0 is a weightless straight spring; 10 t/m is no rope");
    /// `cables[i].diameter`: exposed to the wind.
    CABLE_DIAMETER = closed("cables.diameter", "m", 0.0, 10.0,
        "0 is no drag on the cable");
    /// `cables[i].pretension`: a stabilizing cable's tension at the design position.
    CABLE_PRETENSION = above("cables.pretension", "N", 0.0, FORCE_MAX,
        "a cable can only pull");
    /// `cable_dynamics.drag_coefficient`: of the cross flow on a cable.
    CABLE_DRAG_COEFFICIENT = closed("cable_dynamics.drag_coefficient", "", 0.0, 10.0,
        "a stranded rope's is about 1.2");
    /// `wind.mean_speed`: at the car.
    WIND_MEAN_SPEED = closed("wind.mean_speed", "m/s", 0.0, 100.0,
        "0 is still air; 100 m/s is beyond the strongest hurricanes' sustained winds");
    /// `wind.direction_deg`: the direction the wind blows towards.
    WIND_DIRECTION_DEG = closed("wind.direction_deg", "deg", -360.0, 360.0,
        "one turn either way");
    /// `wind.turbulence_intensity`: `σ_u / U`.
    WIND_TURBULENCE_INTENSITY = closed("wind.turbulence_intensity", "", 0.0, 2.0,
        "a ratio; 0 is a steady wind");
    /// `wind.length_scale`: the Kaimal length scale.
    WIND_LENGTH_SCALE = above("wind.length_scale", "m", 0.0, 1e5,
        "the size of the gusts (IEC 61400-1 gives 340.2 m)");
    /// `wind.lateral_ratio`: `σ_v / σ_u`.
    WIND_LATERAL_RATIO = closed("wind.lateral_ratio", "", 0.0, 10.0, "a ratio of deviations");
    /// `wind.vertical_ratio`: `σ_w / σ_u`.
    WIND_VERTICAL_RATIO = closed("wind.vertical_ratio", "", 0.0, 10.0, "a ratio of deviations");
    /// `wind.max_frequency_hz`: the highest frequency synthesized.
    WIND_MAX_FREQUENCY_HZ = above("wind.max_frequency_hz", "Hz", 0.0, WIND_FREQUENCY_MAX,
        "4 wind samples per period of it over a 1 s run; the run's samples are checked too");
    /// `sensor.rate_hz`: the base pose's sample rate.
    SENSOR_RATE_HZ = above("sensor.rate_hz", "Hz", 0.0, CONTROL_RATE_MAX,
        "at most control.rate_hz (checked), itself at most 1e5 Hz");
    /// `sensor.latency_s`: from sampling to availability.
    SENSOR_LATENCY_S = closed("sensor.latency_s", "s", 0.0, DURATION_MAX,
        "at most the run's duration (checked with the run's size), itself at most 1e6 s");
    /// `sensor.position_noise_m`: per axis, one standard deviation.
    SENSOR_POSITION_NOISE_M = closed("sensor.position_noise_m", "m", 0.0, 1.0,
        "total stations read to millimetres");
    /// `sensor.orientation_noise_deg`: per axis, one standard deviation.
    SENSOR_ORIENTATION_NOISE_DEG = closed("sensor.orientation_noise_deg", "deg", 0.0, 10.0,
        "a measured orientation, not a guess");
    /// `sensor.encoder_resolution_m`: of the actuator lengths.
    SENSOR_ENCODER_RESOLUTION_M = closed("sensor.encoder_resolution_m", "m", 0.0, 0.1,
        "an encoder reads to micrometres; 0 is exact");
    /// `sensor.imu.rate_hz`: the inertial unit's own output rate.
    IMU_RATE_HZ = above("sensor.imu.rate_hz", "Hz", 0.0, 1e6,
        "an inertial unit's output rate; at least control.rate_hz (checked)");
    /// `sensor.imu.latency_s`.
    IMU_LATENCY_S = closed("sensor.imu.latency_s", "s", 0.0, LATENCY_MAX,
        "a delay of a few milliseconds; the fusion buffers it");
    /// `sensor.imu.gyro_arw_deg_per_sqrt_h`: the gyros' angular random walk.
    IMU_GYRO_ARW = closed("sensor.imu.gyro_arw_deg_per_sqrt_h", "deg/√h", 0.0, 1e4,
        "a datasheet's noise density; 0 is a perfect gyro");
    /// `sensor.imu.gyro_bias_deg_per_h`: the gyros' bias instability.
    IMU_GYRO_BIAS = closed("sensor.imu.gyro_bias_deg_per_h", "deg/h", 0.0, 1e4,
        "a datasheet's bias instability; 0 is no bias");
    /// `sensor.imu.accel_vrw_m_per_s_per_sqrt_h`: the accelerometers' velocity random walk.
    IMU_ACCEL_VRW = closed("sensor.imu.accel_vrw_m_per_s_per_sqrt_h", "m/s/√h", 0.0, 1e4,
        "a datasheet's noise density; 0 is a perfect accelerometer");
    /// `sensor.imu.accel_bias_mg`: the accelerometers' bias instability.
    IMU_ACCEL_BIAS_MG = closed("sensor.imu.accel_bias_mg", "mg", 0.0, 1e4,
        "a datasheet's bias instability (1 mg = 9.80665e-3 m/s²); 0 is no bias");
    /// `sensor.tracker.rate_hz`.
    TRACKER_RATE_HZ = above("sensor.tracker.rate_hz", "Hz", 0.0, CONTROL_RATE_MAX,
        "at most control.rate_hz (checked), itself at most 1e5 Hz");
    /// `sensor.tracker.latency_s`.
    TRACKER_LATENCY_S = closed("sensor.tracker.latency_s", "s", 0.0, LATENCY_MAX,
        "a delay; the fusion buffers it");
    /// `sensor.tracker.position_noise_m`.
    TRACKER_POSITION_NOISE_M = closed("sensor.tracker.position_noise_m", "m", 0.0, 1.0,
        "laser trackers read to micrometres");
    /// `sensor.tracker.orientation_noise_deg`.
    TRACKER_ORIENTATION_NOISE_DEG = closed("sensor.tracker.orientation_noise_deg", "deg",
        0.0, 10.0, "a measured orientation, not a guess");
    /// `actuator.max_force`.
    ACTUATOR_MAX_FORCE = above("actuator.max_force", "N", 0.0, FORCE_MAX,
        "an actuator that can push");
    /// `actuator.kp`.
    ACTUATOR_KP = closed("actuator.kp", "N/m", 0.0, GAIN_MAX,
        "a servo's stiffness; 0 is no position feedback");
    /// `actuator.kd`.
    ACTUATOR_KD = closed("actuator.kd", "N·s/m", 0.0, GAIN_MAX,
        "a servo's damping; 0 is no rate feedback");
    /// `actuator.end_stop_stiffness`: beyond the stroke.
    ACTUATOR_END_STOP_STIFFNESS = closed("actuator.end_stop_stiffness", "N/m", 0.0, GAIN_MAX,
        "a spring rate; 0 is no end stop");
    /// `actuator.max_speed`: the leg's no-load speed.
    ACTUATOR_MAX_SPEED = above("actuator.max_speed", "m/s", 0.0, 1e3,
        "a motor that moves; leave it out for no speed limit");
    /// `actuator.bandwidth_hz`: of the force loop.
    ACTUATOR_BANDWIDTH_HZ = above("actuator.bandwidth_hz", "Hz", 0.0, 1e6,
        "a first-order lag; leave it out for an ideal force source");
    /// `actuator.coulomb_friction_n`.
    ACTUATOR_COULOMB_FRICTION_N = closed("actuator.coulomb_friction_n", "N", 0.0, FORCE_MAX,
        "a friction force; 0 is none");
    /// `actuator.viscous_friction`.
    ACTUATOR_VISCOUS_FRICTION = closed("actuator.viscous_friction", "N·s/m", 0.0, GAIN_MAX,
        "a damping; 0 is none");
    /// `control.rate_hz`: the servo rate, one integration step per period.
    CONTROL_RATE_HZ = closed("control.rate_hz", "Hz", 1.0, CONTROL_RATE_MAX,
        "a servo card's rate; the run's steps are bounded too (checked with the run's size)");
    /// `control.prediction_lead_s`: beyond the measurement's age.
    CONTROL_PREDICTION_LEAD_S = closed("control.prediction_lead_s", "s", 0.0, LATENCY_MAX,
        "a prediction of seconds, not minutes");
    /// `control.kalman_jerk_psd`: the Kalman filter's jerk spectral density.
    CONTROL_KALMAN_JERK_PSD = above("control.kalman_jerk_psd", "(m/s³)²/Hz", 0.0, 1e6,
        "a process noise the filter can weigh");
    /// `simulation.duration_s`, and the `--duration` and `duration` that stand for it.
    DURATION = above("simulation.duration_s", "s", 0.0, DURATION_MAX,
        "a run of up to 11.6 days; the run's size is checked as well");
    /// `simulation.output_rate_hz`: of the recorded time series.
    SIMULATION_OUTPUT_RATE_HZ = above("simulation.output_rate_hz", "Hz", 0.0, CONTROL_RATE_MAX,
        "at most the largest servo rate; the recorded rows are bounded too (checked)");
    /// `base_motion.amplitude_m[k]`.
    BASE_MOTION_AMPLITUDE_M = closed("base_motion.amplitude_m", "m", -1e3, 1e3,
        "a car swinging by up to a kilometre");
    /// `base_motion.rotation_amplitude_deg[k]`.
    BASE_MOTION_ROTATION_AMPLITUDE_DEG = closed("base_motion.rotation_amplitude_deg", "deg",
        -90.0, 90.0, "a quarter turn either way");
    /// `base_motion.frequency_hz`.
    BASE_MOTION_FREQUENCY_HZ = above("base_motion.frequency_hz", "Hz", 0.0, 100.0,
        "a sinusoid the servo can follow");
    /// `tracking.sphere_center[k]`: the reflector's sphere.
    TRACKING_SPHERE_CENTER = closed("tracking.sphere_center", "m", -POSITION_MAX, POSITION_MAX,
        "as the positions");
    /// `tracking.latitude_deg`: the site's, north positive.
    TRACKING_LATITUDE_DEG = closed("tracking.latitude_deg", "deg", -90.0, 90.0, "a latitude");
    /// `tracking.ramp_s`: the track's rate ramps up from rest over it.
    TRACKING_RAMP_S = closed("tracking.ramp_s", "s", 0.0, 1e5, "0 starts at the sidereal rate");
    /// `tracking.waypoint_s`: the interval of the winch waypoints.
    TRACKING_WAYPOINT_S = closed("tracking.waypoint_s", "s", 0.1, 3600.0,
        "below 0.1 s the waypoints would outnumber the control periods of a long track");
    /// An entry of the envelope's `--winds`: a mean wind speed swept.
    ENVELOPE_WIND = closed("--winds", "m/s", 0.5, 60.0,
        "from a light breeze to typhoon force");
    /// An entry of the envelope's `--latencies`: a base-pose latency swept.
    ENVELOPE_LATENCY = closed("--latencies", "s", 0.0, 2.0,
        "up to 2 s of base-pose delay (fast-feed's: 0.24 s)");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Scenario;
    use std::collections::HashSet;
    use stewart_kinematics::param::Param;
    use stewart_kinematics::{Geometry, HexRings, LegLimits};

    /// The entries that are pure numbers (ratios, coefficients).
    const DIMENSIONLESS: &[&str] = &[
        "environment.cable_damping_ratio",
        "cable_dynamics.drag_coefficient",
        "wind.turbulence_intensity",
        "wind.lateral_ratio",
        "wind.vertical_ratio",
    ];

    #[test]
    fn every_range_is_ordered_explained_and_named_once() {
        let mut fields = HashSet::new();
        for p in ALL {
            assert!(
                p.min.is_finite() && p.max.is_finite() && p.min < p.max,
                "{p:?}"
            );
            assert!(!p.why.is_empty(), "{}", p.field);
            assert_eq!(
                p.unit.is_empty(),
                DIMENSIONLESS.contains(&p.field),
                "{}: unit {:?}",
                p.field,
                p.unit
            );
            assert!(fields.insert(p.field), "{} declared twice", p.field);
        }
        assert!(DIMENSIONLESS.iter().all(|f| fields.contains(f)));
    }

    #[test]
    fn the_edges_are_where_they_are_declared() {
        for p in ALL {
            assert_eq!(p.contains(p.min), !p.min_open, "{}", p.field);
            assert!(!p.contains(p.min.next_down()), "{}", p.field);
            assert!(p.contains(p.min.next_up()), "{}", p.field);
            assert!(p.contains(p.max), "{}", p.field);
            assert!(p.contains(p.max.next_down()), "{}", p.field);
            assert!(!p.contains(p.max.next_up()), "{}", p.field);
            assert!(
                !p.contains(f64::NAN) && !p.contains(f64::INFINITY),
                "{}",
                p.field
            );
            let e = p.check_as("x[1]", f64::NAN).unwrap_err();
            assert_eq!(e.to_string(), format!("x[1] = NaN {}", p.requirement()));
        }
        assert!(!ENV_CABLE_DAMPING_RATIO.contains(1.0));
    }

    /// A built-in scenario file as the library sees it.
    fn parse(text: &str) -> Scenario {
        let t: toml::Table = text.parse().unwrap();
        let section = |k: &str| t[k].clone();
        let robot = &t["robot"];
        let f = |s: &str, k: &str| robot[s][k].as_float().unwrap();
        let rings = HexRings {
            base_radius: f("rings", "base_radius"),
            platform_radius: f("rings", "platform_radius"),
            base_half_angle_deg: f("rings", "base_half_angle_deg"),
            platform_half_angle_deg: f("rings", "platform_half_angle_deg"),
        };
        let limits = LegLimits::new(f("actuators", "min_length"), f("actuators", "max_length"));
        Scenario {
            geometry: Geometry::hexagonal(&rings, Some(limits.unwrap())).unwrap(),
            environment: section("environment").try_into().unwrap(),
            car: section("car").try_into().unwrap(),
            platform: section("platform").try_into().unwrap(),
            mount: section("mount").try_into().unwrap(),
            legs: section("legs").try_into().unwrap(),
            cables: section("cables").try_into().unwrap(),
            cable_dynamics: t
                .get("cable_dynamics")
                .map(|v| v.clone().try_into().unwrap())
                .unwrap_or_default(),
            wind: section("wind").try_into().unwrap(),
            sensor: section("sensor").try_into().unwrap(),
            actuator: section("actuator").try_into().unwrap(),
            control: section("control").try_into().unwrap(),
            simulation: section("simulation").try_into().unwrap(),
            base_motion: t.get("base_motion").map(|v| v.clone().try_into().unwrap()),
            tracking: t.get("tracking").map(|v| v.clone().try_into().unwrap()),
        }
    }

    /// Every numeric value of a scenario with the entry that declares its range.
    fn values(s: &Scenario) -> Vec<(Param, f64)> {
        let e = &s.environment;
        let mut v = vec![
            (ENV_GRAVITY, e.gravity),
            (ENV_AIR_DENSITY, e.air_density),
            (ENV_CABLE_DAMPING_RATIO, e.cable_damping_ratio),
            (CAR_MASS, s.car.mass),
            (PLATFORM_MASS, s.platform.mass),
            (LEGS_CYLINDER_MASS, s.legs.cylinder_mass),
            (LEGS_ROD_MASS, s.legs.rod_mass),
            (LEGS_CYLINDER_COM, s.legs.cylinder_com),
            (LEGS_ROD_COM, s.legs.rod_com),
            (CABLE_DRAG_COEFFICIENT, s.cable_dynamics.drag_coefficient),
        ];
        let each = |v: &mut Vec<(Param, f64)>, p: Param, xs: &[f64]| {
            v.extend(xs.iter().map(|&x| (p, x)));
        };
        each(&mut v, CAR_INERTIA, &s.car.inertia);
        each(&mut v, CAR_POSITION, &s.car.position);
        each(&mut v, CAR_DRAG_AREA, &s.car.drag_area);
        each(&mut v, CAR_CENTER_OF_PRESSURE, &s.car.center_of_pressure);
        each(&mut v, PLATFORM_INERTIA, &s.platform.inertia);
        each(&mut v, PLATFORM_COM, &s.platform.com);
        each(&mut v, PLATFORM_DRAG_AREA, &s.platform.drag_area);
        let cop = &s.platform.center_of_pressure;
        each(&mut v, PLATFORM_CENTER_OF_PRESSURE, cop);
        each(&mut v, MOUNT_POSITION, &s.mount.position);
        each(&mut v, MOUNT_RPY_DEG, &s.mount.rpy_deg);
        each(&mut v, LEGS_CYLINDER_INERTIA, &s.legs.cylinder_inertia);
        each(&mut v, LEGS_ROD_INERTIA, &s.legs.rod_inertia);
        for c in &s.cables {
            each(&mut v, CABLE_ANCHOR, &c.anchor);
            each(&mut v, CABLE_ATTACHMENT, &c.attachment);
            v.extend([
                (CABLE_EA, c.ea),
                (CABLE_MASS_PER_LENGTH, c.mass_per_length),
                (CABLE_DIAMETER, c.diameter),
            ]);
            v.extend(c.pretension.map(|t| (CABLE_PRETENSION, t)));
        }
        sections(s, &mut v);
        v
    }

    /// As [`values`], for the wind, the sensors, the actuators and the run.
    fn sections(s: &Scenario, v: &mut Vec<(Param, f64)>) {
        let (w, n, a, c) = (&s.wind, &s.sensor, &s.actuator, &s.control);
        v.extend([
            (WIND_MEAN_SPEED, w.mean_speed),
            (WIND_DIRECTION_DEG, w.direction_deg),
            (WIND_TURBULENCE_INTENSITY, w.turbulence_intensity),
            (WIND_LENGTH_SCALE, w.length_scale),
            (WIND_LATERAL_RATIO, w.lateral_ratio),
            (WIND_VERTICAL_RATIO, w.vertical_ratio),
            (WIND_MAX_FREQUENCY_HZ, w.max_frequency_hz),
            (SENSOR_RATE_HZ, n.rate_hz),
            (SENSOR_LATENCY_S, n.latency_s),
            (SENSOR_POSITION_NOISE_M, n.position_noise_m),
            (SENSOR_ORIENTATION_NOISE_DEG, n.orientation_noise_deg),
            (SENSOR_ENCODER_RESOLUTION_M, n.encoder_resolution_m),
            (ACTUATOR_MAX_FORCE, a.max_force),
            (ACTUATOR_KP, a.kp),
            (ACTUATOR_KD, a.kd),
            (ACTUATOR_END_STOP_STIFFNESS, a.end_stop_stiffness),
            (ACTUATOR_COULOMB_FRICTION_N, a.coulomb_friction_n),
            (ACTUATOR_VISCOUS_FRICTION, a.viscous_friction),
            (CONTROL_RATE_HZ, c.rate_hz),
            (CONTROL_PREDICTION_LEAD_S, c.prediction_lead_s),
            (CONTROL_KALMAN_JERK_PSD, c.kalman_jerk_psd),
            (DURATION, s.simulation.duration_s),
            (SIMULATION_OUTPUT_RATE_HZ, s.simulation.output_rate_hz),
        ]);
        v.extend(a.max_speed.map(|x| (ACTUATOR_MAX_SPEED, x)));
        v.extend(a.bandwidth_hz.map(|x| (ACTUATOR_BANDWIDTH_HZ, x)));
        if let Some(i) = &n.imu {
            v.extend([
                (IMU_RATE_HZ, i.rate_hz),
                (IMU_LATENCY_S, i.latency_s),
                (IMU_GYRO_ARW, i.gyro_arw_deg_per_sqrt_h),
                (IMU_GYRO_BIAS, i.gyro_bias_deg_per_h),
                (IMU_ACCEL_VRW, i.accel_vrw_m_per_s_per_sqrt_h),
                (IMU_ACCEL_BIAS_MG, i.accel_bias_mg),
            ]);
        }
        if let Some(t) = &n.tracker {
            v.extend([
                (TRACKER_RATE_HZ, t.rate_hz),
                (TRACKER_LATENCY_S, t.latency_s),
                (TRACKER_POSITION_NOISE_M, t.position_noise_m),
                (TRACKER_ORIENTATION_NOISE_DEG, t.orientation_noise_deg),
            ]);
        }
        if let Some(t) = &s.tracking {
            v.extend(t.sphere_center.map(|x| (TRACKING_SPHERE_CENTER, x)));
            v.extend([
                (TRACKING_LATITUDE_DEG, t.latitude_deg),
                (TRACKING_RAMP_S, t.ramp_s),
                (TRACKING_WAYPOINT_S, t.waypoint_s),
            ]);
        }
    }

    #[test]
    fn the_builtin_scenarios_are_inside_every_range() {
        let mut seen = HashSet::new();
        for text in [
            include_str!("../../../scenarios/fast-feed.toml"),
            include_str!("../../../scenarios/fast-feed-chain.toml"),
            include_str!("../../../scenarios/fast-feed-tracking.toml"),
        ] {
            let s = parse(text);
            s.validate().unwrap();
            for (p, v) in values(&s) {
                assert!(
                    p.contains(v),
                    "{} = {v} outside {}",
                    p.field,
                    p.range_text()
                );
                seen.insert(p.field);
            }
        }
        // Every entry but the options and the optional sections no built-in scenario has.
        let absent = [
            BASE_MOTION_AMPLITUDE_M,
            BASE_MOTION_ROTATION_AMPLITUDE_DEG,
            BASE_MOTION_FREQUENCY_HZ,
            ENVELOPE_WIND,
            ENVELOPE_LATENCY,
        ];
        for p in ALL {
            let optional = absent.iter().any(|a| a.field == p.field);
            assert_eq!(seen.contains(p.field), !optional, "{}", p.field);
        }
    }

    #[test]
    fn ranges_bounded_by_a_relation_agree_with_it() {
        // At most control.rate_hz, at most the run's duration.
        for p in [SENSOR_RATE_HZ, TRACKER_RATE_HZ, SIMULATION_OUTPUT_RATE_HZ] {
            assert_eq!(p.max, CONTROL_RATE_HZ.max, "{}", p.field);
        }
        assert_eq!(SENSOR_LATENCY_S.max, DURATION.max);
        // The envelope sweeps values a scenario may hold.
        const {
            assert!(ENVELOPE_WIND.min >= WIND_MEAN_SPEED.min);
            assert!(ENVELOPE_WIND.max <= WIND_MEAN_SPEED.max);
            assert!(ENVELOPE_LATENCY.max <= SENSOR_LATENCY_S.max);
        }
    }
}
