//! Scenario parameters, section by section, as a scenario file spells them (SI units,
//! angles in degrees where the name ends in `_deg`). Each section validates itself through
//! the declared ranges of [`crate::params`] and names the offending field
//! (`wind.mean_speed = -3 must be a finite number in [0, 100] m/s`).

use crate::cable::CableKind;
use crate::error::{invalid, SuspensionError};
use crate::params as p;
use crate::wind::Spectrum;
use serde::{Deserialize, Serialize};
use stewart_kinematics::fmt::number;
use stewart_kinematics::param::{body, Param};
use stewart_kinematics::Geometry;

/// `[environment]`: gravity, air, structural damping.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// Gravitational acceleration (acts along −z), m/s².
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Air density, kg/m³.
    #[serde(default = "default_air_density")]
    pub air_density: f64,
    /// Damping ratio of the lowest suspension mode given by the cables' axial dampers
    /// (stiffness-proportional: `c_i = 2ζ k_i / ω₁`).
    pub cable_damping_ratio: f64,
}

fn default_gravity() -> f64 {
    9.81
}
fn default_air_density() -> f64 {
    1.2
}

/// `[car]`: the cable car (the Stewart platform's base).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CarSpec {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments of inertia about the centre of mass, kg·m².
    pub inertia: [f64; 3],
    /// Design position of the centre of mass (the cables are cut so that the car hangs
    /// here in still air), m.
    pub position: [f64; 3],
    /// Drag areas `C_d A` along the car's axes, m².
    pub drag_area: [f64; 3],
    /// Centre of pressure relative to the centre of mass, car axes, m.
    #[serde(default)]
    pub center_of_pressure: [f64; 3],
}

/// `[platform]`: the receiver platform (ring 2 with the receivers).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments about the centre of mass, ring-2 axes, kg·m².
    pub inertia: [f64; 3],
    /// Centre of mass in the ring-2 frame, m.
    #[serde(default)]
    pub com: [f64; 3],
    /// Drag areas `C_d A` along the ring-2 axes, m².
    pub drag_area: [f64; 3],
    /// Centre of pressure relative to the centre of mass, m.
    #[serde(default)]
    pub center_of_pressure: [f64; 3],
}

/// `[mount]`: where ring 1 sits on the car.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MountSpec {
    /// Ring-1 origin in the car frame, m.
    pub position: [f64; 3],
    /// Ring-1 orientation in the car frame, `[roll, pitch, yaw]` degrees,
    /// `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub rpy_deg: [f64; 3],
}

/// `[legs]`: the two bodies of each actuator.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LegsSpec {
    /// Ignore the leg bodies (actuators as massless force elements).
    #[serde(default)]
    pub massless: bool,
    /// Cylinder mass, kg.
    pub cylinder_mass: f64,
    /// Cylinder moments `[transverse, axial]` about its centre of mass, kg·m².
    pub cylinder_inertia: [f64; 2],
    /// Universal joint to cylinder centre of mass, m.
    pub cylinder_com: f64,
    /// Rod mass, kg.
    pub rod_mass: f64,
    /// Rod moments `[transverse, axial]`, kg·m².
    pub rod_inertia: [f64; 2],
    /// Spherical joint to rod centre of mass, m.
    pub rod_com: f64,
}

/// One `[[cables]]` entry.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CableSpec {
    /// `suspension` (tension found from the car's equilibrium) or `stabilizing`
    /// (tension given by `pretension`).
    pub kind: CableKind,
    /// Fixed anchor, global, m.
    pub anchor: [f64; 3],
    /// Attachment on the car, car frame, m.
    pub attachment: [f64; 3],
    /// Elastic axial stiffness `EA` of the rope, N.
    pub ea: f64,
    /// Mass per length, kg/m: the cable hangs as an elastic catenary under its weight
    /// (0: a weightless straight spring).
    #[serde(default)]
    pub mass_per_length: f64,
    /// Tension at the car at the design position (stabilizing cables only), N.
    pub pretension: Option<f64>,
    /// Diameter exposed to the wind, m (the drag on a moving cable,
    /// `[cable_dynamics] model = "chain"`; 0: no drag on this cable).
    #[serde(default)]
    pub diameter: f64,
}

/// How the cables move.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum CableModel {
    /// Quasi-static elastic catenaries: the cables' weight loads the car, their inertia
    /// is neglected (fast: one catenary solve per cable and evaluation).
    #[default]
    QuasiStatic,
    /// Lumped-mass chains ([`crate::cable_chain`]) with their own inertia, axial damping
    /// and wind drag, coupled to the car step by step.
    Chain,
}

impl CableModel {
    /// The name a scenario file spells.
    pub fn name(&self) -> &'static str {
        match self {
            CableModel::QuasiStatic => "quasi-static",
            CableModel::Chain => "chain",
        }
    }
}

/// `[cable_dynamics]`: the cable model (optional section; default quasi-static).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CableDynamicsSpec {
    /// `quasi-static` or `chain`.
    #[serde(default)]
    pub model: CableModel,
    /// Interior nodes per cable of the chain model.
    #[serde(default = "default_chain_nodes")]
    pub nodes: usize,
    /// Drag coefficient of the cross flow on a cable (a stranded rope: about 1.2).
    #[serde(default = "default_cable_cd")]
    pub drag_coefficient: f64,
}

fn default_chain_nodes() -> usize {
    20
}
fn default_cable_cd() -> f64 {
    1.2
}

impl Default for CableDynamicsSpec {
    fn default() -> Self {
        CableDynamicsSpec {
            model: CableModel::QuasiStatic,
            nodes: default_chain_nodes(),
            drag_coefficient: default_cable_cd(),
        }
    }
}

impl CableDynamicsSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        if self.nodes < 2 || self.nodes > CHAIN_NODES {
            return Err(invalid(
                "cable_dynamics.nodes",
                self.nodes as f64,
                &format!("must be a whole number from 2 to {CHAIN_NODES}"),
            ));
        }
        p::CABLE_DRAG_COEFFICIENT.check(self.drag_coefficient)?;
        Ok(())
    }
}

/// `[wind]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// Mean speed at the car, m/s.
    pub mean_speed: f64,
    /// Direction the wind blows towards, degrees from +x towards +y.
    #[serde(default)]
    pub direction_deg: f64,
    /// `kaimal` or `davenport`.
    pub spectrum: Spectrum,
    /// `σ_u / U`.
    pub turbulence_intensity: f64,
    /// Kaimal length scale, m.
    #[serde(default = "default_length_scale")]
    pub length_scale: f64,
    /// `σ_v / σ_u`.
    #[serde(default = "default_lateral")]
    pub lateral_ratio: f64,
    /// `σ_w / σ_u`.
    #[serde(default = "default_vertical")]
    pub vertical_ratio: f64,
    /// Harmonics per component.
    #[serde(default = "default_harmonics")]
    pub harmonics: usize,
    /// Highest frequency synthesized, Hz.
    #[serde(default = "default_max_frequency")]
    pub max_frequency_hz: f64,
}

fn default_length_scale() -> f64 {
    340.2
}
fn default_lateral() -> f64 {
    0.8
}
fn default_vertical() -> f64 {
    0.5
}
fn default_harmonics() -> usize {
    2048
}
fn default_max_frequency() -> f64 {
    2.0
}

/// `[sensor]`: base-pose measurement and encoders.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// Base-pose sample rate, Hz.
    pub rate_hz: f64,
    /// Time from sampling to availability, s.
    pub latency_s: f64,
    /// Position noise, standard deviation per axis, m.
    pub position_noise_m: f64,
    /// Orientation noise, standard deviation per axis, degrees.
    pub orientation_noise_deg: f64,
    /// Encoder resolution of the actuator lengths, m.
    pub encoder_resolution_m: f64,
    /// `[sensor.imu]`: an inertial unit at the car's centre of mass (optional).
    #[serde(default)]
    pub imu: Option<ImuSpec>,
    /// `[sensor.tracker]`: laser trackers measuring the receiver platform (optional).
    #[serde(default)]
    pub tracker: Option<TrackerSpec>,
}

/// `[sensor.imu]`: a strapdown inertial unit on the car, at its centre of mass, axes
/// along the car's. It delivers the delta-angle and delta-velocity increments of each
/// control period (the sum of its own samples), `latency_s` after the period ends.
/// The noise is given as a datasheet gives it: angular and velocity random walks
/// (noise densities) and bias instabilities (each axis gets a constant bias drawn with
/// that standard deviation).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ImuSpec {
    /// The unit's own output rate, Hz (at least `control.rate_hz`).
    pub rate_hz: f64,
    /// Time from the end of an increment to its availability, s.
    pub latency_s: f64,
    /// Gyro angular random walk, °/√h.
    pub gyro_arw_deg_per_sqrt_h: f64,
    /// Gyro bias instability (1σ of the constant bias), °/h.
    pub gyro_bias_deg_per_h: f64,
    /// Accelerometer velocity random walk, m/s/√h.
    pub accel_vrw_m_per_s_per_sqrt_h: f64,
    /// Accelerometer bias instability (1σ of the constant bias), mg (1 mg = 9.80665e-3 m/s²).
    pub accel_bias_mg: f64,
}

/// `[sensor.tracker]`: laser trackers measuring the receiver platform's (ring 2's)
/// pose in the world frame (several reflectors on the platform give its orientation).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackerSpec {
    /// Sample rate, Hz (at most `control.rate_hz`).
    pub rate_hz: f64,
    /// Time from sampling to availability, s.
    pub latency_s: f64,
    /// Position noise of ring 2, standard deviation per axis, m.
    pub position_noise_m: f64,
    /// Orientation noise of ring 2, standard deviation per axis, degrees.
    pub orientation_noise_deg: f64,
}

/// `[actuator]`: the leg servos.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Largest axial force magnitude, N.
    pub max_force: f64,
    /// Proportional gain, N/m.
    pub kp: f64,
    /// Derivative gain, N·s/m.
    pub kd: f64,
    /// Spring rate of the end stops beyond the stroke, N/m.
    #[serde(default = "default_end_stop")]
    pub end_stop_stiffness: f64,
    /// No-load speed of the leg, m/s: the force the motor can push along the motion
    /// falls linearly from `max_force` at rest to zero at this speed (a DC motor's
    /// torque–speed line through the screw); braking forces keep `max_force`. `None`: no
    /// speed limit.
    #[serde(default)]
    pub max_speed: Option<f64>,
    /// Bandwidth of the force loop, Hz: the applied force follows the commanded one
    /// through a first-order lag. `None`: ideal force source.
    #[serde(default)]
    pub bandwidth_hz: Option<f64>,
    /// Coulomb friction of the screw and bearings, N (smoothed as
    /// `F_c tanh(v / v_s)` with `v_s` = [`crate::model::FRICTION_SMOOTHING`]).
    #[serde(default)]
    pub coulomb_friction_n: f64,
    /// Viscous friction, N·s/m.
    #[serde(default)]
    pub viscous_friction: f64,
}

fn default_end_stop() -> f64 {
    2e7
}

/// The controllers.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Legs locked at their nominal lengths.
    None,
    /// PD on each leg towards the inverse kinematics of the last measured base pose.
    Pd,
    /// The same PD with the base pose predicted across the latency.
    PdPredict,
    /// Kalman-filtered base pose (constant-acceleration model) predicted across the
    /// latency, with the filter's velocity as the rate reference.
    Kalman,
    /// The base pose from the delayed-measurement fusion of the inertial unit, the
    /// total stations and the laser trackers ([`crate::fusion`]), propagated to the
    /// present by the inertial unit.
    Fused,
}

impl ControllerKind {
    /// All controllers, in the order of the comparison table.
    pub const ALL: [ControllerKind; 5] = [
        ControllerKind::None,
        ControllerKind::Pd,
        ControllerKind::PdPredict,
        ControllerKind::Kalman,
        ControllerKind::Fused,
    ];

    /// The name used on the command line and in summaries.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerKind::None => "none",
            ControllerKind::Pd => "pd",
            ControllerKind::PdPredict => "pd-predict",
            ControllerKind::Kalman => "kalman",
            ControllerKind::Fused => "fused",
        }
    }

    /// Parses a command-line name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// `[control]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Controller used when none is asked for.
    pub controller: ControllerKind,
    /// Servo rate (one integration step per control period), Hz.
    pub rate_hz: f64,
    /// Measurements in the least-squares line of `pd-predict`.
    #[serde(default = "default_window")]
    pub prediction_window: usize,
    /// Extra prediction horizon beyond the measurement age, s.
    #[serde(default)]
    pub prediction_lead_s: f64,
    /// Kalman filter: spectral density of the jerk per axis, (m/s³)²/Hz, position axes.
    #[serde(default = "default_jerk")]
    pub kalman_jerk_psd: f64,
}

fn default_window() -> usize {
    2
}
fn default_jerk() -> f64 {
    1e-3
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Seed of the wind and sensor noise.
    #[serde(default)]
    pub seed: u64,
    /// Rate of the recorded time series, Hz.
    #[serde(default = "default_output_rate")]
    pub output_rate_hz: f64,
    /// Energy balance checked every this many steps.
    #[serde(default = "default_energy_every")]
    pub energy_every: usize,
}

fn default_output_rate() -> f64 {
    20.0
}
fn default_energy_every() -> usize {
    10
}

/// `[base_motion]` (optional): drive the car along a sinusoid instead of hanging it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BaseMotionSpec {
    /// Translation amplitude, global axes, m.
    pub amplitude_m: [f64; 3],
    /// Rotation amplitude about the car's axes, degrees.
    #[serde(default)]
    pub rotation_amplitude_deg: [f64; 3],
    /// Frequency, Hz.
    pub frequency_hz: f64,
}

/// A whole scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// The Stewart platform's joints and actuator limits (ring-1 and ring-2 frames).
    pub geometry: Geometry,
    /// Gravity, air, damping.
    pub environment: EnvironmentSpec,
    /// Cable car.
    pub car: CarSpec,
    /// Receiver platform.
    pub platform: PlatformSpec,
    /// Ring 1 on the car.
    pub mount: MountSpec,
    /// Leg bodies.
    pub legs: LegsSpec,
    /// Cables.
    pub cables: Vec<CableSpec>,
    /// How the cables move (quasi-static catenaries or lumped-mass chains).
    pub cable_dynamics: CableDynamicsSpec,
    /// Wind.
    pub wind: WindSpec,
    /// Sensing.
    pub sensor: SensorSpec,
    /// Actuators.
    pub actuator: ActuatorSpec,
    /// Control.
    pub control: ControlSpec,
    /// Run length and outputs.
    pub simulation: SimulationSpec,
    /// Optional prescribed car motion.
    pub base_motion: Option<BaseMotionSpec>,
    /// Optional tracking of a source ([`crate::tracking`]).
    pub tracking: Option<TrackingSpec>,
}

/// Three principal moments that a body can have (`A + B ≥ C`).
fn body_moments(field: &str, m: [f64; 3]) -> Result<(), SuspensionError> {
    match body::moment_over_triangle(m) {
        Some(k) => Err(invalid(
            &format!("{field}[{k}]"),
            m[k],
            "must not exceed the sum of the other two principal moments (no rigid body has such moments)",
        )),
        None => Ok(()),
    }
}

/// Every entry of `v` within `param`, the entry `k` named `{field}[k]` (`car.inertia[1]`,
/// `cables[3].anchor[2]`).
fn each(param: &Param, field: &str, v: &[f64]) -> Result<(), SuspensionError> {
    for (k, x) in v.iter().enumerate() {
        param.check_as(&format!("{field}[{k}]"), *x)?;
    }
    Ok(())
}

/// Every entry of `v` within `param`, named as the param (`car.inertia[1]`).
fn each_of(param: &Param, v: &[f64]) -> Result<(), SuspensionError> {
    each(param, param.field, v)
}

/// The limits of the scenario's counts and of a run's size (the ranges of its values are
/// declared in [`crate::params`]): wide enough for any real installation, narrow enough
/// that a run stays within what it may allocate and compute.
pub mod limits {
    /// Largest number of cables.
    pub const CABLES: usize = 64;
    /// Most interior nodes per cable of the chain model.
    pub const CHAIN_NODES: usize = 1000;
    /// Largest `simulation.energy_every`.
    pub const ENERGY_EVERY: usize = 1_000_000_000;
    /// Most integration steps of a run (`duration · control.rate_hz`).
    pub const STEPS: f64 = 1e9;
    /// Most measurements in flight across the latency (`latency_s · sensor.rate_hz`).
    pub const IN_FLIGHT: f64 = 1e6;
    /// Most control periods the fusion's buffer spans (the longest latency times
    /// `control.rate_hz`).
    pub const FUSION_SLOTS: f64 = 1e5;
    /// Most wind harmonics times wind samples (the cost of synthesizing the wind).
    pub const WIND_WORK: f64 = 1e11;
}

use limits::*;

impl EnvironmentSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::ENV_GRAVITY.check(self.gravity)?;
        p::ENV_AIR_DENSITY.check(self.air_density)?;
        p::ENV_CABLE_DAMPING_RATIO.check(self.cable_damping_ratio)?;
        Ok(())
    }
}

impl CarSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::CAR_MASS.check(self.mass)?;
        each_of(&p::CAR_INERTIA, &self.inertia)?;
        body_moments("car.inertia", self.inertia)?;
        each_of(&p::CAR_POSITION, &self.position)?;
        each_of(&p::CAR_DRAG_AREA, &self.drag_area)?;
        each_of(&p::CAR_CENTER_OF_PRESSURE, &self.center_of_pressure)?;
        Ok(())
    }
}

impl PlatformSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::PLATFORM_MASS.check(self.mass)?;
        each_of(&p::PLATFORM_INERTIA, &self.inertia)?;
        body_moments("platform.inertia", self.inertia)?;
        each_of(&p::PLATFORM_COM, &self.com)?;
        each_of(&p::PLATFORM_DRAG_AREA, &self.drag_area)?;
        each_of(&p::PLATFORM_CENTER_OF_PRESSURE, &self.center_of_pressure)?;
        Ok(())
    }
}

impl MountSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        each_of(&p::MOUNT_POSITION, &self.position)?;
        each_of(&p::MOUNT_RPY_DEG, &self.rpy_deg)?;
        Ok(())
    }
}

impl LegsSpec {
    /// Checks the section (nothing to check for massless legs).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        if self.massless {
            return Ok(());
        }
        p::LEGS_CYLINDER_MASS.check(self.cylinder_mass)?;
        p::LEGS_ROD_MASS.check(self.rod_mass)?;
        each_of(&p::LEGS_CYLINDER_INERTIA, &self.cylinder_inertia)?;
        each_of(&p::LEGS_ROD_INERTIA, &self.rod_inertia)?;
        for (name, [t, a]) in [
            ("legs.cylinder_inertia", self.cylinder_inertia),
            ("legs.rod_inertia", self.rod_inertia),
        ] {
            if body::axial_over_transverse(t, a) {
                return Err(invalid(
                    &format!("{name}[1]"),
                    a,
                    &format!(
                        "must be at most twice the transverse moment {name}[0] = {} (an axially symmetric body's axial moment is)",
                        number(t)
                    ),
                ));
            }
        }
        p::LEGS_CYLINDER_COM.check(self.cylinder_com)?;
        p::LEGS_ROD_COM.check(self.rod_com)?;
        Ok(())
    }
}

impl CableSpec {
    /// Checks cable `i` of the list.
    pub fn validate(&self, i: usize) -> Result<(), SuspensionError> {
        let f = |n: &str| format!("cables[{i}].{n}");
        each(&p::CABLE_ANCHOR, &f("anchor"), &self.anchor)?;
        each(&p::CABLE_ATTACHMENT, &f("attachment"), &self.attachment)?;
        p::CABLE_EA.check_as(&f("ea"), self.ea)?;
        p::CABLE_MASS_PER_LENGTH.check_as(&f("mass_per_length"), self.mass_per_length)?;
        p::CABLE_DIAMETER.check_as(&f("diameter"), self.diameter)?;
        match (self.kind, self.pretension) {
            (CableKind::Stabilizing, Some(t)) => {
                p::CABLE_PRETENSION.check_as(&f("pretension"), t)?;
            }
            (CableKind::Stabilizing, None) => {
                return Err(SuspensionError::Layout {
                    field: f("pretension"),
                    why: "a stabilizing cable needs its pretension".into(),
                })
            }
            (CableKind::Suspension, Some(t)) => {
                return Err(invalid(&f("pretension"), t, "must be left out for a suspension cable (its tension follows from the equilibrium)"))
            }
            (CableKind::Suspension, None) => {}
        }
        Ok(())
    }
}

impl WindSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::WIND_MEAN_SPEED.check(self.mean_speed)?;
        p::WIND_DIRECTION_DEG.check(self.direction_deg)?;
        p::WIND_TURBULENCE_INTENSITY.check(self.turbulence_intensity)?;
        p::WIND_LENGTH_SCALE.check(self.length_scale)?;
        p::WIND_LATERAL_RATIO.check(self.lateral_ratio)?;
        p::WIND_VERTICAL_RATIO.check(self.vertical_ratio)?;
        if self.harmonics == 0 || self.harmonics > 100_000 {
            return Err(invalid(
                "wind.harmonics",
                self.harmonics as f64,
                "must be between 1 and 100000",
            ));
        }
        p::WIND_MAX_FREQUENCY_HZ.check(self.max_frequency_hz)?;
        if self.turbulence_intensity > 0.0 && self.mean_speed <= 0.0 {
            return Err(invalid(
                "wind.mean_speed",
                self.mean_speed,
                "must be > 0 when turbulence_intensity > 0",
            ));
        }
        Ok(())
    }
}

impl SensorSpec {
    /// Checks the section (its rate against the servo's in [`Scenario::validate`]).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::SENSOR_RATE_HZ.check(self.rate_hz)?;
        p::SENSOR_LATENCY_S.check(self.latency_s)?;
        p::SENSOR_POSITION_NOISE_M.check(self.position_noise_m)?;
        p::SENSOR_ORIENTATION_NOISE_DEG.check(self.orientation_noise_deg)?;
        p::SENSOR_ENCODER_RESOLUTION_M.check(self.encoder_resolution_m)?;
        if let Some(i) = &self.imu {
            i.validate()?;
        }
        if let Some(t) = &self.tracker {
            t.validate()?;
        }
        Ok(())
    }
}

impl ImuSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::IMU_RATE_HZ.check(self.rate_hz)?;
        p::IMU_LATENCY_S.check(self.latency_s)?;
        p::IMU_GYRO_ARW.check(self.gyro_arw_deg_per_sqrt_h)?;
        p::IMU_GYRO_BIAS.check(self.gyro_bias_deg_per_h)?;
        p::IMU_ACCEL_VRW.check(self.accel_vrw_m_per_s_per_sqrt_h)?;
        p::IMU_ACCEL_BIAS_MG.check(self.accel_bias_mg)?;
        Ok(())
    }
}

impl TrackerSpec {
    /// Checks the section (its rate against the servo's in [`Scenario::validate`]).
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::TRACKER_RATE_HZ.check(self.rate_hz)?;
        p::TRACKER_LATENCY_S.check(self.latency_s)?;
        p::TRACKER_POSITION_NOISE_M.check(self.position_noise_m)?;
        p::TRACKER_ORIENTATION_NOISE_DEG.check(self.orientation_noise_deg)?;
        Ok(())
    }
}

impl ActuatorSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::ACTUATOR_MAX_FORCE.check(self.max_force)?;
        p::ACTUATOR_KP.check(self.kp)?;
        p::ACTUATOR_KD.check(self.kd)?;
        p::ACTUATOR_END_STOP_STIFFNESS.check(self.end_stop_stiffness)?;
        if let Some(v) = self.max_speed {
            p::ACTUATOR_MAX_SPEED.check(v)?;
        }
        if let Some(b) = self.bandwidth_hz {
            p::ACTUATOR_BANDWIDTH_HZ.check(b)?;
        }
        p::ACTUATOR_COULOMB_FRICTION_N.check(self.coulomb_friction_n)?;
        p::ACTUATOR_VISCOUS_FRICTION.check(self.viscous_friction)?;
        Ok(())
    }
}

impl ControlSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::CONTROL_RATE_HZ.check(self.rate_hz)?;
        if self.prediction_window < 2 || self.prediction_window > 64 {
            return Err(invalid(
                "control.prediction_window",
                self.prediction_window as f64,
                "must be between 2 and 64",
            ));
        }
        p::CONTROL_PREDICTION_LEAD_S.check(self.prediction_lead_s)?;
        p::CONTROL_KALMAN_JERK_PSD.check(self.kalman_jerk_psd)?;
        Ok(())
    }
}

impl SimulationSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        p::DURATION.check(self.duration_s)?;
        p::SIMULATION_OUTPUT_RATE_HZ.check(self.output_rate_hz)?;
        if self.energy_every == 0 || self.energy_every > ENERGY_EVERY {
            return Err(invalid(
                "simulation.energy_every",
                self.energy_every as f64,
                &format!("must be in 1..={ENERGY_EVERY}"),
            ));
        }
        Ok(())
    }
}

impl BaseMotionSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        each_of(&p::BASE_MOTION_AMPLITUDE_M, &self.amplitude_m)?;
        each_of(
            &p::BASE_MOTION_ROTATION_AMPLITUDE_DEG,
            &self.rotation_amplitude_deg,
        )?;
        p::BASE_MOTION_FREQUENCY_HZ.check(self.frequency_hz)?;
        Ok(())
    }
}

/// `[tracking]` (optional): the receivers track a source at the sidereal rate.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackingSpec {
    /// The centre of the reflector's sphere (world), m. The focal surface is the sphere
    /// about it through the design target.
    pub sphere_center: [f64; 3],
    /// The site's latitude, degrees (north positive).
    pub latitude_deg: f64,
    /// The time over which the track's rate ramps up from rest, s.
    #[serde(default = "default_ramp")]
    pub ramp_s: f64,
    /// The interval of the winch waypoints (cables cut at the planned pose), s.
    #[serde(default = "default_waypoint")]
    pub waypoint_s: f64,
}

fn default_ramp() -> f64 {
    30.0
}
fn default_waypoint() -> f64 {
    5.0
}

impl TrackingSpec {
    /// Checks the section.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        each_of(&p::TRACKING_SPHERE_CENTER, &self.sphere_center)?;
        p::TRACKING_LATITUDE_DEG.check(self.latitude_deg)?;
        p::TRACKING_RAMP_S.check(self.ramp_s)?;
        // Below 0.1 s the waypoints would outnumber the control periods of a long track.
        p::TRACKING_WAYPOINT_S.check(self.waypoint_s)?;
        Ok(())
    }
}

impl Scenario {
    /// Checks every value against its declared range ([`crate::params`]) and the sections
    /// against each other; the error names the field as the scenario file spells it.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        self.environment.validate()?;
        self.car.validate()?;
        self.platform.validate()?;
        self.mount.validate()?;
        self.legs.validate()?;
        self.check_leg_bodies_fit()?;
        if self.cables.len() > CABLES {
            return Err(SuspensionError::Layout {
                field: "cables".into(),
                why: format!("has {} cables, at most {CABLES}", self.cables.len()),
            });
        }
        let suspension = self
            .cables
            .iter()
            .filter(|c| c.kind == CableKind::Suspension)
            .count();
        if suspension < 6 {
            return Err(SuspensionError::Layout {
                field: "cables".into(),
                why: format!("needs at least 6 suspension cables to hold the car in 6 DOF, found {suspension}"),
            });
        }
        for (i, c) in self.cables.iter().enumerate() {
            c.validate(i)?;
        }
        self.cable_dynamics.validate()?;
        if self.cable_dynamics.model == CableModel::Chain {
            if let Some(i) = self.cables.iter().position(|c| c.mass_per_length <= 0.0) {
                return Err(invalid(
                    &format!("cables[{i}].mass_per_length"),
                    self.cables[i].mass_per_length,
                    "must be > 0 with cable_dynamics.model = \"chain\" (a chain's nodes carry the cable's mass)",
                ));
            }
        }
        self.wind.validate()?;
        self.sensor.validate()?;
        self.actuator.validate()?;
        self.control.validate()?;
        let (s, c) = (&self.sensor, &self.control);
        if s.rate_hz > c.rate_hz {
            return Err(invalid(
                "sensor.rate_hz",
                s.rate_hz,
                &format!("must not exceed control.rate_hz = {}", number(c.rate_hz)),
            ));
        }
        if let Some(t) = &s.tracker {
            if t.rate_hz > c.rate_hz {
                return Err(invalid(
                    "sensor.tracker.rate_hz",
                    t.rate_hz,
                    &format!("must not exceed control.rate_hz = {}", number(c.rate_hz)),
                ));
            }
        }
        if let Some(i) = &s.imu {
            if i.rate_hz < c.rate_hz {
                return Err(invalid(
                    "sensor.imu.rate_hz",
                    i.rate_hz,
                    &format!(
                        "must be at least control.rate_hz = {} (one increment per control period)",
                        number(c.rate_hz)
                    ),
                ));
            }
        }
        if c.controller == ControllerKind::Fused && s.imu.is_none() {
            return Err(SuspensionError::Layout {
                field: "control.controller".into(),
                why: "`fused` needs an inertial unit ([sensor.imu])".into(),
            });
        }
        self.simulation.validate()?;
        if let Some(b) = &self.base_motion {
            b.validate()?;
        }
        if let Some(t) = &self.tracking {
            t.validate()?;
            if self.base_motion.is_some() {
                return Err(SuspensionError::Layout {
                    field: "tracking".into(),
                    why: "a tracked run hangs the car from its winched cables; it cannot also prescribe the car's motion ([base_motion])".into(),
                });
            }
            if self.cable_dynamics.model == CableModel::Chain {
                return Err(SuspensionError::Layout {
                    field: "tracking".into(),
                    why: "the winches drive the quasi-static cables; with cable_dynamics.model = \"chain\" a chain cannot yet be paid out".into(),
                });
            }
        }
        Ok(())
    }

    /// Each leg body's centre of mass lies on the leg: from its joint, not beyond the
    /// shortest the leg can be (the actuators' `min_length`, else the home lengths).
    fn check_leg_bodies_fit(&self) -> Result<(), SuspensionError> {
        if self.legs.massless {
            return Ok(());
        }
        let shortest = match self.geometry.limits() {
            Some(l) => l.min,
            None => {
                let home =
                    stewart_kinematics::leg_lengths(&self.geometry, &self.geometry.home_pose());
                home.iter().copied().fold(f64::INFINITY, f64::min)
            }
        };
        for (name, d) in [
            ("legs.cylinder_com", self.legs.cylinder_com),
            ("legs.rod_com", self.legs.rod_com),
        ] {
            if d > shortest {
                return Err(invalid(
                    name,
                    d,
                    &format!(
                        "must be at most the shortest leg length, {} m (the body's centre of mass lies on its leg)",
                        number(shortest)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks that a run of `duration` seconds stays within what it may allocate and
    /// compute: the recorded rows, the integration steps, the measurements in flight
    /// across the latency, the wind samples and the work of synthesizing them. The error
    /// names the field that makes it too large.
    pub fn check_run_size(&self, duration: f64) -> Result<(), SuspensionError> {
        use crate::sim::{MAX_RECORDS, MAX_WIND_SAMPLES};
        p::DURATION.check_as("duration", duration)?;
        let dur = number(duration);
        let out_every = (self.control.rate_hz / self.simulation.output_rate_hz)
            .round()
            .max(1.0);
        let steps = (duration * self.control.rate_hz).round();
        let rows = steps / out_every;
        if rows > MAX_RECORDS {
            return Err(invalid(
                "simulation.output_rate_hz",
                self.simulation.output_rate_hz,
                &format!("would record {rows:.3e} rows over {dur} s; at most {MAX_RECORDS:.0e}"),
            ));
        }
        if steps > STEPS {
            return Err(invalid(
                "control.rate_hz",
                self.control.rate_hz,
                &format!("would take {steps:.3e} steps over {dur} s; at most {STEPS:.0e}"),
            ));
        }
        if self.sensor.latency_s > duration {
            return Err(invalid(
                "sensor.latency_s",
                self.sensor.latency_s,
                &format!("must not exceed the run's duration ({dur} s)"),
            ));
        }
        if self.sensor.imu.is_some() {
            let lat = [
                ("sensor.latency_s", self.sensor.latency_s),
                (
                    "sensor.tracker.latency_s",
                    self.sensor.tracker.as_ref().map_or(0.0, |t| t.latency_s),
                ),
                (
                    "sensor.imu.latency_s",
                    self.sensor.imu.as_ref().map_or(0.0, |i| i.latency_s),
                ),
            ];
            for (field, l) in lat {
                let slots = l * self.control.rate_hz;
                if slots > FUSION_SLOTS {
                    return Err(invalid(
                        field,
                        l,
                        &format!("at control.rate_hz = {} keeps {slots:.3e} control periods in the fusion's buffer; at most {FUSION_SLOTS:.0e}", number(self.control.rate_hz)),
                    ));
                }
            }
        }
        let in_flight = self.sensor.latency_s * self.sensor.rate_hz;
        if in_flight > IN_FLIGHT {
            return Err(invalid(
                "sensor.latency_s",
                self.sensor.latency_s,
                &format!("at sensor.rate_hz = {} keeps {in_flight:.3e} measurements in flight; at most {IN_FLIGHT:.0e}", number(self.sensor.rate_hz)),
            ));
        }
        let w = &self.wind;
        let samples = (duration + 1.0) * 4.0 * w.max_frequency_hz;
        if w.mean_speed > 0.0 && samples > MAX_WIND_SAMPLES {
            return Err(invalid(
                "wind.max_frequency_hz",
                w.max_frequency_hz,
                &format!(
                    "would need {samples:.3e} wind samples over {dur} s; at most {MAX_WIND_SAMPLES:.0e} (4 per period of the highest frequency)"
                ),
            ));
        }
        if w.mean_speed > 0.0 && samples * w.harmonics as f64 > WIND_WORK {
            return Err(invalid(
                "wind.harmonics",
                w.harmonics as f64,
                &format!(
                    "times {samples:.3e} wind samples over {dur} s is {:.3e} terms to sum; at most {WIND_WORK:.0e}",
                    samples * w.harmonics as f64
                ),
            ));
        }
        Ok(())
    }
}
