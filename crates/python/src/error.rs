//! The two kinds of failure, raised as `stewart.InputError` (a `ValueError`) and
//! `stewart.ComputeError` (a `RuntimeError`), with the binary's messages.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// A failure, built without the interpreter (inside `Python::detach`).
#[derive(Debug, Clone, PartialEq)]
pub enum Fail {
    /// Bad input: the binary's exit code 2.
    Input(String),
    /// A computation that could not succeed: the binary's exit code 1.
    Compute(String),
}

/// Results of the module's work.
pub type Res<T> = Result<T, Fail>;

impl Fail {
    /// Bad input.
    pub fn input(m: impl Into<String>) -> Fail {
        Fail::Input(m.into())
    }

    /// A failed computation.
    pub fn compute(m: impl Into<String>) -> Fail {
        Fail::Compute(m.into())
    }
}

impl From<stewart_formats::FormatError> for Fail {
    /// The reader's message, in Python's terms: the shared code names a command-line
    /// option (`--scenario: "x" is not a built-in …`) where a Python call has a keyword
    /// argument (`scenario = "x" is not a built-in …`).
    fn from(e: stewart_formats::FormatError) -> Fail {
        match e {
            stewart_formats::FormatError::Input(l) if l.origin.starts_with("--") => {
                let keyword = keyword_of(&l.origin);
                let line = l.line.map(|n| format!("line {n}: ")).unwrap_or_default();
                Fail::Input(if l.line.is_none() && l.message.starts_with('"') {
                    format!("{keyword} = {}", l.message)
                } else {
                    format!("{keyword}: {line}{}", l.message)
                })
            }
            e => Fail::Input(e.to_string()),
        }
    }
}

/// The keyword argument of a command-line option: `--max-iterations` is `max_iterations`.
pub fn keyword_of(option: &str) -> String {
    option.trim_start_matches('-').replace('-', "_")
}

impl From<Fail> for PyErr {
    fn from(f: Fail) -> PyErr {
        let (class, message) = match f {
            Fail::Input(m) => ("InputError", m),
            Fail::Compute(m) => ("ComputeError", m),
        };
        Python::attach(|py| {
            let made = py
                .import("stewart.errors")
                .and_then(|m| m.getattr(class))
                .and_then(|c| c.call1((message.clone(),)));
            match made {
                Ok(e) => PyErr::from_value(e),
                Err(_) if class == "InputError" => PyValueError::new_err(message),
                Err(_) => PyRuntimeError::new_err(message),
            }
        })
    }
}
