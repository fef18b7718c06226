//! Scenario parameters, section by section, as a scenario file spells them (SI units,
//! angles in degrees where the name ends in `_deg`). Each section validates itself and
//! names the offending field (`wind.mean_speed = -3 must be a finite number >= 0`).

use crate::cable::CableKind;
use crate::error::{finite, finite3, invalid, non_negative, positive, SuspensionError};
use crate::wind::Spectrum;
use serde::{Deserialize, Serialize};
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
}

impl ControllerKind {
    /// All controllers, in the order of the comparison table.
    pub const ALL: [ControllerKind; 4] = [
        ControllerKind::None,
        ControllerKind::Pd,
        ControllerKind::PdPredict,
        ControllerKind::Kalman,
    ];

    /// The name used on the command line and in summaries.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerKind::None => "none",
            ControllerKind::Pd => "pd",
            ControllerKind::PdPredict => "pd-predict",
            ControllerKind::Kalman => "kalman",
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
}

fn positive3(field: &str, v: [f64; 3]) -> Result<(), SuspensionError> {
    for (k, x) in v.iter().enumerate() {
        positive(&format!("{field}[{k}]"), *x)?;
    }
    Ok(())
}

fn non_negative3(field: &str, v: [f64; 3]) -> Result<(), SuspensionError> {
    for (k, x) in v.iter().enumerate() {
        non_negative(&format!("{field}[{k}]"), *x)?;
    }
    Ok(())
}

impl Scenario {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), SuspensionError> {
        let e = &self.environment;
        positive("environment.gravity", e.gravity)?;
        non_negative("environment.air_density", e.air_density)?;
        non_negative("environment.cable_damping_ratio", e.cable_damping_ratio)?;
        if e.cable_damping_ratio >= 1.0 {
            return Err(invalid(
                "environment.cable_damping_ratio",
                e.cable_damping_ratio,
                "must be < 1",
            ));
        }
        positive("car.mass", self.car.mass)?;
        positive3("car.inertia", self.car.inertia)?;
        finite3("car.position", self.car.position)?;
        non_negative3("car.drag_area", self.car.drag_area)?;
        finite3("car.center_of_pressure", self.car.center_of_pressure)?;
        positive("platform.mass", self.platform.mass)?;
        positive3("platform.inertia", self.platform.inertia)?;
        finite3("platform.com", self.platform.com)?;
        non_negative3("platform.drag_area", self.platform.drag_area)?;
        finite3(
            "platform.center_of_pressure",
            self.platform.center_of_pressure,
        )?;
        finite3("mount.position", self.mount.position)?;
        finite3("mount.rpy_deg", self.mount.rpy_deg)?;
        let l = &self.legs;
        if !l.massless {
            positive("legs.cylinder_mass", l.cylinder_mass)?;
            positive("legs.rod_mass", l.rod_mass)?;
            for (k, x) in l.cylinder_inertia.iter().enumerate() {
                positive(&format!("legs.cylinder_inertia[{k}]"), *x)?;
            }
            for (k, x) in l.rod_inertia.iter().enumerate() {
                positive(&format!("legs.rod_inertia[{k}]"), *x)?;
            }
            non_negative("legs.cylinder_com", l.cylinder_com)?;
            non_negative("legs.rod_com", l.rod_com)?;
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
            let f = |n: &str| format!("cables[{i}].{n}");
            finite3(&f("anchor"), c.anchor)?;
            finite3(&f("attachment"), c.attachment)?;
            positive(&f("ea"), c.ea)?;
            non_negative(&f("mass_per_length"), c.mass_per_length)?;
            match (c.kind, c.pretension) {
                (CableKind::Stabilizing, Some(t)) => {
                    positive(&f("pretension"), t)?;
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
        }
        let w = &self.wind;
        non_negative("wind.mean_speed", w.mean_speed)?;
        finite("wind.direction_deg", w.direction_deg)?;
        non_negative("wind.turbulence_intensity", w.turbulence_intensity)?;
        positive("wind.length_scale", w.length_scale)?;
        non_negative("wind.lateral_ratio", w.lateral_ratio)?;
        non_negative("wind.vertical_ratio", w.vertical_ratio)?;
        if w.harmonics == 0 || w.harmonics > 100_000 {
            return Err(invalid(
                "wind.harmonics",
                w.harmonics as f64,
                "must be between 1 and 100000",
            ));
        }
        positive("wind.max_frequency_hz", w.max_frequency_hz)?;
        if w.turbulence_intensity > 0.0 && w.mean_speed <= 0.0 {
            return Err(invalid(
                "wind.mean_speed",
                w.mean_speed,
                "must be > 0 when turbulence_intensity > 0",
            ));
        }
        let s = &self.sensor;
        positive("sensor.rate_hz", s.rate_hz)?;
        non_negative("sensor.latency_s", s.latency_s)?;
        non_negative("sensor.position_noise_m", s.position_noise_m)?;
        non_negative("sensor.orientation_noise_deg", s.orientation_noise_deg)?;
        non_negative("sensor.encoder_resolution_m", s.encoder_resolution_m)?;
        let a = &self.actuator;
        positive("actuator.max_force", a.max_force)?;
        non_negative("actuator.kp", a.kp)?;
        non_negative("actuator.kd", a.kd)?;
        non_negative("actuator.end_stop_stiffness", a.end_stop_stiffness)?;
        let c = &self.control;
        positive("control.rate_hz", c.rate_hz)?;
        if c.rate_hz > 100_000.0 {
            return Err(invalid("control.rate_hz", c.rate_hz, "must be <= 100000"));
        }
        if s.rate_hz > c.rate_hz {
            return Err(invalid(
                "sensor.rate_hz",
                s.rate_hz,
                &format!("must not exceed control.rate_hz = {}", c.rate_hz),
            ));
        }
        if c.prediction_window < 2 || c.prediction_window > 64 {
            return Err(invalid(
                "control.prediction_window",
                c.prediction_window as f64,
                "must be between 2 and 64",
            ));
        }
        non_negative("control.prediction_lead_s", c.prediction_lead_s)?;
        positive("control.kalman_jerk_psd", c.kalman_jerk_psd)?;
        let m = &self.simulation;
        positive("simulation.duration_s", m.duration_s)?;
        if m.duration_s > 1e6 {
            return Err(invalid(
                "simulation.duration_s",
                m.duration_s,
                "must be <= 1e6",
            ));
        }
        positive("simulation.output_rate_hz", m.output_rate_hz)?;
        if m.energy_every == 0 {
            return Err(invalid("simulation.energy_every", 0.0, "must be >= 1"));
        }
        if let Some(b) = &self.base_motion {
            finite3("base_motion.amplitude_m", b.amplitude_m)?;
            finite3(
                "base_motion.rotation_amplitude_deg",
                b.rotation_amplitude_deg,
            )?;
            positive("base_motion.frequency_hz", b.frequency_hz)?;
        }
        Ok(())
    }
}
