//! Whatever the numbers, building a structure and climbing it returns a value or a typed
//! error: never a panic, never a non-finite figure.

use proptest::prelude::*;
use stewart_climb::structure::Structure;
use stewart_climb::{climb, ClimbConfig, Robot};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..4.0f64,
        Just(0.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300),
        Just(1e-300),
    ]
}

fn check(s: Result<Structure, stewart_climb::ClimbError>, robot: &Robot) {
    let Ok(s) = s else { return };
    if s.length() > 4.0 {
        return;
    }
    let cfg = ClimbConfig {
        record: false,
        ..ClimbConfig::default()
    };
    if let Ok(run) = climb(&s, robot, &cfg) {
        let m = run.summary;
        for v in [
            m.climbed_length_m,
            m.duration_s,
            m.max_centering_error_m,
            m.rms_centering_error_m,
            m.min_clearance_m,
        ] {
            assert!(v.is_finite(), "{m:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn pipes_elbows_and_helices_never_panic(a in any_f64(), b in any_f64(), c in any_f64(), d in any_f64(), r in any_f64()) {
        let robot = Robot::builtin();
        check(Structure::straight(a, r), &robot);
        check(Structure::elbow(a.abs(), b * 3.0, c * 40.0, d.abs(), r * 0.1), &robot);
        check(Structure::helix(a.abs(), b * 4.0, c.abs(), r * 0.1), &robot);
    }

    #[test]
    fn polylines_never_panic(pts in prop::collection::vec((any_f64(), any_f64(), any_f64()), 0..6), r in any_f64(), rough in any_f64()) {
        let pts: Vec<nalgebra::Vector3<f64>> = pts.iter().enumerate().map(|(k, p)| nalgebra::Vector3::new(p.0 * 0.1, p.1 * 0.1, k as f64 * 0.7 + p.2 * 0.01)).collect();
        check(Structure::polyline(&pts, &[r * 0.1], rough * 0.01, 3), &Robot::builtin());
    }

    #[test]
    fn odd_robots_and_configs_never_panic(v in any_f64(), w in any_f64(), x in any_f64()) {
        let pipe = Structure::straight(2.0, 0.2).unwrap();
        let mut robot = Robot::builtin();
        robot.rangers.noise_sigma = v.abs() * 0.01;
        robot.rangers.lost_echo_probability = w.abs().min(1.0);
        robot.drive.max_velocity = x;
        let mut cfg = ClimbConfig { record: false, ..ClimbConfig::default() };
        cfg.top_margin = w;
        let _ = climb(&pipe, &robot, &cfg);
    }
}
