//! `stewart suspension`: exit codes, one-line errors, files written, contract keys.

mod common;

use common::{json_stdout, stewart};
use serde_json::Value;
use std::fs;

fn json_of(args: &[&str]) -> Value {
    json_stdout(stewart().args(args))
}

fn number(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = x
            .get(p)
            .unwrap_or_else(|| panic!("missing key {}", path.join(".")));
    }
    let n = x
        .as_f64()
        .unwrap_or_else(|| panic!("{} is not a number: {x}", path.join(".")));
    assert!(n.is_finite(), "{} = {n}", path.join("."));
    n
}

fn check_summary(v: &Value) {
    for key in [
        "rms_position_m",
        "rms_orientation_deg",
        "peak_position_m",
        "peak_orientation_deg",
    ] {
        assert!(number(v, &["base", key]) >= 0.0);
    }
    for key in [
        "rms_position_error_m",
        "rms_orientation_error_deg",
        "peak_position_error_m",
        "peak_orientation_error_deg",
    ] {
        assert!(number(v, &["platform", key]) >= 0.0);
    }
    for key in [
        "duration_s",
        "min_cable_tension_n",
        "max_leg_stroke_used_m",
        "lowest_natural_frequency_hz",
        "energy_drift_relative",
    ] {
        number(v, &[key]);
    }
    assert!(v["meets_spec"].is_boolean());
    assert!(v["controller"].is_string());
}

#[test]
fn json_summary_has_the_contract_keys() {
    let v = json_of(&["suspension", "--duration", "1", "--json"]);
    check_summary(&v);
    assert_eq!(v["controller"], "fused");
    assert!((number(&v, &["duration_s"]) - 1.0).abs() < 1e-9);
    let f = number(&v, &["lowest_natural_frequency_hz"]);
    assert!((0.1..=0.3).contains(&f), "{f} Hz");
}

#[test]
fn every_controller_runs() {
    for c in ["none", "pd", "pd-predict", "kalman", "fused"] {
        let v = json_of(&[
            "suspension",
            "--duration",
            "0.5",
            "--controller",
            c,
            "--seed",
            "3",
            "--json",
        ]);
        check_summary(&v);
        assert_eq!(v["controller"], c);
        assert_eq!(v["seed"], 3);
    }
}

#[test]
fn out_dir_gets_summary_series_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    stewart()
        .args([
            "suspension",
            "--duration",
            "1",
            "--controller",
            "kalman",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    check_summary(&summary);
    let csv = fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "time_s");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 20, "20 Hz for 1 s");
    assert!(rows.iter().all(|r| r.split(',').count() == header.len()));
    for name in ["displacement.svg", "spectrum.svg"] {
        let svg = fs::read_to_string(out.join(name)).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("<text"),
            "{name} has no labels"
        );
    }
}

#[test]
fn compare_runs_all_controllers_on_the_same_wind() {
    let dir = tempfile::tempdir().unwrap();
    let v = json_of(&[
        "suspension",
        "compare",
        "--duration",
        "0.5",
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let cs = v["controllers"].as_array().unwrap();
    let names: Vec<&str> = cs
        .iter()
        .map(|c| c["controller"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["none", "pd", "pd-predict", "kalman", "fused"]);
    for c in cs {
        check_summary(c);
    }
    for name in [
        "summary.json",
        "compare.csv",
        "displacement.svg",
        "rms.svg",
        "spectrum.svg",
    ] {
        assert!(dir.path().join(name).exists(), "{name}");
    }
    let text = stewart()
        .args(["suspension", "compare", "--duration", "0.5"])
        .output()
        .unwrap();
    let table = String::from_utf8(text.stdout).unwrap();
    assert!(
        table.contains("kalman") && table.contains("recv rms"),
        "{table}"
    );
}

fn one_line_error(args: &[&str], code: i32, needle: &str) {
    common::one_line_error(stewart().args(args), code, needle);
}

#[test]
fn bad_input_is_one_clear_line_with_exit_2() {
    one_line_error(
        &["suspension", "--controller", "lqr"],
        2,
        "--controller = lqr is not one of none, pd, pd-predict, kalman, fused",
    );
    one_line_error(&["suspension", "--duration", "-1"], 2, "--duration = -1");
    one_line_error(
        &["suspension", "--scenario", "/nonexistent/s.toml"],
        2,
        "cannot read /nonexistent/s.toml",
    );
    let dir = tempfile::tempdir().unwrap();
    let builtin = include_str!("../../../scenarios/fast-feed.toml");
    let bad = dir.path().join("bad.toml");
    fs::write(
        &bad,
        builtin.replace("mean_speed = 20.0", "mean_speed = -3"),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", bad.to_str().unwrap()],
        2,
        "wind.mean_speed = -3 must be a finite number in [0, 100] m/s",
    );
    let typo = dir.path().join("typo.toml");
    fs::write(
        &typo,
        builtin.replace("turbulence_intensity", "turbulence_intensty"),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", typo.to_str().unwrap()],
        2,
        "unknown key wind.turbulence_intensty in [wind]",
    );
    let slack = dir.path().join("layout.toml");
    fs::write(&slack, builtin.replace("330.0]", "100.0]")).unwrap();
    one_line_error(
        &["suspension", "--scenario", slack.to_str().unwrap()],
        2,
        "a cable can only pull",
    );
}

#[test]
fn runs_too_large_to_allocate_are_refused_with_exit_2() {
    let builtin = include_str!("../../../scenarios/fast-feed.toml");
    let cases = [
        (
            builtin.replace("max_frequency_hz = 2.0", "max_frequency_hz = 1e9"),
            vec![],
            "wind.max_frequency_hz = 1e9 must be a finite number in (0, 1e6] Hz",
        ),
        (
            builtin.replace("latency_s = 0.24", "latency_s = 1e12"),
            vec![],
            "sensor.latency_s = 1e12 must be a finite number in [0, 1e6] s",
        ),
        (
            builtin
                .replace("rate_hz = 200.0", "rate_hz = 1e5")
                .replace("rate_hz = 600.0", "rate_hz = 1e6")
                .replace("output_rate_hz = 20.0", "output_rate_hz = 1e5"),
            vec!["--duration", "1e6"],
            "simulation.output_rate_hz = 100000 would record",
        ),
    ];
    for (text, extra, needle) in cases {
        assert_ne!(text, builtin, "{needle}: the replacement must apply");
        let file = common::toml_file(&text);
        let mut args = vec!["suspension", "--scenario", file.path().to_str().unwrap()];
        args.extend(extra);
        one_line_error(&args, 2, needle);
    }
}

#[test]
fn an_unstable_loop_stops_with_exit_1_and_says_why() {
    // The Kalman predictor with the total stations' fixes 0.6 s late: the loop
    // diverges within two seconds.
    let builtin = include_str!("../../../scenarios/fast-feed.toml");
    let text = builtin
        .replace("latency_s = 0.24\n", "latency_s = 0.6\n")
        .replace("controller = \"fused\"", "controller = \"kalman\"");
    assert_ne!(text, builtin);
    let file = common::toml_file(&text);
    let dir = tempfile::tempdir().unwrap();
    let out = stewart()
        .args(["suspension", "--duration", "3", "--scenario"])
        .arg(file.path())
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("error: ") && err.contains("simulation failed at t = "),
        "{err}"
    );
    assert!(!dir.path().join("summary.json").exists());
}

#[test]
fn envelope_cells_are_the_single_runs_of_their_wind_and_latency() {
    let dir = tempfile::tempdir().unwrap();
    let v = common::json_stdout(
        common::stewart()
            .args([
                "suspension",
                "envelope",
                "--winds",
                "10,20",
                "--latencies",
                "0.195,0.295",
                "--duration",
                "20",
                "--json",
                "--out",
            ])
            .arg(dir.path()),
    );
    assert_eq!(v["runs"], 4);
    assert_eq!(v["completed"], 4);
    assert_eq!(v["controllers"], serde_json::json!(["fused"]));
    assert_eq!(v["seeds"], serde_json::json!([1]));
    let grid = v["grid"].as_array().unwrap();
    let cell = |w: f64, l: f64| {
        grid.iter()
            .find(|c| c["wind_m_per_s"] == w && c["latency_s"] == l)
            .unwrap()
            .clone()
    };
    // A stronger wind moves the car farther: more error to cancel.
    let (calm, strong) = (cell(10.0, 0.195), cell(20.0, 0.195));
    assert!(strong["base_peak_position_m"].as_f64() > calm["base_peak_position_m"].as_f64());
    assert!(strong["rms_position_error_m"].as_f64() > calm["rms_position_error_m"].as_f64());
    // Each cell is exactly the plain run of the scenario with that wind and latency.
    let fast = include_str!("../../../scenarios/fast-feed.toml")
        .replacen("mean_speed = 20.0", "mean_speed = 10.0", 1)
        .replacen("latency_s = 0.24", "latency_s = 0.295", 1);
    let f = common::toml_file(&fast);
    let single = common::json_stdout(
        common::stewart()
            .args(["suspension", "--duration", "20", "--json", "--scenario"])
            .arg(f.path()),
    );
    let c = cell(10.0, 0.295);
    assert_eq!(
        c["rms_position_error_m"],
        single["platform"]["rms_position_error_m"]
    );
    assert_eq!(c["peak_leg_force_n"], single["sizing"]["peak_leg_force_n"]);
    assert_eq!(
        c["min_stroke_margin_m"],
        single["workspace"]["min_stroke_margin_m"]
    );
    let csv = std::fs::read_to_string(dir.path().join("envelope.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    let svg = std::fs::read_to_string(dir.path().join("envelope.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("against the mean wind"));
    let disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(disk["grid"], v["grid"]);
}

#[test]
fn envelope_over_controllers_and_seeds_reports_the_worst_seed_and_where_the_spec_is_lost() {
    let v = common::json_stdout(common::stewart().args([
        "suspension",
        "envelope",
        "--controller",
        "fused,none",
        "--seed",
        "1,7",
        "--winds",
        "10,20",
        "--latencies",
        "0.24",
        "--duration",
        "15",
        "--json",
    ]));
    assert_eq!(v["runs"], 8);
    assert_eq!(v["controllers"], serde_json::json!(["fused", "none"]));
    let grid = v["grid"].as_array().unwrap();
    let rms = |k: &str, w: f64, seed: u64| {
        grid.iter()
            .find(|c| c["controller"] == k && c["wind_m_per_s"] == w && c["seed"] == seed)
            .unwrap()["rms_position_error_m"]
            .as_f64()
            .unwrap()
    };
    // The two seeds are different winds: different errors.
    assert_ne!(rms("fused", 20.0, 1), rms("fused", 20.0, 7));
    // A seed-7 cell is the plain run with seed 7.
    let single = common::json_stdout(common::stewart().args([
        "suspension",
        "--duration",
        "15",
        "--seed",
        "7",
        "--json",
    ]));
    assert_eq!(
        rms("fused", 20.0, 7),
        single["platform"]["rms_position_error_m"].as_f64().unwrap()
    );
    let by = v["by_controller"].as_array().unwrap();
    let fused = by.iter().find(|c| c["controller"] == "fused").unwrap();
    let worst = fused["worst_over_seeds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["wind_m_per_s"] == 20.0)
        .unwrap();
    assert_eq!(
        worst["worst_rms_position_error_m"].as_f64().unwrap(),
        rms("fused", 20.0, 1).max(rms("fused", 20.0, 7))
    );
    assert_eq!(fused["meets_spec_everywhere"], true);
    assert_eq!(fused["spec_lost_at_wind_m_per_s"], serde_json::Value::Null);
    assert_eq!(fused["max_wind_meeting_spec_m_per_s"], 20.0);
    // With the legs locked the receivers ride the car: lost from the lightest wind.
    let none = by.iter().find(|c| c["controller"] == "none").unwrap();
    assert_eq!(none["meets_spec_everywhere"], false);
    assert_eq!(none["spec_lost_at_wind_m_per_s"], 10.0);
    assert_eq!(none["spec_lost_at_latency_s"], 0.24);
    assert_eq!(
        none["max_wind_meeting_spec_m_per_s"],
        serde_json::Value::Null
    );
}

#[test]
fn envelope_bad_lists_are_input_errors() {
    common::one_line_error(
        common::stewart().args(["suspension", "envelope", "--winds", "10,nan"]),
        2,
        "--winds: item 2 = NaN must be a finite number in [0.5, 60] m/s",
    );
    common::one_line_error(
        common::stewart().args(["suspension", "envelope", "--latencies", "-1"]),
        2,
        "--latencies: item 1 = -1 must be a finite number in [0, 2] s",
    );
}

#[test]
fn moving_cables_run_and_report_their_coupled_modes() {
    let v = json_of(&[
        "suspension",
        "--cables",
        "chain",
        "--cable-nodes",
        "6",
        "--duration",
        "1",
        "--controller",
        "none",
        "--json",
    ]);
    check_summary(&v);
    assert_eq!(v["modes"]["cable_model"], "chain");
    assert_eq!(v["modes"]["nodes"], 6);
    let f: Vec<f64> = v["modes"]["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(f.len() >= 12 && f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    // The cables' own first modes (a taut string, √(T/μ)/2L ≈ 0.1 Hz) come first.
    assert!((0.05..0.15).contains(&f[0]), "{f:?}");
    assert_eq!(number(&v, &["lowest_natural_frequency_hz"]), f[0]);
    assert!(number(&v, &["energy_drift_relative"]) < 1e-6);
    let q = json_of(&[
        "suspension",
        "--duration",
        "1",
        "--controller",
        "none",
        "--json",
    ]);
    assert_eq!(q["modes"]["cable_model"], "quasi-static");
    assert_eq!(q["modes"]["frequencies_hz"], q["natural_frequencies_hz"]);
}

#[test]
fn bad_cable_models_are_one_clear_line_with_exit_2() {
    one_line_error(
        &["suspension", "--cables", "elastic"],
        2,
        "--cables = \"elastic\" must be quasi-static or chain",
    );
    one_line_error(
        &["suspension", "--cables", "chain", "--cable-nodes", "1"],
        2,
        "cable_dynamics.nodes = 1 must be a whole number from 2 to 1000",
    );
    let dir = tempfile::tempdir().unwrap();
    let builtin = include_str!("../../../scenarios/fast-feed.toml");
    let bad = dir.path().join("bad.toml");
    fs::write(
        &bad,
        builtin.replace("model = \"quasi-static\"", "model = \"rigid\""),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", bad.to_str().unwrap()],
        2,
        "cable_dynamics.model",
    );
    let weightless = dir.path().join("weightless.toml");
    fs::write(
        &weightless,
        builtin
            .replace("model = \"quasi-static\"", "model = \"chain\"")
            .replacen("mass_per_length = 1.3", "mass_per_length = 0.0", 1),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", weightless.to_str().unwrap()],
        2,
        "cables[8].mass_per_length = 0 must be > 0 with cable_dynamics.model = \"chain\"",
    );
}

#[test]
fn moving_cables_too_coarse_a_step_stop_with_exit_1() {
    // The staggered coupling holds up to a 33 ms step on fast-feed's chains; at 20 Hz
    // (50 ms) it diverges and the run stops, naming the cable.
    let builtin = include_str!("../../../scenarios/fast-feed.toml");
    let text = builtin
        .replace("rate_hz = 200.0 ", "rate_hz = 20.0 ")
        .replace("rate_hz = 100.0", "rate_hz = 20.0");
    assert_ne!(text, builtin);
    let file = common::toml_file(&text);
    let out = stewart()
        .args(["suspension", "--cables", "chain", "--controller", "none"])
        .args(["--duration", "10", "--scenario"])
        .arg(file.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("error: ")
            && err.contains("simulation failed at t = ")
            && err.contains("cable "),
        "{err}"
    );
}

#[test]
fn a_tracked_run_reports_its_track_and_bad_tracking_is_one_clear_line() {
    let v = json_of(&[
        "suspension",
        "--scenario",
        "fast-feed-tracking",
        "--duration",
        "5",
        "--json",
    ]);
    check_summary(&v);
    assert_eq!(v["scenario"], "fast-feed-tracking");
    for key in [
        "sidereal_rate_rad_s",
        "angle_deg",
        "target_distance_m",
        "target_speed_m_s",
        "max_winch_travel_m",
        "max_winch_speed_m_s",
        "winch_work_j",
    ] {
        number(&v, &["tracking", key]);
    }
    // 5 s of the 30 s ramp: θ = ω (t/2 − T/(2π) sin(πt/T)).
    let (t, tr) = (5.0_f64, 30.0_f64);
    let theta = 7.292115e-5
        * (0.5 * t - tr / (2.0 * std::f64::consts::PI) * (std::f64::consts::PI * t / tr).sin());
    let angle = number(&v, &["tracking", "angle_deg"]);
    assert!((angle - theta.to_degrees()).abs() < 1e-12, "{angle}");
    assert!(json_of(&["suspension", "--duration", "2", "--json"])
        .get("tracking")
        .is_none());
    one_line_error(
        &[
            "suspension",
            "--scenario",
            "fast-feed-tracking",
            "--cables",
            "chain",
        ],
        2,
        "tracking: the winches drive the quasi-static cables",
    );
    let dir = tempfile::tempdir().unwrap();
    let builtin = include_str!("../../../scenarios/fast-feed-tracking.toml");
    let bad = dir.path().join("latitude.toml");
    fs::write(
        &bad,
        builtin.replace("latitude_deg = 25.647", "latitude_deg = 95"),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", bad.to_str().unwrap()],
        2,
        "tracking.latitude_deg = 95",
    );
    let shaken = dir.path().join("shaken.toml");
    fs::write(
        &shaken,
        format!("{builtin}\n[base_motion]\namplitude_m = [0.1, 0.0, 0.0]\nfrequency_hz = 0.1\n"),
    )
    .unwrap();
    one_line_error(
        &["suspension", "--scenario", shaken.to_str().unwrap()],
        2,
        "tracking: a tracked run hangs the car from its winched cables",
    );
}

#[test]
fn a_cable_layout_found_while_building_is_named_with_its_line() {
    // The first cable's anchor straight above its attachment: found when the cables are
    // designed, after the reader, and still placed at the anchor's line of the file.
    let text = stewart_formats::builtin::FAST_FEED.replacen(
        "anchor = [212.132, 212.132, 330.0]\nattachment = [1.4489, 0.3882, 0.5]",
        "anchor = [1.4489, 0.3882, 330.0]\nattachment = [1.4489, 0.3882, 0.5]",
        1,
    );
    assert_ne!(text, stewart_formats::builtin::FAST_FEED);
    let line = text
        .lines()
        .position(|l| l.starts_with("anchor = [1.4489"))
        .unwrap()
        + 1;
    let f = common::toml_file(&text);
    for args in [
        &["suspension", "--duration", "0.5", "--scenario"][..],
        &[
            "suspension",
            "envelope",
            "--winds",
            "5",
            "--latencies",
            "0.2",
            "--duration",
            "0.5",
            "--scenario",
        ][..],
    ] {
        let err = common::one_line_error(
            common::stewart().args(args).arg(f.path()),
            2,
            "cables[0].anchor: is straight above or below the cable's attachment",
        );
        assert!(
            err.contains(&format!(": line {line}: cables[0].anchor")),
            "{err}"
        );
    }
}

#[test]
fn leg_forces_count_tension_positive_as_the_sizing_table_does() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::stewart()
        .args(["suspension", "--duration", "4", "--json", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = common::json(&out.stdout);
    let csv = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for (i, leg) in v["sizing"]["legs"].as_array().unwrap().iter().enumerate() {
        let col = header
            .iter()
            .position(|h| *h == format!("f{}_n", i + 1))
            .unwrap();
        let f: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .collect();
        let (lo, hi) = f
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let pull = leg["peak_tension_n"].as_f64().unwrap();
        let push = leg["peak_compression_n"].as_f64().unwrap();
        // The table's peaks are over every step, the series a 20 Hz sample of them: within
        // them (to the series' 1 mN rounding), and the largest pull close to the peak.
        assert!(
            hi <= pull + 1e-3 && lo >= -push - 1e-3,
            "leg {}: [{lo}, {hi}] vs push {push}, pull {pull}",
            i + 1
        );
        assert!(hi > 0.8 * pull, "leg {}: {hi} vs {pull}", i + 1);
    }
}
