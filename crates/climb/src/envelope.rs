//! The climber's envelope: the range of trunk diameters the rings clamp, the smallest bend
//! radius and the largest lean the robot climbs, each found by bisection over generated
//! structures, several seeds per trial, in parallel.
//!
//! Each limit is one [`Search`] between an *easy* value, where the robot is expected to
//! climb, and a *hard* one, where it is expected not to. The easy end is tried first, then
//! the hard end, then the middle of the last passing and the first failing value until
//! they are at most the search's tolerance apart. A trial passes only if every seed
//! passes, and a seed passes when the climb reaches the top with no stroke or joint-range
//! violation and a positive clearance ([`Trial`]). The limit reported is the last value
//! that passed: every figure is one the robot was seen to climb. The search assumes one
//! limit inside its bracket (pass on one side, fail on the other); when the hard end passes
//! too the limit lies beyond the bracket ([`Bound::BeyondBracket`]) and only the bracket
//! end is reported.
//!
//! The trials, with `d` the design envelope's thickest trunk (0.50 m) unless set otherwise,
//! and the bark of [`EnvelopeOptions::roughness_rms`] on every trunk:
//!
//! * **diameter**: a straight vertical trunk of that diameter, [`EnvelopeOptions::length`]
//!   long;
//! * **bend radius**: an arc (`elbow`) of that centreline radius, 1 m straight before and
//!   after it, through 60° or more so that the arc is at least 2 m long (the whole robot
//!   stands in it); diameter `d`;
//! * **lean**: a straight trunk of diameter `d` leaning by that angle from vertical.
//!
//! Seed index `k` (0, 1, ...) draws the sensor noise and the bark, and turns the robot about
//! the trunk by `k` times the golden angle (137.5°, [`turned`]): the seeds see a bend or a
//! lean from different sides of the rings, whatever the rings' symmetry.
//!
//! The limit's binding reason ([`Limit::binding`]) is why the first failing seed failed at
//! the failing value nearest the limit.
//!
//! The climb's kinematics do not see gravity: a leaning straight trunk is the vertical one
//! turned rigidly, and its climb differs only through the bark, a texture fixed in space.
//! The lean search therefore finds no kinematic limit inside its bracket; what a lean
//! changes are the forces ([`crate::statics`]), which every trial's summary carries in its
//! sizing table. The thinnest trunk is bounded by the clamps' reach
//! ([`crate::RingBody::clamp_min_radius`]): a ring whose pads cannot reach the structure
//! cannot be installed, nor clamp later.
//!
//! ```
//! use stewart_climb::envelope::{bisect, Bound, Probe, Search};
//! // A predicate with a known threshold: values up to 0.613 pass.
//! let s = Search { easy: 0.3, hard: 1.0, tolerance: 0.002 };
//! let limit = bisect(&s, |v| Probe::of(v <= 0.613, "too_large"));
//! assert_eq!(limit.bound, Bound::Found);
//! let (pass, fail) = (limit.passed.unwrap(), limit.failed.unwrap());
//! assert!(pass <= 0.613 && fail > 0.613 && fail - pass <= 0.002);
//! assert_eq!(limit.binding.as_deref(), Some("too_large"));
//! ```

use crate::config::ClimbConfig;
use crate::error::{in_range, ClimbError};
use crate::report::Summary;
use crate::robot::Robot;
use crate::sim::climb;
use crate::structure::{Bark, Centerline, PalmParams, PalmRanges, RadiusProfile, Structure};
use nalgebra::{Rotation3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use stewart_kinematics::Geometry;

/// The golden angle, degrees: seed index `k` turns the robot by `k` times it, so any number
/// of seeds spreads over the rings' sides whatever their symmetry.
pub const GOLDEN_ANGLE_DEG: f64 = 137.507_764_050_037_85;

/// Most seeds per trial.
pub const MAX_SEEDS: u64 = 1000;

/// A limit of the envelope.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantity {
    /// The thinnest trunk the robot climbs, m.
    DiameterMin,
    /// The thickest trunk the robot climbs, m.
    DiameterMax,
    /// The smallest centreline bend radius the robot climbs, m.
    MinBendRadius,
    /// The largest lean from vertical the robot climbs, degrees.
    MaxLean,
}

impl Quantity {
    /// Every quantity, in report order.
    pub const ALL: [Quantity; 4] = [
        Quantity::DiameterMin,
        Quantity::DiameterMax,
        Quantity::MinBendRadius,
        Quantity::MaxLean,
    ];

    /// Its key in reports (with its unit).
    ///
    /// ```
    /// use stewart_climb::envelope::Quantity;
    /// assert_eq!(Quantity::MaxLean.key(), "max_lean_deg");
    /// ```
    pub fn key(&self) -> &'static str {
        match self {
            Quantity::DiameterMin => "diameter_min_m",
            Quantity::DiameterMax => "diameter_max_m",
            Quantity::MinBendRadius => "min_bend_radius_m",
            Quantity::MaxLean => "max_lean_deg",
        }
    }

    /// Its unit: `m` or `deg`.
    pub fn unit(&self) -> &'static str {
        match self {
            Quantity::MaxLean => "deg",
            _ => "m",
        }
    }

    /// A short description for tables and plots.
    pub fn title(&self) -> &'static str {
        match self {
            Quantity::DiameterMin => "smallest trunk diameter",
            Quantity::DiameterMax => "largest trunk diameter",
            Quantity::MinBendRadius => "smallest bend radius",
            Quantity::MaxLean => "largest lean from vertical",
        }
    }
}

/// A bisection bracket: the robot is expected to climb at `easy` and not at `hard`; the
/// search ends when the last passing and the first failing value are at most `tolerance`
/// apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// The end where the robot is expected to climb.
    pub easy: f64,
    /// The end where it is expected not to.
    pub hard: f64,
    /// Largest distance between the last pass and the first failure at the end.
    pub tolerance: f64,
}

impl Search {
    /// The most trials the search makes: both ends, then one per halving of the bracket
    /// down to the tolerance.
    ///
    /// ```
    /// use stewart_climb::envelope::Search;
    /// // 0.355 m down to 2 mm: 0.355 / 2^8 = 1.4 mm after 8 halvings.
    /// assert_eq!(Search { easy: 0.375, hard: 0.02, tolerance: 0.002 }.max_trials(), 10);
    /// ```
    pub fn max_trials(&self) -> usize {
        let mut span = (self.hard - self.easy).abs();
        let mut n = 2;
        while span > self.tolerance && n < 200 {
            span /= 2.0;
            n += 1;
        }
        n
    }

    /// Checks the bracket: finite ends in `[lo, hi]`, a positive tolerance smaller than the
    /// bracket. `field` names it in messages.
    pub fn validate(&self, field: &str, lo: f64, hi: f64) -> Result<(), ClimbError> {
        in_range(&format!("{field}.easy"), self.easy, lo, hi)?;
        in_range(&format!("{field}.hard"), self.hard, lo, hi)?;
        let span = (self.hard - self.easy).abs();
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < span) {
            return Err(ClimbError::param(
                format!("{field}.tolerance"),
                self.tolerance,
                format!("must be > 0 and smaller than the bracket ({span})"),
            ));
        }
        Ok(())
    }
}

/// What one trial of a bisection found: whether it passed, and why not.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Whether the robot climbed (every seed).
    pub passed: bool,
    /// Why the first failing seed failed (`reached_top` when all passed).
    pub reason: String,
}

impl Probe {
    /// A probe that passed or failed for `reason`.
    pub fn of(passed: bool, reason: impl Into<String>) -> Probe {
        Probe {
            passed,
            reason: if passed {
                "reached_top".into()
            } else {
                reason.into()
            },
        }
    }
}

/// Where a limit lies with respect to its bracket.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// Between [`Limit::passed`] and [`Limit::failed`], at most the tolerance apart.
    Found,
    /// Beyond the hard end, which passed: the limit is at least that hard.
    BeyondBracket,
    /// The easy end failed already: the robot does not climb anywhere in the bracket.
    FailsAtEasyEnd,
}

impl Bound {
    /// The snake_case name used in reports.
    pub fn as_str(&self) -> &'static str {
        match self {
            Bound::Found => "found",
            Bound::BeyondBracket => "beyond_bracket",
            Bound::FailsAtEasyEnd => "fails_at_easy_end",
        }
    }
}

/// The result of one search.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// The bracket searched.
    pub search: Search,
    /// Where the limit lies.
    pub bound: Bound,
    /// The hardest value that passed: the limit as reported (`None` when the easy end
    /// failed).
    pub passed: Option<f64>,
    /// The easiest value that failed (`None` when the hard end passed).
    pub failed: Option<f64>,
    /// Why the trial at [`Limit::failed`] failed: the binding limit.
    pub binding: Option<String>,
    /// Trials made (values tried).
    pub trials: usize,
}

impl Limit {
    /// Whether the limit reaches `design`: the value that passed is `design` or harder.
    ///
    /// ```
    /// use stewart_climb::envelope::{bisect, Probe, Search};
    /// let s = Search { easy: 20.0, hard: 0.5, tolerance: 0.1 };
    /// let limit = bisect(&s, |r| Probe::of(r >= 1.37, "collision"));
    /// assert!(limit.meets(4.0) && limit.meets(1.5) && !limit.meets(1.0));
    /// ```
    pub fn meets(&self, design: f64) -> bool {
        let toward_hard = (self.search.hard - self.search.easy).signum();
        self.passed
            .is_some_and(|p| (p - design) * toward_hard >= -1e-12 * design.abs().max(1.0))
    }
}

/// Finds the limit of `search` by bisection with `probe` (see the module documentation).
pub fn bisect(search: &Search, mut probe: impl FnMut(f64) -> Probe) -> Limit {
    let easy = probe(search.easy);
    if !easy.passed {
        return Limit {
            search: *search,
            bound: Bound::FailsAtEasyEnd,
            passed: None,
            failed: Some(search.easy),
            binding: Some(easy.reason),
            trials: 1,
        };
    }
    let hard = probe(search.hard);
    if hard.passed {
        return Limit {
            search: *search,
            bound: Bound::BeyondBracket,
            passed: Some(search.hard),
            failed: None,
            binding: None,
            trials: 2,
        };
    }
    let (mut pass, mut fail, mut why, mut trials) = (search.easy, search.hard, hard.reason, 2);
    while (fail - pass).abs() > search.tolerance && trials < search.max_trials() {
        let mid = 0.5 * (pass + fail);
        let p = probe(mid);
        trials += 1;
        if p.passed {
            pass = mid;
        } else {
            fail = mid;
            why = p.reason;
        }
    }
    Limit {
        search: *search,
        bound: Bound::Found,
        passed: Some(pass),
        failed: Some(fail),
        binding: Some(why),
        trials,
    }
}

/// The design envelope the robot is held against (SCENARIOS.md): the extremes of the
/// random palms of [`PalmRanges::envelope`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignEnvelope {
    /// Thinnest local trunk diameter: the thinnest trunk narrowed by the largest diameter
    /// change, m (0.25 m − 10 %).
    pub diameter_min_m: f64,
    /// Thickest local trunk diameter: the thickest trunk swollen by the largest diameter
    /// change, m (0.50 m + 10 %).
    pub diameter_max_m: f64,
    /// Smallest centreline bend radius, m.
    pub min_bend_radius_m: f64,
    /// Largest lean from vertical, degrees.
    pub max_lean_deg: f64,
}

impl DesignEnvelope {
    /// The extremes of `ranges`.
    ///
    /// ```
    /// use stewart_climb::{envelope::DesignEnvelope, structure::PalmRanges};
    /// let d = DesignEnvelope::of(&PalmRanges::envelope());
    /// assert!((d.diameter_min_m - 0.225).abs() < 1e-12 && (d.diameter_max_m - 0.55).abs() < 1e-12);
    /// assert_eq!((d.min_bend_radius_m, d.max_lean_deg), (4.0, 20.0));
    /// ```
    pub fn of(ranges: &PalmRanges) -> DesignEnvelope {
        let change = ranges.narrowing_depth.1;
        DesignEnvelope {
            diameter_min_m: ranges.diameter.0 * (1.0 - change),
            diameter_max_m: ranges.diameter.1 * (1.0 + change),
            min_bend_radius_m: ranges.min_bend_radius.0,
            max_lean_deg: ranges.lean_deg.1,
        }
    }

    /// The design value of `q`.
    pub fn value(&self, q: Quantity) -> f64 {
        match q {
            Quantity::DiameterMin => self.diameter_min_m,
            Quantity::DiameterMax => self.diameter_max_m,
            Quantity::MinBendRadius => self.min_bend_radius_m,
            Quantity::MaxLean => self.max_lean_deg,
        }
    }
}

/// How the envelope is searched.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeOptions {
    /// Seeds per trial (`first_seed..first_seed + seeds`): each draws the sensor noise and
    /// the bark, and turns the robot about the trunk.
    pub seeds: u64,
    /// The first seed.
    pub first_seed: u64,
    /// Length of the straight trunks (diameter and lean trials), m.
    pub length: f64,
    /// RMS bark roughness of every trunk, m.
    pub roughness_rms: f64,
    /// Diameter of the trunks of the bend and lean trials, m.
    pub trunk_diameter: f64,
    /// Thinnest-trunk search, diameters in m.
    pub diameter_min: Search,
    /// Thickest-trunk search, diameters in m.
    pub diameter_max: Search,
    /// Bend-radius search, centreline radii in m.
    pub bend_radius: Search,
    /// Lean search, degrees from vertical.
    pub lean: Search,
}

impl Default for EnvelopeOptions {
    /// 3 seeds from 0; 4 m trunks with the design's roughest bark (3 mm RMS); bends and
    /// leans on the design's thickest trunk (0.50 m); diameters searched to 2 mm between
    /// 0.375 m and 0.002 m or 1.0 m, bend radii to 0.1 m between 20 m and 0.5 m, leans to
    /// 0.5° between 0° and 80° (the largest lean of a palm).
    fn default() -> Self {
        let env = PalmRanges::envelope();
        let middle = 0.5 * (env.diameter.0 + env.diameter.1);
        EnvelopeOptions {
            seeds: 3,
            first_seed: 0,
            length: 4.0,
            roughness_rms: env.roughness_rms.1,
            trunk_diameter: env.diameter.1,
            diameter_min: Search {
                easy: middle,
                hard: 0.002,
                tolerance: 0.002,
            },
            diameter_max: Search {
                easy: middle,
                hard: 1.0,
                tolerance: 0.002,
            },
            bend_radius: Search {
                easy: 20.0,
                hard: 0.5,
                tolerance: 0.1,
            },
            lean: Search {
                easy: 0.0,
                hard: 80.0,
                tolerance: 0.5,
            },
        }
    }
}

impl EnvelopeOptions {
    /// Checks every field; names the first offending one (`envelope.seeds`, ...).
    pub fn validate(&self) -> Result<(), ClimbError> {
        if self.seeds == 0 || self.seeds > MAX_SEEDS {
            return Err(ClimbError::param(
                "envelope.seeds",
                self.seeds as f64,
                format!("must be in 1..={MAX_SEEDS}"),
            ));
        }
        if self.first_seed.checked_add(self.seeds).is_none() {
            return Err(ClimbError::param(
                "envelope.first_seed",
                self.first_seed as f64,
                "is too large",
            ));
        }
        in_range("envelope.length", self.length, 2.0, 100.0)?;
        in_range("envelope.roughness_rms", self.roughness_rms, 0.0, 0.05)?;
        in_range("envelope.trunk_diameter", self.trunk_diameter, 0.02, 5.0)?;
        self.diameter_min
            .validate("envelope.diameter_min", 0.001, 5.0)?;
        self.diameter_max
            .validate("envelope.diameter_max", 0.001, 5.0)?;
        // The tube must not fold over itself in the tightest bend.
        let folds = 0.5 * self.trunk_diameter + 4.0 * self.roughness_rms;
        let lo = self.bend_radius.easy.min(self.bend_radius.hard);
        if lo.is_finite() && lo <= folds {
            return Err(ClimbError::param(
                "envelope.bend_radius.hard",
                lo,
                format!("must exceed the trunk's radius and bark ({folds} m)"),
            ));
        }
        self.bend_radius
            .validate("envelope.bend_radius", 0.0, 1000.0)?;
        self.lean.validate("envelope.lean", 0.0, 80.0)
    }

    /// The most climbs the search makes (every trial of every search, every seed).
    pub fn max_climbs(&self) -> u64 {
        let trials: usize = [
            &self.diameter_min,
            &self.diameter_max,
            &self.bend_radius,
            &self.lean,
        ]
        .iter()
        .map(|s| s.max_trials())
        .sum();
        trials as u64 * self.seeds
    }

    fn search(&self, q: Quantity) -> &Search {
        match q {
            Quantity::DiameterMin => &self.diameter_min,
            Quantity::DiameterMax => &self.diameter_max,
            Quantity::MinBendRadius => &self.bend_radius,
            Quantity::MaxLean => &self.lean,
        }
    }
}

/// One climb of a search: a value of a quantity with one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// The quantity searched.
    pub quantity: Quantity,
    /// Its value (m or degrees).
    pub value: f64,
    /// The seed.
    pub seed: u64,
    /// Whether the robot climbed: reached the top with no stroke or joint-range violation
    /// and a positive clearance.
    pub passed: bool,
    /// `reached_top` when it passed; else the climb's stop reason (`collision`,
    /// `stroke_limit`, ...), or `stroke_violations`, `joint_limit_violations` or
    /// `collision` for a climb that reached the top with them, `installation` when the
    /// robot cannot be installed on the trunk, `structure` when no such trunk can be built.
    pub reason: String,
    /// The message of an installation or structure failure.
    pub message: Option<String>,
    /// The climb's figures (`None` when it could not start).
    pub summary: Option<Summary>,
}

impl Trial {
    /// The reason with its message: `installation: cannot install the robot: ...`.
    pub fn explanation(&self) -> String {
        match &self.message {
            Some(m) => format!("{}: {m}", self.reason),
            None => self.reason.clone(),
        }
    }
}

/// The envelope found.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// The thinnest trunk.
    pub diameter_min: Limit,
    /// The thickest trunk.
    pub diameter_max: Limit,
    /// The smallest bend radius.
    pub min_bend_radius: Limit,
    /// The largest lean.
    pub max_lean: Limit,
    /// The design envelope it is held against.
    pub design: DesignEnvelope,
    /// Every climb, by quantity, then in the order tried, then by seed.
    pub trials: Vec<Trial>,
}

impl Envelope {
    /// The limit of `q`.
    pub fn limit(&self, q: Quantity) -> &Limit {
        match q {
            Quantity::DiameterMin => &self.diameter_min,
            Quantity::DiameterMax => &self.diameter_max,
            Quantity::MinBendRadius => &self.min_bend_radius,
            Quantity::MaxLean => &self.max_lean,
        }
    }

    /// Whether every limit reaches its design value.
    pub fn meets_design_envelope(&self) -> bool {
        Quantity::ALL
            .iter()
            .all(|&q| self.limit(q).meets(self.design.value(q)))
    }
}

/// The trunk of a trial: `value` of `q`, its bark drawn from `seed` (see the module
/// documentation).
///
/// ```
/// use stewart_climb::envelope::{trial_structure, EnvelopeOptions, Quantity};
/// let o = EnvelopeOptions::default();
/// let s = trial_structure(Quantity::MinBendRadius, 2.5, 0, &o).unwrap();
/// assert!((s.min_bend_radius() - 2.5).abs() < 1e-9);
/// let (lo, hi) = trial_structure(Quantity::DiameterMax, 0.6, 7, &o).unwrap().radius_range();
/// assert_eq!((lo, hi), (0.3, 0.3));
/// let lean = trial_structure(Quantity::MaxLean, 30.0, 1, &o).unwrap();
/// let top = lean.centerline().eval(lean.centerline().param_end()).p;
/// assert!((top.x.atan2(top.z).to_degrees() - 30.0).abs() < 1e-9);
/// ```
pub fn trial_structure(
    q: Quantity,
    value: f64,
    seed: u64,
    o: &EnvelopeOptions,
) -> Result<Structure, ClimbError> {
    let bark = || {
        if o.roughness_rms > 0.0 {
            Bark::random(
                o.roughness_rms,
                0.05,
                0.15,
                &mut ChaCha8Rng::seed_from_u64(seed),
            )
        } else {
            Bark::smooth()
        }
    };
    match q {
        Quantity::DiameterMin | Quantity::DiameterMax => Structure::new(
            Centerline::Straight { length: o.length },
            RadiusProfile::Constant(0.5 * value),
            bark(),
        ),
        Quantity::MinBendRadius => {
            let angle = 60f64
                .to_radians()
                .max(MIN_ARC_LENGTH / value)
                .min(std::f64::consts::PI);
            Structure::new(
                Centerline::Elbow {
                    lead_in: 1.0,
                    bend_radius: value,
                    angle,
                    lead_out: 1.0,
                },
                RadiusProfile::Constant(0.5 * o.trunk_diameter),
                bark(),
            )
        }
        // A palm without sway, narrowings or taper: a straight trunk along its lean axis.
        Quantity::MaxLean => Structure::palm(&PalmParams {
            height: o.length,
            diameter: o.trunk_diameter,
            taper: 0.0,
            lean_deg: value,
            lean_azimuth_deg: 0.0,
            sweep_amplitude: 0.0,
            sweep_wavelength: 9.0,
            min_bend_radius: 4.0_f64.max(2.0 * o.trunk_diameter),
            narrowings: 0,
            narrowing_depth: 0.0,
            roughness_rms: o.roughness_rms,
            seed,
        }),
    }
}

/// Shortest arc of a bend trial, m: longer than the whole robot.
const MIN_ARC_LENGTH: f64 = 2.0;

/// The robot turned about its rings' axis by `deg`: joints and rangers alike.
///
/// ```
/// use stewart_climb::{envelope::turned, Robot};
/// let r = turned(&Robot::builtin(), 120.0).unwrap();
/// // The built-in rings have three-fold symmetry: joint 0 goes where joint 2 was.
/// let (a, b) = (r.geometry.base()[0], Robot::builtin().geometry.base()[2]);
/// assert!((a - b).norm() < 1e-12);
/// assert_eq!(r.rangers.azimuths_deg, [210.0, 330.0, 90.0]);
/// ```
pub fn turned(robot: &Robot, deg: f64) -> Result<Robot, ClimbError> {
    let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians());
    let g = &robot.geometry;
    let base = g.base().map(|p| rot * p);
    let platform = g.platform().map(|p| rot * p);
    let geometry = Geometry::new(base, platform, g.limits())
        .and_then(|x| x.with_design_limits(g.design_limits()))
        .map_err(|e| ClimbError::invalid("robot", e.to_string()))?;
    let mut r = robot.clone();
    r.geometry = geometry;
    for a in &mut r.rangers.azimuths_deg {
        *a = (*a + deg).rem_euclid(360.0);
    }
    Ok(r)
}

/// Whether a climb passes, and why not: the [`Trial::reason`] of a climb that ran. It
/// passes only when it ended at its goal: a climb that came within `top_margin` of the end
/// but stopped there (a clamp that does not close on a thin stretch: `clamp_failure`) fails.
pub fn judge(s: &Summary) -> Result<(), &'static str> {
    if !s.reached_top || !s.stop_reason.is_goal() {
        Err(s.stop_reason.as_str())
    } else if s.stroke_violations > 0 {
        Err("stroke_violations")
    } else if s.joint_limit_violations > 0 {
        Err("joint_limit_violations")
    } else if s.min_clearance_m.is_nan() || s.min_clearance_m <= 0.0 {
        Err("collision")
    } else {
        Ok(())
    }
}

/// One climb: `value` of `q` with seed index `k`, the robot already turned for it.
fn run_trial(
    q: Quantity,
    value: f64,
    k: u64,
    robot: &Robot,
    cfg: &ClimbConfig,
    o: &EnvelopeOptions,
) -> Trial {
    let seed = o.first_seed + k;
    let mut t = Trial {
        quantity: q,
        value,
        seed,
        passed: false,
        reason: String::new(),
        message: None,
        summary: None,
    };
    let structure = match trial_structure(q, value, seed, o) {
        Ok(s) => s,
        Err(e) => {
            t.reason = "structure".into();
            t.message = Some(e.to_string());
            return t;
        }
    };
    let cfg = ClimbConfig {
        seed,
        ..cfg.clone()
    };
    match climb(&structure, robot, &cfg) {
        Ok(run) => {
            let verdict = judge(&run.summary);
            t.passed = verdict.is_ok();
            t.reason = verdict.err().unwrap_or("reached_top").into();
            t.summary = Some(run.summary);
        }
        Err(e) => {
            t.reason = match e {
                ClimbError::Installation(_) => "installation",
                _ => "error",
            }
            .into();
            t.message = Some(e.to_string());
        }
    }
    t
}

/// Searches the envelope of `robot` with the climb settings of `cfg` (its step, predictor
/// and forward kinematics; every trial climbs to the top, without a turn or a descent, and
/// records nothing). The four searches run in parallel, and the seeds of each trial too;
/// `progress` is called once per finished climb (from any thread).
///
/// ```
/// use stewart_climb::envelope::{envelope, Bound, EnvelopeOptions};
/// use stewart_climb::{ClimbConfig, Robot};
/// // One seed and coarse tolerances: a quick look.
/// let mut o = EnvelopeOptions { seeds: 1, ..EnvelopeOptions::default() };
/// o.diameter_min.tolerance = 0.1;
/// o.diameter_max.tolerance = 0.05;
/// o.bend_radius.tolerance = 2.0;
/// let e = envelope(&Robot::builtin(), &ClimbConfig::default(), &o, &|| {}).unwrap();
/// assert!(e.meets_design_envelope());
/// assert_eq!(e.max_lean.bound, Bound::BeyondBracket);
/// assert!(e.diameter_max.passed.unwrap() < 2.0 * Robot::builtin().ring.inner_radius);
/// ```
pub fn envelope(
    robot: &Robot,
    cfg: &ClimbConfig,
    o: &EnvelopeOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Envelope, ClimbError> {
    robot.validate()?;
    o.validate()?;
    let cfg = ClimbConfig {
        n_cycles: None,
        turn_deg: 0.0,
        descend: false,
        record: false,
        ..cfg.clone()
    };
    cfg.validate()?;
    let robots = (0..o.seeds)
        .map(|k| turned(robot, (k as f64 * GOLDEN_ANGLE_DEG).rem_euclid(360.0)))
        .collect::<Result<Vec<Robot>, ClimbError>>()?;
    let mut found: Vec<(Limit, Vec<Trial>)> = Quantity::ALL
        .par_iter()
        .map(|&q| {
            let mut trials = Vec::new();
            let limit = bisect(o.search(q), |value| {
                let batch: Vec<Trial> = (0..o.seeds)
                    .into_par_iter()
                    .map(|k| {
                        let t = run_trial(q, value, k, &robots[k as usize], &cfg, o);
                        progress();
                        t
                    })
                    .collect();
                let probe = match batch.iter().find(|t| !t.passed) {
                    Some(t) => Probe::of(false, t.explanation()),
                    None => Probe::of(true, ""),
                };
                trials.extend(batch);
                probe
            });
            (limit, trials)
        })
        .collect();
    let trials = found.iter_mut().flat_map(|f| f.1.drain(..)).collect();
    let [diameter_min, diameter_max, min_bend_radius, max_lean] =
        <[(Limit, Vec<Trial>); 4]>::try_from(found)
            .map_err(|_| ClimbError::invalid("envelope", "a search is missing"))?;
    Ok(Envelope {
        diameter_min: diameter_min.0,
        diameter_max: diameter_max.0,
        min_bend_radius: min_bend_radius.0,
        max_lean: max_lean.0,
        design: DesignEnvelope::of(&PalmRanges::envelope()),
        trials,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bisects a step predicate with threshold `t` (values on the easy side of `t` pass),
    /// counting the calls.
    fn step(s: &Search, t: f64) -> (Limit, usize) {
        let mut calls = 0;
        let toward_hard = (s.hard - s.easy).signum();
        let limit = bisect(s, |v| {
            calls += 1;
            Probe::of((v - t) * toward_hard <= 0.0, format!("failed at {v}"))
        });
        (limit, calls)
    }

    #[test]
    fn bisection_brackets_a_known_threshold_to_the_tolerance() {
        // Upper and lower limits, thresholds at awkward places of the bracket.
        for (s, t) in [
            (
                Search {
                    easy: 0.375,
                    hard: 1.0,
                    tolerance: 0.002,
                },
                0.6137,
            ),
            (
                Search {
                    easy: 0.375,
                    hard: 0.02,
                    tolerance: 0.002,
                },
                0.0311,
            ),
            (
                Search {
                    easy: 20.0,
                    hard: 0.5,
                    tolerance: 0.1,
                },
                1.234,
            ),
            (
                Search {
                    easy: 0.0,
                    hard: 80.0,
                    tolerance: 0.5,
                },
                79.9,
            ),
            (
                Search {
                    easy: 0.0,
                    hard: 80.0,
                    tolerance: 0.5,
                },
                0.01,
            ),
        ] {
            let (l, calls) = step(&s, t);
            assert_eq!(l.bound, Bound::Found, "{s:?} {t}");
            let (p, f) = (l.passed.unwrap(), l.failed.unwrap());
            let dir = (s.hard - s.easy).signum();
            // The pass is on the easy side of the threshold, the failure beyond it, and
            // they are within the tolerance: the threshold is pinned to it.
            assert!(
                (p - t) * dir <= 0.0 && (f - t) * dir > 0.0,
                "{s:?}: {p} {f} {t}"
            );
            assert!((f - p).abs() <= s.tolerance, "{s:?}: {p} {f}");
            assert!((p - t).abs() <= s.tolerance && (f - t).abs() <= s.tolerance);
            assert_eq!(l.binding, Some(format!("failed at {f}")));
            assert_eq!(calls, l.trials);
            assert_eq!(calls, s.max_trials(), "{s:?}");
            assert!(l.meets(t - dir * s.tolerance) && l.meets(p) && !l.meets(f));
        }
        // The number of halvings: 0.98 m to 2 mm is 0.98 / 2^9 = 1.9 mm, 9 halvings.
        let s = Search {
            easy: 0.02,
            hard: 1.0,
            tolerance: 0.002,
        };
        assert_eq!(s.max_trials(), 11);
        assert_eq!(step(&s, 0.5).1, 11);
    }

    #[test]
    fn limits_outside_the_bracket_report_its_end() {
        let s = Search {
            easy: 0.375,
            hard: 1.0,
            tolerance: 0.002,
        };
        // Everything passes: the limit lies beyond the hard end, two trials.
        let (l, calls) = step(&s, 5.0);
        assert_eq!(
            (l.bound, l.passed, l.failed, calls),
            (Bound::BeyondBracket, Some(1.0), None, 2)
        );
        assert_eq!(l.binding, None);
        assert!(l.meets(1.0) && !l.meets(1.01));
        // Nothing passes: one trial, no value, the easy end's failure as the reason.
        let (l, calls) = step(&s, 0.1);
        assert_eq!(
            (l.bound, l.passed, l.failed, calls),
            (Bound::FailsAtEasyEnd, None, Some(0.375), 1)
        );
        assert_eq!(l.binding.as_deref(), Some("failed at 0.375"));
        assert!(!l.meets(0.0));
    }

    #[test]
    fn options_are_checked_by_name() {
        let o = EnvelopeOptions::default();
        o.validate().unwrap();
        let bad = |f: &dyn Fn(&mut EnvelopeOptions), needle: &str| {
            let mut x = o.clone();
            f(&mut x);
            let e = x.validate().unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        };
        bad(&|x| x.seeds = 0, "envelope.seeds = 0");
        bad(
            &|x| x.diameter_max.tolerance = 0.0,
            "envelope.diameter_max.tolerance = 0",
        );
        bad(
            &|x| x.diameter_min.hard = f64::NAN,
            "envelope.diameter_min.hard = NaN",
        );
        bad(
            &|x| x.bend_radius.hard = 0.2,
            "envelope.bend_radius.hard = 0.2",
        );
        bad(&|x| x.lean.hard = 85.0, "envelope.lean.hard = 85");
        bad(&|x| x.first_seed = u64::MAX, "envelope.first_seed");
    }

    #[test]
    fn turning_the_robot_keeps_its_legs() {
        // The same robot turned: at the home pose every leg has the same length.
        let r = Robot::builtin();
        let t = turned(&r, GOLDEN_ANGLE_DEG).unwrap();
        let home = r.geometry.home_pose();
        let lengths = |g: &Geometry| -> Vec<f64> {
            (0..6)
                .map(|i| {
                    let b = home * nalgebra::Point3::from(g.platform()[i]);
                    (b - nalgebra::Point3::from(g.base()[i])).norm()
                })
                .collect()
        };
        let (a, b) = (lengths(&r.geometry), lengths(&t.geometry));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12);
        }
        assert!((t.geometry.base()[0] - r.geometry.base()[0]).norm() > 0.5);
        assert_eq!(t.rangers.azimuths_deg[0], (90.0 + GOLDEN_ANGLE_DEG) % 360.0);
    }
}
