//! Recovery instead of stopping, and step 5's two singularity measures, through the binary:
//! the built-in palm with 10 mm of range noise, both measures on the built-in palm, and a
//! wrong measure's name.

mod common;

use common::{json_stdout, one_line_error, stewart, toml_file};

const PALM: &str = include_str!("../../../scenarios/palm.toml");

/// The built-in palm scenario with `noise_sigma` of range noise and the `[climb]` keys of
/// `set` (lines `key = value`) set in place of the file's own.
fn palm(noise_sigma: &str, set: &str) -> tempfile::NamedTempFile {
    let old = "noise_sigma = 0.002 ";
    assert!(PALM.contains(old));
    let mut text = PALM.replacen(old, &format!("noise_sigma = {noise_sigma} "), 1);
    for line in set.lines() {
        let key = line.split('=').next().unwrap().trim();
        let at = text
            .find(&format!("\n{key} = "))
            .unwrap_or_else(|| panic!("no {key} in the palm scenario"));
        let end = at + 1 + text[at + 1..].find('\n').unwrap();
        text.replace_range(at + 1..end, line);
    }
    toml_file(&text)
}

fn climb(
    s: &tempfile::NamedTempFile,
    seed: u64,
    out: Option<&std::path::Path>,
) -> serde_json::Value {
    let mut c = stewart();
    c.args(["climb", "--json", "--seed", &seed.to_string(), "--scenario"])
        .arg(s.path());
    if let Some(d) = out {
        c.arg("--out").arg(d);
    }
    // Exit code 0 exactly when the mission reached its goal, 1 when it stopped short.
    let out = c.output().unwrap();
    let v = common::json(&out.stdout);
    let goal = v["stop_reason"] == "reached_top";
    assert_eq!(out.status.code(), Some(if goal { 0 } else { 1 }), "{v}");
    v
}

#[test]
fn the_palm_with_10_mm_range_noise_recovers_and_reaches_the_top() {
    // Seed 5: without recovery the climb stops 2.3 m up (`stroke_limit`: after a
    // retraction, a leg has no room for the first step of the next semicycle).
    let off = palm("0.010", "recovery = false");
    let v = climb(&off, 5, None);
    assert_eq!(v["stop_reason"], "stroke_limit");
    assert!(v["climbed_length_m"].as_f64().unwrap() < 3.0, "{v}");
    assert_eq!(v["recoveries"], 0);
    let on = palm("0.010", "");
    let dir = tempfile::tempdir().unwrap();
    let v = climb(&on, 5, Some(dir.path()));
    assert_eq!(v["stop_reason"], "reached_top", "{v}");
    let n = v["recoveries"].as_u64().unwrap();
    assert!(n >= 1, "{v}");
    assert_eq!(v["stroke_violations"], 0);
    assert_eq!(v["joint_limit_violations"], 0);
    assert!(v["min_clearance_m"].as_f64().unwrap() > 0.05);
    // Each recovery step is a row of poses.csv with its action, and a line of the log.
    let poses = std::fs::read_to_string(dir.path().join("poses.csv")).unwrap();
    let rows: Vec<&str> = poses
        .lines()
        .skip(1)
        .filter(|l| !l.ends_with(','))
        .collect();
    assert_eq!(rows.len() as u64, n, "{rows:?}");
    assert!(rows.iter().all(|r| ["recentre", "shorten", "retract"]
        .iter()
        .any(|a| r.ends_with(a))));
    let log = std::fs::read_to_string(dir.path().join("log.txt")).unwrap();
    assert_eq!(log.matches(": recover (").count() as u64, n);
    // The replay re-runs the refused step and the recovery ladder: the same steps.
    let r = json_stdout(
        stewart()
            .args(["climb", "replay", "--json"])
            .arg(dir.path())
            .arg("--scenario")
            .arg(on.path()),
    );
    assert_eq!(r["agree"], true, "{r}");
    assert_eq!(
        r["steps"].as_u64().unwrap() as usize,
        poses.lines().count() - 1,
        "{r}"
    );
}

#[test]
#[ignore = "24 palm climbs: run in release"]
fn twelve_seeds_of_the_palm_with_10_mm_range_noise() {
    // Without recovery seeds 2, 3, 5 and 11 stop with stroke_limit (2, 3, 5 at 12.6, 5.4
    // and 2.3 m); the other eight reach the top.
    let off = palm("0.010", "recovery = false");
    let on = palm("0.010", "");
    let mut stopped = Vec::new();
    for seed in 1..=12 {
        let v = climb(&off, seed, None);
        if v["stop_reason"] != "reached_top" {
            stopped.push(seed);
        }
        let v = climb(&on, seed, None);
        assert_eq!(v["stop_reason"], "reached_top", "seed {seed}: {v}");
        assert_eq!(v["stroke_violations"], 0, "seed {seed}");
    }
    assert_eq!(stopped, [2, 3, 5, 11]);
}

#[test]
fn both_singularity_measures_climb_the_builtin_palm_alike() {
    let legs = tempfile::tempdir().unwrap();
    let phi = tempfile::tempdir().unwrap();
    let a = climb(&palm("0.002", ""), 1, Some(legs.path()));
    let b = climb(
        &palm("0.002", "singularity = \"phi_q\""),
        1,
        Some(phi.path()),
    );
    for v in [&a, &b] {
        assert_eq!(v["stop_reason"], "reached_top", "{v}");
        assert_eq!(v["singular_configurations"], 0);
        assert_eq!(v["recoveries"], 0);
    }
    // Far from any singularity the measure does not change a single command.
    let read = |d: &tempfile::TempDir, f: &str| std::fs::read_to_string(d.path().join(f)).unwrap();
    assert_eq!(read(&legs, "commands.csv"), read(&phi, "commands.csv"));
    // poses.csv: the measures appended after the replay's columns.
    for d in [&legs, &phi] {
        let poses = read(d, "poses.csv");
        let header: Vec<&str> = poses.lines().next().unwrap().split(',').collect();
        assert_eq!(
            header[header.len() - 5..],
            [
                "s6_y_m",
                "legs_condition",
                "phi_q_condition",
                "phi_q_det",
                "recovery"
            ]
        );
        let n = header.len();
        for line in poses.lines().skip(1) {
            let c: Vec<&str> = line.split(',').collect();
            assert_eq!(c.len(), n);
            let legs: f64 = c[n - 4].parse().unwrap();
            let phi: f64 = c[n - 3].parse().unwrap();
            let det: f64 = c[n - 2].parse().unwrap();
            // The built-in palm stays near home: legs 2.4–4.6, φ_q 41–92, det φ_q > 1.7e4.
            assert!((2.0..5.0).contains(&legs), "{line}");
            assert!((40.0..100.0).contains(&phi), "{line}");
            assert!(det > 1e4, "{line}");
        }
    }
}

#[test]
fn an_unknown_singularity_measure_is_a_one_line_error() {
    let s = palm("0.002", "singularity = \"det\"");
    let e = one_line_error(
        stewart().args(["climb", "--scenario"]).arg(s.path()),
        2,
        "climb.singularity",
    );
    assert!(e.contains("\"det\"") && e.contains("legs, phi_q"), "{e}");
    assert!(e.contains(&s.path().display().to_string()), "{e}");
}
