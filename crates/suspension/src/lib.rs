//! Vibration control of a Stewart–Gough platform on a flexible cable suspension.
//!
//! A cable car (the Stewart platform's base) hangs from suspension cables and is held by
//! pretension stabilizing cables; a Gough–Stewart platform under it stabilizes the
//! receivers against the wind-driven motion of the car. The two platforms are coupled
//! through the legs: the actuator forces that hold the receivers push back on the car.
pub mod body;
pub mod cable;
pub mod dynamics;
pub mod error;
pub mod integrator;
pub mod joint_rows;
pub mod leg;
pub mod modal;
pub mod model;
pub mod motion;
pub mod state;
pub mod statics;
pub mod wind;

pub use error::SuspensionError;
pub mod build;
pub mod config;
pub mod controller;
pub mod estimate;
pub mod history;
pub mod metrics;
pub mod sensor;
pub mod sim;
pub mod spectrum;
