//! `stewart climb`: the climbing parallel robot on a structure it does not know.
//!
//! `stewart climb [--scenario S] [--structure T.toml] [--seed N] [--fk newton|constraints]
//! [--predictor axis|paper] [--out DIR] [--json]` climbs one structure (the built-in `palm`
//! by default); `stewart climb sweep [...]` climbs many random palms in parallel;
//! `stewart climb envelope [...]` finds the diameters, bend radii and leans the robot climbs;
//! `stewart climb replay DIR` re-runs a run's correction and prediction from its files.

mod envelope;
mod plots;
mod replay;
mod robot;
mod scenario;
mod serve;
mod sweep;
mod tables;
mod wire;

use crate::error::{CliError, CliResult};
use crate::output;
use crate::progress::{self, Count};
use std::path::PathBuf;
use stewart_climb::climb_with_progress;

/// The declared ranges of `climb robot`'s injected faults.
pub use robot::fault_params::ALL as FAULT_PARAMS;

/// Arguments of `stewart climb`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ClimbArgs {
    #[command(subcommand)]
    action: Option<Action>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(clap::Subcommand, Debug)]
enum Action {
    /// Climb many random palms of the envelope in parallel; report the success rate and the
    /// worst figures.
    Sweep(sweep::SweepArgs),
    /// Find the climber's envelope by bisection: the thinnest and thickest trunk, the
    /// smallest bend radius and the largest lean it climbs, against the design envelope.
    Envelope(envelope::EnvelopeArgs),
    /// The on-line controller: serve robots speaking docs/protocol.md, one at a time.
    Serve(serve::ServeArgs),
    /// A simulated robot speaking docs/protocol.md to a controller; writes the same files as
    /// `stewart climb --out DIR`.
    Robot(Box<robot::RobotArgs>),
    /// Re-run the correction (seed eq. 5) and the prediction (eqs. 6–8) of a
    /// `stewart climb --out DIR` run from its logged readings and compare with its poses.csv.
    Replay(replay::ReplayArgs),
}

/// Options of a single climb.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// Scenario file, or the name of a built-in one (palm, pipe, elbow, helix, random-palm);
    /// default: palm.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Structure file (TOML) replacing the scenario's structure.
    #[arg(long)]
    structure: Option<PathBuf>,
    /// Seed of the sensor and encoder noise (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Forward kinematics used by the planner: newton or constraints (default: the scenario's).
    #[arg(long)]
    fk: Option<String>,
    /// Prediction of the next pose: axis or paper (default: the scenario's).
    #[arg(long)]
    predictor: Option<String>,
    /// Directory for summary.json, commands.csv, poses.csv, log.txt and the plots.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

/// Files a climb writes (removed first so a failed run leaves nothing complete-looking).
const FILES: [&str; 11] = [
    "summary.json",
    "commands.csv",
    "poses.csv",
    "forces.csv",
    "log.txt",
    "path.svg",
    "legs.svg",
    "centering.svg",
    "forces.svg",
    "sensing.svg",
    "prediction.svg",
];

/// Runs `stewart climb`.
pub fn run(args: &ClimbArgs) -> CliResult {
    match &args.action {
        Some(Action::Sweep(s)) => sweep::run(s),
        Some(Action::Envelope(e)) => envelope::run(e),
        Some(Action::Serve(s)) => serve::run(s),
        Some(Action::Robot(r)) => robot::run(r),
        Some(Action::Replay(r)) => replay::run(r),
        None => single(&args.run),
    }
}

/// The scenario of a run's options, with `--structure`, `--seed`, `--fk` and
/// `--predictor` applied, and its structure checked.
fn load_run(a: &RunArgs) -> CliResult<(scenario::Loaded, stewart_climb::structure::Structure)> {
    let mut loaded = scenario::load(a.scenario.as_deref())?;
    if let Some(p) = &a.structure {
        loaded.structure = scenario::load_structure(p)?;
        loaded.structure_origin = p.display().to_string();
    }
    if let Some(seed) = a.seed {
        loaded.config.seed = seed;
    }
    if let Some(f) = &a.fk {
        loaded.config.fk = scenario::parse_fk(f)
            .ok_or_else(|| CliError::input(format!("--fk = {f} must be newton or constraints")))?;
    }
    if let Some(p) = &a.predictor {
        loaded.config.predictor = scenario::parse_predictor(p)
            .ok_or_else(|| CliError::input(format!("--predictor = {p} must be axis or paper")))?;
    }
    let structure = scenario::checked_structure(&loaded)?;
    Ok((loaded, structure))
}

/// A library error of a climb: an installation that fails is a computation that could
/// not succeed, anything else bad input.
fn climb_error(loaded: &scenario::Loaded, e: stewart_climb::ClimbError) -> CliError {
    match e {
        stewart_climb::ClimbError::Installation(_) => {
            CliError::compute(format!("{}: {e}", loaded.structure_origin))
        }
        _ => loaded.error(e),
    }
}

fn single(a: &RunArgs) -> CliResult {
    let (loaded, structure) = load_run(a)?;
    let _lock = output::prepare_dir(a.out.as_deref(), &FILES)?;
    let pb = progress::bar(a.json, 100, &format!("climb {}", loaded.name), Count::OutOf);
    let mut last = 0;
    let mut tick = |f: f64| {
        if let Some(pb) = &pb {
            let pos = (f * 100.0) as u64;
            if pos > last {
                pb.set_position(pos);
                last = pos;
            }
        }
    };
    let run = climb_with_progress(&structure, &loaded.robot, &loaded.config, &mut tick)
        .map_err(|e| climb_error(&loaded, e))?;
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    finish(a, &loaded, &structure, &run)
}

/// Writes a climb's files (with `--out`) and prints its summary.
fn finish(
    a: &RunArgs,
    loaded: &scenario::Loaded,
    structure: &stewart_climb::structure::Structure,
    run: &stewart_climb::ClimbRun,
) -> CliResult {
    let mut summary = tables::summary_json(&run.summary);
    if let Some(m) = summary.as_object_mut() {
        m.insert("scenario".into(), loaded.name.clone().into());
        m.insert("seed".into(), loaded.config.seed.into());
        m.insert(
            "fk".into(),
            format!("{:?}", loaded.config.fk).to_lowercase().into(),
        );
        m.insert(
            "predictor".into(),
            format!("{:?}", loaded.config.predictor)
                .to_lowercase()
                .into(),
        );
    }
    if let Some(d) = &a.out {
        output::write_atomic(
            &d.join("commands.csv"),
            tables::commands_csv(&run.commands, &run.poses).as_bytes(),
        )?;
        output::write_atomic(
            &d.join("poses.csv"),
            tables::poses_csv(&run.poses, &loaded.robot.rangers).as_bytes(),
        )?;
        output::write_atomic(
            &d.join("forces.csv"),
            tables::forces_csv(&run.forces).as_bytes(),
        )?;
        output::write_atomic(&d.join("log.txt"), tables::log_text(run).as_bytes())?;
        plots::path(&d.join("path.svg"), structure, run)?;
        plots::legs(&d.join("legs.svg"), &loaded.robot, run)?;
        plots::centering(&d.join("centering.svg"), run)?;
        plots::forces(&d.join("forces.svg"), run)?;
        plots::sensing(&d.join("sensing.svg"), &loaded.robot, run)?;
        plots::prediction(&d.join("prediction.svg"), structure, run)?;
        output::write_json(&d.join("summary.json"), &summary)?;
    }
    if a.json {
        output::print(&output::json_string(&summary)?)?;
    } else {
        output::print(&summary_text(&loaded.name, &run.summary))?;
    }
    short_of_goal(&loaded.name, &run.summary)
}

/// A mission that stopped short of its goal is a run that failed (exit code 1), its
/// files and summary written all the same.
fn short_of_goal(name: &str, s: &stewart_climb::Summary) -> CliResult {
    if s.stop_reason.is_goal() {
        return Ok(());
    }
    Err(CliError::compute(format!(
        "climb {name} stopped short of its goal: {} after {:.3} m of {:.3} m",
        s.stop_reason.as_str(),
        s.climbed_length_m,
        s.structure_length_m
    )))
}

fn summary_text(name: &str, s: &stewart_climb::Summary) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(out, "climb {name}: {}", s.stop_reason.as_str());
    let _ = writeln!(
        out,
        "  climbed {:.3} m of {:.3} m (reached top: {}) in {} semicycles, {} steps",
        s.climbed_length_m,
        s.structure_length_m,
        if s.reached_top { "yes" } else { "no" },
        s.semicycles,
        s.steps
    );
    let _ = writeln!(
        out,
        "  duration {:.1} s, mean speed {:.3} m/min",
        s.duration_s, s.mean_speed_m_per_min
    );
    let _ = writeln!(
        out,
        "  centring error: max {:.2} mm, RMS {:.2} mm (at clamping: max {:.2} mm)",
        s.max_centering_error_m * 1e3,
        s.rms_centering_error_m * 1e3,
        s.max_clamp_centering_error_m * 1e3
    );
    let _ = writeln!(
        out,
        "  clearance: rings {:.1} mm, legs {:.1} mm; largest ring tilt {:.2} deg",
        s.min_clearance_m * 1e3,
        s.min_leg_clearance_m * 1e3,
        s.max_tilt_deg
    );
    let _ = writeln!(
        out,
        "  stroke violations {}, singular configurations {}, FK failures {}, worst condition number {:.2}",
        s.stroke_violations, s.singular_configurations, s.fk_failures, s.max_condition_number
    );
    let _ = writeln!(
        out,
        "  legs lean up to {:.1} deg at the universal joints, {:.1} deg at the spherical joints; joint-range violations {}",
        s.max_universal_joint_angle_deg, s.max_spherical_joint_angle_deg, s.joint_limit_violations
    );
    let _ = writeln!(
        out,
        "  lost echoes {}, corrections with fewer than three echoes {}",
        s.lost_echoes, s.correction_fallbacks
    );
    let z = &s.sizing;
    let _ = writeln!(
        out,
        "  sizing (robot weight {:.0} N): clamp normal force {:.0} N at friction {}; both clamped, legs up to {:.0} N",
        z.robot_weight_n, z.peak_clamp_normal_force_n, z.clamp_friction, z.peak_both_clamped_force_n
    );
    let _ = writeln!(
        out,
        "    leg  peak force N  tension N  compression N  speed mm/s  power W"
    );
    for (i, l) in z.legs.iter().enumerate() {
        let _ = writeln!(
            out,
            "    {:3}  {:12.1}  {:9.1}  {:13.1}  {:10.1}  {:7.2}",
            i + 1,
            l.peak_force_n,
            l.peak_tension_n,
            l.peak_compression_n,
            l.peak_speed_m_per_s * 1e3,
            l.peak_power_w
        );
    }
    out
}
