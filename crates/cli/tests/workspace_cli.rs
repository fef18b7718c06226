//! `stewart workspace` and the reachability and statics of `stewart ik`, through the binary.

mod common;

use common::{json_stdout, one_line_error, stewart, toml_file};
use std::f64::consts::PI;
use stewart_kinematics::workspace::{is_closed_and_oriented, read_ply};

/// A robot whose six legs are all `t − c` at R = I (`b_i = a_i − c`, c = (0.05, −0.02,
/// 0.1)): its stroke-limited workspace is the shell 0.3 ≤ |t − c| ≤ 0.5 exactly.
fn shell_geometry() -> String {
    let c = [0.05, -0.02, 0.1];
    let a: Vec<[f64; 3]> = (0..6)
        .map(|i| {
            let t = (60.0 * i as f64 + 7.0f64).to_radians();
            [0.5 * t.cos(), 0.5 * t.sin(), 0.0]
        })
        .collect();
    let b: Vec<[f64; 3]> = a
        .iter()
        .map(|p| [p[0] - c[0], p[1] - c[1], p[2] - c[2]])
        .collect();
    let list = |v: &[[f64; 3]]| {
        v.iter()
            .map(|p| format!("[{:.17}, {:.17}, {:.17}]", p[0], p[1], p[2]))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "[joints]\nbase = [{}]\nplatform = [{}]\n[actuators]\nmin_length = 0.3\nmax_length = 0.5\n",
        list(&a),
        list(&b)
    )
}

#[test]
fn the_workspace_of_a_shell_robot_is_its_shell() {
    let g = toml_file(&shell_geometry());
    let dir = tempfile::tempdir().unwrap();
    let v = json_stdout(stewart().args([
        "workspace",
        "--geometry",
        g.path().to_str().unwrap(),
        // Only the stroke: the legs are parallel (singular everywhere) and all one vector.
        "--max-condition",
        "inf",
        "--leg-radius",
        "0",
        "--max-joint-angle-deg",
        "180",
        "--out",
        dir.path().to_str().unwrap(),
        "--json",
    ]));
    let exact = 4.0 / 3.0 * PI * (0.5f64.powi(3) - 0.3f64.powi(3));
    let vol = v["volume_m3"].as_f64().unwrap();
    assert!((vol - exact).abs() < 1e-3 * exact, "{vol} vs {exact}");
    assert_eq!(v["boundary_shares"]["stroke"], 1.0);
    let zmax = v["bounding_box"]["max"][2].as_f64().unwrap();
    assert!((zmax - 0.6).abs() < 1e-6, "{zmax}");
    // The mesh file read back: closed, oriented outwards, enclosing the shell.
    let (verts, tris) = read_ply(&std::fs::read(dir.path().join("boundary.ply")).unwrap()).unwrap();
    assert!(is_closed_and_oriented(&tris));
    let enclosed: f64 = tris
        .iter()
        .map(|t| {
            let [p, q, r] = t.map(|k| verts[k as usize]);
            p.dot(&q.cross(&r)) / 6.0
        })
        .sum();
    assert!(
        (enclosed - exact).abs() < 0.01 * exact,
        "{enclosed} vs {exact}"
    );
    assert_eq!(
        v["mesh"]["triangles"].as_u64().unwrap() as usize,
        tris.len()
    );
    for f in ["workspace.json", "slices.svg", "tilt.svg"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("workspace.json")).unwrap()).unwrap();
    assert_eq!(summary["volume_m3"], v["volume_m3"]);
}

#[test]
fn the_built_in_robots_workspace_text_report() {
    let out = stewart()
        .args(["workspace", "--columns", "32", "--mesh-cells", "16"])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    for needle in [
        "volume:",
        "bounding box:",
        "boundary shares:",
        "torsion",
        "worst leg force",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}

#[test]
fn workspace_bad_input_is_one_line() {
    let no_limits = toml_file(
        "[rings]\nbase_radius = 0.5\nplatform_radius = 0.4\nbase_half_angle_deg = 10\nplatform_half_angle_deg = 20\n",
    );
    one_line_error(
        stewart().args([
            "workspace",
            "--geometry",
            no_limits.path().to_str().unwrap(),
        ]),
        2,
        "unbounded",
    );
    one_line_error(
        stewart().args(["workspace", "--leg-radius", "-1"]),
        2,
        "--leg-radius",
    );
    one_line_error(
        stewart().args(["workspace", "--max-joint-angle-deg", "0"]),
        2,
        "--max-joint-angle-deg",
    );
    one_line_error(
        stewart().args(["workspace", "--max-condition", "nan"]),
        2,
        "--max-condition",
    );
    one_line_error(
        stewart().args(["workspace", "--orientation", "1,2"]),
        2,
        "--orientation",
    );
    one_line_error(
        stewart().args(["workspace", "--columns", "7"]),
        2,
        "--columns",
    );
    one_line_error(
        stewart().args(["workspace", "--position", "0,0,5"]),
        1,
        "not reachable",
    );
}

const CHORD: f64 = 0.258_819_045_102_520_74; // 2 · 0.5 · sin 15°: each leg's 30° of arc

#[test]
fn ik_from_a_pose_stops_at_the_stroke_on_a_vertical_path() {
    // Level, centred rings: every leg √(z² + c²), full stroke at z = √(0.85² − c²).
    let v = json_stdout(stewart().args([
        "ik",
        "--pose",
        "0,0,1.2,0,0,0",
        "--from",
        "0,0,0.6,0,0,0",
        "--json",
    ]));
    assert_eq!(v["reach"]["status"], "clamped");
    assert_eq!(v["reach"]["limit"], "stroke");
    let z = v["reach"]["pose"][2].as_f64().unwrap();
    let exact = (0.85f64 * 0.85 - CHORD * CHORD).sqrt();
    assert!(z <= exact && exact - z <= 1e-9, "{z} vs {exact}");
    let frac = v["reach"]["fraction"].as_f64().unwrap();
    assert!((frac - (exact - 0.6) / 0.6).abs() < 1e-8);
    // The target itself is out of stroke; the keys of the contract stay.
    assert_eq!(v["within_limits"], false);
    assert_eq!(v["lengths"].as_array().unwrap().len(), 6);
    assert_eq!(v["binding_limit"], "stroke");
    assert_eq!(v["feasible"], false);

    let v = json_stdout(stewart().args([
        "ik",
        "--pose",
        "0,0,0.6,0,0,0",
        "--from",
        "0,0,0.62,1,2,3",
        "--json",
    ]));
    assert_eq!(v["reach"]["status"], "ok");
    let v = json_stdout(stewart().args([
        "ik",
        "--pose",
        "0,0,0.6,0,0,0",
        "--from",
        "0,0,2,0,0,0",
        "--json",
    ]));
    assert_eq!(v["reach"]["status"], "unreachable");
    assert_eq!(v["reach"]["limit"], "stroke");
}

#[test]
fn ik_leg_forces_of_a_vertical_load_and_a_weight() {
    // Each leg leans from the vertical by θ = atan(c / z) and carries F / (6 cos θ).
    let z = 0.62f64;
    let cos = z / (z * z + CHORD * CHORD).sqrt();
    let v = json_stdout(stewart().args([
        "ik",
        "--pose",
        "0,0,0.62,0,0,0",
        "--wrench",
        "0,0,-120,0,0,0",
        "--json",
    ]));
    for f in v["statics"]["leg_forces"].as_array().unwrap() {
        let f = f.as_f64().unwrap();
        assert!((f + 120.0 / (6.0 * cos)).abs() < 1e-9, "{f}");
    }
    // A 12 kg mass at ring 2's origin under the default gravity: the same split of 117.72 N.
    let v =
        json_stdout(stewart().args(["ik", "--pose", "0,0,0.62,0,0,0", "--mass", "12", "--json"]));
    for f in v["statics"]["leg_forces"].as_array().unwrap() {
        let f = f.as_f64().unwrap();
        assert!((f + 12.0 * 9.81 / (6.0 * cos)).abs() < 1e-9, "{f}");
    }
    let text = stewart()
        .args([
            "ik",
            "--pose",
            "0,0,0.62,0,0,0",
            "--wrench",
            "0,0,-120,0,0,0",
        ])
        .assert()
        .success();
    let text = String::from_utf8(text.get_output().stdout.clone()).unwrap();
    assert!(
        text.contains("f6 = ") && text.contains("compression"),
        "{text}"
    );
}

#[test]
fn ik_statics_bad_input_is_one_line() {
    one_line_error(
        stewart().args(["ik", "--pose", "0,0,0.6,0,0,0", "--wrench", "1,2,3"]),
        2,
        "--wrench",
    );
    one_line_error(
        stewart().args(["ik", "--pose", "0,0,0.6,0,0,0", "--mass", "-1"]),
        2,
        "--mass",
    );
    one_line_error(
        stewart().args([
            "ik",
            "--pose",
            "0,0,0.6,0,0,0",
            "--mass",
            "1",
            "--com",
            "x,0,0",
        ]),
        2,
        "--com",
    );
    one_line_error(
        stewart().args(["ik", "--pose", "0,0,0.6,0,0,0", "--from", "0,0"]),
        2,
        "--from",
    );
}

/// The joint angle and leg radius a geometry file gives are the limits `workspace` and
/// `ik` use; the options override them.
#[test]
fn the_geometry_files_joint_angle_and_leg_radius_are_used() {
    let rings = "[rings]\nbase_radius = 0.33\nplatform_radius = 0.33\nbase_half_angle_deg = 14\nplatform_half_angle_deg = 14\n";
    let volume = |geometry: &str, extra: &[&str]| {
        let g = toml_file(geometry);
        let mut args = vec![
            "workspace",
            "--geometry",
            g.path().to_str().unwrap(),
            "--columns",
            "24",
            "--json",
        ];
        args.extend_from_slice(extra);
        let v = json_stdout(stewart().args(&args));
        (
            v["volume_m3"].as_f64().unwrap(),
            v["limits"]["max_joint_angle_deg"].as_f64().unwrap(),
            v["limits"]["leg_radius_m"].as_f64(),
        )
    };
    let stroke = "[actuators]\nmin_length = 0.45\nmax_length = 0.85\n";
    let plain = volume(&format!("{rings}{stroke}"), &[]);
    assert_eq!((plain.1, plain.2), (90.0, Some(0.025)), "the defaults");
    let from_file = volume(
        &format!("{rings}{stroke}max_joint_angle_deg = 40\nleg_radius = 0.02\n"),
        &[],
    );
    let from_options = volume(
        &format!("{rings}{stroke}"),
        &["--max-joint-angle-deg", "40", "--leg-radius", "0.02"],
    );
    assert!((from_file.1 - 40.0).abs() < 1e-12);
    assert_eq!(from_file.2, Some(0.02));
    assert_eq!(from_file.0, from_options.0);
    assert!(from_file.0 < 0.5 * plain.0, "{from_file:?} vs {plain:?}");
    // An option beats the file.
    let overridden = volume(
        &format!("{rings}{stroke}max_joint_angle_deg = 40\nleg_radius = 0.02\n"),
        &["--max-joint-angle-deg", "90", "--leg-radius", "0.025"],
    );
    assert_eq!(overridden.0, plain.0);
    // Out of range: the file, line and field.
    let g = toml_file(&format!("{rings}{stroke}max_joint_angle_deg = 200\n"));
    let mut cmd = stewart();
    cmd.args(["workspace", "--geometry", g.path().to_str().unwrap()]);
    one_line_error(&mut cmd, 2, "line 9: actuators.max_joint_angle_deg = 200");
}

#[test]
fn the_built_in_robot_has_one_set_of_limits_and_ik_and_workspace_print_them() {
    // The climb's robot: 40° joints, legs of 0.025 m radius (its scenario's
    // joint_limits and ring.leg_radius), whichever command checks it.
    let robot = stewart_climb::Robot::builtin();
    assert_eq!(robot.joints.universal_deg, 40.0);
    assert_eq!(robot.joints.spherical_deg, 40.0);
    assert_eq!(robot.leg_radius, 0.025);
    let line = "limits: stroke [0.45, 0.85] m, joints at most 40 deg, legs 0.025 m in radius, \
                condition at most 1000";
    let ik = stewart()
        .args(["ik", "--pose", "0,0,0.6,0,0,0"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&ik.stdout).contains(line));
    let ws = stewart()
        .args([
            "workspace",
            "--columns",
            "16",
            "--mesh-cells",
            "4",
            "--json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&ws.stdout).unwrap();
    assert!((v["limits"]["max_joint_angle_deg"].as_f64().unwrap() - 40.0).abs() < 1e-12);
    assert_eq!(v["limits"]["leg_radius_m"], 0.025);
    // Within 40° joints ring 2 stays above z = 0.369 m (docs/workspace.md): the rings,
    // 0.06 m thick, cannot touch.
    assert!(
        v["bounding_box"]["min"][2].as_f64().unwrap() > 0.36,
        "{}",
        v["bounding_box"]
    );
}
