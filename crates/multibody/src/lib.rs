//! Spatial constraint formulation of multibody systems in Euler parameters, and the
//! seed's 49-equation forward kinematics of the 6-UPS climbing parallel robot.
//!
//! * [`euler`]: Euler parameters, the seed's `A = (2e0² − 1)I + 2(eeᵀ + e0ẽ)` and the
//!   `G`, `L`, `B` matrices.
//! * [`Body`], [`Marker`], [`Joint`], [`System`]: bodies with coordinates
//!   `q_k = [x, y, z, e0, e1, e2, e3]`, joints as constraint equations, and the stacked
//!   `φ(q)`, `φ_q` and `γ`.
//! * [`position`]: Newton–Raphson position analysis of a [`System`].
//! * [`dynamics`], [`integrate`]: forward dynamics with Lagrange multipliers, Baumgarte
//!   stabilization, RK4 with coordinate projection, energies and momenta.
//! * [`cpr`]: the seed's 49-equation forward kinematics of the 6-UPS robot (eq. (4)),
//!   solved by block elimination, with singularity measures of `φ_q`.

pub mod cpr;
pub mod dynamics;
pub mod euler;
pub mod integrate;
pub mod position;
pub mod primitives;

mod body;
mod error;
mod joint;
mod marker;
mod system;

pub use body::{Body, BodyRef, BodyState, COORDS_PER_BODY};
pub use error::MultibodyError;
pub use joint::{Joint, MAX_JOINT_EQUATIONS};
pub use marker::Marker;
pub use system::System;
