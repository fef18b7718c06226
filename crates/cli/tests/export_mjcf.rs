//! `stewart export mjcf`: exit codes, one-line errors, files written, the model read back
//! and the reference document's keys.

#[path = "../../mjcf/tests/common/xml.rs"]
mod xml;

mod common;

use common::{stewart, usage_error};
use predicates::prelude::*;
use std::fs;

fn masses(root: &xml::Element) -> f64 {
    root.all("inertial")
        .iter()
        .map(|i| i.numbers("mass")[0])
        .sum()
}

#[test]
fn default_export_writes_a_well_formed_model_to_stdout() {
    let out = stewart().args(["export", "mjcf"]).assert().success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let root = xml::parse(&text).unwrap();
    assert_eq!(root.name, "mujoco");
    assert_eq!(root.all("body").len(), 14);
    assert_eq!(root.all("joint").len(), 18);
    assert_eq!(root.all("freejoint").len(), 1);
    assert_eq!(root.all("connect").len(), 6);
    assert_eq!(root.all("position").len(), 6, "position servos by default");
}

#[test]
fn out_writes_the_file_and_nothing_on_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("robot.xml");
    stewart()
        .args([
            "export",
            "mjcf",
            "--actuators",
            "force",
            "--base",
            "springs",
            "--out",
        ])
        .arg(&path)
        .assert()
        .success()
        .stdout(predicate::str::is_empty());
    let root = xml::parse(&fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(root.all("motor").len(), 6);
    assert_eq!(root.all("freejoint").len(), 2);
    assert_eq!(root.all("spatial").len(), 9);
    assert!(!dir.path().join(".robot.xml.partial").exists());
}

/// The fast-feed scenario's masses, read from the scenario file itself: the model's bodies
/// sum to car + receiver platform + six legs, and gravity points along ring 1's +z (ring 1
/// hangs upside down under the car).
#[test]
fn scenario_masses_sum_to_the_scenario_total() {
    let text = fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/fast-feed.toml"
    ))
    .unwrap();
    let t: toml::Table = toml::from_str(&text).unwrap();
    let num = |sec: &str, key: &str| t[sec][key].as_float().unwrap();
    let total = num("car", "mass")
        + num("platform", "mass")
        + 6.0 * (num("legs", "cylinder_mass") + num("legs", "rod_mass"));
    let out = stewart()
        .args(["export", "mjcf", "--scenario", "fast-feed"])
        .assert()
        .success();
    let root = xml::parse(std::str::from_utf8(&out.get_output().stdout).unwrap()).unwrap();
    let sum = masses(&root);
    assert!((sum - total).abs() < 1e-9 * total, "{sum} vs {total}");
    let g = root.kids("option")[0].numbers("gravity");
    let g_scenario = num("environment", "gravity");
    assert!(
        (g[2] - g_scenario).abs() < 1e-12 && g[0].abs() < 1e-12 && g[1].abs() < 1e-12,
        "{g:?}"
    );
    // The scenario file given by path gives the same model.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.toml");
    fs::write(&path, &text).unwrap();
    let by_path = stewart()
        .args(["export", "mjcf", "--scenario"])
        .arg(&path)
        .assert()
        .success();
    assert_eq!(by_path.get_output().stdout, out.get_output().stdout);
}

#[test]
fn geometry_file_is_used() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.toml");
    fs::write(
        &path,
        "[rings]\nbase_radius = 0.4\nplatform_radius = 0.3\nbase_half_angle_deg = 10.0\n\
         platform_half_angle_deg = 25.0\n[actuators]\nmin_length = 0.3\nmax_length = 0.5\n",
    )
    .unwrap();
    let out = stewart()
        .args(["export", "mjcf", "--geometry"])
        .arg(&path)
        .assert()
        .success();
    let root = xml::parse(std::str::from_utf8(&out.get_output().stdout).unwrap()).unwrap();
    let a1 = root.find("site", "ring1_a1").numbers("pos");
    assert!(((a1[0] * a1[0] + a1[1] * a1[1]).sqrt() - 0.4).abs() < 1e-12);
    assert_eq!(
        root.find("joint", "leg1_slide").numbers("range"),
        vec![0.3, 0.5]
    );
}

fn fails_with(args: &[&str], code: i32, needle: &str) {
    common::one_line_error(stewart().args(args), code, needle);
}

#[test]
fn bad_input_exits_2_with_one_line_naming_it() {
    fails_with(
        &["export", "mjcf", "--geometry", "no/such.toml"],
        2,
        "no/such.toml",
    );
    fails_with(
        &["export", "mjcf", "--scenario", "no-such-scenario"],
        2,
        "no-such-scenario",
    );
    fails_with(&["export", "mjcf", "--kp", "-5"], 2, "--kp = -5");
    fails_with(&["export", "mjcf", "--kv", "nan"], 2, "--kv");
    fails_with(
        &["export", "mjcf", "--actuators", "force", "--kp", "5"],
        2,
        "--kp",
    );
    fails_with(&["export", "mjcf", "--timestep", "0"], 2, "timestep = 0");
    // The servo's gains through their declared ranges (`stewart_mjcf::KP`, `KV`).
    fails_with(
        &["export", "mjcf", "--kp", "1e308"],
        2,
        "--kp = 1e308 must be a finite number in (0, 1e12] N/m",
    );
    fails_with(
        &["export", "mjcf", "--kv", "1e11"],
        2,
        "--kv = 1e11 must be a finite number in [0, 1e10] N·s/m",
    );
}

#[test]
fn usage_errors_show_clap_s_usage() {
    usage_error(
        stewart().args(["export", "mjcf", "--actuators", "magic"]),
        "magic",
    );
    usage_error(stewart().args(["export"]), "a subcommand is required");
    usage_error(
        stewart().args([
            "export",
            "mjcf",
            "--geometry",
            "a.toml",
            "--scenario",
            "fast-feed",
        ]),
        "cannot be used with",
    );
}

#[test]
fn invalid_scenario_values_name_file_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    let text = "[robot.rings]\nbase_radius = 0.5\nplatform_radius = 0.4\n\
                base_half_angle_deg = 10.0\nplatform_half_angle_deg = 20.0\n\
                [platform]\nmass = -3.0\ninertia = [1.0, 1.0, 1.5]\ndrag_area = [0.0, 0.0, 0.0]\n";
    fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap();
    fails_with(
        &["export", "mjcf", "--scenario", p],
        2,
        "platform.mass = -3",
    );
    fails_with(&["export", "mjcf", "--scenario", p], 2, "bad.toml");
    fs::write(&path, text.replace("mass = -3.0", "mas = 3.0")).unwrap();
    fails_with(&["export", "mjcf", "--scenario", p], 2, "[platform]");
    let massless = "[robot.rings]\nbase_radius = 0.5\nplatform_radius = 0.4\n\
                base_half_angle_deg = 10.0\nplatform_half_angle_deg = 20.0\n\
                [legs]\nmassless = true\ncylinder_mass = 1.0\ncylinder_inertia = [0.1, 0.01]\n\
                cylinder_com = 0.1\nrod_mass = 1.0\nrod_inertia = [0.1, 0.01]\nrod_com = 0.1\n";
    fs::write(&path, massless).unwrap();
    fails_with(&["export", "mjcf", "--scenario", p], 2, "legs.massless");
}

fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

#[test]
fn reference_document_has_its_keys_and_finite_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ref.json");
    let model = dir.path().join("m.xml");
    stewart()
        .args([
            "export",
            "mjcf",
            "--poses",
            "2",
            "--states",
            "1",
            "--duration",
            "0.02",
        ])
        .arg("--reference")
        .arg(&path)
        .arg("--out")
        .arg(&model)
        .assert()
        .success()
        .stdout(predicate::str::is_empty());
    let v: serde_json::Value = serde_json::from_str(&fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "stewart-mujoco-reference/1");
    assert_eq!(v["seed"], 5);
    assert!(all_finite(&v));
    assert_eq!(v["kinematics"].as_array().unwrap().len(), 2);
    for k in v["kinematics"].as_array().unwrap() {
        assert_eq!(k["lengths"].as_array().unwrap().len(), 6);
        assert_eq!(k["quaternion"].as_array().unwrap().len(), 4);
    }
    for base in ["fixed", "springs"] {
        let set = &v[base];
        assert_eq!(set["base"], base);
        let s = &set["states"][0];
        assert_eq!(s["leg_forces"].as_array().unwrap().len(), 6);
        assert_eq!(
            s["joints"]["qpos"]["ring2_free"].as_array().unwrap().len(),
            7
        );
        assert_eq!(
            s["joints"]["qvel"]["leg6_slide"].as_array().unwrap().len(),
            1
        );
        assert_eq!(
            s["ring2"]["linear_acceleration"].as_array().unwrap().len(),
            3
        );
        assert_eq!(s["ring1"].is_null(), base == "fixed");
        let t = &set["trajectory"];
        assert_eq!(
            t["times"].as_array().unwrap().len(),
            t["ring2"]["position"].as_array().unwrap().len()
        );
    }
}

#[test]
fn bad_reference_options_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ref.json");
    let p = path.to_str().unwrap();
    fails_with(
        &["export", "mjcf", "--duration", "-1", "--reference", p],
        2,
        "--duration = -1",
    );
    assert!(!path.exists());
}
