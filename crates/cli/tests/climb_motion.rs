//! The legs' motion: the built-in palm climbed with jerk-limited S-curves blended within
//! each semicycle against the trapezoids stopping at every step, at the same speed and
//! acceleration limits; the sampled jerk of every command vector; the replay of a blended
//! climb; bad values of the new keys.

mod common;

use common::{json_stdout, one_line_error, stewart, toml_file};
use std::path::Path;

const PALM: &str = include_str!("../../../scenarios/palm.toml");

/// The built-in palm with `[climb]` `motion` and `blend` set (the drive's limits untouched).
fn palm_with(motion: &str, blend: bool) -> tempfile::NamedTempFile {
    toml_file(&edited(&[
        ("motion = \"trapezoid\"", &format!("motion = \"{motion}\"")),
        ("blend = false", &format!("blend = {blend}")),
    ]))
}

/// The built-in palm's text with each `(from, to)` replaced once.
fn edited(pairs: &[(&str, &str)]) -> String {
    let mut text = PALM.to_string();
    for (from, to) in pairs {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    text
}

fn climb(scenario: &Path, out: &Path) -> serde_json::Value {
    json_stdout(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(scenario)
            .arg("--out")
            .arg(out),
    )
}

/// Largest sampled speed, acceleration and jerk over all legs of a `commands.csv` (backward
/// differences over consecutive rows one control period apart, as the interlock takes
/// them).
fn sampled(commands: &str, dt: f64) -> (f64, f64, f64) {
    let rows: Vec<Vec<f64>> = commands
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(9).map(|x| x.parse().unwrap()).collect())
        .collect();
    let (mut vm, mut am, mut jm) = (0.0f64, 0.0f64, 0.0f64);
    for k in 3..rows.len() {
        if (0..3).any(|m| ((rows[k - m][0] - rows[k - m - 1][0]) - dt).abs() > 1e-6) {
            continue;
        }
        let legs = |m: usize| &rows[k - m][3..9];
        for (((x0, x1), x2), x3) in legs(0).iter().zip(legs(1)).zip(legs(2)).zip(legs(3)) {
            let v = (x0 - x1) / dt;
            let a = (x0 - 2.0 * x1 + x2) / (dt * dt);
            let j = (x0 - 3.0 * x1 + 3.0 * x2 - x3) / (dt * dt * dt);
            vm = vm.max(v.abs());
            am = am.max(a.abs());
            jm = jm.max(j.abs());
        }
    }
    (vm, am, jm)
}

#[test]
fn blended_s_curves_climb_the_palm_at_least_30_percent_faster_within_every_limit() {
    let (trap_dir, fast_dir) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let trap = climb(palm_with("trapezoid", false).path(), trap_dir.path());
    let fast_file = palm_with("s-curve", true);
    let fast = climb(fast_file.path(), fast_dir.path());
    for v in [&trap, &fast] {
        assert_eq!(v["stop_reason"], "reached_top");
        assert_eq!(v["stroke_violations"], 0);
        assert_eq!(v["joint_limit_violations"], 0);
    }
    let (t0, t1) = (
        trap["duration_s"].as_f64().unwrap(),
        fast["duration_s"].as_f64().unwrap(),
    );
    // The target: at least 30 % faster at the same limits (0.05 m/s, 0.1 m/s²).
    assert!(t0 / t1 >= 1.30, "{t0} s against {t1} s: {:.3}×", t0 / t1);
    // Every semicycle still ends at rest for its clamp swap: at least the swaps' time
    // (2 s each) plus the legs' travel at full speed separates them.
    let semicycles = fast["semicycles"].as_f64().unwrap();
    assert!(t1 > 2.0 * semicycles);

    // Sampled from the 0.1 µm lengths of commands.csv at 50 Hz: the third difference of a
    // rounding error of ±0.05 µm is at most 8 · 0.05 µm / (0.02 s)³ = 0.05 m/s³, the second
    // 4 · 0.05 µm / (0.02 s)² = 5·10⁻⁴ m/s², the first 2 · 0.05 µm / 0.02 s = 5·10⁻⁶ m/s.
    let dt = 0.02;
    let read = |d: &Path| std::fs::read_to_string(d.join("commands.csv")).unwrap();
    let (v, a, j) = sampled(&read(fast_dir.path()), dt);
    assert!(v <= 0.05 + 5e-6, "speed {v}");
    assert!(a <= 0.10 + 5e-4, "acceleration {a}");
    assert!(
        j <= 1.0 + 0.05,
        "jerk {j} m/s³ beyond the 1 m/s³ of [drive] max_jerk"
    );
    // The trapezoids step their acceleration by up to a_max in one period: a sampled
    // jerk of the order of a_max / dt = 5 m/s³.
    let (_, a0, j0) = sampled(&read(trap_dir.path()), dt);
    assert!(a0 <= 0.10 + 5e-4 && j0 > 5.0 - 0.05, "{a0} {j0}");
}

#[test]
fn a_blended_climb_replays_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let s = palm_with("s-curve", true);
    let pipe = toml_file("kind = \"straight\"\nlength = 3.0\nradius = 0.2\n");
    let v = json_stdout(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(s.path())
            .arg("--structure")
            .arg(pipe.path())
            .arg("--out")
            .arg(dir.path()),
    );
    assert_eq!(v["stop_reason"], "reached_top");
    let out = stewart()
        .args(["climb", "replay"])
        .arg(dir.path())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("all agree"), "{text}");
}

#[test]
fn bad_motion_values_are_refused_with_the_field() {
    let neg = toml_file(&edited(&[("max_jerk = 1.0", "max_jerk = -1.0")]));
    one_line_error(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(neg.path()),
        2,
        "drive.max_jerk = -1 must be a finite number in [0.001, 10000] m/s³",
    );
    let bad = toml_file(&edited(&[("motion = \"trapezoid\"", "motion = \"sine\"")]));
    one_line_error(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(bad.path()),
        2,
        "climb.motion = \"sine\" must be one of trapezoid, s-curve",
    );
    let bad = toml_file(&edited(&[("blend = false", "blend = 1")]));
    one_line_error(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(bad.path()),
        2,
        "climb.blend",
    );
}
