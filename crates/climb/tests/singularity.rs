//! Step 5's singularity test along each move (seed eq. 4): a move that is singular only
//! in its middle, and where the two measures put the built-in robot's singular poses.

use stewart_climb::config::Singularity;
use stewart_climb::planner::measure_move;
use stewart_climb::ClimbConfig;
use stewart_kinematics::{
    builtin_cpr, conditioning, fk::ConstraintFk, leg_lengths, pose::from_xyz_rpy_deg, Geometry,
    Isometry3,
};

fn at(g: &Geometry, p: [f64; 6]) -> Isometry3<f64> {
    let z = g.home_pose().translation.vector.z;
    from_xyz_rpy_deg([p[0], p[1], z + p[2], p[3], p[4], p[5]])
}

/// A move of the built-in robot (its stroke aside) that grazes the singularity at 90° of
/// yaw without crossing it: both ends have a leg condition number below 50, the middle
/// above 1000 (found by a random search over moves near that singularity).
fn grazing(g: &Geometry) -> (Isometry3<f64>, Isometry3<f64>) {
    let a = at(
        g,
        [0.00594, -0.011262, 0.125289, 6.12983, 1.20319, 84.154786],
    );
    let b = at(
        g,
        [
            0.028683, -0.023209, -0.072823, 5.905808, -6.373858, 84.791675,
        ],
    );
    (a, b)
}

#[test]
fn a_move_singular_only_in_its_middle_is_caught() {
    let g = builtin_cpr();
    let model = ConstraintFk::new(&g).unwrap();
    let cfg = ClimbConfig::default();
    let (a, b) = grazing(&g);
    let lb = leg_lengths(&g, &b);
    let ends = conditioning(&g, &a)
        .condition_number
        .max(conditioning(&g, &b).condition_number);
    assert!(ends < 50.0, "{ends}");
    // The reference: every 0.1 mm of travel.
    let fine = measure_move(
        &g,
        Some(&model),
        &a,
        &b,
        &lb,
        1e-4,
        (Singularity::PhiQ, 1e12),
    );
    assert!(!fine.det_sign_change && !fine.fk_failed);
    assert!(fine.legs_condition > 1000.0, "{}", fine.legs_condition);
    // Every centimetre alone would miss it (the old test, at the end only, even more).
    let coarse = measure_move(&g, None, &a, &b, &lb, 0.01, (Singularity::Legs, 1e12));
    assert!(coarse.legs_condition < 700.0, "{}", coarse.legs_condition);
    // The planner's sampling: 1 cm, then 1 mm once a quarter of the threshold is passed.
    let m = measure_move(
        &g,
        Some(&model),
        &a,
        &b,
        &lb,
        cfg.clearance_step,
        (Singularity::Legs, cfg.max_condition),
    );
    assert!(m.samples > 100, "{}", m.samples);
    assert!((m.legs_condition / fine.legs_condition - 1.0).abs() < 0.01);
    assert!(m.is_singular(Singularity::Legs, &cfg));
    // φ_q: its condition number peaks 16.5 times higher (17,400), found to 1 % as well,
    // and counts as singular against a threshold below the peak.
    let m = measure_move(
        &g,
        Some(&model),
        &a,
        &b,
        &lb,
        cfg.clearance_step,
        (Singularity::PhiQ, 1.5e4),
    );
    assert!(
        (m.phi_q_condition / fine.phi_q_condition - 1.0).abs() < 0.01,
        "{} {}",
        m.phi_q_condition,
        fine.phi_q_condition
    );
    let tight = ClimbConfig {
        max_phi_q_condition: 1.5e4,
        ..ClimbConfig::default()
    };
    assert!(m.is_singular(Singularity::PhiQ, &tight));
}

#[test]
fn a_move_across_the_singularity_is_caught_by_the_determinants() {
    // From 80° to 100° of yaw: both ends far from singular (leg condition numbers 21 and
    // 22), the singularity at 90° between them. Whatever the sampling, both determinants
    // change sign.
    let g = builtin_cpr();
    let model = ConstraintFk::new(&g).unwrap();
    let cfg = ClimbConfig::default();
    let a = at(&g, [0.0, 0.0, 0.0, 0.0, 0.0, 80.0]);
    let b = at(&g, [0.0, 0.0, 0.0, 0.0, 0.0, 100.0]);
    assert!(conditioning(&g, &a).condition_number < 25.0);
    assert!(conditioning(&g, &b).condition_number < 25.0);
    for step in [0.01, 0.001] {
        let m = measure_move(
            &g,
            Some(&model),
            &a,
            &b,
            &leg_lengths(&g, &b),
            step,
            (Singularity::PhiQ, 2e4),
        );
        assert!(m.det_sign_change && m.legs_det_sign_change, "{m:?}");
        assert!(m.is_singular(Singularity::Legs, &cfg));
        assert!(m.is_singular(Singularity::PhiQ, &cfg));
    }
    // A move that stays on one side does not change sign.
    let c = at(&g, [0.0, 0.0, 0.0, 0.0, 0.0, 70.0]);
    let m = measure_move(
        &g,
        Some(&model),
        &c,
        &a,
        &leg_lengths(&g, &a),
        0.01,
        (Singularity::PhiQ, 2e4),
    );
    assert!(
        !m.det_sign_change && !m.legs_det_sign_change && !m.is_singular(Singularity::PhiQ, &cfg)
    );
}

#[test]
fn both_measures_flag_the_same_poses_of_the_builtin_robot() {
    // 5,000 poses within 2° of yaw of the singularity, tilted up to 5°, 2 cm off the
    // axis, 15 cm up and down. Near it the φ_q number is 16.4–17.1 times the legs' (two
    // independent matrices: 6×6 and 49×49), so the default thresholds 1000 and 2·10⁴
    // flag the same poses but for a sliver the legs' 1000 flags first (measured: 448 by both, 85
    // by the legs alone, none by φ_q alone, 4,467 by neither).
    let g = builtin_cpr();
    let model = ConstraintFk::new(&g).unwrap();
    const N: usize = 5_000;
    let mut x: u64 = 12345;
    let mut r = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut both, mut legs_only, mut phi_only, mut neither) = (0, 0, 0, 0);
    let (mut lo, mut hi) = (f64::MAX, 0.0f64);
    for _ in 0..N {
        let p = at(
            &g,
            [
                0.04 * (r() - 0.5),
                0.04 * (r() - 0.5),
                0.3 * (r() - 0.5),
                10.0 * (r() - 0.5),
                10.0 * (r() - 0.5),
                88.0 + 4.0 * r(),
            ],
        );
        let legs = conditioning(&g, &p).condition_number;
        let phi = model
            .model()
            .scaled_condition_number(&model.model().initial_q(&p).unwrap());
        if legs > 100.0 {
            lo = lo.min(phi / legs);
            hi = hi.max(phi / legs);
        }
        match (legs > 1000.0, phi > 2e4) {
            (true, true) => both += 1,
            (true, false) => legs_only += 1,
            (false, true) => phi_only += 1,
            (false, false) => neither += 1,
        }
    }
    eprintln!("both {both}, legs only {legs_only}, phi_q only {phi_only}, neither {neither}; ratio {lo:.2}..{hi:.2}");
    assert!(lo > 16.0 && hi < 17.5, "{lo} {hi}");
    assert_eq!(phi_only, 0);
    assert!(both as f64 > 0.06 * N as f64, "{both}");
    assert!(legs_only as f64 <= 0.025 * N as f64, "{legs_only}");
}
