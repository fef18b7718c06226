//! Suspension scenario files: the contract's geometry under `[robot]` plus the
//! suspension sections of `stewart_suspension::config`.

use crate::builtin_scenarios;
use crate::error::{CliError, CliResult};
use crate::files;
use crate::geometry_file::GeometrySpec;
use serde::Deserialize;
use std::path::Path;
use stewart_suspension::config::{
    ActuatorSpec, BaseMotionSpec, CableSpec, CarSpec, ControlSpec, EnvironmentSpec, LegsSpec,
    MountSpec, PlatformSpec, Scenario, SensorSpec, SimulationSpec, WindSpec,
};

/// A scenario file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    #[serde(default)]
    name: Option<String>,
    robot: GeometrySpec,
    environment: EnvironmentSpec,
    car: CarSpec,
    platform: PlatformSpec,
    mount: MountSpec,
    legs: LegsSpec,
    cables: Vec<CableSpec>,
    wind: WindSpec,
    sensor: SensorSpec,
    actuator: ActuatorSpec,
    control: ControlSpec,
    simulation: SimulationSpec,
    #[serde(default)]
    base_motion: Option<BaseMotionSpec>,
}

/// A loaded scenario, its name and where it came from (for messages).
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// Its name.
    pub name: String,
    /// The file, or `built-in scenario fast-feed`.
    pub origin: String,
}

/// Parses scenario text; `origin` names it in errors.
pub fn parse(text: &str, origin: &str) -> CliResult<Loaded> {
    let f: ScenarioFile = files::parse_toml(text, origin)?;
    let geometry = f.robot.build(origin)?;
    let scenario = Scenario {
        geometry,
        environment: f.environment,
        car: f.car,
        platform: f.platform,
        mount: f.mount,
        legs: f.legs,
        cables: f.cables,
        wind: f.wind,
        sensor: f.sensor,
        actuator: f.actuator,
        control: f.control,
        simulation: f.simulation,
        base_motion: f.base_motion,
    };
    scenario
        .validate()
        .map_err(|e| CliError::input(format!("{origin}: {e}")))?;
    Ok(Loaded {
        scenario,
        name: f.name.unwrap_or_else(|| "unnamed".into()),
        origin: origin.to_string(),
    })
}

/// The scenario at `path`, or the built-in reference.
pub fn load(path: Option<&Path>) -> CliResult<Loaded> {
    match path {
        Some(p) => parse(&files::read_text(p)?, &p.display().to_string()),
        None => {
            let (name, text) = builtin_scenarios::SUSPENSION[0];
            parse(text, &builtin_scenarios::origin(name))
        }
    }
}
