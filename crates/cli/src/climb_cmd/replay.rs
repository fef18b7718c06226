//! `stewart climb replay DIR [--scenario S] [--structure T.toml] [--json]`: re-runs the
//! correction (seed eq. 5) and the prediction (seed eqs. 6–8) of every step of a
//! `stewart climb --out DIR` run from the readings logged in `DIR/poses.csv`, with the
//! controller's own planner ([`stewart_climb::replay`]), and compares them with the
//! deviations, radii, predicted poses, leg lengths and steps logged beside them.
//!
//! Exit 0 when every field agrees within its tolerance ([`TOLERANCE`] for the fields
//! written shortest round-trip, half the last written digit for the rounded ones), 1 when
//! one differs (the first differing step and field are named), 2 on bad input.

use super::{climb_error, load_run, RunArgs};
use crate::error::{CliError, CliResult};
use crate::output;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use stewart_climb::controller::Phase;
use stewart_climb::planner::Recovery;
use stewart_climb::replay::{replay, LoggedStep, ReplayedStep};
use stewart_climb::rings::Ring;
use stewart_climb::SimRobot;
use stewart_formats::builtin;

/// Largest difference accepted in the fields written shortest round-trip (deviation,
/// radius, predicted pose), m or quaternion units: the replay is expected to agree bit for
/// bit, since the same planner runs on the same `f64` inputs.
pub const TOLERANCE: f64 = 1e-12;
/// Largest difference accepted in the leg lengths, written with 7 decimals, m.
pub const LENGTH_TOLERANCE: f64 = 5.1e-8;
/// Largest difference accepted in the step Δ, written with 5 decimals, m.
pub const DELTA_TOLERANCE: f64 = 5.1e-6;

/// Arguments of `stewart climb replay`.
#[derive(clap::Args, Debug)]
pub struct ReplayArgs {
    /// Directory written by `stewart climb --out DIR` (summary.json and poses.csv).
    dir: PathBuf,
    /// Scenario file or built-in name (default: the built-in one summary.json names; a run
    /// of a scenario file needs the file here).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Structure file replacing the scenario's (the one the run had, if it had one).
    #[arg(long)]
    structure: Option<PathBuf>,
    /// Print the comparison as one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

/// The compared fields: name in poses.csv and tolerance.
const FIELDS: [(&str, f64); 17] = [
    ("dx_m", TOLERANCE),
    ("dy_m", TOLERANCE),
    ("radius_m", TOLERANCE),
    ("pred_x", TOLERANCE),
    ("pred_y", TOLERANCE),
    ("pred_z", TOLERANCE),
    ("pred_qw", TOLERANCE),
    ("pred_qx", TOLERANCE),
    ("pred_qy", TOLERANCE),
    ("pred_qz", TOLERANCE),
    ("c1", LENGTH_TOLERANCE),
    ("c2", LENGTH_TOLERANCE),
    ("c3", LENGTH_TOLERANCE),
    ("c4", LENGTH_TOLERANCE),
    ("c5", LENGTH_TOLERANCE),
    ("c6", LENGTH_TOLERANCE),
    ("delta_m", DELTA_TOLERANCE),
];

/// One logged step: the replay's inputs, the logged outputs and where it was read.
struct Row {
    line: usize,
    semicycle: usize,
    step: usize,
    input: LoggedStep,
    correction: String,
    /// The logged values of [`FIELDS`] (`None`: empty cell).
    values: [Option<f64>; FIELDS.len()],
}

/// The first disagreement.
struct Difference {
    line: usize,
    semicycle: usize,
    step: usize,
    field: String,
    logged: String,
    replayed: String,
}

/// Runs `stewart climb replay`.
pub fn run(a: &ReplayArgs) -> CliResult {
    let summary_path = a.dir.join("summary.json");
    let summary = read_summary(&summary_path)?;
    let text_of = |key: &str| -> CliResult<Option<String>> {
        match summary.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(CliError::input(format!(
                "{}: \"{key}\" = {v} must be a string",
                summary_path.display()
            ))),
        }
    };
    let named = text_of("scenario")?;
    let scenario = match (&a.scenario, named) {
        (Some(s), _) => s.clone(),
        (None, Some(s)) if builtin::find(builtin::Family::Climbing, &s).is_some() => {
            PathBuf::from(s)
        }
        (None, Some(s)) => {
            return Err(CliError::input(format!(
                "{}: the run's scenario {s:?} is not a built-in one: give its file with --scenario",
                summary_path.display()
            )))
        }
        (None, None) => {
            return Err(CliError::input(format!(
                "{}: no \"scenario\" (give --scenario)",
                summary_path.display()
            )))
        }
    };
    let seed = match summary.get("seed") {
        None | Some(Value::Null) => None,
        Some(v) => Some(v.as_u64().ok_or_else(|| {
            CliError::input(format!(
                "{}: \"seed\" = {v} must be a non-negative integer",
                summary_path.display()
            ))
        })?),
    };
    let run_args = RunArgs {
        scenario: Some(scenario),
        structure: a.structure.clone(),
        seed,
        fk: text_of("fk")?,
        predictor: text_of("predictor")?,
        out: None,
        json: a.json,
    };
    let (loaded, structure) = load_run(&run_args)?;
    let sim = SimRobot::install(&structure, &loaded.robot, &loaded.config)
        .map_err(|e| climb_error(&loaded, e))?;
    let setup = sim
        .hello()
        .setup()
        .map_err(|e| CliError::input(format!("the scenario's robot: {e}")))?;
    let poses_path = a.dir.join("poses.csv");
    let rows = read_poses(&poses_path)?;
    let inputs: Vec<LoggedStep> = rows.iter().map(|r| r.input).collect();
    let replayed = replay(&setup, &inputs).map_err(CliError::compute)?;
    let (max, first) = compare(&rows, &replayed);
    let report = Report {
        dir: &a.dir,
        scenario: &loaded.name,
        steps: rows.len(),
        max: &max,
        first: first.as_ref(),
    };
    output::print(&if a.json {
        output::json_string(&report.json())?
    } else {
        report.text()
    })?;
    match first {
        None => Ok(()),
        Some(d) => Err(CliError::compute(format!(
            "replay differs from {} line {} (semicycle {}, step {}) in {}: logged {}, replayed {}",
            poses_path.display(),
            d.line,
            d.semicycle,
            d.step,
            d.field,
            d.logged,
            d.replayed
        ))),
    }
}

fn read_summary(path: &Path) -> CliResult<serde_json::Map<String, Value>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{}: cannot read: {e}", path.display())))?;
    match serde_json::from_str::<Value>(&text) {
        Ok(Value::Object(m)) => Ok(m),
        Ok(_) => Err(CliError::input(format!(
            "{}: not a JSON object",
            path.display()
        ))),
        Err(e) => Err(CliError::input(format!(
            "{}: not JSON: {e}",
            path.display()
        ))),
    }
}

/// Reads `poses.csv` by its header's column names; an error names the line, the column
/// and the value.
fn read_poses(path: &Path) -> CliResult<Vec<Row>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{}: cannot read: {e}", path.display())))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| CliError::input(format!("{}: empty file", path.display())))?
        .split(',')
        .collect();
    let index: HashMap<&str, usize> = header.iter().enumerate().map(|(i, h)| (*h, i)).collect();
    let col = |name: &str| {
        index.get(name).copied().ok_or_else(|| {
            CliError::input(format!(
                "{}: no column {name} (a file written before the replay columns?)",
                path.display()
            ))
        })
    };
    let names = |prefix: &str| -> CliResult<[usize; 6]> {
        let v: Vec<usize> = (1..=6)
            .map(|k| col(&format!("{prefix}{k}")))
            .collect::<CliResult<_>>()?;
        Ok(std::array::from_fn(|k| v[k]))
    };
    let (c_semicycle, c_step, c_moving) = (col("semicycle")?, col("step")?, col("moving_ring")?);
    let (c_phase, c_turn, c_correction) = (col("phase")?, col("turn_rad")?, col("correction")?);
    let (c_e, c_d) = (names("e")?, names("d")?);
    let c_recovery = index.get("recovery").copied();
    let c_fields: Vec<usize> = FIELDS
        .iter()
        .map(|(f, _)| col(f))
        .collect::<CliResult<_>>()?;
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let n = i + 2;
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(CliError::input(format!(
                "{} line {n}: {} fields where the header has {}",
                path.display(),
                cells.len(),
                header.len()
            )));
        }
        let bad = |c: usize, what: &str| {
            CliError::input(format!(
                "{} line {n}, column {}: {:?} is not {what}",
                path.display(),
                header[c],
                cells[c]
            ))
        };
        let count = |c: usize| cells[c].parse::<usize>().map_err(|_| bad(c, "a count"));
        let number = |c: usize| match cells[c].parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(c, "a finite number")),
        };
        let optional = |c: usize| {
            if cells[c].is_empty() {
                Ok(None)
            } else {
                number(c).map(Some)
            }
        };
        let semicycle = count(c_semicycle)?;
        let step = count(c_step)?;
        let moving = match cells[c_moving] {
            "1" => Ring::One,
            "2" => Ring::Two,
            _ => return Err(bad(c_moving, "a ring (1 or 2)")),
        };
        let phase = Phase::parse(cells[c_phase])
            .ok_or_else(|| bad(c_phase, "a phase (climb, turn or descend)"))?;
        let turn = number(c_turn)?;
        let mut encoders = [0.0; 6];
        for (k, &c) in c_e.iter().enumerate() {
            encoders[k] = number(c)?;
        }
        let mut ranges = [None; 6];
        for (k, &c) in c_d.iter().enumerate() {
            ranges[k] = optional(c)?;
        }
        let mut values = [None; FIELDS.len()];
        for (k, &c) in c_fields.iter().enumerate() {
            values[k] = optional(c)?;
        }
        // The recovery action (a column of later files; empty: a step of the algorithm).
        let recovery = match c_recovery {
            Some(c) if !cells[c].is_empty() => Some(
                Recovery::parse_name(cells[c])
                    .ok_or_else(|| bad(c, "a recovery action (recentre, shorten or retract)"))?,
            ),
            _ => None,
        };
        rows.push(Row {
            line: n,
            semicycle,
            step,
            input: LoggedStep {
                semicycle,
                moving,
                phase,
                turn,
                encoders,
                ranges,
                recovery,
            },
            correction: cells[c_correction].to_string(),
            values,
        });
    }
    if rows.is_empty() {
        return Err(CliError::input(format!(
            "{}: no step to replay",
            path.display()
        )));
    }
    Ok(rows)
}

/// The replayed values of [`FIELDS`] for one step.
fn replayed_values(r: &ReplayedStep) -> Option<[Option<f64>; FIELDS.len()]> {
    let s = r.step?;
    let t = s.predicted.translation.vector;
    let q = s.predicted.rotation.quaternion();
    let c = s.correction;
    let l = s.lengths;
    Some([
        Some(c.deviation.x),
        Some(c.deviation.y),
        c.radius,
        Some(t.x),
        Some(t.y),
        Some(t.z),
        Some(q.w),
        Some(q.i),
        Some(q.j),
        Some(q.k),
        Some(l[0]),
        Some(l[1]),
        Some(l[2]),
        Some(l[3]),
        Some(l[4]),
        Some(l[5]),
        Some(s.delta),
    ])
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "(empty)".into(), |v| format!("{v:e}"))
}

/// Per field the largest |logged − replayed| (∞ when one side is empty and the other not),
/// and the first step where a field exceeds its tolerance or the method or the plan differ.
fn compare(rows: &[Row], replayed: &[ReplayedStep]) -> ([f64; FIELDS.len()], Option<Difference>) {
    let mut max = [0.0f64; FIELDS.len()];
    let mut first: Option<Difference> = None;
    for (row, r) in rows.iter().zip(replayed) {
        let mut note = |field: &str, logged: String, replayed: String| {
            if first.is_none() {
                first = Some(Difference {
                    line: row.line,
                    semicycle: row.semicycle,
                    step: row.step,
                    field: field.to_string(),
                    logged,
                    replayed,
                });
            }
        };
        let (Some(step), Some(values)) = (r.step, replayed_values(r)) else {
            note(
                "step",
                "executed".into(),
                format!("refused ({:?})", r.refusal),
            );
            max = [f64::INFINITY; FIELDS.len()];
            continue;
        };
        let method = super::tables::correction_name(step.correction.method);
        if method != row.correction {
            note("correction", row.correction.clone(), method.into());
        }
        for (k, (name, tol)) in FIELDS.iter().enumerate() {
            let diff = match (row.values[k], values[k]) {
                (None, None) => 0.0,
                (Some(a), Some(b)) => (a - b).abs(),
                _ => f64::INFINITY,
            };
            max[k] = max[k].max(diff);
            if diff > *tol {
                note(name, cell(row.values[k]), cell(values[k]));
            }
        }
    }
    (max, first)
}

struct Report<'a> {
    dir: &'a Path,
    scenario: &'a str,
    steps: usize,
    max: &'a [f64; FIELDS.len()],
    first: Option<&'a Difference>,
}

impl Report<'_> {
    fn json(&self) -> Value {
        let max: serde_json::Map<String, Value> = FIELDS
            .iter()
            .zip(self.max)
            .map(|((f, _), v)| {
                (
                    f.to_string(),
                    if v.is_finite() { json!(v) } else { json!(null) },
                )
            })
            .collect();
        let tol: serde_json::Map<String, Value> = FIELDS
            .iter()
            .map(|(f, t)| (f.to_string(), json!(t)))
            .collect();
        json!({
            "dir": self.dir.display().to_string(),
            "scenario": self.scenario,
            "steps": self.steps,
            "agree": self.first.is_none(),
            "max_abs_difference": max,
            "tolerance": tol,
            "first_difference": self.first.map(|d| json!({
                "line": d.line,
                "semicycle": d.semicycle,
                "step": d.step,
                "field": d.field,
                "logged": d.logged,
                "replayed": d.replayed,
            })),
        })
    }

    fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "replay {} ({}): {} steps replayed, {}",
            self.dir.display(),
            self.scenario,
            self.steps,
            match self.first {
                None => "all agree".to_string(),
                Some(d) => format!(
                    "first difference at line {} (semicycle {}, step {}) in {}",
                    d.line, d.semicycle, d.step, d.field
                ),
            }
        );
        let _ = writeln!(s, "  field     max |difference|  tolerance");
        for ((f, t), v) in FIELDS.iter().zip(self.max) {
            let _ = writeln!(s, "  {f:<8}  {v:16.3e}  {t:.1e}");
        }
        s
    }
}
