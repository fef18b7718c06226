//! Climbing scenario files and structure files.
//!
//! A scenario has a `[structure]` table (the same keys as a `--structure` file), an
//! optional `[robot]` geometry (the contract's keys; the built-in climbing robot when left
//! out) and optional `[ring]`, `[joint_limits]`, `[sensors]`, `[encoders]`, `[drive]` and
//! `[climb]` tables
//! whose keys override the built-in robot's and the default climb's values one by one.

use crate::builtin_scenarios;
use crate::error::{CliError, CliResult};
use crate::files;
use crate::geometry_file::GeometrySpec;
use serde::Deserialize;
use std::path::Path;
use stewart_climb::structure::{PalmParams, PalmRanges, Structure};
use stewart_climb::{ClimbConfig, ClimbError, FkMethod, Predictor, Robot, StepRule};
use stewart_kinematics::Vector3;

/// A scenario file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: Option<String>,
    description: Option<String>,
    seed: Option<u64>,
    structure: StructureSpec,
    robot: Option<GeometrySpec>,
    ring: Option<RingSpec>,
    joint_limits: Option<JointLimitsSpec>,
    sensors: Option<SensorsSpec>,
    encoders: Option<EncodersSpec>,
    drive: Option<DriveSpec>,
    climb: Option<ClimbSpec>,
}

/// A structure: `kind` and that kind's keys.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StructureSpec {
    /// A straight vertical pipe.
    Straight {
        /// Length, m.
        length: f64,
        /// Radius, m.
        radius: f64,
    },
    /// A bent pipe (elbow).
    #[serde(alias = "elbow")]
    Arc {
        /// Straight length before the bend, m.
        #[serde(default)]
        lead_in: f64,
        /// Bend radius of the centreline, m.
        bend_radius: f64,
        /// Bend angle, degrees.
        angle_deg: f64,
        /// Straight length after the bend, m.
        #[serde(default)]
        lead_out: f64,
        /// Pipe radius, m.
        radius: f64,
    },
    /// A helical pipe.
    Helix {
        /// Radius of the helix, m.
        helix_radius: f64,
        /// Rise per turn, m.
        pitch: f64,
        /// Arc length, m.
        length: f64,
        /// Pipe radius, m.
        radius: f64,
    },
    /// A palm trunk (every key optional: the default palm's values).
    Palm(PalmSpec),
    /// A random palm of the envelope, from a seed.
    RandomPalm {
        /// Seed of the trunk's shape.
        seed: u64,
    },
    /// The contract's polyline: a tube around a spline through points.
    Polyline {
        /// Points of the centreline, m, in climbing order.
        centerline: Vec<[f64; 3]>,
        /// One radius, m.
        radius: Option<f64>,
        /// Or one radius per point, m.
        radii: Option<Vec<f64>>,
        /// Bark roughness, RMS m.
        #[serde(default)]
        roughness_rms: f64,
        /// Seed of the roughness texture.
        #[serde(default)]
        seed: u64,
    },
}

/// `kind = "palm"` keys.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PalmSpec {
    height: Option<f64>,
    diameter: Option<f64>,
    taper: Option<f64>,
    lean_deg: Option<f64>,
    lean_azimuth_deg: Option<f64>,
    sweep_amplitude: Option<f64>,
    sweep_wavelength: Option<f64>,
    min_bend_radius: Option<f64>,
    narrowings: Option<usize>,
    narrowing_depth: Option<f64>,
    roughness_rms: Option<f64>,
    seed: Option<u64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RingSpec {
    inner_radius: Option<f64>,
    thickness: Option<f64>,
    leg_radius: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointLimitsSpec {
    universal_deg: Option<f64>,
    spherical_deg: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SensorsSpec {
    mount_radius: Option<f64>,
    azimuths_deg: Option<[f64; 3]>,
    noise_sigma: Option<f64>,
    resolution: Option<f64>,
    min_range: Option<f64>,
    max_range: Option<f64>,
    beam_half_angle_deg: Option<f64>,
    lost_echo_probability: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct EncodersSpec {
    noise_sigma: Option<f64>,
    resolution: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DriveSpec {
    max_velocity: Option<f64>,
    max_acceleration: Option<f64>,
    control_rate_hz: Option<f64>,
    clamp_swap_s: Option<f64>,
    tracking_sigma: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClimbSpec {
    delta: Option<f64>,
    min_delta: Option<f64>,
    reference_bend_radius: Option<f64>,
    n_cycles: Option<usize>,
    predictor: Option<String>,
    fk: Option<String>,
    top_margin: Option<f64>,
    max_condition: Option<f64>,
    turn_deg: Option<f64>,
    turn_step_deg: Option<f64>,
    descend: Option<bool>,
    clearance_step: Option<f64>,
}

/// A loaded scenario.
pub struct Loaded {
    /// Its name.
    pub name: String,
    /// Where it came from, for messages (a path or `built-in scenario NAME`).
    pub origin: String,
    /// The structure as specified.
    pub structure: StructureSpec,
    /// Where the structure came from, for messages.
    pub structure_origin: String,
    /// The robot.
    pub robot: Robot,
    /// The climb settings.
    pub config: ClimbConfig,
}

/// A library error about a scenario value: bad input, named by the file.
pub fn input_error(origin: &str, e: ClimbError) -> CliError {
    CliError::input(format!("{origin}: {e}"))
}

/// Loads `--scenario` (a path, or the name of a built-in) or the default `palm`.
pub fn load(scenario: Option<&Path>) -> CliResult<Loaded> {
    match scenario {
        None => {
            let (name, text) = builtin_scenarios::CLIMBING[0];
            parse(text, &builtin_scenarios::origin(name), name)
        }
        Some(p) => {
            let as_name = p
                .to_str()
                .filter(|s| !s.contains('/') && !s.ends_with(".toml"));
            if let Some(name) = as_name {
                if let Some(text) = builtin_scenarios::find(&builtin_scenarios::CLIMBING, name) {
                    return parse(text, &builtin_scenarios::origin(name), name);
                }
            }
            let text = files::read_text(p)?;
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            parse(&text, &p.display().to_string(), &stem)
        }
    }
}

/// Parses scenario text.
pub fn parse(text: &str, origin: &str, default_name: &str) -> CliResult<Loaded> {
    let f: ScenarioFile = files::parse_toml(text, origin)?;
    let _ = f.description;
    let mut robot = Robot::builtin();
    if let Some(g) = &f.robot {
        robot.geometry = g.build(origin)?;
    }
    apply_robot(&mut robot, &f);
    let mut config = ClimbConfig::default();
    if let Some(seed) = f.seed {
        config.seed = seed;
    }
    apply_climb(&mut config, f.climb.unwrap_or_default(), origin)?;
    robot.validate().map_err(|e| input_error(origin, e))?;
    config.validate().map_err(|e| input_error(origin, e))?;
    Ok(Loaded {
        name: f.name.unwrap_or_else(|| default_name.to_string()),
        origin: origin.to_string(),
        structure: f.structure,
        structure_origin: origin.to_string(),
        robot,
        config,
    })
}

/// Reads a `--structure` file (the structure keys at top level).
pub fn load_structure(path: &Path) -> CliResult<StructureSpec> {
    files::read_toml(path)
}

fn apply_robot(robot: &mut Robot, f: &ScenarioFile) {
    fn set<T: Copy>(target: &mut T, v: Option<T>) {
        if let Some(v) = v {
            *target = v;
        }
    }
    if let Some(r) = &f.ring {
        set(&mut robot.ring.inner_radius, r.inner_radius);
        set(&mut robot.ring.thickness, r.thickness);
        set(&mut robot.leg_radius, r.leg_radius);
    }
    if let Some(j) = &f.joint_limits {
        set(&mut robot.joints.universal_deg, j.universal_deg);
        set(&mut robot.joints.spherical_deg, j.spherical_deg);
    }
    if let Some(s) = &f.sensors {
        let r = &mut robot.rangers;
        set(&mut r.mount_radius, s.mount_radius);
        set(&mut r.azimuths_deg, s.azimuths_deg);
        set(&mut r.noise_sigma, s.noise_sigma);
        set(&mut r.resolution, s.resolution);
        set(&mut r.min_range, s.min_range);
        set(&mut r.max_range, s.max_range);
        set(&mut r.beam_half_angle_deg, s.beam_half_angle_deg);
        set(&mut r.lost_echo_probability, s.lost_echo_probability);
    }
    if let Some(e) = &f.encoders {
        set(&mut robot.encoders.noise_sigma, e.noise_sigma);
        set(&mut robot.encoders.resolution, e.resolution);
    }
    if let Some(d) = &f.drive {
        let t = &mut robot.drive;
        set(&mut t.max_velocity, d.max_velocity);
        set(&mut t.max_acceleration, d.max_acceleration);
        set(&mut t.control_rate_hz, d.control_rate_hz);
        set(&mut t.clamp_swap_s, d.clamp_swap_s);
        set(&mut t.tracking_sigma, d.tracking_sigma);
    }
}

fn apply_climb(cfg: &mut ClimbConfig, c: ClimbSpec, origin: &str) -> CliResult<()> {
    let (max, min, reference) = match cfg.step {
        StepRule::Adaptive {
            max,
            min,
            reference_bend_radius,
        } => (max, Some(min), reference_bend_radius),
        StepRule::Fixed(d) => (d, None, 10.0),
    };
    let max = c.delta.unwrap_or(max);
    // Giving `delta` alone asks for a fixed step; `min_delta` makes it adaptive.
    let min = if c.delta.is_some() && c.min_delta.is_none() {
        None
    } else {
        c.min_delta.or(min)
    };
    cfg.step = match min {
        Some(min) => StepRule::Adaptive {
            max,
            min,
            reference_bend_radius: c.reference_bend_radius.unwrap_or(reference),
        },
        None => StepRule::Fixed(max),
    };
    if c.n_cycles.is_some() {
        cfg.n_cycles = c.n_cycles;
    }
    if let Some(p) = c.predictor {
        cfg.predictor = parse_predictor(&p).ok_or_else(|| {
            CliError::input(format!(
                "{origin}: climb.predictor = {p:?} must be \"axis\" or \"paper\""
            ))
        })?;
    }
    if let Some(f) = c.fk {
        cfg.fk = parse_fk(&f).ok_or_else(|| {
            CliError::input(format!(
                "{origin}: climb.fk = {f:?} must be \"newton\" or \"constraints\""
            ))
        })?;
    }
    let set = |t: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *t = v;
        }
    };
    set(&mut cfg.top_margin, c.top_margin);
    set(&mut cfg.max_condition, c.max_condition);
    set(&mut cfg.turn_deg, c.turn_deg);
    set(&mut cfg.turn_step_deg, c.turn_step_deg);
    set(&mut cfg.clearance_step, c.clearance_step);
    if let Some(d) = c.descend {
        cfg.descend = d;
    }
    Ok(())
}

/// `axis` or `paper`.
pub fn parse_predictor(s: &str) -> Option<Predictor> {
    match s {
        "axis" => Some(Predictor::Axis),
        "paper" => Some(Predictor::Paper),
        _ => None,
    }
}

/// `newton` or `constraints`.
pub fn parse_fk(s: &str) -> Option<FkMethod> {
    match s {
        "newton" => Some(FkMethod::Newton),
        "constraints" => Some(FkMethod::Constraints),
        _ => None,
    }
}

/// Builds the structure; library errors name the field (`structure.radius`), which for a
/// `--structure` file (whose keys are at top level) loses its `structure.` prefix.
pub fn build_structure(
    spec: &StructureSpec,
    origin: &str,
    top_level: bool,
) -> CliResult<Structure> {
    let built = match spec {
        StructureSpec::Straight { length, radius } => Structure::straight(*length, *radius),
        StructureSpec::Arc {
            lead_in,
            bend_radius,
            angle_deg,
            lead_out,
            radius,
        } => Structure::elbow(*lead_in, *bend_radius, *angle_deg, *lead_out, *radius),
        StructureSpec::Helix {
            helix_radius,
            pitch,
            length,
            radius,
        } => Structure::helix(*helix_radius, *pitch, *length, *radius),
        StructureSpec::Palm(p) => Structure::palm(&palm_params(p)),
        StructureSpec::RandomPalm { seed } => {
            Structure::palm(&PalmParams::random(&PalmRanges::envelope(), *seed))
        }
        StructureSpec::Polyline {
            centerline,
            radius,
            radii,
            roughness_rms,
            seed,
        } => {
            let pts: Vec<Vector3<f64>> = centerline.iter().map(|p| Vector3::from(*p)).collect();
            let rs = match (radius, radii) {
                (Some(r), None) => vec![*r],
                (None, Some(rs)) => rs.clone(),
                _ => {
                    return Err(CliError::input(format!(
                        "{origin}: give either radius or radii (one per centerline point)"
                    )))
                }
            };
            Structure::polyline(&pts, &rs, *roughness_rms, *seed)
        }
    };
    built.map_err(|e| {
        let msg = e.to_string();
        let msg = if top_level {
            msg.replacen("structure.", "", 1)
        } else {
            msg
        };
        CliError::input(format!("{origin}: {msg}"))
    })
}

/// The palm's parameters: the default palm's, overridden key by key.
pub fn palm_params(p: &PalmSpec) -> PalmParams {
    let d = PalmParams::default();
    PalmParams {
        height: p.height.unwrap_or(d.height),
        diameter: p.diameter.unwrap_or(d.diameter),
        taper: p.taper.unwrap_or(d.taper),
        lean_deg: p.lean_deg.unwrap_or(d.lean_deg),
        lean_azimuth_deg: p.lean_azimuth_deg.unwrap_or(d.lean_azimuth_deg),
        sweep_amplitude: p.sweep_amplitude.unwrap_or(d.sweep_amplitude),
        sweep_wavelength: p.sweep_wavelength.unwrap_or(d.sweep_wavelength),
        min_bend_radius: p.min_bend_radius.unwrap_or(d.min_bend_radius),
        narrowings: p.narrowings.unwrap_or(d.narrowings),
        narrowing_depth: p.narrowing_depth.unwrap_or(d.narrowing_depth),
        roughness_rms: p.roughness_rms.unwrap_or(d.roughness_rms),
        seed: p.seed.unwrap_or(d.seed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn scenario_text_never_panics(s in "(\\[structure\\]|\\[sensors\\]|\\[climb\\]|kind|=|\"palm\"|\"straight\"|\"polyline\"|radius|length|centerline|delta|noise_sigma|\\[|\\]|,|-?[0-9.e]{1,6}|nan|inf|\\n| ){0,60}") {
            if let Ok(l) = parse(&s, "s.toml", "s") {
                let _ = build_structure(&l.structure, "s.toml", false);
            }
        }
    }

    #[test]
    fn every_builtin_parses_and_builds() {
        for (name, text) in builtin_scenarios::CLIMBING {
            let l = parse(text, name, name).unwrap_or_else(|e| panic!("{name}: {e}"));
            build_structure(&l.structure, name, false).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn misspelt_and_bad_values_are_named() {
        let e = parse("[structure]\nkind = \"straight\"\nlength = 5.0\nradius = 0.2\n[sensors]\nnoise_sigmaa = 1.0\n", "s.toml", "s")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("s.toml") && e.contains("noise_sigmaa"), "{e}");
        let e = parse("[structure]\nkind = \"straight\"\nlength = 5.0\nradius = 0.2\n[sensors]\nnoise_sigma = -3.0\n", "s.toml", "s")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert_eq!(e, "s.toml: sensors.noise_sigma = -3 must be >= 0");
        let l = parse(
            "[structure]\nkind = \"straight\"\nlength = 5.0\nradius = -0.2\n",
            "s.toml",
            "s",
        )
        .ok()
        .unwrap();
        let e = build_structure(&l.structure, "s.toml", false)
            .err()
            .unwrap()
            .to_string();
        assert_eq!(e, "s.toml: structure.radius = -0.2 must be > 0");
        let e = parse("[structure]\nkind = \"cone\"\n", "s.toml", "s")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("cone"), "{e}");
    }
}
