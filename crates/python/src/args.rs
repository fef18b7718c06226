//! The arguments of the Python functions, extracted here rather than by PyO3 so that every
//! wrong type, out-of-range integer or bad path is a `stewart.InputError` whose message
//! names the keyword argument and its value (`seed = -1 must be an integer in [0, …]`),
//! never an `OverflowError`, a `TypeError` or a plain `ValueError`.
//!
//! `bool` is a subclass of `int` in Python; a number argument refuses `True` and `False`
//! (and numpy's booleans) all the same, and a flag (`details`) takes only them.

use crate::error::{Fail, Res};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyByteArray, PyBytes, PyString};

/// Characters of a value's `repr` kept in a message.
const SHOWN_CHARS: usize = 40;

/// `repr(v)` for a message, cut after [`SHOWN_CHARS`] characters.
pub fn shown(v: &Bound<'_, PyAny>) -> String {
    let r = v
        .repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "<unprintable>".into());
    let n = r.chars().count();
    if n <= SHOWN_CHARS {
        r
    } else {
        let head: String = r.chars().take(SHOWN_CHARS).collect();
        format!("{head}…({n} chars)")
    }
}

/// The name of `v`'s type.
pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// Whether `v` is a Python or numpy boolean.
pub fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    if v.is_instance_of::<PyBool>() {
        return true;
    }
    let py = v.py();
    py.import("numpy")
        .and_then(|np| np.getattr("bool_"))
        .and_then(|t| v.is_instance(&t))
        .unwrap_or(false)
}

fn is_text(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<PyString>()
        || v.is_instance_of::<PyBytes>()
        || v.is_instance_of::<PyByteArray>()
}

/// A real number: a Python `int` or `float`, a numpy scalar, anything with `__float__`;
/// not a bool, not a string. NaN and infinities pass: the caller's rule decides.
pub fn number(name: &str, v: &Bound<'_, PyAny>) -> Res<f64> {
    if is_bool(v) || is_text(v) {
        return Err(not_a(name, v, "a number"));
    }
    v.extract::<f64>().map_err(|_| not_a(name, v, "a number"))
}

/// An optional number (`None` is `None`).
pub fn opt_number(name: &str, v: Option<&Bound<'_, PyAny>>) -> Res<Option<f64>> {
    v.filter(|v| !v.is_none())
        .map(|v| number(name, v))
        .transpose()
}

/// An integer in `[lo, hi]`: a Python `int` or anything with `__index__` (numpy
/// integers); not a bool, not a float (not even `5.0`), not a string.
pub fn integer(name: &str, v: &Bound<'_, PyAny>, lo: i128, hi: i128) -> Res<i128> {
    let range = || {
        Fail::input(format!(
            "{name} = {} must be an integer in [{lo}, {hi}]",
            shown(v)
        ))
    };
    if is_bool(v) || is_text(v) {
        return Err(not_a(name, v, "an integer"));
    }
    let py = v.py();
    let index = py
        .import("operator")
        .and_then(|op| op.call_method1("index", (v,)))
        .map_err(|_| not_a(name, v, "an integer"))?;
    let i = match index.extract::<i64>() {
        Ok(i) => i128::from(i),
        Err(_) => match index.extract::<u64>() {
            Ok(u) => i128::from(u),
            Err(_) => return Err(range()),
        },
    };
    if (lo..=hi).contains(&i) {
        Ok(i)
    } else {
        Err(range())
    }
}

/// A seed: an integer in `[0, 2⁶⁴ − 1]`, or `None`.
pub fn opt_seed(name: &str, v: Option<&Bound<'_, PyAny>>) -> Res<Option<u64>> {
    v.filter(|v| !v.is_none())
        .map(|v| integer(name, v, 0, i128::from(u64::MAX)).map(|i| i as u64))
        .transpose()
}

/// `True` or `False` (or a numpy boolean); not `0`, `1` or a string.
pub fn flag(name: &str, v: &Bound<'_, PyAny>) -> Res<bool> {
    if !is_bool(v) {
        return Err(not_a(name, v, "True or False"));
    }
    v.is_truthy().map_err(|_| not_a(name, v, "True or False"))
}

/// A `str`.
pub fn text(name: &str, v: &Bound<'_, PyAny>) -> Res<String> {
    if !v.is_instance_of::<PyString>() {
        return Err(not_a(name, v, "a str"));
    }
    v.extract::<String>()
        .map_err(|_| Fail::input(format!("{name} = {}: not valid Unicode", shown(v))))
}

/// An optional `str` (`None` is `None`).
pub fn opt_text(name: &str, v: Option<&Bound<'_, PyAny>>) -> Res<Option<String>> {
    v.filter(|v| !v.is_none())
        .map(|v| text(name, v))
        .transpose()
}

/// A path: a `str` or an `os.PathLike` whose `__fspath__` gives a `str` (bytes paths are
/// refused: the files are named by text, as on the command line).
pub fn path(name: &str, v: &Bound<'_, PyAny>) -> Res<String> {
    let what = "a path (a str or an os.PathLike[str])";
    if v.is_instance_of::<PyString>() {
        return text(name, v);
    }
    if is_text(v) {
        return Err(not_a(name, v, what));
    }
    if !v.hasattr("__fspath__").unwrap_or(false) {
        return Err(not_a(name, v, what));
    }
    let p = v
        .py()
        .import("os")
        .and_then(|os| os.call_method1("fspath", (v,)))
        .map_err(|e| Fail::input(format!("{name} = {}: {e}", shown(v))))?;
    if !p.is_instance_of::<PyString>() {
        return Err(Fail::input(format!(
            "{name} = {} must be {what}: its __fspath__ gives {}",
            shown(v),
            type_name(&p)
        )));
    }
    text(name, &p)
}

fn not_a(name: &str, v: &Bound<'_, PyAny>, what: &str) -> Fail {
    Fail::input(format!(
        "{name} = {} must be {what}, not {}",
        shown(v),
        type_name(v)
    ))
}
