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
//!
//! ```
//! use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
//! use stewart_multibody::cpr::{hexagonal_layout, CprModel, CprOptions, SINGULAR_CONDITION};
//!
//! let (base, platform) = hexagonal_layout(0.30, 0.25, 0.2, 0.2);
//! let robot = CprModel::new(&base, &platform).unwrap();
//! // Leg lengths of a pose, seed eqs. (2)–(3).
//! let pose = Isometry3::from_parts(Translation3::new(0.02, 0.0, 0.52),
//!     UnitQuaternion::from_euler_angles(0.0, 0.05, 0.1));
//! let lengths: [f64; 6] = std::array::from_fn(|i|
//!     (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm());
//! // Forward kinematics on the 49 equations of seed eq. (4).
//! let sol = robot.solve(&lengths, &Isometry3::translation(0.0, 0.0, 0.5),
//!     &CprOptions::default()).unwrap();
//! assert!(sol.length_residual <= 1e-12);
//! assert!(robot.phi(&sol.q, &lengths).amax() <= 1e-13);
//! assert!(!robot.singularity(&sol.q).is_near_singular(SINGULAR_CONDITION));
//! ```

#![warn(missing_docs)]

pub mod cpr;
pub mod dynamics;
pub mod euler;
pub mod fmt;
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
