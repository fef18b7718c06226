//! `stewart fk`: the pose of ring 2 from six leg lengths, one solve or a CSV batch.

mod batch;

use crate::error::{CliError, CliResult};
use crate::geometry_file::{load_geometry, parse_lengths, parse_pose};
use crate::output::json_string;
use serde::Serialize;
use std::path::PathBuf;
use stewart_kinematics::fmt::number;
use stewart_kinematics::{assembly, conditioning, fk, pose, Geometry, Isometry3};

/// Forward-kinematics formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Fast 6-DOF Newton–Raphson on SO(3).
    Newton,
    /// The seed's 49 constraint equations over 7 bodies (eq. 4).
    Constraints,
    /// Every real assembly mode.
    All,
}

/// Arguments of `stewart fk`.
#[derive(clap::Args)]
pub struct FkArgs {
    /// Geometry file (TOML); the built-in climbing robot when left out.
    #[arg(long)]
    geometry: Option<PathBuf>,
    /// Leg lengths l1,...,l6 in metres.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "batch")]
    lengths: Option<String>,
    /// Initial guess x,y,z,roll,pitch,yaw (m, degrees); the home pose when left out.
    #[arg(long, allow_hyphen_values = true)]
    guess: Option<String>,
    /// Formulation.
    #[arg(long, value_enum, default_value_t = Method::Newton)]
    method: Method,
    /// With --method all: also report the complex (non-real) solutions.
    #[arg(long)]
    complex: bool,
    /// Many solves: a CSV table (columns l1..l6, optionally followed by a guess
    /// x,y,z,roll,pitch,yaw) or a .npy array of 6 or 12 columns; `-` reads standard input.
    #[arg(long)]
    batch: Option<PathBuf>,
    /// With --batch: write the poses to this file instead of stdout (.npy: a float64
    /// array, else CSV).
    #[arg(long)]
    out: Option<PathBuf>,
    /// With --batch: worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

/// Refuses lengths outside the geometry's actuator limits (the contract: when limits are
/// given, they are checked).
fn check_limits(g: &Geometry, lengths: &[f64; 6]) -> Result<(), String> {
    if let Some(lim) = g.limits() {
        if let Some((i, l)) = lengths.iter().enumerate().find(|(_, l)| !lim.contains(**l)) {
            return Err(format!(
                "l{} = {} m is outside the actuator limits [{}, {}] m",
                i + 1,
                number(*l),
                lim.min,
                lim.max
            ));
        }
    }
    Ok(())
}

/// One pose in the contract's JSON form.
#[derive(Serialize)]
pub struct PoseJson {
    position: [f64; 3],
    quaternion: [f64; 4],
    rotation: [[f64; 3]; 3],
    residual: f64,
    iterations: usize,
    xyz_rpy_deg: [f64; 6],
    condition_number: f64,
}

impl PoseJson {
    fn new(g: &Geometry, p: &Isometry3<f64>, residual: f64, iterations: usize) -> Self {
        let t = p.translation.vector;
        let r = p.rotation.to_rotation_matrix();
        PoseJson {
            position: [t.x, t.y, t.z],
            quaternion: pose::euler_parameters(&p.rotation),
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
            residual,
            iterations,
            xyz_rpy_deg: pose::to_xyz_rpy_deg(p),
            condition_number: conditioning(g, p).condition_number,
        }
    }
}

/// A complex (non-real) assembly mode: position and quaternion as `[re, im]` pairs.
#[derive(Serialize)]
pub struct ComplexJson {
    position: [[f64; 2]; 3],
    quaternion: [[f64; 2]; 4],
    residual: f64,
}

#[derive(Serialize)]
struct FkOutput {
    method: Method,
    solutions: Vec<PoseJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    finite_solutions: Option<usize>,
    /// `--method all`: how the homotopy's paths ended besides the finite solutions, and
    /// how many runs (with different `γ`) it took.
    #[serde(skip_serializing_if = "Option::is_none")]
    paths_diverged: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    paths_failed: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    homotopy_runs: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    complex_solutions: Option<Vec<ComplexJson>>,
    /// `--method all`: the indices of the modes with every leg between the rings (each
    /// leaves ring 1 on the side of its normal and meets ring 2 from the other side, all
    /// joint angles below 90°): the modes a robot assembled above its base can be in.
    #[serde(skip_serializing_if = "Option::is_none")]
    between_rings: Option<Vec<usize>>,
}

/// Whether every leg of `pose` lies between the rings (all joint angles below 90°).
fn legs_between_rings(g: &Geometry, pose: &Isometry3<f64>) -> bool {
    let a = stewart_kinematics::joint_angles(g, pose);
    let right = std::f64::consts::FRAC_PI_2;
    a.universal.iter().chain(&a.spherical).all(|&x| x < right)
}

impl Method {
    /// The name as the option spells it (`newton`, `constraints`, `all`).
    fn name(self) -> &'static str {
        match self {
            Method::Newton => "newton",
            Method::Constraints => "constraints",
            Method::All => "all",
        }
    }
}

/// Runs `stewart fk`.
pub fn run(args: &FkArgs) -> CliResult {
    let g = load_geometry(args.geometry.as_deref())?;
    if let Some(batch) = &args.batch {
        return batch::run(args, &g, batch);
    }
    for (given, name) in [
        (args.out.is_some(), "--out"),
        (args.threads.is_some(), "--threads"),
    ] {
        if given {
            return Err(CliError::input(format!(
                "{name} goes with --batch FILE (a single solve prints its pose)"
            )));
        }
    }
    let Some(text) = &args.lengths else {
        return Err(CliError::input(
            "give --lengths l1,...,l6 or --batch FILE.csv",
        ));
    };
    let lengths = parse_lengths(text, "--lengths")?;
    check_limits(&g, &lengths).map_err(|e| CliError::input(format!("--lengths: {e}")))?;
    if args.complex && args.method != Method::All {
        return Err(CliError::input("--complex goes with --method all"));
    }
    let guess = match &args.guess {
        Some(s) => pose::from_xyz_rpy_deg(parse_pose(s, "--guess")?),
        None => g.home_pose(),
    };
    let out = solve(&g, &lengths, &guess, args.method, args.complex)?;
    if args.json {
        return crate::output::print(&json_string(&out)?);
    }
    use std::fmt::Write;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "method: {}, {} solution(s)",
        args.method.name(),
        out.solutions.len()
    );
    if let (Some(finite), Some(diverged), Some(failed), Some(runs)) = (
        out.finite_solutions,
        out.paths_diverged,
        out.paths_failed,
        out.homotopy_runs,
    ) {
        let _ = writeln!(
            text,
            "{finite} finite solutions (real and complex, at most 40); {diverged} of the last run's 40 paths went to infinity; {failed} paths failed over {runs} homotopy run(s)"
        );
    }
    for (k, s) in out.solutions.iter().enumerate() {
        let v = s.xyz_rpy_deg;
        let between = match &out.between_rings {
            Some(b) if b.contains(&k) => {
                " (legs between the rings: a robot assembled above its base)"
            }
            _ => "",
        };
        let _ = writeln!(
            text,
            "#{k}: position [{:.9}, {:.9}, {:.9}] m, roll/pitch/yaw [{:.7}, {:.7}, {:.7}] deg, residual {:.1e} m, {} iterations, condition {:.1}{between}",
            v[0], v[1], v[2], v[3], v[4], v[5], s.residual, s.iterations, s.condition_number
        );
    }
    crate::output::print(&text)
}

fn solve(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
    method: Method,
    complex: bool,
) -> CliResult<FkOutput> {
    let opts = fk::NewtonOptions::default();
    let one = |s: fk::FkSolution| FkOutput {
        method,
        solutions: vec![PoseJson::new(g, &s.pose, s.residual, s.iterations)],
        finite_solutions: None,
        paths_diverged: None,
        paths_failed: None,
        homotopy_runs: None,
        complex_solutions: None,
        between_rings: None,
    };
    let fail =
        |e: fk::FkError| CliError::compute(format!("forward kinematics ({}): {e}", method.name()));
    match method {
        Method::Newton => fk::newton(g, lengths, guess, &opts).map(one).map_err(fail),
        Method::Constraints => fk::constraints(g, lengths, guess, &opts)
            .map(one)
            .map_err(fail),
        Method::All => {
            let o = assembly::AllOptions {
                include_complex: complex,
                ..Default::default()
            };
            let all = assembly::solve_all(g.base(), g.platform(), lengths, &o)
                .map_err(|e| CliError::compute(format!("forward kinematics (all): {e}")))?;
            if all.real.is_empty() {
                let why = if all.paths_failed > 0 {
                    format!(
                        "{} homotopy paths failed, as they can where several modes meet in one singular pose (a solution of high multiplicity, which the method does not resolve)",
                        all.paths_failed
                    )
                } else {
                    "the lengths are unreachable".to_string()
                };
                return Err(CliError::compute(format!(
                    "forward kinematics (all): no real assembly mode ({} finite solutions, none real): {why}",
                    all.finite_solutions
                )));
            }
            let pair = |c: num_complex::Complex64| [c.re, c.im];
            Ok(FkOutput {
                method,
                solutions: all
                    .real
                    .iter()
                    .map(|m| PoseJson::new(g, &m.pose, m.residual, m.iterations))
                    .collect(),
                finite_solutions: Some(all.finite_solutions),
                paths_diverged: Some(all.paths_diverged),
                paths_failed: Some(all.paths_failed),
                homotopy_runs: Some(all.attempts),
                complex_solutions: complex.then(|| {
                    all.complex
                        .iter()
                        .map(|c| {
                            let t = c.translation();
                            ComplexJson {
                                position: t.map(pair),
                                quaternion: c.e.map(pair),
                                residual: c.residual,
                            }
                        })
                        .collect()
                }),
                between_rings: Some(
                    (0..all.real.len())
                        .filter(|&k| legs_between_rings(g, &all.real[k].pose))
                        .collect(),
                ),
            })
        }
    }
}
