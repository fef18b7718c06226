//! `stewart climb` (being built).

use crate::error::{CliError, CliResult};

/// Arguments of `stewart climb`.
#[derive(clap::Args)]
pub struct ClimbArgs {}

/// Runs `stewart climb`.
pub fn run(_args: &ClimbArgs) -> CliResult {
    Err(CliError::compute(
        "`stewart climb` is not available in this build",
    ))
}
