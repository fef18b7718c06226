//! The kinematics control algorithm of the seed (section IV-E, steps 1–6), on the robot's
//! side: it sees only encoder lengths and ranger readings, never the structure.
//!
//! Per semicycle, with one ring clamped (its frame is the planner's reference):
//! 1. encoders → forward kinematics → pose of the free ring;
//! 2. rangers → correction function (eq. 5) → deviation of the structure's centre;
//! 3. prediction (eqs. 6–8) → next planned pose;
//! 4. inverse kinematics (eqs. 2–3) → leg lengths;
//! 5. the path planner sends them ([`crate::trajectory`]); repeat from 1 until
//!    `L_max − max(C_i) ≤ Δ` (extension) or `min(C_i) − L_min ≤ Δ` (retraction), or the
//!    next pose would leave the stroke, exceed a joint's angular range or be near-singular;
//! 6. swap the clamps and start again with the other ring.

use crate::config::{ClimbConfig, FkMethod, Predictor};
use crate::correction::{correct, Correction, CorrectionMethod};
use crate::prediction::{predict, predict_along};
use crate::rings::{free_pose, kinematic_pose, Ring};
use crate::robot::{JointLimits, Rangers};
use crate::sensor::Echo;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use stewart_kinematics::{conditioning, fk, joint_angles, leg_lengths, Geometry, LegLimits};

/// A step the planner wants executed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedStep {
    /// Leg lengths to command, m.
    pub lengths: [f64; 6],
    /// The planned kinematic pose (ring 2 in ring 1).
    pub kinematic: Isometry3<f64>,
    /// The predicted pose of the moving ring in the clamped ring's frame (seed eqs. 6–8,
    /// the turn included): `kinematic` seen from the clamped ring.
    pub predicted: Isometry3<f64>,
    /// The step Δ used, m.
    pub delta: f64,
    /// The correction it is based on.
    pub correction: Correction,
    /// Dimensionless condition number of the leg Jacobian at the planned pose.
    pub condition: f64,
}

/// Why the planner refuses to step further in this semicycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// The next pose would take a leg out of its stroke.
    Stroke,
    /// The next pose would lean a leg beyond its joints' range.
    JointLimit,
    /// The next pose is near-singular.
    Singular,
    /// The prediction is undefined (eq. 7 degenerate).
    Degenerate,
}

/// The planner's answer for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
// A plan is returned once per step and consumed at once; boxing the step would only add
// an allocation.
#[allow(clippy::large_enum_variant)]
pub enum Plan {
    /// Execute this step.
    Step(PlannedStep),
    /// End the semicycle.
    Refuse(Refusal),
}

/// The robot-side state of the control algorithm.
#[derive(Debug, Clone)]
pub struct Planner<'a> {
    g: &'a Geometry,
    rangers: &'a Rangers,
    cfg: &'a ClimbConfig,
    limits: LegLimits,
    joints: JointLimits,
    clamped: Ring,
    clamped_centre: Vector3<f64>,
    radius: [Option<f64>; 2],
    last_kinematic: Isometry3<f64>,
    constraint_fk: Option<fk::ConstraintFk>,
    /// Forward-kinematics failures so far.
    pub fk_failures: usize,
}

impl<'a> Planner<'a> {
    /// A planner for robot `g` (with its stroke and joint ranges), starting from a known
    /// kinematic pose (the installation pose, also the first FK guess). Fails only if the
    /// constraint formulation is asked for and cannot model the geometry.
    pub fn new(
        g: &'a Geometry,
        limits: LegLimits,
        joints: JointLimits,
        rangers: &'a Rangers,
        cfg: &'a ClimbConfig,
        start: Isometry3<f64>,
    ) -> Result<Self, fk::FkError> {
        let constraint_fk = match cfg.fk {
            FkMethod::Constraints => Some(fk::ConstraintFk::new(g)?),
            FkMethod::Newton => None,
        };
        Ok(Planner {
            g,
            rangers,
            cfg,
            limits,
            joints,
            clamped: Ring::One,
            clamped_centre: Vector3::zeros(),
            radius: [None, None],
            last_kinematic: start,
            constraint_fk,
            fk_failures: 0,
        })
    }

    /// Step 1 and 6: `moving` is released, the other ring is clamped and becomes the
    /// reference. Its own rangers locate the structure's centre in its plane.
    pub fn begin_semicycle(&mut self, moving: Ring, clamped_echoes: &[Echo; 3]) -> Correction {
        self.clamped = moving.other();
        let c = self.correct(self.clamped, clamped_echoes);
        self.clamped_centre = Vector3::new(c.deviation.x, c.deviation.y, 0.0);
        c
    }

    /// The ring clamped now.
    pub fn clamped(&self) -> Ring {
        self.clamped
    }

    /// The last structure radius measured by `ring` with three echoes, m.
    pub fn radius(&self, ring: Ring) -> Option<f64> {
        self.radius[ring_index(ring)]
    }

    /// The correction function for `ring`, with that ring's last three-echo radius for the
    /// fallbacks (each ring keeps its own: the rings are a stroke apart and a trunk's radius
    /// changes along it). The ring's own radius is used first; the other ring's when it has none.
    fn correct(&mut self, ring: Ring, echoes: &[Echo; 3]) -> Correction {
        let i = ring_index(ring);
        let known = self.radius[i].or(self.radius[1 - i]);
        let c = correct(echoes, self.rangers, known);
        if c.method == CorrectionMethod::ThreePoints {
            self.radius[i] = c.radius;
        }
        c
    }

    /// Step 1: forward kinematics of the encoder lengths, warm-started from the last planned
    /// pose. On failure the last planned pose is kept (and the failure counted): `Err` carries
    /// it so the caller can log the failure.
    pub fn estimate(&mut self, encoders: &[f64; 6]) -> Result<Isometry3<f64>, Isometry3<f64>> {
        let opts = fk::NewtonOptions {
            tolerance: 1e-12,
            max_iterations: 50,
        };
        let solved = match &self.constraint_fk {
            None => fk::newton(self.g, encoders, &self.last_kinematic, &opts),
            Some(model) => model.solve(encoders, &self.last_kinematic, &opts),
        };
        match solved {
            Ok(s) => Ok(s.pose),
            Err(_) => {
                self.fk_failures += 1;
                Err(self.last_kinematic)
            }
        }
    }

    /// Steps 2–4 for the free ring at the estimated kinematic pose `estimate`, given its
    /// rangers' readings: the next leg lengths, or a refusal.
    ///
    /// `direction` is +1 to climb, −1 to descend, 0 to turn in place; `turn` (rad) rotates
    /// the free ring about its own axis on top of the prediction.
    pub fn plan(
        &mut self,
        estimate: &Isometry3<f64>,
        echoes: &[Echo; 3],
        direction: f64,
        turn: f64,
    ) -> Plan {
        let moving = self.clamped.other();
        let q = free_pose(self.clamped, estimate);
        let correction = self.correct(moving, echoes);
        let dev = correction.deviation;
        // Sensed axis points of both rings in the reference frame; the approach axis runs
        // from the lower ring's to the upper ring's.
        let free_centre = q * nalgebra::Point3::new(dev.x, dev.y, 0.0);
        let chord = match moving {
            Ring::Two => free_centre.coords - self.clamped_centre,
            Ring::One => self.clamped_centre - free_centre.coords,
        };
        let separation = chord.norm();
        let approach = chord / separation;
        // Curvature seen: the angle between the axis through both centres and the clamped
        // ring's own axis, over half their separation.
        let kappa = approach.z.clamp(-1.0, 1.0).acos() / (0.5 * separation).max(1e-3);
        let delta = self.cfg.step.step(kappa);
        let signed = delta * direction;
        let predicted = match self.cfg.predictor {
            Predictor::Paper if direction != 0.0 => predict(&q, dev, signed),
            _ => predict_along(&q, dev, &approach, signed),
        };
        let Some(mut next) = predicted else {
            return Plan::Refuse(Refusal::Degenerate);
        };
        if turn != 0.0 {
            next.rotation *= UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn);
        }
        let kinematic = kinematic_pose(self.clamped, &next);
        let lengths = leg_lengths(self.g, &kinematic);
        if !lengths.iter().all(|&l| self.limits.contains(l)) {
            return Plan::Refuse(Refusal::Stroke);
        }
        if !self.joints.admit(&joint_angles(self.g, &kinematic)) {
            return Plan::Refuse(Refusal::JointLimit);
        }
        let condition = conditioning(self.g, &kinematic).condition_number;
        if condition.is_nan() || condition > self.cfg.max_condition {
            return Plan::Refuse(Refusal::Singular);
        }
        self.last_kinematic = kinematic;
        Plan::Step(PlannedStep {
            lengths,
            kinematic,
            predicted: next,
            delta,
            correction,
            condition,
        })
    }

    /// Step 5's stopping rule after a step to `lengths` with step `delta`: the seed's
    /// `L_max − max(C_i) ≤ Δ` when the legs extend (ring 2 climbing, ring 1 descending),
    /// `min(C_i) − L_min ≤ Δ` when they retract.
    pub fn semicycle_done(&self, lengths: &[f64; 6], delta: f64, direction: f64) -> bool {
        let moving = self.clamped.other();
        let extending = (moving == Ring::Two) == (direction > 0.0);
        if extending {
            self.limits.max - lengths.iter().cloned().fold(f64::MIN, f64::max) <= delta
        } else {
            lengths.iter().cloned().fold(f64::MAX, f64::min) - self.limits.min <= delta
        }
    }
}

fn ring_index(r: Ring) -> usize {
    match r {
        Ring::One => 0,
        Ring::Two => 1,
    }
}
