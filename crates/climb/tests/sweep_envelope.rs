//! The envelope requirement: at least 99.5 % of 1,000 random palms reach the top with no
//! stroke violation and no collision. Long: run in release,
//! `cargo test -p stewart-climb --release -- --ignored`.

use stewart_climb::structure::PalmRanges;
use stewart_climb::sweep::sweep;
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
    let failures: Vec<_> = r
        .runs
        .iter()
        .filter(|x| !x.outcome.as_ref().is_ok_and(|s| s.reached_top))
        .map(|x| (x.seed, x.outcome.as_ref().map(|s| s.stop_reason)))
        .collect();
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
