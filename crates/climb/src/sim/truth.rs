//! The simulator's truth: installation, actuators, encoders, rangers, clamps and the
//! clearance along every move.

use super::forces::ForceTally;
use super::score::Tally;
use crate::clearance::{leg_clearance, ring_clearance};
use crate::config::ClimbConfig;
use crate::error::ClimbError;
use crate::report::{CommandRow, Event, ForceRow, PoseRow};
use crate::rings::{world_poses, Ring};
use crate::robot::Robot;
use crate::sensor::{measure_ring, Echo};
use crate::structure::Structure;
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use stewart_kinematics::{fk, joint_angles, leg_lengths, LegLimits};

pub(super) struct Sim<'a> {
    pub(super) s: &'a Structure,
    pub(super) robot: &'a Robot,
    pub(super) cfg: &'a ClimbConfig,
    pub(super) limits: LegLimits,
    pub(super) rng: ChaCha8Rng,
    // Truth.
    pub(super) world: [Isometry3<f64>; 2],
    pub(super) hint: [f64; 2],
    pub(super) kinematic: Isometry3<f64>,
    /// The nominal installation's kinematic pose (both rings centred and square): what the
    /// controller is told.
    pub(super) nominal: Isometry3<f64>,
    /// The constraint formulation, for the `φ_q` condition number the log carries at each
    /// planned pose (recorded runs of robots it can model).
    pub(super) phi_q: Option<fk::ConstraintFk>,
    pub(super) actual: [f64; 6],
    pub(super) commanded: [f64; 6],
    pub(super) clamped: [bool; 2],
    pub(super) time: f64,
    /// When the climb up ended (before any turn or descent), s.
    pub(super) climb_time: Option<f64>,
    pub(super) start_s: [f64; 2],
    // Output.
    pub(super) tally: Tally,
    pub(super) semicycles: usize,
    pub(super) fk_failures: usize,
    pub(super) turned: [f64; 2],
    pub(super) commands: Vec<CommandRow>,
    pub(super) poses: Vec<PoseRow>,
    pub(super) events: Vec<Event>,
    pub(super) force_tally: ForceTally,
    pub(super) force_rows: Vec<ForceRow>,
}

/// How a move of the actuators ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Move {
    /// Done; the smallest ring clearance along it, m.
    Done(f64),
    /// A ring or a leg touched the surface; the smallest ring clearance, m.
    Collision(f64),
    /// The truth's forward kinematics failed on the achieved lengths: the free ring's pose
    /// is unknown to the simulator itself.
    Unplaceable,
}

pub(super) fn index(r: Ring) -> usize {
    match r {
        Ring::One => 0,
        Ring::Two => 1,
    }
}

impl<'a> Sim<'a> {
    pub(super) fn install(
        s: &'a Structure,
        robot: &'a Robot,
        cfg: &'a ClimbConfig,
    ) -> Result<Self, ClimbError> {
        let g = &robot.geometry;
        let limits = robot.limits()?;
        let h0 = g.home_pose().translation.vector.z;
        let u2 = s.param_at(h0);
        let (c1, c2) = (s.frame_at(0.0), s.frame_at(u2));
        // The nominal installation (both rings centred and square), and the actual one.
        let nominal = c1.inverse() * c2;
        let w1 = c1 * cfg.installation.placement(0);
        let w2 = c2 * cfg.installation.placement(1);
        let kinematic = w1.inverse() * w2;
        let lengths = leg_lengths(g, &kinematic);
        if !lengths.iter().all(|&l| limits.contains(l)) {
            return Err(ClimbError::Installation(format!(
                "the structure bends too much at its foot: leg lengths {lengths:.3?} leave the stroke [{}, {}]",
                limits.min, limits.max
            )));
        }
        let angles = joint_angles(g, &kinematic);
        if !robot.joints.admit(&angles) {
            return Err(ClimbError::Installation(format!(
                "the legs lean {:.1}° at the universal joints and {:.1}° at the spherical joints, beyond their ranges ({}°, {}°)",
                angles.max_universal().to_degrees(),
                angles.max_spherical().to_degrees(),
                robot.joints.universal_deg,
                robot.joints.spherical_deg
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
            nominal,
            phi_q: if cfg.record {
                fk::ConstraintFk::new(g).ok()
            } else {
                None
            },
            actual: lengths,
            commanded: lengths,
            clamped: [true, true],
            time: 0.0,
            climb_time: None,
            start_s: [0.0, s.arc_length(u2)],
            tally: Tally {
                max_s: [0.0, s.arc_length(u2)],
                max_universal: angles.max_universal(),
                max_spherical: angles.max_spherical(),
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
            force_tally: ForceTally::default(),
            force_rows: Vec::new(),
        };
        for r in [Ring::One, Ring::Two] {
            if !sim.can_clamp(r) {
                let radius = sim
                    .s
                    .project(
                        &sim.world[r.index()].translation.vector,
                        sim.hint[r.index()],
                    )
                    .radius;
                return Err(ClimbError::Installation(format!(
                    "ring {} cannot clamp the structure: its radius there is {radius:.4} m, the pads close down to {} m",
                    r.number(),
                    robot.ring.clamp_min_radius
                )));
            }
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

    pub(super) fn log(&mut self, message: String) {
        self.events.push(Event {
            time: self.time,
            semicycle: self.semicycles,
            message,
        });
    }

    pub(super) fn ring_clearance(&mut self, r: Ring) -> f64 {
        let i = index(r);
        let (c, u) = ring_clearance(self.s, &self.world[i], &self.robot.ring, self.hint[i]);
        self.hint[i] = u;
        self.tally.min_clearance = self.tally.min_clearance.min(c);
        c
    }

    /// Whether ring `r`'s pads reach the structure where the ring is (the smooth surface's
    /// radius at its centre is at least the pads' smallest radius).
    pub(super) fn can_clamp(&self, r: Ring) -> bool {
        let i = r.index();
        let p = self
            .s
            .project(&self.world[i].translation.vector, self.hint[i]);
        // Nothing to clamp past the structure's end (the pads act in the ring's plane).
        p.radius >= self.robot.ring.clamp_min_radius && p.u <= self.s.centerline().param_end()
    }

    pub(super) fn arc(&self, r: Ring) -> f64 {
        self.s.arc_length(self.hint[index(r)])
    }

    pub(super) fn read_encoders(&mut self) -> [f64; 6] {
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

    /// The ground ranger under ring 1: the distance down ring 1's axis to the ground (the
    /// plane `ground_clearance` below the structure's first point, square to its first
    /// tangent), with the rangers' noise, resolution, blind zone and dropouts.
    pub(super) fn sense_ground(&mut self) -> Option<f64> {
        let r = &self.robot.rangers;
        let foot = self.s.frame_at(0.0);
        let normal = foot.rotation * nalgebra::Vector3::z();
        let plane = foot.translation.vector - normal * self.cfg.ground_clearance;
        let ring = &self.world[0];
        let down = -(ring.rotation * nalgebra::Vector3::z());
        let cos = down.dot(&-normal);
        let d = (cos >= 0.5).then(|| (ring.translation.vector - plane).dot(&normal) / cos);
        crate::sensor::reading(d, r, r.ground_max_range, &mut self.rng).range()
    }

    pub(super) fn sense(&mut self, r: Ring) -> [Echo; 3] {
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

    /// Truth: the actuators have followed a move from the last settled lengths to `target`
    /// (a straight line in actuator space, the path of a synchronized move) while `moving`
    /// was free.
    pub(super) fn settle(&mut self, moving: Ring, target: &[f64; 6]) -> Move {
        let d = self.robot.drive;
        if !target.iter().all(|&l| self.limits.contains(l)) {
            self.tally.stroke_violations += 1;
        }
        let travel = (0..6)
            .map(|i| (target[i] - self.commanded[i]).abs())
            .fold(0.0, f64::max);
        let travel = if travel.is_nan() { 0.0 } else { travel };
        let clamped = moving.other();
        let (ci, mi) = (index(clamped), index(moving));
        let n = ((travel / self.cfg.clearance_step).ceil() as usize).max(1);
        let from = self.commanded;
        let mut collided = false;
        let mut step_clearance = f64::INFINITY;
        let mut beyond_joint_range = false;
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
            let Some(pose) = true_pose(&self.robot.geometry, &lengths, &self.kinematic) else {
                return Move::Unplaceable;
            };
            self.kinematic = pose;
            let angles = joint_angles(&self.robot.geometry, &self.kinematic);
            self.tally.max_universal = self.tally.max_universal.max(angles.max_universal());
            self.tally.max_spherical = self.tally.max_spherical.max(angles.max_spherical());
            beyond_joint_range |= !self.robot.joints.admit(&angles);
            let (w1, w2) = world_poses(clamped, &self.world[ci], &self.kinematic);
            self.world = [w1, w2];
            self.holding(clamped);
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
                collided = true;
                break;
            }
        }
        if beyond_joint_range {
            self.tally.joint_limit_violations += 1;
        }
        self.commanded = *target;
        if collided {
            Move::Collision(step_clearance)
        } else {
            Move::Done(step_clearance)
        }
    }
}

/// The truth's forward kinematics: the exact pose of the achieved lengths, from the
/// previous pose (the motion is continuous, so this is the assembly mode the robot is in).
/// `None` when even the looser solve fails: the simulator cannot place the free ring.
fn true_pose(
    g: &stewart_kinematics::Geometry,
    lengths: &[f64; 6],
    previous: &Isometry3<f64>,
) -> Option<Isometry3<f64>> {
    let opts = fk::NewtonOptions {
        tolerance: 1e-13,
        max_iterations: 50,
    };
    match fk::newton(g, lengths, previous, &opts) {
        Ok(s) => Some(s.pose),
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
        .ok()
        .map(|s| s.pose),
    }
}
