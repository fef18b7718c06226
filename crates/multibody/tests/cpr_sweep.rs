//! Long sweep (release, ignored in the quick suite): IK → FK round trips of the seed's
//! 49-equation formulation over many seeded random poses, warm and cold.

mod common;

use common::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_multibody::cpr::CprOptions;

#[test]
#[ignore = "long sweep: run with --release -- --ignored"]
fn hundred_thousand_round_trips() {
    let model = model();
    let (base, platform) = layout();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let home = pose(0.0, 0.0, HOME_HEIGHT, 0.0, 0.0, 0.0);
    let opts = CprOptions::default();
    let (mut worst_pose, mut worst_length, mut max_iterations) = (0.0f64, 0.0f64, 0usize);
    for _ in 0..100_000 {
        let target = pose(
            rng.random_range(-0.05..0.05),
            rng.random_range(-0.05..0.05),
            rng.random_range(0.44..0.58),
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.2..0.2),
        );
        let lengths = ik(&base, &platform, &target);
        let dir = nalgebra::Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            1.0,
        );
        let axis = nalgebra::Vector3::new(
            1.0,
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        for guess in [perturbed(&target, dir, axis, 1e-3, 1e-3), home] {
            let sol = model.solve(&lengths, &guess, &opts).unwrap();
            let (dp, dr) = pose_error(&sol.pose(), &target);
            worst_pose = worst_pose.max(dp).max(dr);
            worst_length = worst_length.max(sol.length_residual);
            max_iterations = max_iterations.max(sol.iterations);
        }
    }
    assert!(worst_length <= 1e-12, "{worst_length}");
    assert!(worst_pose <= 1e-11, "{worst_pose}");
    assert!(max_iterations <= 8, "{max_iterations}");
}
