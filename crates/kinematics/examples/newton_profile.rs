//! Instruction-count harness for the Newton forward kinematics (run under callgrind):
//! `cargo run --release -p stewart-kinematics --example newton_profile -- warm|cold N`.
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, sample};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("warm");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let g = builtin_cpr();
    let bx = sample::PoseBox::for_geometry(&g);
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let ps: Vec<_> = (0..256)
        .map(|_| sample::workspace_pose(&g, &bx, &mut rng).unwrap())
        .collect();
    let ls: Vec<[f64; 6]> = ps.iter().map(|p| leg_lengths(&g, p)).collect();
    let warm: Vec<_> = ps.iter().map(|p| sample::nudged(p, 1e-3, 1e-3)).collect();
    let home = g.home_pose();
    let opts = fk::NewtonOptions::default();
    let mut iters = 0usize;
    let t0 = std::time::Instant::now();
    for k in 0..n {
        let guess = if mode == "cold" {
            &home
        } else {
            &warm[k % 256]
        };
        let s = fk::newton(&g, black_box(&ls[k % 256]), black_box(guess), &opts).unwrap();
        iters += s.iterations;
        black_box(s);
    }
    let dt = t0.elapsed().as_secs_f64();
    println!(
        "{mode}: {n} solves, {:.2} iterations mean, {:.1} ns per solve",
        iters as f64 / n as f64,
        dt * 1e9 / n as f64
    );
}
