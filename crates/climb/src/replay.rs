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
            },
            Plan::Refuse(r) => ReplayedStep {
                step: None,
                refusal: Some(r),
                fk_failed,
            },
        };
        out.push(answer);
    }
    Ok(out)
}
