//! The summary document of one run, as `stewart suspension --json` prints it and Python's
//! `stewart.suspension(...).summary` returns it: the run's [`Summary`](crate::metrics::Summary)
//! with the scenario's name and modes.

use crate::build::System;
use crate::sim::Run;
use serde_json::{json, Value};

/// Share of the car's kinetic energy from which a coupled mode counts as a cabin–cable
/// mode (below it the cables swing on their own).
pub const CABIN_MODE_SHARE: f64 = 0.05;

/// The summary document of `run` of scenario `name` on `sys`: the summary's fields,
/// `scenario`, `natural_frequencies_hz` and `modal_damping_ratios` (the quasi-static
/// model's, legs locked) and `modes` ([`modes`]).
pub fn document(name: &str, sys: &System, run: &Run) -> Value {
    let mut v = serde_json::to_value(&run.summary).unwrap_or_else(|_| json!({}));
    if let Some(map) = v.as_object_mut() {
        map.insert("scenario".into(), json!(name));
        map.insert(
            "natural_frequencies_hz".into(),
            json!(sys.modes.frequencies),
        );
        map.insert("modal_damping_ratios".into(), json!(sys.modes.damping));
        map.insert("modes".into(), modes(sys));
    }
    v
}

/// The modes of the cable model the runs use: `cable_model`, `frequencies_hz`,
/// `damping_ratios`, `cabin_share` (the car's share of each mode's kinetic energy) and
/// `lowest_cabin_mode_hz` (the lowest with at least [`CABIN_MODE_SHARE`] of it on the car).
pub fn modes(sys: &System) -> Value {
    match &sys.chains {
        None => json!({
            "cable_model": "quasi-static",
            "frequencies_hz": sys.modes.frequencies,
            "damping_ratios": sys.modes.damping,
            "cabin_share": vec![1.0; 6],
            "lowest_cabin_mode_hz": sys.modes.frequencies[0],
        }),
        Some(c) => json!({
            "cable_model": "chain",
            "nodes": sys.scenario.cable_dynamics.nodes,
            "frequencies_hz": c.modes.frequencies,
            "damping_ratios": c.modes.damping,
            "cabin_share": c.modes.cabin_share,
            "lowest_cabin_mode_hz": c.modes.lowest_cabin_mode(CABIN_MODE_SHARE).map(|m| m.0),
        }),
    }
}
