//! `stewart suspension` (being built).

use crate::error::{CliError, CliResult};

/// Arguments of `stewart suspension`.
#[derive(clap::Args)]
pub struct SuspensionArgs {}

/// Runs `stewart suspension`.
pub fn run(_args: &SuspensionArgs) -> CliResult {
    Err(CliError::compute(
        "`stewart suspension` is not available in this build",
    ))
}
