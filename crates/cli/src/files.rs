//! Reading input files with errors that name the file, the field and the value.

use crate::error::{CliError, CliResult};
use serde::de::DeserializeOwned;
use std::path::Path;

/// Reads a whole text file.
pub fn read_text(path: &Path) -> CliResult<String> {
    std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("cannot read {}: {e}", path.display())))
}

/// Parses TOML text into `T`; `origin` names the source (a path, or `built-in scenario X`).
///
/// Unknown keys are rejected by the target types (`deny_unknown_fields`), so a misspelt
/// field is reported rather than silently ignored.
pub fn parse_toml<T: DeserializeOwned>(text: &str, origin: &str) -> CliResult<T> {
    toml::from_str(text)
        .map_err(|e| CliError::input(format!("{origin}: {}", toml_message(&e, text))))
}

/// Reads and parses a TOML file.
pub fn read_toml<T: DeserializeOwned>(path: &Path) -> CliResult<T> {
    let text = read_text(path)?;
    parse_toml(&text, &path.display().to_string())
}

/// One line out of a toml error: `line L: message`.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].lines().count().max(1);
            format!("line {line}: {msg}")
        }
        None => msg,
    }
}
