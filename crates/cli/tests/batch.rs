//! `stewart fk --batch` as a user sees it: streams, the header rule, refused rows, the exit
//! codes of a batch, `.npy` in and out, and results that do not depend on the threads.

mod common;

use common::{json, json_stdout, one_line_error, stewart};
use std::io::Write;
use std::path::Path;

/// Warm rows: the built-in robot's leg lengths along a smooth path (row `k` at time
/// `k · dt`), as the shortest round-trip decimals.
fn warm_rows(n: usize, dt: f64) -> Vec<[f64; 6]> {
    let g = stewart_kinematics::builtin_cpr();
    (0..n)
        .map(|k| {
            let p = stewart_kinematics::sample::smooth_path(&g, k as f64 * dt);
            stewart_kinematics::leg_lengths(&g, &p)
        })
        .collect()
}

fn csv_text(rows: &[[f64; 6]]) -> String {
    let mut s = String::from("l1,l2,l3,l4,l5,l6\n");
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| x.to_string()).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

fn file_with(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p.to_str().unwrap().to_string()
}

fn stdout_of(cmd: &mut assert_cmd::Command) -> String {
    String::from_utf8(cmd.assert().success().get_output().stdout.clone()).unwrap()
}

/// A hand-written NPY 1.0 file of float64 rows (the format's published layout).
fn npy_bytes(rows: &[Vec<f64>]) -> Vec<u8> {
    let cols = rows.first().map_or(6, |r| r.len());
    let dict = format!(
        "{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {cols}), }}",
        rows.len()
    );
    let total = (10 + dict.len() + 1).div_ceil(64) * 64;
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&((total - 10) as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    for r in rows {
        for x in r {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    out
}

/// The shape and values of a `.npy` file, its header checked by hand.
fn read_npy(bytes: &[u8]) -> (usize, usize, Vec<f64>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "NPY 1.0 magic");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0, "header padded to 64 bytes");
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    assert!(header.ends_with('\n'));
    let header = header.trim_end();
    let prefix = "{'descr': '<f8', 'fortran_order': False, 'shape': (";
    assert!(header.starts_with(prefix), "{header}");
    let shape = &header[prefix.len()..header.find(')').unwrap()];
    let dims: Vec<usize> = shape
        .split(',')
        .map(|d| d.trim().parse().unwrap())
        .collect();
    let data: Vec<f64> = bytes[10 + len..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(data.len(), dims[0] * dims[1], "data as the header says");
    (dims[0], dims[1], data)
}

/// The numbers of each CSV line of poses (`ok` lines; header skipped).
fn csv_numbers(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| match c {
                    "ok" => 1.0,
                    "failed" => 0.0,
                    "" => f64::NAN,
                    c => c.parse::<f64>().unwrap(),
                })
                .collect()
        })
        .collect()
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn a_stream_is_read_once_from_a_pipe_or_dash() {
    let text = csv_text(&warm_rows(50, 1.0));
    let dir = tempfile::tempdir().unwrap();
    let path = file_with(dir.path(), "b.csv", text.as_bytes());
    let from_file = stdout_of(stewart().args(["fk", "--batch", &path]));
    assert_eq!(from_file.lines().count(), 51);
    for name in ["-", "/dev/stdin"] {
        let piped = stdout_of(
            stewart()
                .args(["fk", "--batch", name])
                .write_stdin(text.clone()),
        );
        assert_eq!(piped, from_file, "--batch {name}");
    }
    // Process substitution hands over a pipe too: a FIFO read once.
    let out = std::process::Command::new("bash")
        .arg("-c")
        .arg(format!(
            "{:?} fk --batch <(cat {path:?}) --json",
            assert_cmd::cargo::cargo_bin("stewart")
        ))
        .output()
        .unwrap();
    if out.status.code() != Some(127) {
        let v = json(&out.stdout);
        assert_eq!(
            (v["rows"].as_u64(), v["solved"].as_u64()),
            (Some(50), Some(50))
        );
    }
}

/// Only the documented header is a header: anything else on line 1 is a data row, parsed or
/// refused with its line and column.
#[test]
fn line_one_is_the_documented_header_or_a_data_row() {
    let dir = tempfile::tempdir().unwrap();
    let good = "0.65,0.66,0.64,0.67,0.65,0.66\n";
    for first in [
        "l1,l2,l3,l4,l5,l6",
        " l1, l2 ,l3,l4,l5,l6 ",
        "l1,l2,l3,l4,l5,l6,x,y,z,roll,pitch,yaw",
    ] {
        let p = file_with(dir.path(), "h.csv", format!("{first}\r\n{good}").as_bytes());
        let v = json_stdout(stewart().args(["fk", "--batch", &p, "--json"]));
        assert_eq!(v["rows"], 1, "{first}");
    }
    // A data row on line 1 is a row, not a header.
    let p = file_with(dir.path(), "d.csv", format!("{good}{good}").as_bytes());
    let v = json_stdout(stewart().args(["fk", "--batch", &p, "--json"]));
    assert_eq!(v["rows"], 2);
    for (first, needle) in [
        ("0.65;0.66;0.64;0.67;0.65;0.66", "line 1: column 1: \"0.65;0.66;0.64;0.67;0.65;0.66\" is not a number (cells are separated by commas, not semicolons)"),
        ("0.65\t0.66\t0.64\t0.67\t0.65\t0.66", "line 1: column 1: \"0.65\\t0.66"),
        ("\"0.65\",\"0.66\",\"0.64\",\"0.67\",\"0.65\",\"0.66\"", "line 1: column 1: \"\\\"0.65\\\"\" is not a number (cells are plain numbers, not quoted)"),
        ("hello world", "line 1: column 1: \"hello world\" is not a number"),
        ("0.65m,0.66m,0.64m,0.67m,0.65m,0.66m", "line 1: column 1: \"0.65m\" is not a number (lengths in metres"),
        ("L1,L2,L3,L4,L5,L6", "line 1: column 1: \"L1\" is not a number"),
        ("l1,l2,l3,l4,l5,l6,x,y,z", "line 1: column 1: \"l1\" is not a number"),
    ] {
        let p = file_with(dir.path(), "bad.csv", format!("{first}\n{good}{good}").as_bytes());
        let mut cmd = stewart();
        cmd.args(["fk", "--batch", &p]);
        one_line_error(&mut cmd, 2, &format!("{p}: {needle}"));
    }
    // Two semicolon rows: line 1 is blamed, not line 2.
    let p = file_with(
        dir.path(),
        "semi.csv",
        b"0.65;0.66;0.64;0.67;0.65;0.66\n0.65;0.66;0.64;0.67;0.65;0.66\n",
    );
    let mut cmd = stewart();
    cmd.args(["fk", "--batch", &p]);
    one_line_error(&mut cmd, 2, "line 1: column 1:");
}

/// A batch in which no row was solved is a failed computation (exit 1), with its report.
#[test]
fn a_batch_that_solved_nothing_exits_1_with_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let unreachable = "0.45,0.85,0.45,0.85,0.45,0.85\n";
    let p = file_with(dir.path(), "u.csv", unreachable.repeat(3).as_bytes());
    let out = stewart()
        .args(["fk", "--batch", &p, "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out.stdout);
    assert_eq!(
        (
            v["rows"].as_u64(),
            v["solved"].as_u64(),
            v["failed"].as_u64()
        ),
        (Some(3), Some(0), Some(3))
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err, format!("error: {p}: none of the 3 rows was solved\n"));
    // Text mode: the summary, the failures, then the error line; the poses file is kept.
    let poses = dir.path().join("poses.csv");
    let out = stewart()
        .args(["fk", "--batch", &p, "--out"])
        .arg(&poses)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("3 rows, 0 solved, 3 failed"), "{err}");
    assert!(err.lines().nth(1).unwrap().starts_with("line 1: "), "{err}");
    assert!(err.ends_with("none of the 3 rows was solved\n"), "{err}");
    assert_eq!(
        std::fs::read_to_string(&poses)
            .unwrap()
            .matches(",failed\n")
            .count(),
        3
    );
    // One solved row among failures is a success; an empty table too.
    let p = file_with(
        dir.path(),
        "m.csv",
        format!("{unreachable}0.65,0.66,0.64,0.67,0.65,0.66\n").as_bytes(),
    );
    stewart().args(["fk", "--batch", &p]).assert().success();
    let p = file_with(dir.path(), "e.csv", b"l1,l2,l3,l4,l5,l6\n");
    let v = json_stdout(stewart().args(["fk", "--batch", &p, "--json"]));
    assert_eq!(v["rows"], 0);
}

/// A line is at most 4096 bytes; reading stops as soon as a line passes it, even on an
/// endless line (a hang otherwise).
#[test]
fn an_endless_line_is_refused_at_the_cap() {
    let mut cmd = stewart();
    cmd.args(["fk", "--batch", "/dev/zero"]);
    one_line_error(
        &mut cmd,
        2,
        "/dev/zero: line 1: longer than the 4096-byte limit of a batch line",
    );
    let dir = tempfile::tempdir().unwrap();
    // 4096 bytes exactly is read (a comment), 4097 is not.
    let ok = format!("#{}\n0.65,0.66,0.64,0.67,0.65,0.66\n", "x".repeat(4095));
    let p = file_with(dir.path(), "ok.csv", ok.as_bytes());
    stewart().args(["fk", "--batch", &p]).assert().success();
    let long = format!("0.65,0.66,0.64,0.67,0.65,0.66\n#{}\n", "x".repeat(4096));
    let p = file_with(dir.path(), "long.csv", long.as_bytes());
    let mut cmd = stewart();
    cmd.args(["fk", "--batch", &p]);
    // The stream already held the first row's pose: it is a stream, the error ends it.
    let out = cmd.output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr).unwrap(),
        format!("error: {p}: line 2: longer than the 4096-byte limit of a batch line\n")
    );
    // A long cell is quoted in part.
    let wide = format!("{},0.66,0.64,0.67,0.65,0.66\n", "7".repeat(3000) + "x");
    let p = file_with(dir.path(), "wide.csv", wide.as_bytes());
    let mut cmd = stewart();
    cmd.args(["fk", "--batch", &p]);
    let e = one_line_error(&mut cmd, 2, "line 1: column 1: \"777");
    assert!(e.len() < 200 + p.len(), "{e}");
    assert!(e.contains("…(3001 chars)"), "{e}");
}

#[test]
fn out_without_batch_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.csv");
    let mut cmd = stewart();
    cmd.args(["fk", "--lengths", "0.65,0.66,0.64,0.67,0.65,0.66", "--out"])
        .arg(&x);
    one_line_error(&mut cmd, 2, "--out goes with --batch FILE");
    assert!(!x.exists());
    let mut cmd = stewart();
    cmd.args([
        "fk",
        "--lengths",
        "0.65,0.66,0.64,0.67,0.65,0.66",
        "--threads",
        "2",
    ]);
    one_line_error(&mut cmd, 2, "--threads goes with --batch FILE");
}

/// Bad input found after output was produced: `--out` leaves nothing; stdout (a stream)
/// holds exactly the rows before the bad one, then one error line and exit 2.
#[test]
fn bad_input_after_output_leaves_no_file_and_ends_the_stream() {
    let rows = warm_rows(5000, 0.5);
    let mut text = csv_text(&rows);
    // Line 4501 (data row 4500, in the third block of rows) is bad.
    let mut lines: Vec<&str> = text.lines().collect();
    lines[4500] = "0.65,0.66,0.64,0.67,0.65,x";
    text = lines.join("\n") + "\n";
    let dir = tempfile::tempdir().unwrap();
    let p = file_with(dir.path(), "b.csv", text.as_bytes());
    let outdir = tempfile::tempdir().unwrap();
    for name in ["poses.csv", "poses.npy"] {
        let mut cmd = stewart();
        cmd.args(["fk", "--batch", &p, "--out"])
            .arg(outdir.path().join(name));
        one_line_error(
            &mut cmd,
            2,
            "b.csv: line 4501: column 6: \"x\" is not a number",
        );
        assert!(
            std::fs::read_dir(outdir.path()).unwrap().next().is_none(),
            "{name}"
        );
    }
    let out = stewart().args(["fk", "--batch", &p]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    let poses = String::from_utf8(out.stdout).unwrap();
    assert_eq!(poses.lines().count(), 1 + 4499);
    assert!(poses.ends_with(",ok\n"));
}

/// The poses do not depend on the number of threads, and the rows of one sequence are
/// warm-started from each other (fewer Newton iterations) while the first row of each
/// sequence (every 256 rows: a block of 1024 is four) starts from the home pose.
#[test]
fn results_do_not_depend_on_the_threads() {
    let rows = warm_rows(7000, 0.2);
    let dir = tempfile::tempdir().unwrap();
    let p = file_with(dir.path(), "b.csv", csv_text(&rows).as_bytes());
    let one = stdout_of(stewart().args(["fk", "--batch", &p, "--threads", "1"]));
    for threads in ["2", "3", "8"] {
        let other = stdout_of(stewart().args(["fk", "--batch", &p, "--threads", threads]));
        assert!(one == other, "--threads {threads} differs from --threads 1");
    }
    let lines: Vec<&str> = one.lines().collect();
    let iterations = |k: usize| {
        lines[1 + k]
            .split(',')
            .nth(11)
            .unwrap()
            .parse::<u64>()
            .unwrap()
    };
    // Row 1024 starts a block, row 256 the second sequence of the first block: both are
    // solved from home, as a single cold solve is.
    for start in [1024, 256] {
        let cold = stdout_of(stewart().args([
            "fk",
            "--lengths",
            &rows[start].map(|x| x.to_string()).join(","),
            "--json",
        ]));
        let cold = json(cold.as_bytes());
        assert_eq!(
            iterations(start),
            cold["solutions"][0]["iterations"].as_u64().unwrap(),
            "row {start}"
        );
        assert!(
            iterations(start) > iterations(start - 1),
            "row {start}: {} {}",
            iterations(start),
            iterations(start - 1)
        );
    }
    // The pose of every row reproduces its lengths (inverse kinematics of the output).
    let g = stewart_kinematics::builtin_cpr();
    for (k, row) in rows.iter().enumerate().step_by(97) {
        let v: Vec<f64> = lines[1 + k]
            .split(',')
            .take(6)
            .map(|c| c.parse().unwrap())
            .collect();
        let pose = stewart_kinematics::pose::from_xyz_rpy_deg(v.try_into().unwrap());
        let l = stewart_kinematics::leg_lengths(&g, &pose);
        for (a, b) in l.iter().zip(row) {
            assert!((a - b).abs() < 1e-9, "row {k}: {a} vs {b}");
        }
    }
}

/// The output of a recorded file (tests/data: warm rows, rows with guesses, one
/// unreachable row) against the output recorded before the extrapolated warm start
/// (`fk::WarmStart`), which changes the rows it predicts in their last bits:
///
/// * the rows solved without a prediction (the first two, those with guess columns) are
///   the recorded ones bit for bit, so the numbers are written as precisely as before,
///   except for roll and yaw, whose formula changed in their last bits (they are those
///   of the recorded rotation bit for bit, and its recorded angles to 1e-12°);
/// * every row fails or succeeds as recorded, and each pose agrees with the recorded one
///   and with an independent cold `fk::newton` solve of its lengths (from the home pose)
///   to 1e-10 m in position and 1e-10 rad in rotation; its residual is at most 1e-12 m
///   and the inverse kinematics of the written pose reproduces the row's lengths to
///   1e-9 m.
#[test]
fn output_agrees_with_the_recorded_output_and_with_cold_solves() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let input = data.join("batch_reference.csv");
    let recorded = std::fs::read_to_string(data.join("batch_reference_poses.csv")).unwrap();
    let now = stdout_of(stewart().arg("fk").arg("--batch").arg(&input));
    assert_eq!(now.lines().next(), recorded.lines().next(), "the header");
    let (a, b) = (csv_numbers(&recorded), csv_numbers(&now));
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 100);
    // The data rows of the input: lengths and whether the row has a guess.
    let rows: Vec<(Vec<f64>, bool)> = std::fs::read_to_string(&input)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let v: Result<Vec<f64>, _> = l.split(',').map(|c| c.trim().parse::<f64>()).collect();
            v.ok().map(|v| (v[..6].to_vec(), v.len() == 12))
        })
        .collect();
    assert_eq!(rows.len(), a.len());
    let g = stewart_kinematics::builtin_cpr();
    let opts = stewart_kinematics::fk::NewtonOptions::default();
    let (mut exact, mut guessed) = (0, 0);
    for (k, ((x, y), (lengths, has_guess))) in a.iter().zip(&b).zip(&rows).enumerate() {
        assert_eq!(x.len(), y.len(), "row {k}");
        assert_eq!(x[12], y[12], "row {k}: the status");
        if k < 2 || *has_guess {
            // Position, pitch, quaternion, residual, iterations, status: bit for bit.
            for (c, (u, v)) in x.iter().zip(y).enumerate() {
                if c != 3 && c != 5 {
                    assert!(same_bits(*u, *v), "row {k}, column {c}: {u:e} vs {v:e}");
                }
            }
            // Roll and yaw: the recording's came from nalgebra's `euler_angles`, which
            // divides each atan2's arguments by cos(pitch); `pose::to_xyz_rpy_deg` no
            // longer does. All three angles are bit for bit those of the recorded pose
            // (its quaternion taken as written, no renormalization), and roll and yaw its
            // recorded ones to rounding.
            let recorded = stewart_kinematics::Isometry3::from_parts(
                stewart_kinematics::Vector3::new(x[0], x[1], x[2]).into(),
                stewart_kinematics::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
                    x[6], x[7], x[8], x[9],
                )),
            );
            let angles = stewart_kinematics::pose::to_xyz_rpy_deg(&recorded);
            for c in 3..6 {
                assert!(
                    same_bits(angles[c], y[c]),
                    "row {k}, column {c}: {} vs {:e}",
                    angles[c],
                    y[c]
                );
                assert!(
                    (x[c] - y[c]).abs() <= 1e-12,
                    "row {k}, column {c}: {:e} vs {:e}",
                    x[c],
                    y[c]
                );
            }
            exact += 1;
            guessed += usize::from(*has_guess);
        }
        if y[12] == 0.0 {
            continue;
        }
        let l: [f64; 6] = lengths.clone().try_into().unwrap();
        let pose = |v: &[f64]| {
            stewart_kinematics::Isometry3::from_parts(
                stewart_kinematics::Vector3::new(v[0], v[1], v[2]).into(),
                stewart_kinematics::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    v[6], v[7], v[8], v[9],
                )),
            )
        };
        let (then, got) = (pose(x), pose(y));
        let cold = stewart_kinematics::fk::newton(&g, &l, &g.home_pose(), &opts)
            .unwrap()
            .pose;
        for other in [then, cold] {
            let dt = (got.translation.vector - other.translation.vector).norm();
            let dr = got.rotation.angle_to(&other.rotation);
            assert!(dt < 1e-10 && dr < 1e-10, "row {k}: {dt:e} m, {dr:e} rad");
        }
        assert!(y[10] <= 1e-12, "row {k}: residual {}", y[10]);
        let written = stewart_kinematics::pose::from_xyz_rpy_deg(y[..6].try_into().unwrap());
        for (u, v) in stewart_kinematics::leg_lengths(&g, &written).iter().zip(&l) {
            assert!((u - v).abs() < 1e-9, "row {k}: {u} vs {v}");
        }
    }
    assert!(
        guessed >= 5 && exact == guessed + 2,
        "{exact} rows bit for bit"
    );
}

/// `.npy` in and out: the same solves as the CSV path, float64 for float64.
#[test]
fn npy_input_and_output_match_the_csv_path() {
    let rows = warm_rows(3000, 0.3);
    let dir = tempfile::tempdir().unwrap();
    let csv = file_with(dir.path(), "b.csv", csv_text(&rows).as_bytes());
    let mut as_rows: Vec<Vec<f64>> = rows.iter().map(|r| r.to_vec()).collect();
    // One unreachable row: a failed row is NaN with status 0.
    as_rows[10] = vec![0.45, 0.85, 0.45, 0.85, 0.45, 0.85];
    let mut with_bad = csv_text(&rows);
    with_bad = with_bad.replacen(
        &csv_text(&rows[10..11])["l1,l2,l3,l4,l5,l6\n".len()..],
        "0.45,0.85,0.45,0.85,0.45,0.85\n",
        1,
    );
    let csv_bad = file_with(dir.path(), "bad.csv", with_bad.as_bytes());
    let npy = file_with(dir.path(), "b.npy", &npy_bytes(&as_rows));
    let csv_out = stdout_of(stewart().args(["fk", "--batch", &csv_bad]));
    let want = csv_numbers(&csv_out);
    assert_eq!(want[10][12], 0.0);
    for input in [&npy, &csv_bad] {
        let out = dir.path().join("poses.npy");
        let r = json_stdout(
            stewart()
                .args(["fk", "--batch", input, "--json", "--out"])
                .arg(&out),
        );
        assert_eq!(
            (r["rows"].as_u64(), r["failed"].as_u64()),
            (Some(3000), Some(1))
        );
        let (n, cols, data) = read_npy(&std::fs::read(&out).unwrap());
        assert_eq!((n, cols), (3000, 13));
        for (k, w) in want.iter().enumerate() {
            for (c, v) in w.iter().enumerate() {
                assert!(same_bits(data[k * 13 + c], *v), "{input} row {k} col {c}");
            }
        }
    }
    // The failure of a .npy row names its row (from 0); no line.
    let r = json_stdout(
        stewart()
            .args(["fk", "--batch", &npy, "--json", "--out"])
            .arg(dir.path().join("p.csv")),
    );
    assert_eq!(r["failures"][0]["row"], 10);
    assert!(r["failures"][0].get("line").is_none());
    // Guess columns in a .npy: 12 columns.
    let twelve: Vec<Vec<f64>> = rows[..5]
        .iter()
        .map(|r| [r.to_vec(), vec![0.0, 0.0, 0.6, 0.0, 0.0, 0.0]].concat())
        .collect();
    let p = file_with(dir.path(), "g.npy", &npy_bytes(&twelve));
    let v = json_stdout(stewart().args(["fk", "--batch", &p, "--json"]));
    assert_eq!(v["solved"], 5);
    let _ = csv;
}

fn big_endian(npy: &[u8]) -> Vec<u8> {
    let mut b = npy.to_vec();
    let at = b.windows(3).position(|w| w == b"<f8").unwrap();
    b[at] = b'>';
    b
}

#[test]
fn bad_npy_files_are_refused_with_their_name() {
    let dir = tempfile::tempdir().unwrap();
    let rows = vec![vec![0.65, 0.66, 0.64, 0.67, 0.65, 0.66]; 3];
    let good = npy_bytes(&rows);
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (
            good[..good.len() - 4].to_vec(),
            "the data ends after 2 of the 3 rows its .npy header gives",
        ),
        (
            [good.clone(), vec![0; 8]].concat(),
            "more data than the (3, 6) array its .npy header gives",
        ),
        (big_endian(&good), ".npy header: dtype \">f8\" is not read"),
        (npy_bytes(&[vec![0.65; 7]]), "shape [1, 7]"),
        (
            npy_bytes(&[vec![0.65, 0.66, f64::NAN, 0.67, 0.65, 0.66]]),
            "row 0: column 3: NaN must be a finite number",
        ),
        (good[..30].to_vec(), "the file ends inside its header"),
    ];
    for (bytes, needle) in cases {
        let p = file_with(dir.path(), "x.npy", &bytes);
        let mut cmd = stewart();
        cmd.args(["fk", "--batch", &p, "--out"])
            .arg(dir.path().join("o.npy"));
        one_line_error(&mut cmd, 2, needle);
        assert!(!dir.path().join("o.npy").exists());
    }
}

/// numpy reads the output directly (skipped when python3 with numpy is absent).
#[test]
fn numpy_loads_the_output() {
    let has_numpy = std::process::Command::new("python3")
        .args(["-c", "import numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_numpy {
        eprintln!("skipped: python3 with numpy is not installed");
        return;
    }
    let rows = warm_rows(100, 1.0);
    let dir = tempfile::tempdir().unwrap();
    let csv = file_with(dir.path(), "b.csv", csv_text(&rows).as_bytes());
    let out = dir.path().join("p.npy");
    stewart()
        .args(["fk", "--batch", &csv, "--out"])
        .arg(&out)
        .assert()
        .success();
    // numpy writes the input too.
    let np_in = dir.path().join("in.npy");
    let script = format!(
        "import numpy as np\n\
         a = np.load({out:?})\n\
         assert a.dtype == np.float64 and a.shape == (100, 13), (a.dtype, a.shape)\n\
         l = np.loadtxt({csv:?}, delimiter=',', skiprows=1)\n\
         np.save({np_in:?}, l)\n\
         print(repr(float(a[7, 2])), int(a[:, 12].sum()))\n",
        out = out.to_str().unwrap(),
        csv = csv,
        np_in = np_in.to_str().unwrap(),
    );
    let py = std::process::Command::new("python3")
        .args(["-c", &script])
        .output()
        .unwrap();
    assert!(
        py.status.success(),
        "{}",
        String::from_utf8_lossy(&py.stderr)
    );
    let said = String::from_utf8(py.stdout).unwrap();
    let text = stdout_of(stewart().args(["fk", "--batch", &csv]));
    let z: f64 = text
        .lines()
        .nth(8)
        .unwrap()
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(said.trim(), format!("{z:?} 100"));
    let from_numpy = stdout_of(stewart().args(["fk", "--batch", np_in.to_str().unwrap()]));
    assert_eq!(from_numpy, text, "numpy's own .npy as input");
}

/// `--method constraints` and `--method all` batches: every pose reproduces its row's
/// lengths; `all` lists the modes of `fk --method all`, row by row.
#[test]
fn constraints_and_all_modes_batches() {
    let rows = warm_rows(6, 3.0);
    let dir = tempfile::tempdir().unwrap();
    let p = file_with(
        dir.path(),
        "b.csv",
        format!("{}0.45,0.85,0.45,0.85,0.45,0.85\n", csv_text(&rows)).as_bytes(),
    );
    let g = stewart_kinematics::builtin_cpr();
    let check = |cells: &[&str], row: &[f64; 6]| {
        let v: Vec<f64> = cells.iter().take(6).map(|c| c.parse().unwrap()).collect();
        let pose = stewart_kinematics::pose::from_xyz_rpy_deg(v.try_into().unwrap());
        for (a, b) in stewart_kinematics::leg_lengths(&g, &pose).iter().zip(row) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    };
    let out = stewart()
        .args(["fk", "--batch", &p, "--method", "constraints"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for (line, row) in text.lines().skip(1).zip(&rows) {
        check(&line.split(',').collect::<Vec<_>>(), row);
    }
    let out = stewart()
        .args(["fk", "--batch", &p, "--method", "all"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("row,mode,x,y,z,"));
    let lines: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    for (k, row) in rows.iter().enumerate() {
        let modes: Vec<&Vec<&str>> = lines.iter().filter(|c| c[0] == k.to_string()).collect();
        let single = json_stdout(stewart().args([
            "fk",
            "--lengths",
            &row.map(|x| x.to_string()).join(","),
            "--method",
            "all",
            "--json",
        ]));
        assert_eq!(
            modes.len(),
            single["solutions"].as_array().unwrap().len(),
            "row {k}"
        );
        for (m, cells) in modes.iter().enumerate() {
            assert_eq!(cells[1], m.to_string());
            check(&cells[2..], row);
        }
    }
    let last = lines.last().unwrap();
    assert_eq!(
        (last[0], last[1], *last.last().unwrap()),
        ("6", "", "failed")
    );
    // One row per block: the rows are shared by the workers and come out in order.
    for threads in ["1", "3"] {
        let other = stdout_of(stewart().args([
            "fk",
            "--batch",
            &p,
            "--method",
            "all",
            "--threads",
            threads,
        ]));
        assert!(other == text, "--method all --threads {threads} differs");
    }
    // The JSON: per row an array of modes, null for the failed row.
    let v = json_stdout(stewart().args(["fk", "--batch", &p, "--method", "all", "--json"]));
    assert_eq!(
        (v["rows"].as_u64(), v["failed"].as_u64()),
        (Some(7), Some(1))
    );
    assert!(v["poses"][6].is_null());
    assert!(!v["poses"][0].as_array().unwrap().is_empty());
    let mut cmd = stewart();
    cmd.args([
        "fk",
        "--batch",
        &p,
        "--method",
        "all",
        "--guess",
        "0,0,0.6,0,0,0",
    ]);
    one_line_error(&mut cmd, 2, "--guess");
}

/// A failed write to standard output is an output error (exit 74), not a panic.
#[test]
fn a_full_stdout_is_an_output_error() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let p = file_with(
        dir.path(),
        "b.csv",
        csv_text(&warm_rows(3000, 0.1)).as_bytes(),
    );
    for extra in [&[][..], &["--json"][..]] {
        let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("stewart"))
            .args(["fk", "--batch", &p])
            .args(extra)
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(74), "{err}");
        assert!(
            err.starts_with("error: cannot write to standard output"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
}

#[test]
fn the_report_has_the_time_per_row_of_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = file_with(
        dir.path(),
        "b.csv",
        csv_text(&warm_rows(20, 1.0)).as_bytes(),
    );
    let v = json_stdout(stewart().args(["fk", "--batch", &p, "--json", "--threads", "2"]));
    let (solve, wall) = (
        v["solve_ns_per_item"].as_f64().unwrap(),
        v["wall_ns_per_item"].as_f64().unwrap(),
    );
    assert!(solve > 0.0 && wall > solve, "{solve} {wall}");
    assert_eq!(v["threads"], 2);
    assert_eq!(v["method"], "newton");
    let mut f = tempfile::NamedTempFile::new().unwrap();
    writeln!(f, "0.65,0.66,0.64,0.67,0.65,0.66").unwrap();
    let mut cmd = stewart();
    cmd.args([
        "fk",
        "--batch",
        f.path().to_str().unwrap(),
        "--threads",
        "0",
    ]);
    one_line_error(&mut cmd, 2, "--threads");
}
