//! The on-line controller: the mission logic of the seed's kinematics control algorithm
//! (steps 1–6, climbing, turning, descending, the stopping rules) driven only by what the
//! robot senses, through the messages of [`crate::protocol`].
//!
//! The controller never sees the structure. It asks the robot for readings (`sample`),
//! streams setpoints at the control rate (`setpoint`), commands the clamps (`clamp`) and
//! reports each step, the log and the end of the mission (`report`, `event`, `end`). It
//! talks through a [`Link`]: in process, directly to the simulated robot
//! ([`crate::climb`]); between processes, over JSON lines (`stewart climb serve`).
//!
//! Every message it sends passes the [`Interlock`] first, so
//! no sequence of frames can make it open both clamps, move the legs while both rings are
//! clamped, release a ring before the other is confirmed closed, or command lengths outside
//! the stroke and the drive's limits.
//!
//! ```
//! use stewart_climb::{climb, ClimbConfig, Robot, structure::Structure};
//! // `climb` runs this controller against the simulated robot.
//! let run = climb(&Structure::straight(2.0, 0.2).unwrap(), &Robot::builtin(), &ClimbConfig::default()).unwrap();
//! assert!(run.summary.reached_top);
//! ```

use crate::config::Motion;
use crate::correction::CorrectionMethod;
use crate::interlock::{Interlock, Verdict};
use crate::planner::PlannedStep;
use crate::planner::{Plan, Planner, Recovery, Refusal};
use crate::protocol::{
    correction_name, Clamp, ControllerSetup, End, EventMsg, Frame, OperatorCommand, RingId, Sample,
    SensingReport, Setpoint, SingularityReport, StepReport, ToRobot, WirePose,
};
use crate::report::StopReason;
use crate::rings::Ring;
use crate::sensor::{Echo, LostEcho};
use crate::trajectory::{BlendedPath, SyncMove};
use nalgebra::Isometry3;

/// Consecutive steps without any echo before the climb stops.
pub const BLIND_STEPS: usize = 3;
/// Consecutive forward-kinematics failures before the climb stops.
pub const FK_FAILURES_IN_A_ROW: usize = 3;
/// Steps allowed in one semicycle (a safety net: a semicycle takes about ten).
pub const MAX_STEPS_PER_SEMICYCLE: usize = 2_000;
/// Consecutive semicycles made of recovery steps alone (no step of the algorithm) after
/// which the climb stops: the recovery is not getting anywhere.
pub const RECOVERY_SEMICYCLES: usize = 3;
/// Steps down after the top is found (phase [`Phase::Top`]): the first brings the upper ring
/// back to about where its rangers last saw the structure (up to one step Δ below its end),
/// the second, when the stroke allows it, leaves about a whole step of structure above the
/// ring's plane, more than half the ring's thickness for its pads (the built-in ring: 30 mm
/// against Δ = 50 mm).
pub const TOP_RETREAT_STEPS: usize = 2;
/// Ring 1 is at the foot when its ground ranger reads at most this more than it did at the
/// start, m (2.5 σ of the built-in rangers' 2 mm noise).
pub const GROUND_TOLERANCE: f64 = 0.005;

/// Chance, per check, that random dropouts alone pass for the end of the structure.
pub const TOP_FALSE_ALARM: f64 = 1e-9;

/// Most readings taken to confirm the end of the structure.
pub const TOP_MAX_READINGS: usize = 50;

/// Readings of the upper ring with at most one echo that make the end of the structure: the
/// fewest `n ≥ 2` with `Pⁿ ≤` [`TOP_FALSE_ALARM`], `P = 3p²(1 − p) + p³` the chance that
/// random dropouts (probability `p` each) leave at most one of the three rangers with an
/// echo. At most one rather than none, so that a ranger stuck at its last reading does not
/// hide the end. `None` (never) when more than [`TOP_MAX_READINGS`] would be needed:
/// rangers that lose so many echoes cannot tell the end from noise.
///
/// ```
/// use stewart_climb::controller::top_readings;
/// assert_eq!(top_readings(0.02), Some(4)); // the built-in rangers: P = 1.2e-3
/// assert_eq!(top_readings(0.0), Some(2));
/// assert_eq!(top_readings(0.4), Some(20)); // P = 0.35
/// assert_eq!(top_readings(1.0), None);
/// ```
pub fn top_readings(p: f64) -> Option<usize> {
    if !(0.0..=1.0).contains(&p) {
        return None;
    }
    let both = 3.0 * p * p * (1.0 - p) + p * p * p;
    if both <= 0.0 {
        return Some(2);
    }
    let n = (TOP_FALSE_ALARM.ln() / both.ln()).ceil();
    (n.is_finite() && n <= TOP_MAX_READINGS as f64).then(|| (n as usize).max(2))
}

/// Times a clamp that does not close is opened and closed again before the controller
/// takes it as failed (a transient failure then passes; a clamp that fails every time
/// stops the climb with `clamp_failure`, or, for the upper ring at the end of a climbing
/// semicycle whose rangers see no structure, is the top).
pub const CLAMP_RETRIES: usize = 2;

/// Times a request is sent again when its frame does not come before the controller holds.
pub const RETRIES: usize = 3;

/// Why the link failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LinkError {
    /// The connection was lost.
    Lost(String),
    /// The robot sent something that is not a valid message.
    Protocol(String),
}

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkError::Lost(m) => write!(f, "connection lost: {m}"),
            LinkError::Protocol(m) => write!(f, "protocol error: {m}"),
        }
    }
}

/// The controller's side of a connection to a robot.
pub trait Link {
    /// Sends `msg`. For a request ([`ToRobot::expects_frame`]) returns the frame that
    /// answers it (`ack == seq`), or `None` when none came within the frame timeout;
    /// telemetry returns `None`.
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError>;

    /// An operator command received since the last call, if any.
    fn operator(&mut self) -> Option<OperatorCommand> {
        None
    }
}

/// The phase of the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Climbing.
    Up,
    /// Turning around the structure in place.
    Turn,
    /// Descending.
    Down,
    /// Stepping back down after the top was found ([`TOP_RETREAT_STEPS`]).
    Top,
}

impl Phase {
    /// The phase's name in the files and on the wire: `climb`, `turn`, `descend` or `top`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::Up => "climb",
            Phase::Turn => "turn",
            Phase::Down => "descend",
            Phase::Top => "top",
        }
    }

    /// The phase of a name of [`Phase::as_str`].
    ///
    /// ```
    /// use stewart_climb::controller::Phase;
    /// assert_eq!(Phase::parse("descend"), Some(Phase::Down));
    /// assert_eq!(Phase::parse(Phase::Turn.as_str()), Some(Phase::Turn));
    /// ```
    pub fn parse(s: &str) -> Option<Phase> {
        [Phase::Up, Phase::Turn, Phase::Down, Phase::Top]
            .into_iter()
            .find(|p| p.as_str() == s)
    }

    /// The sign of the step along the structure: +1 climbing, −1 descending (and stepping
    /// back from the top), 0 turning.
    pub fn direction(self) -> f64 {
        match self {
            Phase::Up => 1.0,
            Phase::Turn => 0.0,
            Phase::Down | Phase::Top => -1.0,
        }
    }
}

/// The controller of one robot.
#[derive(Debug, Clone)]
pub struct Controller {
    setup: ControllerSetup,
    start_lengths: [f64; 6],
}

/// A blended path being streamed: its origin in time and the control periods sent.
struct Stream {
    path: BlendedPath,
    t0: f64,
    sent: usize,
}

/// A step planned at a reading point, to be executed next: the step, the moving ring's
/// echoes and the turn it was planned with.
type Carried = (PlannedStep, [Echo; 3], f64);

/// Why the run of the controller ended without a mission stop.
#[derive(Debug)]
enum Halt {
    Stop(StopReason),
    Link(LinkError),
}

impl From<LinkError> for Halt {
    fn from(e: LinkError) -> Self {
        Halt::Link(e)
    }
}

struct Run<'s, 'l> {
    s: &'s ControllerSetup,
    link: &'l mut dyn Link,
    guard: Interlock,
    seq: u64,
    /// The controller's clock: the time of the last setpoint sent (0 at the start). The
    /// robot's `t` is data, only checked not to go back.
    t: f64,
    clamps: [bool; 2],
    /// Why the mission stopped, for the hold's log line (`None`: the stop reason's name).
    stop_why: Option<String>,
    semicycles: usize,
    singular: usize,
    fallbacks: usize,
    recoveries: usize,
    max_condition: f64,
    turned: [f64; 2],
    climb_time: Option<f64>,
    /// Dead reckoning: the two rings' poses in ring 1's frame at the start, chained from
    /// the forward kinematics of the encoder lengths (the clamped ring stays where it is).
    world: [Isometry3<f64>; 2],
    faults: Vec<String>,
    /// Per ring and ranger: whether its last reading was a fault (not finite, or outside
    /// the rangers' `[min_range, max_range]`), so that a run of faults is logged once.
    range_fault: [[bool; 3]; 2],
    /// Runs of range faults seen, all rangers together.
    range_faults: usize,
}

impl Controller {
    /// A controller for the robot and mission of `setup`, whose drive holds
    /// `start_lengths` now.
    pub fn new(setup: ControllerSetup, start_lengths: [f64; 6]) -> Self {
        Controller {
            setup,
            start_lengths,
        }
    }

    /// The setup.
    pub fn setup(&self) -> &ControllerSetup {
        &self.setup
    }

    /// Runs the mission to its end over `link`; holds the robot when it stopped short of
    /// its goal, sends `end` and returns why it stopped. A failed link ends the run with
    /// the error (nothing more can be sent).
    pub fn run(&self, link: &mut dyn Link) -> Result<StopReason, LinkError> {
        let s = &self.setup;
        let mut planner = Planner::for_setup(s).map_err(|e| {
            LinkError::Protocol(format!(
                "the constraint formulation cannot model this robot: {e}"
            ))
        })?;
        let mut run = Run {
            s,
            link,
            guard: {
                let mut g = Interlock::new(s.limits, s.drive, self.start_lengths);
                if s.config.motion == Motion::SCurve {
                    g.max_jerk = Some(s.drive.max_jerk);
                }
                g
            },
            seq: 0,
            t: 0.0,
            clamps: [true, true],
            stop_why: None,
            semicycles: 0,
            singular: 0,
            fallbacks: 0,
            recoveries: 0,
            max_condition: 0.0,
            turned: [0.0; 2],
            climb_time: None,
            world: [Isometry3::identity(), s.start],
            faults: Vec::new(),
            range_fault: [[false; 3]; 2],
            range_faults: 0,
        };
        let reason = match run.mission(&mut planner) {
            Ok(r) | Err(Halt::Stop(r)) => r,
            Err(Halt::Link(e)) => return Err(e),
        };
        match run.hold_and_end(reason, planner.fk_failures) {
            Ok(()) | Err(Halt::Stop(_)) => Ok(reason),
            Err(Halt::Link(e)) => Err(e),
        }
    }
}

impl Run<'_, '_> {
    /// The one way a mission ends: short of its goal, the robot is held first (every ring
    /// not confirmed closed commanded closed, no more setpoints: the legs stay where they
    /// were last commanded), then `end` names the stop.
    fn hold_and_end(&mut self, reason: StopReason, fk_failures: usize) -> Result<(), Halt> {
        if !reason.is_goal() {
            let why = self
                .stop_why
                .take()
                .unwrap_or_else(|| reason.as_str().to_string());
            self.hold(&why)?;
        }
        let end = End {
            reason: reason.as_str().into(),
            semicycles: self.semicycles,
            singular: self.singular,
            fallbacks: self.fallbacks,
            fk_failures,
            max_condition: self.max_condition,
            turned_rad: self.turned,
            climb_time: self.climb_time,
            recoveries: self.recoveries,
        };
        self.link.send(&ToRobot::End(end))?;
        Ok(())
    }

    /// A stop of the mission for `reason`; `why` goes into the hold's log line.
    fn stop(&mut self, reason: StopReason, why: impl Into<String>) -> Halt {
        self.stop_why = Some(why.into());
        Halt::Stop(reason)
    }

    fn next_seq(&mut self) -> u64 {
        self.seq += 1;
        self.seq
    }

    fn log(&mut self, message: String) -> Result<(), Halt> {
        let e = ToRobot::Event(EventMsg {
            t: self.t,
            semicycle: self.semicycles,
            message,
        });
        self.link.send(&e)?;
        Ok(())
    }

    /// Sends a request through the interlock and waits for its frame, sending it again
    /// up to [`RETRIES`] times; without a frame the robot is held.
    fn request(&mut self, msg: ToRobot) -> Result<Frame, Halt> {
        if let Verdict::Refuse(why) = self.guard.check(&msg) {
            self.log(format!("interlock: {why}"))?;
            return Err(self.stop(StopReason::Interlock, format!("interlock: {why}")));
        }
        for _ in 0..=RETRIES {
            if let Some(f) = self.link.send(&msg)? {
                if let Verdict::Refuse(why) = self.accept(&f) {
                    self.log(format!("a faulty frame: {why}"))?;
                    return Err(self.stop(StopReason::LostRobot, why));
                }
                if f.faults.iter().any(|x| x == "interlock") {
                    self.log("the robot's interlock refused a message".into())?;
                    return Err(self.stop(StopReason::Interlock, "interlock"));
                }
                return Ok(f);
            }
        }
        Err(self.stop(StopReason::LostRobot, "no frame within the timeout"))
    }

    /// Takes in a frame; a refusal when its time is not that of a clock (it went back).
    fn accept(&mut self, f: &Frame) -> Verdict {
        self.clamps = f.clamps;
        self.faults.clone_from(&f.faults);
        self.guard.observe(f)
    }

    /// Hold: every ring not confirmed closed commanded closed, no more setpoints (the legs
    /// stay where they were last commanded). Best effort: the robot may not answer.
    fn hold(&mut self, why: &str) -> Result<(), Halt> {
        self.log(format!("hold: {why}"))?;
        for ring in [Ring::One, Ring::Two] {
            if !self.clamps[ring_index(ring)] {
                let seq = self.next_seq();
                let m = ToRobot::Clamp(Clamp {
                    seq,
                    ring: RingId(ring),
                    close: true,
                });
                let _ = self.guard.check(&m);
                if let Some(f) = self.link.send(&m)? {
                    // Holding already: a faulty clock changes nothing.
                    let _ = self.accept(&f);
                }
            }
        }
        Ok(())
    }

    fn sample(&mut self, ranges: Option<Ring>, encoders: bool) -> Result<Frame, Halt> {
        let seq = self.next_seq();
        let f = self.request(ToRobot::Sample(Sample {
            seq,
            ranges: ranges.map(RingId),
            encoders,
        }))?;
        let ranges_ok = match ranges {
            None => true,
            Some(r) => f.ranges.is_some_and(|x| x.ring.0 == r),
        };
        if !ranges_ok || (encoders && f.encoders.is_none()) {
            return Err(self.stop(
                StopReason::LostRobot,
                "a frame without the readings asked for",
            ));
        }
        Ok(f)
    }

    /// Closes or opens `ring`'s clamp; a close that does not take is retried
    /// ([`CLAMP_RETRIES`]) before the climb stops with `clamp_failure`.
    fn clamp(&mut self, ring: Ring, close: bool) -> Result<(), Halt> {
        let done = if close {
            self.try_clamp(ring)?
        } else {
            !self.clamp_once(ring, false)?
        };
        if !done {
            let why = if close {
                format!(
                    "ring {} did not clamp ({CLAMP_RETRIES} retries)",
                    ring.number()
                )
            } else {
                format!("ring {} did not release", ring.number())
            };
            return Err(self.stop(StopReason::ClampFailure, why));
        }
        Ok(())
    }

    /// Sends one `clamp` request; whether the frame confirms `ring` closed.
    fn clamp_once(&mut self, ring: Ring, close: bool) -> Result<bool, Halt> {
        let seq = self.next_seq();
        let f = self.request(ToRobot::Clamp(Clamp {
            seq,
            ring: RingId(ring),
            close,
        }))?;
        Ok(f.clamps[ring_index(ring)])
    }

    /// Closes `ring`'s clamp, opening it and closing it again up to [`CLAMP_RETRIES`] times
    /// when it does not close; `false` (and no hold) when it never closed.
    fn try_clamp(&mut self, ring: Ring) -> Result<bool, Halt> {
        for retry in 0..=CLAMP_RETRIES {
            if retry > 0 {
                self.log(format!(
                    "ring {}: the clamp did not close; opening it and closing it again (retry {retry} of {CLAMP_RETRIES})",
                    ring.number()
                ))?;
                if self.clamp_once(ring, false)? {
                    return Ok(false);
                }
            }
            if self.clamp_once(ring, true)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    fn setpoint(
        &mut self,
        t: f64,
        lengths: [f64; 6],
        last: bool,
        via: bool,
    ) -> Result<Frame, Halt> {
        let seq = self.next_seq();
        let f = self.request(ToRobot::Setpoint(Setpoint {
            seq,
            t,
            lengths,
            last,
            via,
        }))?;
        // The controller's clock: the time it planned, whatever the robot's clock reads.
        self.t = t;
        Ok(f)
    }

    /// The jerk limit the moves keep to (none for trapezoids).
    fn jerk(&self) -> f64 {
        match self.s.config.motion {
            Motion::Trapezoid => f64::INFINITY,
            Motion::SCurve => self.s.drive.max_jerk,
        }
    }

    /// A blended path from the lengths commanded now.
    fn new_stream(&self) -> Stream {
        let d = self.s.drive;
        Stream {
            path: BlendedPath::new(
                self.guard.commanded(),
                d.max_velocity,
                d.max_acceleration,
                self.jerk(),
                d.control_rate_hz,
            ),
            t0: self.t,
            sent: 0,
        }
    }

    /// Streams `s` up to control period `until`; the last setpoint sent is flagged `last`
    /// (the legs at rest there) or `via` (a reading point).
    fn stream_to(
        &mut self,
        s: &mut Stream,
        until: usize,
        last: bool,
        via: bool,
    ) -> Result<Frame, Halt> {
        let rate = self.s.drive.control_rate_hz;
        if until <= s.sent {
            let here = self.guard.commanded();
            return self.setpoint(self.t, here, last, via);
        }
        let mut frame = None;
        for k in s.sent + 1..=until {
            let end = k == until;
            let f = self.setpoint(
                s.t0 + k as f64 / rate,
                s.path.at_tick(k),
                last && end,
                via && end,
            )?;
            frame = Some(f);
        }
        s.sent = until;
        Ok(frame.expect("at least one period"))
    }

    /// Brings a blended path to rest at its current step's lengths.
    fn stop_stream(&mut self, s: &mut Stream) -> Result<Frame, Halt> {
        let end = s.path.stop();
        self.stream_to(s, end, true, false)
    }

    /// Streams a synchronized move to `target` at the control rate.
    fn execute(&mut self, target: &[f64; 6]) -> Result<Frame, Halt> {
        let d = self.s.drive;
        let from = self.guard.commanded();
        let mv = match self.s.config.motion {
            Motion::Trapezoid => SyncMove::plan(
                &from,
                target,
                d.max_velocity,
                d.max_acceleration,
                d.control_rate_hz,
            ),
            Motion::SCurve => SyncMove::plan_s_curve(
                &from,
                target,
                d.max_velocity,
                d.max_acceleration,
                d.max_jerk,
                d.control_rate_hz,
            ),
        };
        let t0 = self.t;
        if mv.ticks() == 0 {
            return self.setpoint(t0, *target, true, false);
        }
        let mut last = None;
        for k in 1..=mv.ticks() {
            let f = self.setpoint(
                t0 + k as f64 / d.control_rate_hz,
                mv.at_tick(k),
                k == mv.ticks(),
                false,
            )?;
            last = Some(f);
        }
        Ok(last.expect("at least one tick"))
    }

    /// Clamps `moving` where it is and releases the other ring, holding the legs for the
    /// swap time.
    fn swap_clamps(&mut self, moving: Ring) -> Result<(), Halt> {
        let d = self.s.drive;
        let ticks = (d.clamp_swap_s * d.control_rate_hz).round() as usize;
        let hold = self.guard.commanded();
        let t0 = self.t;
        if ticks == 0 {
            self.clamp(moving, true)?;
            return self.clamp(moving.other(), false);
        }
        for k in 1..=ticks {
            if k == 1 {
                self.clamp(moving, true)?;
            }
            if k == ticks {
                self.clamp(moving.other(), false)?;
            }
            self.setpoint(t0 + k as f64 / d.control_rate_hz, hold, false, false)?;
        }
        Ok(())
    }

    /// At a blended step's reading point (ring 1 descending, the legs moving): whether its
    /// ground reading, carried on by the descent still to come to the step's planned end,
    /// puts ring 1 at the foot there.
    fn ground_at_end(
        &self,
        planner: &Planner<'_>,
        f: &Frame,
        ground0: Option<f64>,
        step: &crate::planner::PlannedStep,
    ) -> bool {
        let here = f.encoders.and_then(|e| planner.pose_of(&e));
        match (ground0, f.ranges.and_then(|r| r.ground), here) {
            (Some(g0), Some(g), Some(here)) => {
                let z_here = (self.world[1] * here.inverse()).translation.vector.z;
                let z_end = (self.world[1] * step.kinematic.inverse())
                    .translation
                    .vector
                    .z;
                g + (z_end - z_here) <= g0 + GROUND_TOLERANCE
            }
            _ => false,
        }
    }

    /// The echoes of a frame's ranges. A reading that is not finite or lies outside the
    /// rangers' `[min_range, max_range]` is a fault, taken as a lost echo (the correction
    /// falls back, the top is found as without it); each run of faults of a ranger is
    /// logged once and counted.
    fn echoes(&mut self, f: &Frame) -> Result<[Echo; 3], Halt> {
        let mut out = [Echo::Lost(LostEcho::Dropout); 3];
        let Some(r) = f.ranges else {
            return Ok(out);
        };
        let (lo, hi) = (self.s.rangers.min_range, self.s.rangers.max_range);
        let ring = r.ring.0;
        for (k, d) in r.d.iter().enumerate() {
            let Some(v) = *d else { continue };
            let fault = &mut self.range_fault[ring_index(ring)][k];
            if v.is_finite() && (lo..=hi).contains(&v) {
                *fault = false;
                out[k] = Echo::Range(v);
            } else if !*fault {
                *fault = true;
                self.range_faults += 1;
                self.log(format!(
                    "ring {} ranger {}: implausible range {v:e} m, outside [{lo}, {hi}] m: taken as a lost echo (range fault {})",
                    ring.number(),
                    k + 1,
                    self.range_faults
                ))?;
            }
        }
        Ok(out)
    }

    /// Ring 2's clamp did not close at the end of a climbing semicycle, after its retries:
    /// the ring is at the end of the structure; the climb steps back down and clamps there
    /// (a second failure stops with `clamp_failure`). The log says how many rangers still
    /// find the structure.
    fn clamp_failed_top(&mut self, steps: usize, semicycle: usize) -> Result<(), Halt> {
        let f = self.sample(Some(Ring::Two), false)?;
        let echoes = self.echoes(&f)?;
        let n = echo_count(&echoes);
        // A ring at the very end of a trunk cannot clamp while its rangers' beams still
        // reach the structure below the end (a cone of 7.5° half-angle, 21 mm at 0.16 m):
        // the retries rule out a transient failure, and stepping back down finds the
        // edge. A ring that cannot clamp there either stops with `clamp_failure`.
        self.log(format!(
            "top: ring 2's clamp does not close at step {steps} of semicycle {semicycle} ({CLAMP_RETRIES} retries; {n} of its rangers find the structure); stepping back down"
        ))?;
        Ok(())
    }

    fn estimate(
        &mut self,
        planner: &mut Planner<'_>,
        encoders: &[f64; 6],
        fk_in_a_row: &mut usize,
    ) -> Result<nalgebra::Isometry3<f64>, Halt> {
        Ok(match planner.estimate(encoders) {
            Ok(p) => {
                *fk_in_a_row = 0;
                p
            }
            Err(p) => {
                *fk_in_a_row += 1;
                self.log("forward kinematics failed on the encoder lengths; keeping the last planned pose".into())?;
                p
            }
        })
    }

    fn mission(&mut self, planner: &mut Planner<'_>) -> Result<StopReason, Halt> {
        let cfg = &self.s.config;
        let mut phase = Phase::Up;
        let mut moving = Ring::Two;
        // The turn asked for at the top, and the total to reach in the current turn.
        let top_turn = cfg.turn_deg.to_radians();
        let mut turn_total = top_turn;
        // The phase an operator's turn interrupted, to resume once it is done.
        let mut resume: Option<Phase> = None;
        let turn_step = cfg.turn_step_deg.to_radians();
        let descend = cfg.descend;
        let n_cycles = cfg.n_cycles;
        let cap = self.s.max_semicycles;
        let mut blind = 0;
        let mut fk_in_a_row = 0;
        let mut up_semicycles = 0;
        let mut recovery_only = 0;
        let top_readings = top_readings(self.s.rangers.lost_echo_probability);
        // Ring 1's ground reading at the start, when the robot has a ground ranger: the foot
        // is then where it reads that again (an absolute measure); without one, where dead
        // reckoning puts ring 1 back at its starting height.
        let mut ground0: Option<f64> = None;
        // The foot from the ground ranger: back within the tolerance of its first reading.
        let on_ground = |f: &Frame, g0: Option<f64>| match (g0, f.ranges.and_then(|r| r.ground)) {
            (Some(g0), Some(g)) => g <= g0 + GROUND_TOLERANCE,
            _ => false,
        };
        loop {
            if let Some(c) = self.link.operator() {
                match c {
                    OperatorCommand::Abort => {
                        self.log("operator: abort".into())?;
                        return Err(self.stop(StopReason::Aborted, "abort"));
                    }
                    OperatorCommand::Hold => {
                        self.log("operator: hold".into())?;
                        return Err(self.stop(StopReason::Held, "operator"));
                    }
                    OperatorCommand::Turn { deg } => {
                        self.log(format!("operator: turn by {deg:.1}°"))?;
                        turn_total = self.turned[0].max(self.turned[1]) + deg.to_radians();
                        if phase != Phase::Turn {
                            resume = Some(phase);
                        }
                        phase = Phase::Turn;
                    }
                    OperatorCommand::Descend => {
                        self.log("operator: descend".into())?;
                        resume = None;
                        phase = Phase::Down;
                    }
                    OperatorCommand::Climb => {
                        self.log("operator: climb".into())?;
                        resume = None;
                        phase = Phase::Up;
                    }
                }
            }
            if self.semicycles >= cap {
                return Ok(StopReason::MaxSemicycles);
            }
            self.semicycles += 1;
            if phase == Phase::Up {
                up_semicycles += 1;
            }
            let semicycle = self.semicycles;
            let clamped = moving.other();
            if self.clamps[ring_index(moving)] {
                self.clamp(moving, false)?;
            }
            let direction = phase.direction();
            let f = self.sample(Some(clamped), true)?;
            let clamped_echoes = self.echoes(&f)?;
            let c = planner.begin_semicycle(moving, &clamped_echoes);
            if c.method != CorrectionMethod::ThreePoints {
                self.fallbacks += 1;
                self.log(format!(
                    "clamped ring {}: correction by {:?} (echoes lost)",
                    clamped.number(),
                    c.method
                ))?;
            }
            let encoders = f.encoders.expect("checked by sample");
            let mut plan_encoders = encoders;
            let mut estimate = self.estimate(planner, &encoders, &mut fk_in_a_row)?;
            if fk_in_a_row >= FK_FAILURES_IN_A_ROW {
                return Ok(StopReason::FkFailure);
            }
            if semicycle == 1 {
                self.world[1] = self.world[0] * estimate;
                if clamped == Ring::One {
                    ground0 = f.ranges.and_then(|r| r.ground);
                }
            }
            let mut steps = 0;
            // Steps of the algorithm (recovery steps not counted).
            let mut normal_steps = 0;
            // The next recovery action to try, in the ladder of this semicycle.
            let mut ladder = Vec::new();
            let mut next_action = 0;
            let mut refusal = None;
            let mut finished_phase = false;
            // Blending: the path being streamed, and the next step planned at its reading
            // point.
            let mut stream: Option<Stream> = None;
            let mut carried: Option<Carried> = None;
            // Steps down still to make after the top was found.
            let mut retreat = 0;
            let mut clamp_checked = false;
            loop {
                while steps < MAX_STEPS_PER_SEMICYCLE {
                    let mut top_found = retreat > 0;
                    let (step, echoes, turn) = if let Some(c) = carried.take() {
                        c
                    } else {
                        let f = self.sample(Some(moving), false)?;
                        if phase == Phase::Down
                            && moving == Ring::One
                            && steps > 0
                            && on_ground(&f, ground0)
                        {
                            self.log(format!(
                                "foot: ring 1's ground ranger reads {:.3} m, {:.3} m at the start",
                                f.ranges.and_then(|r| r.ground).unwrap_or(f64::NAN),
                                ground0.unwrap_or(f64::NAN)
                            ))?;
                            finished_phase = true;
                            break;
                        }
                        let mut echoes = self.echoes(&f)?;
                        // The top, from the rangers alone: the upper ring has stepped up and at
                        // most one of its three rangers finds the structure in `top_readings`
                        // readings in a row (too many for random dropouts; at most one, so that
                        // a stuck ranger does not hide the end). The structure ends below the
                        // ring's plane: step back down ([`TOP_RETREAT_STEPS`]).
                        if let Some(n) = top_readings
                            .filter(|_| !top_found && phase == Phase::Up && moving == Ring::Two)
                            .filter(|_| steps > 0 && echo_count(&echoes) <= 1)
                        {
                            let mut k = 1;
                            while k < n {
                                let f = self.sample(Some(moving), false)?;
                                echoes = self.echoes(&f)?;
                                if echo_count(&echoes) > 1 {
                                    break;
                                }
                                k += 1;
                            }
                            if k == n {
                                self.log(format!(
                                "top: at most one ranger of ring 2 finds the structure in {n} readings; the structure ends below the ring (step {steps} of semicycle {semicycle}); stepping back down"
                            ))?;
                                top_found = true;
                                retreat = TOP_RETREAT_STEPS;
                            }
                        }
                        let step_phase = if top_found { Phase::Top } else { phase };
                        let turn = if step_phase == Phase::Turn {
                            let left = turn_total - self.turned[ring_index(moving)];
                            left.signum() * left.abs().min(turn_step)
                        } else {
                            0.0
                        };
                        let step = match planner.plan(
                            &estimate,
                            &echoes,
                            step_phase.direction(),
                            turn,
                        ) {
                            Plan::Step(s) => s,
                            Plan::Refuse(r) if top_found && retreat < TOP_RETREAT_STEPS => {
                                // Back where the rangers last saw the structure: clamp here.
                                self.log(format!(
                                "ring 2: no further step down fits ({r:?}); it stays where its rangers last saw the structure"
                            ))?;
                                finished_phase = true;
                                break;
                            }
                            Plan::Refuse(r) if top_found => {
                                self.log(format!(
                                "ring 2 cannot step back below the end of the structure ({r:?})"
                            ))?;
                                return Err(self.stop(stop_for(Some(r)), "top"));
                            }
                            Plan::Refuse(r) => {
                                if r == Refusal::Singular {
                                    self.singular += 1;
                                }
                                refusal = Some(r);
                                if !cfg.recovery || normal_steps > 0 {
                                    break;
                                }
                                // No step of the algorithm fits in this semicycle: recovery.
                                if ladder.is_empty() {
                                    ladder = Recovery::ladder(cfg.step.max());
                                }
                                let mut found = None;
                                while next_action < ladder.len() {
                                    let action = ladder[next_action];
                                    next_action += 1;
                                    if let Plan::Step(s) =
                                        planner.recover(&estimate, &echoes, direction, action)
                                    {
                                        found = Some(s);
                                        break;
                                    }
                                }
                                match found {
                                    Some(s) => {
                                        self.recoveries += 1;
                                        self.log(format!(
                                        "ring {}: recover ({r:?}): {}{}",
                                        moving.number(),
                                        s.recovery.map_or("", |a| a.name()),
                                        match s.recovery {
                                            Some(Recovery::Shorten(d)) =>
                                                format!(" to Δ = {d:.4} m"),
                                            Some(Recovery::Retract(x)) =>
                                                format!(" {:.0} % toward mid-stroke", 100.0 * x),
                                            _ => String::new(),
                                        }
                                    ))?;
                                        s
                                    }
                                    None => break,
                                }
                            }
                        };
                        (step, echoes, turn)
                    };
                    let step_phase = if top_found { Phase::Top } else { phase };
                    if step.correction.method != CorrectionMethod::ThreePoints
                        && !(top_found && echo_count(&echoes) <= 1)
                    {
                        self.fallbacks += 1;
                        self.log(format!(
                            "ring {}: correction by {:?} (echoes lost)",
                            moving.number(),
                            step.correction.method
                        ))?;
                    }
                    if no_echo(&echoes) && !top_found {
                        blind += 1;
                        if blind >= BLIND_STEPS {
                            self.log(format!(
                                "ring {}: no echo for {BLIND_STEPS} steps",
                                moving.number()
                            ))?;
                            return Ok(StopReason::LostStructure);
                        }
                    } else {
                        blind = 0;
                    }
                    // With blending, the readings taken at the step's reading point (the legs
                    // going on into the next step), the encoder lengths the next step is planned
                    // from, and a refusal of the next step.
                    let mut reading: Option<([f64; 6], Option<nalgebra::Isometry3<f64>>)> = None;
                    let mut next_from: Option<[f64; 6]> = None;
                    let mut refused_next = None;
                    let mut touched = false;
                    if cfg.blend && step.recovery.is_none() && phase != Phase::Turn && !top_found {
                        let mut s = match stream.take() {
                            Some(s) => s,
                            None => self.new_stream(),
                        };
                        // It fits (checked at the reading point, or pushed from rest); should it
                        // not, the legs stop first and it starts from rest.
                        if s.path.push(&step.lengths).is_err() {
                            self.stop_stream(&mut s)?;
                            let _ = s.path.push(&step.lengths);
                        }
                        if planner.semicycle_done(&step.lengths, step.delta, direction)
                            || steps + 1 >= MAX_STEPS_PER_SEMICYCLE
                        {
                            self.stop_stream(&mut s)?;
                        } else {
                            let r = s.path.reading_tick();
                            self.stream_to(&mut s, r, false, true)?;
                            if self.faults.iter().any(|x| x == "unplaceable") {
                                self.log(format!(
                                "ring {}: the simulator's forward kinematics failed on the achieved lengths",
                                moving.number()
                            ))?;
                                return Ok(StopReason::FkFailure);
                            }
                            touched = self.faults.iter().any(|x| x == "collision");
                            let f = self.sample(Some(moving), true)?;
                            let next_echoes = self.echoes(&f)?;
                            // The readings that end the phase stop the legs at this step's end:
                            // the upper ring's rangers losing the structure (the top, confirmed
                            // at rest), or a step planned to bring ring 1 to its starting height
                            // (the foot, by dead reckoning).
                            let ends = (phase == Phase::Up
                                && moving == Ring::Two
                                && echo_count(&next_echoes) <= 1)
                                || (phase == Phase::Down
                                    && moving == Ring::One
                                    && ((ground0.is_none()
                                        && (self.world[1] * step.kinematic.inverse())
                                            .translation
                                            .vector
                                            .z
                                            <= 0.0)
                                        || self.ground_at_end(planner, &f, ground0, &step)));
                            let mut go_on = false;
                            if !(touched || ends) {
                                // The next step is planned from the encoders read here plus the
                                // commanded travel left to this step's lengths.
                                let enc = f.encoders.expect("checked by sample");
                                // The pose shown in the report, solved before the next plan
                                // moves the first guess on.
                                let here = planner.pose_of(&enc);
                                let cmd = self.guard.commanded();
                                let from: [f64; 6] =
                                    std::array::from_fn(|i| enc[i] + (step.lengths[i] - cmd[i]));
                                let est = self.estimate(planner, &from, &mut fk_in_a_row)?;
                                if fk_in_a_row < FK_FAILURES_IN_A_ROW {
                                    match planner.plan(&est, &next_echoes, direction, 0.0) {
                                        Plan::Step(n) => {
                                            let mut trial = s.path;
                                            go_on = trial.push(&n.lengths).is_ok();
                                            carried = Some((n, next_echoes, 0.0));
                                            next_from = Some(from);
                                            if go_on {
                                                reading = Some((enc, here));
                                                estimate = est;
                                            }
                                        }
                                        Plan::Refuse(r) => {
                                            if r == Refusal::Singular {
                                                self.singular += 1;
                                            }
                                            refused_next = Some(r);
                                        }
                                    }
                                }
                            }
                            if !go_on {
                                self.stop_stream(&mut s)?;
                            }
                        }
                        if carried.is_some() {
                            stream = Some(s);
                        }
                    } else {
                        self.execute(&step.lengths)?;
                    }
                    if self.faults.iter().any(|x| x == "unplaceable") {
                        self.log(format!(
                        "ring {}: the simulator's forward kinematics failed on the achieved lengths",
                        moving.number()
                    ))?;
                        return Ok(StopReason::FkFailure);
                    }
                    let collided = touched || self.faults.iter().any(|x| x == "collision");
                    steps += 1;
                    if step.recovery.is_none() {
                        normal_steps += 1;
                        refusal = None;
                    }
                    if let Some(r) = refused_next {
                        refusal = Some(r);
                    }
                    self.max_condition = self.max_condition.max(step.condition);
                    // The step's pose: from the encoders read at its reading point while the
                    // legs go on, else at rest at its end.
                    let (encoders, shown) = match reading {
                        Some((enc, here)) => (enc, here.unwrap_or(estimate)),
                        None => {
                            let f = self.sample(None, true)?;
                            let encoders = f.encoders.expect("checked by sample");
                            estimate = self.estimate(planner, &encoders, &mut fk_in_a_row)?;
                            (encoders, estimate)
                        }
                    };
                    let planned_from =
                        std::mem::replace(&mut plan_encoders, next_from.unwrap_or(encoders));
                    // Dead reckoning: the clamped ring has not moved, the moving one is where the
                    // estimate of the step's end puts it relative to it.
                    match moving {
                        Ring::Two => self.world[1] = self.world[0] * estimate,
                        Ring::One => self.world[0] = self.world[1] * estimate.inverse(),
                    }
                    self.link.send(&ToRobot::Report(StepReport {
                        semicycle,
                        step: steps,
                        moving: RingId(moving),
                        estimate: WirePose::from(&shown),
                        commanded: step.lengths,
                        delta: step.delta,
                        correction: correction_name(step.correction.method).into(),
                        condition: step.condition,
                        sensing: Some(SensingReport {
                            d: echoes.map(|e| e.range()),
                            clamped_d: clamped_echoes.map(|e| e.range()),
                            deviation: [step.correction.deviation.x, step.correction.deviation.y],
                            radius: step.correction.radius,
                            encoders: Some(planned_from),
                            predicted: Some(WirePose::from(&step.predicted)),
                            turn_rad: Some(turn),
                        }),
                        phase: Some(step_phase.as_str().into()),
                        singularity: Some(SingularityReport {
                            legs_condition: step.measures.legs_condition,
                            phi_q_condition: Some(step.measures.phi_q_condition)
                                .filter(|c| !c.is_nan()),
                            phi_q_det: Some(step.measures.phi_q_det).filter(|c| !c.is_nan()),
                        }),
                        recovery: step.recovery.map(|a| a.name().to_string()),
                    }))?;
                    if collided {
                        self.log(format!(
                            "ring {} or a leg touched the structure",
                            moving.number()
                        ))?;
                        return Ok(StopReason::Collision);
                    }
                    if fk_in_a_row >= FK_FAILURES_IN_A_ROW {
                        return Ok(StopReason::FkFailure);
                    }
                    if top_found {
                        retreat -= 1;
                        if retreat == 0 {
                            finished_phase = true;
                            break;
                        }
                        continue;
                    }
                    // The foot, from dead reckoning: ring 1 back at (or below) its height at the
                    // start along its axis there (the legs at rest: no step carried on).
                    let at_foot = phase == Phase::Down
                        && moving == Ring::One
                        && carried.is_none()
                        && ground0.is_none()
                        && self.world[0].translation.vector.z <= 0.0;
                    if step.recovery.is_some() {
                        // Plan again from the new readings (the foot still ends the phase).
                        if at_foot {
                            finished_phase = true;
                            break;
                        }
                        continue;
                    }
                    if phase == Phase::Turn {
                        self.turned[ring_index(moving)] += turn;
                        break;
                    }
                    if at_foot {
                        finished_phase = true;
                        break;
                    }
                    if refused_next.is_some()
                        || planner.semicycle_done(&step.lengths, step.delta, direction)
                    {
                        break;
                    }
                }
                // The upper ring clamps where the climb left it; a clamp that does not close
                // there, after its retries, while at most one of the ring's rangers finds
                // the structure, is the top too: step back down and clamp again (a second
                // failure stops). With the rangers still seeing the structure it is a
                // clamp failure.
                if phase == Phase::Up
                    && moving == Ring::Two
                    && steps > 0
                    && !clamp_checked
                    && !self.try_clamp(Ring::Two)?
                {
                    clamp_checked = true;
                    // Open again what did not close, so that the legs may move.
                    self.clamp(Ring::Two, false)?;
                    self.clamp_failed_top(steps, semicycle)?;
                    retreat = TOP_RETREAT_STEPS;
                    finished_phase = false;
                    continue;
                }
                break;
            }
            if normal_steps == 0 && steps > 0 && !finished_phase {
                recovery_only += 1;
            } else {
                recovery_only = 0;
            }
            if steps == 0 || recovery_only >= RECOVERY_SEMICYCLES {
                if cfg.recovery {
                    self.log(format!(
                        "ring {}: recovery failed ({} of {} actions tried{})",
                        moving.number(),
                        next_action,
                        ladder.len(),
                        if recovery_only >= RECOVERY_SEMICYCLES {
                            format!(", {RECOVERY_SEMICYCLES} semicycles without a step")
                        } else {
                            String::new()
                        }
                    ))?;
                }
                let reason = stop_for(refusal);
                self.log(format!(
                    "ring {}: no step possible ({:?})",
                    moving.number(),
                    refusal
                ))?;
                return Ok(reason);
            }
            if let Some(r) = refusal {
                self.log(format!(
                    "ring {}: semicycle ended early ({r:?})",
                    moving.number()
                ))?;
            }
            self.swap_clamps(moving)?;
            moving = moving.other();
            if phase == Phase::Up {
                if let Some(n) = n_cycles {
                    if up_semicycles >= 2 * n && !finished_phase {
                        return Ok(StopReason::CyclesDone);
                    }
                }
            }
            if phase == Phase::Turn && self.turned.iter().all(|t| (t - turn_total).abs() < 1e-12) {
                finished_phase = true;
            }
            if finished_phase && phase == Phase::Turn {
                if let Some(p) = resume.take() {
                    // An operator's turn is done: back to what it interrupted.
                    self.log(format!("turned; resuming the {}", p.as_str()))?;
                    phase = p;
                    continue;
                }
            }
            if finished_phase {
                if phase == Phase::Up {
                    self.climb_time = Some(self.t);
                }
                match phase {
                    Phase::Up if top_turn != 0.0 => {
                        self.log(format!("top reached; turning by {:.1}°", cfg.turn_deg))?;
                        turn_total = self.turned[0].max(self.turned[1]) + top_turn;
                        phase = Phase::Turn;
                    }
                    Phase::Up | Phase::Turn if descend => {
                        self.log("descending".into())?;
                        phase = Phase::Down;
                    }
                    // (The mission's phase is never `Top`: only its steps are.)
                    Phase::Up | Phase::Turn | Phase::Top => return Ok(StopReason::ReachedTop),
                    Phase::Down => return Ok(StopReason::ReachedBottom),
                }
            }
        }
    }
}

/// The stop reason of a climb that no step fits any more, by the last refusal.
fn stop_for(refusal: Option<Refusal>) -> StopReason {
    match refusal {
        Some(Refusal::Singular) => StopReason::Singular,
        Some(Refusal::JointLimit) => StopReason::JointLimit,
        _ => StopReason::StrokeLimit,
    }
}

/// No ranger of the ring has an echo.
fn no_echo(echoes: &[Echo; 3]) -> bool {
    echo_count(echoes) == 0
}

/// How many rangers of the ring have an echo.
fn echo_count(echoes: &[Echo; 3]) -> usize {
    echoes.iter().filter(|e| e.range().is_some()).count()
}

fn ring_index(r: Ring) -> usize {
    match r {
        Ring::One => 0,
        Ring::Two => 1,
    }
}
