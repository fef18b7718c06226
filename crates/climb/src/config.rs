//! Parameters of a climb: the control algorithm's inputs and the mission.

use crate::error::{in_range, positive, ClimbError};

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
    /// The climb ends when the upper ring is this close to the structure's top, m.
    pub top_margin: f64,
    /// A planned pose whose dimensionless Jacobian condition number exceeds this counts as
    /// a singular configuration and is not executed.
    pub max_condition: f64,
    /// Turn around the structure by this angle at the top, degrees (0 = no turn).
    pub turn_deg: f64,
    /// Largest turn of one ring in one semicycle, degrees.
    pub turn_step_deg: f64,
    /// Descend back to the bottom after the climb (and the turn).
    pub descend: bool,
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
            max_condition: stewart_kinematics::DEFAULT_SINGULAR_CONDITION,
            turn_deg: 0.0,
            turn_step_deg: 10.0,
            descend: false,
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
                in_range("climb.delta", d, 1e-3, 1.0)?;
            }
            StepRule::Adaptive {
                max,
                min,
                reference_bend_radius,
            } => {
                in_range("climb.delta", max, 1e-3, 1.0)?;
                in_range("climb.min_delta", min, 1e-3, max)?;
                positive("climb.reference_bend_radius", reference_bend_radius)?;
            }
        }
        if self.n_cycles == Some(0) {
            return Err(ClimbError::param("climb.n_cycles", 0.0, "must be >= 1"));
        }
        in_range("climb.top_margin", self.top_margin, 0.0, 100.0)?;
        in_range("climb.max_condition", self.max_condition, 1.0, 1e12)?;
        in_range("climb.turn_deg", self.turn_deg, -3600.0, 3600.0)?;
        in_range("climb.turn_step_deg", self.turn_step_deg, 0.1, 45.0)?;
        in_range("climb.clearance_step", self.clearance_step, 1e-4, 0.5)?;
        Ok(())
    }
}
