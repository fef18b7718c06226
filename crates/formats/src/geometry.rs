//! Geometry files: `[joints]` (any 6-6 layout) or the `[rings]` shorthand, with optional
//! `[actuators]` limits, at the top level of a file or under `[robot]` in a scenario.
//!
//! This is the one reader above the others: a geometry file may be a whole scenario, whose
//! other tables are read and checked by the reader of its kind ([`crate::climb`] or, for
//! a suspension scenario, [`crate::export`]); the geometry keys themselves are read by
//! the same code that reads every scenario's `[robot]`.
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
use crate::geometry_keys::read_top_level;
use crate::reader::Doc;
use crate::text::read_text_capped;
use std::path::Path;
use stewart_kinematics::Geometry;

pub use crate::geometry_keys::{HALF_ANGLE_DEG, RING_RADIUS_M};

/// Largest geometry file read, bytes (1 MiB; a geometry is a few hundred bytes).
pub const MAX_BYTES: u64 = 1 << 20;

/// Parses a geometry file: the geometry keys at the top level, or a scenario whose
/// `[robot]` holds them (the rest of the scenario is read and checked as the scenario it
/// is: a climbing scenario when it has `[structure]`, else a suspension scenario).
pub fn parse(text: &str, origin: &str) -> Result<Geometry> {
    let doc = Doc::parse(text, origin)?;
    if !doc.root().has("robot") {
        return read_top_level(&doc);
    }
    if doc.root().has("structure") {
        crate::climb::read(&doc, origin).map(|s| s.robot.geometry)
    } else {
        crate::export::read(&doc).map(|m| m.geometry().clone())
    }
}

/// Reads and parses the geometry file at `path` (at most [`MAX_BYTES`]).
pub fn load(path: &Path) -> Result<Geometry> {
    let text = read_text_capped(path, MAX_BYTES, "a geometry file")?;
    parse(&text, &path.display().to_string())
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
            "g.toml: line 2: rings.base_radius = 1e-300 must be a finite number in [0.0001, 1e6] m"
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
