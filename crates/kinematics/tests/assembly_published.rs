//! A published instance: Dietmaier's 6-6 platform whose forward kinematics has 40 real
//! solutions (P. Dietmaier, "The Stewart-Gough platform of general geometry can have 40
//! real postures", Advances in Robot Kinematics: Analysis and Control, Kluwer, 1998,
//! pp. 7–16). The data are the six-decimal values in which the example circulates.

mod assembly_support;

use assembly_support::{ik_residual, newton_fk, pose_distance};
use stewart_kinematics::assembly::{published::dietmaier, solve_all, AllOptions};

#[test]
fn dietmaier_has_forty_real_assembly_modes() {
    let (base, platform, lengths) = dietmaier();
    let all = solve_all(&base, &platform, &lengths, &AllOptions::default()).unwrap();
    assert_eq!(all.finite_solutions, 40);
    assert_eq!(all.real.len(), 40);
    for m in &all.real {
        assert!(ik_residual(&base, &platform, &lengths, &m.pose) <= 1e-12);
        // Newton's method started on each mode stays on it: each is a regular solution.
        let again = newton_fk(&base, &platform, &lengths, &m.pose, 1.0).unwrap();
        assert!(pose_distance(&again, &m.pose, 1.0) < 1e-9);
    }
    let worst = all
        .real
        .iter()
        .map(|m| m.condition_number)
        .fold(0.0, f64::max);
    // Some of the forty are close to singular: the instance is a test of conditioning too.
    assert!(worst > 1e4, "largest condition number {worst:e}");
}

#[test]
fn dietmaier_with_base_and_platform_swapped() {
    // Exchanging the rings inverts every pose: still forty real modes, and each is the
    // inverse of one of the original ones.
    let (base, platform, lengths) = dietmaier();
    let opts = AllOptions::default();
    let direct = solve_all(&base, &platform, &lengths, &opts).unwrap();
    let swapped = solve_all(&platform, &base, &lengths, &opts).unwrap();
    assert_eq!(swapped.real.len(), 40);
    for m in &swapped.real {
        let inv = m.pose.inverse();
        let matched = direct
            .real
            .iter()
            .any(|d| pose_distance(&d.pose, &inv, 1.0) < 1e-9);
        assert!(matched);
    }
}
