//! The mission loop: semicycles of the planner's steps, clamp swaps, climbing, turning and
//! descending, and the stopping rules.

use super::truth::{index, Move, Sim};
use super::{Phase, BLIND_STEPS, FK_FAILURES_IN_A_ROW, MAX_STEPS_PER_SEMICYCLE};
use crate::correction::CorrectionMethod;
use crate::planner::{Plan, Planner, Refusal};
use crate::report::StopReason;
use crate::rings::Ring;

impl Sim<'_> {
    pub(super) fn run(
        &mut self,
        planner: &mut Planner<'_>,
        progress: &mut dyn FnMut(f64),
    ) -> StopReason {
        let mut phase = Phase::Up;
        let mut moving = Ring::Two;
        let top = self.s.length() - self.cfg.top_margin;
        let turn_total = self.cfg.turn_deg.to_radians();
        let cap = 20 * ((self.s.length() / 0.05).ceil() as usize + 10)
            + 4 * (turn_total.abs() / self.cfg.turn_step_deg.to_radians()).ceil() as usize;
        let mut blind = 0;
        let mut fk_in_a_row = 0;
        let mut up_semicycles = 0;
        loop {
            if self.semicycles >= cap {
                return StopReason::MaxSemicycles;
            }
            self.semicycles += 1;
            if phase == Phase::Up {
                up_semicycles += 1;
            }
            let semicycle = self.semicycles;
            let clamped = moving.other();
            self.clamped = [clamped == Ring::One, clamped == Ring::Two];
            let direction = phase.direction();
            let clamped_echoes = self.sense(clamped);
            let c = planner.begin_semicycle(moving, &clamped_echoes);
            if c.method != CorrectionMethod::ThreePoints {
                self.tally.fallbacks += 1;
                self.log(format!(
                    "clamped ring {}: correction by {:?} (echoes lost)",
                    clamped.number(),
                    c.method
                ));
            }
            let encoders = self.read_encoders();
            let mut estimate = match planner.estimate(&encoders) {
                Ok(p) => {
                    fk_in_a_row = 0;
                    p
                }
                Err(p) => {
                    fk_in_a_row += 1;
                    self.log("forward kinematics failed on the encoder lengths; keeping the last planned pose".into());
                    p
                }
            };
            if fk_in_a_row >= FK_FAILURES_IN_A_ROW {
                return StopReason::FkFailure;
            }
            let mut steps = 0;
            let mut refusal = None;
            let mut finished_phase = false;
            while steps < MAX_STEPS_PER_SEMICYCLE {
                let echoes = self.sense(moving);
                let turn = if phase == Phase::Turn {
                    let left = turn_total - self.turned[index(moving)];
                    left.signum() * left.abs().min(self.cfg.turn_step_deg.to_radians())
                } else {
                    0.0
                };
                let step = match planner.plan(&estimate, &echoes, direction, turn) {
                    Plan::Step(s) => s,
                    Plan::Refuse(r) => {
                        if r == Refusal::Singular {
                            self.tally.singular += 1;
                        }
                        refusal = Some(r);
                        break;
                    }
                };
                if step.correction.method != CorrectionMethod::ThreePoints {
                    self.tally.fallbacks += 1;
                    self.log(format!(
                        "ring {}: correction by {:?} (echoes lost)",
                        moving.number(),
                        step.correction.method
                    ));
                }
                if echoes.iter().all(|e| e.range().is_none()) {
                    blind += 1;
                    if blind >= BLIND_STEPS {
                        self.log(format!(
                            "ring {}: no echo for {BLIND_STEPS} steps",
                            moving.number()
                        ));
                        return StopReason::LostStructure;
                    }
                } else {
                    blind = 0;
                }
                let (ok, step_clearance) = match self.execute(moving, &step.lengths) {
                    Move::Done(c) => (true, c),
                    Move::Collision(c) => (false, c),
                    Move::Unplaceable => {
                        self.log(format!(
                            "ring {}: the simulator's forward kinematics failed on the achieved lengths",
                            moving.number()
                        ));
                        return StopReason::FkFailure;
                    }
                };
                steps += 1;
                self.tally.steps += 1;
                self.tally.max_condition = self.tally.max_condition.max(step.condition);
                let encoders = self.read_encoders();
                estimate = match planner.estimate(&encoders) {
                    Ok(p) => {
                        fk_in_a_row = 0;
                        p
                    }
                    Err(p) => {
                        fk_in_a_row += 1;
                        self.log("forward kinematics failed on the encoder lengths; keeping the last planned pose".into());
                        p
                    }
                };
                self.record_step(moving, semicycle, steps, &estimate, step_clearance, &step);
                if !ok {
                    self.log(format!(
                        "ring {} or a leg touched the structure",
                        moving.number()
                    ));
                    return StopReason::Collision;
                }
                if fk_in_a_row >= FK_FAILURES_IN_A_ROW {
                    return StopReason::FkFailure;
                }
                if phase == Phase::Turn {
                    self.turned[index(moving)] += turn;
                    break;
                }
                if phase == Phase::Up && moving == Ring::Two && self.arc(Ring::Two) >= top {
                    finished_phase = true;
                    break;
                }
                if phase == Phase::Down
                    && moving == Ring::One
                    && self.arc(Ring::One) <= self.start_s[0]
                {
                    finished_phase = true;
                    break;
                }
                if planner.semicycle_done(&step.lengths, step.delta, direction) {
                    break;
                }
            }
            if steps == 0 {
                let reason = match refusal {
                    Some(Refusal::Singular) => StopReason::Singular,
                    Some(Refusal::JointLimit) => StopReason::JointLimit,
                    _ => StopReason::StrokeLimit,
                };
                self.log(format!(
                    "ring {}: no step possible ({:?})",
                    moving.number(),
                    refusal
                ));
                return reason;
            }
            if let Some(r) = refusal {
                self.log(format!(
                    "ring {}: semicycle ended early ({r:?})",
                    moving.number()
                ));
            }
            // Clamp the moving ring where it is; release the other.
            let clamp_error = self
                .s
                .project(
                    &self.world[index(moving)].translation.vector,
                    self.hint[index(moving)],
                )
                .distance;
            self.tally.clamp_centring_max = self.tally.clamp_centring_max.max(clamp_error);
            self.swap_clamps(moving);
            moving = moving.other();
            progress(match phase {
                Phase::Up => ((self.arc(Ring::Two) - self.start_s[1])
                    / (top - self.start_s[1]).max(1e-9))
                .clamp(0.0, 1.0),
                _ => 1.0,
            });
            if phase == Phase::Up {
                if let Some(n) = self.cfg.n_cycles {
                    if up_semicycles >= 2 * n && !finished_phase {
                        return StopReason::CyclesDone;
                    }
                }
            }
            if phase == Phase::Turn && self.turned.iter().all(|t| (t - turn_total).abs() < 1e-12) {
                finished_phase = true;
            }
            if finished_phase {
                if phase == Phase::Up {
                    self.climb_time = Some(self.time);
                }
                match phase {
                    Phase::Up if turn_total != 0.0 => {
                        self.log(format!("top reached; turning by {:.1}°", self.cfg.turn_deg));
                        phase = Phase::Turn;
                    }
                    Phase::Up | Phase::Turn if self.cfg.descend => {
                        self.log("descending".into());
                        phase = Phase::Down;
                    }
                    Phase::Up | Phase::Turn => return StopReason::ReachedTop,
                    Phase::Down => return StopReason::ReachedBottom,
                }
            }
        }
    }
}
