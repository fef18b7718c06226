//! `stewart climb`, `stewart climb sweep` and `stewart climb envelope` through the binary: files,
//! JSON keys, exit codes and one-line errors.

mod common;

use common::{json_stdout, one_line_error, stewart, toml_file};
use predicates::prelude::*;

/// The contract's summary keys.
const KEYS: [&str; 15] = [
    "reached_top",
    "structure_length_m",
    "climbed_length_m",
    "cycles",
    "semicycles",
    "duration_s",
    "mean_speed_m_per_min",
    "max_centering_error_m",
    "rms_centering_error_m",
    "min_clearance_m",
    "stroke_violations",
    "singular_configurations",
    "fk_failures",
    "max_condition_number",
    "stop_reason",
];

fn assert_contract_keys(v: &serde_json::Value) {
    for k in KEYS {
        let x = &v[k];
        assert!(!x.is_null(), "missing or non-finite {k}: {v}");
        if let Some(f) = x.as_f64() {
            assert!(f.is_finite(), "{k} = {f}");
        }
    }
}

/// `stewart climb --json --structure FILE`: its summary, checked for the contract's keys.
fn climb_structure(file: &tempfile::NamedTempFile) -> serde_json::Value {
    let v = json_stdout(
        stewart()
            .args(["climb", "--json", "--structure"])
            .arg(file.path()),
    );
    assert_contract_keys(&v);
    v
}

#[test]
fn pipe_climb_writes_every_file_and_the_contract_keys() {
    let dir = tempfile::tempdir().unwrap();
    let v = json_stdout(
        stewart()
            .args(["climb", "--scenario", "pipe", "--json", "--out"])
            .arg(dir.path()),
    );
    assert_contract_keys(&v);
    assert_eq!(v["reached_top"], true);
    assert_eq!(v["stop_reason"], "reached_top");
    assert_eq!(v["stroke_violations"], 0);
    assert_eq!(v["fk_failures"], 0);
    // The same document on disk.
    let disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(disk, v);
    let commands = std::fs::read_to_string(dir.path().join("commands.csv")).unwrap();
    let mut lines = commands.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,clamp1,clamp2,l1,l2,l3,l4,l5,l6,phase")
    );
    // Every command is within the built-in robot's stroke [0.45, 0.85] m, with at least one
    // ring clamped at all times; the pipe is only climbed, to where the rangers find its
    // end and the upper ring steps back (phase `top`).
    let mut n = 0;
    let mut phases = Vec::new();
    for line in lines {
        let (numbers, phase) = line.rsplit_once(',').unwrap();
        if phases.last() != Some(&phase.to_string()) {
            phases.push(phase.to_string());
        }
        let f: Vec<f64> = numbers.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 9);
        assert!(f[1] + f[2] >= 1.0, "no ring clamped: {line}");
        assert!(f[3..].iter().all(|l| (0.45..=0.85).contains(l)), "{line}");
        n += 1;
    }
    assert_eq!(phases, ["climb", "top"]);
    assert!(n > 100);
    let poses = std::fs::read_to_string(dir.path().join("poses.csv")).unwrap();
    assert!(poses.starts_with("time_s,semicycle,step,moving_ring,ring1_x"));
    assert_eq!(
        poses.lines().count() as u64,
        v["steps"].as_u64().unwrap() + 1
    );
    let forces = std::fs::read_to_string(dir.path().join("forces.csv")).unwrap();
    assert!(forces.starts_with("time_s,semicycle,phase,ring,f1_n"));
    // One holding row per step, one row per clamping with both rings clamped.
    assert_eq!(
        forces.lines().filter(|l| l.contains(",holding,")).count() as u64,
        v["steps"].as_u64().unwrap()
    );
    for svg in [
        "path.svg",
        "legs.svg",
        "centering.svg",
        "forces.svg",
        "sensing.svg",
        "prediction.svg",
    ] {
        let text = std::fs::read_to_string(dir.path().join(svg)).unwrap();
        assert!(text.starts_with("<svg") && text.contains("<text"), "{svg}");
    }
}

#[test]
fn human_output_without_json() {
    stewart()
        .args(["climb", "--scenario", "pipe"])
        .assert()
        .success()
        .stdout(predicate::str::contains("climb pipe: reached_top"));
}

#[test]
fn both_forward_kinematics_give_the_same_climb() {
    let run = |fk: &str| {
        json_stdout(stewart().args(["climb", "--scenario", "elbow", "--json", "--fk", fk]))
    };
    let (a, b) = (run("newton"), run("constraints"));
    for k in [
        "steps",
        "semicycles",
        "reached_top",
        "stop_reason",
        "fk_failures",
    ] {
        assert_eq!(a[k], b[k], "{k}");
    }
    for k in ["max_centering_error_m", "min_clearance_m", "duration_s"] {
        let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-9 * (1.0 + x.abs()), "{k}: {x} vs {y}");
    }
}

#[test]
fn polyline_structure_file_replaces_the_scenario_structure() {
    let t = toml_file(
        "kind = \"polyline\"\ncenterline = [[0.0, 0.0, 0.0], [0.0, 0.1, 1.5], [0.2, 0.2, 3.0], [0.3, 0.2, 4.0]]\nradius = 0.18\n",
    );
    let v = climb_structure(&t);
    assert_eq!(v["reached_top"], true);
    let len = v["structure_length_m"].as_f64().unwrap();
    assert!(len > 4.0 && len < 4.2, "{len}");
}

/// `stewart climb --structure FILE` fails with `code` and one line containing `needle`.
fn structure_error(file: &tempfile::NamedTempFile, code: i32, needle: &str) {
    one_line_error(
        stewart().args(["climb", "--structure"]).arg(file.path()),
        code,
        needle,
    );
}

#[test]
fn bad_structure_values_name_file_field_and_value() {
    let t = toml_file("kind = \"straight\"\nlength = 5.0\nradius = -0.2\n");
    let name = t.path().display().to_string();
    structure_error(
        &t,
        2,
        &format!("error: {name}: line 3: radius = -0.2 must be a finite number in (0, 2] m"),
    );
    let t = toml_file("kind = \"straight\"\nlength = 5.0\nradius = 0.2\ncolour = \"red\"\n");
    structure_error(&t, 2, "colour");
    let t = toml_file("kind = \"polyline\"\ncenterline = [[0.0, 0.0, 0.0]]\nradius = 0.2\n");
    structure_error(&t, 2, "at least 2 points");
}

/// `[joint_limits]` narrows the joints' range: the summary reports the largest angles met,
/// which stay within it, and a range that is no range is refused with its key.
#[test]
fn joint_limits_from_the_scenario_bound_the_joint_angles() {
    let base = "[structure]\nkind = \"straight\"\nlength = 3.0\nradius = 0.2\n[joint_limits]\n";
    let s = toml_file(&format!(
        "{base}universal_deg = 26.0\nspherical_deg = 27.0\n"
    ));
    let v = json_stdout(
        stewart()
            .args(["climb", "--json", "--scenario"])
            .arg(s.path()),
    );
    assert_eq!(v["reached_top"], true);
    assert_eq!(v["joint_limit_violations"], 0);
    let (u, sph) = (
        v["max_universal_joint_angle_deg"].as_f64().unwrap(),
        v["max_spherical_joint_angle_deg"].as_f64().unwrap(),
    );
    // At home the legs already lean 23.5° at both ends.
    assert!(
        (23.0..=26.0).contains(&u) && (23.0..=27.0).contains(&sph),
        "{u} {sph}"
    );
    let bad = toml_file(&format!("{base}universal_deg = 95.0\n"));
    let name = bad.path().display().to_string();
    stewart()
        .args(["climb", "--scenario"])
        .arg(bad.path())
        .assert()
        .code(2)
        .stderr(predicate::eq(format!(
            "error: {name}: line 6: joint_limits.universal_deg = 95 must be a finite number in [1, 90] deg\n"
        )));
}

#[test]
fn bad_scenario_files_are_one_line_input_errors() {
    let s = toml_file("[structure]\nkind = \"straight\"\nlength = 5.0\nradius = 0.2\n[sensors]\nnoise_sigma = -3.0\n");
    let name = s.path().display().to_string();
    stewart()
        .args(["climb", "--scenario"])
        .arg(s.path())
        .assert()
        .code(2)
        .stderr(predicate::eq(format!(
            "error: {name}: line 6: sensors.noise_sigma = -3 must be a finite number in [0, 0.05] m\n"
        )));
    let s = toml_file(
        "[structure]\nkind = \"straight\"\nlength = 5.0\nradius = 0.2\n[climb]\ndelta = \"big\"\n",
    );
    stewart()
        .args(["climb", "--scenario"])
        .arg(s.path())
        .assert()
        .code(2)
        .stderr(predicate::str::contains("line 6"));
    stewart()
        .args(["climb", "--scenario", "/nonexistent/s.toml"])
        .assert()
        .code(2);
    stewart()
        .args(["climb", "--scenario", "pipe", "--fk", "euler"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--fk"));
}

#[test]
fn a_trunk_too_thick_for_the_rings_is_a_clean_failure() {
    let t = toml_file("kind = \"straight\"\nlength = 5.0\nradius = 0.34\n");
    structure_error(
        &t,
        2,
        "structure.radius = 0.34 with bark up to 0 m must be < ring.inner_radius = 0.33 m",
    );
}

#[test]
fn a_bend_outside_the_envelope_stops_with_a_reason() {
    // A thick pipe (0.54 m) in a 1 m bend (envelope: 4 m): the tilted ring touches it and
    // the climb stops cleanly, saying why.
    let t = toml_file("kind = \"arc\"\nlead_in = 1.0\nbend_radius = 1.0\nangle_deg = 90.0\nlead_out = 1.0\nradius = 0.27\n");
    // A mission short of its goal exits 1, its summary printed all the same.
    let out = stewart()
        .args(["climb", "--json", "--structure"])
        .arg(t.path())
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.starts_with("error: climb ") && err.contains("stopped short of its goal: collision"),
        "{err}"
    );
    let v = common::json(&out.stdout);
    assert_contract_keys(&v);
    assert_eq!(v["reached_top"], false);
    assert_eq!(v["stop_reason"], "collision");
}

#[test]
fn small_sweep_reports_its_success_rate() {
    let dir = tempfile::tempdir().unwrap();
    let v = json_stdout(
        stewart()
            .args(["climb", "sweep", "--count", "3", "--json", "--out"])
            .arg(dir.path()),
    );
    assert_eq!(v["trunks"], 3);
    assert_eq!(v["success_rate"], 1.0);
    assert_eq!(v["stroke_violations"], 0);
    assert_eq!(v["collisions"], 0);
    let csv = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4);
    stewart()
        .args(["climb", "sweep", "--count", "0"])
        .assert()
        .code(2);
}

/// `stewart climb envelope --seeds 1 --first-seed 1 --json [--out DIR]`: one seed, so
/// that each trial is one climb; seed 1, whose thinnest trunk lies inside the bracket
/// (seed 0 climbs even a 2 mm rod: near the rangers' limit the noise decides).
fn envelope_json(out: Option<&std::path::Path>) -> serde_json::Value {
    let mut cmd = stewart();
    cmd.args([
        "climb",
        "envelope",
        "--seeds",
        "1",
        "--first-seed",
        "1",
        "--json",
    ]);
    if let Some(d) = out {
        cmd.arg("--out").arg(d);
    }
    json_stdout(&mut cmd)
}

#[test]
fn envelope_reports_each_limit_against_the_design_envelope() {
    let dir = tempfile::tempdir().unwrap();
    let v = envelope_json(Some(dir.path()));
    // The design envelope of SCENARIOS: trunks 0.25–0.50 m with ±10 % diameter changes,
    // bends down to 4 m, leans up to 20°.
    for (key, design) in [
        ("diameter_min_m", 0.25 * 0.9),
        ("diameter_max_m", 0.50 * 1.1),
        ("min_bend_radius_m", 4.0),
        ("max_lean_deg", 20.0),
    ] {
        let l = &v[key];
        assert!(
            (l["design"].as_f64().unwrap() - design).abs() < 1e-12,
            "{key}: {l}"
        );
        assert_eq!(l["bracket"].as_array().map(Vec::len), Some(2), "{key}");
        assert!(l.get("binding").is_some(), "{key}");
        assert_eq!(l["meets_design"], true, "{key}: {l}");
        assert_eq!(l["value"], l["passed"], "{key}");
    }
    assert_eq!(v["meets_design_envelope"], true);
    for key in ["diameter_min_m", "diameter_max_m", "min_bend_radius_m"] {
        let l = &v[key];
        assert_eq!(l["bound"], "found", "{key}: {l}");
        let (p, f) = (l["passed"].as_f64().unwrap(), l["failed"].as_f64().unwrap());
        assert!(
            (p - f).abs() <= l["tolerance"].as_f64().unwrap(),
            "{key}: {l}"
        );
        assert!(!l["binding"].as_str().unwrap().is_empty());
    }
    // A 0.50 m trunk bends the rings into it below about 1 m of bend radius (the 1 m arc
    // of a 0.54 m pipe collides, see above); the thickest trunk is thinner than the 0.66 m
    // opening.
    assert_eq!(v["min_bend_radius_m"]["binding"], "collision");
    let bend = v["min_bend_radius_m"]["value"].as_f64().unwrap();
    assert!(bend > 0.5 && bend < 2.0, "{bend}");
    assert!(v["diameter_max_m"]["value"].as_f64().unwrap() < 0.66);
    // The climb's kinematics do not see gravity: the lean is only bounded by its bracket.
    let lean = &v["max_lean_deg"];
    assert_eq!(lean["bound"], "beyond_bracket");
    assert_eq!(lean["value"], 80.0);
    assert!(lean["binding"].is_null() && lean["failed"].is_null());
    assert!(v["wall_s"].as_f64().unwrap() > 0.0);
    // Every climb is a row of envelope.csv; the summary on disk is the document printed.
    let csv = std::fs::read_to_string(dir.path().join("envelope.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("quantity,value,seed,passed,stop_reason,min_clearance_m,max_centering_error_m,max_tilt_deg,climbed_length_m,peak_leg_force_n,peak_clamp_normal_force_n")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len() as u64, v["trials"].as_u64().unwrap());
    let tried = |key: &str| rows.iter().filter(|r| r.starts_with(key)).count() as u64;
    for key in [
        "diameter_min_m",
        "diameter_max_m",
        "min_bend_radius_m",
        "max_lean_deg",
    ] {
        assert_eq!(tried(key), v[key]["trials"].as_u64().unwrap(), "{key}");
    }
    let disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(disk, v);
    let svg = std::fs::read_to_string(dir.path().join("envelope.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("smallest bend radius"));
}

#[test]
fn the_diameters_found_are_what_single_climbs_of_those_trunks_give() {
    // With one seed every trial is a plain climb with that seed of a straight trunk with
    // bark of the same seed: the polyline structure file of `stewart climb` builds the same
    // trunk.
    let v = envelope_json(None);
    let seed = v["first_seed"].to_string();
    for key in ["diameter_max_m", "diameter_min_m"] {
        let l = &v[key];
        let trunk = |d: f64| {
            toml_file(&format!(
                "kind = \"polyline\"\ncenterline = [[0.0, 0.0, 0.0], [0.0, 0.0, {}]]\nradius = {}\nroughness_rms = {}\nseed = {seed}\n",
                v["trunk_length_m"], d / 2.0, v["roughness_rms_m"]
            ))
        };
        let climb_at = |d: f64, code: i32| {
            let t = trunk(d);
            common::json_stdout_code(
                stewart()
                    .args(["climb", "--seed", &seed, "--json", "--structure"])
                    .arg(t.path()),
                code,
            )
        };
        let inside = climb_at(l["passed"].as_f64().unwrap(), 0);
        assert_eq!(inside["reached_top"], true, "{key}: {inside}");
        assert_eq!(inside["stroke_violations"], 0);
        assert!(inside["min_clearance_m"].as_f64().unwrap() > 0.0);
        let failed = l["failed"].as_f64().unwrap();
        if l["binding"].as_str().unwrap().starts_with("installation") {
            // The thinnest trunk is bounded by the clamps' reach: the robot cannot even be
            // installed on a thinner one, a computation that cannot succeed (exit 1).
            let t = trunk(failed);
            one_line_error(
                stewart()
                    .args(["climb", "--seed", &seed, "--json", "--structure"])
                    .arg(t.path()),
                1,
                "cannot clamp the structure",
            );
        } else {
            let outside = climb_at(failed, 1);
            // It fails (it may get within the top margin before it does).
            assert_ne!(outside["stop_reason"], "reached_top", "{key}: {outside}");
            assert_eq!(outside["stop_reason"], l["binding"], "{key}");
        }
    }
    // The thinnest trunk found is twice the pads' reach (0.09 m), to the search's 2 mm.
    let thin = v["diameter_min_m"]["passed"].as_f64().unwrap();
    assert!((0.18..=0.182).contains(&thin), "{thin}");
}

#[test]
fn envelope_bad_options_are_one_line_input_errors() {
    one_line_error(
        stewart().args(["climb", "envelope", "--seeds", "0"]),
        2,
        "--seeds = 0 must be in 1..=1000",
    );
    one_line_error(
        stewart().args(["climb", "envelope", "--first-seed", "18446744073709551615"]),
        2,
        "--first-seed = 18446744073709551615",
    );
    let rings = "[rings]\nbase_radius = 0.5\nplatform_radius = 0.5\nbase_half_angle_deg = 15.0\nplatform_half_angle_deg = 15.0\n";
    let no_stroke = toml_file(rings);
    one_line_error(
        stewart()
            .args(["climb", "envelope", "--geometry"])
            .arg(no_stroke.path()),
        2,
        "has no actuator stroke",
    );
    // Joints at 0.30 m from the axis stand inside the rangers (0.36 m) and the ring body.
    let small = toml_file(&format!(
        "{}[actuators]\nmin_length = 0.45\nmax_length = 0.85\n",
        rings.replace("0.5\n", "0.3\n")
    ));
    one_line_error(
        stewart()
            .args(["climb", "envelope", "--geometry"])
            .arg(small.path()),
        2,
        "joint a_1 lies 0.3000 m from the ring axis, inside the rangers' sensors.mount_radius = 0.36 m",
    );
    one_line_error(
        stewart().args(["climb", "envelope", "--geometry", "no-such-file.toml"]),
        2,
        "no-such-file.toml",
    );
}

#[test]
fn envelope_table_and_a_geometry_that_climbs_nothing() {
    stewart()
        .args(["climb", "envelope", "--seeds", "1", "--first-seed", "1"])
        .assert()
        .success()
        .stdout(predicate::str::contains("largest trunk diameter"))
        .stdout(predicate::str::contains("meets the design envelope: yes"));
    // A 3 cm stroke cannot lift a ring past the seed's step-5 margin: every search fails at
    // its easy end, which is a finding, not an error.
    let g = toml_file(
        "[rings]\nbase_radius = 0.5\nplatform_radius = 0.5\nbase_half_angle_deg = 15.0\nplatform_half_angle_deg = 15.0\n[actuators]\nmin_length = 0.60\nmax_length = 0.63\n",
    );
    let v = json_stdout(
        stewart()
            .args(["climb", "envelope", "--seeds", "1", "--json", "--geometry"])
            .arg(g.path()),
    );
    assert_eq!(v["meets_design_envelope"], false);
    assert_eq!(v["trials"], 4);
    for key in [
        "diameter_min_m",
        "diameter_max_m",
        "min_bend_radius_m",
        "max_lean_deg",
    ] {
        assert_eq!(v[key]["bound"], "fails_at_easy_end", "{key}");
        assert!(v[key]["value"].is_null());
        assert_eq!(v[key]["binding"], "stroke_limit", "{key}");
    }
    assert_eq!(v["geometry"], g.path().display().to_string());
}

#[test]
fn the_correction_is_replayed_from_poses_csv() {
    // poses.csv carries each step's ranges and the deviation the correction found: the
    // circle through the three sensed points (seed eq. 5), recomputed here from the file
    // by the circumcentre formula, is the deviation written beside them.
    let dir = tempfile::tempdir().unwrap();
    stewart()
        .args(["climb", "--scenario", "pipe", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    let text = std::fs::read_to_string(dir.path().join("poses.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (mount, azimuths) = (0.36f64, [90.0f64, 210.0, 330.0]);
    let mut checked = 0;
    for line in lines {
        let c: Vec<&str> = line.split(',').collect();
        if c[col("correction")] != "three_points" {
            continue;
        }
        let moving: usize = c[col("moving_ring")].parse().unwrap();
        let p: Vec<(f64, f64)> = (0..3)
            .map(|k| {
                let d: f64 = c[col(&format!("d{}", 3 * (moving - 1) + k + 1))]
                    .parse()
                    .unwrap();
                let a = azimuths[k].to_radians();
                ((mount - d) * a.cos(), (mount - d) * a.sin())
            })
            .collect();
        let (ax, ay, bx, by, cx, cy) = (p[0].0, p[0].1, p[1].0, p[1].1, p[2].0, p[2].1);
        let dd = 2.0 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
        let (a2, b2, c2) = (ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy);
        let ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / dd;
        let uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / dd;
        let dx: f64 = c[col("dx_m")].parse().unwrap();
        let dy: f64 = c[col("dy_m")].parse().unwrap();
        let r: f64 = c[col("radius_m")].parse().unwrap();
        assert!((ux - dx).abs() < 1e-12 && (uy - dy).abs() < 1e-12, "{line}");
        assert!(((ax - ux).hypot(ay - uy) - r).abs() < 1e-12, "{line}");
        checked += 1;
    }
    assert!(checked > 50, "{checked} steps replayed");
}

/// A short pipe climbed, turned by 20° at the top and descended: every phase occurs.
const TURN_AND_DESCEND: &str = r#"
name = "pipe-turn-descend"
seed = 3
[structure]
kind = "straight"
length = 1.6
radius = 0.2
[sensors]
noise_sigma = 0.002
[climb]
turn_deg = 20.0
descend = true
"#;

/// Runs `stewart climb` with `args` into a new directory.
fn climb_into(args: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    stewart()
        .arg("climb")
        .args(args)
        .arg("--out")
        .arg(dir.path())
        .assert()
        .success();
    dir
}

/// `stewart climb replay DIR --json`: exit code and the JSON report.
fn replay_json(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, serde_json::Value, String) {
    let out = stewart()
        .args(["climb", "replay", "--json"])
        .arg(dir)
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    (out.status.code(), common::json(&out.stdout), err)
}

/// The data rows of a CSV file and the index of each header name.
fn csv_rows(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn replay_of_a_run_agrees_bit_for_bit() {
    // The palm with its range noise (fallbacks included) and the turning, descending pipe:
    // the correction and prediction re-run from poses.csv give the logged values exactly.
    let scenario = toml_file(TURN_AND_DESCEND);
    for args in [
        vec!["--scenario", "palm"],
        vec!["--scenario", scenario.path().to_str().unwrap()],
    ] {
        let dir = climb_into(&args);
        let (code, v, err) = replay_json(dir.path(), &args);
        assert_eq!(code, Some(0), "{args:?}: {err}\n{v}");
        assert_eq!(v["agree"], true);
        let (_, rows) = csv_rows(&dir.path().join("poses.csv"));
        assert_eq!(v["steps"].as_u64().unwrap() as usize, rows.len());
        assert!(rows.len() > 20, "{}", rows.len());
        for (field, d) in v["max_abs_difference"].as_object().unwrap() {
            let d = d.as_f64().unwrap();
            let tol = &v["tolerance"][field];
            if tol["why"].as_str().unwrap().contains("shortest round-trip") {
                // Recomputed from values logged in full: exactly equal.
                assert_eq!(d, 0.0, "{args:?} {field}");
            } else {
                // Recomputed from values logged rounded: within that rounding.
                assert!(d <= tol["tolerance"].as_f64().unwrap(), "{field}: {d}");
            }
        }
    }
}

#[test]
fn replay_names_the_first_corrupted_step() {
    let dir = climb_into(&["--scenario", "pipe"]);
    let path = dir.path().join("poses.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let (header, rows) = csv_rows(&path);
    let dy = column(&header, "dy_m");
    // The moving ring's second ranger at the 5th step.
    let moving: usize = rows[4][column(&header, "moving_ring")].parse().unwrap();
    let d = column(&header, &format!("d{}", 3 * (moving - 1) + 2));
    // A deviation off by a micrometre at the 8th step (line 9), then the moving ring's
    // range off by a millimetre at the 5th (line 6): each time the replay names that step
    // and the first field that differs.
    for (row, col, field) in [(7usize, dy, "dy_m"), (4, d, "dx_m")] {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut cells = rows[row].clone();
        let v: f64 = cells[col].parse().unwrap();
        cells[col] = format!("{}", v + if col == dy { 1e-6 } else { 1e-3 });
        lines[row + 1] = cells.join(",");
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        let (code, v, err) = replay_json(dir.path(), &[]);
        assert_eq!(code, Some(1), "{err}");
        assert_eq!(v["agree"], false);
        let first = &v["first_difference"];
        assert_eq!(first["line"], row + 2, "{first}");
        assert_eq!(first["field"], field, "{first}");
        assert!(
            err.starts_with("error: ") && err.contains(&format!("line {}", row + 2)),
            "{err}"
        );
    }
}

#[test]
fn replay_refuses_bad_input() {
    let missing = tempfile::tempdir().unwrap();
    one_line_error(
        stewart().args(["climb", "replay"]).arg(missing.path()),
        2,
        "summary.json",
    );
    let dir = climb_into(&["--scenario", "pipe"]);
    let path = dir.path().join("poses.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let (header, _) = csv_rows(&path);
    let e3 = column(&header, "e3");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[3].split(',').map(String::from).collect();
    cells[e3] = "0.7x".into();
    lines[3] = cells.join(",");
    std::fs::write(&path, lines.join("\n")).unwrap();
    let err = one_line_error(
        stewart().args(["climb", "replay"]).arg(dir.path()),
        2,
        "line 4, column e3",
    );
    assert!(err.contains("0.7x"), "{err}");
    // A file without the replay's columns, and a bad phase.
    let old: Vec<String> = text
        .lines()
        .map(|l| {
            l.split(',')
                .take(column(&header, "radius_m") + 1)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    std::fs::write(&path, old.join("\n")).unwrap();
    one_line_error(
        stewart().args(["climb", "replay"]).arg(dir.path()),
        2,
        "where the climb writes phase",
    );
    std::fs::write(&path, text.replacen(",climb,", ",climbing,", 1)).unwrap();
    one_line_error(
        stewart().args(["climb", "replay"]).arg(dir.path()),
        2,
        "column phase",
    );
    // A run of a scenario file: the replay is told the file.
    let scenario = toml_file(TURN_AND_DESCEND);
    let file = climb_into(&["--scenario", scenario.path().to_str().unwrap()]);
    one_line_error(
        stewart().args(["climb", "replay"]).arg(file.path()),
        2,
        "give its file with --scenario",
    );
}

#[test]
fn phases_and_the_estimate_error_are_logged() {
    let scenario = toml_file(TURN_AND_DESCEND);
    let dir = climb_into(&["--scenario", scenario.path().to_str().unwrap()]);
    let (h, rows) = csv_rows(&dir.path().join("poses.csv"));
    let phase = column(&h, "phase");
    let seen: Vec<&str> = rows.iter().map(|r| r[phase].as_str()).collect();
    // The phases in the controller's order: climb, the steps back from the top its rangers
    // found, then turn, then descend.
    let mut order: Vec<&str> = seen.clone();
    order.dedup();
    assert_eq!(order, ["climb", "top", "turn", "descend"], "{order:?}");
    // The estimate's error against the truth, recomputed from the file's own poses.
    let (moving, err) = (column(&h, "moving_ring"), column(&h, "estimate_error_m"));
    for r in &rows {
        let ring = if r[moving] == "1" { "ring1" } else { "ring2" };
        let d: f64 = ["x", "y", "z"]
            .iter()
            .map(|c| {
                let a: f64 = r[column(&h, &format!("{ring}_{c}"))].parse().unwrap();
                let b: f64 = r[column(&h, &format!("estimate_{c}"))].parse().unwrap();
                (a - b) * (a - b)
            })
            .sum::<f64>()
            .sqrt();
        let logged: f64 = r[err].parse().unwrap();
        assert!((d - logged).abs() < 2e-7, "{d} vs {logged}");
    }
    // The sensed points, from the ranges by the rangers' layout (0.36 m, 90°, 210°, 330°).
    let mut points = 0;
    for r in &rows {
        for k in 0..6 {
            let d = &r[column(&h, &format!("d{}", k + 1))];
            let (x, y) = (
                &r[column(&h, &format!("s{}_x_m", k + 1))],
                &r[column(&h, &format!("s{}_y_m", k + 1))],
            );
            if d.is_empty() {
                assert!(x.is_empty() && y.is_empty());
                continue;
            }
            let d: f64 = d.parse().unwrap();
            let a = [90.0f64, 210.0, 330.0][k % 3].to_radians();
            let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
            assert!((x - (0.36 - d) * a.cos()).abs() < 1e-15);
            assert!((y - (0.36 - d) * a.sin()).abs() < 1e-15);
            points += 1;
        }
    }
    assert!(points > 300, "{points}");
    // commands.csv: every command vector carries a phase, all three occur, in order.
    let (h, cmds) = csv_rows(&dir.path().join("commands.csv"));
    let p = column(&h, "phase");
    let mut order: Vec<&str> = cmds.iter().map(|r| r[p].as_str()).collect();
    order.dedup();
    assert_eq!(order, ["climb", "top", "turn", "descend"]);
    // The figures of the seed's Fig. 4 and Fig. 6, and the phases named on the time plots.
    for (file, needle) in [
        ("sensing.svg", "fitted circle"),
        ("prediction.svg", "predicted"),
        ("legs.svg", "phase: turn"),
        ("forces.svg", "phase: descend"),
        ("centering.svg", "phase: turn"),
        ("path.svg", "phase: descend"),
    ] {
        let svg = std::fs::read_to_string(dir.path().join(file)).unwrap();
        assert!(svg.contains(needle), "{file}: {needle}");
    }
}

#[test]
fn an_installation_off_the_axis_is_corrected_and_bad_ones_are_refused() {
    let base = "name = \"pipe-off-axis\"\n[structure]\nkind = \"straight\"\nlength = 2.0\nradius = 0.2\n[climb]\n";
    let good = toml_file(&format!(
        "{base}ring1_offset_m = [0.03, 0.0]\nring1_tilt_deg = [0.0, 5.0]\nring2_offset_m = [0.0, -0.025]\nring2_tilt_deg = [-4.0, 0.0]\n"
    ));
    let dir = climb_into(&["--scenario", good.path().to_str().unwrap()]);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(v["stop_reason"], "reached_top", "{v}");
    // The first ring-2 step starts 25 mm off the axis (the truth) and its correction
    // centres it: the logged centring errors after the first cycle are noise-sized.
    let (h, rows) = csv_rows(&dir.path().join("poses.csv"));
    let (semicycle, err) = (column(&h, "semicycle"), column(&h, "centering_error_m"));
    let after: f64 = rows
        .iter()
        .filter(|r| r[semicycle].parse::<usize>().unwrap() > 2)
        .map(|r| r[err].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(after < 0.012, "{after}");
    // The replay needs no knowledge of the installation either.
    stewart()
        .args(["climb", "replay"])
        .arg(dir.path())
        .args(["--scenario", good.path().to_str().unwrap()])
        .assert()
        .success();
    for (key, value, needle) in [
        (
            "ring1_offset_m",
            "[0.5, 0.0]",
            "climb.ring1_offset_m = 0.5 must be a finite number in [-0.2, 0.2] m",
        ),
        (
            "ring2_tilt_deg",
            "[0.0, -25.0]",
            "climb.ring2_tilt_deg = -25 must be a finite number in [-20, 20] deg",
        ),
        (
            "ring2_offset_m",
            "[0.01]",
            "climb.ring2_offset_m has 1 entries, expected 2",
        ),
    ] {
        let bad = toml_file(&format!("{base}{key} = {value}\n"));
        one_line_error(
            stewart().args(["climb", "--scenario"]).arg(bad.path()),
            2,
            needle,
        );
    }
}

/// `poses.csv` of `run` with `edit` applied to its lines (line 0 the header), copied
/// into a fresh directory beside the run's other files.
fn tampered(run: &std::path::Path, edit: impl Fn(&mut Vec<String>)) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in std::fs::read_dir(run).unwrap() {
        let f = f.unwrap();
        std::fs::copy(f.path(), dir.path().join(f.file_name())).unwrap();
    }
    let path = dir.path().join("poses.csv");
    let mut lines: Vec<String> = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    edit(&mut lines);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    dir
}

/// Sets the cell of column `name` on line `line` to `value(old)`.
fn set_cell(lines: &mut [String], name: &str, line: usize, value: impl Fn(&str) -> String) {
    let header: Vec<String> = lines[0].split(',').map(String::from).collect();
    let col = column(&header, name);
    let mut cells: Vec<String> = lines[line].split(',').map(String::from).collect();
    cells[col] = value(&cells[col]);
    lines[line] = cells.join(",");
}

#[test]
fn replay_refuses_a_tampered_log_with_its_line_and_column() {
    let run = climb_into(&["--scenario", "pipe"]);
    let plus = |d: f64| move |v: &str| format!("{}", v.parse::<f64>().unwrap() + d);
    // Values recomputed by the replay: a difference (exit 1) at the edited cell, or at
    // the first value derived from it (ring 1's logged pose gives estimate_error_m).
    for (name, column_named, edit) in [
        ("s1_x_m", "s1_x_m", plus(1e-3)),
        ("legs_condition", "legs_condition", plus(0.05)),
        ("ring1_x", "estimate_error_m", plus(1e-3)),
    ] {
        let dir = tampered(run.path(), |l| set_cell(l, name, 6, edit));
        let (code, v, err) = replay_json(dir.path(), &[]);
        assert_eq!(code, Some(1), "{name}: {err}");
        assert_eq!(v["first_difference"]["line"], 7, "{name}: {v}");
        assert_eq!(v["first_difference"]["field"], column_named, "{name}: {v}");
    }
    let dir = tampered(run.path(), |l| {
        set_cell(l, "recovery", 6, |_| "shorten".into())
    });
    let (code, _, err) = replay_json(dir.path(), &[]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("line 7, column recovery"), "{err}");
    // A log that is not one the climb writes: bad input (exit 2) at its line and column.
    let nan = tampered(run.path(), |l| set_cell(l, "time_s", 6, |_| "NaN".into()));
    let twice = tampered(run.path(), |l| {
        let row = l[6].clone();
        l.insert(6, row);
    });
    let renamed = tampered(run.path(), |l| l[0] = l[0].replacen("time_s", "time", 1));
    for (dir, needle) in [
        (&nan, "line 7, column time_s"),
        (&twice, "line 8, column step"),
        (&renamed, "line 1, column time_s"),
    ] {
        one_line_error(
            stewart().args(["climb", "replay"]).arg(dir.path()),
            2,
            needle,
        );
    }
    // A device in place of a file is refused before it is read.
    #[cfg(unix)]
    for name in ["poses.csv", "summary.json"] {
        let dir = tampered(run.path(), |_| {});
        std::fs::remove_file(dir.path().join(name)).unwrap();
        std::os::unix::fs::symlink("/dev/zero", dir.path().join(name)).unwrap();
        one_line_error(
            stewart().args(["climb", "replay"]).arg(dir.path()),
            2,
            "not a regular file (a device)",
        );
    }
}
