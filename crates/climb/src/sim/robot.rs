//! The simulated robot on the wire: it answers the controller's messages
//! ([`crate::protocol`]) from the truth, and is the only part that reads the structure.

use super::score::Pending;
use super::truth::{index, Move, Sim};
use crate::config::ClimbConfig;
use crate::error::ClimbError;
use crate::interlock::{Interlock, Verdict};
use crate::protocol::{
    End, Frame, Hello, MissionSpec, RingRanges, RobotSpec, ToRobot, WirePose, PROTOCOL,
};
use crate::report::{ClimbRun, StopReason};
use crate::rings::Ring;
use crate::robot::Robot;
use crate::structure::Structure;

/// Faults the simulated robot injects (none by default).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimFaults {
    /// This ranger keeps its first reading forever: (ring 1 or 2, ranger 0..3).
    pub stuck_ranger: Option<(u8, usize)>,
    /// Extra Gaussian noise on every range, m.
    pub ranger_noise: f64,
    /// This ring's clamp never closes (1 or 2).
    pub clamp_fails: Option<u8>,
    /// The legs settle short of each move by this fraction of it (actuator lag and
    /// tracking error).
    pub actuator_lag: f64,
    /// Seed of the faults' own random numbers (the simulation's are not touched).
    pub seed: u64,
}

/// A simulated robot installed on a structure.
pub struct SimRobot<'a> {
    faults_cfg: SimFaults,
    fault_rng: rand_chacha::ChaCha8Rng,
    stuck: Option<Option<f64>>,
    sim: Sim<'a>,
    seq: u64,
    guard: Interlock,
    pending: Option<Pending>,
    /// The ring that moved since the last settle.
    moving: Option<Ring>,
    faults: Vec<String>,
    end: Option<End>,
    top: f64,
}

impl<'a> SimRobot<'a> {
    /// Installs `robot` on `structure` for the climb `cfg` (both rings centred on the
    /// axis, ring 1 at the first point, ring 2 at the home pose's height, both clamped).
    pub fn install(
        structure: &'a Structure,
        robot: &'a Robot,
        cfg: &'a ClimbConfig,
    ) -> Result<Self, ClimbError> {
        robot.validate()?;
        cfg.validate()?;
        if cfg.record {
            crate::config::RecordedCommands::estimate(structure.length(), &robot.drive, cfg)
                .check(structure.length(), &robot.drive)?;
        }
        let sim = Sim::install(structure, robot, cfg)?;
        let mut guard = Interlock::new(sim.limits, robot.drive, sim.commanded);
        if cfg.motion == crate::config::Motion::SCurve {
            guard.max_jerk = Some(robot.drive.max_jerk);
        }
        Ok(SimRobot {
            faults_cfg: SimFaults::default(),
            fault_rng: rand::SeedableRng::seed_from_u64(0),
            stuck: None,
            top: structure.length() - cfg.top_margin,
            sim,
            seq: 0,
            guard,
            pending: None,
            moving: None,
            faults: Vec::new(),
            end: None,
        })
    }

    /// Injects `f` from now on.
    pub fn set_faults(&mut self, f: SimFaults) {
        self.faults_cfg = f;
        self.fault_rng = rand::SeedableRng::seed_from_u64(f.seed);
    }

    /// The safety cap on semicycles for this structure.
    fn max_semicycles(&self) -> usize {
        let turn_total = self.sim.cfg.turn_deg.to_radians();
        20 * ((self.sim.s.length() / 0.05).ceil() as usize + 10)
            + 4 * (turn_total.abs() / self.sim.cfg.turn_step_deg.to_radians()).ceil() as usize
    }

    /// The `hello` this robot sends: its description and its scenario's mission.
    pub fn hello(&self) -> Hello {
        let r = self.sim.robot;
        Hello {
            protocol: PROTOCOL.into(),
            robot: RobotSpec::of(&r.geometry, &r.joints, &r.rangers, &r.drive),
            mission: MissionSpec::of(self.sim.cfg, self.max_semicycles(), Some(&self.sim.nominal)),
            lengths: self.sim.commanded,
        }
    }

    /// The lengths the drive holds now.
    pub fn lengths(&self) -> [f64; 6] {
        self.sim.commanded
    }

    /// The fraction of the structure climbed by ring 2 so far.
    pub fn progress(&self) -> f64 {
        let s0 = self.sim.start_s[1];
        ((self.sim.tally.max_s[1] - s0) / (self.top - s0).max(1e-9)).clamp(0.0, 1.0)
    }

    /// Whether the controller has ended the mission.
    pub fn ended(&self) -> bool {
        self.end.is_some()
    }

    fn frame(&mut self, ack: u64) -> Frame {
        self.seq += 1;
        let f = Frame {
            seq: self.seq,
            ack,
            t: self.sim.time,
            clamps: self.sim.clamped,
            encoders: None,
            ranges: None,
            top: false,
            bottom: false,
            faults: std::mem::take(&mut self.faults),
        };
        self.guard.observe(&f);
        f
    }

    /// Handles one message from the controller; the frame that answers it, if it is a
    /// request. A message the interlock refuses is not acted on: its frame reports the
    /// fault `interlock`.
    pub fn handle(&mut self, msg: &ToRobot) -> Option<Frame> {
        if let Verdict::Refuse(why) = self.guard.check(msg) {
            self.sim.log(format!("robot refused a message: {why}"));
            self.faults.push("interlock".into());
            return msg.seq().map(|s| self.frame(s));
        }
        match msg {
            ToRobot::Welcome(_) | ToRobot::Reject(_) => None,
            ToRobot::Setpoint(sp) => {
                let sim = &mut self.sim;
                let free = match sim.clamped {
                    [true, false] => Some(Ring::Two),
                    [false, true] => Some(Ring::One),
                    _ => None,
                };
                if sp.t > sim.time {
                    sim.force_tally.setpoint(sp.t, &sp.lengths);
                    if sim.cfg.record {
                        sim.commands.push(crate::report::CommandRow {
                            time: sp.t,
                            clamped: sim.clamped,
                            lengths: sp.lengths,
                        });
                    }
                    sim.time = sp.t;
                }
                if sp.lengths != sim.commanded {
                    self.moving = free;
                }
                if sp.last || sp.via {
                    // The end of a move, or a reading point of a blended one: the truth
                    // settles there (along the straight line from where it last settled).
                    let moving = self.moving.or(free).unwrap_or(Ring::Two);
                    self.moving = None;
                    let lag = self.faults_cfg.actuator_lag;
                    let target: [f64; 6] = if lag > 0.0 {
                        let from = self.sim.commanded;
                        std::array::from_fn(|i| sp.lengths[i] - lag * (sp.lengths[i] - from[i]))
                    } else {
                        sp.lengths
                    };
                    let settled = self.sim.settle(moving, &target);
                    self.sim.force_tally.end_move();
                    // Settled twice before a report (a reading point, then a stop): the step's
                    // clearance is the smaller.
                    let before = self.pending.take().map_or(f64::INFINITY, |p| p.clearance);
                    match settled {
                        Move::Done(c) => {
                            self.pending = Some(self.sim.after_move(moving, c.min(before)))
                        }
                        Move::Collision(c) => {
                            self.pending = Some(self.sim.after_move(moving, c.min(before)));
                            self.faults.push("collision".into());
                        }
                        Move::Unplaceable => self.faults.push("unplaceable".into()),
                    }
                }
                Some(self.frame(sp.seq))
            }
            ToRobot::Clamp(c) => {
                let r = c.ring.0;
                let i = index(r);
                let fails = self.faults_cfg.clamp_fails == Some(r.number())
                    || (c.close && !self.sim.can_clamp(r));
                if c.close && fails {
                    self.faults.push("clamp_failed".into());
                } else if c.close && !self.sim.clamped[i] {
                    let clamp_error = self
                        .sim
                        .s
                        .project(&self.sim.world[i].translation.vector, self.sim.hint[i])
                        .distance;
                    let t = &mut self.sim.tally;
                    t.clamp_centring_max = t.clamp_centring_max.max(clamp_error);
                    self.sim.clamped[i] = true;
                    // The newly clamped ring's static clearance counts too.
                    self.sim.ring_clearance(r);
                    if self.sim.clamped[r.other().index()] {
                        self.sim.both_clamped(r);
                    }
                } else if !c.close {
                    self.sim.clamped[i] = false;
                }
                Some(self.frame(c.seq))
            }
            ToRobot::Sample(s) => {
                let ranges = s.ranges.map(|r| {
                    let mut d = self.sim.sense(r.0).map(|e| e.range());
                    self.corrupt(r.0, &mut d);
                    let ground = if r.0 == Ring::One && self.sim.robot.rangers.ground {
                        self.sim.sense_ground()
                    } else {
                        None
                    };
                    RingRanges { ring: r, d, ground }
                });
                let encoders = s.encoders.then(|| self.sim.read_encoders());
                let mut f = self.frame(s.seq);
                f.ranges = ranges;
                f.encoders = encoders;
                Some(f)
            }
            ToRobot::Report(r) => {
                if let Some(p) = self.pending.take() {
                    self.sim.record_step(p, r);
                }
                None
            }
            ToRobot::Event(e) => {
                self.sim.events.push(crate::report::Event {
                    time: e.t,
                    semicycle: e.semicycle,
                    message: e.message.clone(),
                });
                None
            }
            ToRobot::End(e) => {
                self.end = Some(e.clone());
                None
            }
        }
    }

    fn corrupt(&mut self, ring: Ring, d: &mut [Option<f64>; 3]) {
        use rand_distr::{Distribution, StandardNormal};
        let f = self.faults_cfg;
        if f.ranger_noise > 0.0 {
            for x in d.iter_mut().flatten() {
                let n: f64 = StandardNormal.sample(&mut self.fault_rng);
                *x += f.ranger_noise * n;
            }
        }
        if let Some((r, k)) = f.stuck_ranger {
            if r == ring.number() {
                let v = *self.stuck.get_or_insert(d[k]);
                d[k] = v;
            }
        }
    }

    /// The climb's outputs once the mission has ended (or was cut short: `reason` then
    /// says why).
    pub fn finish(mut self, otherwise: StopReason) -> ClimbRun {
        let reason = match &self.end {
            Some(e) => {
                let sim = &mut self.sim;
                sim.semicycles = e.semicycles;
                sim.tally.singular = e.singular;
                sim.tally.fallbacks = e.fallbacks;
                sim.tally.recoveries = e.recoveries;
                sim.fk_failures = e.fk_failures;
                sim.tally.max_condition = sim.tally.max_condition.max(e.max_condition);
                sim.turned = e.turned_rad;
                sim.climb_time = e.climb_time;
                StopReason::parse(&e.reason).unwrap_or(otherwise)
            }
            None => otherwise,
        };
        self.sim.finish(reason)
    }

    /// The installation pose on the wire (ring 2 in ring 1).
    pub fn start_pose(&self) -> WirePose {
        WirePose::from(&self.sim.kinematic)
    }
}
