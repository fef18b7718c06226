//! Python dicts as TOML text, so that a dict is read by the same reader, with the same
//! checks and messages, as the file it stands for.

use crate::error::{Fail, Res};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Nesting deeper than this is refused (a file is never nested so deep: its deepest value,
/// a point of a polyline in a climbing scenario's `[structure]`, is four levels down).
pub const MAX_DEPTH: usize = 32;

/// The longest list a dict may hold: the longest array any file allows (a polyline's
/// `centerline` and `radii`, `stewart_formats::structure::MAX_POINTS`).
pub const MAX_LIST: usize = stewart_formats::structure::MAX_POINTS;

/// The most values (numbers, strings, booleans, lists and dicts, at every level) in one
/// dict: a 1 MiB file, the readers' cap, holds fewer (each value takes at least one byte
/// and its separator), and the largest real file, a 10,000-point polyline with its radii,
/// about 50,000.
pub const MAX_VALUES: usize = 1 << 18;

/// The most characters of all the strings and keys of one dict: a file's 1 MiB.
pub const MAX_CHARS: usize = 1 << 20;

/// What is left of a dict's budget as it is converted; every count is checked before the
/// values it counts are converted, so that an oversized dict is refused at once.
struct Budget {
    values: usize,
    chars: usize,
}

impl Budget {
    fn take(&mut self, n: usize, path: &str) -> Res<()> {
        if n > self.values {
            return Err(Fail::input(format!(
                "{}: the dict holds more than {MAX_VALUES} values (numbers, strings, lists \
                 and dicts), more than a file of the readers' 1 MiB cap can",
                shown_path(path)
            )));
        }
        self.values -= n;
        Ok(())
    }

    fn chars(&mut self, n: usize, path: &str) -> Res<()> {
        if n > self.chars {
            return Err(Fail::input(format!(
                "{}: the dict's strings and keys hold more than {MAX_CHARS} characters, \
                 more than a file of the readers' 1 MiB cap can",
                shown_path(path)
            )));
        }
        self.chars -= n;
        Ok(())
    }
}

fn shown_path(path: &str) -> &str {
    if path.is_empty() {
        "dict"
    } else {
        path
    }
}

fn too_long(path: &str, n: usize) -> Fail {
    Fail::input(format!(
        "{}: a list of {n} entries, longer than any a file holds (at most {MAX_LIST})",
        shown_path(path)
    ))
}

/// The length of a sequence, refused when longer than [`MAX_LIST`] or than what is left
/// of the budget: counted (`len`) before any entry is converted.
fn entries(v: &Bound<'_, PyAny>, path: &str, budget: &mut Budget) -> Res<usize> {
    let n = v
        .len()
        .map_err(|e| Fail::input(format!("{}: {e}", shown_path(path))))?;
    if n > MAX_LIST {
        return Err(too_long(path, n));
    }
    budget.take(n, path)?;
    Ok(n)
}

/// Refuses a numpy array (anything with a `shape`) too long in any dimension, too large
/// or nested too deep, before `tolist` builds its Python lists.
fn check_shape(v: &Bound<'_, PyAny>, path: &str, depth: usize, budget: &Budget) -> Res<()> {
    let Ok(shape) = v.getattr("shape") else {
        return Ok(());
    };
    let Ok(dims) = shape.extract::<Vec<usize>>() else {
        return Ok(());
    };
    if depth + dims.len() > MAX_DEPTH {
        return Err(Fail::input(format!(
            "{}: nested more than {MAX_DEPTH} levels deep",
            shown_path(path)
        )));
    }
    if let Some(&n) = dims.iter().find(|&&n| n > MAX_LIST) {
        return Err(too_long(path, n));
    }
    let size = dims
        .iter()
        .try_fold(1usize, |a, &n| a.checked_mul(n))
        .unwrap_or(usize::MAX);
    if size > budget.values {
        return Err(Fail::input(format!(
            "{}: an array of {size} values, more than a dict may hold ({MAX_VALUES})",
            shown_path(path)
        )));
    }
    Ok(())
}

fn value(v: &Bound<'_, PyAny>, path: &str, depth: usize, budget: &mut Budget) -> Res<toml::Value> {
    if depth > MAX_DEPTH {
        return Err(Fail::input(format!(
            "{}: nested more than {MAX_DEPTH} levels deep",
            shown_path(path)
        )));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract::<bool>().unwrap_or(false)));
    }
    if v.is_instance_of::<PyInt>() {
        return match v.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(Fail::input(format!(
                "{path}: the integer {} does not fit in 64 bits",
                crate::args::shown(v)
            ))),
        };
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract::<f64>().unwrap_or(f64::NAN)));
    }
    if v.is_instance_of::<PyString>() {
        budget.chars(v.len().unwrap_or(0), path)?;
        return Ok(toml::Value::String(
            v.extract::<String>()
                .map_err(|e| Fail::input(format!("{path}: {e}")))?,
        ));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return table(d, path, depth, budget).map(toml::Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let n = entries(v, path, budget)?;
        let mut out = Vec::with_capacity(n);
        for (k, item) in v
            .try_iter()
            .map_err(|e| Fail::input(format!("{path}: {e}")))?
            .enumerate()
        {
            if k >= n {
                // A list that grew while it was read (a `__len__` that lied).
                return Err(too_long(path, k + 1));
            }
            let item = item.map_err(|e| Fail::input(format!("{path}: {e}")))?;
            out.push(value(&item, &format!("{path}[{k}]"), depth + 1, budget)?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy arrays and scalars, and anything else that offers `tolist`: its shape checked
    // first, so that a huge array is refused before it becomes Python lists.
    if v.hasattr("tolist").unwrap_or(false) {
        check_shape(v, path, depth, budget)?;
        if let Ok(list) = v.call_method0("tolist") {
            if !list.is(v) {
                return value(&list, path, depth + 1, budget);
            }
        }
    }
    Err(Fail::input(format!(
        "{path}: a value of type {} has no TOML form (give numbers, strings, booleans, lists or dicts)",
        crate::args::type_name(v)
    )))
}

fn table(
    d: &Bound<'_, PyDict>,
    path: &str,
    depth: usize,
    budget: &mut Budget,
) -> Res<toml::map::Map<String, toml::Value>> {
    budget.take(d.len(), path)?;
    let mut t = toml::map::Map::new();
    for (k, v) in d.iter() {
        if !k.is_instance_of::<PyString>() {
            return Err(Fail::input(format!(
                "{}: the keys of a dict must be strings, not {}",
                shown_path(path),
                crate::args::shown(&k)
            )));
        }
        budget.chars(k.len().unwrap_or(0), path)?;
        let key: String = k.extract().map_err(|e| {
            Fail::input(format!(
                "{}: the key {}: {e}",
                shown_path(path),
                crate::args::shown(&k)
            ))
        })?;
        let sub = if path.is_empty() {
            key.clone()
        } else {
            format!("{path}.{key}")
        };
        if v.is_none() {
            continue;
        }
        t.insert(key, value(&v, &sub, depth + 1, budget)?);
    }
    Ok(t)
}

/// The TOML text of a dict (keys whose value is `None` left out).
pub fn dict_to_toml(d: &Bound<'_, PyAny>) -> Res<String> {
    let d = d
        .cast::<PyDict>()
        .map_err(|_| Fail::input("expected a dict"))?;
    let mut budget = Budget {
        values: MAX_VALUES,
        chars: MAX_CHARS,
    };
    let t = table(d, "", 0, &mut budget)?;
    toml::to_string(&toml::Value::Table(t)).map_err(|e| Fail::input(format!("dict as TOML: {e}")))
}

/// `to_toml(d)`: the TOML text of a dict, as the package reads a dict given for a file.
#[pyfunction]
pub fn to_toml(d: &Bound<'_, PyAny>) -> PyResult<String> {
    Ok(dict_to_toml(d)?)
}
