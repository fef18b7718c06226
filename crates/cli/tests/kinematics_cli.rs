//! The binary's kinematics commands and its handling of bad input.

mod common;

use common::{json_stdout, one_line_error, stewart, toml_file, usage_error};
use predicates::prelude::*;
use std::io::Write;

const SYMMETRIC: &str = r#"
[rings]
base_radius = 0.5
platform_radius = 0.3
base_half_angle_deg = 10.0
platform_half_angle_deg = 25.0
[actuators]
min_length = 0.4
max_length = 0.9
"#;

#[test]
fn ik_of_a_level_pose_matches_the_closed_form() {
    let g = toml_file(SYMMETRIC);
    let v = json_stdout(stewart().args([
        "ik",
        "--geometry",
        g.path().to_str().unwrap(),
        "--pose",
        "0,0,0.6,0,0,0",
        "--json",
    ]));
    let horizontal = (0.25f64 + 0.09 - 0.3 * 25f64.to_radians().cos()).sqrt();
    let expected = (horizontal * horizontal + 0.36).sqrt();
    for l in v["lengths"].as_array().unwrap() {
        assert!((l.as_f64().unwrap() - expected).abs() < 1e-14);
    }
    assert_eq!(v["within_limits"], true);
    // Level rings: every leg leans by atan(horizontal / height) at both joints.
    let lean = (horizontal / 0.6).atan().to_degrees();
    for key in ["universal_joint_angles_deg", "spherical_joint_angles_deg"] {
        for a in v[key].as_array().unwrap() {
            assert!((a.as_f64().unwrap() - lean).abs() < 1e-12, "{key}");
        }
    }
}

#[test]
fn ik_then_fk_round_trip_through_the_binary_for_every_method() {
    let lengths: Vec<String> =
        json_stdout(stewart().args(["ik", "--pose", "0.02,-0.01,0.64,3,-2,7", "--json"]))
            ["lengths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| format!("{:.17}", l.as_f64().unwrap()))
            .collect();
    let lengths = lengths.join(",");
    for method in ["newton", "constraints", "all"] {
        let v = json_stdout(stewart().args([
            "fk",
            "--lengths",
            &lengths,
            "--method",
            method,
            "--json",
        ]));
        assert_eq!(v["method"], method);
        let sols = v["solutions"].as_array().unwrap();
        let hit = sols.iter().any(|s| {
            let p = s["position"].as_array().unwrap();
            let d = [0.02, -0.01, 0.64]
                .iter()
                .zip(p)
                .map(|(a, b)| (a - b.as_f64().unwrap()).powi(2))
                .sum::<f64>()
                .sqrt();
            d < 1e-9 && s["residual"].as_f64().unwrap() <= 1e-12
        });
        assert!(hit, "{method}: generating pose not found in {v}");
        let q = sols[0]["quaternion"].as_array().unwrap();
        assert!(q[0].as_f64().unwrap() >= 0.0);
        if method == "all" {
            // The built-in robot's equal rings: fewer than 40 finite solutions, the others
            // at infinity; a run whose paths all end cleanly is not repeated.
            let count = |key: &str| v[key].as_u64().unwrap_or_else(|| panic!("{key} in {v}"));
            let (finite, diverged, failed, runs) = (
                count("finite_solutions"),
                count("paths_diverged"),
                count("paths_failed"),
                count("homotopy_runs"),
            );
            assert!((1..=3).contains(&runs), "{v}");
            if failed == 0 {
                assert_eq!((finite + diverged, runs), (40, 1), "{v}");
            }
            assert!(sols.len() as u64 <= finite, "{v}");
        }
    }
}

#[test]
fn batch_solves_rows_and_reports_time_and_failures() {
    let mut csv = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    writeln!(csv, "l1,l2,l3,l4,l5,l6").unwrap();
    writeln!(csv, "0.65,0.66,0.64,0.67,0.65,0.66").unwrap();
    writeln!(csv, "0.651,0.66,0.641,0.67,0.65,0.662").unwrap();
    // Within the stroke but unreachable: alternate legs at both ends of it.
    writeln!(csv, "0.45,0.85,0.45,0.85,0.45,0.85").unwrap();
    writeln!(csv, "0.65,0.66,0.64,0.67,0.65,0.66").unwrap();
    let v = json_stdout(stewart().args(["fk", "--batch", csv.path().to_str().unwrap(), "--json"]));
    assert_eq!(v["rows"], 4);
    assert_eq!(
        (v["solved"].as_u64(), v["failed"].as_u64()),
        (Some(3), Some(1))
    );
    assert_eq!(v["failures"][0]["line"], 4);
    assert!(v["solve_ns_per_item"].as_f64().unwrap() > 0.0);
    let poses = v["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 4);
    assert!(poses[2].is_null());
    // The row after the failure is solved too: the same lengths as row 1, the same pose.
    let (again, first) = (poses[3].as_array().unwrap(), poses[0].as_array().unwrap());
    for (a, b) in again.iter().zip(first) {
        let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    // The same solves as CSV to a file, and the JSON report alone on stdout.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("poses.csv");
    let r = json_stdout(
        stewart()
            .args([
                "fk",
                "--batch",
                csv.path().to_str().unwrap(),
                "--json",
                "--out",
            ])
            .arg(&out),
    );
    assert!(r.get("poses").is_none());
    assert_eq!(r["failed"], 1);
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(lines[0].starts_with("x,y,z,roll_deg"));
    assert!(lines[3].ends_with(",failed") && lines[4].ends_with(",ok"));
}

/// A row outside the actuator limits is bad input, as it is for `--lengths`: refused with
/// its line before anything is written.
#[test]
fn batch_rows_outside_the_limits_are_refused_before_any_output() {
    let mut csv = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    writeln!(csv, "0.65,0.66,0.64,0.67,0.65,0.66").unwrap();
    writeln!(csv, "0.65,0.66,0.64,0.67,0.65,3.0").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("poses.csv");
    let mut cmd = stewart();
    cmd.args(["fk", "--batch", csv.path().to_str().unwrap(), "--out"])
        .arg(&out);
    one_line_error(
        &mut cmd,
        2,
        "line 2: l6 = 3 m is outside the actuator limits",
    );
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

#[test]
fn bad_input_gives_one_error_line_and_exit_code_2() {
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["ik".into(), "--pose".into(), "0,0,0.6,0,0".into()],
            "expected 6",
        ),
        (
            vec!["ik".into(), "--pose".into(), "0,0,nan,0,0,0".into()],
            "finite",
        ),
        (
            vec![
                "fk".into(),
                "--lengths".into(),
                "0.6,0.6,-0.6,0.6,0.6,0.6".into(),
            ],
            "l3",
        ),
        (
            vec![
                "fk".into(),
                "--lengths".into(),
                "0.6,0.6,x,0.6,0.6,0.6".into(),
            ],
            "not a number",
        ),
        (
            vec![
                "ik".into(),
                "--geometry".into(),
                "/nonexistent/g.toml".into(),
                "--pose".into(),
                "0,0,0.6,0,0,0".into(),
            ],
            "cannot read",
        ),
    ];
    for (args, needle) in cases {
        one_line_error(stewart().args(&args), 2, needle);
    }
    usage_error(
        stewart().args([
            "fk",
            "--lengths",
            "0.6,0.6,0.6,0.6,0.6,0.6",
            "--method",
            "magic",
        ]),
        "magic",
    );
    usage_error(stewart().args(["frobnicate"]), "frobnicate");
}

#[test]
fn bad_geometry_files_name_the_file_and_field() {
    let cases = [
        ("[joints]\nbase = [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,1,0]]\nplatform = [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,1,0],[3,3,0]]\n", "joints.base has 5 joints"),
        ("[rings]\nbase_radius = -0.5\nplatform_radius = 0.3\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n", "rings.base_radius = -0.5"),
        ("[rings]\nbase_radius = 0.5\nplatform_radius = 0.3\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n[actuators]\nmin_length = 0.9\nmax_length = 0.4\n", "max_length = 0.4"),
        ("[rings]\nbase_radius = 0.5\nplatform_radius = 0.3\nbase_half_angle_deg = 10\nplatform_half_angle = 20\n", "platform_half_angle"),
        ("[rings\nbase_radius = 0.5", "line 1"),
        ("[joints]\nbase = [[0,0,0],[0,0,0],[0,1,0],[1,1,0],[2,1,0],[3,1,0]]\nplatform = [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[2,1,0],[3,3,0]]\n", "coincide"),
    ];
    for (text, needle) in cases {
        let g = toml_file(text);
        let path = g.path().to_str().unwrap().to_string();
        let err = one_line_error(
            stewart().args(["ik", "--geometry", &path, "--pose", "0,0,0.6,0,0,0"]),
            2,
            needle,
        );
        assert!(err.contains(path.as_str()), "{err}");
    }
}

#[test]
fn unreachable_lengths_exit_with_code_1() {
    // Within wide actuator limits, but no pose has five legs of 0.6 m and one of 3 m.
    let g = toml_file(&SYMMETRIC.replace("max_length = 0.9", "max_length = 5.0"));
    stewart()
        .args([
            "fk",
            "--geometry",
            g.path().to_str().unwrap(),
            "--lengths",
            "0.6,0.6,0.6,0.6,0.6,3",
        ])
        .assert()
        .code(1)
        .stderr(predicate::str::starts_with("error: forward kinematics"));
}

#[test]
fn bench_prints_the_contract_keys() {
    let v = json_stdout(stewart().args(["bench", "--poses", "20", "--json"]));
    for k in [
        "ik_ns",
        "fk_newton_warm_ns",
        "fk_newton4_warm_ns",
        "fk_newton_cold_ns",
        "fk_constraints_us",
        "fk_all_ms",
    ] {
        assert!(v[k].as_f64().unwrap() > 0.0, "{k}");
    }
}

#[test]
fn fk_refuses_lengths_outside_the_actuator_limits() {
    stewart()
        .args(["fk", "--lengths", "3,3,3,3,3,3"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains(
            "l1 = 3 m is outside the actuator limits [0.45, 0.85]",
        ));
}

#[test]
fn nan_in_a_geometry_file_names_the_joint() {
    let g = toml_file("[joints]\nbase = [[0.5,0,0],[0,0.5,0],[-0.5,0,0],[0,-0.5,0],[0.3,0.3,0],[-0.3,0.3,0]]\nplatform = [[0.5,0,0],[0,0.5,0],[-0.5,0,0],[0,-0.5,0],[0.3,nan,0],[-0.3,0.3,0]]\n");
    stewart()
        .args([
            "ik",
            "--geometry",
            g.path().to_str().unwrap(),
            "--pose",
            "0,0,0.6,0,0,0",
        ])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("joints.platform[4][1]"));
}

#[test]
fn batch_writes_csv_with_header_guesses_and_out_file() {
    let ik = |pose: &str| -> Vec<f64> {
        json_stdout(stewart().args(["ik", "--pose", pose, "--json"]))["lengths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let a = ik("0.01,0,0.62,1,0,2");
    let b = ik("0,0.02,0.66,0,-2,5");
    let row = |l: &[f64]| {
        l.iter()
            .map(|v| format!("{v:.17}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let mut csv = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    writeln!(csv, "l1,l2,l3,l4,l5,l6,x,y,z,roll,pitch,yaw").unwrap();
    writeln!(csv, "{}", row(&a)).unwrap();
    writeln!(csv, "{},0,0.02,0.66,0,-2,5", row(&b)).unwrap();
    // A malformed first data row is an error, not a second header.
    let mut bad = tempfile::Builder::new().suffix(".csv").tempfile().unwrap();
    writeln!(bad, "0.65x,0.66,0.64,0.67,0.65,0.66").unwrap();
    stewart()
        .args(["fk", "--batch", bad.path().to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("line 1"));
    // CSV on stdout.
    let out = stewart()
        .args(["fk", "--batch", csv.path().to_str().unwrap()])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0].starts_with("x,y,z,roll_deg"));
    let cells: Vec<f64> = lines[2]
        .split(',')
        .take(6)
        .map(|c| c.parse().unwrap())
        .collect();
    for (got, want) in cells.iter().zip([0.0, 0.02, 0.66, 0.0, -2.0, 5.0]) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
    // --out writes the same CSV to a file, constraints method too.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("poses.csv");
    stewart()
        .args([
            "fk",
            "--batch",
            csv.path().to_str().unwrap(),
            "--method",
            "constraints",
            "--out",
            path.to_str().unwrap(),
        ])
        .assert()
        .success();
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written.lines().count(), 3);
    assert!(written.lines().all(|l| !l.ends_with("failed")));
}

/// Identical parallel rings at lengths 1: the only pose, ring 2 straight above ring 1, is
/// singular (all legs parallel). `--method all` finds no real mode there and says so with
/// exit code 1 instead of an empty success.
#[test]
fn all_modes_without_a_real_solution_is_a_failed_computation() {
    let g = toml_file(
        "[joints]\nbase = [[1,0,0],[0,1,0],[-1,0,0],[0,-1,0],[0.7,0.7,0],[-0.7,0.7,0]]\nplatform = [[1,0,0],[0,1,0],[-1,0,0],[0,-1,0],[0.7,0.7,0],[-0.7,0.7,0]]\n",
    );
    let mut cmd = stewart();
    cmd.args(["fk", "--geometry", g.path().to_str().unwrap()])
        .args(["--lengths", "1,1,1,1,1,1", "--method", "all", "--json"]);
    one_line_error(&mut cmd, 1, "no real assembly mode");
}

#[test]
fn fk_all_names_its_method_and_the_modes_with_the_legs_between_the_rings() {
    let args = [
        "fk",
        "--lengths",
        "0.6,0.6,0.6,0.6,0.6,0.6",
        "--method",
        "all",
    ];
    let out = common::stewart().args(args).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("method: all, 2 solution(s)"), "{text}");
    let v = common::json_stdout(common::stewart().args(args).arg("--json"));
    let sols = v["solutions"].as_array().unwrap();
    // Equal legs, level rings: the pose above ring 1 and its mirror image below it; only
    // the first has its legs between the rings (joint angles below 90°).
    let above: Vec<usize> = (0..sols.len())
        .filter(|&k| sols[k]["xyz_rpy_deg"][2].as_f64().unwrap() > 0.0)
        .collect();
    assert_eq!(above.len(), 1);
    assert_eq!(v["between_rings"], serde_json::json!(above));
    let marked: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("legs between the rings"))
        .collect();
    assert_eq!(marked.len(), 1);
    assert!(marked[0].starts_with(&format!("#{}:", above[0])), "{text}");
}
