//! Progress bars on stderr for the long runs.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// How a bar shows how far it has come.
pub enum Count {
    /// Done out of total: `37/250`.
    OutOf,
    /// Done as a percentage (the total is 100): `37%`.
    Percent,
}

/// A progress bar on stderr labelled `label`, counting to `total`; none in JSON mode or
/// when stderr is not a terminal.
pub fn bar(json: bool, total: u64, label: &str, count: Count) -> Option<ProgressBar> {
    if json || !std::io::stderr().is_terminal() {
        return None;
    }
    let template = match count {
        Count::OutOf => "{prefix} [{bar:40}] {pos}/{len} {elapsed}",
        Count::Percent => "{prefix} [{bar:40}] {pos}% {elapsed}",
    };
    let pb = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(template) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_prefix(label.to_string());
    Some(pb)
}
