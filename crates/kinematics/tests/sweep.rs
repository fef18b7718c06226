//! The long sweep: Newton FK from the home pose on 1,000,000 random workspace poses.
//! Run in release by CI: `cargo test --release -p stewart-kinematics --test sweep -- --ignored`.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, sample};

#[test]
#[ignore = "long sweep, run in release"]
fn newton_cold_converges_on_a_million_workspace_poses() {
    let g = builtin_cpr();
    let bx = sample::PoseBox::for_geometry(&g);
    let home = g.home_pose();
    let opts = fk::NewtonOptions::default();
    let mut rng = ChaCha8Rng::seed_from_u64(1_000_000);
    let (mut worst_res, mut worst_pos, mut worst_it) = (0.0f64, 0.0f64, 0usize);
    for n in 0..1_000_000 {
        let p = sample::workspace_pose(&g, &bx, &mut rng).unwrap();
        let l = leg_lengths(&g, &p);
        let s = fk::newton(&g, &l, &home, &opts).unwrap_or_else(|e| panic!("pose #{n} {p:?}: {e}"));
        worst_res = worst_res.max(s.residual);
        worst_it = worst_it.max(s.iterations);
        worst_pos = worst_pos.max((s.pose.translation.vector - p.translation.vector).norm());
    }
    eprintln!("worst residual {worst_res:e} m, worst position error {worst_pos:e} m, max iterations {worst_it}");
    assert!(worst_res <= 1e-12);
    assert!(
        worst_pos <= 1e-9,
        "a solve landed on another assembly mode: {worst_pos}"
    );
}
