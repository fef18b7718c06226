//! `stewart export` (being built).

use crate::error::{CliError, CliResult};

/// Arguments of `stewart export`.
#[derive(clap::Args)]
pub struct ExportArgs {}

/// Runs `stewart export`.
pub fn run(_args: &ExportArgs) -> CliResult {
    Err(CliError::compute("`stewart export` is not available in this build"))
}
