//! Parameters of a climb: the control algorithm's inputs and the mission.

use crate::error::ClimbError;
use crate::params::*;
use crate::robot::Drive;
use stewart_kinematics::fmt::number;

/// Which forward kinematics the planner runs on the encoder lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FkMethod {
    /// Newton–Raphson on the six leg equations ([`stewart_kinematics::fk::newton`]).
    Newton,
    /// The seed's 49-equation constraint formulation (seed eq. 4).
    Constraints,
}

/// How the next pose of the moving ring is predicted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Predictor {
    /// Seed eqs. (6)–(8) as written: the approach axis is the displacement itself.
    Paper,
    /// Centre on the sensed axis point, then advance along the axis seen between the two
    /// rings' sensed centres ([`crate::prediction::predict_along`]).
    Axis,
}

/// The velocity profile of the legs' moves (`[climb] motion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Trapezoids: the acceleration steps between 0 and `drive.max_acceleration` (its jerk
    /// is not limited; the interlock does not check it).
    Trapezoid,
    /// Jerk-limited seven-segment S-curves within `drive.max_jerk` (checked by the
    /// interlock).
    SCurve,
}

impl Motion {
    /// The name in scenarios and on the wire: `trapezoid` or `s-curve`.
    ///
    /// ```
    /// use stewart_climb::config::Motion;
    /// assert_eq!(Motion::parse(Motion::SCurve.as_str()), Some(Motion::SCurve));
    /// assert_eq!(Motion::parse("trapezoid"), Some(Motion::Trapezoid));
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            Motion::Trapezoid => "trapezoid",
            Motion::SCurve => "s-curve",
        }
    }

    /// The motion of a name of [`Motion::as_str`].
    pub fn parse(s: &str) -> Option<Motion> {
        [Motion::Trapezoid, Motion::SCurve]
            .into_iter()
            .find(|m| m.as_str() == s)
    }
}

/// Which measure step 5's singularity test uses (`[climb] singularity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Singularity {
    /// The dimensionless condition number of the 6×6 leg Jacobian
    /// ([`stewart_kinematics::conditioning`]) against [`ClimbConfig::max_condition`].
    Legs,
    /// The seed's test (step 5): the Jacobian `φ_q` of the 49 constraint equations of seed
    /// eq. (4) ([`stewart_multibody::cpr::CprModel::singularity`]): its size-independent
    /// condition number against [`ClimbConfig::max_phi_q_condition`], and a change of sign
    /// of `det φ_q` along a move (a singularity crossed between two samples).
    PhiQ,
}

impl Singularity {
    /// The scenario's name: `legs` or `phi_q`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Singularity::Legs => "legs",
            Singularity::PhiQ => "phi_q",
        }
    }

    /// The measure of a name (`legs`, `phi_q`).
    ///
    /// ```
    /// use stewart_climb::config::Singularity;
    /// assert_eq!(Singularity::parse("phi_q"), Some(Singularity::PhiQ));
    /// assert_eq!(Singularity::parse("det"), None);
    /// ```
    pub fn parse(s: &str) -> Option<Singularity> {
        match s {
            "legs" => Some(Singularity::Legs),
            "phi_q" => Some(Singularity::PhiQ),
            _ => None,
        }
    }
}

/// The step Δ of each semicycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepRule {
    /// The same Δ everywhere, m.
    Fixed(f64),
    /// Δ adapted to the curvature seen: the full `max` where the bend radius seen between
    /// the rings is at least `reference_bend_radius`, shrinking in proportion to it in
    /// tighter bends, never below `min`.
    Adaptive {
        /// Largest step, m.
        max: f64,
        /// Smallest step, m.
        min: f64,
        /// Bend radius from which the full step is taken, m.
        reference_bend_radius: f64,
    },
}

impl StepRule {
    /// The largest step the rule can take, m.
    pub fn max(&self) -> f64 {
        match self {
            StepRule::Fixed(d) => *d,
            StepRule::Adaptive { max, .. } => *max,
        }
    }

    /// The step for a seen curvature `kappa` (1/m).
    pub fn step(&self, kappa: f64) -> f64 {
        match *self {
            StepRule::Fixed(d) => d,
            StepRule::Adaptive {
                max,
                min,
                reference_bend_radius,
            } => {
                let scale = if kappa > 0.0 {
                    (1.0 / (kappa * reference_bend_radius)).min(1.0)
                } else {
                    1.0
                };
                (max * scale).max(min)
            }
        }
    }
}

/// The inputs of a climb.
#[derive(Debug, Clone, PartialEq)]
pub struct ClimbConfig {
    /// The step Δ (seed section IV-C).
    pub step: StepRule,
    /// Number of cycles to climb (seed `n_cycles`); `None`: climb to the top.
    pub n_cycles: Option<usize>,
    /// How the planner predicts the next pose.
    pub predictor: Predictor,
    /// Which forward kinematics the planner uses.
    pub fk: FkMethod,
    /// The simulator counts the top as reached (`reached_top`) when the upper ring came
    /// this close to the structure's end, m. The controller does not know it: it finds the
    /// end with its rangers ([`crate::controller`]).
    pub top_margin: f64,
    /// How the simulated robot is installed on the structure (the controller is not told).
    pub installation: Installation,
    /// The ground lies this far below the structure's first point (where ring 1 is
    /// installed), square to its first tangent, m: what the ground ranger sees
    /// ([`crate::Rangers::ground`]).
    pub ground_clearance: f64,
    /// A planned pose whose dimensionless Jacobian condition number exceeds this counts as
    /// a singular configuration and is not executed.
    pub max_condition: f64,
    /// Which measure step 5's singularity test uses; either one is checked along the whole
    /// move, every `clearance_step` of actuator travel (see [`crate::planner`]).
    pub singularity: Singularity,
    /// With [`Singularity::PhiQ`], a pose whose scaled condition number of `φ_q` exceeds
    /// this counts as singular (default
    /// [`stewart_multibody::cpr::SINGULAR_CONDITION`], 2·10⁴).
    pub max_phi_q_condition: f64,
    /// Recovery when no step of the semicycle fits ([`crate::planner::Recovery`]): on
    /// (the default), the planner re-centres, shortens the step and retracts before it
    /// stops; off, it stops at once as the seed's algorithm does.
    pub recovery: bool,
    /// Turn around the structure by this angle at the top, degrees (0 = no turn).
    pub turn_deg: f64,
    /// Largest turn of one ring in one semicycle, degrees.
    pub turn_step_deg: f64,
    /// Descend back to the bottom after the climb (and the turn).
    pub descend: bool,
    /// The velocity profile of the moves.
    pub motion: Motion,
    /// Join the steps of a semicycle into one another ([`crate::trajectory::BlendedPath`]):
    /// the next step is planned from readings taken while the legs still move, and the legs
    /// come to rest only at the end of the semicycle, before a recovery, or when the next
    /// step cannot be planned or blended.
    pub blend: bool,
    /// Clearance is checked at least every this much actuator travel along each move, m.
    pub clearance_step: f64,
    /// Keep the command vectors and the per-step records (off for sweeps and benchmarks).
    pub record: bool,
    /// Seed of the sensor, encoder and actuator noise.
    pub seed: u64,
}

impl Default for ClimbConfig {
    /// Δ adaptive from 5 cm down to 2 cm, climb to the top, axis predictor, Newton FK.
    fn default() -> Self {
        ClimbConfig {
            step: StepRule::Adaptive {
                max: 0.05,
                min: 0.02,
                reference_bend_radius: 10.0,
            },
            n_cycles: None,
            predictor: Predictor::Axis,
            fk: FkMethod::Newton,
            top_margin: 0.3,
            installation: Installation::default(),
            ground_clearance: 0.5,
            max_condition: stewart_kinematics::DEFAULT_SINGULAR_CONDITION,
            singularity: Singularity::Legs,
            max_phi_q_condition: stewart_multibody::cpr::SINGULAR_CONDITION,
            recovery: true,
            turn_deg: 0.0,
            turn_step_deg: 10.0,
            descend: false,
            motion: Motion::Trapezoid,
            blend: false,
            clearance_step: 0.01,
            record: true,
            seed: 1,
        }
    }
}

impl ClimbConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ClimbError> {
        match self.step {
            StepRule::Fixed(d) => {
                CLIMB_DELTA.check(d)?;
            }
            StepRule::Adaptive {
                max,
                min,
                reference_bend_radius,
            } => {
                CLIMB_DELTA.check(max)?;
                CLIMB_MIN_DELTA.check(min)?;
                if min > max {
                    return Err(ClimbError::param(
                        "climb.min_delta",
                        min,
                        format!("must be <= climb.delta = {}", number(max)),
                    ));
                }
                CLIMB_REFERENCE_BEND_RADIUS.check(reference_bend_radius)?;
            }
        }
        if let Some(n) = self.n_cycles {
            if n == 0 || n > MAX_CYCLES {
                return Err(ClimbError::param(
                    "climb.n_cycles",
                    n as f64,
                    format!("must be in 1..={MAX_CYCLES}"),
                ));
            }
        }
        CLIMB_TOP_MARGIN.check(self.top_margin)?;
        self.installation.validate()?;
        CLIMB_GROUND_CLEARANCE.check(self.ground_clearance)?;
        CLIMB_MAX_CONDITION.check(self.max_condition)?;
        CLIMB_MAX_PHI_Q_CONDITION.check(self.max_phi_q_condition)?;
        CLIMB_TURN_DEG.check(self.turn_deg)?;
        CLIMB_TURN_STEP_DEG.check(self.turn_step_deg)?;
        CLIMB_CLEARANCE_STEP.check(self.clearance_step)?;
        Ok(())
    }
}

/// How the rings sit on the structure when the robot is installed, each in the frame on the
/// structure's axis at its height (`z` along the axis, `x` the world `x` made square to it):
/// off the axis by `offset_m` and tilted by `tilt_deg` about the frame's `x` then `y` axis.
/// The legs take the lengths that join the two rings so placed. Zero (the default): both
/// rings centred and square, the robot's nominal installation, which is all the controller
/// is told (its first forward-kinematics guess).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Installation {
    /// `[x, y]` offsets of rings 1 and 2 from the axis, m.
    pub offset_m: [[f64; 2]; 2],
    /// `[about x, about y]` tilts of rings 1 and 2, degrees.
    pub tilt_deg: [[f64; 2]; 2],
}

impl Installation {
    /// Checks the offsets (within 0.2 m) and tilts (within 20°).
    pub fn validate(&self) -> Result<(), ClimbError> {
        const OFFSETS: [&str; 2] = ["climb.ring1_offset_m", "climb.ring2_offset_m"];
        const TILTS: [&str; 2] = ["climb.ring1_tilt_deg", "climb.ring2_tilt_deg"];
        for r in 0..2 {
            for v in self.offset_m[r] {
                CLIMB_RING_OFFSET.check_as(OFFSETS[r], v)?;
            }
            for v in self.tilt_deg[r] {
                CLIMB_RING_TILT_DEG.check_as(TILTS[r], v)?;
            }
        }
        Ok(())
    }

    /// Ring `r`'s (0: ring 1) placement in the frame on the axis.
    pub fn placement(&self, r: usize) -> nalgebra::Isometry3<f64> {
        let [x, y] = self.offset_m[r];
        let [a, b] = self.tilt_deg[r];
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(x, y, 0.0),
            nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), a.to_radians())
                * nalgebra::UnitQuaternion::from_axis_angle(
                    &nalgebra::Vector3::y_axis(),
                    b.to_radians(),
                ),
        )
    }
}

/// Most cycles a climb may be asked for (`climb.n_cycles`).
pub const MAX_CYCLES: usize = 1_000_000;

/// Most command vectors a recorded climb may be expected to keep in memory (about 100
/// bytes each with the poses recorded beside them).
pub const MAX_RECORDED_COMMANDS: f64 = 5.0e6;

/// A lower bound on the command vectors a recorded climb keeps, in its two parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordedCommands {
    /// Vectors sent while the actuators move: the rings travel the structure's length
    /// (twice when descending) no faster than `drive.max_velocity`, one vector every
    /// `1 / drive.control_rate_hz`.
    pub moving: f64,
    /// Vectors sent while the clamps swap: at least one swap per `climb.delta` climbed and
    /// per `turn_step_deg` turned, `drive.clamp_swap_s · drive.control_rate_hz` each.
    pub swapping: f64,
}

impl RecordedCommands {
    /// The estimate for a structure of `length` m.
    ///
    /// ```
    /// use stewart_climb::{config::RecordedCommands, ClimbConfig, Robot};
    /// let r = RecordedCommands::estimate(15.0, &Robot::builtin().drive, &ClimbConfig::default());
    /// // 15 m at 0.05 m/s and 50 Hz; 300 swaps of 2 s at 50 Hz.
    /// assert_eq!(r.moving, 15_000.0);
    /// assert_eq!(r.swapping, 30_000.0);
    /// ```
    pub fn estimate(length: f64, drive: &Drive, cfg: &ClimbConfig) -> RecordedCommands {
        let passes = if cfg.descend { 2.0 } else { 1.0 };
        let moving = passes * length / drive.max_velocity * drive.control_rate_hz;
        let semicycles =
            passes * length / cfg.step.max() + 2.0 * (cfg.turn_deg / cfg.turn_step_deg).abs();
        let per_swap = (drive.clamp_swap_s * drive.control_rate_hz).round();
        RecordedCommands {
            moving,
            swapping: semicycles * per_swap,
        }
    }

    /// Both parts.
    pub fn total(&self) -> f64 {
        self.moving + self.swapping
    }

    /// `Ok` within [`MAX_RECORDED_COMMANDS`], else an error naming the field that makes the
    /// size: `drive.control_rate_hz` when the moves alone are too many, else
    /// `drive.clamp_swap_s`.
    pub fn check(&self, length: f64, drive: &Drive) -> Result<(), ClimbError> {
        let total = self.total();
        if total <= MAX_RECORDED_COMMANDS {
            return Ok(());
        }
        let what = format!(
            "would record at least {total:.2e} command vectors on this {length:.0} m structure \
             (at most {MAX_RECORDED_COMMANDS:.0e})"
        );
        Err(if self.moving <= MAX_RECORDED_COMMANDS {
            ClimbError::param(
                "drive.clamp_swap_s",
                drive.clamp_swap_s,
                format!(
                    "at drive.control_rate_hz = {} {what}: shorten the swap or lower the rate",
                    stewart_kinematics::fmt::number(drive.control_rate_hz)
                ),
            )
        } else {
            ClimbError::param(
                "drive.control_rate_hz",
                drive.control_rate_hz,
                format!(
                    "with drive.max_velocity = {} m/s {what}: lower the rate or shorten the structure",
                    stewart_kinematics::fmt::number(drive.max_velocity)
                ),
            )
        })
    }
}
