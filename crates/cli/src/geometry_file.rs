//! The geometry of `--geometry` (read by `stewart_formats::geometry`) and the
//! comma-separated number lists of the command line.

use crate::error::{CliError, CliResult};
use crate::files;
use std::path::Path;
use stewart_kinematics::param::Param;
use stewart_kinematics::{builtin_cpr, Geometry, MAX_SIZE};

/// The geometry of `--geometry`, or the built-in climbing robot when it is left out.
pub fn load_geometry(path: Option<&Path>) -> CliResult<Geometry> {
    match path {
        None => Ok(builtin_cpr()),
        Some(p) => stewart_formats::geometry::load(p).map_err(files::input),
    }
}

/// Parses `x,y,z,roll,pitch,yaw` (metres, degrees) or any list of `n` finite numbers of
/// magnitude at most `MAX_SIZE` (1e6, the largest length a geometry may have).
pub fn parse_numbers<const N: usize>(text: &str, option: &str, what: &str) -> CliResult<[f64; N]> {
    let q = stewart_formats::text::quote;
    let count = text.split(',').count();
    if count != N {
        return Err(CliError::input(format!(
            "{option} {}: expected {N} comma-separated numbers ({what}), got {count}",
            q(text)
        )));
    }
    let parts = text.split(',').map(str::trim);
    let mut out = [0.0; N];
    for (k, p) in parts.enumerate() {
        let v: f64 = p.parse().map_err(|_| {
            CliError::input(format!(
                "{option}: {} (item {}) is not a number",
                q(p),
                k + 1
            ))
        })?;
        if !v.is_finite() {
            return Err(CliError::input(format!(
                "{option}: item {} = {v} must be a finite number",
                k + 1
            )));
        }
        if v.abs() > MAX_SIZE {
            return Err(CliError::input(format!(
                "{option}: item {} = {} must be of magnitude at most {MAX_SIZE:e}",
                k + 1,
                stewart_kinematics::fmt::number(v)
            )));
        }
        out[k] = v;
    }
    Ok(out)
}

/// Parses `x,y,z,roll,pitch,yaw` (metres, degrees), each within its declared range
/// (`stewart_kinematics::param::geometry::POSITION`, `ANGLE_DEG`): the same ranges as a
/// batch row's guess columns.
pub fn parse_pose(text: &str, option: &str) -> CliResult<[f64; 6]> {
    use stewart_kinematics::param::geometry::{ANGLE_DEG, POSITION};
    let names = ["x", "y", "z", "roll", "pitch", "yaw"];
    parse_declared(text, option, names, |k| {
        if k < 3 {
            POSITION
        } else {
            ANGLE_DEG
        }
    })
}

/// Parses `l1,...,l6`, each a leg length within its declared range
/// (`stewart_kinematics::param::geometry::LENGTH`): the same range as a batch row's.
pub fn parse_lengths(text: &str, option: &str) -> CliResult<[f64; 6]> {
    use stewart_kinematics::param::geometry::LENGTH;
    let names = ["l1", "l2", "l3", "l4", "l5", "l6"];
    parse_declared(text, option, names, |_| LENGTH)
}

/// Parses `N` comma-separated numbers named `names`, item `k` within the declared range
/// `param(k)`; a value outside is named `{option}: {name}` with the range.
pub fn parse_declared<const N: usize>(
    text: &str,
    option: &str,
    names: [&str; N],
    param: impl Fn(usize) -> Param,
) -> CliResult<[f64; N]> {
    let v = parse_numbers::<N>(text, option, &names.join(","))?;
    for (k, name) in names.iter().enumerate() {
        param(k)
            .check_as(&format!("{option}: {name}"), v[k])
            .map_err(|e| CliError::input(e.to_string()))?;
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn number_lists_never_panic(s in ".{0,80}") {
            let _ = parse_numbers::<6>(&s, "--pose", "x,y,z,roll,pitch,yaw");
        }

    }

    #[test]
    fn huge_numbers_are_bad_input() {
        let e = parse_numbers::<6>("1e300,1,1,1,1,1", "--lengths", "l1,...,l6")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "--lengths: item 1 = 1e300 must be of magnitude at most 1e6"
        );
        let long = "1,".repeat(100_000);
        let e = parse_numbers::<6>(&long, "--pose", "x")
            .unwrap_err()
            .to_string();
        assert!(e.len() < 200, "{e}");
    }
}
