//! `stewart fk --batch FILE`: many solves, read once and streamed through a pipeline.
//!
//! One thread reads the input (a CSV table or a `.npy` array; `-` is standard input) once,
//! cuts it into blocks of [`CHUNK`] data rows (one row with `--method all`; a text block
//! carries where each of its lines ends, a `.npy` block is read straight into its buffer)
//! and hands them over a bounded queue to the workers (`--threads`, the machine's cores
//! by default). A worker parses its block (`stewart_formats::batch`) straight into
//! [`fk::BatchRow`]s, solves them and formats their poses; the calling thread writes the
//! blocks in the input's order. At most [`in_flight`] blocks exist at once and their
//! buffers are reused, so memory stays bounded whatever the size of the input.
//!
//! Warm start: each block is four warm-started sequences of [`fk::RUN`] consecutive rows
//! (fewer in a short last block), solved side by side four rows at a time
//! ([`fk::solve_block`], [`fk::newton4`]). A sequence's first row starts from its own
//! guess columns, else from `--guess` (the home pose by default), exactly as the first
//! row of the file; every later row from its guess columns, else from the extrapolation
//! of the two solutions before it (when they are close), else from the solution of the
//! row before it. A warm start that fails is retried once from the home pose, so one bad
//! row cannot derail the rows after it. Blocks are cut by data-row count alone, so the
//! results do not depend on the number of threads.
//!
//! `solve_ns_per_item` sums the solving loops of all blocks (parsing and formatting
//! excluded) over the rows; `wall_ns_per_item` is the whole run over the rows.

use super::{check_limits, FkArgs, Method};
use crate::error::{CliError, CliResult};
use crate::output::{json_string, stdout_error, AtomicFile};
use crossbeam_channel::{bounded, Receiver, Sender};
use serde::Serialize;
use std::io::{BufRead, Read, Seek, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;
use stewart_formats::batch::{self as table, Line, PoseRecord, Row};
use stewart_kinematics::{assembly, fk, pose, Geometry, Isometry3};

/// Data rows per block: the unit of parallel work, four warm-started sequences of 256.
pub const CHUNK: usize = 1024;
/// Data rows per block with `--method all`: rows take milliseconds each and start from no
/// guess, so each row is a block of its own and the workers share even a short batch.
pub const ALL_CHUNK: usize = 1;
/// Failures listed one by one in the report (all are counted).
const LISTED_FAILURES: usize = 100;
/// Columns of a `.npy` output row: `row, mode` (with `--method all`) and the pose's.
const NPY_POSE_COLS: usize = 13;

/// The most worker threads of a batch (`--threads`); the default, one per core, is cut
/// to it too.
pub const MAX_THREADS: usize = 256;

/// The number of worker threads: `--threads` when given (1..=[`MAX_THREADS`]), else one
/// per core.
fn threads(given: Option<usize>) -> CliResult<usize> {
    match given {
        Some(n) if !(1..=MAX_THREADS).contains(&n) => Err(CliError::input(format!(
            "--threads = {n} must be in 1..={MAX_THREADS}"
        ))),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(MAX_THREADS)),
    }
}

/// The error of a thread that could not be started (the system's limit of threads or of
/// memory reached).
fn spawn_error(what: &str, e: std::io::Error) -> CliError {
    CliError::compute(format!(
        "cannot start {what}: {e} (the system's limit of threads or memory; try fewer --threads)"
    ))
}

/// Blocks that exist at once for `workers` workers: one per worker, one being read, one
/// queued and one being written.
fn in_flight(workers: usize) -> usize {
    workers + 3
}

/// What the input is.
#[derive(Clone, Copy)]
enum Format {
    Text,
    Npy { rows: usize, cols: usize },
}

/// One block of input, then of output: the buffers travel reader → worker → writer →
/// reader.
#[derive(Default)]
struct Block {
    seq: usize,
    /// Text: the file's line number of the block's first line.
    first_line: usize,
    /// Index (from 0) of the block's first data row.
    first_row: usize,
    /// Data rows in `data` (text: counted by the reader; npy: whole rows).
    rows: usize,
    data: Vec<u8>,
    /// Text: where each line of `data` ends (just past its `\n`), as the reader found it.
    ends: Vec<usize>,
    out: Vec<u8>,
    /// Rows written to `out` (with `--method all`, one per mode and per failed row).
    out_rows: usize,
    /// Rows solved (the others of `rows` failed).
    solved: usize,
    failures: Vec<BatchFailure>,
    solve_ns: u128,
    /// Bad input or an unreadable file after the block's rows.
    error: Option<CliError>,
}

impl Block {
    fn reset(&mut self, seq: usize, first_line: usize, first_row: usize) {
        self.seq = seq;
        self.first_line = first_line;
        self.first_row = first_row;
        self.rows = 0;
        // `data` is left for the reader: the text reader appends to an emptied one, the
        // `.npy` reader reads over it (its bytes zeroed only the first time).
        self.ends.clear();
        self.out.clear();
        self.out_rows = 0;
        self.solved = 0;
        self.failures.clear();
        self.solve_ns = 0;
        self.error = None;
    }
}

#[derive(Serialize, Clone)]
struct BatchFailure {
    /// The line of a text input.
    #[serde(skip_serializing_if = "Option::is_none")]
    line: Option<usize>,
    /// The data row, counted from 0.
    row: usize,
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
    wall_ns_per_item: f64,
    threads: usize,
}

/// How the poses are written.
#[derive(Clone, Copy, PartialEq)]
enum OutKind {
    Csv,
    Npy,
    Json,
}

/// The reader's side: where the input comes from and how it is named in messages.
struct Source {
    origin: String,
    input: std::io::BufReader<Box<dyn Read + Send>>,
}

fn open(path: &Path) -> CliResult<Source> {
    let origin = if path == Path::new("-") {
        "standard input".to_string()
    } else {
        path.display().to_string()
    };
    let inner: Box<dyn Read + Send> = if path == Path::new("-") {
        Box::new(std::io::stdin())
    } else {
        let f = std::fs::File::open(path)
            .map_err(|e| CliError::input(format!("cannot read {origin}: {e}")))?;
        if f.metadata().is_ok_and(|m| m.is_dir()) {
            return Err(CliError::input(format!(
                "cannot read {origin}: a directory"
            )));
        }
        Box::new(f)
    };
    Ok(Source {
        origin,
        input: std::io::BufReader::with_capacity(1 << 18, inner),
    })
}

/// Reads until `buf` is full or the input ends; the bytes read.
fn read_full(r: &mut dyn Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

/// The first bytes tell the format: the `.npy` magic, else text.
fn sniff(src: &mut Source) -> CliResult<Format> {
    let origin = &src.origin;
    let read_err = |e: std::io::Error| CliError::input(format!("cannot read {origin}: {e}"));
    let head = src.input.fill_buf().map_err(read_err)?;
    if head.first() != Some(&table::NPY_MAGIC[0]) {
        return Ok(Format::Text);
    }
    let mut first = [0u8; 12];
    let n = read_full(&mut src.input, &mut first).map_err(read_err)?;
    if n < 10 || &first[..6] != table::NPY_MAGIC {
        return Err(CliError::input(format!(
            "{origin}: neither a CSV table (line 1 starts with byte 0x93) nor a .npy file"
        )));
    }
    let need = table::npy_preamble_len(&first[..n])
        .map_err(|e| CliError::input(format!("{origin}: .npy header: {e}")))?;
    if need < n {
        return Err(CliError::input(format!(
            "{origin}: .npy header: shorter than its fixed part"
        )));
    }
    let mut pre = first[..n].to_vec();
    pre.resize(need, 0);
    let got = read_full(&mut src.input, &mut pre[n..]).map_err(read_err)?;
    pre.truncate(n + got);
    let layout = table::parse_npy_header(&pre)
        .map_err(|e| CliError::input(format!("{origin}: .npy header: {e}")))?;
    Ok(Format::Npy {
        rows: layout.rows,
        cols: layout.cols,
    })
}

/// The reading stage: fills blocks from the input and sends them to the workers.
struct Reader<'a> {
    src: Source,
    /// Data rows per block.
    chunk: usize,
    free: &'a Receiver<Block>,
    work: Sender<Block>,
    seq: usize,
}

impl Reader<'_> {
    /// A free block, or `None` once the writer has stopped.
    fn block(&mut self, first_line: usize, first_row: usize) -> Option<Block> {
        let mut b = self.free.recv().ok()?;
        b.reset(self.seq, first_line, first_row);
        self.seq += 1;
        Some(b)
    }

    fn send(&self, b: Block) -> bool {
        self.work.send(b).is_ok()
    }

    fn read_error(&self, e: std::io::Error) -> CliError {
        CliError::input(format!("cannot read {}: {e}", self.src.origin))
    }

    fn run(mut self, format: Format) {
        match format {
            Format::Text => self.text(),
            Format::Npy { rows, cols } => self.npy(rows, cols),
        }
    }

    fn text(&mut self) {
        let limit = (table::MAX_LINE_BYTES + 2) as u64;
        let (mut line, mut row) = (0usize, 0usize);
        let mut content_seen = false;
        let Some(mut b) = self.block(1, 0) else {
            return;
        };
        b.data.clear();
        loop {
            let start = b.data.len();
            let read = (&mut self.src.input)
                .take(limit)
                .read_until(b'\n', &mut b.data);
            let n = match read {
                Ok(n) => n,
                Err(e) => {
                    b.data.truncate(start);
                    b.error = Some(self.read_error(e));
                    self.send(b);
                    return;
                }
            };
            if n == 0 {
                break;
            }
            line += 1;
            let ended = b.data.last() == Some(&b'\n');
            if !ended {
                b.data.push(b'\n');
            }
            let body = &b.data[start..b.data.len() - 1];
            let body = body.strip_suffix(b"\r").unwrap_or(body);
            if body.len() > table::MAX_LINE_BYTES || (!ended && n as u64 == limit) {
                b.data.truncate(start);
                b.error = Some(CliError::input(format!(
                    "{}: line {line}: longer than the {}-byte limit of a batch line",
                    self.src.origin,
                    table::MAX_LINE_BYTES
                )));
                self.send(b);
                return;
            }
            let body = if line == 1 {
                body.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(body)
            } else {
                body
            };
            if table::is_skipped(body) {
                b.ends.push(b.data.len());
                continue;
            }
            if !content_seen {
                content_seen = true;
                if table::is_header(body) {
                    // The header is not data: a blank line in its place keeps the count
                    // of lines.
                    b.data.truncate(start);
                    b.data.push(b'\n');
                    b.ends.push(b.data.len());
                    continue;
                }
            }
            b.ends.push(b.data.len());
            b.rows += 1;
            row += 1;
            if b.rows == self.chunk {
                if !self.send(b) {
                    return;
                }
                let Some(next) = self.block(line + 1, row) else {
                    return;
                };
                b = next;
                b.data.clear();
            }
        }
        self.send(b);
    }

    fn npy(&mut self, rows: usize, cols: usize) {
        let width = 8 * cols;
        // The bytes the header left in the buffer, then the input itself: blocks are read
        // straight into their buffers, not copied through the reader's.
        let reader = std::mem::replace(
            &mut self.src.input,
            std::io::BufReader::new(Box::new(std::io::empty())),
        );
        let held = reader.buffer().to_vec();
        let mut input = std::io::Cursor::new(held).chain(reader.into_inner());
        let mut row = 0usize;
        loop {
            let Some(mut b) = self.block(0, row) else {
                return;
            };
            let n = self.chunk.min(rows - row);
            b.data.resize(n * width, 0);
            let got = match read_full(&mut input, &mut b.data) {
                Ok(got) => got,
                Err(e) => {
                    b.data.clear();
                    b.error = Some(self.read_error(e));
                    self.send(b);
                    return;
                }
            };
            b.rows = got / width;
            b.data.truncate(b.rows * width);
            row += b.rows;
            if got < n * width {
                b.error = Some(CliError::input(format!(
                    "{}: the data ends after {row} of the {rows} rows its .npy header gives",
                    self.src.origin
                )));
                self.send(b);
                return;
            }
            if row == rows {
                let mut probe = [0u8; 1];
                match read_full(&mut input, &mut probe) {
                    Ok(0) => {}
                    Ok(_) => {
                        b.error = Some(CliError::input(format!(
                            "{}: more data than the ({rows}, {cols}) array its .npy header gives",
                            self.src.origin
                        )))
                    }
                    Err(e) => b.error = Some(self.read_error(e)),
                }
                self.send(b);
                return;
            }
            if !self.send(b) {
                return;
            }
        }
    }
}

/// Whether six leg lengths pass every check of a row ([`table::npy_row`]: finite and
/// > 0) and of the geometry's limits ([`check_limits`]), in one pass without a message.
fn plain_lengths(l: &[f64; 6], limits: Option<stewart_kinematics::LegLimits>) -> bool {
    // Without limits, the declared range of a length, (0, MAX_SIZE]; NaN fails every
    // comparison.
    let (lo, hi) = limits.map_or((0.0, stewart_kinematics::MAX_SIZE), |m| (m.min, m.max));
    let ok = |x: f64| x > 0.0 && x >= lo && x <= hi;
    l.iter().fold(true, |all, &x| all & ok(x))
}

/// One solved row as it is formatted: a pose (Newton, constraints) or every real mode
/// (`all`).
enum Solved<'r> {
    One(&'r fk::FkSolution),
    All(&'r [assembly::AssemblyMode]),
}

fn record(p: &Isometry3<f64>, residual: f64, iterations: usize) -> PoseRecord {
    PoseRecord {
        xyz_rpy_deg: pose::to_xyz_rpy_deg(p),
        quaternion: pose::euler_parameters(&p.rotation),
        residual_m: residual,
        iterations,
    }
}

/// The solving and formatting stage, one per worker thread, with its scratch space.
struct Worker<'a> {
    g: &'a Geometry,
    method: Method,
    out: OutKind,
    format: Format,
    origin: &'a str,
    first_guess: Isometry3<f64>,
    /// How `--method newton` and `constraints` solve a block.
    solver: fk::BlockSolver<'a>,
    /// The block's rows, parsed straight into the form [`fk::solve_block`] takes.
    batch: Vec<fk::BatchRow>,
    /// The text line of each row of `batch` (a text input only).
    lines: Vec<usize>,
    /// The poses of `batch` (`--method newton`, `constraints`).
    solutions: Vec<Result<fk::FkSolution, fk::FkError>>,
    /// Every real assembly mode of each row of `batch` (`--method all`).
    modes: Vec<Result<Vec<assembly::AssemblyMode>, String>>,
}

impl Worker<'_> {
    /// Parses the block's rows into `self.batch`; the first bad row's error.
    fn parse(&mut self, b: &Block) -> Option<CliError> {
        self.batch.clear();
        self.lines.clear();
        let origin = self.origin;
        let row = |r: Row| fk::BatchRow {
            lengths: r.lengths,
            guess: r.guess.map(pose::from_xyz_rpy_deg),
        };
        match self.format {
            Format::Text => {
                // Each line without its `\n`, where the reader found it (not scanned for
                // again).
                let starts = std::iter::once(0).chain(b.ends.iter().copied());
                let lines = starts.zip(&b.ends).map(|(a, &e)| &b.data[a..e - 1]);
                for (line, l) in (b.first_line..).zip(lines) {
                    match table::parse_line(l, line, true) {
                        Ok(Line::Row(r)) => {
                            if let Err(e) = check_limits(self.g, &r.lengths) {
                                return Some(CliError::input(format!(
                                    "{origin}: line {line}: {e}"
                                )));
                            }
                            self.batch.push(row(r));
                            self.lines.push(line);
                        }
                        Ok(_) => {}
                        Err(e) => return Some(CliError::input(format!("{origin}: {e}"))),
                    }
                }
            }
            Format::Npy { cols, .. } => {
                let limits = self.g.limits();
                for (k, bytes) in b.data.chunks_exact(8 * cols).enumerate() {
                    // The common row, six good lengths, straight in; any other row (a
                    // guess, a refused value) through the checks that name its fault.
                    if cols == 6 {
                        let lengths: [f64; 6] = std::array::from_fn(|i| {
                            f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().expect("8 bytes"))
                        });
                        if plain_lengths(&lengths, limits) {
                            self.batch.push(fk::BatchRow {
                                lengths,
                                guess: None,
                            });
                            continue;
                        }
                    }
                    let at = b.first_row + k;
                    let r = match table::npy_row(bytes) {
                        Ok(r) => r,
                        Err(e) => return Some(CliError::input(format!("{origin}: row {at}: {e}"))),
                    };
                    if let Err(e) = check_limits(self.g, &r.lengths) {
                        return Some(CliError::input(format!("{origin}: row {at}: {e}")));
                    }
                    self.batch.push(row(r));
                }
            }
        }
        None
    }

    /// Solves `self.batch`: [`fk::solve_block`] (four warm-started sequences) into
    /// `self.solutions`, or every assembly mode of each row into `self.modes`.
    fn solve(&mut self) {
        if self.method != Method::All {
            fk::solve_block(
                self.g,
                &self.first_guess,
                &self.batch,
                self.solver,
                &mut self.solutions,
            );
            return;
        }
        self.modes.clear();
        let o = assembly::AllOptions {
            parallel: false,
            ..Default::default()
        };
        for row in &self.batch {
            let r = assembly::solve_all(self.g.base(), self.g.platform(), &row.lengths, &o)
                .map_err(|e| e.to_string())
                .and_then(|all| all.require_real().map_err(|e| e.to_string()))
                .map(|all| all.real);
            self.modes.push(r);
        }
    }

    /// Row `k`'s result, its error as a message.
    fn result(&self, k: usize) -> Result<Solved<'_>, &dyn std::fmt::Display> {
        if self.method == Method::All {
            match &self.modes[k] {
                Ok(modes) => Ok(Solved::All(modes)),
                Err(e) => Err(e),
            }
        } else {
            match &self.solutions[k] {
                Ok(s) => Ok(Solved::One(s)),
                Err(e) => Err(e),
            }
        }
    }

    /// Formats the results into the block's output.
    fn format(&self, b: &mut Block) {
        let text = matches!(self.format, Format::Text);
        for k in 0..self.batch.len() {
            let row = b.first_row + k;
            let r = self.result(k);
            match r {
                Ok(_) => b.solved += 1,
                Err(e) => {
                    if b.failures.len() < LISTED_FAILURES {
                        b.failures.push(BatchFailure {
                            line: text.then(|| self.lines[k]),
                            row,
                            error: e.to_string(),
                        });
                    }
                }
            }
            let out = &mut b.out;
            match (self.out, r) {
                (OutKind::Json, r) => {
                    if row > 0 {
                        out.push(b',');
                    }
                    out.extend_from_slice(b"\n    ");
                    match r {
                        Ok(Solved::One(s)) => json_pose(out, &s.pose),
                        Ok(Solved::All(modes)) => {
                            out.push(b'[');
                            for (m, mode) in modes.iter().enumerate() {
                                if m > 0 {
                                    out.push(b',');
                                }
                                json_pose(out, &mode.pose);
                            }
                            out.push(b']');
                        }
                        Err(_) => out.extend_from_slice(b"null"),
                    }
                    b.out_rows += 1;
                }
                (kind, Ok(Solved::One(s))) => {
                    let rec = record(&s.pose, s.residual, s.iterations);
                    write_pose(kind, out, Some(&rec));
                    b.out_rows += 1;
                }
                (kind, Ok(Solved::All(modes))) => {
                    for (m, mode) in modes.iter().enumerate() {
                        write_index(kind, out, row, Some(m));
                        let rec = record(&mode.pose, mode.residual, mode.iterations);
                        write_pose(kind, out, Some(&rec));
                        b.out_rows += 1;
                    }
                }
                (kind, Err(_)) => {
                    if self.method == Method::All {
                        write_index(kind, out, row, None);
                    }
                    write_pose(kind, out, None);
                    b.out_rows += 1;
                }
            }
        }
    }

    fn run(&mut self, b: &mut Block) {
        let error = self.parse(b);
        let start = Instant::now();
        self.solve();
        b.solve_ns = start.elapsed().as_nanos();
        self.format(b);
        b.rows = self.batch.len();
        if error.is_some() {
            b.error = error;
        }
    }
}

fn json_pose(out: &mut Vec<u8>, p: &Isometry3<f64>) {
    out.push(b'[');
    for (i, x) in pose::to_xyz_rpy_deg(p).iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        table::write_number(out, *x);
    }
    out.push(b']');
}

fn write_pose(kind: OutKind, out: &mut Vec<u8>, p: Option<&PoseRecord>) {
    match kind {
        OutKind::Npy => table::write_pose_npy(out, p),
        _ => table::write_pose_csv(out, p),
    }
}

/// The `row, mode` cells of `--method all` (mode empty, or NaN, for a failed row).
fn write_index(kind: OutKind, out: &mut Vec<u8>, row: usize, mode: Option<usize>) {
    match kind {
        OutKind::Npy => {
            out.extend_from_slice(&(row as f64).to_le_bytes());
            out.extend_from_slice(&mode.map_or(f64::NAN, |m| m as f64).to_le_bytes());
        }
        _ => {
            table::write_count(out, row);
            out.push(b',');
            if let Some(m) = mode {
                table::write_count(out, m);
            }
            out.push(b',');
        }
    }
}

/// Where the poses go.
enum Sink {
    /// A CSV file.
    Csv(AtomicFile, PathBuf),
    /// A `.npy` file; without a known row count the rows are spooled to an unnamed
    /// temporary file beside it and copied behind the header at the end.
    Npy {
        file: AtomicFile,
        path: PathBuf,
        spool: Option<std::io::BufWriter<std::fs::File>>,
        cols: usize,
        rows: usize,
    },
    /// CSV or the JSON document on standard output; its head is written with the first
    /// rows (or at the end), so that input refused before any row leaves stdout empty.
    Stdout(crate::output::Stdout, Option<String>),
}

fn file_error(path: &Path, e: std::io::Error) -> CliError {
    CliError::output(format!("cannot write {}: {e}", path.display()))
}

impl Sink {
    fn start(
        args: &FkArgs,
        kind: OutKind,
        header: &str,
        known_rows: Option<usize>,
        cols: usize,
    ) -> CliResult<Sink> {
        let Some(path) = &args.out else {
            let out = crate::output::stdout();
            let head = if kind == OutKind::Json {
                "{\n  \"poses\": ["
            } else {
                header
            };
            return Ok(Sink::Stdout(out, Some(head.to_string())));
        };
        let mut file = AtomicFile::create(path)?;
        if kind == OutKind::Csv {
            file.writer()
                .write_all(header.as_bytes())
                .map_err(|e| file_error(path, e))?;
            return Ok(Sink::Csv(file, path.clone()));
        }
        let spool = match known_rows {
            Some(n) => {
                file.writer()
                    .write_all(&table::npy_header(n, cols))
                    .map_err(|e| file_error(path, e))?;
                None
            }
            None => {
                let dir = match path.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                };
                let f = tempfile::tempfile_in(dir).map_err(|e| file_error(path, e))?;
                Some(std::io::BufWriter::with_capacity(1 << 16, f))
            }
        };
        Ok(Sink::Npy {
            file,
            path: path.clone(),
            spool,
            cols,
            rows: 0,
        })
    }

    fn write(&mut self, b: &Block) -> CliResult<()> {
        match self {
            Sink::Csv(f, path) => f
                .writer()
                .write_all(&b.out)
                .map_err(|e| file_error(path, e)),
            Sink::Npy {
                file,
                path,
                spool,
                rows,
                ..
            } => {
                *rows += b.out_rows;
                match spool {
                    Some(s) => s.write_all(&b.out),
                    None => file.writer().write_all(&b.out),
                }
                .map_err(|e| file_error(path, e))
            }
            Sink::Stdout(out, head) => {
                if b.out.is_empty() {
                    return Ok(());
                }
                if let Some(h) = head.take() {
                    out.write_all(h.as_bytes()).map_err(stdout_error)?;
                }
                out.write_all(&b.out).map_err(stdout_error)
            }
        }
    }

    /// Ends the output; the JSON document gets the report's keys after `poses`.
    fn finish(self, report: &BatchOutput, json_poses: bool) -> CliResult<()> {
        match self {
            Sink::Csv(f, _) => f.commit(),
            Sink::Npy {
                mut file,
                path,
                spool,
                cols,
                rows,
            } => {
                if let Some(s) = spool {
                    let mut f = s
                        .into_inner()
                        .map_err(|e| file_error(&path, e.into_error()))?;
                    let w = file.writer();
                    w.write_all(&table::npy_header(rows, cols))
                        .and_then(|()| f.rewind())
                        .and_then(|()| std::io::copy(&mut f, w).map(|_| ()))
                        .map_err(|e| file_error(&path, e))?;
                }
                file.commit()
            }
            Sink::Stdout(mut out, head) => {
                if let Some(h) = head {
                    out.write_all(h.as_bytes()).map_err(stdout_error)?;
                }
                if json_poses {
                    // The report as JSON, its opening brace replaced by the end of `poses`.
                    let rest = json_string(report)?;
                    let rest = rest.trim_start().trim_start_matches('{');
                    write!(out, "\n  ],{rest}").map_err(stdout_error)?;
                }
                out.flush().map_err(stdout_error)
            }
        }
    }
}

/// What the writer adds up over the blocks.
#[derive(Default)]
struct Totals {
    rows: usize,
    solved: usize,
    failures: Vec<BatchFailure>,
    solve_ns: u128,
}

/// The writing stage: the blocks in order, then the buffers back to the reader.
fn write_in_order(
    sink: &mut Sink,
    done: Receiver<Block>,
    free: Sender<Block>,
    slots: usize,
) -> CliResult<Totals> {
    let mut pending: Vec<Option<Block>> = (0..slots).map(|_| None).collect();
    let mut next = 0usize;
    let mut t = Totals::default();
    for b in done.iter() {
        let slot = b.seq % slots;
        pending[slot] = Some(b);
        while let Some(mut b) = pending[next % slots].take() {
            sink.write(&b)?;
            t.rows += b.rows;
            t.solved += b.solved;
            t.solve_ns += b.solve_ns;
            let room = LISTED_FAILURES - t.failures.len();
            t.failures.extend(b.failures.drain(..).take(room));
            if let Some(e) = b.error.take() {
                return Err(e);
            }
            next += 1;
            // The reader may have stopped already: its buffers are then not needed.
            let _ = free.send(b);
        }
    }
    Ok(t)
}

/// What every worker thread is given.
#[derive(Clone, Copy)]
struct WorkerSetup<'a> {
    g: &'a Geometry,
    method: Method,
    out: OutKind,
    format: Format,
    origin: &'a str,
    first_guess: Isometry3<f64>,
    constraint: Option<&'a fk::ConstraintFk>,
    chunk: usize,
}

/// One worker thread: solves the blocks of `work` and hands them to `done` until either
/// queue ends.
fn work_loop(setup: WorkerSetup<'_>, work: Receiver<Block>, done: Sender<Block>) {
    let opts = fk::NewtonOptions::default();
    let each = setup
        .constraint
        .map(|m| move |l: &[f64; 6], guess: &Isometry3<f64>| m.solve(l, guess, &opts));
    let solver = match &each {
        Some(solve) => fk::BlockSolver::Each(solve),
        None => fk::BlockSolver::Newton(opts),
    };
    let mut w = Worker {
        g: setup.g,
        method: setup.method,
        out: setup.out,
        format: setup.format,
        origin: setup.origin,
        first_guess: setup.first_guess,
        solver,
        batch: Vec::with_capacity(setup.chunk),
        lines: Vec::with_capacity(setup.chunk),
        solutions: Vec::with_capacity(setup.chunk),
        modes: Vec::new(),
    };
    for mut b in work.iter() {
        w.run(&mut b);
        if done.send(b).is_err() {
            return;
        }
    }
}

/// Runs `stewart fk --batch`.
pub fn run(args: &FkArgs, g: &Geometry, path: &Path) -> CliResult {
    let started = Instant::now();
    if args.complex {
        return Err(CliError::input(
            "--complex goes with --method all and --lengths, not --batch",
        ));
    }
    if args.method == Method::All && args.guess.is_some() {
        return Err(CliError::input(
            "--guess is the starting pose of --method newton or constraints; --method all needs none",
        ));
    }
    let first_guess = match &args.guess {
        Some(s) => pose::from_xyz_rpy_deg(crate::geometry_file::parse_pose(s, "--guess")?),
        None => g.home_pose(),
    };
    let workers = threads(args.threads)?;
    let constraint = match args.method {
        Method::Constraints => {
            Some(fk::ConstraintFk::new(g).map_err(|e| CliError::input(format!("geometry: {e}")))?)
        }
        _ => None,
    };
    let kind = match (&args.out, args.json) {
        (Some(p), _) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("npy")) => {
            OutKind::Npy
        }
        (Some(_), _) | (None, false) => OutKind::Csv,
        (None, true) => OutKind::Json,
    };
    let mut src = open(path)?;
    let format = sniff(&mut src)?;
    let all = args.method == Method::All;
    let mut header = String::new();
    if all {
        header.push_str("row,mode,");
    }
    header.push_str(&table::POSE_COLUMNS.join(","));
    header.push('\n');
    let cols = NPY_POSE_COLS + if all { 2 } else { 0 };
    let known_rows = match format {
        Format::Npy { rows, .. } if !all => Some(rows),
        _ => None,
    };
    let mut sink = Sink::start(args, kind, &header, known_rows, cols)?;

    let chunk = if all { ALL_CHUNK } else { CHUNK };
    let slots = in_flight(workers);
    let (free_tx, free_rx) = bounded::<Block>(slots);
    for _ in 0..slots {
        free_tx
            .send(Block::default())
            .expect("room for every block");
    }
    let (work_tx, work_rx) = bounded::<Block>(slots);
    let (done_tx, done_rx) = bounded::<Block>(slots);
    let origin = src.origin.clone();
    let totals = std::thread::scope(|s| {
        // The workers first: should one fail to start, the reader was never started and
        // its end of the work queue is dropped with it, which ends the started workers.
        let setup = WorkerSetup {
            g,
            method: args.method,
            out: kind,
            format,
            origin: &origin,
            first_guess,
            constraint: constraint.as_ref(),
            chunk,
        };
        for k in 0..workers {
            let (work, done) = (work_rx.clone(), done_tx.clone());
            std::thread::Builder::new()
                .name(format!("fk-worker-{k}"))
                .spawn_scoped(s, move || work_loop(setup, work, done))
                .map_err(|e| spawn_error(&format!("worker thread {} of {workers}", k + 1), e))?;
        }
        let reader = Reader {
            src,
            chunk,
            free: &free_rx,
            work: work_tx,
            seq: 0,
        };
        std::thread::Builder::new()
            .name("fk-reader".into())
            .spawn_scoped(s, move || reader.run(format))
            .map_err(|e| spawn_error("the thread reading the batch", e))?;
        drop((done_tx, work_rx));
        write_in_order(&mut sink, done_rx, free_tx, slots)
    })?;

    let count = totals.rows;
    let failed = count - totals.solved;
    let per = |ns: f64| if count == 0 { 0.0 } else { ns / count as f64 };
    let mut report = BatchOutput {
        method: args.method,
        rows: count,
        solved: totals.solved,
        failed,
        failures: totals.failures,
        solve_ns_per_item: per(totals.solve_ns as f64),
        wall_ns_per_item: 0.0,
        threads: workers,
    };
    let json_poses = kind == OutKind::Json;
    // The whole run: a file's is timed after its sync and rename; standard output's just
    // before its last bytes, which carry the figure in JSON.
    if matches!(sink, Sink::Stdout(..)) {
        report.wall_ns_per_item = per(started.elapsed().as_nanos() as f64);
        sink.finish(&report, json_poses)?;
    } else {
        sink.finish(&report, json_poses)?;
        report.wall_ns_per_item = per(started.elapsed().as_nanos() as f64);
    }
    if args.json && args.out.is_some() {
        crate::output::print(&json_string(&report)?)?;
    }
    if !args.json {
        let mut text = format!(
            "{} rows, {} solved, {} failed, solve_ns_per_item {:.1}, wall_ns_per_item {:.1}\n",
            report.rows,
            report.solved,
            report.failed,
            report.solve_ns_per_item,
            report.wall_ns_per_item
        );
        for f in &report.failures {
            match f.line {
                Some(l) => text.push_str(&format!("line {l}: {}\n", f.error)),
                None => text.push_str(&format!("row {}: {}\n", f.row, f.error)),
            }
        }
        if report.failed > report.failures.len() {
            text.push_str(&format!(
                "({} more failures not listed)\n",
                report.failed - report.failures.len()
            ));
        }
        eprint!("{text}");
    }
    if count > 0 && report.solved == 0 {
        return Err(CliError::compute(format!(
            "{origin}: none of the {count} rows was solved"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use stewart_kinematics::builtin_cpr;

    /// Values at and around every edge of the checks: signs, zeros, infinities, NaN, the
    /// smallest and largest numbers, the limits and their neighbours.
    fn edge_value() -> impl Strategy<Value = f64> {
        let g = builtin_cpr();
        let lim = g.limits().expect("the built-in robot has limits");
        let near = |x: f64| [x.next_down(), x, x.next_up()];
        let mut v = vec![
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            -0.7,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            0.7,
        ];
        v.extend(near(lim.min));
        v.extend(near(lim.max));
        prop_oneof![proptest::sample::select(v), -2.0f64..2.0, any::<f64>(),]
    }

    proptest! {
        /// The single-pass test of a `.npy` row takes exactly the rows that the checks
        /// naming a fault take, with and without the geometry's limits.
        #[test]
        fn plain_lengths_is_the_checks_of_a_row(
            l in proptest::array::uniform6(edge_value()),
            limited in any::<bool>(),
        ) {
            let g = builtin_cpr();
            let g = if limited { g } else { g.with_limits(None).unwrap() };
            let bytes: Vec<u8> = l.iter().flat_map(|x| x.to_le_bytes()).collect();
            let checked = table::npy_row(&bytes).is_ok() && check_limits(&g, &l).is_ok();
            prop_assert_eq!(plain_lengths(&l, g.limits()), checked);
        }
    }
}
