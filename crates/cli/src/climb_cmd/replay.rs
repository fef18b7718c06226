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
use nalgebra::{Quaternion, Translation3};
use serde_json::{json, Value};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use stewart_climb::controller::Phase;
use stewart_climb::correction::sensed_point;
use stewart_climb::planner::{phi_q_condition_at, Recovery};
use stewart_climb::replay::{
    check_order, refusal_words, replay, LoggedStep, ReplayedStep, StepKey,
};
use stewart_climb::rings::{kinematic_pose, Ring};
use stewart_climb::SimRobot;
use stewart_formats::builtin;
use stewart_formats::text::{quote, read_regular_text_capped};
use stewart_kinematics::fk::ConstraintFk;
use stewart_kinematics::{Isometry3, UnitQuaternion};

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
    let rangers = &loaded.robot.rangers;
    let (names, rows) = read_poses(&poses_path, rangers)?;
    let inputs: Vec<LoggedStep> = rows.iter().map(|r| r.input).collect();
    let replayed = replay(&setup, &inputs).map_err(CliError::compute)?;
    let ctx = Context {
        names: &names,
        rangers,
        phi_q: ConstraintFk::new(&loaded.robot.geometry).ok(),
    };
    let (checks, first) = compare(&ctx, &rows, &replayed);
    let report = Report {
        dir: &a.dir,
        scenario: &loaded.name,
        steps: rows.len(),
        checks: &checks,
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
            "replay differs from {}: line {}, column {} (semicycle {}, step {}): logged {}, {}",
            poses_path.display(),
            d.line,
            d.field,
            d.semicycle,
            d.step,
            d.logged,
            d.other
        ))),
    }
}

fn read_summary(path: &Path) -> CliResult<serde_json::Map<String, Value>> {
    let text = read_file(path, SUMMARY_MAX_BYTES, "summary.json")?;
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

/// A regular text file of at most `limit` bytes (`what`: its name in the message).
fn read_file(path: &Path, limit: u64, what: &'static str) -> CliResult<String> {
    read_regular_text_capped(path, limit, what).map_err(|e| CliError::input(e.to_string()))
}

/// Largest `poses.csv` read, bytes: the default 15 m palm's is 0.66 MB (604 steps), the
/// longest of the built-in climbs; 64 MiB is a hundred times that.
pub const POSES_MAX_BYTES: u64 = 64 << 20;
/// Largest `summary.json` read, bytes (the palm's is 3 kB).
pub const SUMMARY_MAX_BYTES: u64 = 1 << 20;
/// Most steps replayed (the palm has 604).
pub const MAX_ROWS: usize = 100_000;
/// Largest difference accepted between the logged estimate's and prediction's errors (9
/// decimals) and the ones recomputed from the logged poses (positions rounded to 7
/// decimals, quaternions to 9), m and degrees.
pub const ERROR_M_TOLERANCE: f64 = 2e-7;
/// See [`ERROR_M_TOLERANCE`], degrees.
pub const ERROR_DEG_TOLERANCE: f64 = 2e-6;
/// Relative difference accepted in the singularity measures (written shortest round-trip).
pub const MEASURE_TOLERANCE: f64 = 1e-9;

/// One logged step: the replay's inputs, the logged outputs and where it was read.
struct Row {
    line: usize,
    semicycle: usize,
    step: usize,
    input: LoggedStep,
    correction: &'static str,
    /// Every column's number (NaN: empty or not a number).
    cells: Vec<f64>,
}

/// The first disagreement.
struct Difference {
    line: usize,
    semicycle: usize,
    step: usize,
    field: String,
    logged: String,
    /// What it was compared with, in words and value (`replayed 1.5e-1`).
    other: String,
}

/// Columns the climb leaves empty when there is nothing to write (no echo, a value not
/// reported or not computed, a step of the algorithm).
fn may_be_empty(name: &str) -> bool {
    let sensed = name.len() == 6 && name.starts_with('s') && name.ends_with("_m");
    let range = name.len() == 2 && name.starts_with('d');
    sensed
        || range
        || name.starts_with("pred_")
        || name.starts_with("prediction_error_")
        || name.starts_with("phi_q_")
        || matches!(
            name,
            "dx_m" | "dy_m" | "radius_m" | "legs_condition" | "recovery"
        )
}

/// Reads `poses.csv`: the writer's header exactly, every number finite, the enumerated
/// columns among their values, the steps in the controller's order; an error names the
/// line, the column and the value.
fn read_poses(path: &Path, rangers: &stewart_climb::Rangers) -> CliResult<(Vec<String>, Vec<Row>)> {
    let text = read_file(path, POSES_MAX_BYTES, "poses.csv")?;
    let expected_header = super::tables::poses_csv(&[], rangers);
    let names: Vec<&str> = expected_header.trim_end().split(',').collect();
    let p = path.display();
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| CliError::input(format!("{p}: empty file")))?
        .split(',')
        .collect();
    for k in 0..names.len().max(header.len()) {
        if header.get(k).copied() != names.get(k).copied() {
            let col = names.get(k).copied().unwrap_or("(none)");
            let got = header.get(k).map_or("nothing".to_string(), |h| quote(h));
            return Err(CliError::input(format!(
                "{p}: line 1, column {col}: the header has {got} as column {} where the climb writes {col} ({} columns, the header of `stewart climb --out`)",
                k + 1,
                names.len()
            )));
        }
    }
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let n = i + 2;
        if line.is_empty() {
            continue;
        }
        if rows.len() == MAX_ROWS {
            return Err(CliError::input(format!(
                "{p}: line {n}: more than {MAX_ROWS} steps (the most replayed)"
            )));
        }
        rows.push(read_row(&p.to_string(), n, line, &names)?);
    }
    if rows.is_empty() {
        return Err(CliError::input(format!("{p}: no step to replay")));
    }
    let keys: Vec<StepKey> = rows
        .iter()
        .map(|r| StepKey {
            time: r.cells[0],
            semicycle: r.semicycle,
            step: r.step,
            moving: r.input.moving,
        })
        .collect();
    check_order(&keys).map_err(|e| {
        CliError::input(format!(
            "{p}: line {}, column {}: {}",
            rows[e.index].line, e.column, e.message
        ))
    })?;
    Ok((names.iter().map(|n| n.to_string()).collect(), rows))
}

/// One row of `poses.csv` (`n` its line), checked cell by cell.
fn read_row(p: &str, n: usize, line: &str, names: &[&str]) -> CliResult<Row> {
    let cells: Vec<&str> = line.split(',').collect();
    if cells.len() != names.len() {
        return Err(CliError::input(format!(
            "{p}: line {n}: {} fields where the header has {}",
            cells.len(),
            names.len()
        )));
    }
    let at = |name: &str| names.iter().position(|c| *c == name).unwrap_or(0);
    let bad = |c: usize, what: &str| {
        CliError::input(format!(
            "{p}: line {n}, column {}: {} is not {what}",
            names[c],
            quote(cells[c])
        ))
    };
    let enumerated = [
        "moving_ring",
        "correction",
        "phase",
        "recovery",
        "semicycle",
        "step",
    ];
    let mut values = vec![f64::NAN; names.len()];
    for (c, name) in names.iter().enumerate() {
        if enumerated.contains(name) || (cells[c].is_empty() && may_be_empty(name)) {
            continue;
        }
        match cells[c].parse::<f64>() {
            Ok(v) if v.is_finite() => values[c] = v,
            _ => return Err(bad(c, "a finite number")),
        }
    }
    let count = |c: usize| match cells[c].parse::<usize>() {
        Ok(v) if v >= 1 => Ok(v),
        _ => Err(bad(c, "a count (1, 2, ...)")),
    };
    let (semicycle, step) = (count(at("semicycle"))?, count(at("step"))?);
    let c = at("moving_ring");
    let moving = match cells[c] {
        "1" => Ring::One,
        "2" => Ring::Two,
        _ => return Err(bad(c, "a ring (1 or 2)")),
    };
    let c = at("phase");
    let phase =
        Phase::parse(cells[c]).ok_or_else(|| bad(c, "a phase (climb, top, turn or descend)"))?;
    let c = at("correction");
    let correction = ["three_points", "two_points", "one_point", "none"]
        .into_iter()
        .find(|m| *m == cells[c])
        .ok_or_else(|| {
            bad(
                c,
                "a correction (three_points, two_points, one_point or none)",
            )
        })?;
    let c = at("recovery");
    let recovery = match cells[c] {
        "" => None,
        r => Some(
            Recovery::parse_name(r)
                .ok_or_else(|| bad(c, "a recovery action (recentre, shorten or retract)"))?,
        ),
    };
    let take = |name: &str| values[at(name)];
    let turn = take("turn_rad");
    let encoders: [f64; 6] = std::array::from_fn(|k| take(&format!("e{}", k + 1)));
    let ranges: [Option<f64>; 6] =
        std::array::from_fn(|k| Some(take(&format!("d{}", k + 1))).filter(|v| !v.is_nan()));
    Ok(Row {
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
        correction,
        cells: values,
    })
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

/// A compared column: its tolerance, whether it is relative, and why it is that.
struct Check {
    field: String,
    tol: f64,
    relative: bool,
    why: &'static str,
    max: f64,
}

fn checks(names: &[String]) -> Vec<Check> {
    let check = |f: &str, tol, relative, why| Check {
        field: f.to_string(),
        tol,
        relative,
        why,
        max: 0.0,
    };
    let mut v: Vec<Check> = FIELDS
        .iter()
        .map(|(f, t)| {
            let why = if *t == TOLERANCE {
                "replayed bit for bit (shortest round-trip)"
            } else {
                "the rounding of the logged values"
            };
            check(f, *t, false, why)
        })
        .collect();
    for f in ["legs_condition", "phi_q_condition", "phi_q_det"] {
        v.push(check(
            f,
            MEASURE_TOLERANCE,
            true,
            "relative, replayed (shortest round-trip)",
        ));
    }
    for f in names.iter().filter(|n| n.len() == 6 && n.starts_with('s')) {
        v.push(check(
            f,
            TOLERANCE,
            false,
            "recomputed from d1..d6 (shortest round-trip)",
        ));
    }
    for f in ["estimate_error_m", "prediction_error_m"] {
        v.push(check(
            f,
            ERROR_M_TOLERANCE,
            false,
            "the rounding of the logged poses",
        ));
    }
    for f in ["estimate_error_deg", "prediction_error_deg"] {
        v.push(check(
            f,
            ERROR_DEG_TOLERANCE,
            false,
            "the rounding of the logged poses",
        ));
    }
    v
}

/// A logged pose (`prefix_x` … `prefix_qz`) of a row.
fn pose_of(names: &[String], row: &Row, prefix: &str) -> Option<Isometry3<f64>> {
    let v: Vec<f64> = ["x", "y", "z", "qw", "qx", "qy", "qz"]
        .iter()
        .map(|c| {
            let name = format!("{prefix}_{c}");
            names
                .iter()
                .position(|n| *n == name)
                .map_or(f64::NAN, |i| row.cells[i])
        })
        .collect();
    if v.iter().any(|x| x.is_nan()) {
        return None;
    }
    let q = UnitQuaternion::from_quaternion(Quaternion::new(v[3], v[4], v[5], v[6]));
    Some(Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        q,
    ))
}

fn error_of(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation).to_degrees(),
    )
}

/// What the replay and the logged readings and poses give for the columns of [`checks`]
/// beyond [`FIELDS`], in their order.
fn recomputed(ctx: &Context, row: &Row, r: &ReplayedStep) -> Vec<Option<f64>> {
    let mut v = Vec::with_capacity(25);
    let s = r.step.expect("a step");
    let nan_none = |x: f64| Some(x).filter(|x| !x.is_nan());
    let moving = row.input.moving;
    v.push(nan_none(s.measures.legs_condition));
    v.push(nan_none(s.measures.phi_q_condition).or_else(|| {
        let kinematic = kinematic_pose(moving.other(), &s.predicted);
        Some(phi_q_condition_at(ctx.phi_q.as_ref()?, &kinematic))
    }));
    v.push(nan_none(s.measures.phi_q_det));
    for (k, d) in row.input.ranges.iter().enumerate() {
        let p = d.map(|d| sensed_point(ctx.rangers, k % 3, d));
        v.push(p.map(|p| p.x));
        v.push(p.map(|p| p.y));
    }
    let (m, c) = match moving {
        Ring::One => ("ring1", "ring2"),
        Ring::Two => ("ring2", "ring1"),
    };
    let truth = pose_of(ctx.names, row, m);
    let est = pose_of(ctx.names, row, "estimate");
    let pred = pose_of(ctx.names, row, "pred")
        .zip(pose_of(ctx.names, row, c))
        .map(|(p, c)| c * p);
    let e = truth.zip(est).map(|(t, e)| error_of(&e, &t));
    let pe = truth.zip(pred).map(|(t, p)| error_of(&p, &t));
    v.extend([
        e.map(|e| e.0),
        pe.map(|e| e.0),
        e.map(|e| e.1),
        pe.map(|e| e.1),
    ]);
    v
}

/// The clamped ring of `row` where the semicycle's first row `first` logged it: it does not
/// move while it is clamped, so every row of a semicycle logs the same pose for it.
fn clamped_ring(
    ctx: &Context,
    first: &Row,
    row: &Row,
    note: &mut impl FnMut(&str, String, String),
) {
    let c = match row.input.moving {
        Ring::One => "ring2",
        Ring::Two => "ring1",
    };
    for (i, name) in ctx.names.iter().enumerate() {
        if name.starts_with(c) && !name.ends_with("_s_m") && row.cells[i] != first.cells[i] {
            note(
                name,
                cell(Some(row.cells[i])),
                format!(
                    "{} at line {}, the semicycle's first step (the clamped ring does not move)",
                    cell(Some(first.cells[i])),
                    first.line
                ),
            );
            return;
        }
    }
}

/// What the comparison needs beside the rows.
struct Context<'a> {
    names: &'a [String],
    rangers: &'a stewart_climb::Rangers,
    phi_q: Option<ConstraintFk>,
}

/// The logged values of the columns of [`checks`] (`None`: empty cell).
fn logged(ctx: &Context, row: &Row, checks: &[Check]) -> Vec<Option<f64>> {
    checks
        .iter()
        .map(|c| {
            let i = ctx.names.iter().position(|n| *n == c.field)?;
            Some(row.cells[i]).filter(|v| !v.is_nan())
        })
        .collect()
}

/// Per compared column the largest |logged − replayed| (∞ when one side is empty and the
/// other not), and the first step where a column exceeds its tolerance, the method, the
/// recovery or the plan differ, or the clamped ring moved.
fn compare(
    ctx: &Context,
    rows: &[Row],
    replayed: &[ReplayedStep],
) -> (Vec<Check>, Option<Difference>) {
    let mut checks = checks(ctx.names);
    let mut first: Option<Difference> = None;
    let mut start = 0;
    for (i, (row, r)) in rows.iter().zip(replayed).enumerate() {
        if row.semicycle != rows[start].semicycle {
            start = i;
        }
        let mut note = |field: &str, logged: String, other: String| {
            if first.is_none() {
                first = Some(Difference {
                    line: row.line,
                    semicycle: row.semicycle,
                    step: row.step,
                    field: field.to_string(),
                    logged,
                    other,
                });
            }
        };
        clamped_ring(ctx, &rows[start], row, &mut note);
        let (Some(step), Some(mut values)) = (r.step, replayed_values(r).map(|v| v.to_vec()))
        else {
            let why = r.refusal.map_or("", refusal_words);
            note(
                "step",
                "executed".into(),
                format!("replayed refused ({why})"),
            );
            checks.iter_mut().for_each(|c| c.max = f64::INFINITY);
            continue;
        };
        let method = super::tables::correction_name(step.correction.method);
        if method != row.correction {
            note(
                "correction",
                row.correction.into(),
                format!("replayed {method}"),
            );
        }
        if r.recovery != row.input.recovery {
            let name =
                |r: Option<&str>| r.unwrap_or("(empty: a step of the algorithm)").to_string();
            note(
                "recovery",
                name(row.input.recovery),
                format!("replayed {}", name(r.recovery)),
            );
        }
        values.extend(recomputed(ctx, row, r));
        let logged = logged(ctx, row, &checks);
        for (c, (a, b)) in checks.iter_mut().zip(logged.into_iter().zip(values)) {
            let diff = match (a, b) {
                (None, None) => 0.0,
                (Some(a), Some(b)) => (a - b).abs(),
                _ => f64::INFINITY,
            };
            c.max = c.max.max(diff);
            let tol = if c.relative {
                c.tol * b.map_or(1.0, f64::abs).max(1e-300)
            } else {
                c.tol
            };
            if diff > tol {
                let word = if FIELDS.iter().any(|(f, _)| *f == c.field) {
                    "replayed"
                } else {
                    "recomputed"
                };
                note(&c.field, cell(a), format!("{word} {}", cell(b)));
            }
        }
    }
    (checks, first)
}

struct Report<'a> {
    dir: &'a Path,
    scenario: &'a str,
    steps: usize,
    checks: &'a [Check],
    first: Option<&'a Difference>,
}

impl Report<'_> {
    fn json(&self) -> Value {
        let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
        let max: serde_json::Map<String, Value> = self
            .checks
            .iter()
            .map(|c| (c.field.clone(), finite(c.max)))
            .collect();
        let tol: serde_json::Map<String, Value> = self
            .checks
            .iter()
            .map(|c| {
                (
                    c.field.clone(),
                    json!({"tolerance": c.tol, "relative": c.relative, "why": c.why}),
                )
            })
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
                "compared_with": d.other,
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
                    "first difference at line {}, column {} (semicycle {}, step {})",
                    d.line, d.field, d.semicycle, d.step
                ),
            }
        );
        let _ = writeln!(s, "  column                max |difference|  within");
        for c in self.checks {
            let unit = if c.relative { " (relative)" } else { "" };
            let _ = writeln!(
                s,
                "  {:<20}  {:16.3e}  {:.1e}{unit}, {}",
                c.field, c.max, c.tol, c.why
            );
        }
        s
    }
}
