//! The reference scenario for the tests, read from the built-in scenario file.
#![allow(dead_code)]

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use stewart_kinematics::{Geometry, HexRings, LegLimits};
use stewart_suspension::body::BodyState;
use stewart_suspension::build::{build, System};
use stewart_suspension::config::Scenario;
use stewart_suspension::state::State;

/// The text of the built-in `fast-feed` scenario.
pub const FAST_FEED: &str = include_str!("../../../../scenarios/fast-feed.toml");

fn section<T: serde::de::DeserializeOwned>(t: &toml::Table, key: &str) -> T {
    t.get(key)
        .unwrap_or_else(|| panic!("missing [{key}]"))
        .clone()
        .try_into()
        .unwrap_or_else(|e| panic!("[{key}]: {e}"))
}

/// The text of `fast-feed-chain`, `fast-feed` recalibrated on moving cables.
pub const FAST_FEED_CHAIN: &str = include_str!("../../../../scenarios/fast-feed-chain.toml");

/// The text of `fast-feed-tracking`, `fast-feed` tracking a source.
pub const FAST_FEED_TRACKING: &str = include_str!("../../../../scenarios/fast-feed-tracking.toml");

/// The `fast-feed` scenario as the library sees it.
pub fn reference() -> Scenario {
    parse(FAST_FEED)
}

/// A scenario file's text as the library sees it.
pub fn parse(text: &str) -> Scenario {
    let t: toml::Table = text.parse().expect("scenario parses");
    let robot = t["robot"].as_table().unwrap();
    let rings = robot["rings"].as_table().unwrap();
    let act = robot["actuators"].as_table().unwrap();
    let f = |tab: &toml::Table, k: &str| tab[k].as_float().unwrap();
    let geometry = Geometry::hexagonal(
        &HexRings {
            base_radius: f(rings, "base_radius"),
            platform_radius: f(rings, "platform_radius"),
            base_half_angle_deg: f(rings, "base_half_angle_deg"),
            platform_half_angle_deg: f(rings, "platform_half_angle_deg"),
        },
        Some(LegLimits::new(f(act, "min_length"), f(act, "max_length")).unwrap()),
    )
    .unwrap();
    Scenario {
        geometry,
        environment: section(&t, "environment"),
        car: section(&t, "car"),
        platform: section(&t, "platform"),
        mount: section(&t, "mount"),
        legs: section(&t, "legs"),
        cables: section(&t, "cables"),
        cable_dynamics: t
            .get("cable_dynamics")
            .map(|v| v.clone().try_into().expect("[cable_dynamics]"))
            .unwrap_or_default(),
        wind: section(&t, "wind"),
        sensor: section(&t, "sensor"),
        actuator: section(&t, "actuator"),
        control: section(&t, "control"),
        simulation: section(&t, "simulation"),
        base_motion: None,
        tracking: t
            .get("tracking")
            .map(|v| v.clone().try_into().expect("[tracking]")),
    }
}

/// The reference scenario without wind, damping, drag or noise.
pub fn undamped() -> Scenario {
    let mut s = reference();
    s.environment.cable_damping_ratio = 0.0;
    s.environment.air_density = 0.0;
    s.wind.mean_speed = 0.0;
    s.wind.turbulence_intensity = 0.0;
    s
}

/// Builds a scenario.
pub fn system(s: &Scenario) -> System {
    build(s).expect("scenario builds")
}

/// A moving state near the design pose, with the platform off its home pose.
pub fn moving_state(sys: &System, rng: &mut ChaCha8Rng) -> State {
    let mut r = |s: f64| {
        Vector3::new(
            rng.random_range(-s..s),
            rng.random_range(-s..s),
            rng.random_range(-s..s),
        )
    };
    let mut car = BodyState::at_rest(&sys.design.car).displaced(&r(0.3), &r(0.03));
    let mut platform = BodyState::at_rest(&sys.design.platform).displaced(&r(0.2), &r(0.04));
    car.velocity = r(0.4);
    car.omega = r(0.05);
    platform.velocity = r(0.5);
    platform.omega = r(0.1);
    State {
        car,
        platform,
        work: 0.0,
    }
}
