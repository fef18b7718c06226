//! Structure files (`--structure`, the keys at the top level) and the `[structure]` table
//! of a climbing scenario: `kind` and that kind's keys.
//!
//! ```
//! let s = stewart_formats::structure::parse("kind = \"straight\"\nlength = 3\nradius = 0.2\n", "t.toml")
//!     .unwrap();
//! assert_eq!(s.length(), 3.0);
//! let e = stewart_formats::structure::parse("kind = \"straight\"\nlenght = 3\nradius = 0.2\n", "t.toml")
//!     .unwrap_err();
//! assert!(e.to_string().starts_with("t.toml: line 2: unknown key lenght"));
//! ```

use crate::error::Result;
use crate::reader::{range_message, Doc, Section};
use crate::text::read_text_capped;
use crate::FormatError;
use std::path::Path;
use stewart_climb::structure::{PalmParams, PalmRanges, Structure};
use stewart_climb::ClimbError;
use stewart_kinematics::Vector3;

/// Largest structure file read, bytes (1 MiB: a polyline of the largest number of points
/// fits with room to spare).
pub const MAX_BYTES: u64 = 1 << 20;
/// Most points of a polyline's `centerline` (and entries of its `radii`).
pub const MAX_POINTS: usize = 10_000;
/// Most narrowings of a palm.
pub const MAX_NARROWINGS: i64 = 1000;

/// The kinds a structure may have.
pub const KINDS: [&str; 7] = [
    "straight",
    "arc",
    "elbow",
    "helix",
    "palm",
    "random_palm",
    "polyline",
];

/// Parses a structure file (the keys at the top level).
pub fn parse(text: &str, origin: &str) -> Result<Structure> {
    let doc = Doc::parse(text, origin)?;
    let mut root = doc.root();
    let s = read(&mut root)?;
    root.finish()?;
    Ok(s)
}

/// Reads and parses the structure file at `path` (at most [`MAX_BYTES`]).
pub fn load(path: &Path) -> Result<Structure> {
    let text = read_text_capped(path, MAX_BYTES, "a structure file")?;
    parse(&text, &path.display().to_string())
}

/// Reads the keys of a structure table (the top level of a structure file, or
/// `[structure]`) and builds it; the section is finished here.
pub(crate) fn read(s: &mut Section<'_>) -> Result<Structure> {
    let Some(kind) = s.opt_choice("kind", &KINDS)? else {
        return Err(s.missing("kind"));
    };
    let built = match kind {
        "straight" => {
            let length = s.f64("length")?;
            let radius = s.f64("radius")?;
            Structure::straight(length, radius)
        }
        "arc" | "elbow" => {
            let lead_in = s.f64_or("lead_in", 0.0)?;
            let bend_radius = s.f64("bend_radius")?;
            let angle_deg = s.f64("angle_deg")?;
            let lead_out = s.f64_or("lead_out", 0.0)?;
            let radius = s.f64("radius")?;
            Structure::elbow(lead_in, bend_radius, angle_deg, lead_out, radius)
        }
        "helix" => {
            let helix_radius = s.f64("helix_radius")?;
            let pitch = s.f64("pitch")?;
            let length = s.f64("length")?;
            let radius = s.f64("radius")?;
            Structure::helix(helix_radius, pitch, length, radius)
        }
        "palm" => {
            let d = PalmParams::default();
            let p = PalmParams {
                height: s.f64_or("height", d.height)?,
                diameter: s.f64_or("diameter", d.diameter)?,
                taper: s.f64_or("taper", d.taper)?,
                lean_deg: s.f64_or("lean_deg", d.lean_deg)?,
                lean_azimuth_deg: s.f64_or("lean_azimuth_deg", d.lean_azimuth_deg)?,
                sweep_amplitude: s.f64_or("sweep_amplitude", d.sweep_amplitude)?,
                sweep_wavelength: s.f64_or("sweep_wavelength", d.sweep_wavelength)?,
                min_bend_radius: s.f64_or("min_bend_radius", d.min_bend_radius)?,
                narrowings: s
                    .opt_int("narrowings", 0, MAX_NARROWINGS)?
                    .map_or(d.narrowings, |n| n as usize),
                narrowing_depth: s.f64_or("narrowing_depth", d.narrowing_depth)?,
                roughness_rms: s.f64_or("roughness_rms", d.roughness_rms)?,
                seed: s.opt_seed("seed")?.unwrap_or(d.seed),
            };
            Structure::palm(&p)
        }
        "random_palm" => {
            let Some(seed) = s.opt_seed("seed")? else {
                return Err(s.missing("seed"));
            };
            Structure::palm(&PalmParams::random(&PalmRanges::envelope(), seed))
        }
        _ => {
            let Some(points) = s.opt_points("centerline", MAX_POINTS)? else {
                return Err(s.missing("centerline"));
            };
            let radius = s.opt_f64("radius")?;
            let radii = s.opt_list("radii", MAX_POINTS)?;
            let roughness = s.f64_or("roughness_rms", 0.0)?;
            let seed = s.opt_seed("seed")?.unwrap_or(0);
            let rs = match (radius, radii) {
                (Some(r), None) => vec![r],
                (None, Some(rs)) => rs,
                _ => {
                    return Err(s.error(format!(
                        "{}: give either radius or radii (one per centerline point)",
                        s.name()
                    )))
                }
            };
            let pts: Vec<Vector3<f64>> = points.into_iter().map(Vector3::from).collect();
            Structure::polyline(&pts, &rs, roughness, seed)
        }
    };
    let structure = built.map_err(|e| climb_error(s, e))?;
    Ok(structure)
}

/// A structure builder's error (naming `structure.radius`, ...), its field renamed as in
/// the file (`radius` at the top level of a structure file) and placed at its line.
fn climb_error(s: &Section<'_>, e: ClimbError) -> FormatError {
    let rename = |f: &str| s.field(f.strip_prefix("structure.").unwrap_or(f));
    let (field, message) = match &e {
        ClimbError::InvalidParameter {
            field,
            value,
            requirement,
        } => {
            let f = rename(field);
            let m = range_message(&f, *value, requirement);
            (f, m)
        }
        ClimbError::Invalid { field, message } => {
            let f = rename(field);
            let m = format!("{f}: {message}");
            (f, m)
        }
        ClimbError::Installation(_) => (s.field("kind"), e.to_string()),
    };
    let line = s.doc().line_of_field(&field).or(s.line());
    s.doc().error(line, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text, "t.toml").unwrap_err().to_string()
    }

    #[test]
    fn every_kind_builds() {
        for text in [
            "kind = 'straight'\nlength = 3\nradius = 0.2\n",
            "kind = 'arc'\nbend_radius = 4\nangle_deg = 60\nradius = 0.2\n",
            "kind = 'elbow'\nlead_in = 1\nbend_radius = 4\nangle_deg = 60\nradius = 0.2\n",
            "kind = 'helix'\nhelix_radius = 0.5\npitch = 8.4\nlength = 12\nradius = 0.15\n",
            "kind = 'palm'\n",
            "kind = 'random_palm'\nseed = 3\n",
            "kind = 'polyline'\ncenterline = [[0,0,0],[0,0,1],[0,0.1,2]]\nradii = [0.2, 0.19, 0.18]\n",
        ] {
            parse(text, "t.toml").unwrap_or_else(|e| panic!("{text}: {e}"));
        }
    }

    #[test]
    fn errors_name_the_key_as_written_at_its_line() {
        assert_eq!(
            err("kind = \"straight\"\nlength = 5.0\nradius = -0.2\n"),
            "t.toml: line 3: radius = -0.2 must be a finite number in (0, 2] m"
        );
        assert!(err("kind = \"cone\"\n").contains("line 1: kind = \"cone\" must be one of"));
        assert!(err("kind = 'straight'\nlength = 3\n").contains("missing key radius"));
        let e = err("kind = 'polyline'\ncenterline = [[0,0,0],\n[0,0,0]]\nradius = 0.2\n");
        assert_eq!(
            e,
            "t.toml: line 3: centerline[1]: repeats the previous point"
        );
        let e = err("kind = 'palm'\nnarrowings = 100000000\n");
        assert!(
            e.contains("line 2: narrowings = 100000000 must be in 0..=1000"),
            "{e}"
        );
        let e = err("kind = 'straight'\nlength = 1e300\nradius = 0.2\n");
        assert!(
            e.contains("line 2: length = 1e300 must be a finite number in (0, 10000] m"),
            "{e}"
        );
    }
}
