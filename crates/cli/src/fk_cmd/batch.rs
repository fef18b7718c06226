//! `stewart fk --batch FILE.csv`: many solves, warm-started row by row, streamed.
//!
//! The file is read twice, line by line: a first pass checks every row (so that bad input
//! is refused before any output is written), a second solves the rows in chunks and writes
//! each pose as soon as its chunk is solved. Memory stays bounded whatever the file's size;
//! `solve_ns_per_item` sums the solving time of the chunks alone, parsing and writing
//! excluded.

use super::{check_limits, FkArgs, Method};
use crate::error::{CliError, CliResult};
use crate::geometry_file::parse_numbers;
use crate::output::{json_string, AtomicFile};
use serde::Serialize;
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::time::Instant;
use stewart_kinematics::{fk, pose, Geometry, Isometry3};

/// Rows solved between two writes.
const CHUNK: usize = 4096;
/// Failures listed one by one in the report (all are counted).
const LISTED_FAILURES: usize = 100;

/// One row of a batch: lengths and an optional guess.
struct Row {
    line: usize,
    lengths: [f64; 6],
    guess: Option<Isometry3<f64>>,
}

/// Reads the batch file's rows in order, validating each.
struct Rows<'a> {
    lines: std::io::Lines<BufReader<File>>,
    origin: &'a Path,
    g: &'a Geometry,
    line: usize,
    data_seen: bool,
}

impl<'a> Rows<'a> {
    fn open(origin: &'a Path, g: &'a Geometry) -> CliResult<Self> {
        let f = File::open(origin)
            .map_err(|e| CliError::input(format!("cannot read {}: {e}", origin.display())))?;
        Ok(Rows {
            lines: BufReader::new(f).lines(),
            origin,
            g,
            line: 0,
            data_seen: false,
        })
    }

    fn error(&self, what: String) -> CliError {
        CliError::input(format!(
            "{}: line {}: {what}",
            self.origin.display(),
            self.line
        ))
    }

    /// The next row; `Ok(None)` at the end of the file.
    fn next_row(&mut self) -> CliResult<Option<Row>> {
        loop {
            let Some(raw) = self.lines.next() else {
                return Ok(None);
            };
            self.line += 1;
            let raw = raw.map_err(|e| self.error(format!("cannot read: {e}")))?;
            let s = raw.trim();
            if s.is_empty() || s.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = s.split(',').map(str::trim).collect();
            // A header line (no cell is a number) may come before the first row.
            if !self.data_seen && cells.iter().all(|c| c.parse::<f64>().is_err()) {
                self.data_seen = true;
                continue;
            }
            self.data_seen = true;
            return self.parse(&cells).map(Some);
        }
    }

    fn parse(&self, cells: &[&str]) -> CliResult<Row> {
        if cells.len() != 6 && cells.len() != 12 {
            return Err(self.error(format!(
                "expected 6 columns l1..l6 (optionally + 6 guess columns), got {}",
                cells.len()
            )));
        }
        let mut v = [0.0; 12];
        for (k, c) in cells.iter().enumerate() {
            let x: f64 = c
                .parse()
                .map_err(|_| self.error(format!("column {}: {c:?} is not a number", k + 1)))?;
            if !x.is_finite() || (k < 6 && x <= 0.0) {
                return Err(self.error(format!(
                    "column {}: {} must be a finite number{}",
                    k + 1,
                    stewart_kinematics::fmt::number(x),
                    if k < 6 { " > 0" } else { "" }
                )));
            }
            v[k] = x;
        }
        let lengths = std::array::from_fn(|i| v[i]);
        check_limits(self.g, &lengths).map_err(|e| self.error(e))?;
        Ok(Row {
            line: self.line,
            lengths,
            guess: (cells.len() == 12)
                .then(|| pose::from_xyz_rpy_deg(std::array::from_fn(|i| v[6 + i]))),
        })
    }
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
    failed: usize,
    /// The first [`LISTED_FAILURES`] failures.
    failures: Vec<BatchFailure>,
    solve_ns_per_item: f64,
}

const HEADER: &str = "x,y,z,roll_deg,pitch_deg,yaw_deg,qw,qx,qy,qz,residual_m,iterations,status\n";

/// Where the poses go: a CSV (file or stdout), or the JSON array of `poses` on stdout.
enum Sink {
    File(AtomicFile),
    Csv(std::io::BufWriter<std::io::Stdout>),
    Json(std::io::BufWriter<std::io::Stdout>, bool),
}

impl Sink {
    fn start(args: &FkArgs) -> CliResult<Sink> {
        let mut sink = match (&args.out, args.json) {
            (Some(p), _) => Sink::File(AtomicFile::create(p)?),
            (None, false) => Sink::Csv(std::io::BufWriter::new(std::io::stdout())),
            (None, true) => Sink::Json(std::io::BufWriter::new(std::io::stdout()), true),
        };
        match &mut sink {
            Sink::File(f) => f.writer().write_all(HEADER.as_bytes()),
            Sink::Csv(w) => w.write_all(HEADER.as_bytes()),
            Sink::Json(w, _) => w.write_all(b"{\n  \"poses\": ["),
        }
        .map_err(write_error)?;
        Ok(sink)
    }

    fn pose(&mut self, r: &Result<fk::FkSolution, String>) -> CliResult<()> {
        let csv = |w: &mut dyn Write| match r {
            Ok(s) => {
                let v = pose::to_xyz_rpy_deg(&s.pose);
                let q = pose::euler_parameters(&s.pose.rotation);
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{:e},{},ok",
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
                )
            }
            Err(_) => writeln!(w, ",,,,,,,,,,,,failed"),
        };
        match self {
            Sink::File(f) => csv(f.writer()),
            Sink::Csv(w) => csv(w),
            Sink::Json(w, first) => {
                let sep = if *first { "\n    " } else { ",\n    " };
                *first = false;
                match r {
                    Ok(s) => {
                        let v = pose::to_xyz_rpy_deg(&s.pose);
                        let cells = serde_json::to_string(&v).map_err(|e| {
                            CliError::compute(format!("cannot serialize JSON: {e}"))
                        })?;
                        write!(w, "{sep}{cells}")
                    }
                    Err(_) => write!(w, "{sep}null"),
                }
            }
        }
        .map_err(write_error)
    }

    /// Ends the output; the JSON document gets the report's keys after `poses`.
    fn finish(self, report: &BatchOutput) -> CliResult<()> {
        match self {
            Sink::File(f) => f.commit(),
            Sink::Csv(mut w) => w.flush().map_err(write_error),
            Sink::Json(mut w, _) => {
                // The report as JSON, its opening brace replaced by the end of `poses`.
                let rest = json_string(report)?;
                let rest = rest.trim_start().trim_start_matches('{');
                write!(w, "\n  ],{rest}").map_err(write_error)?;
                w.flush().map_err(write_error)
            }
        }
    }
}

fn write_error(e: std::io::Error) -> CliError {
    CliError::compute(format!("cannot write the poses: {e}"))
}

/// Runs `stewart fk --batch`.
pub fn run(args: &FkArgs, g: &Geometry, path: &Path) -> CliResult {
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
    let first_guess = match &args.guess {
        Some(s) => {
            pose::from_xyz_rpy_deg(parse_numbers::<6>(s, "--guess", "x,y,z,roll,pitch,yaw")?)
        }
        None => g.home_pose(),
    };
    // Pass 1: every row valid before anything is written.
    let mut check = Rows::open(path, g)?;
    while check.next_row()?.is_some() {}

    let opts = fk::NewtonOptions::default();
    let home = g.home_pose();
    let model = fk::ConstraintFk::new(g).map_err(|e| CliError::input(format!("geometry: {e}")))?;
    let solve_one = |l: &[f64; 6], guess: &Isometry3<f64>| match args.method {
        Method::Constraints => model.solve(l, guess, &opts),
        _ => fk::newton(g, l, guess, &opts),
    };
    let mut sink = Sink::start(args)?;
    let mut rows = Rows::open(path, g)?;
    let mut chunk: Vec<Row> = Vec::with_capacity(CHUNK);
    let mut results: Vec<Result<fk::FkSolution, fk::FkError>> = Vec::with_capacity(CHUNK);
    let (mut count, mut failed, mut solving_ns) = (0usize, 0usize, 0u128);
    let mut failures = Vec::new();
    let mut last = first_guess;
    loop {
        chunk.clear();
        while chunk.len() < CHUNK {
            match rows.next_row()? {
                Some(r) => chunk.push(r),
                None => break,
            }
        }
        if chunk.is_empty() {
            break;
        }
        // Timed: the solving loop alone. Each row starts from its own guess columns, else
        // from the previous row's solution (the first row from --guess or the home pose); a
        // warm start that fails is retried once from the home pose, so one bad row cannot
        // derail the rows after it.
        results.clear();
        let start = Instant::now();
        for row in &chunk {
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
        solving_ns += start.elapsed().as_nanos();
        for (row, r) in chunk.iter().zip(&results) {
            let r = r.as_ref().map(|s| *s).map_err(|e| e.to_string());
            if let Err(e) = &r {
                failed += 1;
                if failures.len() < LISTED_FAILURES {
                    failures.push(BatchFailure {
                        line: row.line,
                        error: e.clone(),
                    });
                }
            }
            sink.pose(&r)?;
        }
        count += chunk.len();
    }
    let report = BatchOutput {
        method: args.method,
        rows: count,
        solved: count - failed,
        failed,
        failures,
        solve_ns_per_item: if count == 0 {
            0.0
        } else {
            solving_ns as f64 / count as f64
        },
    };
    let json = args.json;
    sink.finish(&report)?;
    if json && args.out.is_some() {
        print!("{}", json_string(&report)?);
    }
    if !json {
        eprintln!(
            "{} rows, {} solved, {} failed, solve_ns_per_item {:.1}",
            report.rows, report.solved, report.failed, report.solve_ns_per_item
        );
        for f in &report.failures {
            eprintln!("line {}: {}", f.line, f.error);
        }
        if report.failed > report.failures.len() {
            eprintln!(
                "({} more failures not listed)",
                report.failed - report.failures.len()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Every row of `text`, or the first error.
    fn read_all(text: &str) -> CliResult<Vec<[f64; 6]>> {
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        let g = stewart_kinematics::builtin_cpr();
        let mut rows = Rows::open(f.path(), &g)?;
        let mut out = Vec::new();
        while let Some(r) = rows.next_row()? {
            out.push(r.lengths);
        }
        Ok(out)
    }

    #[test]
    fn header_comments_blank_lines_and_guesses() {
        let text = "l1,l2,l3,l4,l5,l6\n# a comment\n\n0.6,0.61,0.62,0.63,0.64,0.65\n0.6,0.6,0.6,0.6,0.6,0.6, 0,0,0.6,0,0,0\n";
        let rows = read_all(text).unwrap();
        assert_eq!(rows, vec![[0.6, 0.61, 0.62, 0.63, 0.64, 0.65], [0.6; 6]]);
        // A header after the first row is not a header.
        let e = read_all("0.6,0.6,0.6,0.6,0.6,0.6\nl1,l2,l3,l4,l5,l6\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("line 2: column 1: \"l1\" is not a number"),
            "{e}"
        );
        let e = read_all("0.6,0.6,0.6\n").unwrap_err();
        assert!(e.to_string().contains("line 1: expected 6 columns"), "{e}");
    }

    proptest! {
        #[test]
        fn batch_text_never_panics(s in "(l1|,|-?[0-9.e]{1,6}|0\\.6|nan|inf|#|x|\\n| ){0,80}") {
            let _ = read_all(&s);
        }
    }
}
