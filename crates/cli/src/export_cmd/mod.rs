//! `stewart export mjcf`: the robot as a MuJoCo model, and our reference numbers for a
//! cross-check against MuJoCo.

mod scenario;

use crate::error::{CliError, CliResult};
use crate::geometry_file::load_geometry;
use crate::output::{self, write_atomic, write_json};
use clap::ValueEnum;
use std::path::{Path, PathBuf};
use stewart_mjcf::{
    reference, to_mjcf, Actuators, MjcfError, MjcfOptions, Model, ReferenceOptions,
    DEFAULT_TIMESTEP,
};

/// Arguments of `stewart export`.
#[derive(clap::Args)]
pub struct ExportArgs {
    #[command(subcommand)]
    format: ExportFormat,
}

#[derive(clap::Subcommand)]
enum ExportFormat {
    /// A MuJoCo (MJCF) model: legs as a cylinder on two hinges and a rod on a slide, ring 2
    /// free, the loops closed by `equality connect`.
    Mjcf(MjcfArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum ActuatorKind {
    /// Position servos on the slides (ctrl = leg length, m).
    Position,
    /// Force actuators on the slides (ctrl = leg force, N).
    Force,
}

#[derive(Clone, Copy, ValueEnum)]
enum BaseKind {
    /// Ring 1 welded to the world.
    Fixed,
    /// Ring 1 free, hung from nine linear springs.
    Springs,
}

/// Arguments of `stewart export mjcf`.
#[derive(clap::Args)]
struct MjcfArgs {
    /// Geometry file (TOML); the built-in climbing robot with the default masses when
    /// neither this nor --scenario is given.
    #[arg(long, conflicts_with = "scenario")]
    geometry: Option<PathBuf>,
    /// Scenario file (TOML) or built-in scenario name (fast-feed, fast-feed-tracking,
    /// fast-feed-chain): the geometry under
    /// `[robot]`, masses from `[platform]`, `[legs]`, `[car]` and `[mount]`, gravity from
    /// `[environment]`.
    #[arg(long)]
    scenario: Option<String>,
    /// Write the model to this file instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Actuators on the slides.
    #[arg(long, value_enum, default_value = "position")]
    actuators: ActuatorKind,
    /// Position servo stiffness, N/m (default: a 20 Hz servo for the moving mass).
    #[arg(long, allow_hyphen_values = true)]
    kp: Option<f64>,
    /// Position servo damping, N·s/m (default: critical damping with the default kp).
    #[arg(long, allow_hyphen_values = true)]
    kv: Option<f64>,
    /// How ring 1 is held.
    #[arg(long, value_enum, default_value = "fixed")]
    base: BaseKind,
    /// Integration time step of the model, s.
    #[arg(long, default_value_t = DEFAULT_TIMESTEP, allow_hyphen_values = true)]
    timestep: f64,
    /// Also write our reference numbers (IK, accelerations, trajectories on both bases)
    /// for a cross-check to this JSON file.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Seed of the reference cases.
    #[arg(long, default_value_t = ReferenceOptions::default().seed, requires = "reference")]
    seed: u64,
    /// Number of reference poses (kinematics).
    #[arg(long, default_value_t = ReferenceOptions::default().poses, requires = "reference")]
    poses: usize,
    /// Number of reference states per base (accelerations).
    #[arg(long, default_value_t = ReferenceOptions::default().states, requires = "reference")]
    states: usize,
    /// Length of the reference trajectories, s.
    #[arg(long, default_value_t = ReferenceOptions::default().duration, allow_hyphen_values = true, requires = "reference")]
    duration: f64,
}

/// Runs `stewart export`.
pub fn run(args: &ExportArgs) -> CliResult {
    match &args.format {
        ExportFormat::Mjcf(a) => run_mjcf(a),
    }
}

fn run_mjcf(args: &MjcfArgs) -> CliResult {
    if let (Some(out), Some(reference)) = (&args.out, &args.reference) {
        output::check_distinct(&[("--out", out), ("--reference", reference)])?;
    }
    let (model, origin) = load_model(args)?;
    let model = match args.base {
        BaseKind::Fixed => model,
        BaseKind::Springs => model.on_default_springs().map_err(|e| input(&origin, e))?,
    };
    let actuators = actuators(args, &model)?;
    let options = MjcfOptions {
        name: "stewart".to_string(),
        actuators,
        timestep: args.timestep,
    };
    // The options' fields are named as the command line spells them (`--timestep`).
    let xml = to_mjcf(&model, &options).map_err(|e| CliError::input(format!("--{e}")))?;
    if let Some(path) = &args.reference {
        write_reference(args, &model, path)?;
    }
    match &args.out {
        Some(path) => write_atomic(path, xml.as_bytes()),
        None => output::print(&xml),
    }
}

fn input(origin: &str, e: MjcfError) -> CliError {
    CliError::input(format!("{origin}: {e}"))
}

/// The model of --geometry or --scenario (or the built-in robot), and its origin's name.
fn load_model(args: &MjcfArgs) -> CliResult<(Model, String)> {
    match &args.scenario {
        Some(s) => scenario::load(s),
        None => {
            let geometry = load_geometry(args.geometry.as_deref())?;
            let origin = match &args.geometry {
                Some(p) => p.display().to_string(),
                None => "built-in robot".to_string(),
            };
            let model = stewart_formats::export::from_geometry(geometry, &origin)
                .map_err(crate::files::input)?;
            Ok((model, origin))
        }
    }
}

fn actuators(args: &MjcfArgs, model: &Model) -> CliResult<Actuators> {
    match args.actuators {
        ActuatorKind::Force => {
            if args.kp.is_some() || args.kv.is_some() {
                return Err(CliError::input(
                    "--kp and --kv apply to --actuators position only",
                ));
            }
            Ok(Actuators::Force)
        }
        ActuatorKind::Position => {
            let Actuators::Position { kp, kv } = Actuators::default_position(model) else {
                unreachable!("default_position returns position servos")
            };
            let kp = args.kp.unwrap_or(kp);
            let kv = args.kv.unwrap_or(kv);
            declared(stewart_mjcf::KP.named("--kp"), kp)?;
            declared(stewart_mjcf::KV.named("--kv"), kv)?;
            Ok(Actuators::Position { kp, kv })
        }
    }
}

/// `value` within its declared range, the error naming the option.
fn declared(p: stewart_kinematics::param::Param, value: f64) -> CliResult {
    p.check(value)
        .map(|_| ())
        .map_err(|e| CliError::input(e.to_string()))
}

/// Largest number of reference poses or states.
const MAX_CASES: usize = 1000;
/// Longest reference trajectory, s.
const MAX_DURATION: f64 = 10.0;

fn write_reference(args: &MjcfArgs, model: &Model, path: &Path) -> CliResult {
    declared(
        stewart_kinematics::param::Param::above(
            "--duration",
            "s",
            0.0,
            MAX_DURATION,
            "a reference trajectory",
        ),
        args.duration,
    )?;
    for (option, n) in [("--poses", args.poses), ("--states", args.states)] {
        if n > MAX_CASES {
            return Err(CliError::input(format!(
                "{option} = {n} must be at most {MAX_CASES}"
            )));
        }
    }
    declared(stewart_mjcf::TIMESTEP.named("--timestep"), args.timestep)?;
    let options = ReferenceOptions {
        seed: args.seed,
        poses: args.poses,
        states: args.states,
        duration: args.duration,
        ..ReferenceOptions::default()
    };
    let r = reference(model, &options)
        .map_err(|e| CliError::compute(format!("reference numbers: {e}")))?;
    write_json(path, &r)
}
