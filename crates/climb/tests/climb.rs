//! Climbs through the public API: the behaviours issue-level requirements name.

use stewart_climb::rings::Ring;
use stewart_climb::structure::{PalmParams, PalmRanges, Structure};
use stewart_climb::sweep::sweep;
use stewart_climb::{climb, ClimbConfig, Predictor, Robot, StepRule, StopReason};

/// The built-in robot with perfect sensors and encoders.
fn noiseless() -> Robot {
    let mut r = Robot::builtin();
    r.rangers.noise_sigma = 0.0;
    r.rangers.resolution = 0.0;
    r.rangers.lost_echo_probability = 0.0;
    r.encoders.noise_sigma = 0.0;
    r.encoders.resolution = 0.0;
    r
}

#[test]
fn straight_tube_without_noise_is_climbed_with_zero_centring_error() {
    let pipe = Structure::straight(6.0, 0.2).unwrap();
    for predictor in [Predictor::Axis, Predictor::Paper] {
        let cfg = ClimbConfig {
            predictor,
            ..ClimbConfig::default()
        };
        let run = climb(&pipe, &noiseless(), &cfg).unwrap();
        let s = run.summary;
        assert!(s.reached_top, "{predictor:?}: {:?}", s.stop_reason);
        assert!(
            s.max_centering_error_m < 1e-10,
            "{predictor:?}: {}",
            s.max_centering_error_m
        );
        assert!(
            s.max_tilt_deg < 1e-8,
            "{predictor:?}: tilt {}",
            s.max_tilt_deg
        );
        // Centred on a 0.20 m pipe, the 0.33 m opening clears it by 0.13 m exactly.
        assert!(
            (s.min_clearance_m - 0.13).abs() < 1e-9,
            "{}",
            s.min_clearance_m
        );
        assert_eq!(
            (s.stroke_violations, s.fk_failures, s.correction_fallbacks),
            (0, 0, 0)
        );
    }
}

#[test]
fn gait_stops_at_exactly_the_stroke_condition() {
    let pipe = Structure::straight(4.0, 0.2).unwrap();
    let robot = noiseless();
    let lim = robot.geometry.limits().unwrap();
    let cfg = ClimbConfig {
        step: StepRule::Fixed(0.04),
        ..ClimbConfig::default()
    };
    let run = climb(&pipe, &robot, &cfg).unwrap();
    assert!(run.summary.reached_top);
    let last_semicycle = run.poses.last().unwrap().semicycle;
    let mut checked = 0;
    for sc in 1..last_semicycle {
        let steps: Vec<_> = run.poses.iter().filter(|p| p.semicycle == sc).collect();
        // Ring 2 climbing extends the legs: seed step 5's L_max − max(C) ≤ Δ; ring 1
        // climbing retracts them: min(C) − L_min ≤ Δ.
        let margin = |c: &[f64; 6]| match steps[0].moving {
            Ring::Two => lim.max - c.iter().cloned().fold(f64::MIN, f64::max),
            Ring::One => c.iter().cloned().fold(f64::MAX, f64::min) - lim.min,
        };
        let (last, before) = steps.split_last().unwrap();
        assert!(
            margin(&last.commanded) <= last.delta,
            "semicycle {sc} ended early"
        );
        for p in before {
            assert!(
                margin(&p.commanded) > p.delta,
                "semicycle {sc} went on past the condition"
            );
        }
        checked += 1;
    }
    assert!(checked >= 8, "only {checked} semicycles");
}

#[test]
fn bent_tube_is_climbed() {
    // The envelope's tightest bend: 4 m radius, through 60°.
    let elbow = Structure::elbow(2.0, 4.0, 60.0, 2.0, 0.2).unwrap();
    let run = climb(&elbow, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    let s = run.summary;
    assert!(s.reached_top, "{:?}", s.stop_reason);
    assert_eq!((s.stroke_violations, s.fk_failures), (0, 0));
    assert!(s.min_clearance_m > 0.08, "clearance {}", s.min_clearance_m);
    // Sensor noise 2 mm: the centring error stays within a few σ.
    assert!(
        s.rms_centering_error_m < 3.0 * 0.002,
        "rms {}",
        s.rms_centering_error_m
    );
}

#[test]
fn leaning_palm_is_climbed() {
    let palm = Structure::palm(&PalmParams {
        lean_deg: 20.0,
        height: 8.0,
        ..PalmParams::default()
    })
    .unwrap();
    let run = climb(&palm, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    let s = run.summary;
    assert!(s.reached_top, "{:?}", s.stop_reason);
    assert_eq!(
        (
            s.stroke_violations,
            s.fk_failures,
            s.singular_configurations
        ),
        (0, 0, 0)
    );
    assert!(s.min_clearance_m > 0.0);
    assert!(
        s.rms_centering_error_m < 3.0 * 0.002,
        "rms {}",
        s.rms_centering_error_m
    );
    // Commands: at least one ring clamped at all times, time increasing.
    assert!(run.commands.iter().all(|c| c.clamped[0] || c.clamped[1]));
    assert!(run.commands.windows(2).all(|w| w[1].time > w[0].time));
}

#[test]
fn lost_echoes_degrade_gracefully_and_total_loss_stops_cleanly() {
    let pipe = Structure::straight(4.0, 0.2).unwrap();
    let mut robot = Robot::builtin();
    robot.rangers.lost_echo_probability = 0.4;
    let run = climb(&pipe, &robot, &ClimbConfig::default()).unwrap();
    assert!(run.summary.reached_top, "{:?}", run.summary.stop_reason);
    assert!(run.summary.correction_fallbacks > 10);
    assert!(run.events.iter().any(|e| e.message.contains("echoes lost")));
    robot.rangers.lost_echo_probability = 1.0;
    let run = climb(&pipe, &robot, &ClimbConfig::default()).unwrap();
    assert_eq!(run.summary.stop_reason, StopReason::LostStructure);
    assert!(!run.summary.reached_top);
}

#[test]
fn paper_and_axis_predictors_agree_without_noise_on_a_bend() {
    // Both follow a noise-free 6 m bend; the paper's eqs. (6)–(8) as written, too.
    let elbow = Structure::elbow(1.0, 6.0, 30.0, 1.0, 0.2).unwrap();
    for predictor in [Predictor::Axis, Predictor::Paper] {
        let cfg = ClimbConfig {
            predictor,
            ..ClimbConfig::default()
        };
        let s = climb(&elbow, &noiseless(), &cfg).unwrap().summary;
        assert!(s.reached_top, "{predictor:?}: {:?}", s.stop_reason);
        assert!(
            s.max_centering_error_m < 0.01,
            "{predictor:?}: {}",
            s.max_centering_error_m
        );
    }
}

#[test]
fn n_cycles_limits_the_climb() {
    let pipe = Structure::straight(10.0, 0.2).unwrap();
    let cfg = ClimbConfig {
        n_cycles: Some(3),
        ..ClimbConfig::default()
    };
    let s = climb(&pipe, &Robot::builtin(), &cfg).unwrap().summary;
    assert_eq!(
        (s.stop_reason, s.semicycles, s.cycles),
        (StopReason::CyclesDone, 6, 3)
    );
    assert!(!s.reached_top && s.climbed_length_m > 0.5);
}

#[test]
fn same_seed_same_climb_other_seed_other_noise() {
    let palm = Structure::palm(&PalmParams {
        height: 4.0,
        ..PalmParams::default()
    })
    .unwrap();
    let a = climb(&palm, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    let b = climb(&palm, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    assert_eq!(a, b);
    let c = climb(
        &palm,
        &Robot::builtin(),
        &ClimbConfig {
            seed: 2,
            ..ClimbConfig::default()
        },
    )
    .unwrap();
    assert_ne!(
        a.summary.max_centering_error_m,
        c.summary.max_centering_error_m
    );
}

#[test]
fn quick_sweep_of_short_random_palms() {
    let mut ranges = PalmRanges::envelope();
    ranges.height = (3.0, 5.0);
    let r = sweep(
        100..106,
        &Robot::builtin(),
        &ClimbConfig::default(),
        &ranges,
        &|| {},
    );
    assert_eq!(r.runs.len(), 6);
    assert_eq!(
        r.success_rate,
        1.0,
        "{:?}",
        r.runs.iter().map(|x| &x.outcome).collect::<Vec<_>>()
    );
    assert_eq!(
        (r.collisions, r.stroke_violations, r.fk_failures),
        (0, 0, 0)
    );
}

#[test]
fn turns_at_the_top_and_descends_to_the_bottom() {
    let pipe = Structure::straight(3.0, 0.2).unwrap();
    let cfg = ClimbConfig {
        turn_deg: 90.0,
        descend: true,
        ..ClimbConfig::default()
    };
    let run = climb(&pipe, &Robot::builtin(), &cfg).unwrap();
    let s = run.summary;
    assert_eq!(s.stop_reason, StopReason::ReachedBottom);
    assert!(s.reached_top);
    assert!((s.turned_deg - 90.0).abs() < 1e-9);
    assert_eq!((s.stroke_violations, s.fk_failures), (0, 0));
    // The truth: both rings turned by 90° about the pipe (to within the centring tilt) and
    // ring 1 is back at the foot.
    let last = run.poses.last().unwrap();
    for ring in [last.ring1, last.ring2] {
        let x = ring.rotation * nalgebra::Vector3::x();
        let yaw = x.y.atan2(x.x).to_degrees();
        assert!((yaw - 90.0).abs() < 1.0, "yaw {yaw}");
    }
    assert!(
        last.ring1_s <= 0.0 + 1e-9 && last.ring1_s > -0.06,
        "ring 1 at {}",
        last.ring1_s
    );
}

/// On a straight pipe without noise the rings stay coaxial and parallel, so every leg leans
/// by the same angle at both joints, `atan(chord / height)`, largest where the legs are
/// shortest; with ±25° joints the retraction stops at the joint range instead of at the
/// stroke, and the robot still reaches the top.
#[test]
fn joint_angles_follow_the_closed_form_and_their_range_limits_the_gait() {
    let pipe = Structure::straight(4.0, 0.2).unwrap();
    let robot = noiseless();
    let cfg = ClimbConfig::default();
    let wide = climb(&pipe, &robot, &cfg).unwrap();
    // Joints 30° of arc apart on rings of radius 0.5 m.
    let chord = 2.0 * 0.5 * 15f64.to_radians().sin();
    let shortest = wide
        .commands
        .iter()
        .flat_map(|c| c.lengths)
        .fold(f64::INFINITY, f64::min);
    let expected = chord
        .atan2((shortest * shortest - chord * chord).sqrt())
        .to_degrees();
    let s = wide.summary;
    assert!(
        (s.max_universal_joint_angle_deg - expected).abs() < 1e-9,
        "{s:?}"
    );
    assert!((s.max_spherical_joint_angle_deg - expected).abs() < 1e-9);
    assert!(
        expected > 25.0,
        "the default gait leans the legs by {expected:.2}°"
    );
    assert_eq!(s.joint_limit_violations, 0);

    let mut narrow = robot.clone();
    narrow.joints.universal_deg = 25.0;
    narrow.joints.spherical_deg = 25.0;
    let n = climb(&pipe, &narrow, &cfg).unwrap().summary;
    assert!(n.reached_top, "{:?}", n.stop_reason);
    assert_eq!((n.joint_limit_violations, n.stroke_violations), (0, 0));
    assert!(n.max_universal_joint_angle_deg <= 25.0 && n.max_spherical_joint_angle_deg <= 25.0);
    // The range binds: shorter retractions, more semicycles for the same climb.
    assert!(
        n.semicycles > s.semicycles,
        "{} vs {}",
        n.semicycles,
        s.semicycles
    );
}

#[test]
fn joints_that_cannot_reach_the_installation_pose_are_refused() {
    let pipe = Structure::straight(2.0, 0.2).unwrap();
    let mut robot = noiseless();
    robot.joints.spherical_deg = 15.0;
    let e = climb(&pipe, &robot, &ClimbConfig::default()).unwrap_err();
    assert!(e.to_string().contains("spherical joints"), "{e}");
    robot.joints.spherical_deg = 0.0;
    let e = climb(&pipe, &robot, &ClimbConfig::default()).unwrap_err();
    assert!(e.to_string().contains("joint_limits.spherical_deg"), "{e}");
}

#[test]
fn a_recording_too_large_for_memory_is_refused_up_front() {
    let pipe = Structure::straight(2000.0, 0.2).unwrap();
    let mut robot = noiseless();
    robot.drive.control_rate_hz = 5000.0;
    let e = climb(&pipe, &robot, &ClimbConfig::default()).unwrap_err();
    assert!(
        e.to_string().starts_with("drive.control_rate_hz = 5000"),
        "{e}"
    );
}

/// The mean speed is that of the climb up: turning and descending afterwards take time
/// but do not slow it down.
#[test]
fn mean_speed_excludes_the_turn_and_the_descent() {
    let pipe = Structure::straight(3.0, 0.2).unwrap();
    let up = climb(&pipe, &noiseless(), &ClimbConfig::default())
        .unwrap()
        .summary;
    let cfg = ClimbConfig {
        turn_deg: -30.0,
        descend: true,
        ..ClimbConfig::default()
    };
    let round = climb(&pipe, &noiseless(), &cfg).unwrap().summary;
    assert_eq!(round.stop_reason, StopReason::ReachedBottom);
    assert!(round.duration_s > 1.5 * up.duration_s);
    assert!((round.mean_speed_m_per_min - up.mean_speed_m_per_min).abs() < 1e-12);
    assert!(
        (round.turned_deg + 30.0).abs() < 1e-9,
        "{}",
        round.turned_deg
    );
}
