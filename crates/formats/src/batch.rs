//! Batch tables of forward kinematics: the rows of leg lengths (each optionally followed by
//! a guessed pose) read from CSV text or a `.npy` array, and the poses written back.
//!
//! Everything here is a pure function over bytes: the caller reads the file (once, so that
//! a pipe works) and hands over lines or blocks of bytes.
//!
//! # Text rows
//! One row per line, cells separated by commas, numbers in the notation of Rust's `f64`
//! (`0.65`, `6.5e-1`; ASCII spaces and tabs around a cell are ignored):
//! * 6 cells `l1..l6`, leg lengths in metres (finite, > 0), or 12 cells: the lengths
//!   followed by a guess `x,y,z,roll,pitch,yaw` (metres, degrees; finite).
//! * Blank lines and lines starting with `#` are skipped. A UTF-8 byte-order mark before
//!   line 1 and a `\r` before each `\n` are ignored.
//! * The first line that is not skipped may be the header: exactly [`HEADER`] or
//!   [`HEADER_WITH_GUESS`] (spaces around names allowed). Any other line is a data row,
//!   parsed or refused with its line and column: semicolon- or tab-separated rows, quoted
//!   cells and cells with units (`0.65m`) are refused, never taken for a header.
//! * A line holds at most [`MAX_LINE_BYTES`] bytes (its end of line excluded).
//!
//! # `.npy` arrays
//! NPY format versions 1.0, 2.0 and 3.0, `descr` `'<f8'` (float64, little-endian),
//! `fortran_order` `False`, shape `(N, 6)` or `(N, 12)`: the same columns as the text
//! rows, checked the same way. The output poses are written as NPY 1.0, shape `(N, 13)`,
//! `'<f8'`: the columns of [`POSE_COLUMNS`], `status` 1 for a solved row and 0 for a failed
//! one (whose other cells are NaN).
//!
//! ```
//! use stewart_formats::batch::{parse_text, Row};
//! let rows = parse_text(b"l1,l2,l3,l4,l5,l6\n0.6,0.6,0.6,0.6,0.6,0.6\n").unwrap();
//! assert_eq!(rows, vec![(2, Row { lengths: [0.6; 6], guess: None })]);
//! let e = parse_text(b"0.65;0.66;0.64;0.67;0.65;0.66\n").unwrap_err();
//! assert!(e.to_string().starts_with("line 1: column 1:"), "{e}");
//! ```

use crate::text::quote;
use stewart_kinematics::fmt::number;
use stewart_kinematics::param::{geometry, Param};
use stewart_kinematics::MAX_SIZE;

/// The most bytes of one line of a batch table, its end of line excluded.
pub const MAX_LINE_BYTES: usize = 4096;

/// The header of a table of lengths.
pub const HEADER: &str = "l1,l2,l3,l4,l5,l6";

/// The header of a table of lengths and guesses.
pub const HEADER_WITH_GUESS: &str = "l1,l2,l3,l4,l5,l6,x,y,z,roll,pitch,yaw";

/// The columns of a solved pose, in the CSV header and the `.npy` output alike.
pub const POSE_COLUMNS: [&str; 13] = [
    "x",
    "y",
    "z",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "qw",
    "qx",
    "qy",
    "qz",
    "residual_m",
    "iterations",
    "status",
];

/// One row of a batch: six leg lengths, m, and an optional guess `x,y,z,roll,pitch,yaw`
/// (m, degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Leg lengths `l1..l6`, m: finite, > 0.
    pub lengths: [f64; 6],
    /// The guessed pose, when the row has 12 columns.
    pub guess: Option<[f64; 6]>,
}

/// Why a row was refused, without its place in the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RowError {
    /// The column (from 1) at fault, when one is.
    pub column: Option<usize>,
    /// What is wrong, quoting at most [`crate::text::QUOTE_CHARS`] characters of input.
    pub message: String,
}

impl std::fmt::Display for RowError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.column {
            Some(c) => write!(f, "column {c}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// A refused line of a text table: the line (from 1) and why.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: {error}")]
pub struct LineError {
    /// The line, counted from 1.
    pub line: usize,
    /// What is wrong with it.
    pub error: RowError,
}

/// What one line of a text table is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Line {
    /// Blank or a comment.
    Skip,
    /// The header ([`HEADER`] or [`HEADER_WITH_GUESS`]).
    Header,
    /// A data row.
    Row(Row),
}

fn error(column: Option<usize>, message: String) -> RowError {
    RowError { column, message }
}

fn lossy(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn trim(mut s: &[u8]) -> &[u8] {
    while let [b' ' | b'\t' | b'\r', rest @ ..] = s {
        s = rest;
    }
    while let [rest @ .., b' ' | b'\t' | b'\r'] = s {
        s = rest;
    }
    s
}

/// Whether `line` (trimmed) is one of the two documented headers.
pub fn is_header(line: &[u8]) -> bool {
    let mut names = line.split(|&b| b == b',').map(trim);
    let expected = HEADER_WITH_GUESS.split(',');
    let mut n = 0;
    for want in expected {
        match names.next() {
            Some(got) if got == want.as_bytes() => n += 1,
            Some(_) => return false,
            None => break,
        }
    }
    names.next().is_none() && (n == 6 || n == 12)
}

/// Whether a line (as read, with or without its `\r`) is blank or a comment.
pub fn is_skipped(line: &[u8]) -> bool {
    let s = trim(line);
    s.is_empty() || s[0] == b'#'
}

/// A short hint on why a cell that is not a number was probably written.
fn hint(cell: &[u8]) -> &'static str {
    if cell.contains(&b';') {
        " (cells are separated by commas, not semicolons)"
    } else if cell.iter().any(|&b| b == b'\t' || b == b' ') {
        " (cells are separated by commas, not spaces or tabs)"
    } else if cell.first().is_some_and(|&b| b == b'"' || b == b'\'') {
        " (cells are plain numbers, not quoted)"
    } else if cell
        .first()
        .is_some_and(|b| b.is_ascii_digit() || *b == b'.' || *b == b'-')
        && cell.last().is_some_and(|b| b.is_ascii_alphabetic())
    {
        " (lengths in metres and angles in degrees, written without a unit)"
    } else {
        ""
    }
}

/// Checks the value of column `k` (from 0) of a row.
/// The names of a row's twelve columns.
const COLUMN_NAMES: [&str; 12] = [
    "l1", "l2", "l3", "l4", "l5", "l6", "x", "y", "z", "roll", "pitch", "yaw",
];

/// The declared range of column `k`: a leg length, a coordinate of the guessed position
/// or an angle of the guessed orientation (the ranges of `--lengths` and `--guess`).
fn column_param(k: usize) -> Param {
    match k {
        0..6 => geometry::LENGTH,
        6..9 => geometry::POSITION,
        _ => geometry::ANGLE_DEG,
    }
}

fn check_value(k: usize, x: f64, shown: impl FnOnce() -> String) -> Result<f64, RowError> {
    if !x.is_finite() {
        return Err(error(
            Some(k + 1),
            format!("{} must be a finite number", shown()),
        ));
    }
    let p = column_param(k);
    if !p.contains(x) {
        return Err(error(
            Some(k + 1),
            format!("{} = {} {}", COLUMN_NAMES[k], shown(), p.requirement()),
        ));
    }
    Ok(x)
}

fn column_count_error(n: usize) -> RowError {
    error(
        None,
        format!("expected 6 columns l1..l6 (optionally followed by 6 guess columns x,y,z,roll,pitch,yaw), got {n}"),
    )
}

/// Parses one data row (a line without its `\n`; comments and headers are not rows).
///
/// ```
/// use stewart_formats::batch::parse_row;
/// let r = parse_row(b"0.6, 0.61,0.62,0.63,0.64,0.65\r").unwrap();
/// assert_eq!(r.lengths[1], 0.61);
/// let e = parse_row(b"0.65m,0.66,0.64,0.67,0.65,0.66").unwrap_err();
/// assert_eq!(e.column, Some(1));
/// ```
pub fn parse_row(line: &[u8]) -> Result<Row, RowError> {
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    if line.len() > MAX_LINE_BYTES {
        return Err(error(
            None,
            format!("longer than the {MAX_LINE_BYTES}-byte limit of a batch line"),
        ));
    }
    if let Some(row) = parse_row_fast(line) {
        return Ok(row);
    }
    parse_row_cells(line)
}

/// The common case of [`parse_row`] in one pass: each number read where it starts and
/// followed by its comma, without splitting the line into cells first. `None` for
/// anything else (a bad cell, a value out of range, a wrong count of columns), which
/// [`parse_row_cells`] then refuses with its message. Where it gives a row, it is the row
/// [`parse_row_cells`] gives: a cell is blanks, exactly the bytes the float parser
/// consumed, blanks.
#[inline]
fn parse_row_fast(line: &[u8]) -> Option<Row> {
    let blank = |c: u8| matches!(c, b' ' | b'\t' | b'\r');
    let mut v = [0.0; 12];
    let (mut n, mut i) = (0, 0);
    loop {
        while i < line.len() && blank(line[i]) {
            i += 1;
        }
        let (x, used): (f64, usize) = fast_float2::parse_partial(&line[i..]).ok()?;
        i += used;
        while i < line.len() && blank(line[i]) {
            i += 1;
        }
        // The declared ranges of check_value: (0, MAX_SIZE] for a length, ±MAX_SIZE for a
        // coordinate, ±360 for an angle (NaN fails every comparison).
        let hi = if n < 9 { MAX_SIZE } else { 360.0 };
        if !(x.abs() <= hi && (n >= 6 || x > 0.0)) {
            return None;
        }
        v[n] = x;
        n += 1;
        if i == line.len() {
            break;
        }
        if line[i] != b',' || n == 12 {
            return None;
        }
        i += 1;
    }
    (n == 6 || n == 12).then(|| Row {
        lengths: std::array::from_fn(|i| v[i]),
        guess: (n == 12).then(|| std::array::from_fn(|i| v[6 + i])),
    })
}

/// [`parse_row`] cell by cell, with the message of the first bad cell.
fn parse_row_cells(line: &[u8]) -> Result<Row, RowError> {
    let mut v = [0.0; 12];
    let mut n = 0;
    for cell in line.split(|&b| b == b',') {
        if n == 12 {
            return Err(column_count_error(line.split(|&b| b == b',').count()));
        }
        let c = trim(cell);
        if c.is_empty() {
            return Err(error(Some(n + 1), "empty cell".to_string()));
        }
        let x: f64 = fast_float2::parse(c).map_err(|_| {
            error(
                Some(n + 1),
                format!("{} is not a number{}", quote(&lossy(c)), hint(c)),
            )
        })?;
        v[n] = check_value(n, x, || quote(&lossy(c)))?;
        n += 1;
    }
    if n != 6 && n != 12 {
        return Err(column_count_error(n));
    }
    Ok(Row {
        lengths: std::array::from_fn(|i| v[i]),
        guess: (n == 12).then(|| std::array::from_fn(|i| v[6 + i])),
    })
}

/// Classifies line `line_no` (from 1; a line without its `\n`). `content_seen` tells
/// whether a header or a data row came before: only the first line that is not skipped may
/// be the header.
pub fn parse_line(line: &[u8], line_no: usize, content_seen: bool) -> Result<Line, LineError> {
    let line = if line_no == 1 {
        line.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(line)
    } else {
        line
    };
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    if line.len() > MAX_LINE_BYTES {
        return Err(LineError {
            line: line_no,
            error: error(
                None,
                format!("longer than the {MAX_LINE_BYTES}-byte limit of a batch line"),
            ),
        });
    }
    if is_skipped(line) {
        return Ok(Line::Skip);
    }
    if !content_seen && is_header(trim(line)) {
        return Ok(Line::Header);
    }
    parse_row(line).map(Line::Row).map_err(|error| LineError {
        line: line_no,
        error,
    })
}

/// Every data row of a whole text table with its line number (from 1), or the first
/// refused line.
pub fn parse_text(text: &[u8]) -> Result<Vec<(usize, Row)>, LineError> {
    let mut rows = Vec::new();
    let mut seen = false;
    let body = text.strip_suffix(b"\n").unwrap_or(text);
    if text.is_empty() {
        return Ok(rows);
    }
    for (i, line) in body.split(|&b| b == b'\n').enumerate() {
        match parse_line(line, i + 1, seen)? {
            Line::Skip => {}
            Line::Header => seen = true,
            Line::Row(r) => {
                seen = true;
                rows.push((i + 1, r));
            }
        }
    }
    Ok(rows)
}

/// The values of one `.npy` row (6 or 12 float64) checked as a text row is.
pub fn row_from_values(v: &[f64]) -> Result<Row, RowError> {
    if v.len() != 6 && v.len() != 12 {
        return Err(column_count_error(v.len()));
    }
    for (k, &x) in v.iter().enumerate() {
        check_value(k, x, || number(x))?;
    }
    Ok(Row {
        lengths: std::array::from_fn(|i| v[i]),
        guess: (v.len() == 12).then(|| std::array::from_fn(|i| v[6 + i])),
    })
}

/// A row of `.npy` data: `8 × cols` little-endian float64 bytes.
pub fn npy_row(bytes: &[u8]) -> Result<Row, RowError> {
    let mut v = [0.0; 12];
    let n = bytes.len() / 8;
    if !bytes.len().is_multiple_of(8) || n > 12 {
        return Err(column_count_error(n));
    }
    for (x, b) in v.iter_mut().zip(bytes.chunks_exact(8)) {
        *x = f64::from_le_bytes(b.try_into().expect("8 bytes"));
    }
    row_from_values(&v[..n])
}

/// The first bytes of every `.npy` file.
pub const NPY_MAGIC: &[u8; 6] = b"\x93NUMPY";

/// The largest `.npy` header read, bytes.
pub const MAX_NPY_HEADER_BYTES: usize = 65_536;

/// Why a `.npy` header was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct NpyError(pub String);

fn npy_error(m: impl Into<String>) -> NpyError {
    NpyError(m.into())
}

/// The layout a `.npy` header describes: `rows × cols` float64 after `data_offset` bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NpyLayout {
    /// Rows of the array.
    pub rows: usize,
    /// Columns: 6 or 12.
    pub cols: usize,
    /// Bytes before the data (magic, version, header).
    pub data_offset: usize,
}

/// From the first 12 bytes of a `.npy` file (or fewer at its end), the size of the whole
/// preamble (magic, version, header length and header) that [`parse_npy_header`] needs.
pub fn npy_preamble_len(first: &[u8]) -> Result<usize, NpyError> {
    if first.len() < 10 || &first[..6] != NPY_MAGIC {
        return Err(npy_error("not a .npy file (no \\x93NUMPY magic)"));
    }
    let (len, fixed) = match first[6] {
        1 => (u16::from_le_bytes([first[8], first[9]]) as usize, 10),
        2 | 3 if first.len() >= 12 => (
            u32::from_le_bytes([first[8], first[9], first[10], first[11]]) as usize,
            12,
        ),
        v @ (2 | 3) => {
            return Err(npy_error(format!(
                "NPY format version {v}.{} needs a 4-byte header length after the version, \
                 and the file ends after {} bytes",
                first[7],
                first.len()
            )))
        }
        v => {
            return Err(npy_error(format!(
                "NPY format version {v}.{} is not read (1.0, 2.0 and 3.0 are)",
                first[7]
            )))
        }
    };
    if len > MAX_NPY_HEADER_BYTES {
        return Err(npy_error(format!(
            "a header of {len} bytes is above the {MAX_NPY_HEADER_BYTES}-byte limit"
        )));
    }
    Ok(fixed + len)
}

/// A tiny reader of the Python literal of a `.npy` header.
struct Lit<'a> {
    s: &'a [u8],
}

impl<'a> Lit<'a> {
    fn ws(&mut self) {
        while let [b' ' | b'\t' | b'\n' | b'\r', rest @ ..] = self.s {
            self.s = rest;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.ws();
        if self.s.first() == Some(&c) {
            self.s = &self.s[1..];
            true
        } else {
            false
        }
    }
    fn string(&mut self) -> Option<&'a [u8]> {
        self.ws();
        let q = *self.s.first()?;
        if q != b'\'' && q != b'"' {
            return None;
        }
        let end = self.s[1..].iter().position(|&b| b == q)?;
        let v = &self.s[1..1 + end];
        self.s = &self.s[end + 2..];
        Some(v)
    }
    fn word(&mut self) -> &'a [u8] {
        self.ws();
        let n = self
            .s
            .iter()
            .position(|b| !b.is_ascii_alphanumeric() && *b != b'_')
            .unwrap_or(self.s.len());
        let (w, rest) = self.s.split_at(n);
        self.s = rest;
        w
    }
}

/// Parses the preamble of a `.npy` file (the bytes [`npy_preamble_len`] asks for).
///
/// ```
/// use stewart_formats::batch::{npy_header, parse_npy_header};
/// let h = npy_header(3, 6);
/// let l = parse_npy_header(&h).unwrap();
/// assert_eq!((l.rows, l.cols, l.data_offset), (3, 6, h.len()));
/// ```
pub fn parse_npy_header(pre: &[u8]) -> Result<NpyLayout, NpyError> {
    let need = npy_preamble_len(pre)?;
    if pre.len() < need {
        return Err(npy_error("the file ends inside its header"));
    }
    let fixed = if pre[6] == 1 { 10 } else { 12 };
    let mut lit = Lit {
        s: &pre[fixed..need],
    };
    let bad =
        || npy_error("the header is not a dictionary of 'descr', 'fortran_order' and 'shape'");
    if !lit.eat(b'{') {
        return Err(bad());
    }
    let (mut descr, mut fortran, mut shape) = (None, None, None);
    loop {
        if lit.eat(b'}') {
            break;
        }
        let key = lit.string().ok_or_else(bad)?;
        if !lit.eat(b':') {
            return Err(bad());
        }
        match key {
            b"descr" => descr = Some(lit.string().ok_or_else(bad)?),
            b"fortran_order" => {
                fortran = Some(match lit.word() {
                    b"True" => true,
                    b"False" => false,
                    _ => return Err(bad()),
                })
            }
            b"shape" => {
                if !lit.eat(b'(') {
                    return Err(bad());
                }
                let mut dims = Vec::new();
                while !lit.eat(b')') {
                    let w = lit.word();
                    let d: usize = std::str::from_utf8(w)
                        .ok()
                        .and_then(|w| w.parse().ok())
                        .ok_or_else(bad)?;
                    if dims.len() == 3 {
                        return Err(npy_error("an array of more than 3 dimensions"));
                    }
                    dims.push(d);
                    if !lit.eat(b',') && !lit.s.starts_with(b")") {
                        lit.ws();
                        if !lit.s.starts_with(b")") {
                            return Err(bad());
                        }
                    }
                }
                shape = Some(dims);
            }
            other => {
                return Err(npy_error(format!(
                    "unknown header key {}",
                    quote(&lossy(other))
                )))
            }
        }
        if !lit.eat(b',') {
            if lit.eat(b'}') {
                break;
            }
            return Err(bad());
        }
    }
    let (Some(descr), Some(fortran), Some(shape)) = (descr, fortran, shape) else {
        return Err(bad());
    };
    if descr != b"<f8" {
        return Err(npy_error(format!(
            "dtype {} is not read: the array must be float64, little-endian ('<f8'; numpy: a.astype('<f8'))",
            quote(&lossy(descr))
        )));
    }
    if fortran {
        return Err(npy_error(
            "a Fortran-ordered array is not read (numpy: np.save(f, np.ascontiguousarray(a)))",
        ));
    }
    match shape[..] {
        [rows, cols @ (6 | 12)] => Ok(NpyLayout {
            rows,
            cols,
            data_offset: need,
        }),
        _ => Err(npy_error(format!(
            "shape {shape:?}: expected (N, 6) lengths l1..l6 or (N, 12) lengths and guesses"
        ))),
    }
}

/// The NPY 1.0 preamble of a `rows × cols` C-ordered float64 little-endian array, padded
/// with spaces to a multiple of 64 bytes as numpy writes it.
pub fn npy_header(rows: usize, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + dict.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(NPY_MAGIC);
    out.extend_from_slice(&[1, 0]);
    out.extend_from_slice(&((total - 10) as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// A solved pose, as written to a batch's output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseRecord {
    /// Position (m) and roll, pitch, yaw (degrees).
    pub xyz_rpy_deg: [f64; 6],
    /// Unit quaternion `[w, x, y, z]`, `w >= 0`.
    pub quaternion: [f64; 4],
    /// Largest leg-length error, m.
    pub residual_m: f64,
    /// Newton iterations.
    pub iterations: usize,
}

/// Appends the shortest decimal form of `x` that reads back as the same `f64`.
///
/// ```
/// let mut out = Vec::new();
/// stewart_formats::batch::write_number(&mut out, 0.1 + 0.2);
/// assert_eq!(out, b"0.30000000000000004");
/// ```
#[inline]
pub fn write_number(out: &mut Vec<u8>, x: f64) {
    let mut b = zmij::Buffer::new();
    out.extend_from_slice(b.format(x).as_bytes());
}

/// Appends the decimal digits of `n`.
#[inline]
pub fn write_count(out: &mut Vec<u8>, mut n: usize) {
    let mut d = [0u8; 20];
    let mut i = d.len();
    loop {
        i -= 1;
        d[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    out.extend_from_slice(&d[i..]);
}

/// Appends one CSV line of [`POSE_COLUMNS`] (`None`: a failed row, empty cells and
/// `failed`).
pub fn write_pose_csv(out: &mut Vec<u8>, pose: Option<&PoseRecord>) {
    match pose {
        Some(p) => {
            for x in p.xyz_rpy_deg.iter().chain(&p.quaternion) {
                write_number(out, *x);
                out.push(b',');
            }
            write_number(out, p.residual_m);
            out.push(b',');
            write_count(out, p.iterations);
            out.extend_from_slice(b",ok\n");
        }
        None => out.extend_from_slice(b",,,,,,,,,,,,failed\n"),
    }
}

/// Appends one `.npy` row of [`POSE_COLUMNS`]: 13 little-endian float64 (`None`: NaN
/// and status 0).
pub fn write_pose_npy(out: &mut Vec<u8>, pose: Option<&PoseRecord>) {
    let mut cells = [f64::NAN; 13];
    match pose {
        Some(p) => {
            cells[..6].copy_from_slice(&p.xyz_rpy_deg);
            cells[6..10].copy_from_slice(&p.quaternion);
            cells[10] = p.residual_m;
            cells[11] = p.iterations as f64;
            cells[12] = 1.0;
        }
        None => cells[12] = 0.0,
    }
    // One append of the whole row rather than thirteen of eight bytes.
    let mut bytes = [0u8; 8 * 13];
    for (b, x) in bytes.chunks_exact_mut(8).zip(cells) {
        b.copy_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&bytes);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The one-pass reader gives, where it gives a row, the row of the cell-by-cell one,
    /// and declines every line that one refuses.
    #[test]
    fn the_fast_row_reader_agrees_with_the_cell_reader() {
        let lines: &[&[u8]] = &[
            b"0.6,0.61,0.62,0.63,0.64,0.65",
            b" 0.6 ,\t0.61,0.62 ,0.63,0.64,0.65 ",
            b"0.6,0.61,0.62,0.63,0.64,0.65\r",
            b"6e-1,61E-2,.62,0.63,+0.64,0.6500000000000000000000001",
            b"0.6,0.61,0.62,0.63,0.64,0.65,0,0,0.6,0,-0,1e2",
            b"0.6,0.61,0.62,0.63,0.64,0.65,",
            b",0.6,0.61,0.62,0.63,0.64,0.65",
            b"0.6,0.61,,0.63,0.64,0.65",
            b"0.6,0.61,0.62,0.63,0.64",
            b"0.6,0.61,0.62,0.63,0.64,0.65,1",
            b"0.6,0.61,0.62,0.63,0.64,0.65,0,0,0.6,0,0,0,1",
            b"0.65m,0.66,0.64,0.67,0.65,0.66",
            b"0.6 5,0.66,0.64,0.67,0.65,0.66",
            b"1e,0.66,0.64,0.67,0.65,0.66",
            b"0x1,0.66,0.64,0.67,0.65,0.66",
            b"inf,0.66,0.64,0.67,0.65,0.66",
            b"0.6,0.61,0.62,0.63,0.64,nan",
            b"0.6,0.61,0.62,0.63,0.64,0.65,0,0,infinity,0,0,0",
            b"-0.6,0.61,0.62,0.63,0.64,0.65",
            b"0,0.61,0.62,0.63,0.64,0.65",
            b"0.6;0.61;0.62;0.63;0.64;0.65",
            b"",
            b" ",
            b"1e400,0.61,0.62,0.63,0.64,0.65",
            b"1e-400,0.61,0.62,0.63,0.64,0.65",
        ];
        for line in lines {
            let slow = super::parse_row_cells(line);
            match super::parse_row_fast(line) {
                Some(fast) => {
                    let slow = slow.unwrap();
                    let bits = |r: &super::Row| {
                        let g = r.guess.unwrap_or([f64::NAN; 6]);
                        r.lengths
                            .iter()
                            .chain(&g)
                            .map(|x| x.to_bits())
                            .collect::<Vec<_>>()
                    };
                    assert_eq!(
                        bits(&fast),
                        bits(&slow),
                        "{}",
                        String::from_utf8_lossy(line)
                    );
                }
                None => assert!(
                    slow.is_err(),
                    "declined a good row: {}",
                    String::from_utf8_lossy(line)
                ),
            }
        }
        // And on many shortest round-trip rows.
        let mut x = 0.5f64;
        for _ in 0..2000 {
            let row: Vec<f64> = (0..12)
                .map(|k| {
                    x = (x * 3.7 + 0.123).fract();
                    if k < 6 {
                        x + 1e-3
                    } else {
                        x - 0.5
                    }
                })
                .collect();
            for cols in [6, 12] {
                let text: Vec<String> = row[..cols].iter().map(|v| v.to_string()).collect();
                let line = text.join(",");
                let fast = super::parse_row_fast(line.as_bytes()).expect("a good row");
                let slow = super::parse_row_cells(line.as_bytes()).unwrap();
                assert_eq!(fast.lengths, slow.lengths);
                assert_eq!(fast.guess, slow.guess);
                assert_eq!(fast.lengths[..], row[..6]);
            }
        }
    }

    #[test]
    fn header_rule_and_refused_first_lines() {
        let rows = parse_text(
            b"\xEF\xBB\xBF# made by hand\n l1 , l2,l3,l4,l5,l6,x,y,z,roll,pitch,yaw\r\n\n0.6,0.61,0.62,0.63,0.64,0.65\n0.6,0.6,0.6,0.6,0.6,0.6, 0,0,0.6,0,0,0",
        )
        .unwrap();
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].0, 4);
        assert_eq!(rows[1].1.guess, Some([0.0, 0.0, 0.6, 0.0, 0.0, 0.0]));
        for (text, needle) in [
            ("0.65;0.66;0.64;0.67;0.65;0.66", "line 1: column 1: \"0.65;0.66;0.64;0.67;0.65;0.66\" is not a number (cells are separated by commas, not semicolons)"),
            ("0.65\t0.66\t0.64\t0.67\t0.65\t0.66", "line 1: column 1:"),
            ("\"0.65\",\"0.66\",0.64,0.67,0.65,0.66", "line 1: column 1: \"\\\"0.65\\\"\" is not a number (cells are plain numbers, not quoted)"),
            ("hello world", "line 1: column 1: \"hello world\" is not a number"),
            ("0.65m,0.66m,0.64,0.67,0.65,0.66\n0.6,0.6,0.6,0.6,0.6,0.6", "line 1: column 1: \"0.65m\" is not a number (lengths in metres"),
            ("l1,l2,l3,l4,l5", "line 1: column 1: \"l1\""),
            ("L1,L2,L3,L4,L5,L6", "line 1: column 1: \"L1\""),
            ("0.6,0.6,0.6,0.6,0.6,0.6\nl1,l2,l3,l4,l5,l6", "line 2: column 1: \"l1\""),
            ("0.6,0.6,0.6", "line 1: expected 6 columns"),
            ("0.6,0.6,0.6,0.6,0.6,0.6,1", "line 1: expected 6 columns l1..l6 (optionally followed by 6 guess columns x,y,z,roll,pitch,yaw), got 7"),
            ("0.6,0.6,0.6,0.6,0.6,0.6,0,0,0,0,0,0,0", "line 1: expected 6 columns l1..l6 (optionally followed by 6 guess columns x,y,z,roll,pitch,yaw), got 13"),
            ("0.6,0.6,,0.6,0.6,0.6", "line 1: column 3: empty cell"),
            ("0.6,0.6,nan,0.6,0.6,0.6", "line 1: column 3: \"nan\" must be a finite number"),
            ("0.6,0.6,0.6,-0.6,0.6,0.6", "line 1: column 4: l4 = \"-0.6\" must be a finite number in (0, 1e6] m"),
            ("1e300,0.6,0.6,0.6,0.6,0.6", "line 1: column 1: l1 = \"1e300\" must be a finite number in (0, 1e6] m"),
            ("0.6,0.6,0.6,0.6,0.6,0.6,1e300,0,0.6,0,0,0", "line 1: column 7: x = \"1e300\" must be a finite number in [-1e6, 1e6] m"),
            ("0.6,0.6,0.6,0.6,0.6,0.6,0,0,0.6,0,0,1e7", "line 1: column 12: yaw = \"1e7\" must be a finite number in [-360, 360] deg"),
            ("0.6,0.6,0.6,0.6,0.6,0.6,0,0,inf,0,0,0", "line 1: column 9: \"inf\" must be a finite number"),
        ] {
            let e = parse_text(text.as_bytes()).unwrap_err().to_string();
            assert!(e.starts_with(needle), "{text:?}: {e}");
        }
        // Quoted input is bounded in messages.
        let long = format!("{},0.6,0.6,0.6,0.6,0.6", "9x".repeat(1000));
        let e = parse_text(long.as_bytes()).unwrap_err().to_string();
        assert!(e.len() < 200, "{e}");
        // A line over the cap.
        let long = format!("0.6{},0.6,0.6,0.6,0.6,0.6", "0".repeat(MAX_LINE_BYTES));
        let e = parse_text(long.as_bytes()).unwrap_err().to_string();
        assert_eq!(e, "line 1: longer than the 4096-byte limit of a batch line");
        assert_eq!(parse_text(b"").unwrap(), vec![]);
        assert_eq!(parse_text(b"l1,l2,l3,l4,l5,l6\n").unwrap(), vec![]);
    }

    #[test]
    fn numbers_read_back_as_written() {
        // Shortest round trip, as std's parser reads it, across magnitudes.
        let mut out = Vec::new();
        for x in [
            0.1,
            1.0 / 3.0,
            1e-300,
            6.02e23,
            -0.0,
            5e-324,
            f64::MAX,
            0.65,
        ] {
            out.clear();
            write_number(&mut out, x);
            let s = std::str::from_utf8(&out).unwrap();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            let back: f64 = fast_float2::parse(s).unwrap();
            assert_eq!(back.to_bits(), x.to_bits());
        }
        for n in [0, 7, 10, 12345, usize::MAX] {
            out.clear();
            write_count(&mut out, n);
            assert_eq!(std::str::from_utf8(&out).unwrap(), n.to_string());
        }
    }

    #[test]
    fn npy_header_round_trip_and_refusals() {
        let h = npy_header(1_000_000, 13);
        assert_eq!(h.len() % 64, 0);
        assert_eq!(&h[..8], b"\x93NUMPY\x01\x00");
        assert_eq!(u16::from_le_bytes([h[8], h[9]]) as usize, h.len() - 10);
        assert!(h.ends_with(b"\n"));
        let text = std::str::from_utf8(&h[10..]).unwrap();
        assert!(
            text.starts_with("{'descr': '<f8', 'fortran_order': False, 'shape': (1000000, 13), }")
        );
        assert!(parse_npy_header(&h).is_err(), "13 columns are not input");
        let l = parse_npy_header(&npy_header(5, 12)).unwrap();
        assert_eq!((l.rows, l.cols), (5, 12));
        // numpy's own spelling, version 2.0, another key order.
        let dict = b"{'shape': (2, 6), 'fortran_order': False, 'descr': '<f8'}";
        let mut v2 = b"\x93NUMPY\x02\x00".to_vec();
        v2.extend_from_slice(&(dict.len() as u32 + 1).to_le_bytes());
        v2.extend_from_slice(dict);
        v2.push(b'\n');
        let l = parse_npy_header(&v2).unwrap();
        assert_eq!((l.rows, l.cols, l.data_offset), (2, 6, v2.len()));
        let with = |d: &str| {
            let mut p = b"\x93NUMPY\x01\x00".to_vec();
            p.extend_from_slice(&(d.len() as u16).to_le_bytes());
            p.extend_from_slice(d.as_bytes());
            parse_npy_header(&p).map(|l| (l.rows, l.cols))
        };
        assert_eq!(
            with("{'descr': '<f8', 'fortran_order': False, 'shape': (0, 6), }"),
            Ok((0, 6))
        );
        for (d, needle) in [
            (
                "{'descr': '>f8', 'fortran_order': False, 'shape': (2, 6), }",
                "dtype \">f8\"",
            ),
            (
                "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 6), }",
                "float64",
            ),
            (
                "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 6), }",
                "Fortran",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (6,), }",
                "shape [6]",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 7), }",
                "shape [2, 7]",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False}",
                "not a dictionary",
            ),
            (
                "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 6), 'x': 1}",
                "unknown header key",
            ),
            ("[]", "not a dictionary"),
        ] {
            let e = with(d).unwrap_err().to_string();
            assert!(e.contains(needle), "{d}: {e}");
        }
        assert!(npy_preamble_len(b"l1,l2,l3,l4").is_err());
        assert!(npy_preamble_len(b"\x93NUMPY\x04\x00\x00\x00")
            .unwrap_err()
            .0
            .contains("version 4.0"));
        // A version 2.0 file cut after 10 bytes: its header length is missing, not its
        // version unknown.
        let cut = npy_preamble_len(b"\x93NUMPY\x02\x00\x10\x00")
            .unwrap_err()
            .0;
        assert!(
            cut.contains("needs a 4-byte header length") && cut.contains("after 10 bytes"),
            "{cut}"
        );
        assert!(!cut.contains("is not read"), "{cut}");
    }

    #[test]
    fn npy_rows_are_checked_like_text_rows() {
        let bytes: Vec<u8> = [0.6f64, 0.6, 0.6, 0.6, 0.0, 0.6]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let e = npy_row(&bytes).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column 5: l5 = 0 must be a finite number in (0, 1e6] m"
        );
        let ok: Vec<u8> = [0.6f64; 12].iter().flat_map(|x| x.to_le_bytes()).collect();
        assert_eq!(npy_row(&ok).unwrap().guess, Some([0.6; 6]));
        let mut out = Vec::new();
        write_pose_npy(&mut out, None);
        assert_eq!(out.len(), 13 * 8);
        assert!(f64::from_le_bytes(out[..8].try_into().unwrap()).is_nan());
        assert_eq!(f64::from_le_bytes(out[96..].try_into().unwrap()), 0.0);
    }

    fn valid_row() -> impl Strategy<Value = String> {
        proptest::collection::vec(0.01f64..2.0, 6).prop_map(|v| {
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(",")
        })
    }

    proptest! {
        #[test]
        fn random_bytes_parse_or_name_a_line(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
            let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
            if let Err(e) = parse_text(&bytes) {
                prop_assert!(e.line >= 1 && e.line <= lines, "{e}");
                prop_assert!(e.to_string().len() < 400, "{e}");
            }
            let _ = npy_preamble_len(&bytes).map(|_| parse_npy_header(&bytes));
            let _ = npy_row(&bytes[..bytes.len().min(96) / 8 * 8]);
        }

        #[test]
        fn mutated_valid_rows_parse_or_name_a_line(
            rows in proptest::collection::vec(valid_row(), 1..8),
            edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 0..6),
        ) {
            let mut text = rows.join("\n").into_bytes();
            for (at, byte, kind) in edits {
                if text.is_empty() { break; }
                let i = at.index(text.len());
                match kind {
                    0 => text[i] = byte,
                    1 => text.insert(i, byte),
                    _ => { text.remove(i); }
                }
            }
            let lines = text.iter().filter(|&&b| b == b'\n').count() + 1;
            match parse_text(&text) {
                Ok(parsed) => {
                    for (line, r) in parsed {
                        prop_assert!(line >= 1 && line <= lines);
                        prop_assert!(r.lengths.iter().all(|l| l.is_finite() && *l > 0.0));
                    }
                }
                Err(e) => prop_assert!(e.line >= 1 && e.line <= lines, "{e}"),
            }
        }
    }
}
