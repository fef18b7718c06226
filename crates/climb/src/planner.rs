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
//!
//! **The singularity test of step 5 along the move.** The legs follow a straight line in
//! actuator space from the lengths of the estimated pose to the planned ones (the
//! synchronized move of [`crate::trajectory`]). The planner samples that line every
//! `clearance_step` of the longest leg's travel (1 cm by default, as the simulator checks
//! clearance; about five samples for a 5 cm step), solves the forward kinematics of each
//! sample (Newton, warm-started from the previous sample) and evaluates there, as
//! [`MoveMeasures`], both the leg Jacobian's dimensionless condition number and the
//! seed's measures of `φ_q` (eq. 4): its size-independent condition number and
//! `det φ_q`. With `singularity = "legs"` the test is the leg condition number against
//! `max_condition` and a change of sign of the leg Jacobian's determinant between two
//! samples; with `singularity = "phi_q"` it is the `φ_q` condition number against
//! `max_phi_q_condition` and, between every two samples, a change of sign of `det φ_q`
//! (a singularity crossed between samples cannot hide: the determinant is continuous
//! along the move and vanishes exactly on the singular set). A sample whose forward
//! kinematics fails is counted singular with either measure.
//!
//! **Recovery** ([`Recovery`]): when not a single step of a semicycle fits (stroke, joint
//! range, singularity), the controller asks the planner, in this order, to re-centre
//! the free ring on its sensed axis without advancing, to shorten the step (halving Δ down
//! to [`RECOVERY_MIN_DELTA`]) and to retract (move the free ring halfway, then all the way,
//! toward its mid-stroke pose relative to the clamped ring), executing the first action
//! that fits and planning again from the new readings ([`crate::controller`]).

use crate::config::{ClimbConfig, FkMethod, Predictor, Singularity};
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
    /// Both singularity measures along the move ([`MoveMeasures`]).
    pub measures: MoveMeasures,
    /// The recovery action this step is, or `None` for a step of the algorithm.
    pub recovery: Option<Recovery>,
}

/// Smallest step the recovery's shortening tries, m: halving Δ stops here (5 mm, a tenth
/// of the default Δ and five encoder-noise-free ranger resolutions).
pub const RECOVERY_MIN_DELTA: f64 = 0.005;

/// A recovery action, tried when no step of a semicycle fits (in the order of
/// [`Recovery::ladder`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Recovery {
    /// Move the free ring onto its sensed axis point (the correction of eq. 5 alone),
    /// keeping its orientation and its place along the structure: a small move that
    /// takes fresh readings from a centred ring.
    Recentre,
    /// A step of the algorithm with this shorter Δ, m.
    Shorten(f64),
    /// Move the free ring, re-centred, this fraction of the way (translation and rotation)
    /// toward its mid-stroke pose relative to the clamped ring (the geometry's home pose:
    /// coaxial, parallel, every leg at mid-stroke).
    Retract(f64),
}

impl Recovery {
    /// The order in which the actions are tried: re-centre; shorten to Δ/2, Δ/4, ...
    /// down to [`RECOVERY_MIN_DELTA`]; retract halfway, then all the way.
    pub fn ladder(delta: f64) -> Vec<Recovery> {
        let mut v = vec![Recovery::Recentre];
        let mut d = 0.5 * delta;
        while d >= RECOVERY_MIN_DELTA - 1e-12 {
            v.push(Recovery::Shorten(d));
            d *= 0.5;
        }
        v.push(Recovery::Retract(0.5));
        v.push(Recovery::Retract(1.0));
        v
    }

    /// The name in the files: `recentre`, `shorten`, `retract`.
    pub fn name(&self) -> &'static str {
        match self {
            Recovery::Recentre => "recentre",
            Recovery::Shorten(_) => "shorten",
            Recovery::Retract(_) => "retract",
        }
    }

    /// The name of the files' `s` (`recentre`, `shorten` or `retract`), `None` for any
    /// other text.
    pub fn parse_name(s: &str) -> Option<&'static str> {
        ["recentre", "shorten", "retract"]
            .into_iter()
            .find(|n| *n == s)
    }
}

/// Step 5's singularity measures along one move, at the planned pose and at every sample
/// of the straight line in actuator space that leads there (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveMeasures {
    /// Largest dimensionless condition number of the leg Jacobian.
    pub legs_condition: f64,
    /// Largest scaled condition number of `φ_q` (seed eq. 4,
    /// [`stewart_multibody::cpr::SingularityMeasure::scaled_condition_number`]) along the
    /// move, computed only when it is the test ([`Singularity::PhiQ`]); NaN otherwise (see
    /// [`phi_q_condition_at`] for the value at one pose).
    pub phi_q_condition: f64,
    /// `det φ_q` of smallest magnitude (with its sign); NaN when not computed.
    pub phi_q_det: f64,
    /// `det φ_q` changed sign between two samples (or from the start of the move).
    pub det_sign_change: bool,
    /// The leg Jacobian's determinant changed sign between two samples (or from the start
    /// of the move).
    pub legs_det_sign_change: bool,
    /// The forward kinematics of a sample failed.
    pub fk_failed: bool,
    /// Samples taken, the planned pose included.
    pub samples: usize,
}

impl MoveMeasures {
    /// Whether the move counts as singular under `measure` with the thresholds of `cfg`.
    pub fn is_singular(&self, measure: Singularity, cfg: &ClimbConfig) -> bool {
        if self.fk_failed {
            return true;
        }
        match measure {
            Singularity::Legs => {
                self.legs_det_sign_change
                    || self.legs_condition.is_nan()
                    || self.legs_condition > cfg.max_condition
            }
            Singularity::PhiQ => {
                self.det_sign_change
                    || self.phi_q_condition.is_nan()
                    || self.phi_q_condition > cfg.max_phi_q_condition
            }
        }
    }
}

/// Where the first pass's worst value of the tested measure must stay, as a fraction of its
/// threshold, for the move not to be sampled again ten times more densely.
///
/// Near a singularity both condition numbers grow as `C/d`, `d` the distance to it. A
/// straight move passing at `d_min = C/T` (the threshold `T` just reached) has its samples
/// `h` apart at `√(d_min² + s²)` from the singularity; both neighbours of the closest point
/// stay below `T/4` only if `h ≥ 2√15 d_min ≈ 7.7 d_min`. For the built-in robot, `T` is
/// reached about 0.2° of yaw from its singularity, about 1 mm of leg travel: the 1 cm
/// samples can step over it, the 1 mm samples of the second pass cannot.
pub const REFINE_FRACTION: f64 = 0.25;

/// The scaled condition number of `φ_q` (seed eq. 4) at the kinematic pose `kinematic`
/// (ring 2 in ring 1): infinite where the constraint model cannot place the bodies.
///
/// ```
/// use stewart_climb::planner::phi_q_condition_at;
/// use stewart_kinematics::{builtin_cpr, fk::ConstraintFk};
/// let g = builtin_cpr();
/// let c = phi_q_condition_at(&ConstraintFk::new(&g).unwrap(), &g.home_pose());
/// assert!(c > 1.0 && c < 1e3);
/// ```
pub fn phi_q_condition_at(model: &fk::ConstraintFk, kinematic: &Isometry3<f64>) -> f64 {
    let m = model.model();
    m.initial_q(kinematic)
        .map_or(f64::INFINITY, |q| m.scaled_condition_number(&q))
}

/// The measures of the move from the pose `from` (whose leg lengths the legs hold) to the
/// pose `to` with lengths `to_lengths`, sampled every `step` of the longest leg's travel
/// (at least once, at `to`). `model`: the constraint formulation for the `φ_q` measures
/// (`None`: only the legs'). `test`: the measure step 5 tests and its threshold; the `φ_q`
/// condition number (an SVD of a 49×49 matrix) is evaluated at every sample when it is the
/// test, else not at all ([`phi_q_condition_at`] gives it at one pose); `det φ_q` and the
/// legs' measures are always taken at every sample (microseconds). When the tested measure exceeds [`REFINE_FRACTION`] of its
/// threshold anywhere, the move is sampled again every `step / 10`.
///
/// ```
/// use stewart_climb::{config::Singularity, planner::measure_move};
/// use stewart_kinematics::{builtin_cpr, fk::ConstraintFk, leg_lengths, pose::from_xyz_rpy_deg};
/// let g = builtin_cpr();
/// let model = ConstraintFk::new(&g).unwrap();
/// let from = g.home_pose();
/// let to = from_xyz_rpy_deg([0.0, 0.0, from.translation.vector.z + 0.05, 0.0, 0.0, 0.0]);
/// let m = measure_move(&g, Some(&model), &from, &to, &leg_lengths(&g, &to), 0.01, (Singularity::PhiQ, 2e4));
/// assert_eq!(m.samples, 5);
/// assert!(!m.det_sign_change && m.legs_condition < 10.0 && m.phi_q_condition < 1e3);
/// ```
pub fn measure_move(
    g: &Geometry,
    model: Option<&fk::ConstraintFk>,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    to_lengths: &[f64; 6],
    step: f64,
    test: (Singularity, f64),
) -> MoveMeasures {
    let first = sample_move(g, model, from, to, to_lengths, step, test.0);
    let worst = match test.0 {
        Singularity::Legs => first.legs_condition,
        Singularity::PhiQ => first.phi_q_condition,
    };
    if worst > REFINE_FRACTION * test.1 && worst.is_finite() {
        sample_move(g, model, from, to, to_lengths, 0.1 * step, test.0)
    } else {
        first
    }
}

fn sample_move(
    g: &Geometry,
    model: Option<&fk::ConstraintFk>,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    to_lengths: &[f64; 6],
    step: f64,
    measure: Singularity,
) -> MoveMeasures {
    let phi_q_everywhere = measure == Singularity::PhiQ;
    let start = leg_lengths(g, from);
    let travel = (0..6)
        .map(|i| (to_lengths[i] - start[i]).abs())
        .fold(0.0, f64::max);
    let n = if travel.is_finite() {
        ((travel / step).ceil() as usize).clamp(1, 100_000)
    } else {
        1
    };
    let det_at = |p: &Isometry3<f64>| -> f64 {
        model.map_or(f64::NAN, |m| {
            m.model()
                .initial_q(p)
                .map_or(0.0, |q| m.model().determinant(&q))
        })
    };
    let cond_at =
        |p: &Isometry3<f64>| -> f64 { model.map_or(f64::NAN, |m| phi_q_condition_at(m, p)) };
    let opts = fk::NewtonOptions {
        tolerance: 1e-10,
        max_iterations: 30,
    };
    let mut m = MoveMeasures {
        legs_condition: 0.0,
        phi_q_condition: if model.is_some() && phi_q_everywhere {
            0.0
        } else {
            f64::NAN
        },
        phi_q_det: f64::NAN,
        det_sign_change: false,
        legs_det_sign_change: false,
        fk_failed: false,
        samples: 0,
    };
    let mut previous_det = det_at(from);
    let mut previous_legs_det = conditioning(g, from).determinant;
    let mut pose = *from;
    for j in 1..=n {
        if j == n {
            pose = *to;
        } else {
            let f = j as f64 / n as f64;
            let lengths: [f64; 6] =
                std::array::from_fn(|i| start[i] + (to_lengths[i] - start[i]) * f);
            match fk::newton(g, &lengths, &pose, &opts) {
                Ok(s) => pose = s.pose,
                Err(_) => {
                    m.fk_failed = true;
                    continue;
                }
            }
        }
        m.samples += 1;
        let c = conditioning(g, &pose);
        m.legs_condition = if c.condition_number.is_nan() {
            f64::INFINITY
        } else {
            m.legs_condition.max(c.condition_number)
        };
        if !same_sign(c.determinant, previous_legs_det) {
            m.legs_det_sign_change = true;
        }
        previous_legs_det = c.determinant;
        if model.is_some() {
            let det = det_at(&pose);
            if !same_sign(det, previous_det) {
                m.det_sign_change = true;
            }
            previous_det = det;
            if m.phi_q_det.is_nan() || det.abs() < m.phi_q_det.abs() {
                m.phi_q_det = det;
            }
            if phi_q_everywhere {
                let c = cond_at(&pose);
                m.phi_q_condition = if c.is_nan() {
                    f64::INFINITY
                } else {
                    m.phi_q_condition.max(c)
                };
            }
        }
    }
    m
}

/// Whether `a` and `b` are both non-zero with the same sign (`false` for a zero or a NaN).
fn same_sign(a: f64, b: f64) -> bool {
    (a > 0.0 && b > 0.0) || (a < 0.0 && b < 0.0)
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

/// The planner's answer for one step (built and consumed once per step: not boxed, which
/// would only add an allocation).
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// The constraint formulation for the `φ_q` measures of step 5.
    phi_q: Option<fk::ConstraintFk>,
    /// Forward-kinematics failures so far.
    pub fk_failures: usize,
}

impl<'a> Planner<'a> {
    /// The planner of a controller's setup (the robot the hello described, the climb's
    /// settings, the first FK guess): [`Planner::new`] with the setup's fields.
    pub fn for_setup(setup: &'a crate::protocol::ControllerSetup) -> Result<Self, fk::FkError> {
        Planner::new(
            &setup.geometry,
            setup.limits,
            setup.joints,
            &setup.rangers,
            &setup.config,
            setup.start,
        )
    }

    /// A planner for robot `g` (with its stroke and joint ranges), starting from a known
    /// kinematic pose (the installation pose, also the first FK guess). Fails only if the
    /// constraint formulation is asked for (`fk = "constraints"` or
    /// `singularity = "phi_q"`) and cannot model the geometry; otherwise, when it cannot,
    /// the `φ_q` measures are left out (NaN).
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
        let phi_q = match cfg.singularity {
            Singularity::PhiQ => Some(fk::ConstraintFk::new(g)?),
            Singularity::Legs => fk::ConstraintFk::new(g).ok(),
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
            phi_q,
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

    /// The forward kinematics of `encoders` as [`Planner::estimate`] solves it, without
    /// counting a failure (`None`): the pose a report shows, not one a plan starts from.
    pub fn pose_of(&self, encoders: &[f64; 6]) -> Option<Isometry3<f64>> {
        let opts = fk::NewtonOptions {
            tolerance: 1e-12,
            max_iterations: 50,
        };
        match &self.constraint_fk {
            None => fk::newton(self.g, encoders, &self.last_kinematic, &opts),
            Some(model) => model.solve(encoders, &self.last_kinematic, &opts),
        }
        .ok()
        .map(|s| s.pose)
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
        self.plan_action(estimate, echoes, direction, turn, None)
    }

    /// A recovery action (see [`Recovery`]) from the estimated kinematic pose `estimate`
    /// and the free ring's readings `echoes`, checked as a step of the algorithm is
    /// (stroke, joint range, singularity along the move): the step, or why it does not fit.
    pub fn recover(
        &mut self,
        estimate: &Isometry3<f64>,
        echoes: &[Echo; 3],
        direction: f64,
        action: Recovery,
    ) -> Plan {
        self.plan_action(estimate, echoes, direction, 0.0, Some(action))
    }

    /// Steps 2–4, as a step of the algorithm (`action = None`) or as a recovery action.
    fn plan_action(
        &mut self,
        estimate: &Isometry3<f64>,
        echoes: &[Echo; 3],
        direction: f64,
        turn: f64,
        action: Option<Recovery>,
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
        let rule_delta = self.cfg.step.step(kappa);
        let delta = match action {
            None => rule_delta,
            Some(Recovery::Shorten(d)) => d.min(rule_delta),
            Some(_) => 0.0,
        };
        let signed = delta * direction;
        let centred = || {
            let mut c = q;
            c.translation.vector += q.rotation * Vector3::new(dev.x, dev.y, 0.0);
            c
        };
        let predicted = match action {
            Some(Recovery::Recentre) => Some(centred()),
            Some(Recovery::Retract(f)) => {
                let home = free_pose(self.clamped, &self.g.home_pose());
                let c = centred();
                let t = c.translation.vector.lerp(&home.translation.vector, f);
                let r = c.rotation.slerp(&home.rotation, f);
                Some(Isometry3::from_parts(t.into(), r))
            }
            None | Some(Recovery::Shorten(_)) => match self.cfg.predictor {
                Predictor::Paper if direction != 0.0 => predict(&q, dev, signed),
                _ => predict_along(&q, dev, &approach, signed),
            },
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
        let measure = self.cfg.singularity;
        // The φ_q condition number costs an SVD of a 49×49 matrix (about 150 µs): along
        // the whole move when it is the test, never here with the legs' test, where it is
        // only logged (the log computes it at the planned pose, `phi_q_condition_at`).
        // The determinant (a few µs) is followed along the move when recording.
        let model = match measure {
            Singularity::Legs if !self.cfg.record => None,
            _ => self.phi_q.as_ref(),
        };
        let measures = measure_move(
            self.g,
            model,
            estimate,
            &kinematic,
            &lengths,
            self.cfg.clearance_step,
            (
                measure,
                match measure {
                    Singularity::Legs => self.cfg.max_condition,
                    Singularity::PhiQ => self.cfg.max_phi_q_condition,
                },
            ),
        );
        if measures.is_singular(measure, self.cfg) {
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
            measures,
            recovery: action,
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
