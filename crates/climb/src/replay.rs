//! Replaying a climb's steps from its log: the correction (seed eq. 5) and the prediction
//! (seed eqs. 6–8) re-run by the controller's own [`Planner`] on the logged readings.
//!
//! The controller plans each step from three things it reads: the encoder lengths (forward
//! kinematics → the free ring's pose, step 1), the moving ring's three ranges (the
//! correction, step 2) and, once per semicycle, the clamped ring's three ranges (the
//! structure's centre in the reference frame, which with the moving ring's sets the
//! approach axis of the default predictor). [`replay`] feeds the logged values of these,
//! step by step in the order the controller used them, to a fresh planner built from the
//! same [`ControllerSetup`], with the logged phase and turn; every step it returns is what
//! the controller would have planned from those readings. The planner keeps state between
//! steps (each ring's last three-point radius, the last planned pose as the next forward
//! kinematics' first guess), which the replay rebuilds by running the steps in order.
//!
//! A recovery step (its `recovery` logged) is replayed as the controller made it: the step
//! of the algorithm refused, then the actions of the semicycle's recovery ladder
//! ([`Recovery::ladder`]) tried in order from where the semicycle's last recovery left
//! off, until one fits.
//!
//! What the log cannot give is a plan the controller refused (a semicycle ended early
//! because the next pose would leave the stroke): that attempt's correction is not logged,
//! though it may update the ring's remembered radius. The replay ignores it; a differing
//! radius afterwards can only change a fallback correction's radius or the plausibility gate
//! of [`correct`](crate::correction::correct).
//!
//! ```
//! use stewart_climb::{climb, ClimbConfig, Robot, SimRobot, structure::Structure};
//! use stewart_climb::replay::{replay, LoggedStep};
//! let pipe = Structure::straight(1.5, 0.2).unwrap();
//! let (robot, cfg) = (Robot::builtin(), ClimbConfig::default());
//! let run = climb(&pipe, &robot, &cfg).unwrap();
//! let setup = SimRobot::install(&pipe, &robot, &cfg).unwrap().hello().setup().unwrap();
//! let logged: Vec<LoggedStep> = run.poses.iter().map(|p| LoggedStep::of(p).unwrap()).collect();
//! let again = replay(&setup, &logged).unwrap();
//! for (p, r) in run.poses.iter().zip(&again) {
//!     let s = r.step.unwrap();
//!     assert_eq!(s.correction.deviation.x, p.deviation[0]);
//!     assert_eq!(Some(s.predicted), p.predicted);
//!     assert_eq!(s.lengths, p.commanded);
//! }
//! ```

use crate::controller::Phase;
use crate::planner::{Plan, PlannedStep, Planner, Recovery, Refusal};
use crate::protocol::ControllerSetup;
use crate::report::PoseRow;
use crate::rings::Ring;
use crate::sensor::{Echo, LostEcho};

/// What the controller read and decided before planning one step, as logged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoggedStep {
    /// Semicycle (1-based); a new number starts a semicycle.
    pub semicycle: usize,
    /// The ring that moved.
    pub moving: Ring,
    /// The controller's phase (its direction along the structure).
    pub phase: Phase,
    /// The turn added to the prediction, rad.
    pub turn: f64,
    /// The encoder lengths the step was planned from, m.
    pub encoders: [f64; 6],
    /// Ring 1's ranges (`0..3`) and ring 2's (`3..6`), m (`None`: no echo): the moving
    /// ring's before the step, the clamped ring's at the start of the semicycle.
    pub ranges: [Option<f64>; 6],
    /// The recovery action the step was (`recentre`, `shorten`, `retract`), `None` for a
    /// step of the algorithm.
    pub recovery: Option<&'static str>,
}

impl LoggedStep {
    /// The inputs of a recorded step; `None` when the controller did not report its phase,
    /// turn or encoder lengths.
    pub fn of(p: &PoseRow) -> Option<LoggedStep> {
        Some(LoggedStep {
            semicycle: p.semicycle,
            moving: p.moving,
            phase: p.phase?,
            turn: p.turn?,
            encoders: p.encoders?,
            ranges: p.ranges,
            recovery: p.recovery,
        })
    }

    fn echoes(&self, ring: Ring) -> [Echo; 3] {
        let i = ring.index();
        std::array::from_fn(|k| match self.ranges[3 * i + k] {
            Some(d) if d.is_finite() => Echo::Range(d),
            _ => Echo::Lost(LostEcho::Dropout),
        })
    }
}

/// The planner's answer to one replayed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayedStep {
    /// The step planned (correction, predicted pose, leg lengths, Δ), or `None` when the
    /// planner refused it (the log then disagrees with the replay).
    pub step: Option<PlannedStep>,
    /// Why it was refused.
    pub refusal: Option<Refusal>,
    /// Whether the forward kinematics of the encoder lengths failed (the last planned pose
    /// was used, as the controller does).
    pub fk_failed: bool,
    /// The recovery action the replayed step is (`recentre`, `shorten`, `retract`), `None`
    /// for a step of the algorithm or a refused one: a logged `recovery` differing from it
    /// is a difference of the log.
    pub recovery: Option<&'static str>,
}

/// The refusal in words, as the docs name it: `stroke_limit` (a leg would leave its
/// stroke), `joint_limit`, `singular`, `degenerate prediction`.
///
/// ```
/// use stewart_climb::planner::Refusal;
/// use stewart_climb::replay::refusal_words;
/// assert_eq!(refusal_words(Refusal::Stroke), "stroke_limit: a leg would leave its stroke");
/// ```
pub fn refusal_words(r: Refusal) -> &'static str {
    match r {
        Refusal::Stroke => "stroke_limit: a leg would leave its stroke",
        Refusal::JointLimit => "joint_limit: a leg would lean beyond its joints' range",
        Refusal::Singular => "singular: the move passes near a singularity",
        Refusal::Degenerate => "degenerate prediction: eq. 7 undefined",
    }
}

/// Where a log of steps leaves the order in which the controller reports them.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderError {
    /// Index of the offending step in the log (0-based).
    pub index: usize,
    /// The column at fault: `time_s`, `semicycle`, `step` or `moving_ring`.
    pub column: &'static str,
    /// What is wrong, in words.
    pub message: String,
}

/// The keys of one logged step that fix its place in the climb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepKey {
    /// End of the step, s.
    pub time: f64,
    /// Semicycle (1-based).
    pub semicycle: usize,
    /// Step within the semicycle (1-based).
    pub step: usize,
    /// The ring that moved.
    pub moving: Ring,
}

/// Checks that `steps` are in the controller's order: the first is semicycle 1's step 1;
/// within a semicycle the steps are numbered 1, 2, 3, … and move the same ring; a new
/// semicycle has a larger number and starts at step 1; `time` is finite and never
/// decreases (it is logged to the millisecond, so two short steps may share one). A step
/// logged twice, or out of its place, fails here.
///
/// ```
/// use stewart_climb::replay::{check_order, StepKey};
/// use stewart_climb::rings::Ring;
/// let k = |time, semicycle, step| StepKey { time, semicycle, step, moving: Ring::Two };
/// assert!(check_order(&[k(1.0, 1, 1), k(2.0, 1, 2)]).is_ok());
/// let e = check_order(&[k(1.0, 1, 1), k(1.0, 1, 1)]).unwrap_err();
/// assert_eq!((e.index, e.column), (1, "step"));
/// ```
pub fn check_order(steps: &[StepKey]) -> Result<(), OrderError> {
    let fail = |index, column, message: String| {
        Err(OrderError {
            index,
            column,
            message,
        })
    };
    let mut prev: Option<&StepKey> = None;
    for (i, s) in steps.iter().enumerate() {
        if !s.time.is_finite() {
            return fail(i, "time_s", format!("{} is not a finite time", s.time));
        }
        let Some(p) = prev else {
            if (s.semicycle, s.step) != (1, 1) {
                return fail(
                    i,
                    "semicycle",
                    format!(
                        "the log starts at semicycle {} step {}, not at semicycle 1 step 1",
                        s.semicycle, s.step
                    ),
                );
            }
            prev = Some(s);
            continue;
        };
        if s.time < p.time {
            return fail(
                i,
                "time_s",
                format!("{} s is before the previous step's {} s", s.time, p.time),
            );
        }
        if s.semicycle == p.semicycle {
            if s.step != p.step + 1 {
                return fail(
                    i,
                    "step",
                    format!(
                        "step {} of semicycle {} follows step {}, not step {}",
                        s.step,
                        s.semicycle,
                        p.step,
                        p.step + 1
                    ),
                );
            }
            if s.moving != p.moving {
                return fail(
                    i,
                    "moving_ring",
                    format!(
                        "ring {} moves in semicycle {}, whose earlier steps moved ring {}",
                        s.moving.number(),
                        s.semicycle,
                        p.moving.number()
                    ),
                );
            }
        } else if s.semicycle < p.semicycle {
            return fail(
                i,
                "semicycle",
                format!(
                    "semicycle {} follows semicycle {}",
                    s.semicycle, p.semicycle
                ),
            );
        } else if s.step != 1 {
            return fail(
                i,
                "step",
                format!("semicycle {} starts at step {}, not 1", s.semicycle, s.step),
            );
        }
        prev = Some(s);
    }
    Ok(())
}

/// Replays `steps` (in the order logged) on a planner built from `setup`; one answer per
/// step. Fails only if the planner cannot be built for the setup's robot.
pub fn replay(setup: &ControllerSetup, steps: &[LoggedStep]) -> Result<Vec<ReplayedStep>, String> {
    let mut planner = Planner::for_setup(setup)
        .map_err(|e| format!("the constraint formulation cannot model this robot: {e}"))?;
    let mut semicycle = None;
    // The semicycle's recovery ladder and the next action to try in it.
    let mut ladder: Vec<Recovery> = Vec::new();
    let mut next_action = 0;
    let mut out = Vec::with_capacity(steps.len());
    for s in steps {
        if semicycle != Some(s.semicycle) {
            semicycle = Some(s.semicycle);
            ladder.clear();
            next_action = 0;
            // Step 6 then 1: the other ring clamped, its rangers locate the centre.
            planner.begin_semicycle(s.moving, &s.echoes(s.moving.other()));
        }
        let (estimate, fk_failed) = match planner.estimate(&s.encoders) {
            Ok(p) => (p, false),
            Err(p) => (p, true),
        };
        let echoes = s.echoes(s.moving);
        let direction = s.phase.direction();
        let mut plan = planner.plan(&estimate, &echoes, direction, s.turn);
        if let (Some(_), Plan::Refuse(_)) = (s.recovery, &plan) {
            if ladder.is_empty() {
                ladder = Recovery::ladder(setup.config.step.max());
            }
            while next_action < ladder.len() {
                let action = ladder[next_action];
                next_action += 1;
                if let p @ Plan::Step(_) = planner.recover(&estimate, &echoes, direction, action) {
                    plan = p;
                    break;
                }
            }
        }
        let answer = match plan {
            Plan::Step(p) => ReplayedStep {
                step: Some(p),
                refusal: None,
                fk_failed,
                recovery: p.recovery.map(|a| a.name()),
            },
            Plan::Refuse(r) => ReplayedStep {
                step: None,
                refusal: Some(r),
                fk_failed,
                recovery: None,
            },
        };
        out.push(answer);
    }
    Ok(out)
}
