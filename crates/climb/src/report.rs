//! What a climb produces: the summary (the contract's keys), the command vectors, the
//! per-step poses and the event log.

use crate::correction::CorrectionMethod;
use crate::rings::Ring;
use nalgebra::Isometry3;
use serde_json::{json, Value};

/// Why a climb ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The upper ring reached the top (within the top margin).
    ReachedTop,
    /// Back at the bottom after descending.
    ReachedBottom,
    /// The requested number of cycles was done.
    CyclesDone,
    /// A ring or a leg touched the surface.
    Collision,
    /// No step fitted within the actuator stroke in a whole semicycle.
    StrokeLimit,
    /// No step kept the joints within their angular range in a whole semicycle.
    JointLimit,
    /// Every step planned in a semicycle was near-singular.
    Singular,
    /// The forward kinematics failed repeatedly.
    FkFailure,
    /// The rangers saw nothing for several steps in a row.
    LostStructure,
    /// The safety cap on the number of semicycles was reached.
    MaxSemicycles,
    /// The controller refused to send a message its interlock forbids.
    Interlock,
    /// The robot stopped answering (no frame within the timeout, the connection lost).
    LostRobot,
    /// A clamp did not close or open when commanded.
    ClampFailure,
    /// The operator aborted the mission.
    Aborted,
    /// The operator held the robot (both clamps closed) and the mission ended there.
    Held,
}

impl StopReason {
    /// The snake_case name used in `summary.json`.
    pub fn as_str(&self) -> &'static str {
        match self {
            StopReason::ReachedTop => "reached_top",
            StopReason::ReachedBottom => "reached_bottom",
            StopReason::CyclesDone => "cycles_done",
            StopReason::Collision => "collision",
            StopReason::StrokeLimit => "stroke_limit",
            StopReason::JointLimit => "joint_limit",
            StopReason::Singular => "singular",
            StopReason::FkFailure => "fk_failure",
            StopReason::LostStructure => "lost_structure",
            StopReason::MaxSemicycles => "max_semicycles",
            StopReason::Interlock => "interlock",
            StopReason::LostRobot => "lost_robot",
            StopReason::ClampFailure => "clamp_failure",
            StopReason::Aborted => "aborted",
            StopReason::Held => "held",
        }
    }

    /// Whether the mission reached its goal: the top (a climb only), the bottom again (a
    /// climb with its descent) or its number of cycles. Every other reason is a mission
    /// that stopped short, whatever the robot's state.
    ///
    /// ```
    /// use stewart_climb::StopReason;
    /// assert!(StopReason::ReachedTop.is_goal());
    /// assert!(!StopReason::Collision.is_goal());
    /// assert!(!StopReason::Held.is_goal());
    /// ```
    pub fn is_goal(&self) -> bool {
        matches!(
            self,
            StopReason::ReachedTop | StopReason::ReachedBottom | StopReason::CyclesDone
        )
    }

    /// Every reason, in declaration order.
    pub const ALL: [StopReason; 15] = [
        StopReason::ReachedTop,
        StopReason::ReachedBottom,
        StopReason::CyclesDone,
        StopReason::Collision,
        StopReason::StrokeLimit,
        StopReason::JointLimit,
        StopReason::Singular,
        StopReason::FkFailure,
        StopReason::LostStructure,
        StopReason::MaxSemicycles,
        StopReason::Interlock,
        StopReason::LostRobot,
        StopReason::ClampFailure,
        StopReason::Aborted,
        StopReason::Held,
    ];

    /// The reason of a `summary.json` name.
    ///
    /// ```
    /// use stewart_climb::StopReason;
    /// assert_eq!(StopReason::parse("lost_robot"), Some(StopReason::LostRobot));
    /// ```
    pub fn parse(s: &str) -> Option<StopReason> {
        StopReason::ALL.into_iter().find(|r| r.as_str() == s)
    }

    /// Whether the climb ended as planned.
    pub fn is_success(&self) -> bool {
        matches!(
            self,
            StopReason::ReachedTop | StopReason::ReachedBottom | StopReason::CyclesDone
        )
    }
}

/// The figures of a climb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Whether the upper ring reached the top.
    pub reached_top: bool,
    /// Arc length of the structure's centreline, m.
    pub structure_length_m: f64,
    /// How far the upper ring advanced along the centreline, m.
    pub climbed_length_m: f64,
    /// Complete cycles (two semicycles each).
    pub cycles: usize,
    /// Semicycles (one ring moved while the other was clamped).
    pub semicycles: usize,
    /// Duration from the actuator limits and clamp times, s.
    pub duration_s: f64,
    /// `climbed_length_m` per minute of the climb up (a turn or descent after it excluded).
    pub mean_speed_m_per_min: f64,
    /// Largest distance of a ring's centre from the true axis after a step, m.
    pub max_centering_error_m: f64,
    /// RMS of that distance over all steps, m.
    pub rms_centering_error_m: f64,
    /// Smallest clearance between a ring's inner face and the surface along the whole
    /// motion, m (to the bark's outer envelope).
    pub min_clearance_m: f64,
    /// Commanded or achieved actuator lengths outside the limits.
    pub stroke_violations: usize,
    /// Planned poses refused as near-singular.
    pub singular_configurations: usize,
    /// Recovery steps executed (re-centre, shorten, retract: [`crate::planner::Recovery`]).
    pub recoveries: usize,
    /// Forward-kinematics failures on encoder readings.
    pub fk_failures: usize,
    /// Worst dimensionless Jacobian condition number of the executed poses.
    pub max_condition_number: f64,
    /// Why the climb ended.
    pub stop_reason: StopReason,
    /// Steps executed.
    pub steps: usize,
    /// Smallest clearance between an actuator body and the surface, m.
    pub min_leg_clearance_m: f64,
    /// Largest angle between a ring's axis and the structure's tangent after a step, degrees.
    pub max_tilt_deg: f64,
    /// Largest centring error of a ring when it clamped, m.
    pub max_clamp_centering_error_m: f64,
    /// Ranger readings without an echo.
    pub lost_echoes: usize,
    /// Corrections made with fewer than three echoes (or none at all).
    pub correction_fallbacks: usize,
    /// Angle turned around the structure, degrees.
    pub turned_deg: f64,
    /// How far the lower ring descended at the end, m.
    pub descended_length_m: f64,
    /// Smallest bend radius of the structure, m.
    pub structure_min_bend_radius_m: f64,
    /// Largest angle of a leg from ring 1's normal at its universal joint along the whole
    /// motion, degrees.
    pub max_universal_joint_angle_deg: f64,
    /// Largest angle of a leg from ring 2's normal at its spherical joint, degrees.
    pub max_spherical_joint_angle_deg: f64,
    /// Moves along which a joint left its angular range.
    pub joint_limit_violations: usize,
    /// What the actuators and the clamps must deliver ([`crate::statics`]).
    pub sizing: Sizing,
}

impl Summary {
    /// The summary as the JSON object of `summary.json`: the contract's keys, then the
    /// extra figures and the sizing table.
    ///
    /// ```
    /// use stewart_climb::{climb, ClimbConfig, Robot, structure::Structure};
    /// let pipe = Structure::straight(2.0, 0.2).unwrap();
    /// let run = climb(&pipe, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    /// let v = run.summary.to_json();
    /// assert_eq!(v["stop_reason"], "reached_top");
    /// assert_eq!(v["sizing"]["legs"].as_array().unwrap().len(), 6);
    /// ```
    pub fn to_json(&self) -> Value {
        json!({
            "reached_top": self.reached_top,
            "structure_length_m": self.structure_length_m,
            "climbed_length_m": self.climbed_length_m,
            "cycles": self.cycles,
            "semicycles": self.semicycles,
            "duration_s": self.duration_s,
            "mean_speed_m_per_min": self.mean_speed_m_per_min,
            "max_centering_error_m": self.max_centering_error_m,
            "rms_centering_error_m": self.rms_centering_error_m,
            "min_clearance_m": self.min_clearance_m,
            "stroke_violations": self.stroke_violations,
            "singular_configurations": self.singular_configurations,
            "fk_failures": self.fk_failures,
            "max_condition_number": self.max_condition_number,
            "stop_reason": self.stop_reason.as_str(),
            "steps": self.steps,
            "min_leg_clearance_m": self.min_leg_clearance_m,
            "max_tilt_deg": self.max_tilt_deg,
            "max_clamp_centering_error_m": self.max_clamp_centering_error_m,
            "lost_echoes": self.lost_echoes,
            "correction_fallbacks": self.correction_fallbacks,
            "turned_deg": self.turned_deg,
            "descended_length_m": self.descended_length_m,
            "structure_min_bend_radius_m": self.structure_min_bend_radius_m,
            "max_universal_joint_angle_deg": self.max_universal_joint_angle_deg,
            "max_spherical_joint_angle_deg": self.max_spherical_joint_angle_deg,
            "joint_limit_violations": self.joint_limit_violations,
            "recoveries": self.recoveries,
            "max_leg_force_n": self.sizing.peak_leg_force_n(),
            "max_clamp_normal_force_n": self.sizing.peak_clamp_normal_force_n,
            "sizing": self.sizing.to_json(),
        })
    }
}

/// The requirements of one actuator over a climb.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegSizing {
    /// Largest axial force, tension or compression, N.
    pub peak_force_n: f64,
    /// Largest tension, N (0 if never in tension).
    pub peak_tension_n: f64,
    /// Largest compression, N (0 if never in compression).
    pub peak_compression_n: f64,
    /// Largest commanded speed, m/s.
    pub peak_speed_m_per_s: f64,
    /// Largest mechanical power: per move, the largest force along it times the largest
    /// speed along it (an upper bound of the instantaneous power), W.
    pub peak_power_w: f64,
}

/// The actuator and clamp sizing table of a climb.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sizing {
    /// One entry per actuator.
    pub legs: [LegSizing; 6],
    /// Largest total normal force a clamp's pads must press with so that friction holds
    /// the robot, N.
    pub peak_clamp_normal_force_n: f64,
    /// Largest leg force while both rings were clamped (held load plus fit-up), N.
    pub peak_both_clamped_force_n: f64,
    /// The whole robot's weight, N.
    pub robot_weight_n: f64,
    /// The friction coefficient the clamp force assumes.
    pub clamp_friction: f64,
}

impl Sizing {
    /// The sizing table: per actuator its peak force, speed and power; the clamps' force.
    pub fn to_json(&self) -> Value {
        let z = self;
        let legs: Vec<Value> = z
            .legs
            .iter()
            .enumerate()
            .map(|(i, l)| {
                json!({
                    "leg": i + 1,
                    "peak_force_n": l.peak_force_n,
                    "peak_tension_n": l.peak_tension_n,
                    "peak_compression_n": l.peak_compression_n,
                    "peak_speed_m_per_s": l.peak_speed_m_per_s,
                    "peak_power_w": l.peak_power_w,
                })
            })
            .collect();
        json!({
            "legs": legs,
            "peak_leg_force_n": z.peak_leg_force_n(),
            "peak_leg_speed_m_per_s": z.legs.iter().map(|l| l.peak_speed_m_per_s).fold(0.0, f64::max),
            "peak_leg_power_w": z.legs.iter().map(|l| l.peak_power_w).fold(0.0, f64::max),
            "peak_clamp_normal_force_n": z.peak_clamp_normal_force_n,
            "peak_both_clamped_force_n": z.peak_both_clamped_force_n,
            "robot_weight_n": z.robot_weight_n,
            "clamp_friction": z.clamp_friction,
        })
    }

    /// The largest force of any leg, N.
    pub fn peak_leg_force_n(&self) -> f64 {
        self.legs.iter().map(|l| l.peak_force_n).fold(0.0, f64::max)
    }
}

/// When a row of the force log was taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForcePhase {
    /// At the end of a step: the other ring clamped, this one held by the legs.
    Holding(Ring),
    /// Just after this ring clamped, the other one still clamped.
    BothClamped(Ring),
}

/// The forces after a step or at a clamping ([`crate::statics`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceRow {
    /// Time, s.
    pub time: f64,
    /// Semicycle number.
    pub semicycle: usize,
    /// When it was taken.
    pub phase: ForcePhase,
    /// The six leg forces, N, tension positive.
    pub legs: [f64; 6],
    /// The normal force the clamped ring's pads need (holding rows; the larger of the two
    /// rings' needs when both are clamped), N.
    pub clamp_normal_n: f64,
}

/// One command vector for the multiaxis control card.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandRow {
    /// Time, s.
    pub time: f64,
    /// Clamp states of ring 1 and ring 2 (`true` = clamped).
    pub clamped: [bool; 2],
    /// The six actuator length commands, m.
    pub lengths: [f64; 6],
}

/// The state after one executed step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseRow {
    /// Time at the end of the step, s.
    pub time: f64,
    /// Semicycle number (1-based).
    pub semicycle: usize,
    /// Step number within the semicycle (1-based).
    pub step: usize,
    /// The ring that moved.
    pub moving: Ring,
    /// True world pose of ring 1.
    pub ring1: Isometry3<f64>,
    /// True world pose of ring 2.
    pub ring2: Isometry3<f64>,
    /// The planner's estimate of the moving ring's world pose (encoders and forward
    /// kinematics, placed on the true clamped ring).
    pub estimate: Isometry3<f64>,
    /// Arc-length position of ring 1's nearest axis point, m.
    pub ring1_s: f64,
    /// Arc-length position of ring 2's nearest axis point, m.
    pub ring2_s: f64,
    /// Distance of the moving ring's centre from the true axis, m.
    pub centering_error: f64,
    /// Smallest ring clearance along the step's motion, m.
    pub clearance: f64,
    /// The commanded leg lengths of the step, m.
    pub commanded: [f64; 6],
    /// The step Δ used, m.
    pub delta: f64,
    /// How the correction was obtained.
    pub correction: CorrectionMethod,
    /// The last readings of ring 1's rangers (`d1..d3`) and ring 2's (`d4..d6`) when the
    /// step was planned: the moving ring's just before it, the clamped ring's at the start
    /// of the semicycle, m (`None`: no echo, or not reported).
    pub ranges: [Option<f64>; 6],
    /// The deviation `(Δx, Δy)` the correction found in the moving ring's frame (seed
    /// eq. 5), m.
    pub deviation: [f64; 2],
    /// The structure's radius the correction saw, m.
    pub radius: Option<f64>,
    /// Largest dimensionless condition number of the leg Jacobian along the step's move
    /// (step 5, [`crate::planner::MoveMeasures`]; NaN: not reported).
    pub legs_condition: f64,
    /// Largest scaled condition number of `φ_q` (seed eq. 4) along the move with
    /// `singularity = "phi_q"`, at the planned pose with `"legs"` (`None`: not computed).
    pub phi_q_condition: Option<f64>,
    /// `det φ_q` of smallest magnitude along the move (`None`: not computed).
    pub phi_q_det: Option<f64>,
    /// The recovery action the step was (`recentre`, `shorten`, `retract`), `None` for a
    /// step of the algorithm.
    pub recovery: Option<&'static str>,
    /// The controller's phase when it planned the step (`None`: not reported).
    pub phase: Option<crate::controller::Phase>,
    /// The encoder lengths the step was planned from, m (`None`: not reported).
    pub encoders: Option<[f64; 6]>,
    /// The predicted pose of the moving ring in the clamped ring's frame (seed eqs. 6–8,
    /// the turn included; `None`: not reported).
    pub predicted: Option<Isometry3<f64>>,
    /// The turn added to the prediction, rad (`None`: not reported).
    pub turn: Option<f64>,
}

impl PoseRow {
    /// The true world pose of the ring that moved.
    pub fn moving_truth(&self) -> &Isometry3<f64> {
        match self.moving {
            Ring::One => &self.ring1,
            Ring::Two => &self.ring2,
        }
    }

    /// The estimate's error against the truth: the distance between the estimated and the
    /// true centre of the moving ring (m) and the angle between their frames (degrees).
    pub fn estimate_error(&self) -> (f64, f64) {
        pose_error(&self.estimate, self.moving_truth())
    }

    /// The predicted pose in the world: the prediction (seed eqs. 6–8, in the clamped ring's
    /// frame) placed on the clamped ring's true pose; `None` when not reported.
    pub fn predicted_world(&self) -> Option<Isometry3<f64>> {
        let clamped = match self.moving {
            Ring::One => &self.ring2,
            Ring::Two => &self.ring1,
        };
        self.predicted.map(|p| clamped * p)
    }

    /// The sensed points of the six rangers (ring 1's `0..3`, ring 2's `3..6`) in their
    /// ring's plane, m: `(ρ − d_k)(cos θ_k, sin θ_k)` of each logged range (seed Fig. 4),
    /// `None` without an echo.
    pub fn sensed_points(
        &self,
        rangers: &crate::robot::Rangers,
    ) -> [Option<nalgebra::Vector2<f64>>; 6] {
        std::array::from_fn(|i| {
            self.ranges[i].map(|d| crate::correction::sensed_point(rangers, i % 3, d))
        })
    }

    /// The prediction's error against the pose reached, as [`PoseRow::estimate_error`];
    /// `None` when the prediction was not reported.
    pub fn prediction_error(&self) -> Option<(f64, f64)> {
        self.predicted_world()
            .map(|p| pose_error(&p, self.moving_truth()))
    }
}

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation).to_degrees(),
    )
}

/// The controller's phase of each command vector: that of the step the vector belongs to
/// or leads to (the first step ending at or after it; after the last step, the last
/// step's), `None` when the steps did not report their phase. `commands` and `poses` in
/// time order, as a climb records them.
pub fn command_phases(
    commands: &[CommandRow],
    poses: &[PoseRow],
) -> Vec<Option<crate::controller::Phase>> {
    let mut next = 0;
    commands
        .iter()
        .map(|c| {
            while next < poses.len() && poses[next].time < c.time {
                next += 1;
            }
            poses.get(next).or(poses.last()).and_then(|p| p.phase)
        })
        .collect()
}

/// Something the log should say.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Time, s.
    pub time: f64,
    /// Semicycle number.
    pub semicycle: usize,
    /// What happened.
    pub message: String,
}

/// Everything a climb produces.
#[derive(Debug, Clone, PartialEq)]
pub struct ClimbRun {
    /// The figures.
    pub summary: Summary,
    /// Command vectors at the control rate (empty unless recording).
    pub commands: Vec<CommandRow>,
    /// One row per executed step (empty unless recording).
    pub poses: Vec<PoseRow>,
    /// The forces after every step and at every clamping (empty unless recording).
    pub forces: Vec<ForceRow>,
    /// The log.
    pub events: Vec<Event>,
}
