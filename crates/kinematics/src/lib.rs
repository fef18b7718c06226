//! Kinematics of Stewart–Gough (6-UPS) parallel robots.
//!
//! The robot has two rings linked by six linear actuators: ring 1 carries the universal
//! joints `a_i`, ring 2 the spherical joints `b_i`. A pose of ring 2 in the frame of ring 1
//! is a position `t` and a rotation `R`; the leg vectors and lengths are (seed eqs. 2–3)
//!
//! ```text
//! r_ABi = t + R b_i − a_i,     C_i = |r_ABi|,     i = 1..6
//! ```
//!
//! * [`Geometry`]: the joint layout and actuator limits, validated on construction.
//! * [`leg_vectors`], [`leg_lengths`]: inverse kinematics; [`joint_angles`]: how far the
//!   legs lean from the rings at the joints.
//! * [`jacobian`], [`conditioning`]: the 6×6 leg Jacobian and singularity measures.
//! * [`fk::newton`]: fast forward kinematics by Newton–Raphson on SO(3).
//! * [`fk::constraints`]: the seed's formulation, Newton–Raphson on 49 constraint
//!   equations in Euler parameters over 7 bodies (seed eq. 4).
//! * [`assembly`]: every real assembly mode of given leg lengths.
//!
//! ```
//! use stewart_kinematics::{builtin_cpr, fk, leg_lengths};
//!
//! let robot = builtin_cpr();
//! let pose = stewart_kinematics::pose::from_xyz_rpy_deg([0.01, -0.02, 0.62, 2.0, -1.0, 3.0]);
//! let lengths = leg_lengths(&robot, &pose);
//! let sol = fk::newton(&robot, &lengths, &robot.home_pose(), &fk::NewtonOptions::default()).unwrap();
//! assert!((sol.pose.translation.vector - pose.translation.vector).norm() < 1e-10);
//! assert!(sol.residual <= 1e-12);
//! ```

#![warn(missing_docs)]

pub mod assembly;
mod builtin;
pub mod fk;
pub mod fmt;
mod geometry;
mod ik;
mod jacobian;
pub mod param;
pub mod pose;
pub mod reach;
pub mod rows;
pub mod sample;
pub mod statics;
pub mod workspace;

pub use builtin::{builtin_cpr, CPR_LEG_RADIUS, CPR_MAX_JOINT_ANGLE_DEG};
pub use geometry::{DesignLimits, Geometry, GeometryError, HexRings, LegLimits, MAX_SIZE};
pub use ik::{joint_angles, leg_lengths, leg_vectors, within_limits, JointAngles};
pub use jacobian::{
    condition_number, conditioning, is_near_singular, jacobian, Conditioning,
    DEFAULT_SINGULAR_CONDITION,
};
pub use nalgebra::{Isometry3, Matrix6, UnitQuaternion, Vector3, Vector6};
