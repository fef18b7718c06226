//! The built-in reference over its full 600 s with every controller (a long sweep: run
//! with `cargo test -p stewart-suspension --release -- --ignored`).

mod common;

use stewart_suspension::config::ControllerKind;
use stewart_suspension::sim::{simulate, RunOptions};

#[test]
#[ignore = "600 s of simulated time per controller; run in release"]
fn fast_feed_reaches_its_targets() {
    let sys = common::system(&common::reference());
    let run = |c| {
        let opts = RunOptions {
            controller: c,
            duration: 600.0,
            seed: 1,
            settle: 0.0,
        };
        simulate(&sys, &opts, &mut |_| {}).unwrap().summary
    };
    let none = run(ControllerKind::None);
    let pd = run(ControllerKind::Pd);
    let predict = run(ControllerKind::PdPredict);
    let kalman = run(ControllerKind::Kalman);
    for s in [&none, &pd, &predict, &kalman] {
        println!(
            "{:<10} car peak {:.3} m {:.2} deg | receivers rms {:.3} mm {:.4} deg | min tension {:.0} N, stroke {:.3} m, energy {:.1e}",
            s.controller,
            s.base.peak_position_m,
            s.base.peak_orientation_deg,
            s.platform.rms_position_error_m * 1e3,
            s.platform.rms_orientation_error_deg,
            s.min_cable_tension_n,
            s.max_leg_stroke_used_m,
            s.energy_drift_relative.unwrap_or(f64::NAN)
        );
        assert_eq!(s.slack_events, 0, "{}: a cable went slack", s.controller);
        assert!(s.min_cable_tension_n > 0.0);
        assert!(
            s.energy_drift_relative.unwrap() < 1e-6,
            "{}: energy balance {:?}",
            s.controller,
            s.energy_drift_relative
        );
        assert_eq!(s.force_saturation_steps, 0, "{}", s.controller);
    }
    // The reference wind moves the uncontrolled car about 0.5 m and 3 degrees at peak.
    assert!(
        (0.4..=0.6).contains(&none.base.peak_position_m),
        "{}",
        none.base.peak_position_m
    );
    assert!(
        (2.5..=3.5).contains(&none.base.peak_orientation_deg),
        "{}",
        none.base.peak_orientation_deg
    );
    assert!(none.max_constraint_drift_m < 1e-9);
    // The paper's controller meets the specification; prediction helps; ours is better.
    assert!(predict.meets_spec, "{:?}", predict.platform);
    assert!(predict.platform.rms_position_error_m < pd.platform.rms_position_error_m);
    assert!(predict.platform.rms_orientation_error_deg < pd.platform.rms_orientation_error_deg);
    assert!(kalman.platform.rms_position_error_m < predict.platform.rms_position_error_m);
    assert!(kalman.platform.rms_orientation_error_deg < predict.platform.rms_orientation_error_deg);
    let stroke = sys.scenario.geometry.limits().unwrap();
    assert!(kalman.max_leg_stroke_used_m < 0.5 * stroke.stroke());
}
