//! The envelope requirement: at least 99.5 % of 1,000 random palms reach the top with no
//! stroke violation and no collision. Long: run in release,
//! `cargo test -p stewart-climb --release -- --ignored`.

use stewart_climb::structure::PalmRanges;
use stewart_climb::sweep::{sweep, SweepReport};
use stewart_climb::{ClimbConfig, Robot};

#[test]
#[ignore = "1,000 full climbs: run in release"]
fn thousand_random_palms_of_the_envelope() {
    let r = sweep(
        0..1000,
        &Robot::builtin(),
        &ClimbConfig::default(),
        &PalmRanges::envelope(),
        &|| {},
    );
    let failures = failures(&r);
    assert!(
        r.success_rate >= 0.995,
        "success {} failures {failures:?}",
        r.success_rate
    );
    eprintln!(
        "worst joint angles: universal {:.2} deg, spherical {:.2} deg; worst clearance {:.4} m",
        r.worst_universal_joint_angle_deg,
        r.worst_spherical_joint_angle_deg,
        r.worst_min_clearance_m
    );
    assert_eq!(r.stroke_violations, 0);
    assert_eq!(r.joint_limit_violations, 0);
    assert_eq!(r.collisions, 0);
    assert_eq!(r.fk_failures, 0);
    assert!(r.worst_min_clearance_m > 0.0);
}

/// The built-in robot with `sigma` of range noise.
/// The seeds that did not reach the top, with their stop reason (or error).
fn failures(r: &SweepReport) -> Vec<(u64, Result<stewart_climb::StopReason, &String>)> {
    r.runs
        .iter()
        .filter(|x| !x.outcome.as_ref().is_ok_and(|s| s.reached_top))
        .map(|x| (x.seed, x.outcome.as_ref().map(|s| s.stop_reason)))
        .collect()
}

fn noisy(sigma: f64) -> Robot {
    let mut r = Robot::builtin();
    r.rangers.noise_sigma = sigma;
    r
}

#[test]
fn a_random_palm_with_5_mm_range_noise_recovers_instead_of_stopping() {
    // Seed 159 of the sweep: without recovery it stops with stroke_limit.
    let off = ClimbConfig {
        recovery: false,
        ..ClimbConfig::default()
    };
    let r = sweep(
        159..160,
        &noisy(0.005),
        &off,
        &PalmRanges::envelope(),
        &|| {},
    );
    let s = r.runs[0].outcome.as_ref().unwrap();
    assert_eq!(s.stop_reason, stewart_climb::StopReason::StrokeLimit);
    let r = sweep(
        159..160,
        &noisy(0.005),
        &ClimbConfig::default(),
        &PalmRanges::envelope(),
        &|| {},
    );
    let s = r.runs[0].outcome.as_ref().unwrap();
    assert!(s.reached_top, "{:?}", s.stop_reason);
    assert!(s.recoveries >= 1);
    assert_eq!(s.stroke_violations, 0);
    assert!(s.min_clearance_m > 0.0);
}

#[test]
#[ignore = "200 full climbs: run in release"]
fn two_hundred_random_palms_with_5_mm_range_noise_reach_the_top() {
    // Measured without recovery: 199 of 200 (seed 159 stops with stroke_limit).
    let r = sweep(
        0..200,
        &noisy(0.005),
        &ClimbConfig::default(),
        &PalmRanges::envelope(),
        &|| {},
    );
    let failures = failures(&r);
    eprintln!(
        "recoveries {} in {} climbs",
        r.recoveries, r.runs_with_recoveries
    );
    assert_eq!(r.reached_top, 200, "failures {failures:?}");
    assert_eq!(r.stroke_violations, 0);
    assert_eq!(r.joint_limit_violations, 0);
    assert_eq!(r.collisions, 0);
    assert!(r.worst_min_clearance_m > 0.0);
}
