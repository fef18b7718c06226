//! The climbing parallel robot (CPR) of the first seed paper: a 6-UPS Stewart–Gough
//! platform whose two rings clamp alternately around a long structure (a palm trunk, a
//! pipe) and climb it, guided only by its actuator encoders and six ultrasonic rangers.

pub mod error;
pub mod structure;

pub use error::ClimbError;
