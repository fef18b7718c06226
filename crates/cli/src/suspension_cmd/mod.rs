//! `stewart suspension`: the receiver platform on the cable-suspended car in the wind.
//!
//! `stewart suspension [--scenario S.toml] [--controller C] [--seed N] [--duration S]
//! [--out DIR] [--json]` runs one controller; `stewart suspension compare [...]` runs them
//! all on the same wind and prints the RMS table of both platforms; `stewart suspension
//! envelope [...]` maps the receivers' RMS errors over wind speeds and sensor latencies.

mod envelope;
mod plots;
mod scenario_file;
mod series;

use crate::error::{CliError, CliResult};
use crate::output;
use crate::progress::{self, Count};
use indicatif::ProgressBar;
use rayon::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use stewart_suspension::build::{build, System};
use stewart_suspension::config::{CableModel, ControllerKind};
use stewart_suspension::sim::{simulate, Run, RunOptions};
use stewart_suspension::SuspensionError;

/// Options shared by a run and a comparison.
#[derive(clap::Args, Clone, Debug)]
pub struct CommonArgs {
    /// Scenario file or built-in name: `fast-feed` (the default), `fast-feed-tracking`
    /// (tracking a source), `fast-feed-chain` (recalibrated on moving cables).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Seed of the wind and the sensor noise (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Simulated time in seconds (default: the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Directory for summary.json, the time series and the plots.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as one JSON document on stdout.
    #[arg(long)]
    json: bool,
    /// Also compute the closed loop's dominant eigenvalue and delay margin (about ten
    /// 40 s noise-free runs per controller).
    #[arg(long)]
    stability: bool,
    /// Cable model: quasi-static (elastic catenaries) or chain (lumped masses that
    /// move; default: the scenario's `[cable_dynamics] model`).
    #[arg(long)]
    cables: Option<String>,
    /// Interior nodes per cable of the chain model (default: the scenario's).
    #[arg(long)]
    cable_nodes: Option<usize>,
}

/// Arguments of `stewart suspension`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SuspensionArgs {
    #[command(subcommand)]
    action: Option<Action>,
    #[command(flatten)]
    common: CommonArgs,
    /// Controller: none, pd, pd-predict, kalman or fused (default: the scenario's).
    #[arg(long)]
    controller: Option<String>,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// Run every controller on the same wind and print the RMS table of both platforms.
    Compare(CommonArgs),
    /// The receivers' RMS errors against the mean wind speed and the base sensor's
    /// latency (one run per pair, in parallel).
    Envelope(envelope::EnvelopeArgs),
}

/// Files a run writes (removed first so a failed run leaves nothing complete-looking).
const RUN_FILES: [&str; 4] = [
    "summary.json",
    "timeseries.csv",
    "displacement.svg",
    "spectrum.svg",
];
/// Files a comparison writes.
const COMPARE_FILES: [&str; 5] = [
    "summary.json",
    "compare.csv",
    "displacement.svg",
    "rms.svg",
    "spectrum.svg",
];

/// Runs `stewart suspension`.
pub fn run(args: &SuspensionArgs) -> CliResult {
    match &args.action {
        Some(Action::Compare(c)) => compare(c),
        Some(Action::Envelope(e)) => envelope::run(e),
        None => single(&args.common, args.controller.as_deref()),
    }
}

fn library_error(origin: &str, e: SuspensionError) -> CliError {
    match e {
        SuspensionError::Invalid { .. } | SuspensionError::Layout { .. } => {
            CliError::input(format!("{origin}: {e}"))
        }
        _ => CliError::compute(format!("{origin}: {e}")),
    }
}

/// Loads the scenario (the built-in one without a path) and applies `--duration`.
fn load_scenario(
    path: Option<&std::path::Path>,
    duration: Option<f64>,
) -> CliResult<scenario_file::Loaded> {
    let mut loaded = scenario_file::load(path)?;
    if let Some(d) = duration {
        stewart_suspension::params::DURATION
            .check_as("--duration", d)
            .map_err(|e| CliError::input(e.to_string()))?;
        loaded.set_duration(d)?;
    }
    Ok(loaded)
}

/// Loads, overrides and builds the scenario.
fn prepare(c: &CommonArgs) -> CliResult<(System, scenario_file::Loaded, RunOptionsBase)> {
    let mut loaded = load_scenario(c.scenario.as_deref(), c.duration)?;
    let seed = c.seed.unwrap_or(loaded.scenario.simulation.seed);
    loaded.scenario.simulation.seed = seed;
    if let Some(m) = &c.cables {
        loaded.scenario.cable_dynamics.model = match m.as_str() {
            "quasi-static" => CableModel::QuasiStatic,
            "chain" => CableModel::Chain,
            other => {
                return Err(CliError::input(format!(
                    "--cables = {other:?} must be quasi-static or chain"
                )))
            }
        };
    }
    if let Some(n) = c.cable_nodes {
        loaded.scenario.cable_dynamics.nodes = n;
        loaded
            .scenario
            .cable_dynamics
            .validate()
            .map_err(|e| CliError::input(format!("--cable-nodes: {e}")))?;
    }
    let sys = build(&loaded.scenario).map_err(|e| loaded.error("", e))?;
    let base = RunOptionsBase {
        duration: loaded.scenario.simulation.duration_s,
        seed,
    };
    Ok((sys, loaded, base))
}

struct RunOptionsBase {
    duration: f64,
    seed: u64,
}

fn parse_controller(name: &str) -> CliResult<ControllerKind> {
    ControllerKind::from_name(name).ok_or_else(|| {
        let all: Vec<&str> = ControllerKind::ALL.iter().map(|c| c.name()).collect();
        CliError::input(format!(
            "--controller = {name} is not one of {}",
            all.join(", ")
        ))
    })
}

fn run_one(
    sys: &System,
    kind: ControllerKind,
    base: &RunOptionsBase,
    pb: Option<&ProgressBar>,
) -> CliResult<Run> {
    run_raw(sys, kind, base, pb)
        .map_err(|e| library_error(&format!("controller {}", kind.name()), e))
}

fn run_raw(
    sys: &System,
    kind: ControllerKind,
    base: &RunOptionsBase,
    pb: Option<&ProgressBar>,
) -> Result<Run, SuspensionError> {
    let opts = RunOptions {
        controller: kind,
        duration: base.duration,
        seed: base.seed,
        settle: 0.0,
    };
    let mut last = 0u64;
    let mut tick = |f: f64| {
        if let Some(pb) = pb {
            let pos = (f * 100.0) as u64;
            if pos > last {
                pb.set_position(pos);
                last = pos;
            }
        }
    };
    simulate(sys, &opts, &mut tick)
}

/// Summary JSON of one run, with the scenario's modes.
fn summary_json(name: &str, sys: &System, run: &Run) -> serde_json::Value {
    stewart_suspension::summary::document(name, sys, run)
}

/// The modes of the cable model, one line of text.
fn modes_line(sys: &System) -> String {
    match &sys.chains {
        None => format!(
            "cables quasi-static; modes (legs locked) {} Hz\n",
            sys.modes
                .frequencies
                .iter()
                .map(|f| format!("{f:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Some(c) => {
            let cabin: Vec<String> = c
                .modes
                .frequencies
                .iter()
                .zip(&c.modes.cabin_share)
                .filter(|(_, s)| **s >= stewart_suspension::summary::CABIN_MODE_SHARE)
                .take(8)
                .map(|(f, s)| format!("{f:.3} ({:.0} %)", s * 100.0))
                .collect();
            format!(
                "cables chain ({} nodes each); lowest coupled mode {:.3} Hz; cabin-cable modes (car's share of the energy) {} Hz\n",
                sys.scenario.cable_dynamics.nodes,
                sys.lowest_frequency(),
                cabin.join(", ")
            )
        }
    }
}

fn single(c: &CommonArgs, controller: Option<&str>) -> CliResult {
    let (sys, loaded, base) = prepare(c)?;
    let kind = match controller {
        Some(n) => parse_controller(n)?,
        None => sys.scenario.control.controller,
    };
    let _lock = output::prepare_dir(c.out.as_deref(), &RUN_FILES)?;
    let pb = progress::bar(c.json, 100, kind.name(), Count::Percent);
    let run = run_one(&sys, kind, &base, pb.as_ref())?;
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let mut summary = summary_json(&loaded.name, &sys, &run);
    let stab = if c.stability {
        Some(
            stewart_suspension::stability::analyse(&sys, kind, true)
                .map_err(|e| library_error("stability analysis", e))?,
        )
    } else {
        None
    };
    if let (Some(s), Some(map)) = (&stab, summary.as_object_mut()) {
        map.insert("stability".into(), json!(s));
    }
    if let Some(d) = &c.out {
        output::write_atomic(
            &d.join("timeseries.csv"),
            series::csv(&run.records).as_bytes(),
        )?;
        plots::displacement(&d.join("displacement.svg"), &[(kind, &run)])?;
        plots::spectrum(&d.join("spectrum.svg"), &run, &sys)?;
        output::write_json(&d.join("summary.json"), &summary)?;
    }
    if c.json {
        output::print(&output::json_string(&summary)?)
    } else {
        let mut text = table(&loaded.name, &sys, &[&run]);
        text.push_str(&actuator_lines(&run));
        if let Some(s) = &stab {
            text.push_str(&stability_line(kind, s));
        }
        output::print(&text)
    }
}

fn compare(c: &CommonArgs) -> CliResult {
    let (sys, loaded, base) = prepare(c)?;
    let _lock = output::prepare_dir(c.out.as_deref(), &COMPARE_FILES)?;
    let pb = progress::bar(c.json, 100, "compare", Count::Percent);
    let kinds: Vec<ControllerKind> = ControllerKind::ALL
        .into_iter()
        .filter(|k| *k != ControllerKind::Fused || sys.scenario.sensor.imu.is_some())
        .collect();
    let results: Vec<(ControllerKind, Result<Run, SuspensionError>)> = kinds
        .par_iter()
        .map(|&k| {
            let bar = if k == ControllerKind::None {
                pb.as_ref()
            } else {
                None
            };
            (k, run_raw(&sys, k, &base, bar))
        })
        .collect();
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    // A controller whose run diverged is reported as such; any other failure stops.
    let mut pairs: Vec<(ControllerKind, Run)> = Vec::new();
    let mut diverged: Vec<(ControllerKind, String)> = Vec::new();
    for (k, r) in results {
        match r {
            Ok(run) => pairs.push((k, run)),
            Err(e @ SuspensionError::Diverged { .. }) => diverged.push((k, e.to_string())),
            Err(e) => return Err(library_error(&format!("controller {}", k.name()), e)),
        }
    }
    let stabilities: Vec<Option<stewart_suspension::stability::Stability>> = if c.stability {
        kinds
            .par_iter()
            .map(|&k| stewart_suspension::stability::analyse(&sys, k, true).ok())
            .collect()
    } else {
        vec![None; kinds.len()]
    };
    let stability_of = |k: ControllerKind| {
        kinds
            .iter()
            .position(|x| *x == k)
            .and_then(|i| stabilities[i])
    };
    let mut summaries: Vec<serde_json::Value> = pairs
        .iter()
        .map(|(k, r)| {
            let mut v = summary_json(&loaded.name, &sys, r);
            if let (Some(s), Some(map)) = (stability_of(*k), v.as_object_mut()) {
                map.insert("stability".into(), json!(s));
            }
            v
        })
        .collect();
    for (k, why) in &diverged {
        let mut v = json!({"controller": k.name(), "diverged": why, "meets_spec": false});
        if let (Some(s), Some(map)) = (stability_of(*k), v.as_object_mut()) {
            map.insert("stability".into(), json!(s));
        }
        summaries.push(v);
    }
    let doc = json!({
        "scenario": loaded.name,
        "seed": base.seed,
        "duration_s": pairs.first().map(|(_, r)| r.summary.duration_s).unwrap_or(0.0),
        "lowest_natural_frequency_hz": sys.lowest_frequency(),
        "modes": stewart_suspension::summary::modes(&sys),
        "controllers": summaries,
    });
    let runs: Vec<Run> = pairs.iter().map(|(_, r)| r.clone()).collect();
    if let Some(d) = &c.out {
        output::write_atomic(
            &d.join("compare.csv"),
            series::compare_csv(&runs).as_bytes(),
        )?;
        let refs: Vec<(ControllerKind, &Run)> = pairs.iter().map(|(k, r)| (*k, r)).collect();
        plots::displacement(&d.join("displacement.svg"), &refs)?;
        plots::rms_bars(&d.join("rms.svg"), &refs)?;
        if let Some((_, free)) = refs.iter().find(|(k, _)| *k == ControllerKind::None) {
            plots::spectrum(&d.join("spectrum.svg"), free, &sys)?;
        }
        output::write_json(&d.join("summary.json"), &doc)?;
    }
    if c.json {
        output::print(&output::json_string(&doc)?)?;
    } else {
        let refs: Vec<&Run> = runs.iter().collect();
        let mut text = table(&loaded.name, &sys, &refs);
        for (k, why) in &diverged {
            text.push_str(&format!("{:<11} diverged: {why}\n", k.name()));
        }
        for k in &kinds {
            if let Some(s) = stability_of(*k) {
                text.push_str(&stability_line(*k, &s));
            }
        }
        output::print(&text)?;
    }
    if diverged.is_empty() {
        Ok(())
    } else {
        let names: Vec<String> = diverged
            .iter()
            .map(|(k, why)| format!("{}: {why}", k.name()))
            .collect();
        Err(CliError::compute(format!(
            "{} of {} controllers diverged ({})",
            diverged.len(),
            kinds.len(),
            names.join("; ")
        )))
    }
}

/// One line of the stability analysis.
fn stability_line(kind: ControllerKind, s: &stewart_suspension::stability::Stability) -> String {
    let margin = match (s.delay_margin_s, s.unstable_delay_s) {
        (Some(m), Some(u)) => format!("delay margin {:.3} s (unstable at {:.3} s)", m, u),
        (Some(m), None) => format!("delay margin at least {m:.3} s"),
        _ => "no delay margin".to_string(),
    };
    format!(
        "stability of {}: largest closed-loop eigenvalue modulus {:.6} per period (growth {:+.4} 1/s), {}; {}\n",
        kind.name(),
        s.spectral_radius,
        s.growth_rate_per_s,
        if s.stable { "stable" } else { "UNSTABLE" },
        margin
    )
}

/// Per-leg actuator figures of a run, as text.
fn actuator_lines(run: &Run) -> String {
    use std::fmt::Write;
    let s = &run.summary;
    let mut out = String::new();
    if let Some(t) = &s.tracking {
        let _ = writeln!(
            out,
            "tracking a source at the sidereal rate: the sky turned {:.3} deg, the receivers' target moved {:.3} m along the focal surface at up to {:.1} mm/s; winches up to {:.3} m of travel at up to {:.1} mm/s, {:.1} kJ of work",
            t.angle_deg,
            t.target_distance_m,
            t.target_speed_m_s * 1e3,
            t.max_winch_travel_m,
            t.max_winch_speed_m_s * 1e3,
            t.winch_work_j / 1e3
        );
    }
    let w = &s.workspace;
    let _ = writeln!(
        out,
        "receiver poses that cancel the car's motion: {} the workspace over {} periods; stroke margin {:.3} m, joint-angle margin {:.1} deg, condition number up to {:.2} (nearest limit: {} at t = {:.1} s)",
        if w.inside { "inside" } else { "OUTSIDE" },
        w.samples,
        w.min_stroke_margin_m,
        w.min_joint_angle_margin_deg,
        w.max_condition_number,
        w.binding,
        w.worst_time_s
    );
    if s.legs.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "actuators: {:.1} kJ delivered, {} force-saturated and {} speed-limited periods",
        s.actuator_energy_j / 1e3,
        s.force_saturation_steps,
        s.speed_saturation_steps
    );
    let _ = writeln!(
        out,
        "{:<4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "leg",
        "peak kN",
        "push kN",
        "pull kN",
        "rms kN",
        "peak m/s",
        "rms m/s",
        "peak kW",
        "energy kJ"
    );
    for (i, l) in s.legs.iter().enumerate() {
        let _ = writeln!(
            out,
            "{:<4} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.3} {:>10.3} {:>10.2} {:>10.2}",
            i + 1,
            l.peak_force_n / 1e3,
            l.peak_push_n / 1e3,
            l.peak_pull_n / 1e3,
            l.rms_force_n / 1e3,
            l.peak_speed_m_s,
            l.rms_speed_m_s,
            l.peak_power_w / 1e3,
            l.energy_j / 1e3
        );
    }
    out
}

/// The RMS table of `runs`, as text.
fn table(name: &str, sys: &System, runs: &[&Run]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let first = runs.first().map(|r| &r.summary);
    let _ = writeln!(
        out,
        "scenario {name}: {} s, seed {}, lowest natural frequency {:.3} Hz",
        stewart_kinematics::fmt::number(first.map(|s| s.duration_s).unwrap_or(0.0)),
        first.map(|s| s.seed).unwrap_or(0),
        sys.lowest_frequency()
    );
    out.push_str(&modes_line(sys));
    let _ = writeln!(
        out,
        "{:<11} {:>10} {:>10} {:>10} {:>10} | {:>11} {:>11} {:>11} {:>11} | {:>5} {:>11} {:>9}",
        "controller",
        "base rms",
        "base rms",
        "base peak",
        "base peak",
        "recv rms",
        "recv rms",
        "recv peak",
        "recv peak",
        "spec",
        "min cable",
        "stroke"
    );
    let _ = writeln!(
        out,
        "{:<11} {:>10} {:>10} {:>10} {:>10} | {:>11} {:>11} {:>11} {:>11} | {:>5} {:>11} {:>9}",
        "", "m", "deg", "m", "deg", "mm", "deg", "mm", "deg", "", "kN", "m"
    );
    for r in runs {
        let s = &r.summary;
        let _ = writeln!(
        out,
            "{:<11} {:>10.4} {:>10.3} {:>10.4} {:>10.3} | {:>11.3} {:>11.4} {:>11.3} {:>11.4} | {:>5} {:>11.1} {:>9.3}",
            s.controller,
            s.base.rms_position_m,
            s.base.rms_orientation_deg,
            s.base.peak_position_m,
            s.base.peak_orientation_deg,
            s.platform.rms_position_error_m * 1e3,
            s.platform.rms_orientation_error_deg,
            s.platform.peak_position_error_m * 1e3,
            s.platform.peak_orientation_error_deg,
            if s.meets_spec { "yes" } else { "no" },
            s.min_cable_tension_n / 1e3,
            s.max_leg_stroke_used_m,
        );
    }
    out
}
