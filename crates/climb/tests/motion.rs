//! The legs' motion over a whole climb: every command vector of a blended S-curve climb
//! within the stroke and the drive's speed, acceleration and jerk limits, sampled as the
//! interlock takes them (backward differences at the control rate), at full precision.

use stewart_climb::config::Motion;
use stewart_climb::structure::Structure;
use stewart_climb::{climb, ClimbConfig, Robot, StopReason};

/// Largest sampled speed, acceleration and jerk over all legs of `rows` (times, lengths).
fn sampled(rows: &[(f64, [f64; 6])], dt: f64) -> (f64, f64, f64) {
    let (mut vm, mut am, mut jm) = (0.0f64, 0.0f64, 0.0f64);
    for k in 3..rows.len() {
        if (0..3).any(|m| ((rows[k - m].0 - rows[k - m - 1].0) - dt).abs() > 1e-9) {
            continue;
        }
        let x = |m: usize| rows[k - m].1;
        let (x0, x1, x2, x3) = (x(0), x(1), x(2), x(3));
        for i in 0..6 {
            vm = vm.max(((x0[i] - x1[i]) / dt).abs());
            am = am.max(((x0[i] - 2.0 * x1[i] + x2[i]) / (dt * dt)).abs());
            jm = jm.max(((x0[i] - 3.0 * x1[i] + 3.0 * x2[i] - x3[i]) / (dt * dt * dt)).abs());
        }
    }
    (vm, am, jm)
}

#[test]
fn a_blended_s_curve_climb_keeps_every_command_within_the_limits() {
    let elbow = Structure::elbow(2.0, 4.0, 60.0, 2.0, 0.2).unwrap();
    let robot = Robot::builtin();
    let d = robot.drive;
    let limits = robot.limits().unwrap();
    let base = ClimbConfig::default();
    let blended = ClimbConfig {
        motion: Motion::SCurve,
        blend: true,
        ..base.clone()
    };
    let fast = climb(&elbow, &robot, &blended).unwrap();
    let slow = climb(&elbow, &robot, &base).unwrap();
    for run in [&fast, &slow] {
        assert_eq!(run.summary.stop_reason, StopReason::ReachedTop);
        assert_eq!(run.summary.stroke_violations, 0);
    }
    let rows: Vec<(f64, [f64; 6])> = fast.commands.iter().map(|c| (c.time, c.lengths)).collect();
    assert!(rows
        .iter()
        .all(|(_, l)| l.iter().all(|&x| limits.contains(x))));
    let (v, a, j) = sampled(&rows, 1.0 / d.control_rate_hz);
    // The interlock's relative tolerance, 1e-6 (and it let every one of them through).
    assert!(v <= d.max_velocity * (1.0 + 1e-6), "speed {v}");
    assert!(a <= d.max_acceleration * (1.0 + 1e-6), "acceleration {a}");
    assert!(j <= d.max_jerk * (1.0 + 1e-6), "jerk {j}");
    // The blended climb reaches the limits it keeps: it cruises at v_max and ramps at
    // a_max and j_max (to within what sampling at 50 Hz shows of the peaks).
    assert!(v > 0.99 * d.max_velocity && a > 0.9 * d.max_acceleration && j > 0.9 * d.max_jerk);
    // And it is faster than stopping at every step at the same limits.
    assert!(slow.summary.duration_s / fast.summary.duration_s >= 1.3);
}
