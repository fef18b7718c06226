//! The wire protocol between the on-line controller and a robot (`docs/protocol.md`):
//! versioned JSON lines, one message per line, every message an object with a `type`.
//!
//! * robot → controller ([`ToController`]): `hello` (the robot's description and its
//!   mission, once), `frame` (the answer to every controller request: a timestamp, the clamp
//!   states, and the encoder lengths and ranges that were asked for), `operator` (an
//!   operator command relayed to the controller: climb, hold, turn, descend, abort);
//! * controller → robot ([`ToRobot`]): `welcome` (the answer to `hello`), `setpoint` (six
//!   leg lengths at the control rate), `clamp` (close or open a ring's clamp), `sample`
//!   (fire a ring's rangers and/or latch the encoders), and the telemetry `report` (one per
//!   executed step), `event` (the log) and `end` (the mission is over, with its figures).
//!
//! Lengths in metres, times in seconds, angles in degrees where the name ends in `_deg`.
//! Numbers are written in their shortest round-trip form, so a value read back is the same
//! `f64`: a two-process run reproduces an in-process one bit for bit.
//!
//! ```
//! use stewart_climb::protocol::{ToRobot, Setpoint};
//! let m = ToRobot::Setpoint(Setpoint { seq: 3, t: 0.02, lengths: [0.65; 6], last: false, via: false });
//! let line = serde_json::to_string(&m).unwrap();
//! assert!(line.starts_with(r#"{"type":"setpoint","seq":3"#));
//! assert_eq!(serde_json::from_str::<ToRobot>(&line).unwrap(), m);
//! ```

use crate::config::{ClimbConfig, FkMethod, Predictor, Singularity, StepRule};
use crate::correction::CorrectionMethod;
use crate::rings::Ring;
use crate::robot::{Drive, JointLimits, Rangers};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use stewart_kinematics::{Geometry, LegLimits};

/// The protocol's name and version, sent in `hello` and `welcome`.
pub const PROTOCOL: &str = "stewart-climb/1";
/// Longest message line accepted, bytes (a `hello` is about 2 kB).
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// A ring on the wire: 1 or 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub struct RingId(pub Ring);

impl TryFrom<u8> for RingId {
    type Error = String;
    fn try_from(v: u8) -> Result<Self, String> {
        match v {
            1 => Ok(RingId(Ring::One)),
            2 => Ok(RingId(Ring::Two)),
            _ => Err(format!("ring must be 1 or 2, not {v}")),
        }
    }
}

impl From<RingId> for u8 {
    fn from(r: RingId) -> u8 {
        r.0.number()
    }
}

/// A pose on the wire: position (m) and unit quaternion `[w, x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WirePose {
    /// Position, m.
    pub position: [f64; 3],
    /// Unit quaternion `[w, x, y, z]`.
    pub quaternion: [f64; 4],
}

impl From<&Isometry3<f64>> for WirePose {
    fn from(p: &Isometry3<f64>) -> Self {
        let t = p.translation.vector;
        let q = p.rotation.quaternion();
        WirePose {
            position: [t.x, t.y, t.z],
            quaternion: [q.w, q.i, q.j, q.k],
        }
    }
}

impl WirePose {
    /// The pose, its quaternion taken as written (exactly the pose that was sent); `None`
    /// when a number is not finite or the quaternion is not unit to 1e-9.
    pub fn to_isometry(&self) -> Option<Isometry3<f64>> {
        let [w, x, y, z] = self.quaternion;
        let q = Quaternion::new(w, x, y, z);
        let ok = self
            .position
            .iter()
            .chain(&self.quaternion)
            .all(|v| v.is_finite())
            && (q.norm() - 1.0).abs() <= 1e-9;
        ok.then(|| {
            Isometry3::from_parts(
                Translation3::from(Vector3::from(self.position)),
                UnitQuaternion::new_unchecked(q),
            )
        })
    }
}

/// The rangers' blind zone a `hello` without `robot.ranger_min_range` has, m.
pub const DEFAULT_RANGER_MIN_RANGE: f64 = 0.0;
/// The rangers' maximum range a `hello` without `robot.ranger_max_range` has, m: the top of
/// the declared range of `sensors.max_range` ([`crate::params::SENSOR_MAX_RANGE`]).
pub const DEFAULT_RANGER_MAX_RANGE: f64 = 20.0;

/// The robot as the controller needs to know it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Universal joints `a_i` in ring 1's frame, m.
    pub base: [[f64; 3]; 6],
    /// Spherical joints `b_i` in ring 2's frame, m.
    pub platform: [[f64; 3]; 6],
    /// Actuator stroke `[min, max]`, m.
    pub stroke: [f64; 2],
    /// Joint ranges `[universal, spherical]` from the ring normals, degrees.
    pub joint_limits_deg: [f64; 2],
    /// Ranger mount radius, m.
    pub ranger_mount_radius: f64,
    /// Ranger azimuths in the ring frame, degrees.
    pub ranger_azimuths_deg: [f64; 3],
    /// Probability that a ranger returns no echo at random (its dropout rate), which sets
    /// how many readings without any echo the controller takes as the end of the
    /// structure ([`crate::controller::top_readings`]); absent: 0.02, the built-in rangers'.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranger_lost_echo_probability: Option<f64>,
    /// The rangers' blind zone, m: a reading below it is a fault, taken as a lost echo;
    /// absent: [`DEFAULT_RANGER_MIN_RANGE`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranger_min_range: Option<f64>,
    /// The rangers' maximum range, m: a reading beyond it is a fault, taken as a lost echo;
    /// absent: [`DEFAULT_RANGER_MAX_RANGE`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranger_max_range: Option<f64>,
    /// Largest actuator speed, m/s.
    pub max_velocity: f64,
    /// Largest actuator acceleration, m/s².
    pub max_acceleration: f64,
    /// Largest actuator jerk, m/s³ (left out: 1 m/s³, the built-in drive's).
    #[serde(
        default = "default_max_jerk",
        skip_serializing_if = "is_default_max_jerk"
    )]
    pub max_jerk: f64,
    /// Rate of the setpoints, Hz.
    pub control_rate_hz: f64,
    /// Time the clamps take to swap, s.
    pub clamp_swap_s: f64,
}

/// The mission the robot asks for (its scenario's `[climb]` settings).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Largest step Δ, m.
    pub delta: f64,
    /// Smallest step of the adaptive rule, m (`null`: Δ fixed).
    pub min_delta: Option<f64>,
    /// Bend radius from which the full step is taken, m.
    pub reference_bend_radius: f64,
    /// Cycles to climb (`null`: to the top).
    pub n_cycles: Option<usize>,
    /// `axis` or `paper`.
    pub predictor: String,
    /// `newton` or `constraints`.
    pub fk: String,
    /// Condition number above which a pose is singular.
    pub max_condition: f64,
    /// Step 5's singularity measure: `legs` or `phi_q` (left out: `legs`).
    #[serde(default = "default_singularity", skip_serializing_if = "is_legs")]
    pub singularity: String,
    /// With `phi_q`: the scaled condition number of `φ_q` above which a pose is singular
    /// (left out: 2·10⁴).
    #[serde(
        default = "default_max_phi_q_condition",
        skip_serializing_if = "is_default_max_phi_q_condition"
    )]
    pub max_phi_q_condition: f64,
    /// Recover when no step fits (re-centre, shorten, retract) before stopping (left out:
    /// `true`).
    #[serde(default = "default_true", skip_serializing_if = "is_true")]
    pub recovery: bool,
    /// The robot keeps the per-step log: the controller then also follows `det φ_q` along
    /// each move for it (a few µs per sample); the `φ_q` condition number, when it is not
    /// step 5's test, is left to the log
    /// ([`phi_q_condition_at`](crate::planner::phi_q_condition_at)). Left out: `false`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub record: bool,
    /// The moves' velocity profile: `trapezoid` or `s-curve` (left out: `trapezoid`).
    #[serde(default = "default_motion", skip_serializing_if = "is_trapezoid")]
    pub motion: String,
    /// Blend the steps of a semicycle into one another (left out: `false`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub blend: bool,
    /// Turn at the top, degrees.
    pub turn_deg: f64,
    /// Largest turn per semicycle, degrees.
    pub turn_step_deg: f64,
    /// Descend after the climb (and the turn).
    pub descend: bool,
    /// Most semicycles before the controller gives up.
    pub max_semicycles: usize,
    /// The robot's nominal installation (ring 2 in ring 1): the first forward-kinematics
    /// guess; `null`: the geometry's home pose.
    pub start_pose: Option<WirePose>,
}

fn default_singularity() -> String {
    "legs".into()
}

fn default_max_phi_q_condition() -> f64 {
    stewart_multibody::cpr::SINGULAR_CONDITION
}

fn default_true() -> bool {
    true
}

fn default_max_jerk() -> f64 {
    crate::robot::DEFAULT_MAX_JERK
}

fn is_default_max_jerk(v: &f64) -> bool {
    *v == crate::robot::DEFAULT_MAX_JERK
}

fn default_motion() -> String {
    "trapezoid".into()
}

fn is_trapezoid(s: &str) -> bool {
    s == "trapezoid"
}

// The defaults are left out when writing, so that a mission without the optional fields
// reads and writes back the same line.
fn is_legs(s: &str) -> bool {
    s == "legs"
}

fn is_default_max_phi_q_condition(v: &f64) -> bool {
    *v == stewart_multibody::cpr::SINGULAR_CONDITION
}

fn is_true(b: &bool) -> bool {
    *b
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Robot → controller, once: who it is and what it wants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hello {
    /// [`PROTOCOL`].
    pub protocol: String,
    /// The robot.
    pub robot: RobotSpec,
    /// The mission.
    pub mission: MissionSpec,
    /// The leg lengths the drive holds now, m: the first move starts there.
    pub lengths: [f64; 6],
}

/// The three ranges of one ring (`null`: no echo).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RingRanges {
    /// The ring whose rangers fired.
    pub ring: RingId,
    /// Ranges `d1..d3`, m.
    pub d: [Option<f64>; 3],
    /// Ring 1's ground ranger, when the robot has one: the distance down its axis to the
    /// ground, m (`None`: no echo, or no such ranger).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground: Option<f64>,
}

/// Robot → controller: the answer to a request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// The robot's frame counter.
    pub seq: u64,
    /// The `seq` of the request answered.
    pub ack: u64,
    /// Robot time, s.
    pub t: f64,
    /// Clamp states of rings 1 and 2 (`true`: confirmed closed).
    pub clamps: [bool; 2],
    /// Encoder lengths, m, when latched by this request.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub encoders: Option<[f64; 6]>,
    /// Ranges, when a ring's rangers fired for this request.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranges: Option<RingRanges>,
    /// The upper ring is at the end of the structure (an end-of-travel signal).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub top: bool,
    /// The lower ring is back at the foot.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub bottom: bool,
    /// Faults the robot reports (`collision`, `unplaceable`, `clamp_failed`, ...).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<String>,
}

/// An operator command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "snake_case", deny_unknown_fields)]
pub enum OperatorCommand {
    /// Climb (or resume climbing).
    Climb,
    /// Stop where it is, both clamps closed, until another command.
    Hold,
    /// Turn around the structure by this angle, degrees.
    Turn {
        /// The angle, degrees.
        deg: f64,
    },
    /// Descend to the foot.
    Descend,
    /// End the mission now, both clamps closed.
    Abort,
}

/// The secret a connection presents before its `hello` when the controller asks for one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Auth {
    /// The secret.
    pub token: String,
}

/// Every robot → controller message.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ToController {
    /// The secret (first, when the controller requires one).
    Auth(Auth),
    /// The first message.
    Hello(Box<Hello>),
    /// An answer.
    Frame(Frame),
    /// An operator command.
    Operator(OperatorCommand),
}

/// Controller → robot: the answer to `hello`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Welcome {
    /// [`PROTOCOL`].
    pub protocol: String,
}

/// Six leg lengths to reach at time `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Setpoint {
    /// Message counter.
    pub seq: u64,
    /// When the lengths are to be reached, s.
    pub t: f64,
    /// Leg lengths, m.
    pub lengths: [f64; 6],
    /// The last setpoint of a move: the robot settles there.
    #[serde(default)]
    pub last: bool,
    /// A reading point of a blended move: the legs go on, but the step ends here for the
    /// robot's records (left out: `false`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub via: bool,
}

/// Close or open a ring's clamp.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clamp {
    /// Message counter.
    pub seq: u64,
    /// The ring.
    pub ring: RingId,
    /// `true`: close; `false`: open.
    pub close: bool,
}

/// Ask for fresh readings: the rangers of `ranges` fire first, then the encoders latch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// Message counter.
    pub seq: u64,
    /// The ring whose rangers fire, if any.
    pub ranges: Option<RingId>,
    /// Latch the encoders.
    pub encoders: bool,
}

/// Telemetry: one executed step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepReport {
    /// Semicycle (1-based).
    pub semicycle: usize,
    /// Step in the semicycle (1-based).
    pub step: usize,
    /// The ring that moved.
    pub moving: RingId,
    /// The estimated kinematic pose (ring 2 in ring 1) after the step.
    pub estimate: WirePose,
    /// The commanded leg lengths of the step, m.
    pub commanded: [f64; 6],
    /// The step Δ, m.
    pub delta: f64,
    /// `three_points`, `two_points`, `one_point` or `none`.
    pub correction: String,
    /// Condition number of the planned pose.
    pub condition: f64,
    /// What the step's correction saw (left out by a controller that does not say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensing: Option<SensingReport>,
    /// The controller's phase when it planned the step: `climb`, `turn` or `descend`
    /// (left out by a controller that does not say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<String>,
    /// Step 5's singularity measures along the move (left out by a controller that does
    /// not say).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub singularity: Option<SingularityReport>,
    /// The recovery action this step is (`recentre`, `shorten`, `retract`); left out for a
    /// step of the algorithm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recovery: Option<String>,
}

/// Step 5's singularity measures of one step's move (seed eq. 4), worst along it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingularityReport {
    /// Largest dimensionless condition number of the leg Jacobian.
    pub legs_condition: f64,
    /// Largest scaled condition number of `φ_q` (`null`: not computed).
    pub phi_q_condition: Option<f64>,
    /// `det φ_q` of smallest magnitude (`null`: not computed).
    pub phi_q_det: Option<f64>,
}

/// What the correction of one step saw (seed eq. 5): the rangers' readings and the
/// deviation found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensingReport {
    /// The moving ring's three ranges before the step, m (`null`: no echo).
    pub d: [Option<f64>; 3],
    /// The clamped ring's three ranges at the start of the semicycle, m.
    pub clamped_d: [Option<f64>; 3],
    /// Deviation `(Δx, Δy)` of the structure's centre in the moving ring's frame, m.
    pub deviation: [f64; 2],
    /// Radius of the structure seen, m (`null`: none known yet).
    pub radius: Option<f64>,
    /// The encoder lengths the step was planned from (the forward kinematics' input), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub encoders: Option<[f64; 6]>,
    /// The predicted pose (seed eqs. 6–8, the turn included) of the moving ring in the
    /// clamped ring's frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub predicted: Option<WirePose>,
    /// The turn about the moving ring's axis added to the prediction, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_rad: Option<f64>,
}

/// Telemetry: a log line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventMsg {
    /// Robot time, s.
    pub t: f64,
    /// Semicycle.
    pub semicycle: usize,
    /// The text.
    pub message: String,
}

/// Telemetry: the mission is over.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct End {
    /// Why (the `stop_reason` names of `summary.json`).
    pub reason: String,
    /// Semicycles begun.
    pub semicycles: usize,
    /// Planned poses refused as near-singular.
    pub singular: usize,
    /// Corrections with fewer than three echoes.
    pub fallbacks: usize,
    /// Forward-kinematics failures on encoder readings.
    pub fk_failures: usize,
    /// Worst condition number of the planned poses.
    pub max_condition: f64,
    /// Angle each ring has turned, radians.
    pub turned_rad: [f64; 2],
    /// When the climb up ended, s (`null`: it did not).
    pub climb_time: Option<f64>,
    /// Recovery steps executed (left out: 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub recoveries: usize,
}

/// Controller → robot: a message was refused and not acted on (or the session is refused).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reject {
    /// Why.
    pub message: String,
    /// The session ends with this message.
    #[serde(default)]
    pub fatal: bool,
}

/// Every controller → robot message (sent one at a time: the report is not boxed).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ToRobot {
    /// The answer to `hello`.
    Welcome(Welcome),
    /// A refused message.
    Reject(Reject),
    /// Leg lengths.
    Setpoint(Setpoint),
    /// A clamp command.
    Clamp(Clamp),
    /// A request for readings.
    Sample(Sample),
    /// One executed step.
    Report(StepReport),
    /// A log line.
    Event(EventMsg),
    /// The end of the mission.
    End(End),
}

impl ToRobot {
    /// Whether the robot answers this message with a frame.
    pub fn expects_frame(&self) -> bool {
        matches!(
            self,
            ToRobot::Setpoint(_) | ToRobot::Clamp(_) | ToRobot::Sample(_)
        )
    }

    /// The message's counter, for those answered by a frame.
    pub fn seq(&self) -> Option<u64> {
        match self {
            ToRobot::Setpoint(s) => Some(s.seq),
            ToRobot::Clamp(c) => Some(c.seq),
            ToRobot::Sample(s) => Some(s.seq),
            _ => None,
        }
    }
}

/// Name of a correction method on the wire and in the files.
pub fn correction_name(m: CorrectionMethod) -> &'static str {
    match m {
        CorrectionMethod::ThreePoints => "three_points",
        CorrectionMethod::TwoPoints => "two_points",
        CorrectionMethod::OnePoint => "one_point",
        CorrectionMethod::None => "none",
    }
}

/// The correction method of a name.
pub fn parse_correction(s: &str) -> Option<CorrectionMethod> {
    Some(match s {
        "three_points" => CorrectionMethod::ThreePoints,
        "two_points" => CorrectionMethod::TwoPoints,
        "one_point" => CorrectionMethod::OnePoint,
        "none" => CorrectionMethod::None,
        _ => return None,
    })
}

/// What the controller builds from a `hello`.
#[derive(Debug, Clone)]
pub struct ControllerSetup {
    /// Joints and stroke.
    pub geometry: Geometry,
    /// The stroke.
    pub limits: LegLimits,
    /// Joint ranges.
    pub joints: JointLimits,
    /// Ranger layout (noise fields unused).
    pub rangers: Rangers,
    /// Drive limits.
    pub drive: Drive,
    /// The climb's settings.
    pub config: ClimbConfig,
    /// Safety cap on semicycles.
    pub max_semicycles: usize,
    /// First forward-kinematics guess.
    pub start: Isometry3<f64>,
}

impl RobotSpec {
    /// The spec of a robot.
    pub fn of(geometry: &Geometry, joints: &JointLimits, rangers: &Rangers, drive: &Drive) -> Self {
        let v = |p: &Vector3<f64>| [p.x, p.y, p.z];
        let l = geometry.limits();
        RobotSpec {
            base: std::array::from_fn(|i| v(&geometry.base()[i])),
            platform: std::array::from_fn(|i| v(&geometry.platform()[i])),
            stroke: l.map_or([f64::NAN; 2], |l| [l.min, l.max]),
            joint_limits_deg: [joints.universal_deg, joints.spherical_deg],
            ranger_mount_radius: rangers.mount_radius,
            ranger_azimuths_deg: rangers.azimuths_deg,
            ranger_lost_echo_probability: Some(rangers.lost_echo_probability),
            ranger_min_range: Some(rangers.min_range),
            ranger_max_range: Some(rangers.max_range),
            max_velocity: drive.max_velocity,
            max_acceleration: drive.max_acceleration,
            max_jerk: drive.max_jerk,
            control_rate_hz: drive.control_rate_hz,
            clamp_swap_s: drive.clamp_swap_s,
        }
    }
}

impl MissionSpec {
    /// The spec of a climb's settings.
    pub fn of(cfg: &ClimbConfig, max_semicycles: usize, start: Option<&Isometry3<f64>>) -> Self {
        let (delta, min_delta, reference_bend_radius) = match cfg.step {
            StepRule::Fixed(d) => (d, None, 10.0),
            StepRule::Adaptive {
                max,
                min,
                reference_bend_radius,
            } => (max, Some(min), reference_bend_radius),
        };
        MissionSpec {
            delta,
            min_delta,
            reference_bend_radius,
            n_cycles: cfg.n_cycles,
            predictor: match cfg.predictor {
                Predictor::Axis => "axis",
                Predictor::Paper => "paper",
            }
            .into(),
            fk: match cfg.fk {
                FkMethod::Newton => "newton",
                FkMethod::Constraints => "constraints",
            }
            .into(),
            max_condition: cfg.max_condition,
            singularity: cfg.singularity.as_str().into(),
            max_phi_q_condition: cfg.max_phi_q_condition,
            recovery: cfg.recovery,
            record: cfg.record,
            motion: cfg.motion.as_str().into(),
            blend: cfg.blend,
            turn_deg: cfg.turn_deg,
            turn_step_deg: cfg.turn_step_deg,
            descend: cfg.descend,
            max_semicycles,
            start_pose: start.map(WirePose::from),
        }
    }
}

/// Every number of a `hello` through the range its scenario key has ([`crate::params`]),
/// named as the `hello` names it.
fn check_ranges(r: &RobotSpec, m: &MissionSpec) -> Result<(), String> {
    use crate::params::*;
    use stewart_kinematics::param::Param;
    let mut checks: Vec<(Param, String, f64)> = vec![
        (
            JOINT_LIMIT_DEG,
            "robot.joint_limits_deg[0]".into(),
            r.joint_limits_deg[0],
        ),
        (
            JOINT_LIMIT_DEG,
            "robot.joint_limits_deg[1]".into(),
            r.joint_limits_deg[1],
        ),
        (
            SENSOR_MOUNT_RADIUS,
            "robot.ranger_mount_radius".into(),
            r.ranger_mount_radius,
        ),
        (
            DRIVE_MAX_VELOCITY,
            "robot.max_velocity".into(),
            r.max_velocity,
        ),
        (
            DRIVE_MAX_ACCELERATION,
            "robot.max_acceleration".into(),
            r.max_acceleration,
        ),
        (DRIVE_MAX_JERK, "robot.max_jerk".into(), r.max_jerk),
        (
            DRIVE_CONTROL_RATE_HZ,
            "robot.control_rate_hz".into(),
            r.control_rate_hz,
        ),
        (
            DRIVE_CLAMP_SWAP_S,
            "robot.clamp_swap_s".into(),
            r.clamp_swap_s,
        ),
        (CLIMB_DELTA, "mission.delta".into(), m.delta),
        (
            CLIMB_REFERENCE_BEND_RADIUS,
            "mission.reference_bend_radius".into(),
            m.reference_bend_radius,
        ),
        (
            CLIMB_MAX_CONDITION,
            "mission.max_condition".into(),
            m.max_condition,
        ),
        (
            CLIMB_MAX_PHI_Q_CONDITION,
            "mission.max_phi_q_condition".into(),
            m.max_phi_q_condition,
        ),
        (CLIMB_TURN_DEG, "mission.turn_deg".into(), m.turn_deg),
        (
            CLIMB_TURN_STEP_DEG,
            "mission.turn_step_deg".into(),
            m.turn_step_deg,
        ),
    ];
    for (k, a) in r.ranger_azimuths_deg.iter().enumerate() {
        checks.push((
            SENSOR_AZIMUTH_DEG,
            format!("robot.ranger_azimuths_deg[{k}]"),
            *a,
        ));
    }
    if let Some(p) = r.ranger_lost_echo_probability {
        checks.push((
            SENSOR_LOST_ECHO_PROBABILITY,
            "robot.ranger_lost_echo_probability".into(),
            p,
        ));
    }
    if let Some(d) = m.min_delta {
        checks.push((CLIMB_MIN_DELTA, "mission.min_delta".into(), d));
    }
    if let Some(d) = r.ranger_min_range {
        checks.push((SENSOR_MIN_RANGE, "robot.ranger_min_range".into(), d));
    }
    if let Some(d) = r.ranger_max_range {
        checks.push((SENSOR_MAX_RANGE, "robot.ranger_max_range".into(), d));
    }
    for (p, field, v) in checks {
        p.check_as(&format!("hello.{field}"), v)
            .map_err(|e| e.to_string())?;
    }
    let (lo, hi) = ranger_range(r);
    if hi <= lo {
        return Err(format!(
            "hello.robot.ranger_max_range = {hi} must be > robot.ranger_min_range = {lo}"
        ));
    }
    Ok(())
}

/// The rangers' `[min, max]` range of a `hello`, the defaults for the fields left out.
fn ranger_range(r: &RobotSpec) -> (f64, f64) {
    (
        r.ranger_min_range.unwrap_or(DEFAULT_RANGER_MIN_RANGE),
        r.ranger_max_range.unwrap_or(DEFAULT_RANGER_MAX_RANGE),
    )
}

impl Hello {
    /// Checks the hello and builds the controller's setup; the error names the field.
    pub fn setup(&self) -> Result<ControllerSetup, String> {
        if self.protocol != PROTOCOL {
            return Err(format!(
                "hello.protocol = {:?}: this controller speaks {PROTOCOL}",
                self.protocol
            ));
        }
        let r = &self.robot;
        let m = &self.mission;
        check_ranges(r, m)?;
        let limits = LegLimits::new(r.stroke[0], r.stroke[1])
            .map_err(|e| format!("hello.robot.stroke: {e}"))?;
        let geometry = Geometry::new(
            r.base.map(Vector3::from),
            r.platform.map(Vector3::from),
            Some(limits),
        )
        .map_err(|e| format!("hello.robot: {e}"))?;
        let joints = JointLimits {
            universal_deg: r.joint_limits_deg[0],
            spherical_deg: r.joint_limits_deg[1],
        };
        let (min_range, max_range) = ranger_range(r);
        let rangers = Rangers {
            mount_radius: r.ranger_mount_radius,
            azimuths_deg: r.ranger_azimuths_deg,
            noise_sigma: 0.0,
            resolution: 0.0,
            min_range,
            max_range,
            beam_half_angle_deg: 0.0,
            ground: false,
            ground_max_range: 5.0,
            lost_echo_probability: r
                .ranger_lost_echo_probability
                .unwrap_or(crate::Robot::builtin().rangers.lost_echo_probability),
        };
        let drive = Drive {
            max_velocity: r.max_velocity,
            max_acceleration: r.max_acceleration,
            max_jerk: r.max_jerk,
            control_rate_hz: r.control_rate_hz,
            clamp_swap_s: r.clamp_swap_s,
            tracking_sigma: 0.0,
        };
        let mut robot = crate::Robot::builtin();
        robot.geometry = geometry.clone();
        robot.joints = joints;
        robot.rangers.mount_radius = rangers.mount_radius;
        robot.rangers.azimuths_deg = rangers.azimuths_deg;
        robot.rangers.min_range = rangers.min_range;
        robot.rangers.max_range = rangers.max_range;
        robot.ring.inner_radius = robot.ring.inner_radius.min(rangers.mount_radius);
        robot.drive = drive;
        robot.validate().map_err(|e| format!("hello.robot: {e}"))?;
        let config = ClimbConfig {
            step: match m.min_delta {
                None => StepRule::Fixed(m.delta),
                Some(min) => StepRule::Adaptive {
                    max: m.delta,
                    min,
                    reference_bend_radius: m.reference_bend_radius,
                },
            },
            n_cycles: m.n_cycles,
            predictor: match m.predictor.as_str() {
                "axis" => Predictor::Axis,
                "paper" => Predictor::Paper,
                p => return Err(format!("hello.mission.predictor = {p:?}: axis or paper")),
            },
            fk: match m.fk.as_str() {
                "newton" => FkMethod::Newton,
                "constraints" => FkMethod::Constraints,
                f => return Err(format!("hello.mission.fk = {f:?}: newton or constraints")),
            },
            max_condition: m.max_condition,
            singularity: Singularity::parse(&m.singularity).ok_or_else(|| {
                format!(
                    "hello.mission.singularity = {:?}: legs or phi_q",
                    m.singularity
                )
            })?,
            max_phi_q_condition: m.max_phi_q_condition,
            recovery: m.recovery,
            motion: crate::config::Motion::parse(&m.motion).ok_or_else(|| {
                format!(
                    "hello.mission.motion = {:?}: trapezoid or s-curve",
                    m.motion
                )
            })?,
            blend: m.blend,
            turn_deg: m.turn_deg,
            turn_step_deg: m.turn_step_deg,
            descend: m.descend,
            record: m.record,
            ..ClimbConfig::default()
        };
        config
            .validate()
            .map_err(|e| format!("hello.mission: {e}"))?;
        if m.max_semicycles == 0 || m.max_semicycles > 10_000_000 {
            return Err(format!(
                "hello.mission.max_semicycles = {} must be in 1..=10000000",
                m.max_semicycles
            ));
        }
        let start = match &m.start_pose {
            None => geometry.home_pose(),
            Some(p) => p
                .to_isometry()
                .ok_or("hello.mission.start_pose: not a finite pose with a unit quaternion")?,
        };
        Ok(ControllerSetup {
            geometry,
            limits,
            joints,
            rangers,
            drive,
            config,
            max_semicycles: m.max_semicycles,
            start,
        })
    }
}
