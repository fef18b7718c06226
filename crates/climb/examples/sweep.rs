//! Climbs random palms of the envelope and prints the success rate and the failures.
//!
//! `cargo run --release -p stewart-climb --example sweep [count]`

use stewart_climb::structure::PalmRanges;
use stewart_climb::sweep::sweep;
use stewart_climb::{ClimbConfig, Robot};

fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(100);
    let start = std::time::Instant::now();
    let r = sweep(
        0..n,
        &Robot::builtin(),
        &ClimbConfig::default(),
        &PalmRanges::envelope(),
        &|| {},
    );
    println!(
        "{} trunks in {:.1} s: success {:.4}, collisions {}, stroke violations {}, fk failures {}",
        r.runs.len(),
        start.elapsed().as_secs_f64(),
        r.success_rate,
        r.collisions,
        r.stroke_violations,
        r.fk_failures
    );
    println!(
        "worst: clearance {:.4} m, max centring {:.4} m, rms centring {:.4} m, condition {:.2}, speed {:.3} m/min",
        r.worst_min_clearance_m, r.worst_max_centering_error_m, r.worst_rms_centering_error_m, r.worst_condition_number, r.slowest_speed_m_per_min
    );
    for run in &r.runs {
        match &run.outcome {
            Ok(s) if s.reached_top => {}
            Ok(s) => println!(
                "seed {}: {} {:?}",
                run.seed,
                s.stop_reason.as_str(),
                run.palm
            ),
            Err(e) => println!("seed {}: error {e} {:?}", run.seed, run.palm),
        }
    }
}
