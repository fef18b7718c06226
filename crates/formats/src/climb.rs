//! Climbing scenarios: a `[structure]` (the keys of a structure file), an optional
//! `[robot]` geometry (the built-in climbing robot when left out) and optional `[ring]`,
//! `[joint_limits]`, `[sensors]`, `[encoders]`, `[drive]`, `[mechanics]` and `[climb]` tables whose keys
//! override the built-in robot's and the default climb's values one by one.
//!
//! ```
//! use stewart_formats::{builtin, climb};
//! let s = climb::parse(builtin::CLIMBING[1].text, "built-in scenario pipe", "pipe").unwrap();
//! assert_eq!(s.name, "pipe");
//! assert_eq!(s.structure.length(), 6.0);
//! ```

use crate::error::Result;
use crate::names::opt_name;
use crate::reader::{range_message, Doc, Lines, Section};
use crate::text::read_text_capped;
use crate::FormatError;
use std::path::Path;
use stewart_climb::config::RecordedCommands;
use stewart_climb::config::Singularity;
use stewart_climb::rings::Ring;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbConfig, ClimbError, FkMethod, Predictor, Robot, StepRule};

pub use crate::names::MAX_NAME_CHARS;

/// Largest scenario file read, bytes (1 MiB; the built-in ones are a few kilobytes).
pub const MAX_BYTES: u64 = 1 << 20;

/// A climbing scenario, validated.
#[derive(Debug, Clone)]
pub struct ClimbScenario {
    /// Its `name` (or the file's stem).
    pub name: String,
    /// The structure to climb.
    pub structure: Structure,
    /// The robot.
    pub robot: Robot,
    /// The climb's settings.
    pub config: ClimbConfig,
    /// Where each field was, for errors found later.
    pub lines: Lines,
}

/// Parses scenario text; `origin` names it in messages, `default_name` is used when it has
/// no `name`.
pub fn parse(text: &str, origin: &str, default_name: &str) -> Result<ClimbScenario> {
    let doc = Doc::parse(text, origin)?;
    let mut s = read(&doc, default_name)?;
    s.lines = doc.into_lines();
    Ok(s)
}

/// Reads and parses the scenario file at `path` (at most [`MAX_BYTES`]).
pub fn load(path: &Path) -> Result<ClimbScenario> {
    let text = read_text_capped(path, MAX_BYTES, "a scenario file")?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    parse(&text, &path.display().to_string(), &stem)
}

/// Reads a climbing scenario, stage by stage in the order of the checks: the names and
/// seed, `[structure]`, the robot, the climb, then the whole (the robot and the climb's
/// settings validated, the structure through the rings, the recorded commands bounded).
pub(crate) fn read(doc: &Doc, default_name: &str) -> Result<ClimbScenario> {
    let mut root = doc.root();
    let name = opt_name(&mut root, "name")?.unwrap_or_else(|| default_name.to_string());
    let _ = opt_name(&mut root, "description")?;
    let seed = root.opt_seed("seed")?;
    let structure = structure_table(&mut root)?;
    let robot = robot(&mut root)?;
    let config = config(&mut root, seed)?;
    root.finish()?;
    robot.validate().map_err(|e| library_error(doc, e))?;
    config.validate().map_err(|e| library_error(doc, e))?;
    let s = ClimbScenario {
        name,
        structure,
        robot,
        config,
        lines: Lines::none(doc.origin()),
    };
    check_record(&s, &s.structure, doc).map_err(|e| library_error(doc, e))?;
    Ok(s)
}

/// `[structure]`: the keys of a structure file.
fn structure_table(root: &mut Section<'_>) -> Result<Structure> {
    let mut t = root.table("structure")?;
    let s = crate::structure::read(&mut t)?;
    t.finish()?;
    Ok(s)
}

/// Reads the optional table `key` of `root` with `f` and finishes it.
fn overrides<'d>(
    root: &mut Section<'d>,
    key: &'static str,
    f: impl FnOnce(&mut Section<'d>) -> Result<()>,
) -> Result<()> {
    if let Some(mut t) = root.opt_table(key)? {
        f(&mut t)?;
        t.finish()?;
    }
    Ok(())
}

/// The built-in robot, its geometry replaced by `[robot]`'s and its values by those of
/// `[ring]`, `[joint_limits]`, `[sensors]`, `[encoders]`, `[drive]` and `[mechanics]`.
fn robot(root: &mut Section<'_>) -> Result<Robot> {
    let mut robot = Robot::builtin();
    if let Some(mut r) = root.opt_table("robot")? {
        robot.geometry = crate::geometry_keys::read(&mut r)?;
        r.finish()?;
    }
    overrides(root, "ring", |t| ring(t, &mut robot))?;
    overrides(root, "joint_limits", |t| joint_limits(t, &mut robot))?;
    overrides(root, "sensors", |t| sensors(t, &mut robot))?;
    overrides(root, "encoders", |t| encoders(t, &mut robot))?;
    overrides(root, "drive", |t| drive(t, &mut robot))?;
    overrides(root, "mechanics", |t| mechanics(t, &mut robot))?;
    Ok(robot)
}

/// `[ring]`.
fn ring(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    set(t, "inner_radius", &mut robot.ring.inner_radius)?;
    set(t, "thickness", &mut robot.ring.thickness)?;
    set(t, "clamp_min_radius", &mut robot.ring.clamp_min_radius)?;
    set(t, "leg_radius", &mut robot.leg_radius)
}

/// `[joint_limits]`.
fn joint_limits(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    set(t, "universal_deg", &mut robot.joints.universal_deg)?;
    set(t, "spherical_deg", &mut robot.joints.spherical_deg)
}

/// `[sensors]`: the range finders.
fn sensors(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    let r = &mut robot.rangers;
    set(t, "mount_radius", &mut r.mount_radius)?;
    if let Some(a) = t.opt_array::<3>("azimuths_deg")? {
        r.azimuths_deg = a;
    }
    set(t, "noise_sigma", &mut r.noise_sigma)?;
    set(t, "resolution", &mut r.resolution)?;
    set(t, "min_range", &mut r.min_range)?;
    set(t, "max_range", &mut r.max_range)?;
    set(t, "beam_half_angle_deg", &mut r.beam_half_angle_deg)?;
    set(t, "lost_echo_probability", &mut r.lost_echo_probability)?;
    if let Some(g) = t.opt_bool("ground")? {
        r.ground = g;
    }
    set(t, "ground_max_range", &mut r.ground_max_range)
}

/// `[encoders]`.
fn encoders(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    set(t, "noise_sigma", &mut robot.encoders.noise_sigma)?;
    set(t, "resolution", &mut robot.encoders.resolution)
}

/// `[drive]`.
fn drive(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    let d = &mut robot.drive;
    set(t, "max_velocity", &mut d.max_velocity)?;
    set(t, "max_acceleration", &mut d.max_acceleration)?;
    set(t, "max_jerk", &mut d.max_jerk)?;
    set(t, "control_rate_hz", &mut d.control_rate_hz)?;
    set(t, "clamp_swap_s", &mut d.clamp_swap_s)?;
    set(t, "tracking_sigma", &mut d.tracking_sigma)
}

/// `[mechanics]`.
fn mechanics(t: &mut Section<'_>, robot: &mut Robot) -> Result<()> {
    let m = &mut robot.mechanics;
    if let Some(a) = t.opt_array::<2>("ring_kg")? {
        m.ring_kg = a;
    }
    set(t, "leg_kg", &mut m.leg_kg)?;
    set(t, "leg_com_fraction", &mut m.leg_com_fraction)?;
    set(t, "payload_kg", &mut m.payload_kg)?;
    if let Some(r) = t.opt_int("payload_ring", 1, 2)? {
        m.payload_ring = if r == 1 { Ring::One } else { Ring::Two };
    }
    if let Some(a) = t.opt_array::<3>("payload_offset")? {
        m.payload_offset = a;
    }
    set(t, "clamp_friction", &mut m.clamp_friction)?;
    set(t, "clamp_stiffness", &mut m.clamp_stiffness)?;
    set(t, "leg_stiffness", &mut m.leg_stiffness)
}

/// The default climb, its seed replaced by the top-level `seed` and its values by
/// `[climb]`'s.
fn config(root: &mut Section<'_>, seed: Option<u64>) -> Result<ClimbConfig> {
    let mut config = ClimbConfig::default();
    if let Some(seed) = seed {
        config.seed = seed;
    }
    overrides(root, "climb", |t| read_climb(t, &mut config))?;
    Ok(config)
}

fn set(t: &mut Section<'_>, key: &'static str, target: &mut f64) -> Result<()> {
    if let Some(v) = t.opt_f64(key)? {
        *target = v;
    }
    Ok(())
}

fn read_climb(c: &mut Section<'_>, cfg: &mut ClimbConfig) -> Result<()> {
    let (max, min, reference) = match cfg.step {
        StepRule::Adaptive {
            max,
            min,
            reference_bend_radius,
        } => (max, Some(min), reference_bend_radius),
        StepRule::Fixed(d) => (d, None, 10.0),
    };
    let delta = c.opt_f64("delta")?;
    let min_delta = c.opt_f64("min_delta")?;
    let reference_bend_radius = c.opt_f64("reference_bend_radius")?;
    let max = delta.unwrap_or(max);
    // Giving `delta` alone asks for a fixed step; `min_delta` makes it adaptive.
    let min = if delta.is_some() && min_delta.is_none() {
        None
    } else {
        min_delta.or(min)
    };
    cfg.step = match min {
        Some(min) => StepRule::Adaptive {
            max,
            min,
            reference_bend_radius: reference_bend_radius.unwrap_or(reference),
        },
        None => StepRule::Fixed(max),
    };
    if let Some(n) = c.opt_int("n_cycles", 1, stewart_climb::config::MAX_CYCLES as i64)? {
        cfg.n_cycles = Some(n as usize);
    }
    if let Some(p) = c.opt_choice("predictor", &["axis", "paper"])? {
        cfg.predictor = parse_predictor(p).unwrap_or(cfg.predictor);
    }
    if let Some(f) = c.opt_choice("fk", &["newton", "constraints"])? {
        cfg.fk = parse_fk(f).unwrap_or(cfg.fk);
    }
    set(c, "top_margin", &mut cfg.top_margin)?;
    set(c, "ground_clearance_m", &mut cfg.ground_clearance)?;
    let inst = &mut cfg.installation;
    for (r, (offset, tilt)) in [
        ("ring1_offset_m", "ring1_tilt_deg"),
        ("ring2_offset_m", "ring2_tilt_deg"),
    ]
    .into_iter()
    .enumerate()
    {
        if let Some(v) = c.opt_array::<2>(offset)? {
            inst.offset_m[r] = v;
        }
        if let Some(v) = c.opt_array::<2>(tilt)? {
            inst.tilt_deg[r] = v;
        }
    }
    set(c, "max_condition", &mut cfg.max_condition)?;
    if let Some(m) = c.opt_choice("singularity", &["legs", "phi_q"])? {
        cfg.singularity = Singularity::parse(m).unwrap_or(cfg.singularity);
    }
    set(c, "max_phi_q_condition", &mut cfg.max_phi_q_condition)?;
    if let Some(r) = c.opt_bool("recovery")? {
        cfg.recovery = r;
    }
    set(c, "turn_deg", &mut cfg.turn_deg)?;
    set(c, "turn_step_deg", &mut cfg.turn_step_deg)?;
    if let Some(d) = c.opt_bool("descend")? {
        cfg.descend = d;
    }
    if let Some(m) = c.opt_choice("motion", &["trapezoid", "s-curve"])? {
        cfg.motion = stewart_climb::config::Motion::parse(m).unwrap_or(cfg.motion);
    }
    if let Some(b) = c.opt_bool("blend")? {
        cfg.blend = b;
    }
    set(c, "clearance_step", &mut cfg.clearance_step)?;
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

/// The field of the file a library field name stands for (the robot library names the
/// `[ring]` keys `robot.ring.*`).
fn file_field(field: &str) -> String {
    match field {
        "robot.ring.inner_radius" => "ring.inner_radius".into(),
        "robot.ring.thickness" => "ring.thickness".into(),
        "robot.ring.clamp_min_radius" => "ring.clamp_min_radius".into(),
        "robot.leg_radius" => "ring.leg_radius".into(),
        f => f.to_string(),
    }
}

fn located(lines: impl Fn(&str) -> Option<usize>, origin: &str, e: ClimbError) -> FormatError {
    match e {
        ClimbError::InvalidParameter {
            field,
            value,
            requirement,
        } => {
            let f = file_field(&field);
            FormatError::at(origin, lines(&f), range_message(&f, value, &requirement))
        }
        ClimbError::Invalid { field, message } => {
            let f = file_field(&field);
            FormatError::at(origin, lines(&f), format!("{f}: {message}"))
        }
        e @ ClimbError::Installation(_) => FormatError::at(origin, None, e.to_string()),
    }
}

fn library_error(doc: &Doc, e: ClimbError) -> FormatError {
    located(|f| doc.line_of_field(f), doc.origin(), e)
}

/// What a climb of `structure` by this scenario's robot needs before it runs: the structure
/// through the rings, the recorded commands within their bound.
fn check_record(s: &ClimbScenario, structure: &Structure, _doc: &Doc) -> Result<(), ClimbError> {
    s.robot.check_structure(structure)?;
    if !s.config.record {
        return Ok(());
    }
    let length = structure.length();
    RecordedCommands::estimate(length, &s.robot.drive, &s.config).check(length, &s.robot.drive)
}

impl ClimbScenario {
    /// A library error about this scenario's values (from a climb of it), its field named
    /// as in the file and placed at its line.
    pub fn error(&self, e: ClimbError) -> FormatError {
        located(|f| self.lines.line_of(f), self.lines.origin(), e)
    }

    /// Checks that `structure` (this scenario's, or one given separately) passes through
    /// the robot's rings ([`stewart_climb::Robot::check_structure`]) and that a recorded
    /// climb of it stays within [`stewart_climb::config::MAX_RECORDED_COMMANDS`], naming
    /// the scenario's field that makes it too large.
    pub fn check_structure(&self, structure: &Structure) -> Result<()> {
        self.robot
            .check_structure(structure)
            .map_err(|e| self.error(e))?;
        if !self.config.record {
            return Ok(());
        }
        let length = structure.length();
        RecordedCommands::estimate(length, &self.robot.drive, &self.config)
            .check(length, &self.robot.drive)
            .map_err(|e| self.error(e))
    }
}

/// The scenario of a `--scenario` argument by the rule of [`crate::builtin`], or the
/// default built-in when there is none.
pub fn scenario(arg: Option<&Path>) -> Result<ClimbScenario> {
    use crate::builtin::{Family, Source};
    match arg
        .map(|a| crate::builtin::resolve_here(a, Family::Climbing))
        .transpose()?
    {
        None => {
            let b = Family::Climbing.default_scenario();
            parse(b.text, &b.origin(), b.name)
        }
        Some(Source::Builtin(b)) => parse(b.text, &b.origin(), b.name),
        Some(Source::File(p)) => load(&p),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PIPE: &str = "[structure]\nkind = \"straight\"\nlength = 3\nradius = 0.2\n";

    fn err(text: &str) -> String {
        parse(text, "s.toml", "s").unwrap_err().to_string()
    }

    #[test]
    fn every_builtin_parses() {
        for b in crate::builtin::CLIMBING {
            parse(b.text, b.name, b.name).unwrap_or_else(|e| panic!("{}: {e}", b.name));
        }
    }

    #[test]
    fn typos_inside_structure_are_at_their_line() {
        let e = err("[structure]\nkind = \"straight\"\nlenght = 3\nradius = 0.2\n");
        assert!(
            e.starts_with("s.toml: line 3: unknown key structure.lenght in [structure]"),
            "{e}"
        );
        let e = err(&format!("{PIPE}[sensors]\nnoise_sigmaa = 1.0\n"));
        assert!(
            e.starts_with("s.toml: line 6: unknown key sensors.noise_sigmaa"),
            "{e}"
        );
        let e = err(&format!("{PIPE}[climb]\ndelta = \"big\"\n"));
        assert!(
            e.starts_with("s.toml: line 6: climb.delta must be a number"),
            "{e}"
        );
    }

    #[test]
    fn values_are_blamed_on_the_field_given() {
        let e = err(&format!("{PIPE}[drive]\nmax_velocity = 1e-300\n"));
        assert_eq!(
            e,
            "s.toml: line 6: drive.max_velocity = 1e-300 must be a finite number in [0.0001, 10] m/s"
        );
        let e = err(&format!("{PIPE}[drive]\nclamp_swap_s = 1e300\n"));
        assert!(
            e.starts_with("s.toml: line 6: drive.clamp_swap_s = 1e300 must be"),
            "{e}"
        );
        let e = err(&format!("{PIPE}[ring]\ninner_radius = -1\n"));
        assert_eq!(
            e,
            "s.toml: line 6: ring.inner_radius = -1 must be a finite number in (0, 2] m"
        );
        let e = err(&format!("{PIPE}[sensors]\nnoise_sigma = -3.0\n"));
        assert_eq!(
            e,
            "s.toml: line 6: sensors.noise_sigma = -3 must be a finite number in [0, 0.05] m"
        );
        let e = err(&format!("{PIPE}[climb]\nn_cycles = 99999999999\n"));
        assert!(
            e.contains("line 6: climb.n_cycles = 99999999999 must be in 1..=1000000"),
            "{e}"
        );
    }

    #[test]
    fn the_singularity_measure_is_read_and_a_wrong_name_is_blamed() {
        let s = parse(
            &format!("{PIPE}[climb]\nsingularity = \"phi_q\"\nmax_phi_q_condition = 5e3\nrecovery = false\n"),
            "s.toml",
            "s",
        )
        .unwrap();
        assert_eq!(s.config.singularity, Singularity::PhiQ);
        assert_eq!(s.config.max_phi_q_condition, 5e3);
        assert!(!s.config.recovery);
        let d = parse(PIPE, "s.toml", "s").unwrap();
        assert_eq!(d.config.singularity, Singularity::Legs);
        assert!(d.config.recovery);
        let e = err(&format!("{PIPE}[climb]\nsingularity = \"det\"\n"));
        assert_eq!(
            e,
            "s.toml: line 6: climb.singularity = \"det\" must be one of legs, phi_q"
        );
        let e = err(&format!("{PIPE}[climb]\nmax_phi_q_condition = 0.5\n"));
        assert!(
            e.starts_with("s.toml: line 6: climb.max_phi_q_condition = 0.5 must be"),
            "{e}"
        );
    }

    #[test]
    fn the_recorded_commands_are_bounded_up_front_with_the_swaps() {
        // 60 s swaps at 50 Hz on a 4 km pipe: 8e4 swaps of 3000 vectors each.
        let text = "[structure]\nkind = \"straight\"\nlength = 4000\nradius = 0.2\n[drive]\ncontrol_rate_hz = 50\nclamp_swap_s = 60\n";
        let e = err(text);
        assert!(e.starts_with("s.toml: line 7: drive.clamp_swap_s = 60 at drive.control_rate_hz = 50 would record at least"), "{e}");
    }
}
