//! Climbing scenarios and structure files, read by `stewart_formats::climb` and
//! `stewart_formats::structure`.

use crate::error::{CliError, CliResult};
use crate::files;
use std::path::Path;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbConfig, ClimbError, Robot};
use stewart_formats::climb::ClimbScenario;

pub use stewart_formats::climb::{parse_fk, parse_predictor};

/// A loaded scenario.
pub struct Loaded {
    /// Its name.
    pub name: String,
    /// The structure to climb (the scenario's, or the `--structure` file's).
    pub structure: Structure,
    /// Where the structure came from, for messages.
    pub structure_origin: String,
    /// The robot.
    pub robot: Robot,
    /// The climb settings.
    pub config: ClimbConfig,
    file: ClimbScenario,
}

impl Loaded {
    /// A library error about a scenario value: bad input, named by the file and line.
    pub fn error(&self, e: ClimbError) -> CliError {
        files::input(self.file.error(e))
    }
}

/// Loads `--scenario` (by the rule of `stewart_formats::builtin`) or the default `palm`.
pub fn load(scenario: Option<&Path>) -> CliResult<Loaded> {
    let file = stewart_formats::climb::scenario(scenario).map_err(files::input)?;
    let origin = file.lines.origin().to_string();
    Ok(Loaded {
        name: file.name.clone(),
        structure: file.structure.clone(),
        structure_origin: origin,
        robot: file.robot.clone(),
        config: file.config.clone(),
        file,
    })
}

/// Reads a `--structure` file (the structure keys at top level).
pub fn load_structure(path: &Path) -> CliResult<Structure> {
    stewart_formats::structure::load(path).map_err(files::input)
}

/// The structure to climb, once the run's size is known to fit
/// (`ClimbScenario::check_structure`).
pub fn checked_structure(loaded: &Loaded) -> CliResult<Structure> {
    if loaded.structure_origin != loaded.file.lines.origin() {
        // A `--structure` file: its own name on the error of a structure that does not fit.
        loaded
            .robot
            .check_structure(&loaded.structure)
            .map_err(|e| CliError::input(format!("{}: {e}", loaded.structure_origin)))?;
    }
    let mut file = loaded.file.clone();
    file.config = loaded.config.clone();
    file.check_structure(&loaded.structure)
        .map_err(files::input)?;
    Ok(loaded.structure.clone())
}
