//! MuJoCo (MJCF) export of 6-UPS (Stewart–Gough) platforms, and the same mechanism in the
//! project's own multibody formulation, so that the two can be checked against each other.
//!
//! * [`Model`]: a geometry with masses ([`MassModel`]), gravity and a [`Base`] (fixed, or
//!   held by [`BaseSprings`]).
//! * [`to_mjcf`]: the MJCF text: per leg a cylinder on two hinges (the universal joint)
//!   and a rod on a slide, ring 2 free, the loops closed by `equality connect`; position
//!   or force [`Actuators`] on the slides.
//! * [`Mechanism`]: the same bodies and joints as constraint equations in Euler parameters
//!   (the multibody crate, after seed eq. (4) with both parts of every actuator kept):
//!   assembly, velocities, leg and spring forces, accelerations, trajectories, and the
//!   state in MuJoCo's joint coordinates ([`JointState`]).
//! * [`reference()`]: our numbers for a seeded set of cases (inverse kinematics, seed
//!   eqs. (2)–(3); accelerations; trajectories) for an external checker.
//!
//! ```
//! use nalgebra::Isometry3;
//! use stewart_mjcf::{to_mjcf, Actuators, Mechanism, MjcfOptions, Model, Twist};
//!
//! let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
//! let xml = to_mjcf(&model, &MjcfOptions::new(Actuators::default_position(&model))).unwrap();
//! assert_eq!(xml.matches("<joint ").count(), 18);
//!
//! // Our side: ring 2 held at the home pose by the legs does not move.
//! let mech = Mechanism::new(&model).unwrap();
//! let q = mech.assemble(&model.home_pose(), &Isometry3::identity()).unwrap();
//! let v = mech.velocities(&q, &Twist::default(), &Twist::default()).unwrap();
//! let hold = mech.holding_forces(&q).unwrap();
//! assert!(mech.accelerations(&q, &v, &hold).unwrap().platform.linear.norm() < 1e-9);
//! ```

#![warn(missing_docs)]

mod error;
mod export;
mod inertia;
mod mechanism;
mod model;
mod motion;
mod mujoco_state;
pub mod names;
mod reference;
mod springs;
mod xml;

pub use error::MjcfError;
pub use export::{
    to_mjcf, Actuators, MjcfOptions, DEFAULT_SERVO_FREQUENCY_HZ, DEFAULT_TIMESTEP, EQUALITY_SOLIMP,
    KP, KV, TIMESTEP,
};
pub use inertia::{
    LegBody, MassModel, RigidInertia, ALUMINIUM_DENSITY, CLOSED_LENGTH_WITHOUT_LIMITS,
    CYLINDER_RADIUS, LEG_PART_LENGTH, RING_SECTION, ROD_RADIUS, STEEL_DENSITY,
};
pub use mechanism::{hinge_rotation, Mechanism, Twist, BASE_BODY, PLATFORM_BODY, ROWS_PER_LEG};
pub use model::{Base, LegFrame, Model, STANDARD_GRAVITY};
pub use motion::{Accelerations, RingAcceleration, Trajectory};
pub use mujoco_state::JointState;
pub use reference::{
    reference, DynamicCase, DynamicsSet, KinematicCase, PoseSeries, Reference, ReferenceOptions,
    RingAccelerationOut, TrajectoryCase, REFERENCE_FORMAT,
};
pub use springs::{BaseSprings, Spring, DEFAULT_SPRING_FREQUENCY_HZ};
