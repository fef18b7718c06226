//! Suspension scenarios: the geometry under `[robot]` and the sections of
//! `stewart_suspension::config` (`[environment]`, `[car]`, `[platform]`, `[mount]`,
//! `[legs]`, `[[cables]]`, `[wind]`, `[sensor]`, `[actuator]`, `[control]`,
//! `[simulation]`, optional `[base_motion]`).
//!
//! The same reader serves `stewart suspension` (every section required) and
//! `stewart export mjcf --scenario` (the sections it uses may be left out): each section
//! present is read and validated alike, so a file means the same thing to both.
//!
//! The reader is one stage per table (`tables`), called in the order of the format by
//! `sections`, which gives the sections as read; [`parse`] then asks for every one and
//! checks the scenario whole.
//!
//! ```
//! use stewart_formats::{builtin, suspension};
//! let s = suspension::parse(builtin::SUSPENSION[0].text, "built-in scenario fast-feed").unwrap();
//! assert_eq!(s.scenario.car.mass, 26180.0);
//! let typo = builtin::SUSPENSION[0].text.replace("[platform]", "[platfrom]");
//! let e = suspension::parse(&typo, "f.toml").unwrap_err().to_string();
//! assert!(e.starts_with("f.toml: line 55: unknown table [platfrom]"), "{e}");
//! ```

mod errors;
mod sections;
mod tables;

use crate::error::Result;
use crate::reader::{Doc, Lines};
use crate::text::read_text_capped;
use crate::FormatError;
use errors::parts;
use std::path::Path;
use stewart_suspension::config::Scenario;
use stewart_suspension::SuspensionError;

pub(crate) use errors::located;
pub(crate) use sections::{read_sections, Sections};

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
        if let Err(e) = stewart_suspension::params::DURATION.check(duration) {
            return Err(FormatError::at(
                option,
                None,
                format!(
                    "{} {}",
                    stewart_kinematics::fmt::number(duration),
                    e.requirement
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
            e.contains("control.rate_hz = 1e-300 must be a finite number in [1, 100000] Hz"),
            "{e}"
        );
        assert!(e.starts_with("f.toml: line "), "{e}");
        let e = err(&FAST.replace("latency_s = 0.24", "latency_s = 1e6"));
        assert!(
            e.contains("sensor.latency_s = 1e6 must not exceed the run's duration"),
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
            e.contains("car.mass = 1e308 must be a finite number in (0, 1e8] kg"),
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
        assert_eq!(e, "--duration: 1e300 must be a finite number in (0, 1e6] s");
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
