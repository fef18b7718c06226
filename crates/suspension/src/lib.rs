//! Vibration control of a Stewart–Gough platform on a flexible cable suspension.
//!
//! A cable car (the Stewart platform's base) hangs from suspension cables and is held by
//! pretension stabilizing cables; a Gough–Stewart platform under it stabilizes the
//! receivers against the wind-driven motion of the car. The two platforms are coupled
//! through the legs: the actuator forces that hold the receivers push back on the car.
//!
//! * [`config`]: the scenario's sections, each checked through the declared ranges of
//!   [`params`]; [`build::build`] turns a scenario into a [`model::Model`] with its cables
//!   cut, its design equilibrium and its modes.
//! * [`dynamics`]: forward dynamics of the 14 bodies (car, platform, six cylinders and
//!   rods in Euler parameters, seed eq. 4 joints) with the legs block-eliminated
//!   ([`leg`]); [`integrator`]: RK4 with projection; [`statics`], [`modal`].
//! * [`cable`] (elastic catenaries, [`catenary`], cut by [`cable_design`]), [`wind`], [`sensor`], [`estimate`], [`controller`]: the environment, the
//!   sensing and the controllers `none`, `pd`, `pd-predict`, `kalman`.
//! * [`cable_chain`]: a cable with mass that moves (lumped masses, tension-only
//!   Kelvin–Voigt segments, drag); [`chain_coupling`] hangs the car from one per cable
//!   (`[cable_dynamics] model = "chain"`), with the coupled statics and modes.
//! * [`sim::simulate`]: a run with its [`metrics::Summary`] and time series.
//!
//! ```
//! use stewart_kinematics::{Geometry, HexRings, LegLimits};
//! use stewart_suspension::build::build;
//! use stewart_suspension::config::{ControllerKind, Scenario};
//! use stewart_suspension::sim::{simulate, RunOptions};
//!
//! // The built-in reference scenario, its sections read with serde.
//! let t: toml::Table = include_str!("../../../scenarios/fast-feed.toml").parse().unwrap();
//! let get = |k: &str| t[k].clone();
//! let rings = HexRings { base_radius: 3.0, platform_radius: 1.6,
//!                        base_half_angle_deg: 10.0, platform_half_angle_deg: 10.0 };
//! let scenario = Scenario {
//!     geometry: Geometry::hexagonal(&rings, Some(LegLimits::new(2.3, 4.1).unwrap())).unwrap(),
//!     environment: get("environment").try_into().unwrap(),
//!     car: get("car").try_into().unwrap(),
//!     platform: get("platform").try_into().unwrap(),
//!     mount: get("mount").try_into().unwrap(),
//!     legs: get("legs").try_into().unwrap(),
//!     cables: get("cables").try_into().unwrap(),
//!     cable_dynamics: Default::default(),
//!     wind: get("wind").try_into().unwrap(),
//!     sensor: get("sensor").try_into().unwrap(),
//!     actuator: get("actuator").try_into().unwrap(),
//!     control: get("control").try_into().unwrap(),
//!     simulation: get("simulation").try_into().unwrap(),
//!     base_motion: None,
//!     tracking: None,
//! };
//! let system = build(&scenario).unwrap();
//! let f1 = system.modes.frequencies[0];
//! assert!((0.1..=0.3).contains(&f1), "lowest natural frequency {f1} Hz");
//! let opts = RunOptions { controller: ControllerKind::Fused, duration: 1.0, seed: 1, settle: 0.0 };
//! let run = simulate(&system, &opts, &mut |_| {}).unwrap();
//! assert!(run.summary.meets_spec);
//! assert_eq!(run.summary.slack_events, 0);
//! ```
#![warn(missing_docs)]

pub mod body;
pub mod cable;
pub mod cable_chain;
pub mod catenary;
pub mod chain_coupling;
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
pub mod cable_design;
pub mod config;
pub mod controller;
pub mod estimate;
pub mod fusion;
pub mod history;
pub mod metrics;
pub mod monitor;
/// The scenario's declared parameters: each numeric value with its unit and range.
///
/// ```
/// use stewart_suspension::params;
/// let e = params::WIND_MEAN_SPEED.check(-3.0).unwrap_err();
/// assert_eq!(e.to_string(), "wind.mean_speed = -3 must be a finite number in [0, 100] m/s");
/// ```
pub mod params;
pub mod sensor;
pub mod sim;
pub mod spectrum;
pub mod stability;
pub mod summary;
pub mod tracking;
pub mod view;
