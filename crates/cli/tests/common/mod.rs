//! What the binary's test files share: running `stewart`, reading its JSON, writing input
//! files, checking one-line errors.

// Each test file uses its own part of these helpers.
#![allow(dead_code)]

use assert_cmd::Command;
use std::io::Write;

/// The `stewart` binary, ready for arguments.
pub fn stewart() -> Command {
    Command::cargo_bin("stewart").unwrap()
}

/// `out` parsed as one JSON document.
pub fn json(out: &[u8]) -> serde_json::Value {
    serde_json::from_slice(out).expect("stdout is one JSON document")
}

/// Runs `cmd`, asserts that it succeeds and returns its stdout parsed as one JSON document.
pub fn json_stdout(cmd: &mut Command) -> serde_json::Value {
    json(&cmd.assert().success().get_output().stdout)
}

/// Runs `cmd`, asserts that it exits with `code` (1: a climb short of its goal) and
/// returns its stdout parsed as one JSON document.
#[allow(dead_code)]
pub fn json_stdout_code(cmd: &mut Command, code: i32) -> serde_json::Value {
    json(&cmd.assert().code(code).get_output().stdout)
}

/// A temporary `.toml` file holding `text` (removed when dropped).
pub fn toml_file(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::Builder::new().suffix(".toml").tempfile().unwrap();
    f.write_all(text.as_bytes()).unwrap();
    f
}

/// Runs `cmd` and asserts that it exits with `code`, printing nothing on stdout and one
/// line on stderr, `error: …` containing `needle`, without a panic. Returns that line.
pub fn one_line_error(cmd: &mut Command, code: i32, needle: &str) -> String {
    let out = cmd.output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(code), "{cmd:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{cmd:?}: one line: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(needle),
        "{cmd:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{cmd:?}: {err}");
    assert!(out.stdout.is_empty(), "{cmd:?}: stdout not empty");
    err
}

/// Runs `cmd` and asserts a usage error as clap reports it: exit 2, nothing on stdout, an
/// `error: …` first line containing `needle` followed by clap's usage lines, one `error:`
/// in all, no panic. Returns stderr.
pub fn usage_error(cmd: &mut Command, needle: &str) -> String {
    let out = cmd.output().unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{cmd:?}: {err}");
    assert!(
        err.starts_with("error: ") && err.contains(needle),
        "{cmd:?}: {err}"
    );
    assert_eq!(err.matches("error:").count(), 1, "{cmd:?}: {err}");
    assert!(
        err.contains("Usage: stewart") || err.contains("For more information"),
        "{cmd:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{cmd:?}: {err}");
    assert!(out.stdout.is_empty(), "{cmd:?}: stdout not empty");
    err
}
