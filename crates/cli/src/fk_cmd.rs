//! `stewart fk`: the pose of ring 2 from six leg lengths, one solve or a CSV batch.

use crate::error::{CliError, CliResult};
use crate::files::read_text;
use crate::geometry_file::{load_geometry, parse_numbers};
use crate::output::{json_string, write_atomic};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;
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
    /// CSV of many solves: columns l1..l6, optionally followed by a guess x,y,z,roll,pitch,yaw.
    #[arg(long)]
    batch: Option<PathBuf>,
    /// With --batch: write the poses to this CSV file instead of stdout.
    #[arg(long)]
    out: Option<PathBuf>,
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
                "l{} = {l} m is outside the actuator limits [{}, {}] m",
                i + 1,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    complex_solutions: Option<Vec<ComplexJson>>,
}

/// Runs `stewart fk`.
pub fn run(args: &FkArgs) -> CliResult {
    let g = load_geometry(args.geometry.as_deref())?;
    if let Some(batch) = &args.batch {
        return run_batch(args, &g, batch);
    }
    let Some(text) = &args.lengths else {
        return Err(CliError::input(
            "give --lengths l1,...,l6 or --batch FILE.csv",
        ));
    };
    let lengths = parse_numbers::<6>(text, "--lengths", "l1,...,l6")?;
    if let Some((i, l)) = lengths.iter().enumerate().find(|(_, l)| **l <= 0.0) {
        return Err(CliError::input(format!(
            "--lengths: l{} = {l} must be > 0",
            i + 1
        )));
    }
    check_limits(&g, &lengths).map_err(|e| CliError::input(format!("--lengths: {e}")))?;
    if args.complex && args.method != Method::All {
        return Err(CliError::input("--complex goes with --method all"));
    }
    let guess = match &args.guess {
        Some(s) => {
            pose::from_xyz_rpy_deg(parse_numbers::<6>(s, "--guess", "x,y,z,roll,pitch,yaw")?)
        }
        None => g.home_pose(),
    };
    let out = solve(&g, &lengths, &guess, args.method, args.complex)?;
    if args.json {
        print!("{}", json_string(&out)?);
    } else {
        println!(
            "method: {:?}, {} solution(s)",
            args.method,
            out.solutions.len()
        );
        for (k, s) in out.solutions.iter().enumerate() {
            let v = s.xyz_rpy_deg;
            println!(
                "#{k}: position [{:.9}, {:.9}, {:.9}] m, roll/pitch/yaw [{:.7}, {:.7}, {:.7}] deg, residual {:.1e} m, {} iterations, condition {:.1}",
                v[0], v[1], v[2], v[3], v[4], v[5], s.residual, s.iterations, s.condition_number
            );
        }
    }
    Ok(())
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
        complex_solutions: None,
    };
    let fail = |e: fk::FkError| CliError::compute(format!("forward kinematics ({method:?}): {e}"));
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
            let pair = |c: num_complex::Complex64| [c.re, c.im];
            Ok(FkOutput {
                method,
                solutions: all
                    .real
                    .iter()
                    .map(|m| PoseJson::new(g, &m.pose, m.residual, m.iterations))
                    .collect(),
                finite_solutions: Some(all.finite_solutions),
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
            })
        }
    }
}

/// One row of a batch: lengths and an optional guess.
struct Row {
    line: usize,
    lengths: [f64; 6],
    guess: Option<Isometry3<f64>>,
}

fn parse_batch(text: &str, origin: &Path) -> CliResult<Vec<Row>> {
    let mut rows = Vec::new();
    let mut header_seen = false;
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let s = raw.trim();
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = s.split(',').map(str::trim).collect();
        if rows.is_empty() && !header_seen && cells.iter().all(|c| c.parse::<f64>().is_err()) {
            header_seen = true; // a header line: no cell is a number
            continue;
        }
        if cells.len() != 6 && cells.len() != 12 {
            return Err(CliError::input(format!(
                "{}: line {line}: expected 6 columns l1..l6 (optionally + 6 guess columns), got {}",
                origin.display(),
                cells.len()
            )));
        }
        let mut v = [0.0; 12];
        for (k, c) in cells.iter().enumerate() {
            let x: f64 = c.parse().map_err(|_| {
                CliError::input(format!(
                    "{}: line {line}, column {}: {c:?} is not a number",
                    origin.display(),
                    k + 1
                ))
            })?;
            if !x.is_finite() || (k < 6 && x <= 0.0) {
                return Err(CliError::input(format!(
                    "{}: line {line}, column {}: {x} must be a finite number{}",
                    origin.display(),
                    k + 1,
                    if k < 6 { " > 0" } else { "" }
                )));
            }
            v[k] = x;
        }
        rows.push(Row {
            line,
            lengths: std::array::from_fn(|i| v[i]),
            guess: (cells.len() == 12)
                .then(|| pose::from_xyz_rpy_deg(std::array::from_fn(|i| v[6 + i]))),
        });
    }
    Ok(rows)
}

#[derive(Serialize)]
struct BatchFailure {
    line: usize,
    error: String,
}

#[derive(Serialize)]
struct BatchOutput {
    method: Method,
    rows: usize,
    solved: usize,
    failures: Vec<BatchFailure>,
    solve_ns_per_item: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    poses: Option<Vec<Option<[f64; 6]>>>,
}

fn run_batch(args: &FkArgs, g: &Geometry, path: &Path) -> CliResult {
    if args.method == Method::All {
        return Err(CliError::input(
            "--batch takes --method newton or constraints",
        ));
    }
    if args.complex {
        return Err(CliError::input(
            "--complex goes with --method all, not --batch",
        ));
    }
    let rows = parse_batch(&read_text(path)?, path)?;
    let first_guess = match &args.guess {
        Some(s) => {
            pose::from_xyz_rpy_deg(parse_numbers::<6>(s, "--guess", "x,y,z,roll,pitch,yaw")?)
        }
        None => g.home_pose(),
    };
    let opts = fk::NewtonOptions::default();
    let mut results: Vec<Result<fk::FkSolution, fk::FkError>> = Vec::with_capacity(rows.len());
    let home = g.home_pose();
    let model = fk::ConstraintFk::new(g).map_err(|e| CliError::input(format!("geometry: {e}")))?;
    let solve_one = |l: &[f64; 6], guess: &Isometry3<f64>| match args.method {
        Method::Constraints => model.solve(l, guess, &opts),
        _ => fk::newton(g, l, guess, &opts),
    };
    // Timed: the solving loop alone. Each row starts from its own guess columns, else from
    // the previous row's solution (the first row from --guess or the home pose); a warm
    // start that fails is retried once from the home pose, so one bad row cannot derail
    // the rows after it.
    let start = Instant::now();
    let mut last = first_guess;
    for row in &rows {
        let guess = row.guess.unwrap_or(last);
        let mut r = solve_one(&row.lengths, &guess);
        if r.is_err() && guess != home {
            r = solve_one(&row.lengths, &home);
        }
        if let Ok(s) = &r {
            last = s.pose;
        }
        results.push(r);
    }
    let elapsed = start.elapsed().as_nanos() as f64;
    let solve_ns_per_item = if rows.is_empty() {
        0.0
    } else {
        elapsed / rows.len() as f64
    };

    let mut csv =
        String::from("x,y,z,roll_deg,pitch_deg,yaw_deg,qw,qx,qy,qz,residual_m,iterations,status\n");
    let mut failures = Vec::new();
    let mut poses = Vec::with_capacity(rows.len());
    for (row, r) in rows.iter().zip(&results) {
        let r = match (r, check_limits(g, &row.lengths)) {
            (_, Err(e)) => Err(e),
            (Ok(s), Ok(())) => Ok(s),
            (Err(e), Ok(())) => Err(e.to_string()),
        };
        match r {
            Ok(s) => {
                let v = pose::to_xyz_rpy_deg(&s.pose);
                let q = pose::euler_parameters(&s.pose.rotation);
                csv.push_str(&format!(
                    "{},{},{},{},{},{},{},{},{},{},{:e},{},ok\n",
                    v[0],
                    v[1],
                    v[2],
                    v[3],
                    v[4],
                    v[5],
                    q[0],
                    q[1],
                    q[2],
                    q[3],
                    s.residual,
                    s.iterations
                ));
                poses.push(Some(v));
            }
            Err(e) => {
                csv.push_str(",,,,,,,,,,,,failed\n");
                failures.push(BatchFailure {
                    line: row.line,
                    error: e.to_string(),
                });
                poses.push(None);
            }
        }
    }
    if let Some(out) = &args.out {
        write_atomic(out, csv.as_bytes())?;
    }
    let summary = BatchOutput {
        method: args.method,
        rows: rows.len(),
        solved: rows.len() - failures.len(),
        failures,
        solve_ns_per_item,
        poses: (args.json && args.out.is_none()).then_some(poses),
    };
    if args.json {
        print!("{}", json_string(&summary)?);
    } else {
        if args.out.is_none() {
            print!("{csv}");
        }
        eprintln!(
            "{} rows, {} solved, {} failed, solve_ns_per_item {:.1}",
            summary.rows,
            summary.solved,
            summary.failures.len(),
            summary.solve_ns_per_item
        );
        for f in &summary.failures {
            eprintln!("line {}: {}", f.line, f.error);
        }
    }
    Ok(())
}
