//! Bad scenario values give errors that name the field and the value.

mod common;

use stewart_suspension::build::build;
use stewart_suspension::cable::CableKind;
use stewart_suspension::SuspensionError;

fn message(s: &stewart_suspension::config::Scenario) -> String {
    build(s).expect_err("must be rejected").to_string()
}

#[test]
fn out_of_range_values_name_their_field() {
    let mut s = common::reference();
    s.wind.mean_speed = -3.0;
    assert_eq!(
        message(&s),
        "wind.mean_speed = -3 must be a finite number in [0, 100] m/s"
    );
    let mut s = common::reference();
    s.car.mass = f64::NAN;
    assert!(message(&s).starts_with("car.mass = NaN"));
    let mut s = common::reference();
    s.cables[3].ea = 0.0;
    assert!(
        message(&s).starts_with("cables[3].ea = 0"),
        "{}",
        message(&s)
    );
    let mut s = common::reference();
    s.sensor.rate_hz = 1000.0;
    assert!(message(&s).contains("sensor.rate_hz = 1000 must not exceed control.rate_hz"));
    let mut s = common::reference();
    s.control.prediction_window = 1;
    assert!(message(&s).starts_with("control.prediction_window = 1"));
    let mut s = common::reference();
    s.environment.cable_damping_ratio = 1.5;
    assert!(message(&s).starts_with("environment.cable_damping_ratio = 1.5"));
}

#[test]
fn impossible_layouts_are_explained() {
    let mut s = common::reference();
    s.cables.retain(|c| c.kind == CableKind::Stabilizing);
    let e = build(&s).unwrap_err();
    assert!(matches!(e, SuspensionError::Layout { .. }));
    assert!(
        e.to_string().contains("at least 6 suspension cables"),
        "{e}"
    );
    // Towers below the car: the suspension cables would have to push.
    let mut s = common::reference();
    for c in &mut s.cables {
        if c.kind == CableKind::Suspension {
            c.anchor[2] = 10.0;
        }
    }
    let e = build(&s).unwrap_err().to_string();
    assert!(e.contains("a cable can only pull"), "{e}");
    let mut s = common::reference();
    s.cables[0].pretension = Some(1e5);
    assert!(message(&s).contains("must be left out for a suspension cable"));
}

#[test]
fn runs_that_would_allocate_too_much_name_their_field() {
    use stewart_suspension::config::ControllerKind;
    use stewart_suspension::sim::{simulate, RunOptions};
    let run = |s: &stewart_suspension::config::Scenario, duration: f64| {
        let mut s = s.clone();
        s.control.controller = ControllerKind::PdPredict;
        s.sensor.imu = None;
        s.sensor.tracker = None;
        let sys = build(&s).expect("builds");
        let opts = RunOptions {
            controller: ControllerKind::PdPredict,
            duration,
            seed: 1,
            settle: 0.0,
        };
        simulate(&sys, &opts, &mut |_| {})
            .expect_err("must be rejected")
            .to_string()
    };
    let mut s = common::reference();
    s.wind.max_frequency_hz = 1e5;
    let m = run(&s, 600.0);
    assert!(
        m.starts_with("wind.max_frequency_hz = 100000 would need 2.404e8 wind samples"),
        "{m}"
    );
    let mut s = common::reference();
    s.sensor.latency_s = 1e3;
    let m = run(&s, 600.0);
    assert!(
        m.starts_with("sensor.latency_s = 1000 must not exceed the run's duration (600 s)"),
        "{m}"
    );
    // Beyond what any run allows, refused with the scenario (their declared ranges).
    let mut s = common::reference();
    s.wind.max_frequency_hz = 1e9;
    assert_eq!(
        message(&s),
        "wind.max_frequency_hz = 1e9 must be a finite number in (0, 1e6] Hz"
    );
    let mut s = common::reference();
    s.sensor.latency_s = 1e12;
    assert_eq!(
        message(&s),
        "sensor.latency_s = 1e12 must be a finite number in [0, 1e6] s"
    );
    let mut s = common::reference();
    s.control.rate_hz = 1e5;
    s.simulation.output_rate_hz = 1e5;
    let m = run(&s, 1e6);
    assert!(
        m.starts_with("simulation.output_rate_hz = 100000 would record 1.000e11 rows"),
        "{m}"
    );
}
