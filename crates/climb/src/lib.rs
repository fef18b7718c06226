//! The climbing parallel robot (CPR) of the first seed paper: a 6-UPS Stewart–Gough
//! platform whose two rings clamp alternately around a long structure (a palm trunk, a
//! pipe) and climb it, guided only by its actuator encoders and six ultrasonic rangers.
//!
//! * [`structure`]: the truth, tubes around smooth centrelines (pipes, elbows, helices,
//!   palms, polylines) with surface queries;
//! * [`sensor`]: the ultrasonic rangers; [`correction`]: seed eq. (5);
//!   [`prediction`]: seed eqs. (6)–(8); [`replay`]: both re-run from a climb's log;
//! * [`planner`]: the kinematics control algorithm (steps 1–6) on the robot's side;
//!   [`trajectory`]: the actuator path planner;
//! * [`climb`]: the simulator that holds the truth, runs the planner and scores the climb;
//!   [`sweep`]: many random palms in parallel; [`envelope`]: the diameters, bend radii
//!   and leans the robot climbs, by bisection;
//! * [`statics`]: leg forces against gravity, clamp forces, internal forces when both rings
//!   are clamped.
//!
//! ```
//! use stewart_climb::{climb, ClimbConfig, Robot, structure::{PalmParams, Structure}};
//! let palm = Structure::palm(&PalmParams { height: 3.0, ..PalmParams::default() }).unwrap();
//! let run = climb(&palm, &Robot::builtin(), &ClimbConfig::default()).unwrap();
//! assert!(run.summary.reached_top && run.summary.min_clearance_m > 0.0);
//! ```

#![warn(missing_docs)]

pub mod clearance;
pub mod config;
pub mod controller;
pub mod correction;
pub mod envelope;
pub mod error;
pub mod interlock;
pub mod params;
pub mod planner;
pub mod prediction;
pub mod protocol;
pub mod replay;
pub mod report;
pub mod rings;
pub mod robot;
pub mod sensor;
mod sim;
pub mod statics;
pub mod structure;
pub mod sweep;
pub mod trajectory;

pub use config::{ClimbConfig, FkMethod, Predictor, StepRule};
pub use error::ClimbError;
pub use report::{
    command_phases, ClimbRun, CommandRow, Event, ForcePhase, ForceRow, LegSizing, PoseRow, Sizing,
    StopReason, Summary,
};
pub use robot::{Drive, Encoders, JointLimits, Rangers, RingBody, Robot};
pub use sim::{climb, climb_with_progress, SimFaults, SimRobot};
