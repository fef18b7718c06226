//! The contract's geometry file: `[joints]` (any 6-6 layout), the `[rings]` shorthand and
//! `[actuators]` limits, alone in a file or under `[robot]` in a scenario.

use crate::error::{CliError, CliResult};
use crate::files;
use serde::Deserialize;
use std::path::Path;
use stewart_kinematics::{builtin_cpr, Geometry, HexRings, LegLimits, Vector3};

/// The geometry keys of the contract.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometrySpec {
    /// Explicit joints.
    pub joints: Option<JointsSpec>,
    /// Two regular hexagonal rings (see `stewart_kinematics::HexRings`).
    pub rings: Option<RingsSpec>,
    /// Actuator length limits.
    pub actuators: Option<ActuatorsSpec>,
}

/// `[joints]`: six universal joints on ring 1 and six spherical joints on ring 2.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointsSpec {
    /// `a_i` in the ring-1 frame, m.
    pub base: Vec<[f64; 3]>,
    /// `b_i` in the ring-2 frame, m.
    pub platform: Vec<[f64; 3]>,
}

/// `[rings]`: the hexagonal shorthand.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingsSpec {
    /// Radius of ring 1's joint circle, m.
    pub base_radius: f64,
    /// Radius of ring 2's joint circle, m.
    pub platform_radius: f64,
    /// Half the angular spacing of a joint pair on ring 1, degrees.
    pub base_half_angle_deg: f64,
    /// Half the angular spacing of a joint pair on ring 2, degrees.
    pub platform_half_angle_deg: f64,
}

/// `[actuators]`: length limits, both or neither.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsSpec {
    /// Shortest actuator length, m.
    pub min_length: Option<f64>,
    /// Longest actuator length, m.
    pub max_length: Option<f64>,
}

impl GeometrySpec {
    /// The validated geometry; `origin` names the file in error messages.
    pub fn build(&self, origin: &str) -> CliResult<Geometry> {
        let err = |e: stewart_kinematics::GeometryError| CliError::input(format!("{origin}: {e}"));
        let limits = match &self.actuators {
            None => None,
            Some(ActuatorsSpec {
                min_length: Some(min),
                max_length: Some(max),
            }) => Some(LegLimits::new(*min, *max).map_err(err)?),
            Some(_) => {
                return Err(CliError::input(format!(
                    "{origin}: [actuators] needs both min_length and max_length"
                )))
            }
        };
        match (&self.joints, &self.rings) {
            (Some(j), None) => {
                let base = six_points(&j.base, origin, "joints.base")?;
                let platform = six_points(&j.platform, origin, "joints.platform")?;
                Geometry::new(base, platform, limits).map_err(err)
            }
            (None, Some(r)) => Geometry::hexagonal(
                &HexRings {
                    base_radius: r.base_radius,
                    platform_radius: r.platform_radius,
                    base_half_angle_deg: r.base_half_angle_deg,
                    platform_half_angle_deg: r.platform_half_angle_deg,
                },
                limits,
            )
            .map_err(err),
            (Some(_), Some(_)) => Err(CliError::input(format!(
                "{origin}: give either [joints] or [rings], not both"
            ))),
            (None, None) => Err(CliError::input(format!(
                "{origin}: no geometry: expected a [joints] or [rings] table"
            ))),
        }
    }
}

fn six_points(v: &[[f64; 3]], origin: &str, field: &str) -> CliResult<[Vector3<f64>; 6]> {
    if v.len() != 6 {
        return Err(CliError::input(format!(
            "{origin}: {field} has {} joints, expected 6",
            v.len()
        )));
    }
    Ok(std::array::from_fn(|i| Vector3::from(v[i])))
}

/// Parses geometry TOML text: the keys at top level, or under `[robot]` in a scenario.
pub fn parse_geometry(text: &str, origin: &str) -> CliResult<Geometry> {
    let table: toml::Table = files::parse_toml(text, origin)?;
    let spec: GeometrySpec = match table.get("robot") {
        Some(robot) => robot.clone().try_into().map_err(|e: toml::de::Error| {
            CliError::input(format!("{origin}: [robot]: {}", e.message().trim()))
        })?,
        None => files::parse_toml(text, origin)?,
    };
    spec.build(origin)
}

/// The geometry of `--geometry`, or the built-in climbing robot when it is left out.
pub fn load_geometry(path: Option<&Path>) -> CliResult<Geometry> {
    match path {
        None => Ok(builtin_cpr()),
        Some(p) => parse_geometry(&files::read_text(p)?, &p.display().to_string()),
    }
}

/// Parses `x,y,z,roll,pitch,yaw` (metres, degrees) or any list of `n` finite numbers.
pub fn parse_numbers<const N: usize>(text: &str, option: &str, what: &str) -> CliResult<[f64; N]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(CliError::input(format!(
            "{option} {text:?}: expected {N} comma-separated numbers ({what}), got {}",
            parts.len()
        )));
    }
    let mut out = [0.0; N];
    for (k, p) in parts.iter().enumerate() {
        let v: f64 = p.parse().map_err(|_| {
            CliError::input(format!("{option}: {p:?} (item {}) is not a number", k + 1))
        })?;
        if !v.is_finite() {
            return Err(CliError::input(format!(
                "{option}: item {} = {v} must be a finite number",
                k + 1
            )));
        }
        out[k] = v;
    }
    Ok(out)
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

        #[test]
        fn geometry_text_never_panics(s in "(\\[joints\\]|\\[rings\\]|\\[actuators\\]|\\[robot\\]|base|platform|=|\\[|\\]|,|-?[0-9.e]{1,6}|nan|inf|\\n| ){0,60}") {
            let _ = parse_geometry(&s, "g.toml");
        }
    }

    #[test]
    fn robot_table_of_a_scenario_is_read() {
        let text = "title = 'x'\n[robot.rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n";
        let g = parse_geometry(text, "s.toml").unwrap();
        assert!((g.platform()[0].norm() - 0.4).abs() < 1e-15);
    }

    #[test]
    fn both_tables_are_refused() {
        let text = "[rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n[joints]\nbase = []\nplatform = []\n";
        let e = parse_geometry(text, "g.toml").unwrap_err().to_string();
        assert!(e.contains("either [joints] or [rings]"), "{e}");
    }
}
