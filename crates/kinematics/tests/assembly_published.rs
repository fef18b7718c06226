//! A published instance: Dietmaier's 6-6 platform whose forward kinematics has 40 real
//! solutions (P. Dietmaier, "The Stewart-Gough platform of general geometry can have 40
//! real postures", Advances in Robot Kinematics: Analysis and Control, Kluwer, 1998,
//! pp. 7–16). The data are the six-decimal values in which the example circulates.

mod assembly_support;

use assembly_support::{ik_residual, newton_fk, pose_distance};
use nalgebra::Vector3;
use stewart_kinematics::assembly::{solve_all, AllOptions};

fn dietmaier() -> ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]) {
    let base = [
        [0.0, 0.0, 0.0],
        [1.107915, 0.0, 0.0],
        [0.549094, 0.756063, 0.0],
        [0.735077, -0.223935, 0.525991],
        [0.514188, -0.526063, -0.368418],
        [0.590473, 0.094733, -0.205018],
    ]
    .map(Vector3::from);
    let platform = [
        [0.0, 0.0, 0.0],
        [0.542805, 0.0, 0.0],
        [0.956919, -0.528915, 0.0],
        [0.665885, -0.353482, 1.402538],
        [0.478359, 1.158742, 0.107672],
        [-0.137087, -0.235121, 0.353913],
    ]
    .map(Vector3::from);
    let lengths = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071];
    (base, platform, lengths)
}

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
