//! Nearby assembly modes: near a singular pose two real modes meet (a fold of the
//! forward-kinematics map). Lengths taken from a pose at distance `δ` from a singular
//! pose `P*` along the Jacobian's null direction `v` have two real modes, `P* + δv` and,
//! to first order, `P* − δv`, with a Jacobian condition number growing like `1/δ`. All
//! modes must still be found, the two close ones kept apart.

mod assembly_support;

use assembly_support::{
    displace, ik_residual, leg_jacobian, leg_lengths, pose_distance, random_instance, singular_pose,
};
use nalgebra::{Isometry3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use stewart_kinematics::assembly::{solve_all, AllOptions};

#[test]
fn two_modes_near_a_singularity_are_both_found() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut cases = 0;
    let mut worst_condition = 0.0f64;
    while cases < 12 {
        let inst = random_instance(&mut rng, 1.0);
        let Some(p_star) = singular_pose(&inst.base, &inst.platform, &inst.pose, &mut rng) else {
            continue;
        };
        let svd = leg_jacobian(&inst.base, &inst.platform, &p_star).svd(true, true);
        let v_t = svd.v_t.unwrap();
        let k = svd.singular_values.imin();
        let v: Vector6<f64> = v_t.row(k).transpose();
        for delta in [1e-3, 1e-4, 1e-5] {
            let pose = displace(&p_star, &(v * delta));
            let mirror = displace(&p_star, &(v * -delta));
            let lengths = leg_lengths(&inst.base, &inst.platform, &pose);
            let all =
                solve_all(&inst.base, &inst.platform, &lengths, &AllOptions::default()).unwrap();
            assert_eq!(all.finite_solutions, 40, "δ = {delta}: {all:?}");
            for m in &all.real {
                assert!(ik_residual(&inst.base, &inst.platform, &lengths, &m.pose) <= 1e-12);
            }
            let near = |target: &Isometry3<f64>, tol: f64| {
                all.real
                    .iter()
                    .filter(|m| pose_distance(&m.pose, target, 1.0) <= tol)
                    .count()
            };
            // The generating mode, found to the precision its conditioning allows: the
            // forward error is at most the condition number times the round-off of the
            // lengths.
            let sv = leg_jacobian(&inst.base, &inst.platform, &pose).singular_values();
            let kappa = sv.max() / sv.min();
            let tol = 1e-9 + 1e-15 * kappa;
            assert_eq!(near(&pose, tol), 1, "δ = {delta}, κ = {kappa:e}");
            // Its partner: within O(δ²) of the mirror pose, distinct from the generating one.
            assert_eq!(near(&mirror, 50.0 * delta * delta + tol), 1, "δ = {delta}");
            assert_eq!(near(&pose, 3.0 * delta), 2, "δ = {delta}");
            let c = all
                .real
                .iter()
                .find(|m| pose_distance(&m.pose, &pose, 1.0) <= tol)
                .map(|m| m.condition_number)
                .unwrap();
            worst_condition = worst_condition.max(c);
        }
        cases += 1;
    }
    // The δ = 1e-5 poses reach condition numbers of order 1e5 and beyond.
    assert!(worst_condition > 1e5, "{worst_condition:e}");
}
