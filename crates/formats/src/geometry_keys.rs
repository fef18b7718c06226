//! The geometry keys, read from any section: `[joints]` (any 6-6 layout) or the `[rings]`
//! shorthand, with optional `[actuators]` limits, at the top level of a geometry file or
//! under `[robot]` of a scenario. Every scenario kind reads its `[robot]` here, and the
//! module `geometry` (the geometry of any file) reads a geometry file here.

use crate::error::Result;
use crate::reader::{check_param, check_range, range_message, Doc, Section};
use stewart_kinematics::param::geometry::{LEG_RADIUS, MAX_JOINT_ANGLE_DEG};
use stewart_kinematics::{DesignLimits, Geometry, GeometryError, HexRings, LegLimits, Vector3};

/// Range of the `[rings]` radii, m: from 0.1 mm (below it a layout's joints are closer
/// than the kinematics resolves) to the kinematics' largest size.
pub const RING_RADIUS_M: (f64, f64) = (1e-4, stewart_kinematics::MAX_SIZE);
/// Range of the `[rings]` half-angles, degrees: a joint pair is at least 0.2° wide and
/// neighbouring pairs at least 0.2° apart.
pub const HALF_ANGLE_DEG: (f64, f64) = (0.1, 59.9);

/// The geometry of a file with the geometry keys at its top level, which is finished.
pub(crate) fn read_top_level(doc: &Doc) -> Result<Geometry> {
    let mut root = doc.root();
    let g = read(&mut root)?;
    root.finish()?;
    Ok(g)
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
