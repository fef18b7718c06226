//! `stewart climb serve` and `stewart climb robot` in two processes spawned from the test:
//! the same files as the in-process climb, faults on the wire that change nothing, faults
//! of the robot that the interlocks survive, and a hand-written client.

mod common;

use common::{json_stdout, stewart, toml_file};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStderr, Command, Stdio};
use stewart_climb::protocol::{ToController, ToRobot};

const SHORT: &str = "kind = \"straight\"\nlength = 2.5\nradius = 0.2\n";

/// A controller listening on a free loopback port; killed when dropped.
struct Server {
    child: Child,
    port: u16,
    /// The rest of its stderr (after the `listening on` line).
    err: BufReader<ChildStderr>,
}

impl Server {
    fn start(extra: &[&str]) -> Server {
        let mut child = Command::new(assert_cmd::cargo::cargo_bin("stewart"))
            .args([
                "climb",
                "serve",
                "--listen",
                "127.0.0.1:0",
                "--frame-timeout-ms",
                "40",
            ])
            .args(extra)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut first = String::new();
        let mut err = BufReader::new(child.stderr.take().unwrap());
        err.read_line(&mut first).unwrap();
        let port = first
            .trim()
            .rsplit(':')
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("no port in {first:?}"));
        Server { child, port, err }
    }

    /// Waits for a `--once` server to exit: its exit code and the rest of its stderr.
    fn exit(&mut self) -> (Option<i32>, String) {
        let status = self.child.wait().unwrap();
        let mut rest = String::new();
        self.err.read_to_string(&mut rest).unwrap();
        (status.code(), rest)
    }

    fn addr(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"))
}

/// Checks the interlocks on a `commands.csv`: at least one ring clamped in every row, the
/// legs still while both rings are clamped, lengths within the stroke, speeds and
/// accelerations within the drive's limits (up to the file's 0.1 µm rounding). The
/// numeric columns are the first nine (the phase follows).
/// The files of two runs are byte for byte the same.
fn assert_same_outputs(one: &Path, two: &Path, label: &str) {
    for f in [
        "commands.csv",
        "poses.csv",
        "forces.csv",
        "summary.json",
        "log.txt",
    ] {
        assert!(read(one, f) == read(two, f), "{label}: {f} differs");
    }
}

fn assert_interlocks(commands: &str) {
    let rows: Vec<Vec<f64>> = commands
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(9).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 10);
    let (v_max, a_max) = (0.05, 0.10);
    let mut v_prev = [0.0; 6];
    for k in 0..rows.len() {
        let r = &rows[k];
        assert!(r[1] + r[2] >= 1.0, "both clamps open at t = {}", r[0]);
        assert!(r[3..].iter().all(|l| (0.45..=0.85).contains(l)), "{r:?}");
        if k == 0 {
            continue;
        }
        let p = &rows[k - 1];
        let dt = r[0] - p[0];
        assert!(dt > 0.0, "time goes back at {}", r[0]);
        if r[1] == 1.0 && r[2] == 1.0 && p[1] == 1.0 && p[2] == 1.0 {
            assert_eq!(
                &r[3..],
                &p[3..],
                "legs moved with both rings clamped at t = {}",
                r[0]
            );
        }
        for i in 0..6 {
            let v = (r[3 + i] - p[3 + i]) / dt;
            assert!(
                v.abs() <= v_max * (1.0 + 1e-3),
                "l{} speed {v} at t = {}",
                i + 1,
                r[0]
            );
            if (dt - 0.02).abs() < 1e-9 {
                let a = (v - v_prev[i]) / dt;
                assert!(
                    a.abs() <= a_max + 1e-2,
                    "l{} acceleration {a} at t = {}",
                    i + 1,
                    r[0]
                );
            }
            v_prev[i] = v;
        }
    }
}

/// Runs the robot against `server` on the short pipe with `extra` options, into `dir`.
fn robot(server: &Server, s: &Path, dir: &Path, extra: &[&str]) -> std::process::Output {
    stewart()
        .args([
            "climb",
            "robot",
            "--json",
            "--connect",
            &server.addr(),
            "--structure",
        ])
        .arg(s)
        .arg("--out")
        .arg(dir)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn two_processes_reproduce_the_in_process_climb_bit_for_bit() {
    let s = toml_file(SHORT);
    let one = tempfile::tempdir().unwrap();
    let v = json_stdout(
        stewart()
            .args(["climb", "--json", "--structure"])
            .arg(s.path())
            .arg("--out")
            .arg(one.path()),
    );
    assert_eq!(v["stop_reason"], "reached_top");
    let server = Server::start(&[]);
    // Clean, then with frames dropped, duplicated and late: retries and stale-frame
    // filtering make the faults invisible in the outputs.
    for extra in [
        &[][..],
        &[
            "--drop-frames",
            "0.003",
            "--duplicate-frames",
            "0.01",
            "--late-frames",
            "0.002",
            "--late-ms",
            "60",
        ][..],
    ] {
        let two = tempfile::tempdir().unwrap();
        let out = robot(&server, s.path(), two.path(), extra);
        assert!(
            out.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_same_outputs(one.path(), two.path(), &format!("{extra:?}"));
    }
}

#[test]
fn two_processes_reproduce_a_blended_s_curve_climb_bit_for_bit() {
    // Steps joined within each semicycle: setpoints flagged `via` at the reading points,
    // where the robot settles its truth and the controller plans the next step.
    let s = toml_file(SHORT);
    let scenario = toml_file(
        &include_str!("../../../scenarios/palm.toml")
            .replacen("motion = \"trapezoid\"", "motion = \"s-curve\"", 1)
            .replacen("blend = false", "blend = true", 1),
    );
    let one = tempfile::tempdir().unwrap();
    let v = json_stdout(
        stewart()
            .args(["climb", "--json", "--structure"])
            .arg(s.path())
            .arg("--scenario")
            .arg(scenario.path())
            .arg("--out")
            .arg(one.path()),
    );
    assert_eq!(v["stop_reason"], "reached_top");
    let server = Server::start(&[]);
    let two = tempfile::tempdir().unwrap();
    let out = robot(
        &server,
        s.path(),
        two.path(),
        &["--scenario", scenario.path().to_str().unwrap()],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_outputs(one.path(), two.path(), "blended");
    assert_interlocks(&read(two.path(), "commands.csv"));
}

#[test]
fn robot_faults_stop_cleanly_and_never_break_the_interlocks() {
    let s = toml_file(SHORT);
    let server = Server::start(&[]);
    for (extra, reason, code) in [
        (&["--clamp-fails", "2"][..], "clamp_failure", 1),
        (&["--clamp-fails", "1"][..], "clamp_failure", 1),
        (
            &["--stuck-ranger", "2:1", "--ranger-noise", "0.005"][..],
            "",
            0,
        ),
        (&["--actuator-lag", "0.3"][..], "", 0),
        (&["--disconnect-after", "700"][..], "lost_robot", 1),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = robot(&server, s.path(), dir.path(), extra);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{extra:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        let summary: serde_json::Value =
            serde_json::from_str(&read(dir.path(), "summary.json")).unwrap();
        if !reason.is_empty() {
            assert_eq!(summary["stop_reason"], reason, "{extra:?}");
        }
        assert_interlocks(&read(dir.path(), "commands.csv"));
    }
}

#[test]
fn a_hand_written_client_is_answered_and_its_bad_lines_refused() {
    // The robot side of the protocol written by hand: hello, then bad lines, then frames
    // that never confirm a clamp.
    let structure = stewart_climb::structure::Structure::straight(2.5, 0.2).unwrap();
    let robot = stewart_climb::Robot::builtin();
    let cfg = stewart_climb::ClimbConfig::default();
    let sim = stewart_climb::SimRobot::install(&structure, &robot, &cfg).unwrap();
    let hello = serde_json::to_string(&ToController::Hello(Box::new(sim.hello()))).unwrap();
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("stewart"))
        .args(["climb", "serve", "--stdio", "--frame-timeout-ms", "5000"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut w = child.stdin.take().unwrap();
    let mut r = BufReader::new(child.stdout.take().unwrap());
    writeln!(w, "{hello}").unwrap();
    let mut line = String::new();
    r.read_line(&mut line).unwrap();
    assert!(
        matches!(
            serde_json::from_str::<ToRobot>(&line).unwrap(),
            ToRobot::Welcome(_)
        ),
        "{line}"
    );
    // The first request: releasing ring 2.
    line.clear();
    r.read_line(&mut line).unwrap();
    let ToRobot::Clamp(c) = serde_json::from_str::<ToRobot>(&line).unwrap() else {
        panic!("{line}")
    };
    assert!(!c.close && c.ring.0 == stewart_climb::rings::Ring::Two);
    // Garbage, a second hello and an oversized line are refused, not acted on.
    writeln!(w, "{{not json").unwrap();
    writeln!(w, "{hello}").unwrap();
    writeln!(w, "{}", "x".repeat(70_000)).unwrap();
    let mut rejects = 0;
    for _ in 0..3 {
        line.clear();
        r.read_line(&mut line).unwrap();
        if let ToRobot::Reject(x) = serde_json::from_str::<ToRobot>(&line).unwrap() {
            assert!(!x.fatal);
            rejects += 1;
        }
    }
    assert_eq!(rejects, 3);
    // A frame claiming ring 2 still clamped: the release failed, the controller holds
    // (asks ring 2... already closed, nothing to close) and ends the mission.
    writeln!(
        w,
        r#"{{"type":"frame","seq":1,"ack":{},"t":0.0,"clamps":[true,true]}}"#,
        c.seq
    )
    .unwrap();
    let mut end = None;
    for _ in 0..20 {
        line.clear();
        if r.read_line(&mut line).unwrap() == 0 {
            break;
        }
        match serde_json::from_str::<ToRobot>(&line).unwrap() {
            ToRobot::End(e) => {
                end = Some(e);
                break;
            }
            ToRobot::Setpoint(_) => panic!("a setpoint with both rings clamped: {line}"),
            _ => {}
        }
    }
    assert_eq!(end.expect("an end message").reason, "clamp_failure");
    drop(w);
    let status = child.wait().unwrap();
    assert!(status.success());
}

#[test]
fn a_public_address_needs_a_token_and_a_wrong_token_is_refused() {
    common::one_line_error(
        stewart().args(["climb", "serve", "--listen", "0.0.0.0:0"]),
        2,
        "--token-file is required",
    );
    let token = toml_file("secret-123\n");
    let server = Server::start(&["--token-file", token.path().to_str().unwrap()]);
    let s = toml_file(SHORT);
    let dir = tempfile::tempdir().unwrap();
    // No token: refused.
    let out = robot(&server, s.path(), dir.path(), &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("refused"));
    // The right one: the climb runs.
    let out = robot(
        &server,
        s.path(),
        dir.path(),
        &["--token-file", token.path().to_str().unwrap()],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_palm_with_10_mm_of_injected_range_noise_recovers_over_the_wire() {
    // `climb robot --ranger-noise 0.01` on the built-in palm: without recovery the climb
    // stops 6.9 m up with stroke_limit; the controller recovers and reaches the top.
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let out = stewart()
        .args([
            "climb",
            "robot",
            "--json",
            "--connect",
            &server.addr(),
            "--ranger-noise",
            "0.01",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["stop_reason"], "reached_top", "{v}");
    assert!(v["recoveries"].as_u64().unwrap() >= 1, "{v}");
    assert_eq!(v["stroke_violations"], 0);
    assert_interlocks(&read(dir.path(), "commands.csv"));
}

#[test]
fn a_stuck_ranger_does_not_hide_the_top() {
    // Ring 2's first ranger keeps its first reading: past the end, the other two lose the
    // structure and the top is found as with three working rangers.
    let s = toml_file(SHORT);
    let server = Server::start(&[]);
    let dir = tempfile::tempdir().unwrap();
    let out = robot(&server, s.path(), dir.path(), &["--stuck-ranger", "2:1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&read(dir.path(), "summary.json")).unwrap();
    assert_eq!(summary["stop_reason"], "reached_top");
    assert!(read(dir.path(), "log.txt").contains("top: at most one ranger of ring 2"));
    // Ring 2 went no more than one step (and the beam cone's 21 mm) past the 2.5 m end.
    let poses = read(dir.path(), "poses.csv");
    let mut lines = poses.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = header.iter().position(|h| *h == "ring2_s_m").unwrap();
    let highest = lines
        .map(|l| l.split(',').nth(c).unwrap().parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    assert!(highest <= 2.5 + 0.05 + 0.0211 + 1e-3, "{highest}");
}

/// Asserts that a `serve --once` server exited with `code` and one `error:` line naming
/// `needle` after its session's line.
fn assert_exit(server: &mut Server, code: i32, needle: &str) {
    let (got, err) = server.exit();
    assert_eq!(got, Some(code), "{err}");
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{err}");
    assert!(errors[0].contains(needle), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.lines().count() >= 2,
        "the session's line is written: {err}"
    );
}

#[test]
fn serve_once_exits_0_at_the_goal_1_short_of_it_and_2_for_a_refused_session() {
    let s = toml_file(SHORT);
    let mut server = Server::start(&["--once"]);
    let dir = tempfile::tempdir().unwrap();
    assert!(robot(&server, s.path(), dir.path(), &[]).status.success());
    let (code, err) = server.exit();
    assert_eq!(code, Some(0), "{err}");
    assert!(!err.contains("error:"), "{err}");
    for (extra, needle) in [
        (&["--disconnect-after", "700"][..], "lost_robot"),
        (&["--clamp-fails", "2"][..], "clamp_failure"),
    ] {
        let mut server = Server::start(&["--once"]);
        let dir = tempfile::tempdir().unwrap();
        let out = robot(&server, s.path(), dir.path(), extra);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        assert_exit(&mut server, 1, needle);
        // The robot's outputs are written all the same.
        assert!(dir.path().join("summary.json").exists(), "{extra:?}");
    }
    // A wrong token, and none: the session is refused, bad input.
    let token = toml_file("secret-123\n");
    let wrong = toml_file("secret-456\n");
    for extra in [
        &["--token-file", wrong.path().to_str().unwrap()][..],
        &[][..],
    ] {
        let mut server = Server::start(&["--once", "--token-file", token.path().to_str().unwrap()]);
        let out = robot(&server, s.path(), dir.path(), extra);
        assert_eq!(out.status.code(), Some(1), "{extra:?}");
        assert_exit(&mut server, 2, "session refused");
    }
}

#[test]
fn both_clamps_reported_open_mid_move_are_held_closed_and_the_server_exits_1() {
    // A robot written in the test: the simulated robot, whose frames report both clamps
    // open from the 5th setpoint on. The controller's interlock refuses the next setpoint;
    // it holds (both rings commanded closed, no more setpoints) and ends with `interlock`.
    let structure = stewart_climb::structure::Structure::straight(2.5, 0.2).unwrap();
    let robot = stewart_climb::Robot::builtin();
    let cfg = stewart_climb::ClimbConfig::default();
    let mut sim = stewart_climb::SimRobot::install(&structure, &robot, &cfg).unwrap();
    let mut server = Server::start(&["--once"]);
    let stream = std::net::TcpStream::connect(server.addr()).unwrap();
    let mut w = stream.try_clone().unwrap();
    let mut r = BufReader::new(stream);
    let hello = ToController::Hello(Box::new(sim.hello()));
    writeln!(w, "{}", serde_json::to_string(&hello).unwrap()).unwrap();
    let (mut setpoints, mut refused_at) = (0, None);
    let mut after_refusal = Vec::new();
    let mut line = String::new();
    let end = loop {
        line.clear();
        assert!(r.read_line(&mut line).unwrap() > 0, "closed before the end");
        let msg: ToRobot = serde_json::from_str(&line).unwrap();
        if refused_at.is_some() {
            after_refusal.push(msg.clone());
        }
        match &msg {
            ToRobot::End(e) => break e.clone(),
            ToRobot::Event(e) if e.message.contains("no ring is confirmed clamped") => {
                refused_at = Some(setpoints);
            }
            ToRobot::Setpoint(_) => setpoints += 1,
            _ => {}
        }
        if let Some(mut f) = sim.handle(&msg) {
            if setpoints >= 5 {
                f.clamps = [false, false];
            }
            writeln!(
                w,
                "{}",
                serde_json::to_string(&ToController::Frame(f)).unwrap()
            )
            .unwrap();
        }
    };
    assert_eq!(end.reason, "interlock");
    assert!(
        refused_at.is_some(),
        "the controller's interlock refused a setpoint"
    );
    let closes: Vec<u8> = after_refusal
        .iter()
        .filter_map(|m| match m {
            ToRobot::Clamp(c) if c.close => Some(c.ring.0.number()),
            _ => None,
        })
        .collect();
    assert_eq!(closes, vec![1, 2], "{after_refusal:?}");
    assert!(!after_refusal
        .iter()
        .any(|m| matches!(m, ToRobot::Setpoint(_))));
    drop(w);
    assert_exit(&mut server, 1, "interlock");
}

#[test]
fn late_ms_beyond_a_minute_is_refused() {
    let err = common::one_line_error(
        stewart().args([
            "climb",
            "robot",
            "--connect",
            "127.0.0.1:9",
            "--late-ms",
            "18446744073709551615",
        ]),
        2,
        "--late-ms = 18446744073709551615 must be in 0..=60000",
    );
    assert!(!err.is_empty());
}
