//! Geometry files: `[joints]` (any 6-6 layout) or the `[rings]` shorthand, with optional
//! `[actuators]` limits, at the top level of a file or under `[robot]` in a scenario.
//!
//! ```
//! let text = "[rings]\nbase_radius = 0.5\nplatform_radius = 0.4\n\
//!             base_half_angle_deg = 10\nplatform_half_angle_deg = 20\n";
//! let g = stewart_formats::geometry::parse(text, "g.toml").unwrap();
//! assert!((g.platform()[0].norm() - 0.4).abs() < 1e-15);
//! // A table the format does not know is refused with its line.
//! let e = stewart_formats::geometry::parse(&format!("{text}[actuatorz]\nmin_length = 1\n"), "g.toml")
//!     .unwrap_err();
//! assert!(e.to_string().starts_with("g.toml: line 6: unknown table [actuatorz]"));
//! ```

use crate::error::Result;
use crate::reader::{check_param, check_range, range_message, Doc, Section};
use crate::text::read_text_capped;
use std::path::Path;
use stewart_kinematics::param::geometry::{LEG_RADIUS, MAX_JOINT_ANGLE_DEG};
use stewart_kinematics::{DesignLimits, Geometry, GeometryError, HexRings, LegLimits, Vector3};

/// Largest geometry file read, bytes (1 MiB; a geometry is a few hundred bytes).
pub const MAX_BYTES: u64 = 1 << 20;
/// Range of the `[rings]` radii, m: from 0.1 mm (below it a layout's joints are closer
/// than the kinematics resolves) to the kinematics' largest size.
pub const RING_RADIUS_M: (f64, f64) = (1e-4, stewart_kinematics::MAX_SIZE);
/// Range of the `[rings]` half-angles, degrees: a joint pair is at least 0.2° wide and
/// neighbouring pairs at least 0.2° apart.
pub const HALF_ANGLE_DEG: (f64, f64) = (0.1, 59.9);

/// Parses a geometry file: the geometry keys at the top level, or a scenario whose
/// `[robot]` holds them (the rest of the scenario is read and checked as the scenario it
/// is: a climbing scenario when it has `[structure]`, else a suspension scenario).
pub fn parse(text: &str, origin: &str) -> Result<Geometry> {
    let doc = Doc::parse(text, origin)?;
    let root = doc.root();
    if root.has("robot") {
        drop(root);
        return if doc.root().has("structure") {
            crate::climb::read(&doc, origin).map(|s| s.robot.geometry)
        } else {
            crate::suspension::read_model(&doc).map(|m| m.geometry().clone())
        };
    }
    let mut root = root;
    let g = read(&mut root)?;
    root.finish()?;
    Ok(g)
}

/// Reads and parses the geometry file at `path` (at most [`MAX_BYTES`]).
pub fn load(path: &Path) -> Result<Geometry> {
    let text = read_text_capped(path, MAX_BYTES, "a geometry file")?;
    parse(&text, &path.display().to_string())
}

/// Reads the geometry keys of `s` (the top level, or `[robot]`); `s` is left to be
/// finished by the caller.
pub(crate) fn read(s: &mut Section<'_>) -> Result<Geometry> {
    let mut design = DesignLimits::default();
    let mut design_at = None;
    let limits = match s.opt_table("actuators")? {
        None => None,
        Some(mut a) => {
            let min = a.opt_f64("min_length")?;
            let max = a.opt_f64("max_length")?;
            if let Some(v) = a.opt_f64("max_joint_angle_deg")? {
                check_param(&a, "max_joint_angle_deg", &MAX_JOINT_ANGLE_DEG, v)?;
                design.max_joint_angle = Some(v.to_radians());
            }
            if let Some(v) = a.opt_f64("leg_radius")? {
                check_param(&a, "leg_radius", &LEG_RADIUS, v)?;
                design.leg_radius = Some(v);
            }
            let at = a.line();
            design_at = at;
            a.finish()?;
            match (min, max) {
                (Some(min), Some(max)) => {
                    Some(LegLimits::new(min, max).map_err(|e| geometry_error(s, e, false, at))?)
                }
                (None, None) => None,
                _ => {
                    return Err(s.doc().error(
                        at,
                        format!(
                            "[{}] needs both min_length and max_length",
                            s.field("actuators")
                        ),
                    ))
                }
            }
        }
    };
    let g = joints_or_rings(s, limits)?;
    g.with_design_limits(design)
        .map_err(|e| geometry_error(s, e, false, design_at))
}

/// The joints of `[joints]` or `[rings]` with the actuator limits.
fn joints_or_rings(s: &mut Section<'_>, limits: Option<LegLimits>) -> Result<Geometry> {
    let joints = s.opt_table("joints")?;
    let rings = s.opt_table("rings")?;
    match (joints, rings) {
        (Some(mut j), None) => {
            let at = j.line();
            let base = six(&mut j, "base")?;
            let platform = six(&mut j, "platform")?;
            j.finish()?;
            Geometry::new(base, platform, limits).map_err(|e| geometry_error(s, e, false, at))
        }
        (None, Some(mut r)) => {
            let at = r.line();
            let radius = |r: &mut Section<'_>, k: &'static str| -> Result<f64> {
                let v = r.f64(k)?;
                check_range(r, k, v, RING_RADIUS_M.0, RING_RADIUS_M.1, " m")
            };
            let base_radius = radius(&mut r, "base_radius")?;
            let platform_radius = radius(&mut r, "platform_radius")?;
            let half = |r: &mut Section<'_>, k: &'static str| -> Result<f64> {
                let v = r.f64(k)?;
                check_range(r, k, v, HALF_ANGLE_DEG.0, HALF_ANGLE_DEG.1, " degrees")
            };
            let base_half_angle_deg = half(&mut r, "base_half_angle_deg")?;
            let platform_half_angle_deg = half(&mut r, "platform_half_angle_deg")?;
            r.finish()?;
            let rings = HexRings {
                base_radius,
                platform_radius,
                base_half_angle_deg,
                platform_half_angle_deg,
            };
            Geometry::hexagonal(&rings, limits).map_err(|e| geometry_error(s, e, true, at))
        }
        (Some(_), Some(_)) => Err(s.error_at(
            "rings",
            format!(
                "give either [{}] or [{}], not both",
                s.field("joints"),
                s.field("rings")
            ),
        )),
        (None, None) => Err(s.error(format!(
            "no geometry: expected a [{}] or [{}] table",
            s.field("joints"),
            s.field("rings")
        ))),
    }
}

fn six(j: &mut Section<'_>, key: &'static str) -> Result<[Vector3<f64>; 6]> {
    let Some(v) = j.opt_points(key, 6)? else {
        return Err(j.missing(key));
    };
    if v.len() != 6 {
        return Err(j.error_at(
            key,
            format!("{} has {} joints, expected 6", j.field(key), v.len()),
        ));
    }
    Ok(std::array::from_fn(|i| Vector3::from(v[i])))
}

/// A kinematics error, its field renamed as written in the file (`robot.joints.base[2][1]`
/// in a scenario) and placed at its line; `at` is the line of the table it came from.
fn geometry_error(
    s: &Section<'_>,
    e: GeometryError,
    from_rings: bool,
    at: Option<usize>,
) -> crate::FormatError {
    let rename = |field: &str| {
        let (head, tail) = field.split_once('.').unwrap_or((field, ""));
        let head = s.field(head);
        if tail.is_empty() {
            head
        } else {
            format!("{head}.{tail}")
        }
    };
    let (field, message) = match &e {
        GeometryError::Invalid { field, value, why } => {
            let f = rename(field);
            let m = range_message(&f, *value, why);
            (f, m)
        }
        GeometryError::Degenerate { field, why } if from_rings => {
            let f = s.field("rings");
            let m = format!("[{f}] gives joints on {field} that a platform cannot have: {why}");
            (f, m)
        }
        GeometryError::Degenerate { field, why } => {
            let f = rename(field);
            let m = format!("{f}: {why}");
            (f, m)
        }
    };
    let line = s.doc().line_of_field(&field).or(at);
    s.doc().error(line, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    const RINGS: &str = "[rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n";

    fn err(text: &str) -> String {
        parse(text, "g.toml").unwrap_err().to_string()
    }

    #[test]
    fn both_forms_and_a_scenario_robot_are_read() {
        let g = parse(RINGS, "g.toml").unwrap();
        assert!((g.base()[0].norm() - 0.5).abs() < 1e-15);
        let scenario = format!(
            "name = 'x'\n[structure]\nkind = 'straight'\nlength = 3\nradius = 0.2\n[robot.rings]\n{}\n[robot.actuators]\nmin_length = 0.45\nmax_length = 0.85\n",
            RINGS.trim_start_matches("[rings]\n")
        );
        let g = parse(&scenario, "s.toml").unwrap();
        assert!((g.platform()[0].norm() - 0.4).abs() < 1e-15);
    }

    #[test]
    fn tables_beside_robot_and_typos_are_refused_with_their_lines() {
        let text = "[robot.rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n[actuators]\nmin_length = 0.4\nmax_length = 0.9\n";
        let e = err(text);
        assert!(
            e.starts_with("g.toml: line 6: unknown table [actuators]"),
            "{e}"
        );
        let e = err(&format!("{RINGS}[actuatorz]\nmin_length = 1\n"));
        assert!(
            e.starts_with("g.toml: line 6: unknown table [actuatorz]"),
            "{e}"
        );
        let e = err(&RINGS.replace("platform_radius", "platform_raduis"));
        assert!(
            e.starts_with("g.toml: line 3: unknown key rings.platform_raduis"),
            "{e}"
        );
    }

    #[test]
    fn joint_angle_and_leg_radius_are_design_limits() {
        let g = parse(
            &format!("{RINGS}[actuators]\nmax_joint_angle_deg = 35\nleg_radius = 0.015\n"),
            "g.toml",
        )
        .unwrap();
        let d = g.design_limits();
        assert_eq!(d.max_joint_angle, Some(35f64.to_radians()));
        assert_eq!(d.leg_radius, Some(0.015));
        assert!(g.limits().is_none(), "no stroke given");
        let plain = parse(RINGS, "g.toml").unwrap();
        assert_eq!(
            plain.design_limits(),
            stewart_kinematics::DesignLimits::default()
        );
        let e = err(&format!("{RINGS}[actuators]\nleg_radius = -0.01\n"));
        assert!(e.contains("line 7: actuators.leg_radius = -0.01"), "{e}");
        let e = err(&format!("{RINGS}[actuators]\nmax_joint_angle_deg = 0\n"));
        assert!(
            e.contains("line 7: actuators.max_joint_angle_deg = 0"),
            "{e}"
        );
    }

    #[test]
    fn the_field_given_is_the_one_blamed() {
        let e = err(&RINGS.replace("base_radius = 0.5", "base_radius = 1e-300"));
        assert_eq!(
            e,
            "g.toml: line 2: rings.base_radius = 1e-300 must be a finite number in [0.0001, 1000000] m"
        );
        let e = err(&RINGS.replace("base_half_angle_deg = 10", "base_half_angle_deg = 1e-300"));
        assert!(
            e.contains("line 4: rings.base_half_angle_deg = 1e-300"),
            "{e}"
        );
        let e = err(&format!(
            "{RINGS}[actuators]\nmin_length = 0.9\nmax_length = 0.4\n"
        ));
        assert!(e.contains("line 8: actuators.max_length = 0.4"), "{e}");
        let e = err("[joints]\nbase = [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,1,0],[3,1,0]]\nplatform = [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,1,0],\n[3,nan,0]]\n");
        assert!(e.contains("line 4: joints.platform[5][1] = NaN"), "{e}");
    }

    #[test]
    fn a_million_joints_fail_fast() {
        let text = format!(
            "[joints]\nbase = [{}]\nplatform = []\n",
            vec!["[0,0,0]"; 100_000].join(",")
        );
        let e = err(&text);
        assert_eq!(
            e,
            "g.toml: line 2: joints.base has 100000 points, at most 6 expected"
        );
    }
}
