//! Input files as a user meets them: every table and key known or refused with its line,
//! one `--scenario` rule, bounded runs and files, bounded messages, the field given
//! blamed, bad input exiting 2, one validation whichever command reads a scenario.

mod common;

use common::{one_line_error, stewart, toml_file, usage_error};
use proptest::prelude::*;
use std::fs;

const FAST: &str = include_str!("../../../scenarios/fast-feed.toml");
const RINGS: &str = "[rings]\nbase_radius = 0.5\nplatform_radius = 0.5\nbase_half_angle_deg = 15.0\nplatform_half_angle_deg = 15.0\n";
const PIPE: &str = "[structure]\nkind = \"straight\"\nlength = 3.0\nradius = 0.2\n";
const POSE: [&str; 2] = ["--pose", "0,0,0.6,0,0,0"];

/// The 1-based line of the first line of `text` that contains `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect(needle) + 1
}

/// `text` with `from` replaced by `to`, checking that it was there.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

/// An error line without its file name (each command gets its own temporary file).
fn after_file(e: &str) -> &str {
    e.split_once(": line ").map_or(e, |(_, rest)| rest)
}

fn path(f: &tempfile::NamedTempFile) -> String {
    f.path().to_str().unwrap().to_string()
}

fn ik_geometry_error(text: &str, needle: &str) -> String {
    let g = toml_file(text);
    let p = path(&g);
    let mut cmd = stewart();
    cmd.args(["ik", "--geometry", &p]).args(POSE);
    let e = one_line_error(&mut cmd, 2, needle);
    assert!(e.contains(&p), "{e}");
    e
}

fn suspension_error(text: &str, extra: &[&str], needle: &str) -> String {
    let f = toml_file(text);
    let p = path(&f);
    let mut cmd = stewart();
    cmd.args(["suspension", "--scenario", &p]).args(extra);
    let e = one_line_error(&mut cmd, 2, needle);
    assert!(e.starts_with(&format!("error: {p}: line ")), "{e}");
    e
}

fn export_error(text: &str, needle: &str) -> String {
    let f = toml_file(text);
    let p = path(&f);
    one_line_error(
        stewart().args(["export", "mjcf", "--scenario", &p]),
        2,
        needle,
    )
}

fn climb_error(text: &str, needle: &str) -> String {
    let f = toml_file(text);
    let p = path(&f);
    one_line_error(stewart().args(["climb", "--scenario", &p]), 2, needle)
}

// Item 8: every table and key, at every level, known or refused with its real line.

#[test]
fn a_table_beside_robot_or_a_misspelt_table_is_refused_with_its_line() {
    let text = format!(
        "{}[actuators]\nmin_length = 0.45\nmax_length = 0.85\n",
        RINGS.replace("[rings]", "[robot.rings]")
    );
    // A file with [robot] is a scenario: its other tables are a scenario's.
    ik_geometry_error(
        &text,
        "line 6: unknown table [actuators] in the top level (known: name, robot,",
    );
    for table in ["actuatorz", "whatever"] {
        let text = format!("{RINGS}[{table}]\nmin_length = 0.45\n");
        ik_geometry_error(&text, &format!("line 6: unknown table [{table}]"));
    }
}

#[test]
fn a_misspelt_scenario_table_is_refused_by_export_and_suspension_alike() {
    for (table, typo) in [
        ("[platform]", "[platfrom]"),
        ("[legs]", "[leg]"),
        ("[environment]", "[enviroment]"),
    ] {
        let text = edit(FAST, table, typo);
        let line = line_of(FAST, table);
        let needle = format!("line {line}: unknown table {typo}");
        let e = export_error(&text, &needle);
        let s = suspension_error(&text, &[], &needle);
        assert_eq!(
            after_file(&e),
            after_file(&s),
            "one message whichever command reads it"
        );
    }
}

#[test]
fn a_typo_inside_a_table_is_at_its_own_line() {
    let text = PIPE.replace("length", "lenght");
    climb_error(&text, "line 3: unknown key structure.lenght in [structure]");
    let t = toml_file("kind = \"straight\"\nlenght = 5.0\nradius = 0.2\n");
    one_line_error(
        stewart().args(["climb", "--structure", &path(&t)]),
        2,
        "line 2: unknown key lenght",
    );
    let text = edit(FAST, "turbulence_intensity", "turbulence_intensty");
    suspension_error(
        &text,
        &[],
        &format!(
            "line {}: unknown key wind.turbulence_intensty",
            line_of(FAST, "turbulence_intensity")
        ),
    );
}

// Item 11: one rule for --scenario in every command.

#[test]
fn a_builtin_name_that_is_also_a_local_file_is_refused_and_dot_slash_picks_the_file() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("pipe"), "[structure]\nkind = \"cone\"\n").unwrap();
    fs::write(dir.path().join("fast-feed"), "x = 1\n").unwrap();
    let e = one_line_error(
        stewart()
            .current_dir(dir.path())
            .args(["climb", "--scenario", "pipe"]),
        2,
        "both a built-in scenario and a file in the working directory",
    );
    assert!(e.contains("./pipe"), "{e}");
    one_line_error(
        stewart()
            .current_dir(dir.path())
            .args(["climb", "--scenario", "./pipe"]),
        2,
        "./pipe: line 2: structure.kind = \"cone\" must be one of",
    );
    for cmd in [&["suspension"][..], &["export", "mjcf"]] {
        one_line_error(
            stewart()
                .current_dir(dir.path())
                .args(cmd)
                .args(["--scenario", "fast-feed"]),
            2,
            "write ./fast-feed for the file",
        );
    }
}

#[test]
fn a_name_that_is_no_builtin_says_what_the_builtins_are() {
    let dir = tempfile::tempdir().unwrap();
    one_line_error(
        stewart().current_dir(dir.path()).args(["suspension", "--scenario", "palm"]),
        2,
        "\"palm\" is not a built-in suspension scenario (fast-feed, fast-feed-tracking, fast-feed-chain); \"palm\" is a climbing scenario",
    );
    one_line_error(
        stewart()
            .current_dir(dir.path())
            .args(["climb", "--scenario", "fast-feed"]),
        2,
        "is not a built-in climbing scenario (palm, pipe, elbow, helix, random-palm)",
    );
    one_line_error(
        stewart()
            .current_dir(dir.path())
            .args(["export", "mjcf", "--scenario", "nope"]),
        2,
        "a file is named by a path with a separator or a .toml suffix",
    );
    // A built-in name with no file of that name runs the built-in.
    stewart()
        .current_dir(dir.path())
        .args([
            "export",
            "mjcf",
            "--scenario",
            "fast-feed",
            "--out",
            "m.xml",
        ])
        .assert()
        .success();
    assert!(dir.path().join("m.xml").exists());
}

// Item 12: durations, rates and counts that size loops and buffers are bounded up front.

#[test]
fn climb_durations_and_rates_that_would_blow_up_are_refused_by_field() {
    let t = std::time::Instant::now();
    let text = format!("{PIPE}[drive]\nclamp_swap_s = 1e300\n");
    climb_error(
        &text,
        "line 6: drive.clamp_swap_s = 1e300 must be a finite number in [0, 60] s",
    );
    let text = format!("{PIPE}[drive]\nclamp_swap_s = 1e5\n");
    climb_error(&text, "drive.clamp_swap_s = 100000");
    // Within each field's range, but a 4 km pipe with 60 s swaps at 50 Hz would record
    // 2.4e8 command vectors: refused before the climb starts, naming the swap time.
    let text = "[structure]\nkind = \"straight\"\nlength = 4000\nradius = 0.2\n[drive]\ncontrol_rate_hz = 50\nclamp_swap_s = 60\n";
    climb_error(
        text,
        "line 7: drive.clamp_swap_s = 60 at drive.control_rate_hz = 50 would record at least",
    );
    let text = format!("{PIPE}[climb]\nn_cycles = 99999999999\n");
    climb_error(&text, "climb.n_cycles = 99999999999 must be in 1..=1000000");
    // Refused at once, not after a long run.
    assert!(t.elapsed().as_secs() < 30);
}

#[test]
fn suspension_runs_too_long_to_compute_are_refused_by_field() {
    // The inertial unit must keep up with the servo (one increment per period).
    let text = edit(FAST, "rate_hz = 200.0", "rate_hz = 1e5")
        .replace("rate_hz = 600.0", "rate_hz = 1e5")
        .replace("output_rate_hz = 20.0", "output_rate_hz = 1");
    suspension_error(
        &text,
        &["--duration", "1e5"],
        "control.rate_hz = 100000 would take 1.000e10 steps",
    );
    let text = edit(FAST, "harmonics = 2048", "harmonics = 100000")
        .replace("max_frequency_hz = 2.0", "max_frequency_hz = 20");
    suspension_error(
        &text,
        &["--duration", "2e4"],
        "wind.harmonics = 100000 times",
    );
    let text = edit(FAST, "latency_s = 0.24", "latency_s = 5e5")
        .replace("duration_s = 600.0", "duration_s = 1e6")
        .replace("output_rate_hz = 20.0", "output_rate_hz = 0.01");
    // The fusion replays every control period across the latency (whichever controller
    // runs): its buffer binds before the measurements in flight (sensor.rate_hz is at most
    // control.rate_hz).
    suspension_error(
        &text,
        &[],
        "sensor.latency_s = 500000 at control.rate_hz = 200 keeps 1.000e8 control periods in the fusion's buffer",
    );
}

// Item 13: size caps and arrays far beyond their length.

#[test]
fn huge_files_and_arrays_fail_fast_and_small() {
    let many = format!(
        "[joints]\nbase = [{}]\nplatform = []\n",
        vec!["[0,0,0]"; 100_000].join(",")
    );
    ik_geometry_error(
        &many,
        "line 2: joints.base has 100000 points, at most 6 expected",
    );
    let million = format!(
        "[joints]\nbase = [{}]\n",
        vec!["[0,0,0]"; 1_000_000].join(",")
    );
    ik_geometry_error(
        &million,
        "larger than the 1048576-byte limit of a geometry file",
    );
    let big = format!("{FAST}{}", "# pad\n".repeat(200_000));
    suspension_error_read(
        &big,
        "larger than the 1048576-byte limit of a scenario file",
    );
    let t = toml_file(&format!("{PIPE}{}", "# pad\n".repeat(200_000)));
    one_line_error(
        stewart().args(["climb", "--structure", &path(&t)]),
        2,
        "limit of a structure file",
    );
}

fn suspension_error_read(text: &str, needle: &str) {
    let f = toml_file(text);
    one_line_error(
        stewart().args(["suspension", "--scenario", &path(&f)]),
        2,
        needle,
    );
}

// Item 14: messages quote at most a bounded excerpt of the input.

#[test]
fn long_keys_and_values_are_quoted_short() {
    let key = "k".repeat(500_000);
    let e = ik_geometry_error(&format!("{RINGS}{key} = 1\n"), "unknown key");
    assert!(e.len() < 400, "{} bytes", e.len());
    let e = climb_error(
        &format!("{PIPE}[climb]\npredictor = \"{}\"\n", "p".repeat(500_000)),
        "climb.predictor",
    );
    assert!(e.len() < 400, "{} bytes", e.len());
    let e = one_line_error(
        stewart().args(["ik", "--pose", &"1,".repeat(30_000)]),
        2,
        "--pose",
    );
    assert!(e.len() < 400, "{} bytes", e.len());
}

// Item 16: the field given is the one blamed, with the file and its value.

#[test]
fn the_field_blamed_is_the_one_written() {
    let e = suspension_error(
        &edit(FAST, "rate_hz = 200.0", "rate_hz = 1e-300"),
        &[],
        "control.rate_hz = 1e-300 must be a finite number in [1, 100000] Hz",
    );
    assert!(!e.contains("sensor.rate_hz") && e.len() < 200, "{e}");
    climb_error(
        &format!("{PIPE}[drive]\nmax_velocity = 1e-300\n"),
        "line 6: drive.max_velocity = 1e-300 must be a finite number in [0.0001, 10] m/s",
    );
    let e = export_error(&edit(FAST, "mass = 26180.0", "mass = 0"), "car.mass = 0");
    assert!(!e.contains("base.mass"), "{e}");
    let e = ik_geometry_error(
        &edit(RINGS, "base_radius = 0.5", "base_radius = 1e-300"),
        "line 2: rings.base_radius = 1e-300 must be a finite number in [0.0001, 1e6] m",
    );
    assert!(!e.contains("joints.base"), "{e}");
    suspension_error(
        &edit(FAST, "latency_s = 0.24", "latency_s = 1e6"),
        &[],
        &format!(
            "line {}: sensor.latency_s = 1e6 must not exceed the run's duration (600 s)",
            line_of(FAST, "latency_s")
        ),
    );
}

// Item 17: bad input exits 2 with a range error naming the field.

#[test]
fn out_of_range_input_exits_2() {
    let g = toml_file(RINGS);
    one_line_error(
        stewart().args([
            "fk",
            "--geometry",
            &path(&g),
            "--lengths",
            "1e300,1,1,1,1,1",
            "--method",
            "all",
        ]),
        2,
        "--lengths: item 1 = 1e300 must be of magnitude at most 1e6",
    );
    let e = suspension_error(
        &edit(FAST, "mass = 26180.0", "mass = 1e308"),
        &[],
        "car.mass = 1e308 must be a finite number in (0, 1e8] kg",
    );
    assert!(!e.contains("NaN"), "{e}");
}

// Item 18: one validation for one scenario; what is exported loads in MuJoCo.

#[test]
fn export_refuses_what_suspension_refuses() {
    for (from, to, needle) in [
        (
            "gravity = 9.81",
            "gravity = -9.81",
            "environment.gravity = -9.81 must be a finite number in (0, 100] m/s²",
        ),
        (
            "rate_hz = 8.0",
            "rate_hz = 1e9",
            "sensor.rate_hz = 1e9 must be a finite number in (0, 100000] Hz",
        ),
        ("ea = 4.0e8", "ea = -1", "cables[0].ea = -1"),
    ] {
        let text = edit(FAST, from, to);
        let e = export_error(&text, needle);
        let s = suspension_error(&text, &[], needle);
        assert_eq!(after_file(&e), after_file(&s));
    }
    one_line_error(
        stewart().args(["export", "mjcf", "--timestep", "1e300"]),
        2,
        "--timestep = 1e300 must be a finite number in [1e-6, 0.01] s",
    );
}

#[test]
fn bodies_mujoco_would_refuse_are_not_exported() {
    let tiny = RINGS
        .replace("base_radius = 0.5", "base_radius = 5e-4")
        .replace("platform_radius = 0.5", "platform_radius = 5e-4");
    let g = toml_file(&tiny);
    one_line_error(
        stewart().args(["export", "mjcf", "--geometry", &path(&g)]),
        2,
        "the default masses of this robot, scaled to its joint layout, cannot be exported",
    );
    let text = format!(
        "{}[platform]\nmass = 1.0\ninertia = [1e-20, 1e-20, 1e-20]\ndrag_area = [0, 0, 0]\n",
        RINGS.replace("[rings]", "[robot.rings]")
    );
    export_error(
        &text,
        "line 8: platform.inertia = 1e-20 has principal moment 0 below 1e-12",
    );
}

// A few random mutations through the binary: one `error:` line and exit 2, or success.

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn mutated_files_give_success_or_one_error_line_with_exit_2(
        which in 0usize..2,
        line in 0usize..200,
        junk in prop::sample::select(&["= 1e300", "= \"x\"", "[robot.whatever]", "mass = nan", "", "[[cables]]"][..]),
    ) {
        let base = [RINGS, FAST][which];
        let mut lines: Vec<&str> = base.lines().collect();
        let at = line % lines.len();
        lines[at] = junk;
        let text = lines.join("\n");
        let f = toml_file(&text);
        let p = path(&f);
        let dir = tempfile::tempdir().unwrap();
        let out = if which == 0 {
            stewart().args(["ik", "--geometry", &p]).args(POSE).output().unwrap()
        } else {
            stewart()
                .args(["export", "mjcf", "--scenario", &p, "--out"])
                .arg(dir.path().join("m.xml"))
                .output()
                .unwrap()
        };
        let err = String::from_utf8_lossy(&out.stderr);
        match out.status.code() {
            Some(0) => {}
            Some(2) => {
                prop_assert_eq!(err.lines().count(), 1, "{}", err);
                prop_assert!(err.starts_with(&format!("error: {p}: ")), "{}", err);
            }
            other => prop_assert!(false, "exit {:?}: {}", other, err),
        }
    }
}

#[test]
fn a_missing_value_shows_the_usage_of_its_own_subcommand() {
    // clap leaves the usage out of this one; the program adds the subcommand's own.
    for (args, usage) in [
        (vec!["fk", "--lengths"], "Usage: stewart fk [OPTIONS]"),
        (vec!["ik", "--pose"], "Usage: stewart ik [OPTIONS]"),
        (
            vec!["climb", "serve", "--listen"],
            "Usage: stewart climb serve [OPTIONS]",
        ),
    ] {
        let err = usage_error(stewart().args(&args), "a value is required");
        assert!(err.contains(usage), "{args:?}: {err}");
    }
}

#[test]
fn every_malformed_address_is_bad_input() {
    for (args, needle) in [
        (
            vec!["climb", "robot", "--connect", "nonsense"],
            "--connect = \"nonsense\" must be HOST:PORT",
        ),
        (
            vec!["climb", "robot", "--connect", "127.0.0.1:0"],
            "--connect = \"127.0.0.1:0\" must be HOST:PORT",
        ),
        (
            vec!["climb", "robot", "--connect", "bad-.org:80"],
            "must be HOST:PORT",
        ),
        (
            vec!["climb", "serve", "--listen", "nonsense"],
            "--listen = \"nonsense\" must be IP:PORT",
        ),
        (
            vec!["climb", "serve", "--listen", "localhost:7000"],
            "must be IP:PORT",
        ),
    ] {
        one_line_error(stewart().args(&args), 2, needle);
    }
}

#[test]
fn bodies_no_rigid_body_could_be_are_refused_by_every_command_alike() {
    // Derived from several values: checked once, before anything runs, whichever command
    // reads the scenario, with the same words.
    let car = FAST.lines().find(|l| l.starts_with("inertia = ")).unwrap();
    let cylinder = FAST
        .lines()
        .find(|l| l.starts_with("cylinder_inertia = "))
        .unwrap();
    for (from, to, needle) in [
        (
            car,
            "inertia = [1.0, 1.0, 1e12]",
            "car.inertia[2] = 1e12 must not exceed the sum of the other two principal moments",
        ),
        (
            cylinder,
            "cylinder_inertia = [1.0, 2.5]",
            "legs.cylinder_inertia[1] = 2.5 must be at most twice the transverse moment",
        ),
        (
            "cylinder_com = 0.9",
            "cylinder_com = 100",
            "legs.cylinder_com = 100 must be at most the shortest leg length, 2.3 m",
        ),
        (
            "rod_com = 1.0",
            "rod_com = 2.31",
            "legs.rod_com = 2.31 must be at most the shortest leg length, 2.3 m",
        ),
    ] {
        let text = edit(FAST, from, to);
        let a = suspension_error(&text, &["--duration", "1"], needle);
        let b = export_error(&text, needle);
        assert_eq!(after_file(&a), after_file(&b));
        assert!(a.contains(&format!("line {}:", line_of(&text, to))), "{a}");
    }
    // A thin plate (A + B = C) is a body.
    let plate = edit(FAST, car, "inertia = [1.0, 2.0, 3.0]");
    let f = toml_file(&plate);
    stewart()
        .args(["export", "mjcf", "--scenario", &path(&f)])
        .assert()
        .success();
}

#[test]
fn waypoints_too_close_for_a_run_are_refused() {
    let tracking = include_str!("../../../scenarios/fast-feed-tracking.toml");
    let text = edit(tracking, "waypoint_s = 5.0", "waypoint_s = 1e-9");
    suspension_error(
        &text,
        &["--duration", "1"],
        "tracking.waypoint_s = 1e-9 must be a finite number in [0.1, 3600] s",
    );
}

#[test]
fn a_cable_without_a_span_and_a_centre_of_pressure_off_its_body_are_bad_input() {
    // No NaN in a message: a cable of zero length, or one hanging straight down, is named.
    for (to, needle) in [
        (
            "anchor = [1.4489, 0.3882, 150.5]",
            "cables[0].anchor: is 0 m from the cable's attachment",
        ),
        (
            "anchor = [1.4489, 0.3882, 330.5]",
            "cables[0].anchor: is straight above or below the cable's attachment",
        ),
    ] {
        let text = edit(FAST, "anchor = [212.132, 212.132, 330.0]", to);
        let e = one_line_error(
            stewart().args([
                "suspension",
                "--duration",
                "1",
                "--scenario",
                &path(&toml_file(&text)),
            ]),
            2,
            needle,
        );
        assert!(!e.contains("NaN"), "{e}");
    }
    let text = edit(
        FAST,
        "center_of_pressure = [0.0, 0.0, 0.0]",
        "center_of_pressure = [0.0, 0.0, 1e5]",
    );
    suspension_error(
        &text,
        &["--duration", "1"],
        "car.center_of_pressure[2] = 100000 must be a finite number in [-100, 100] m",
    );
}

#[test]
fn a_token_file_is_a_small_regular_file() {
    // /dev/zero never ends; a token past 4 KiB is no token: both refused at once, exit 2.
    one_line_error(
        stewart().args([
            "climb",
            "serve",
            "--listen",
            "127.0.0.1:0",
            "--once",
            "--token-file",
            "/dev/zero",
        ]),
        2,
        "--token-file: /dev/zero: not a regular file",
    );
    let big = toml_file(&"x".repeat(5000));
    let err = one_line_error(
        stewart()
            .args([
                "climb",
                "serve",
                "--listen",
                "127.0.0.1:0",
                "--once",
                "--token-file",
            ])
            .arg(big.path()),
        2,
        "larger than the 4096-byte limit of a token file",
    );
    assert!(err.starts_with("error: --token-file: "), "{err}");
}
