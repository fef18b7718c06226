//! The climb simulator: it holds the truth (the structure, the clamped ring's pose, the
//! actual actuator lengths), measures with the robot's sensors, runs the
//! [`Planner`](crate::planner::Planner) on those measurements and scores the result.
//!
//! Modelling choices (see `docs/climb.md`):
//! * The robot is installed with both rings centred on the axis: ring 1 at the
//!   structure's first point, ring 2 above it at the home pose's height.
//! * A clamp holds its ring where the actuators put it (no self-centring), so the centring
//!   error measured is the planner's own.
//! * The actuators reach their commands (plus an optional Gaussian positioning error); the
//!   encoders read the achieved lengths with noise and quantization.
//! * Between commands the legs follow the synchronized profile, a straight line in
//!   actuator space; the free ring's true pose along it comes from forward kinematics and
//!   the clearance is checked every `clearance_step` of actuator travel.

use crate::clearance::{leg_clearance, ring_clearance};
use crate::config::ClimbConfig;
use crate::correction::CorrectionMethod;
use crate::error::ClimbError;
use crate::planner::{Plan, Planner, Refusal};
use crate::report::{ClimbRun, CommandRow, Event, PoseRow, StopReason, Summary};
use crate::rings::{free_pose, world_poses, Ring};
use crate::robot::Robot;
use crate::sensor::{measure_ring, Echo};
use crate::structure::Structure;
use crate::trajectory::SyncMove;
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use stewart_kinematics::{conditioning, fk, leg_lengths, LegLimits};

/// Consecutive steps without any echo before the climb stops.
const BLIND_STEPS: usize = 3;
/// Consecutive forward-kinematics failures before the climb stops.
const FK_FAILURES_IN_A_ROW: usize = 3;
/// Steps allowed in one semicycle (a safety net: a semicycle takes about ten).
const MAX_STEPS_PER_SEMICYCLE: usize = 2_000;

/// Climbs `structure` with `robot` (see the module documentation).
///
/// ```
/// use stewart_climb::{climb, ClimbConfig, Robot, structure::Structure};
/// let pipe = Structure::straight(3.0, 0.2).unwrap();
/// let run = climb(&pipe, &Robot::builtin(), &ClimbConfig::default()).unwrap();
/// assert!(run.summary.reached_top);
/// assert_eq!(run.summary.stroke_violations, 0);
/// assert!(run.summary.min_clearance_m > 0.1);
/// ```
pub fn climb(
    structure: &Structure,
    robot: &Robot,
    cfg: &ClimbConfig,
) -> Result<ClimbRun, ClimbError> {
    climb_with_progress(structure, robot, cfg, &mut |_| {})
}

/// [`climb`], calling `progress` with the fraction of the climb done after each semicycle.
pub fn climb_with_progress(
    structure: &Structure,
    robot: &Robot,
    cfg: &ClimbConfig,
    progress: &mut dyn FnMut(f64),
) -> Result<ClimbRun, ClimbError> {
    robot.validate()?;
    cfg.validate()?;
    let mut sim = Sim::install(structure, robot, cfg)?;
    let mut planner = Planner::new(
        &robot.geometry,
        sim.limits,
        &robot.rangers,
        cfg,
        sim.kinematic,
    )
    .map_err(|e| {
        ClimbError::invalid(
            "climb.fk",
            format!("the constraint formulation cannot model this robot: {e}"),
        )
    })?;
    let reason = sim.run(&mut planner, progress);
    sim.fk_failures = planner.fk_failures;
    Ok(sim.finish(reason))
}

/// The phase of the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Up,
    Turn,
    Down,
}

impl Phase {
    fn direction(self) -> f64 {
        match self {
            Phase::Up => 1.0,
            Phase::Turn => 0.0,
            Phase::Down => -1.0,
        }
    }
}

/// Running figures.
#[derive(Debug, Default)]
struct Tally {
    steps: usize,
    centring_sum2: f64,
    centring_max: f64,
    clamp_centring_max: f64,
    min_clearance: f64,
    min_leg_clearance: f64,
    max_tilt: f64,
    max_condition: f64,
    max_s: [f64; 2],
    stroke_violations: usize,
    singular: usize,
    lost_echoes: usize,
    fallbacks: usize,
}

struct Sim<'a> {
    s: &'a Structure,
    robot: &'a Robot,
    cfg: &'a ClimbConfig,
    limits: LegLimits,
    rng: ChaCha8Rng,
    // Truth.
    world: [Isometry3<f64>; 2],
    hint: [f64; 2],
    kinematic: Isometry3<f64>,
    actual: [f64; 6],
    commanded: [f64; 6],
    clamped: [bool; 2],
    time: f64,
    start_s: [f64; 2],
    // Output.
    tally: Tally,
    semicycles: usize,
    fk_failures: usize,
    turned: [f64; 2],
    commands: Vec<CommandRow>,
    poses: Vec<PoseRow>,
    events: Vec<Event>,
}

fn index(r: Ring) -> usize {
    match r {
        Ring::One => 0,
        Ring::Two => 1,
    }
}

impl<'a> Sim<'a> {
    fn install(
        s: &'a Structure,
        robot: &'a Robot,
        cfg: &'a ClimbConfig,
    ) -> Result<Self, ClimbError> {
        let g = &robot.geometry;
        let limits = robot.limits()?;
        let w1 = s.frame_at(0.0);
        let h0 = g.home_pose().translation.vector.z;
        let u2 = s.param_at(h0);
        let w2 = s.frame_at(u2);
        let kinematic = w1.inverse() * w2;
        let lengths = leg_lengths(g, &kinematic);
        if !lengths.iter().all(|&l| limits.contains(l)) {
            return Err(ClimbError::Installation(format!(
                "the structure bends too much at its foot: leg lengths {lengths:.3?} leave the stroke [{}, {}]",
                limits.min, limits.max
            )));
        }
        let mut sim = Sim {
            s,
            robot,
            cfg,
            limits,
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            world: [w1, w2],
            hint: [0.0, u2],
            kinematic,
            actual: lengths,
            commanded: lengths,
            clamped: [true, true],
            time: 0.0,
            start_s: [0.0, s.arc_length(u2)],
            tally: Tally {
                max_s: [0.0, s.arc_length(u2)],
                min_clearance: f64::INFINITY,
                min_leg_clearance: f64::INFINITY,
                ..Tally::default()
            },
            semicycles: 0,
            fk_failures: 0,
            turned: [0.0; 2],
            commands: Vec::new(),
            poses: Vec::new(),
            events: Vec::new(),
        };
        for r in [Ring::One, Ring::Two] {
            let c = sim.ring_clearance(r);
            if c < 0.0 {
                return Err(ClimbError::Installation(format!(
                    "ring {} does not fit around the structure (clearance {c:.4} m)",
                    r.number()
                )));
            }
        }
        let legs = leg_clearance(s, g, &w1, &w2, robot.leg_radius, u2 / 2.0);
        sim.tally.min_leg_clearance = legs;
        if legs < 0.0 {
            return Err(ClimbError::Installation(format!(
                "the legs touch the structure (clearance {legs:.4} m)"
            )));
        }
        if cfg.record {
            sim.commands.push(CommandRow {
                time: 0.0,
                clamped: sim.clamped,
                lengths,
            });
        }
        Ok(sim)
    }

    fn log(&mut self, message: String) {
        self.events.push(Event {
            time: self.time,
            semicycle: self.semicycles,
            message,
        });
    }

    fn ring_clearance(&mut self, r: Ring) -> f64 {
        let i = index(r);
        let (c, u) = ring_clearance(self.s, &self.world[i], &self.robot.ring, self.hint[i]);
        self.hint[i] = u;
        self.tally.min_clearance = self.tally.min_clearance.min(c);
        c
    }

    fn arc(&self, r: Ring) -> f64 {
        self.s.arc_length(self.hint[index(r)])
    }

    fn read_encoders(&mut self) -> [f64; 6] {
        let e = self.robot.encoders;
        std::array::from_fn(|i| {
            let n: f64 = StandardNormal.sample(&mut self.rng);
            let mut v = self.actual[i] + e.noise_sigma * n;
            if e.resolution > 0.0 {
                v = (v / e.resolution).round() * e.resolution;
            }
            v
        })
    }

    fn sense(&mut self, r: Ring) -> [Echo; 3] {
        let i = index(r);
        let echoes = measure_ring(
            self.s,
            &self.world[i],
            &self.robot.rangers,
            self.hint[i],
            &mut self.rng,
        );
        self.tally.lost_echoes += echoes.iter().filter(|e| e.range().is_none()).count();
        echoes
    }

    /// Truth: executes a move of the actuators to `target` while `moving` is free. Returns
    /// `false` on a collision, and the smallest ring clearance along the move.
    fn execute(&mut self, moving: Ring, target: &[f64; 6]) -> (bool, f64) {
        let d = self.robot.drive;
        let mv = SyncMove::plan(
            &self.commanded,
            target,
            d.max_velocity,
            d.max_acceleration,
            d.control_rate_hz,
        );
        if !target.iter().all(|&l| self.limits.contains(l)) {
            self.tally.stroke_violations += 1;
        }
        if self.cfg.record {
            for k in 1..=mv.ticks() {
                let time = self.time + k as f64 / d.control_rate_hz;
                self.commands.push(CommandRow {
                    time,
                    clamped: self.clamped,
                    lengths: mv.at_tick(k),
                });
            }
        }
        let clamped = moving.other();
        let (ci, mi) = (index(clamped), index(moving));
        let n = ((mv.travel() / self.cfg.clearance_step).ceil() as usize).max(1);
        let from = self.commanded;
        let mut ok = true;
        let mut step_clearance = f64::INFINITY;
        for j in 1..=n {
            let f = j as f64 / n as f64;
            let mut lengths: [f64; 6] =
                std::array::from_fn(|i| from[i] + (target[i] - from[i]) * f);
            if j == n {
                let sigma = d.tracking_sigma;
                for l in &mut lengths {
                    let e: f64 = StandardNormal.sample(&mut self.rng);
                    *l += sigma * e;
                }
                if !lengths.iter().all(|&l| self.limits.contains(l)) {
                    self.tally.stroke_violations += 1;
                }
                self.actual = lengths;
            }
            self.kinematic = true_pose(&self.robot.geometry, &lengths, &self.kinematic);
            let (w1, w2) = world_poses(clamped, &self.world[ci], &self.kinematic);
            self.world = [w1, w2];
            let c = self.ring_clearance(moving);
            step_clearance = step_clearance.min(c);
            let legs = leg_clearance(
                self.s,
                &self.robot.geometry,
                &w1,
                &w2,
                self.robot.leg_radius,
                self.hint[mi],
            );
            self.tally.min_leg_clearance = self.tally.min_leg_clearance.min(legs);
            if c < 0.0 || legs < 0.0 {
                ok = false;
                break;
            }
        }
        self.commanded = *target;
        self.time += mv.duration();
        (ok, step_clearance)
    }

    fn run(&mut self, planner: &mut Planner<'_>, progress: &mut dyn FnMut(f64)) -> StopReason {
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
                Ok(p) => p,
                Err(p) => {
                    self.log("forward kinematics failed on the encoder lengths; keeping the last planned pose".into());
                    p
                }
            };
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
                let (ok, step_clearance) = self.execute(moving, &step.lengths);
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

    fn swap_clamps(&mut self, moving: Ring) {
        let d = self.robot.drive;
        let ticks = (d.clamp_swap_s * d.control_rate_hz).round() as usize;
        let both = [true, true];
        let after = [moving == Ring::One, moving == Ring::Two];
        if self.cfg.record {
            for k in 1..=ticks {
                let time = self.time + k as f64 / d.control_rate_hz;
                let clamped = if k < ticks { both } else { after };
                self.commands.push(CommandRow {
                    time,
                    clamped,
                    lengths: self.commanded,
                });
            }
        }
        self.time += ticks as f64 / d.control_rate_hz;
        self.clamped = after;
        // The newly clamped ring's static clearance counts too.
        self.ring_clearance(moving);
    }

    fn record_step(
        &mut self,
        moving: Ring,
        semicycle: usize,
        step: usize,
        estimate: &Isometry3<f64>,
        clearance: f64,
        planned: &crate::planner::PlannedStep,
    ) {
        let mi = index(moving);
        let pr = self
            .s
            .project(&self.world[mi].translation.vector, self.hint[mi]);
        self.hint[mi] = pr.u;
        let centring = pr.distance;
        self.tally.centring_sum2 += centring * centring;
        self.tally.centring_max = self.tally.centring_max.max(centring);
        let axis = self.world[mi].rotation * Vector3::z();
        let tilt = axis.dot(&pr.tangent).clamp(-1.0, 1.0).acos();
        self.tally.max_tilt = self.tally.max_tilt.max(tilt);
        for r in [Ring::One, Ring::Two] {
            let s = self.arc(r);
            let m = &mut self.tally.max_s[index(r)];
            *m = m.max(s);
        }
        if self.cfg.record {
            let ci = index(moving.other());
            let est_world = self.world[ci] * free_pose(moving.other(), estimate);
            self.poses.push(PoseRow {
                time: self.time,
                semicycle,
                step,
                moving,
                ring1: self.world[0],
                ring2: self.world[1],
                estimate: est_world,
                ring1_s: self.arc(Ring::One),
                ring2_s: self.arc(Ring::Two),
                centering_error: centring,
                clearance,
                commanded: planned.lengths,
                delta: planned.delta,
                correction: planned.correction.method,
            });
        }
    }

    fn finish(mut self, reason: StopReason) -> ClimbRun {
        self.log(format!("stopped: {}", reason.as_str()));
        let t = &self.tally;
        let top = self.s.length() - self.cfg.top_margin;
        let highest = t.max_s[1].max(self.arc(Ring::Two));
        let reached_top = highest >= top - 1e-9;
        let max_up = highest - self.start_s[1];
        let cond_now = conditioning(&self.robot.geometry, &self.kinematic).condition_number;
        let summary = Summary {
            reached_top,
            structure_length_m: self.s.length(),
            climbed_length_m: max_up,
            cycles: self.semicycles / 2,
            semicycles: self.semicycles,
            duration_s: self.time,
            mean_speed_m_per_min: if self.time > 0.0 {
                max_up / self.time * 60.0
            } else {
                0.0
            },
            max_centering_error_m: t.centring_max,
            rms_centering_error_m: if t.steps > 0 {
                (t.centring_sum2 / t.steps as f64).sqrt()
            } else {
                0.0
            },
            min_clearance_m: t.min_clearance,
            stroke_violations: t.stroke_violations,
            singular_configurations: t.singular,
            fk_failures: self.fk_failures,
            max_condition_number: t.max_condition.max(cond_now),
            stop_reason: reason,
            steps: t.steps,
            min_leg_clearance_m: t.min_leg_clearance,
            max_tilt_deg: t.max_tilt.to_degrees(),
            max_clamp_centering_error_m: t.clamp_centring_max,
            lost_echoes: t.lost_echoes,
            correction_fallbacks: t.fallbacks,
            turned_deg: self.turned[0].min(self.turned[1]).to_degrees(),
            descended_length_m: if self.cfg.descend {
                (t.max_s[0] - self.arc(Ring::One)).max(0.0)
            } else {
                0.0
            },
            structure_min_bend_radius_m: self.s.min_bend_radius(),
        };
        ClimbRun {
            summary,
            commands: self.commands,
            poses: self.poses,
            events: self.events,
        }
    }
}

/// The truth's forward kinematics: the exact pose of the achieved lengths, from the
/// previous pose (the motion is continuous, so this is the assembly mode the robot is in).
fn true_pose(
    g: &stewart_kinematics::Geometry,
    lengths: &[f64; 6],
    previous: &Isometry3<f64>,
) -> Isometry3<f64> {
    let opts = fk::NewtonOptions {
        tolerance: 1e-13,
        max_iterations: 50,
    };
    match fk::newton(g, lengths, previous, &opts) {
        Ok(s) => s.pose,
        // Rounding floor just above the tolerance: accept the looser solve.
        Err(_) => fk::newton(
            g,
            lengths,
            previous,
            &fk::NewtonOptions {
                tolerance: 1e-9,
                max_iterations: 100,
            },
        )
        .map(|s| s.pose)
        .unwrap_or(*previous),
    }
}
