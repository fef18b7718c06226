//! Reading a TOML document table by table, key by key, with the line of everything read.
//!
//! A [`Section`] hands out the keys its caller asks for and, in [`Section::finish`],
//! refuses every key it was not asked for, with its line and the names it knows. So the
//! known names of a table are exactly the ones its reader reads: there is no second list
//! to keep in step. Every value read leaves its line in the document's map, so that an
//! error found later (by a library's validation, naming the field) still points at it.

use crate::error::{FormatError, Result};
use crate::text::quote;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::ops::Range;
use stewart_kinematics::fmt::number;
use toml_edit::{ImDocument, Item, TableLike, Value};

/// A number read from a file and the line it was on.
type NumberAt = (f64, Option<usize>);

/// The longest message kept from the TOML parser (its messages may quote input).
const PARSER_MESSAGE_CHARS: usize = 160;

/// A parsed document.
pub(crate) struct Doc {
    origin: String,
    line_starts: Vec<usize>,
    root: ImDocument<String>,
    lines: RefCell<BTreeMap<String, usize>>,
}

impl Doc {
    /// Parses `text`; a syntax error gives its line.
    pub(crate) fn parse(text: &str, origin: &str) -> Result<Doc> {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let root = ImDocument::parse(text.to_string()).map_err(|e| {
            let line = e.span().map(|s| line_of(&line_starts, s.start));
            let msg = e.message().trim().replace('\n', " ");
            let msg = if msg.chars().count() > PARSER_MESSAGE_CHARS {
                let cut: String = msg.chars().take(PARSER_MESSAGE_CHARS).collect();
                format!("{cut}…")
            } else {
                msg
            };
            FormatError::at(origin, line, format!("not valid TOML: {msg}"))
        })?;
        Ok(Doc {
            origin: origin.to_string(),
            line_starts,
            root,
            lines: RefCell::new(BTreeMap::new()),
        })
    }

    /// The whole document as a section (its keys named without a prefix).
    pub(crate) fn root(&self) -> Section<'_> {
        Section {
            doc: self,
            path: String::new(),
            table: self.root.as_table(),
            line: None,
            asked: Vec::new(),
        }
    }

    /// The file's name for messages.
    pub(crate) fn origin(&self) -> &str {
        &self.origin
    }

    fn line(&self, span: Option<Range<usize>>) -> Option<usize> {
        span.map(|s| line_of(&self.line_starts, s.start))
    }

    /// An error at `line`.
    pub(crate) fn error(&self, line: Option<usize>, message: impl Into<String>) -> FormatError {
        FormatError::at(&self.origin, line, message)
    }

    /// The lines of every field read so far.
    pub(crate) fn into_lines(self) -> Lines {
        Lines {
            origin: self.origin,
            lines: self.lines.into_inner(),
        }
    }

    /// The line of `field` (or of the nearest enclosing field that was read).
    pub(crate) fn line_of_field(&self, field: &str) -> Option<usize> {
        nearest(&self.lines.borrow(), field)
    }
}

/// The lines of the fields of a document, kept after it was read, for errors found later.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Lines {
    origin: String,
    lines: BTreeMap<String, usize>,
}

impl Lines {
    /// Lines of nothing, for values that come from no file.
    pub fn none(origin: &str) -> Lines {
        Lines {
            origin: origin.to_string(),
            lines: BTreeMap::new(),
        }
    }

    /// The file's name for messages.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The line of `field` (dotted as in the file, `cables[3].ea`), or of the nearest
    /// enclosing field that was read.
    pub fn line_of(&self, field: &str) -> Option<usize> {
        nearest(&self.lines, field)
    }

    /// An error about `field`, at its line.
    pub fn error(&self, field: &str, message: impl Into<String>) -> FormatError {
        FormatError::at(&self.origin, self.line_of(field), message)
    }
}

fn nearest(lines: &BTreeMap<String, usize>, field: &str) -> Option<usize> {
    let mut f = field;
    loop {
        if let Some(l) = lines.get(f) {
            return Some(*l);
        }
        let cut = f.rfind(['.', '['])?;
        f = &f[..cut];
        if f.is_empty() {
            return None;
        }
    }
}

fn line_of(starts: &[usize], offset: usize) -> usize {
    match starts.binary_search(&offset) {
        Ok(i) => i + 1,
        Err(i) => i,
    }
}

/// What a TOML item is, for messages.
fn kind(item: &Item) -> &'static str {
    match item {
        Item::None => "nothing",
        Item::Table(_) => "a table",
        Item::ArrayOfTables(_) => "an array of tables",
        Item::Value(v) => value_kind(v),
    }
}

fn value_kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::InlineTable(_) => "a table",
    }
}

fn as_number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

/// One table of a document being read.
pub(crate) struct Section<'d> {
    doc: &'d Doc,
    /// Dotted path of the table (`sensors`, `robot.rings`, `cables[3]`; empty at the root).
    path: String,
    table: &'d dyn TableLike,
    line: Option<usize>,
    asked: Vec<&'static str>,
}

impl<'d> Section<'d> {
    /// The document.
    pub(crate) fn doc(&self) -> &'d Doc {
        self.doc
    }

    /// The dotted name of `key` in this table.
    pub(crate) fn field(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// This table's name in messages: `[sensors]`, or `the top level`.
    pub(crate) fn name(&self) -> String {
        if self.path.is_empty() {
            "the top level".to_string()
        } else {
            format!("[{}]", self.path)
        }
    }

    /// The line of this table's header, if it has one.
    pub(crate) fn line(&self) -> Option<usize> {
        self.line
    }

    /// Whether the table has `key` (does not count as reading it).
    pub(crate) fn has(&self, key: &str) -> bool {
        self.table.get(key).is_some_and(|i| !i.is_none())
    }

    /// An error at this table's header.
    pub(crate) fn error(&self, message: impl Into<String>) -> FormatError {
        self.doc.error(self.line, message)
    }

    /// An error about `key` of this table, at its line (or the table's).
    pub(crate) fn error_at(&self, key: &str, message: impl Into<String>) -> FormatError {
        let line = self.key_line(key).or(self.line);
        self.doc.error(line, message)
    }

    fn key_line(&self, key: &str) -> Option<usize> {
        let (k, item) = self.table.get_key_value(key)?;
        self.doc
            .line(item.span())
            .or_else(|| self.doc.line(k.span()))
    }

    /// Marks `key` as known and returns its item and line.
    fn take(&mut self, key: &'static str) -> Option<(&'d Item, Option<usize>)> {
        if !self.asked.contains(&key) {
            self.asked.push(key);
        }
        let table: &'d dyn TableLike = self.table;
        let (k, item) = table.get_key_value(key)?;
        if item.is_none() {
            return None;
        }
        let line = self
            .doc
            .line(item.span())
            .or_else(|| self.doc.line(k.span()))
            .or(self.line);
        if let Some(l) = line {
            self.doc.lines.borrow_mut().insert(self.field(key), l);
        }
        Some((item, line))
    }

    fn type_error(&self, key: &str, line: Option<usize>, want: &str, item: &Item) -> FormatError {
        self.doc.error(
            line,
            format!("{} must be {want}, not {}", self.field(key), kind(item)),
        )
    }

    /// Marks `key` as known without reading it.
    #[cfg(test)]
    pub(crate) fn allow(&mut self, key: &'static str) {
        let _ = self.take(key);
    }

    /// A required number.
    pub(crate) fn f64(&mut self, key: &'static str) -> Result<f64> {
        match self.opt_f64(key)? {
            Some(v) => Ok(v),
            None => Err(self.missing(key)),
        }
    }

    /// The error for a required key that is missing: a key of the table that was not asked
    /// for and is spelt like it is named as the typo it likely is.
    pub(crate) fn missing(&self, key: &str) -> FormatError {
        for (k, item) in self.table.iter() {
            if item.is_none() || self.asked.contains(&k) || !close(k, key) {
                continue;
            }
            return self.error_at(
                k,
                format!(
                    "unknown key {} in {} (did you mean {key}?)",
                    quote_key(&self.field(k)),
                    self.name()
                ),
            );
        }
        self.error(format!("missing key {} in {}", key, self.name()))
    }

    /// An optional number (a TOML float or integer).
    pub(crate) fn opt_f64(&mut self, key: &'static str) -> Result<Option<f64>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        match item.as_value().and_then(as_number) {
            Some(v) => Ok(Some(v)),
            None => Err(self.type_error(key, line, "a number", item)),
        }
    }

    /// A number with a default.
    pub(crate) fn f64_or(&mut self, key: &'static str, default: f64) -> Result<f64> {
        Ok(self.opt_f64(key)?.unwrap_or(default))
    }

    /// An optional integer in `lo..=hi`.
    pub(crate) fn opt_int(&mut self, key: &'static str, lo: i64, hi: i64) -> Result<Option<i64>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        let Some(v) = item.as_value().and_then(Value::as_integer) else {
            return Err(self.type_error(key, line, "an integer", item));
        };
        if !(lo..=hi).contains(&v) {
            return Err(self.doc.error(
                line,
                format!("{} = {v} must be in {lo}..={hi}", self.field(key)),
            ));
        }
        Ok(Some(v))
    }

    /// An optional seed (an integer >= 0).
    pub(crate) fn opt_seed(&mut self, key: &'static str) -> Result<Option<u64>> {
        Ok(self.opt_int(key, 0, i64::MAX)?.map(|v| v as u64))
    }

    /// An optional boolean.
    pub(crate) fn opt_bool(&mut self, key: &'static str) -> Result<Option<bool>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        match item.as_value().and_then(Value::as_bool) {
            Some(v) => Ok(Some(v)),
            None => Err(self.type_error(key, line, "true or false", item)),
        }
    }

    /// An optional string, with its line.
    pub(crate) fn opt_str(
        &mut self,
        key: &'static str,
    ) -> Result<Option<(&'d str, Option<usize>)>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        match item.as_value().and_then(Value::as_str) {
            Some(v) => Ok(Some((v, line))),
            None => Err(self.type_error(key, line, "a string", item)),
        }
    }

    /// An optional string that must be one of `names`.
    pub(crate) fn opt_choice(
        &mut self,
        key: &'static str,
        names: &[&'static str],
    ) -> Result<Option<&'static str>> {
        let Some((s, line)) = self.opt_str(key)? else {
            return Ok(None);
        };
        match names.iter().find(|n| **n == s) {
            Some(n) => Ok(Some(n)),
            None => Err(self.doc.error(
                line,
                format!(
                    "{} = {} must be one of {}",
                    self.field(key),
                    quote(s),
                    names.join(", ")
                ),
            )),
        }
    }

    /// The values of an array of numbers of at most `max` entries, with their lines.
    fn numbers(&mut self, key: &'static str, max: usize) -> Result<Option<Vec<NumberAt>>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        let Some(array) = item.as_value().and_then(Value::as_array) else {
            return Err(self.type_error(key, line, "an array of numbers", item));
        };
        if array.len() > max {
            return Err(self.doc.error(
                line,
                format!(
                    "{} has {} entries, at most {max} expected",
                    self.field(key),
                    array.len()
                ),
            ));
        }
        let mut out = Vec::with_capacity(array.len());
        for (i, v) in array.iter().enumerate() {
            let l = self.doc.line(v.span()).or(line);
            match as_number(v) {
                Some(x) => out.push((x, l)),
                None => {
                    return Err(self.doc.error(
                        l,
                        format!(
                            "{}[{i}] must be a number, not {}",
                            self.field(key),
                            value_kind(v)
                        ),
                    ))
                }
            }
        }
        Ok(Some(out))
    }

    /// An optional list of at most `max` numbers.
    pub(crate) fn opt_list(&mut self, key: &'static str, max: usize) -> Result<Option<Vec<f64>>> {
        Ok(self
            .numbers(key, max)?
            .map(|v| v.into_iter().map(|(x, _)| x).collect()))
    }

    /// An optional array of exactly `N` numbers.
    pub(crate) fn opt_array<const N: usize>(
        &mut self,
        key: &'static str,
    ) -> Result<Option<[f64; N]>> {
        let Some(v) = self.numbers(key, N)? else {
            return Ok(None);
        };
        if v.len() != N {
            return Err(self.error_at(
                key,
                format!("{} has {} entries, expected {N}", self.field(key), v.len()),
            ));
        }
        Ok(Some(std::array::from_fn(|i| v[i].0)))
    }

    /// A required array of exactly `N` numbers.
    pub(crate) fn array<const N: usize>(&mut self, key: &'static str) -> Result<[f64; N]> {
        match self.opt_array(key)? {
            Some(v) => Ok(v),
            None => Err(self.missing(key)),
        }
    }

    /// An array of `N` numbers with a default.
    pub(crate) fn array_or<const N: usize>(
        &mut self,
        key: &'static str,
        d: [f64; N],
    ) -> Result<[f64; N]> {
        Ok(self.opt_array(key)?.unwrap_or(d))
    }

    /// An optional array of at most `max` points `[x, y, z]`; each point's line is kept
    /// (`key[i]`).
    pub(crate) fn opt_points(
        &mut self,
        key: &'static str,
        max: usize,
    ) -> Result<Option<Vec<[f64; 3]>>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        let Some(array) = item.as_value().and_then(Value::as_array) else {
            return Err(self.type_error(key, line, "an array of [x, y, z] points", item));
        };
        if array.len() > max {
            return Err(self.doc.error(
                line,
                format!(
                    "{} has {} points, at most {max} expected",
                    self.field(key),
                    array.len()
                ),
            ));
        }
        let field = self.field(key);
        let mut out = Vec::with_capacity(array.len());
        for (i, p) in array.iter().enumerate() {
            let l = self.doc.line(p.span()).or(line);
            let bad = |what: &str| {
                self.doc.error(
                    l,
                    format!("{field}[{i}] must be a point [x, y, z], not {what}"),
                )
            };
            let Some(xyz) = p.as_array() else {
                return Err(bad(value_kind(p)));
            };
            if xyz.len() != 3 {
                return Err(bad(&format!("{} numbers", xyz.len())));
            }
            let mut q = [0.0; 3];
            for (k, v) in xyz.iter().enumerate() {
                q[k] = as_number(v).ok_or_else(|| bad(&format!("{} at {k}", value_kind(v))))?;
            }
            if let Some(l) = l {
                self.doc
                    .lines
                    .borrow_mut()
                    .insert(format!("{field}[{i}]"), l);
            }
            out.push(q);
        }
        Ok(Some(out))
    }

    /// An optional sub-table (a `[header]` table or an inline table).
    pub(crate) fn opt_table(&mut self, key: &'static str) -> Result<Option<Section<'d>>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        match item.as_table_like() {
            Some(t) => Ok(Some(Section {
                doc: self.doc,
                path: self.field(key),
                table: t,
                line,
                asked: Vec::new(),
            })),
            None => Err(self.type_error(key, line, "a table", item)),
        }
    }

    /// A required sub-table.
    pub(crate) fn table(&mut self, key: &'static str) -> Result<Section<'d>> {
        match self.opt_table(key)? {
            Some(t) => Ok(t),
            None => Err(self.error(format!("missing table [{}]", self.field(key)))),
        }
    }

    /// An optional array of at most `max` tables (`[[key]]`, or an array of inline tables).
    pub(crate) fn opt_tables(
        &mut self,
        key: &'static str,
        max: usize,
    ) -> Result<Option<Vec<Section<'d>>>> {
        let Some((item, line)) = self.take(key) else {
            return Ok(None);
        };
        let field = self.field(key);
        let too_many = |n: usize| {
            self.doc.error(
                line,
                format!("{field} has {n} entries, at most {max} expected"),
            )
        };
        let mut out = Vec::new();
        match item {
            Item::ArrayOfTables(a) => {
                if a.len() > max {
                    return Err(too_many(a.len()));
                }
                for (i, t) in a.iter().enumerate() {
                    out.push(Section {
                        doc: self.doc,
                        path: format!("{field}[{i}]"),
                        table: t,
                        line: self.doc.line(t.span()).or(line),
                        asked: Vec::new(),
                    });
                }
            }
            Item::Value(Value::Array(a)) => {
                if a.len() > max {
                    return Err(too_many(a.len()));
                }
                for (i, v) in a.iter().enumerate() {
                    let Some(t) = v.as_inline_table() else {
                        return Err(self.doc.error(
                            self.doc.line(v.span()).or(line),
                            format!("{field}[{i}] must be a table, not {}", value_kind(v)),
                        ));
                    };
                    out.push(Section {
                        doc: self.doc,
                        path: format!("{field}[{i}]"),
                        table: t,
                        line: self.doc.line(v.span()).or(line),
                        asked: Vec::new(),
                    });
                }
            }
            other => return Err(self.type_error(key, line, "an array of tables", other)),
        }
        for s in &out {
            if let Some(l) = s.line {
                self.doc.lines.borrow_mut().insert(s.path.clone(), l);
            }
        }
        Ok(Some(out))
    }

    /// Refuses every key of the table that was not read, naming it with its line and the
    /// names the table knows.
    pub(crate) fn finish(self) -> Result<()> {
        for (key, item) in self.table.iter() {
            if item.is_none() || self.asked.contains(&key) {
                continue;
            }
            let line = self.key_line(key).or(self.line);
            let what = match item {
                Item::Table(_) | Item::ArrayOfTables(_) => {
                    format!("unknown table [{}]", quote_key(&self.field(key)))
                }
                Item::Value(Value::InlineTable(_)) => {
                    format!("unknown table {}", quote_key(&self.field(key)))
                }
                _ => format!("unknown key {}", quote_key(&self.field(key))),
            };
            let known = if self.asked.is_empty() {
                "it takes no keys".to_string()
            } else {
                format!("known: {}", self.asked.join(", "))
            };
            return Err(self
                .doc
                .error(line, format!("{what} in {} ({known})", self.name())));
        }
        Ok(())
    }
}

/// Whether `a` is within two edits of `b` (both short).
fn close(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a.len() > 64 || b.len() > 64 || a.len().abs_diff(b.len()) > 2 {
        return false;
    }
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()] <= 2
}

/// A dotted key for a message: as it is when it is short and plain, else quoted and cut.
fn quote_key(k: &str) -> String {
    let plain = k.chars().count() <= crate::text::QUOTE_CHARS
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '[' | ']'));
    if plain {
        k.to_string()
    } else {
        quote(k)
    }
}

/// `field = value rule` with the value printed short.
pub(crate) fn range_message(field: &str, value: f64, rule: &str) -> String {
    format!("{field} = {} {rule}", number(value))
}

/// Checks `lo <= value <= hi` (finite), naming `field` at its line in `s`.
pub(crate) fn check_range(
    s: &Section<'_>,
    key: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(s.error_at(
            key,
            range_message(
                &s.field(key),
                value,
                &format!(
                    "must be a finite number in [{}, {}]{unit}",
                    number(lo),
                    number(hi)
                ),
            ),
        ))
    }
}

/// Checks `value` of `key` in `s` through its declared parameter, naming the field as the
/// file writes it, at its line.
pub(crate) fn check_param(
    s: &Section<'_>,
    key: &str,
    param: &stewart_kinematics::param::Param,
    value: f64,
) -> Result<f64> {
    param
        .check_as(&s.field(key), value)
        .map_err(|e| s.error_at(key, e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_those_of_the_keys_at_every_level() {
        let text =
            "a = 1\n\n[t]\nx = 2.5\n[t.u]\ny = \"s\"\n[[arr]]\nz = 1\n[[arr]]\nz = 2\nw = 3\n";
        let doc = Doc::parse(text, "f.toml").unwrap();
        let mut root = doc.root();
        assert_eq!(root.opt_f64("a").unwrap(), Some(1.0));
        let mut t = root.table("t").unwrap();
        assert_eq!(t.f64("x").unwrap(), 2.5);
        let mut u = t.table("u").unwrap();
        let e = u.opt_f64("y").unwrap_err().to_string();
        assert_eq!(e, "f.toml: line 6: t.u.y must be a number, not a string");
        let arr = root.opt_tables("arr", 5).unwrap().unwrap();
        let mut it = arr.into_iter();
        let mut a0 = it.next().unwrap();
        a0.opt_f64("z").unwrap();
        a0.finish().unwrap();
        let mut a1 = it.next().unwrap();
        a1.opt_f64("z").unwrap();
        let e = a1.finish().unwrap_err().to_string();
        assert_eq!(
            e,
            "f.toml: line 11: unknown key arr[1].w in [arr[1]] (known: z)"
        );
        assert_eq!(doc.line_of_field("t.x"), Some(4));
        assert_eq!(doc.line_of_field("arr[0].z"), Some(8));
        assert_eq!(doc.line_of_field("t.x[3]"), Some(4));
    }

    #[test]
    fn unknown_tables_at_the_top_are_named_with_their_line() {
        let doc = Doc::parse("[robot.rings]\nr = 1\n\n[actuators]\nmin = 1\n", "g.toml").unwrap();
        let mut root = doc.root();
        let mut robot = root.table("robot").unwrap();
        robot.allow("rings");
        robot.finish().unwrap();
        let e = root.finish().unwrap_err().to_string();
        assert_eq!(
            e,
            "g.toml: line 4: unknown table [actuators] in the top level (known: robot)"
        );
    }

    #[test]
    fn long_keys_and_parser_messages_are_cut() {
        let key = "k".repeat(100_000);
        let doc = Doc::parse(&format!("{key} = 1\n"), "f.toml").unwrap();
        let e = doc.root().finish().unwrap_err().to_string();
        assert!(e.len() < 200, "{e}");
        let e = Doc::parse(&format!("{key} = 1\n{key} = 2\n"), "f.toml")
            .err()
            .unwrap()
            .to_string();
        assert!(e.len() < 300 && e.contains("line 2"), "{e}");
    }

    #[test]
    fn arrays_beyond_their_length_are_refused_before_reading_them() {
        let text = format!("p = [{}]\n", vec!["[0, 0, 0]"; 1000].join(", "));
        let doc = Doc::parse(&text, "f.toml").unwrap();
        let e = doc.root().opt_points("p", 6).unwrap_err().to_string();
        assert_eq!(e, "f.toml: line 1: p has 1000 points, at most 6 expected");
    }
}
