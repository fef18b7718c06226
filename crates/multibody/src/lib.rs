//! Spatial constraint formulation of multibody systems in Euler parameters, and the
//! seed's 49-equation forward kinematics of the 6-UPS climbing parallel robot.
//!
//! * [`euler`]: Euler parameters, the seed's `A = (2e0² − 1)I + 2(eeᵀ + e0ẽ)` and the
//!   `G`, `L`, `B` matrices.

pub mod euler;

mod error;

pub use error::MultibodyError;
