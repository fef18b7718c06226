//! Suspension scenarios: the geometry under `[robot]` and the sections of
//! `stewart_suspension::config` (`[environment]`, `[car]`, `[platform]`, `[mount]`,
//! `[legs]`, `[[cables]]`, `[wind]`, `[sensor]`, `[actuator]`, `[control]`,
//! `[simulation]`, optional `[base_motion]`).
//!
//! The same reader serves `stewart suspension` (every section required) and
//! `stewart export mjcf --scenario` (the sections it uses may be left out): each section
//! present is read and validated alike, so a file means the same thing to both.
//!
//! ```
//! use stewart_formats::{builtin, suspension};
//! let s = suspension::parse(builtin::SUSPENSION[0].text, "built-in scenario fast-feed").unwrap();
//! assert_eq!(s.scenario.car.mass, 26180.0);
//! let typo = builtin::SUSPENSION[0].text.replace("[platform]", "[platfrom]");
//! let e = suspension::parse(&typo, "f.toml").unwrap_err().to_string();
//! assert!(e.starts_with("f.toml: line 55: unknown table [platfrom]"), "{e}");
//! ```

use crate::error::Result;
use crate::reader::{range_message, Doc, Lines, Section};
use crate::text::read_text_capped;
use crate::FormatError;
use std::path::Path;
use stewart_kinematics::Geometry;
use stewart_suspension::cable::CableKind;
use stewart_suspension::config::{
    limits, ActuatorSpec, BaseMotionSpec, CableDynamicsSpec, CableModel, CableSpec, CarSpec,
    ControlSpec, ControllerKind, EnvironmentSpec, ImuSpec, LegsSpec, MountSpec, PlatformSpec,
    Scenario, SensorSpec, SimulationSpec, TrackerSpec, WindSpec,
};
use stewart_suspension::tracking::TrackingSpec;
use stewart_suspension::wind::Spectrum;
use stewart_suspension::SuspensionError;

/// Largest scenario file read, bytes (1 MiB; the built-in one is 9 kB).
pub const MAX_BYTES: u64 = 1 << 20;

/// A suspension scenario, validated.
#[derive(Debug, Clone)]
pub struct SuspensionScenario {
    /// Its `name` (`unnamed` when it has none).
    pub name: String,
    /// The scenario.
    pub scenario: Scenario,
    /// Where each field was, for errors found later.
    pub lines: Lines,
}

/// Parses a suspension scenario; `origin` names it in messages.
pub fn parse(text: &str, origin: &str) -> Result<SuspensionScenario> {
    let doc = Doc::parse(text, origin)?;
    let s = read_sections(&doc)?;
    let name = s.name.clone().unwrap_or_else(|| "unnamed".into());
    let scenario = s.complete(&doc)?;
    scenario.validate().map_err(|e| located(&doc, e))?;
    scenario
        .check_run_size(scenario.simulation.duration_s)
        .map_err(|e| located(&doc, e))?;
    Ok(SuspensionScenario {
        name,
        scenario,
        lines: doc.into_lines(),
    })
}

/// Reads and parses the scenario file at `path` (at most [`MAX_BYTES`]).
pub fn load(path: &Path) -> Result<SuspensionScenario> {
    let text = read_text_capped(path, MAX_BYTES, "a scenario file")?;
    parse(&text, &path.display().to_string())
}

impl SuspensionScenario {
    /// Runs the scenario for `duration` seconds instead of its `simulation.duration_s`
    /// (`--duration`): refused unless in (0, 1e6] s and within the run-size limits
    /// ([`Scenario::check_run_size`]), naming the scenario's field that makes it too large.
    pub fn set_duration(&mut self, duration: f64, option: &str) -> Result<()> {
        if !(duration.is_finite() && duration > 0.0 && duration <= 1e6) {
            return Err(FormatError::at(
                option,
                None,
                format!(
                    "{} must be a number of seconds in (0, 1e6]",
                    stewart_kinematics::fmt::number(duration)
                ),
            ));
        }
        self.scenario
            .check_run_size(duration)
            .map_err(|e| self.error(e))?;
        self.scenario.simulation.duration_s = duration;
        Ok(())
    }

    /// A library error about this scenario's values, at the line of its field.
    pub fn error(&self, e: SuspensionError) -> FormatError {
        let (field, message) = parts(&e);
        FormatError::at(self.lines.origin(), self.lines.line_of(&field), message)
    }
}

fn parts(e: &SuspensionError) -> (String, String) {
    match e {
        SuspensionError::Invalid { field, value, why } => {
            (field.clone(), range_message(field, *value, why))
        }
        SuspensionError::Layout { field, why } => (field.clone(), format!("{field}: {why}")),
        other => (String::new(), other.to_string()),
    }
}

pub(crate) fn located(doc: &Doc, e: SuspensionError) -> FormatError {
    let (field, message) = parts(&e);
    doc.error(doc.line_of_field(&field), message)
}

/// The sections of a scenario file as read, each present one validated.
#[derive(Clone)]
pub(crate) struct Sections {
    pub(crate) name: Option<String>,
    pub(crate) geometry: Geometry,
    pub(crate) environment: Option<EnvironmentSpec>,
    pub(crate) car: Option<CarSpec>,
    pub(crate) platform: Option<PlatformSpec>,
    pub(crate) mount: Option<MountSpec>,
    pub(crate) legs: Option<LegsSpec>,
    pub(crate) cables: Option<Vec<CableSpec>>,
    pub(crate) wind: Option<WindSpec>,
    pub(crate) sensor: Option<SensorSpec>,
    pub(crate) actuator: Option<ActuatorSpec>,
    pub(crate) control: Option<ControlSpec>,
    pub(crate) simulation: Option<SimulationSpec>,
    pub(crate) base_motion: Option<BaseMotionSpec>,
    pub(crate) tracking: Option<TrackingSpec>,
    /// `[cable_dynamics]`, or its defaults.
    pub(crate) cable_dynamics: CableDynamicsSpec,
    /// Line of `legs.massless` (or of `[legs]`).
    pub(crate) legs_massless_line: Option<usize>,
}

impl Sections {
    /// Every section of a full scenario, or an error naming the first missing one.
    pub(crate) fn complete(self, doc: &Doc) -> Result<Scenario> {
        fn need<T>(v: Option<T>, doc: &Doc, name: &str) -> Result<T> {
            v.ok_or_else(|| doc.error(None, format!("missing table [{name}]")))
        }
        Ok(Scenario {
            geometry: self.geometry,
            environment: need(self.environment, doc, "environment")?,
            car: need(self.car, doc, "car")?,
            platform: need(self.platform, doc, "platform")?,
            mount: need(self.mount, doc, "mount")?,
            legs: need(self.legs, doc, "legs")?,
            cables: need(self.cables, doc, "[cables]")?,
            cable_dynamics: self.cable_dynamics,
            wind: need(self.wind, doc, "wind")?,
            sensor: need(self.sensor, doc, "sensor")?,
            actuator: need(self.actuator, doc, "actuator")?,
            control: need(self.control, doc, "control")?,
            simulation: need(self.simulation, doc, "simulation")?,
            base_motion: self.base_motion,
            tracking: self.tracking,
        })
    }

    /// Whether every required section is there.
    pub(crate) fn is_complete(&self) -> bool {
        self.environment.is_some()
            && self.car.is_some()
            && self.platform.is_some()
            && self.mount.is_some()
            && self.legs.is_some()
            && self.cables.is_some()
            && self.wind.is_some()
            && self.sensor.is_some()
            && self.actuator.is_some()
            && self.control.is_some()
            && self.simulation.is_some()
    }
}

/// Reads one optional section with `f`, finishes it and validates it with `check`.
fn section<'d, T>(
    root: &mut Section<'d>,
    key: &'static str,
    doc: &Doc,
    f: impl FnOnce(&mut Section<'d>) -> Result<T>,
    check: impl FnOnce(&T) -> Result<(), SuspensionError>,
) -> Result<Option<T>> {
    let Some(mut t) = root.opt_table(key)? else {
        return Ok(None);
    };
    let v = f(&mut t)?;
    t.finish()?;
    check(&v).map_err(|e| located(doc, e))?;
    Ok(Some(v))
}

pub(crate) fn read_sections(doc: &Doc) -> Result<Sections> {
    let mut root = doc.root();
    let name = match root.opt_str("name")? {
        Some((v, line)) if v.chars().count() > crate::climb::MAX_NAME_CHARS => {
            return Err(doc.error(
                line,
                format!(
                    "name = {} is {} characters long, at most {}",
                    crate::text::quote(v),
                    v.chars().count(),
                    crate::climb::MAX_NAME_CHARS
                ),
            ))
        }
        v => v.map(|(v, _)| v.to_string()),
    };
    let geometry = {
        let mut r = root.table("robot")?;
        let g = crate::geometry::read(&mut r)?;
        r.finish()?;
        g
    };
    let environment = section(
        &mut root,
        "environment",
        doc,
        |t| {
            Ok(EnvironmentSpec {
                gravity: t.f64_or("gravity", 9.81)?,
                air_density: t.f64_or("air_density", 1.2)?,
                cable_damping_ratio: t.f64("cable_damping_ratio")?,
            })
        },
        EnvironmentSpec::validate,
    )?;
    let car = section(
        &mut root,
        "car",
        doc,
        |t| {
            Ok(CarSpec {
                mass: t.f64("mass")?,
                inertia: t.array("inertia")?,
                position: t.array("position")?,
                drag_area: t.array("drag_area")?,
                center_of_pressure: t.array_or("center_of_pressure", [0.0; 3])?,
            })
        },
        CarSpec::validate,
    )?;
    let platform = section(
        &mut root,
        "platform",
        doc,
        |t| {
            Ok(PlatformSpec {
                mass: t.f64("mass")?,
                inertia: t.array("inertia")?,
                com: t.array_or("com", [0.0; 3])?,
                drag_area: t.array("drag_area")?,
                center_of_pressure: t.array_or("center_of_pressure", [0.0; 3])?,
            })
        },
        PlatformSpec::validate,
    )?;
    let mount = section(
        &mut root,
        "mount",
        doc,
        |t| {
            Ok(MountSpec {
                position: t.array("position")?,
                rpy_deg: t.array("rpy_deg")?,
            })
        },
        MountSpec::validate,
    )?;
    let mut legs_massless_line = None;
    let legs = section(
        &mut root,
        "legs",
        doc,
        |t| {
            let massless = t.opt_bool("massless")?.unwrap_or(false);
            legs_massless_line = doc.line_of_field("legs.massless").or(t.line());
            Ok(LegsSpec {
                massless,
                cylinder_mass: t.f64("cylinder_mass")?,
                cylinder_inertia: t.array("cylinder_inertia")?,
                cylinder_com: t.f64("cylinder_com")?,
                rod_mass: t.f64("rod_mass")?,
                rod_inertia: t.array("rod_inertia")?,
                rod_com: t.f64("rod_com")?,
            })
        },
        LegsSpec::validate,
    )?;
    let cables = match root.opt_tables("cables", limits::CABLES)? {
        None => None,
        Some(list) => {
            let mut out = Vec::with_capacity(list.len());
            for (i, mut t) in list.into_iter().enumerate() {
                let kind = match t.opt_choice("kind", &["suspension", "stabilizing"])? {
                    Some("suspension") => CableKind::Suspension,
                    Some(_) => CableKind::Stabilizing,
                    None => return Err(t.missing("kind")),
                };
                let c = CableSpec {
                    kind,
                    anchor: t.array("anchor")?,
                    attachment: t.array("attachment")?,
                    ea: t.f64("ea")?,
                    mass_per_length: t.f64_or("mass_per_length", 0.0)?,
                    pretension: t.opt_f64("pretension")?,
                    diameter: t.f64_or("diameter", 0.0)?,
                };
                t.finish()?;
                c.validate(i).map_err(|e| located(doc, e))?;
                out.push(c);
            }
            Some(out)
        }
    };
    let wind = section(
        &mut root,
        "wind",
        doc,
        |t| {
            let mean_speed = t.f64("mean_speed")?;
            let direction_deg = t.f64_or("direction_deg", 0.0)?;
            let spectrum = match t.opt_choice("spectrum", &["kaimal", "davenport"])? {
                Some("kaimal") => Spectrum::Kaimal,
                Some(_) => Spectrum::Davenport,
                None => return Err(t.missing("spectrum")),
            };
            Ok(WindSpec {
                mean_speed,
                direction_deg,
                spectrum,
                turbulence_intensity: t.f64("turbulence_intensity")?,
                length_scale: t.f64_or("length_scale", 340.2)?,
                lateral_ratio: t.f64_or("lateral_ratio", 0.8)?,
                vertical_ratio: t.f64_or("vertical_ratio", 0.5)?,
                harmonics: t
                    .opt_int("harmonics", 1, 100_000)?
                    .map_or(2048, |n| n as usize),
                max_frequency_hz: t.f64_or("max_frequency_hz", 2.0)?,
            })
        },
        WindSpec::validate,
    )?;
    let sensor = section(
        &mut root,
        "sensor",
        doc,
        |t| {
            Ok(SensorSpec {
                rate_hz: t.f64("rate_hz")?,
                latency_s: t.f64("latency_s")?,
                position_noise_m: t.f64("position_noise_m")?,
                orientation_noise_deg: t.f64("orientation_noise_deg")?,
                encoder_resolution_m: t.f64("encoder_resolution_m")?,
                imu: match t.opt_table("imu")? {
                    None => None,
                    Some(mut i) => {
                        let v = ImuSpec {
                            rate_hz: i.f64("rate_hz")?,
                            latency_s: i.f64("latency_s")?,
                            gyro_arw_deg_per_sqrt_h: i.f64("gyro_arw_deg_per_sqrt_h")?,
                            gyro_bias_deg_per_h: i.f64("gyro_bias_deg_per_h")?,
                            accel_vrw_m_per_s_per_sqrt_h: i.f64("accel_vrw_m_per_s_per_sqrt_h")?,
                            accel_bias_mg: i.f64("accel_bias_mg")?,
                        };
                        i.finish()?;
                        Some(v)
                    }
                },
                tracker: match t.opt_table("tracker")? {
                    None => None,
                    Some(mut i) => {
                        let v = TrackerSpec {
                            rate_hz: i.f64("rate_hz")?,
                            latency_s: i.f64("latency_s")?,
                            position_noise_m: i.f64("position_noise_m")?,
                            orientation_noise_deg: i.f64("orientation_noise_deg")?,
                        };
                        i.finish()?;
                        Some(v)
                    }
                },
            })
        },
        SensorSpec::validate,
    )?;
    let actuator = section(
        &mut root,
        "actuator",
        doc,
        |t| {
            Ok(ActuatorSpec {
                max_force: t.f64("max_force")?,
                kp: t.f64("kp")?,
                kd: t.f64("kd")?,
                end_stop_stiffness: t.f64_or("end_stop_stiffness", 2e7)?,
                max_speed: t.opt_f64("max_speed")?,
                bandwidth_hz: t.opt_f64("bandwidth_hz")?,
                coulomb_friction_n: t.f64_or("coulomb_friction_n", 0.0)?,
                viscous_friction: t.f64_or("viscous_friction", 0.0)?,
            })
        },
        ActuatorSpec::validate,
    )?;
    let control = section(
        &mut root,
        "control",
        doc,
        |t| {
            let names: Vec<&'static str> = ControllerKind::ALL.iter().map(|c| c.name()).collect();
            let controller = match t.opt_choice("controller", &names)? {
                Some(n) => ControllerKind::from_name(n).unwrap_or(ControllerKind::None),
                None => return Err(t.missing("controller")),
            };
            Ok(ControlSpec {
                controller,
                rate_hz: t.f64("rate_hz")?,
                prediction_window: t
                    .opt_int("prediction_window", 2, 64)?
                    .map_or(2, |n| n as usize),
                prediction_lead_s: t.f64_or("prediction_lead_s", 0.0)?,
                kalman_jerk_psd: t.f64_or("kalman_jerk_psd", 1e-3)?,
            })
        },
        ControlSpec::validate,
    )?;
    let simulation = section(
        &mut root,
        "simulation",
        doc,
        |t| {
            Ok(SimulationSpec {
                duration_s: t.f64("duration_s")?,
                seed: t.opt_seed("seed")?.unwrap_or(0),
                output_rate_hz: t.f64_or("output_rate_hz", 20.0)?,
                energy_every: t
                    .opt_int("energy_every", 1, limits::ENERGY_EVERY as i64)?
                    .map_or(10, |n| n as usize),
            })
        },
        SimulationSpec::validate,
    )?;
    let cable_dynamics = section(
        &mut root,
        "cable_dynamics",
        doc,
        |t| {
            let model = match t.opt_choice("model", &["quasi-static", "chain"])? {
                Some("chain") => CableModel::Chain,
                _ => CableModel::QuasiStatic,
            };
            Ok(CableDynamicsSpec {
                model,
                nodes: t
                    .opt_int("nodes", 2, limits::CHAIN_NODES as i64)?
                    .map_or(20, |n| n as usize),
                drag_coefficient: t.f64_or("drag_coefficient", 1.2)?,
            })
        },
        CableDynamicsSpec::validate,
    )?;
    let base_motion = section(
        &mut root,
        "base_motion",
        doc,
        |t| {
            Ok(BaseMotionSpec {
                amplitude_m: t.array("amplitude_m")?,
                rotation_amplitude_deg: t.array_or("rotation_amplitude_deg", [0.0; 3])?,
                frequency_hz: t.f64("frequency_hz")?,
            })
        },
        BaseMotionSpec::validate,
    )?;
    let tracking = section(
        &mut root,
        "tracking",
        doc,
        |t| {
            Ok(TrackingSpec {
                sphere_center: t.array("sphere_center")?,
                latitude_deg: t.f64("latitude_deg")?,
                ramp_s: t.f64_or("ramp_s", 30.0)?,
                waypoint_s: t.f64_or("waypoint_s", 5.0)?,
            })
        },
        TrackingSpec::validate,
    )?;
    root.finish()?;
    Ok(Sections {
        name,
        geometry,
        environment,
        car,
        platform,
        mount,
        legs,
        cables,
        wind,
        sensor,
        actuator,
        control,
        simulation,
        base_motion,
        tracking,
        cable_dynamics: cable_dynamics.unwrap_or_default(),
        legs_massless_line,
    })
}

/// The MuJoCo model of a scenario file (see [`crate::export`]).
pub(crate) fn read_model(doc: &Doc) -> Result<stewart_mjcf::Model> {
    crate::export::read(doc)
}

/// The scenario of a `--scenario` argument by the rule of [`crate::builtin`], or the
/// default built-in when there is none.
pub fn scenario(arg: Option<&Path>) -> Result<SuspensionScenario> {
    use crate::builtin::{Family, Source};
    match arg
        .map(|a| crate::builtin::resolve_here(a, Family::Suspension))
        .transpose()?
    {
        None => {
            let b = Family::Suspension.default_scenario();
            parse(b.text, &b.origin())
        }
        Some(Source::Builtin(b)) => parse(b.text, &b.origin()),
        Some(Source::File(p)) => load(&p),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAST: &str = crate::builtin::FAST_FEED;

    fn err(text: &str) -> String {
        assert_ne!(text, FAST, "the replacement must apply");
        parse(text, "f.toml").unwrap_err().to_string()
    }

    #[test]
    fn the_builtin_parses() {
        let s = parse(FAST, "f.toml").unwrap();
        assert_eq!(s.name, "fast-feed");
        assert_eq!(s.scenario.cables.len(), 12);
        let imu = s.scenario.sensor.imu.as_ref().unwrap();
        assert_eq!(imu.gyro_arw_deg_per_sqrt_h, 0.125);
        assert_eq!(s.scenario.sensor.tracker.as_ref().unwrap().rate_hz, 100.0);
    }

    #[test]
    fn fields_are_blamed_as_written_with_their_lines() {
        let e = err(&FAST.replace("rate_hz = 200.0", "rate_hz = 1e-300"));
        assert!(
            e.contains("control.rate_hz = 1e-300 must be at least 1"),
            "{e}"
        );
        assert!(e.starts_with("f.toml: line "), "{e}");
        let e = err(&FAST.replace("latency_s = 0.24", "latency_s = 1e6"));
        assert!(
            e.contains("sensor.latency_s = 1000000 must not exceed the run's duration"),
            "{e}"
        );
        let e = err(&FAST.replace("accel_bias_mg = 1.0", "accel_bias_mg = -1.0"));
        assert!(e.contains("sensor.imu.accel_bias_mg = -1"), "{e}");
        let e = err(&FAST.replace("gyro_arw_deg_per_sqrt_h", "gyro_arw"));
        assert!(e.contains("gyro_arw"), "{e}");
        let e = err(&FAST.replace(
            "[sensor.tracker]\nrate_hz = 100.0",
            "[sensor.tracker]\nrate_hz = 1000.0",
        ));
        assert!(
            e.contains("sensor.tracker.rate_hz = 1000 must not exceed control.rate_hz = 200"),
            "{e}"
        );
        let e = err(&FAST.replace("mass = 26180.0", "mass = 1e308"));
        assert!(
            e.contains("car.mass = 1e308 must be at most 100000000"),
            "{e}"
        );
        let e = err(&FAST.replace("gravity = 9.81", "gravity = -9.81"));
        assert!(e.contains("line 31: environment.gravity = -9.81"), "{e}");
        let e = err(&FAST.replace("turbulence_intensity", "turbulence_intensty"));
        assert!(
            e.contains("unknown key wind.turbulence_intensty in [wind]"),
            "{e}"
        );
        let e = err(&FAST
            .replace("[enviroment]", "x")
            .replace("[environment]", "[enviroment]"));
        assert!(e.contains("unknown table [enviroment]"), "{e}");
    }

    #[test]
    fn durations_that_would_blow_up_are_refused_up_front() {
        let mut s = parse(FAST, "f.toml").unwrap();
        let e = s.set_duration(1e300, "--duration").unwrap_err().to_string();
        assert_eq!(
            e,
            "--duration: 1e300 must be a number of seconds in (0, 1e6]"
        );
        let mut s = parse(
            &FAST.replace("output_rate_hz = 20.0", "output_rate_hz = 1e5"),
            "f.toml",
        )
        .unwrap();
        let e = s.set_duration(1e6, "--duration").unwrap_err().to_string();
        assert!(
            e.contains("simulation.output_rate_hz = 100000 would record"),
            "{e}"
        );
    }
}
