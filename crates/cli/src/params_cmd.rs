//! `stewart params [--json | --markdown]`: every declared parameter, its unit, its range
//! and the reason for the range, as every front checks it (files, options, the protocol's
//! `hello`, Python). docs/parameters.md is this command's `--markdown` output, and a test
//! keeps the two equal.

use crate::climb_cmd::FAULT_PARAMS;
use crate::error::CliResult;
use crate::output::{self, json_string};
use serde_json::json;
use std::fmt::Write;
use stewart_kinematics::param::{geometry, statics, Param};

/// Arguments of `stewart params`.
#[derive(clap::Args, Debug)]
pub struct ParamsArgs {
    /// Print the table as JSON: one object per group, each parameter with `field`,
    /// `unit`, `min`, `min_open`, `max` and `why`.
    #[arg(long, conflicts_with = "markdown")]
    json: bool,
    /// Print the table as Markdown (docs/parameters.md).
    #[arg(long)]
    markdown: bool,
}

/// The declared tables in the order they are shown: a title, what reads them, the entries.
fn groups() -> Vec<(&'static str, &'static str, Vec<Param>)> {
    let mjcf = vec![stewart_mjcf::TIMESTEP, stewart_mjcf::KP, stewart_mjcf::KV];
    vec![
        (
            "Geometry",
            "geometry files' `[actuators]`, `--leg-radius`, `--max-joint-angle`, \
             `--max-condition`, `--pose`, `--lengths`, `--guess`, batch rows, Python",
            geometry::ALL.to_vec(),
        ),
        (
            "Statics",
            "`ik --wrench`, `--mass`, `--com`, `--gravity`",
            statics::ALL.to_vec(),
        ),
        (
            "Climbing robot, climb and structures",
            "climbing scenarios, the protocol's `hello`, `climb` options, Python",
            stewart_climb::params::ALL.to_vec(),
        ),
        (
            "Simulated robot's faults",
            "`climb robot` options",
            FAULT_PARAMS.to_vec(),
        ),
        (
            "Suspension",
            "suspension scenarios, `suspension` options, Python",
            stewart_suspension::params::ALL.to_vec(),
        ),
        (
            "MuJoCo export",
            "`export mjcf --timestep`, `--kp`, `--kv`, Python's `export_mjcf`",
            mjcf,
        ),
    ]
}

/// The table as Markdown: one section per group, one row per parameter.
pub fn markdown() -> String {
    let mut s = String::from(
        "# Declared parameters\n\n\
         Every numeric input of `stewart` has one declaration: its name, its unit, its \
         range and the reason for the range. Every front (files, command-line options, \
         the protocol's `hello`, Python) checks the value through that declaration, so a \
         value outside it is refused everywhere with the same message \
         (`sensors.noise_sigma = 1e300 must be a finite number in [0, 0.1] m`, exit code \
         2). Relations between values (an opening wider than the structure, principal \
         moments that obey the triangle inequality, a run small enough to record) are \
         checked beside them and listed in [files.md](files.md).\n\n\
         This page is the output of `stewart params --markdown`; a test keeps it equal \
         to the declarations. `(a, b]` excludes `a`; every range includes its upper end \
         and only finite numbers lie in one.\n",
    );
    for (title, readers, params) in groups() {
        let _ = write!(
            s,
            "\n## {title}\n\nRead by {readers}.\n\n| field | range | why |\n|---|---|---|\n"
        );
        for p in params {
            let _ = writeln!(s, "| `{}` | {} | {} |", p.field, p.range_text(), p.why);
        }
    }
    s
}

fn plain() -> String {
    let mut s = String::new();
    for (title, _, params) in groups() {
        let _ = writeln!(s, "{title}:");
        let width = params.iter().map(|p| p.field.len()).max().unwrap_or(0);
        for p in params {
            let _ = writeln!(s, "  {:width$}  {}", p.field, p.range_text());
        }
    }
    s
}

fn as_json() -> CliResult<String> {
    let groups: Vec<_> = groups()
        .into_iter()
        .map(|(title, readers, params)| {
            let entries: Vec<_> = params
                .iter()
                .map(|p| {
                    json!({
                        "field": p.field,
                        "unit": p.unit,
                        "min": p.min,
                        "min_open": p.min_open,
                        "max": p.max,
                        "range": p.range_text(),
                        "why": p.why,
                    })
                })
                .collect();
            json!({ "group": title, "read_by": readers, "params": entries })
        })
        .collect();
    json_string(&json!({ "groups": groups }))
}

/// Runs `stewart params`.
pub fn run(a: &ParamsArgs) -> CliResult {
    let text = if a.json {
        as_json()?
    } else if a.markdown {
        markdown()
    } else {
        plain()
    };
    output::print(&text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stewart_kinematics::fmt::number;

    #[test]
    fn every_declared_range_is_a_range_and_every_field_is_listed_once_per_group() {
        for (title, _, params) in groups() {
            let mut seen = std::collections::BTreeSet::new();
            for p in &params {
                assert!(
                    p.min < p.max,
                    "{title}: {} has min {} >= max {}",
                    p.field,
                    p.min,
                    p.max
                );
                assert!(
                    p.min.is_finite() && p.max.is_finite(),
                    "{title}: {}",
                    p.field
                );
                assert!(!p.why.is_empty(), "{title}: {} gives no reason", p.field);
                assert!(seen.insert(p.field), "{title}: {} declared twice", p.field);
                // The edges: the upper end is in, a step beyond it is out.
                assert!(p.contains(p.max) && !p.contains(p.max + p.max.abs() * 1e-9 + 1e-300));
                assert_eq!(p.contains(p.min), !p.min_open, "{title}: {}", p.field);
                assert!(!p.contains(f64::NAN) && !p.contains(f64::INFINITY));
            }
        }
    }

    #[test]
    fn the_markdown_shows_each_range_as_its_message_does() {
        let md = markdown();
        let e = stewart_climb::params::SENSOR_NOISE_SIGMA
            .check(1e300)
            .unwrap_err();
        assert!(e
            .to_string()
            .ends_with(&stewart_climb::params::SENSOR_NOISE_SIGMA.range_text()));
        assert!(
            md.contains("| `sensors.noise_sigma` | [0, 0.05] m |"),
            "{md}"
        );
        assert!(
            md.contains(&format!("| `kp` | (0, {}] N/m |", number(1e12))) && number(1e12) == "1e12",
            "{md}"
        );
    }
}
