//! Suspension scenario files, read by `stewart_formats::suspension`.

use crate::error::{CliError, CliResult};
use crate::files;
use std::path::Path;
use stewart_formats::suspension::SuspensionScenario;
use stewart_suspension::config::Scenario;

/// A loaded scenario, its name and where it came from (for messages).
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// Its name.
    pub name: String,
    /// The file, or `built-in scenario fast-feed`.
    pub origin: String,
    file: SuspensionScenario,
}

/// The scenario of `--scenario` (by the rule of `stewart_formats::builtin`), or the
/// built-in reference.
pub fn load(path: Option<&Path>) -> CliResult<Loaded> {
    let file = stewart_formats::suspension::scenario(path).map_err(files::input)?;
    Ok(Loaded {
        scenario: file.scenario.clone(),
        name: file.name.clone(),
        origin: file.lines.origin().to_string(),
        file,
    })
}

impl Loaded {
    /// A library error about this scenario (from building or running it): a value or a
    /// layout is named with its field and its line in the file (exit code 2); any other
    /// error is a computation's (exit code 1), prefixed with `context`.
    pub fn error(&self, context: &str, e: stewart_suspension::SuspensionError) -> CliError {
        use stewart_suspension::SuspensionError::{Invalid, Layout};
        match e {
            Invalid { .. } | Layout { .. } => {
                let located = files::input(self.file.error(e));
                if context.is_empty() {
                    located
                } else {
                    CliError::input(format!("{located} ({context})"))
                }
            }
            _ if context.is_empty() => CliError::compute(format!("{}: {e}", self.origin)),
            _ => CliError::compute(format!("{} {context}: {e}", self.origin)),
        }
    }

    /// Sets the run's duration (`--duration`), refusing a run too large to allocate or
    /// compute with the scenario's field that makes it so.
    pub fn set_duration(&mut self, duration: f64) -> CliResult {
        self.file.scenario = self.scenario.clone();
        self.file
            .set_duration(duration, "--duration")
            .map_err(files::input)?;
        self.scenario.simulation.duration_s = duration;
        Ok(())
    }
}
