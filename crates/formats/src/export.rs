//! The MuJoCo model of a scenario file (`stewart export mjcf --scenario`): the geometry
//! under `[robot]`, ring 2 from `[platform]`, the legs from `[legs]`, ring 1 (with what it
//! is bolted to) from `[car]` placed by `[mount]`, gravity from `[environment]`.
//!
//! The file is read as a suspension scenario ([`crate::suspension`]): every section
//! present is checked as `stewart suspension` checks it, a full scenario is checked
//! whole, and sections left out take the documented defaults of
//! [`stewart_mjcf::MassModel::default_for`]. A model whose bodies MuJoCo would refuse is
//! refused here, naming what it came from.
//!
//! ```
//! use stewart_formats::{builtin, export};
//! let m = export::parse(builtin::SUSPENSION[0].text, "built-in scenario fast-feed").unwrap();
//! assert_eq!(m.masses().platform.mass, 2200.0);
//! ```

use crate::error::Result;
use crate::reader::{range_message, Doc};
use crate::suspension::{located, read_sections, Sections};
use crate::text::read_text_capped;
use crate::FormatError;
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::path::Path;
use stewart_kinematics::Geometry;
use stewart_mjcf::{Base, LegBody, MassModel, MjcfError, Model, RigidInertia, STANDARD_GRAVITY};

/// Parses a scenario file into the model to export.
pub fn parse(text: &str, origin: &str) -> Result<Model> {
    let doc = Doc::parse(text, origin)?;
    read(&doc)
}

/// Reads and parses the scenario file at `path` (at most
/// [`crate::suspension::MAX_BYTES`]).
pub fn load(path: &Path) -> Result<Model> {
    let text = read_text_capped(path, crate::suspension::MAX_BYTES, "a scenario file")?;
    parse(&text, &path.display().to_string())
}

/// The model of a bare geometry with the default masses, refused (naming `origin`) when
/// the robot is too small for MuJoCo to take those masses.
pub fn from_geometry(geometry: Geometry, origin: &str) -> Result<Model> {
    let masses = MassModel::default_for(&geometry);
    Model::new(
        geometry,
        masses,
        Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
        Base::Fixed,
    )
    .map_err(|e| default_error(origin, None, e))
}

fn default_error(origin: &str, line: Option<usize>, e: MjcfError) -> FormatError {
    FormatError::at(
        origin,
        line,
        format!(
            "the default masses of this robot, scaled to its joint layout, cannot be exported: {e} \
             (give [platform], [car] and [legs] in a scenario)"
        ),
    )
}

/// Reads the model of a scenario file, stage by stage in the order of the checks: the
/// sections (each present one checked as `stewart suspension` checks it), a full scenario
/// checked whole, the legs' bodies, then the model from the bodies and gravity.
pub(crate) fn read(doc: &Doc) -> Result<Model> {
    let s = read_sections(doc)?;
    let geometry = s.geometry.clone();
    if s.is_complete() {
        check_whole(&s, doc)?;
    }
    let defaults = MassModel::default_for(&geometry);
    let platform = platform_body(&s).unwrap_or(defaults.platform);
    let (cylinder, rod) = leg_bodies(&s, doc)?.unwrap_or((defaults.cylinder, defaults.rod));
    // Ring 1's frame in the car frame; the car's axes are the world's at the design pose.
    let (mount_position, mount_rotation) = mount_frame(&s);
    let base = car_body(&s, mount_position, mount_rotation).unwrap_or(defaults.base);
    let g = s
        .environment
        .as_ref()
        .map(|e| e.gravity)
        .unwrap_or(STANDARD_GRAVITY);
    let gravity = mount_rotation.inverse() * Vector3::new(0.0, 0.0, -g);
    let masses = MassModel {
        platform,
        base,
        cylinder,
        rod,
    };
    Model::new(geometry, masses, gravity, Base::Fixed).map_err(|e| model_error(&s, doc, e))
}

/// A full scenario is checked as `stewart suspension` checks it.
fn check_whole(s: &Sections, doc: &Doc) -> Result<()> {
    let scenario = s.clone().complete(doc)?;
    scenario.validate().map_err(|e| located(doc, e))?;
    scenario
        .check_run_size(scenario.simulation.duration_s)
        .map_err(|e| located(doc, e))
}

/// Ring 2 from `[platform]`, if given.
fn platform_body(s: &Sections) -> Option<RigidInertia> {
    s.platform.as_ref().map(|p| RigidInertia {
        mass: p.mass,
        com: Vector3::from(p.com),
        inertia: Matrix3::from_diagonal(&Vector3::from(p.inertia)),
    })
}

/// The cylinder and the rod from `[legs]`, if given; massless legs are refused.
fn leg_bodies(s: &Sections, doc: &Doc) -> Result<Option<(LegBody, LegBody)>> {
    match &s.legs {
        None => Ok(None),
        Some(l) if l.massless => Err(doc.error(
            s.legs_massless_line,
            "legs.massless = true: a MuJoCo model needs the leg bodies' masses \
             (set massless = false)",
        )),
        Some(l) => Ok(Some((
            LegBody {
                mass: l.cylinder_mass,
                com_distance: l.cylinder_com,
                transverse: l.cylinder_inertia[0],
                axial: l.cylinder_inertia[1],
            },
            LegBody {
                mass: l.rod_mass,
                com_distance: l.rod_com,
                transverse: l.rod_inertia[0],
                axial: l.rod_inertia[1],
            },
        ))),
    }
}

/// Ring 1's frame in the car frame from `[mount]`: its position and rotation.
fn mount_frame(s: &Sections) -> (Vector3<f64>, Rotation3<f64>) {
    match &s.mount {
        None => (Vector3::zeros(), Rotation3::identity()),
        Some(m) => {
            let [r, p, y] = m.rpy_deg.map(f64::to_radians);
            (
                Vector3::from(m.position),
                Rotation3::from_euler_angles(r, p, y),
            )
        }
    }
}

/// Ring 1 with the car bolted to it, from `[car]` placed by the mount, if given.
fn car_body(
    s: &Sections,
    mount_position: Vector3<f64>,
    mount_rotation: Rotation3<f64>,
) -> Option<RigidInertia> {
    s.car.as_ref().map(|c| {
        let to_ring1 = mount_rotation.inverse();
        let j = Matrix3::from_diagonal(&Vector3::from(c.inertia));
        RigidInertia {
            mass: c.mass,
            com: to_ring1 * (-mount_position),
            inertia: to_ring1.matrix() * j * mount_rotation.matrix(),
        }
    })
}

/// A model MuJoCo would refuse, named as the file writes it.
fn model_error(s: &Sections, doc: &Doc, e: MjcfError) -> FormatError {
    // The model's names (`base.*`, `platform.*`, `legs.cylinder_*`) are the file's
    // when the section was given; otherwise the body came from the defaults.
    let field = match &e {
        MjcfError::Invalid { field, .. } => field.clone(),
        _ => String::new(),
    };
    let (given, file_field) = if let Some(rest) = field.strip_prefix("base.") {
        (s.car.is_some(), format!("car.{rest}"))
    } else if field.starts_with("platform.") {
        (s.platform.is_some(), field.clone())
    } else if field.starts_with("legs.") {
        (s.legs.is_some(), field.clone())
    } else {
        (true, field.clone())
    };
    if !given {
        return default_error(doc.origin(), None, e);
    }
    let message = match e {
        MjcfError::Invalid { value, why, .. } => range_message(&file_field, value, &why),
        other => other.to_string(),
    };
    doc.error(doc.line_of_field(&file_field), message)
}

/// The model of a `--scenario` argument by the rule of [`crate::builtin`] (suspension
/// scenarios), with the origin that names it in messages.
pub fn scenario(arg: &Path) -> Result<(Model, String)> {
    use crate::builtin::{resolve_here, Family, Source};
    match resolve_here(arg, Family::Suspension)? {
        Source::Builtin(b) => Ok((parse(b.text, &b.origin())?, b.origin())),
        Source::File(p) => Ok((load(&p)?, p.display().to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RINGS: &str = "[robot.rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10.0\nplatform_half_angle_deg = 20.0\n";

    #[test]
    fn export_refuses_what_suspension_refuses() {
        let fast = crate::builtin::FAST_FEED;
        for (from, to, needle) in [
            (
                "gravity = 9.81",
                "gravity = -9.81",
                "environment.gravity = -9.81",
            ),
            ("mass = 26180.0", "mass = 0", "car.mass = 0"),
            ("[platform]", "[platfrom]", "unknown table [platfrom]"),
            (
                "rate_hz = 200.0",
                "rate_hz = 1e-300",
                "control.rate_hz = 1e-300",
            ),
        ] {
            let text = fast.replace(from, to);
            let e = parse(&text, "f.toml").unwrap_err().to_string();
            let s = crate::suspension::parse(&text, "f.toml")
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{e}");
            assert_eq!(e, s, "export and suspension disagree");
        }
    }

    #[test]
    fn partial_scenarios_take_the_defaults_and_name_their_own_fields() {
        let m = parse(RINGS, "p.toml").unwrap();
        assert!(m.masses().platform.mass > 0.0);
        let text = format!("{RINGS}[car]\nmass = 10\ninertia = [1, 1, 5]\nposition = [0, 0, 0]\ndrag_area = [0, 0, 0]\n");
        let e = parse(&text, "p.toml").unwrap_err().to_string();
        assert!(
            e.starts_with(
                "p.toml: line 8: car.inertia[2] = 5 must not exceed the sum of the other two"
            ),
            "{e}"
        );
    }

    #[test]
    fn robots_too_small_for_the_default_masses_are_refused_by_name() {
        let tiny = RINGS
            .replace("base_radius = 0.5", "base_radius = 5e-4")
            .replace("platform_radius = 0.4", "platform_radius = 5e-4");
        let e = parse(&tiny, "t.toml").unwrap_err().to_string();
        assert!(e.contains("the default masses of this robot"), "{e}");
        let bare = Doc::parse(&tiny.replace("robot.", ""), "g.toml").unwrap();
        let g = crate::geometry_keys::read_top_level(&bare).unwrap();
        let e = from_geometry(g, "g.toml").unwrap_err().to_string();
        assert!(e.starts_with("g.toml: the default masses"), "{e}");
    }
}
