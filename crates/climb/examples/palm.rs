//! Climbs the default palm with the built-in robot and prints the summary.
//!
//! `cargo run --release -p stewart-climb --example palm [paper|axis] [fixed|adaptive] [seed]`

use stewart_climb::structure::{PalmParams, Structure};
use stewart_climb::{climb, ClimbConfig, Predictor, Robot, StepRule};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut cfg = ClimbConfig::default();
    if args.get(1).map(String::as_str) == Some("paper") {
        cfg.predictor = Predictor::Paper;
    }
    if args.get(2).map(String::as_str) == Some("fixed") {
        cfg.step = StepRule::Fixed(0.05);
    }
    if let Some(seed) = args.get(3).and_then(|s| s.parse().ok()) {
        cfg.seed = seed;
    }
    if args.get(4).map(String::as_str) == Some("constraints") {
        cfg.fk = stewart_climb::FkMethod::Constraints;
    }
    let palm = Structure::palm(&PalmParams::default()).expect("default palm");
    let start = std::time::Instant::now();
    match climb(&palm, &Robot::builtin(), &cfg) {
        Ok(run) => {
            println!("{:#?}", run.summary);
            let mut rows: Vec<_> = run.poses.iter().collect();
            rows.sort_by(|a, b| b.centering_error.total_cmp(&a.centering_error));
            for r in rows.iter().take(8) {
                println!(
                    "sc {:3} step {:2} ring {} s1 {:6.3} s2 {:6.3} err {:.4} clr {:.4} delta {:.3} {:?}",
                    r.semicycle, r.step, r.moving.number(), r.ring1_s, r.ring2_s, r.centering_error, r.clearance, r.delta, r.correction
                );
            }
            println!(
                "{} commands, {} steps, {} events, {:.3} s",
                run.commands.len(),
                run.poses.len(),
                run.events.len(),
                start.elapsed().as_secs_f64()
            );
        }
        Err(e) => println!("error: {e}"),
    }
}
