//! The rules for output (docs/files.md, "Output files and exit codes"), as a user meets
//! them: a failed write to stdout or to a file is exit code 74 and one `error:` line; runs
//! never write through symlinks or onto devices; a directory of results is from one run;
//! two outputs of one run may not name the same file; a signal leaves no partial file.

mod common;

use common::stewart;
use std::fs;
use std::path::Path;
use std::process::{Command as Process, Stdio};

/// Exit code of an output that could not be written (`EX_IOERR`).
const EXIT_OUTPUT: i32 = 74;

/// How standard output is made unwritable.
#[derive(Clone, Copy, Debug)]
enum Unwritable {
    /// On /dev/full: every write fails with ENOSPC.
    Full,
    /// Closed before the program starts (`>&-`): every write would fail with EBADF.
    Closed,
}

/// Runs `args` with an unwritable stdout and asserts exit code 74 with one `error:` line.
fn fails_on_unwritable_stdout(args: &[&str], how: Unwritable) {
    let bin = assert_cmd::cargo::cargo_bin("stewart");
    let out = match how {
        Unwritable::Full => {
            let full = fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap();
            Process::new(bin).args(args).stdout(full).output().unwrap()
        }
        Unwritable::Closed => Process::new("sh")
            .arg("-c")
            .arg("exec \"$0\" \"$@\" >&-")
            .arg(bin)
            .args(args)
            .output()
            .unwrap(),
    };
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(EXIT_OUTPUT),
        "{how:?} {args:?}: {err}"
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{how:?} {args:?}: one line: {err}");
    assert!(
        lines[0].starts_with("error: cannot write to standard output"),
        "{how:?} {args:?}: {err}"
    );
}

#[test]
fn a_full_stdout_is_exit_74_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let batch = dir.path().join("b.csv");
    fs::write(&batch, "0.65,0.66,0.64,0.67,0.65,0.66\n").unwrap();
    let batch = batch.to_str().unwrap();
    for args in [
        vec!["ik", "--pose", "0,0,0.6,0,0,0"],
        vec!["ik", "--pose", "0,0,0.6,0,0,0", "--json"],
        vec!["fk", "--lengths", "0.65,0.66,0.64,0.67,0.65,0.66"],
        vec!["fk", "--lengths", "0.65,0.66,0.64,0.67,0.65,0.66", "--json"],
        vec![
            "fk",
            "--lengths",
            "0.65,0.66,0.64,0.67,0.65,0.66",
            "--method",
            "all",
            "--json",
        ],
        vec!["fk", "--batch", batch],
        vec!["fk", "--batch", batch, "--json"],
        vec!["export", "mjcf"],
        vec!["climb", "--scenario", "pipe"],
        vec!["climb", "--scenario", "pipe", "--json"],
        vec!["climb", "sweep", "--count", "2", "--json"],
        vec!["climb", "envelope", "--seeds", "1"],
        vec!["climb", "envelope", "--seeds", "1", "--json"],
        vec!["suspension", "--duration", "0.5"],
        vec!["suspension", "compare", "--duration", "0.5", "--json"],
        vec!["bench", "--poses", "20", "--json"],
        vec!["--help"],
        vec!["--version"],
        vec!["fk", "--help"],
    ] {
        fails_on_unwritable_stdout(&args, Unwritable::Full);
        fails_on_unwritable_stdout(&args, Unwritable::Closed);
    }
}

#[test]
fn a_closed_stdout_is_not_taken_for_dev_null() {
    // /dev/null itself is a fine standard output.
    let null = fs::OpenOptions::new()
        .write(true)
        .open("/dev/null")
        .unwrap();
    let out = Process::new(assert_cmd::cargo::cargo_bin("stewart"))
        .args(["ik", "--pose", "0,0,0.6,0,0,0"])
        .stdout(null)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn a_failed_write_to_a_file_is_exit_74_and_leaves_nothing() {
    // /dev/full as a directory entry cannot be written; a read-only directory stands in for a
    // full disk portably only when not root, so use a directory that vanishes instead: the
    // target's parent does not exist.
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("missing").join("model.xml");
    let out = stewart()
        .args(["export", "mjcf", "--out"])
        .arg(&target)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(EXIT_OUTPUT), "{err}");
    assert!(err.starts_with("error: cannot write "), "{err}");
    assert!(!target.exists());
}

/// A batch whose output passes the file-size limit (`ulimit -f`) while it is being written,
/// megabytes into the file: exit 74, one `error:` line naming the file, and neither the file
/// nor its temporary sibling left (SIGXFSZ would otherwise end the process and leave both).
#[test]
fn a_write_past_the_file_size_limit_is_exit_74_and_leaves_nothing() {
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    // 30,000 rows: 6.9 MB of CSV, against a limit of 3 MiB.
    let rows = "0.65,0.66,0.64,0.67,0.65,0.66\n".repeat(30_000);
    fs::write(dir.path().join("rows.csv"), rows).unwrap();
    let mut cmd = Process::new(assert_cmd::cargo::cargo_bin("stewart"));
    cmd.current_dir(dir.path())
        .args(["fk", "--batch", "rows.csv", "--out", "o.csv"]);
    // SAFETY: between fork and exec only a bare system call runs (setrlimit, on the
    // child's own limits; no allocation, no lock), and `last_os_error` allocates nothing.
    unsafe {
        cmd.pre_exec(|| {
            let limit = libc::rlimit {
                rlim_cur: 3 << 20,
                rlim_max: 3 << 20,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(EXIT_OUTPUT), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(lines[0].starts_with("error: cannot write o.csv: "), "{err}");
    assert!(lines[0].to_lowercase().contains("too large"), "{err}");
    let mut left: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["rows.csv"]);
}

#[test]
fn out_refuses_symlinks_fifos_and_devices_and_leaves_them_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    fs::write(&victim, "keep me").unwrap();
    let link = dir.path().join("link.xml");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    let fifo = dir.path().join("fifo.xml");
    assert!(Process::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for (target, kind) in [
        (link.as_path(), "a symbolic link"),
        (fifo.as_path(), "a FIFO"),
        (Path::new("/dev/null"), "a character device"),
        (dir.path(), "a directory"),
    ] {
        let out = stewart()
            .args(["export", "mjcf", "--out"])
            .arg(target)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{target:?}: {err}");
        assert!(
            err.contains(&format!("is {kind}; refusing to replace it")),
            "{target:?}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    assert_eq!(fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    use std::os::unix::fs::FileTypeExt;
    assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
}

#[test]
fn a_planted_partial_name_is_never_followed() {
    // The old fixed temporary names: a link planted there must not be written through.
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    fs::write(&victim, "keep me").unwrap();
    std::os::unix::fs::symlink(&victim, dir.path().join(".model.xml.partial")).unwrap();
    let out_dir = dir.path().join("run");
    fs::create_dir(&out_dir).unwrap();
    std::os::unix::fs::symlink(&victim, out_dir.join(".summary.json.partial")).unwrap();
    stewart()
        .current_dir(dir.path())
        .args(["export", "mjcf", "--out", "model.xml"])
        .assert()
        .success();
    stewart()
        .args(["climb", "--scenario", "pipe", "--out"])
        .arg(&out_dir)
        .assert()
        .success();
    assert_eq!(fs::read_to_string(&victim).unwrap(), "keep me");
    assert!(fs::symlink_metadata(dir.path().join("model.xml"))
        .unwrap()
        .file_type()
        .is_file());
    assert!(fs::read_to_string(dir.path().join("model.xml"))
        .unwrap()
        .contains("<mujoco"));
    let summary = fs::symlink_metadata(out_dir.join("summary.json")).unwrap();
    assert!(summary.file_type().is_file());
}

#[test]
fn a_stale_symlink_among_a_runs_files_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let victim = dir.path().join("victim.txt");
    fs::write(&victim, "keep me").unwrap();
    let out_dir = dir.path().join("run");
    fs::create_dir(&out_dir).unwrap();
    std::os::unix::fs::symlink(&victim, out_dir.join("commands.csv")).unwrap();
    let out = stewart()
        .args(["climb", "--scenario", "pipe", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("commands.csv: is a symbolic link"), "{err}");
    assert_eq!(fs::read_to_string(&victim).unwrap(), "keep me");
}

#[test]
fn an_output_directory_in_use_is_refused_with_exit_74() {
    let dir = tempfile::tempdir().unwrap();
    // Another run holds the directory (the lock a run takes for its whole duration).
    let held = fs::File::open(dir.path()).unwrap();
    {
        use std::os::unix::io::AsRawFd;
        // SAFETY: flock on a descriptor that outlives the call.
        assert_eq!(unsafe { libc::flock(held.as_raw_fd(), libc::LOCK_EX) }, 0);
    }
    for args in [
        vec!["climb", "--scenario", "pipe"],
        vec!["suspension", "--duration", "0.5"],
    ] {
        let out = stewart()
            .args(&args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(EXIT_OUTPUT), "{args:?}: {err}");
        assert!(err.contains("is in use by another run"), "{err}");
        assert!(out.stdout.is_empty());
    }
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    drop(held);
    stewart()
        .args(["climb", "--scenario", "pipe", "--out"])
        .arg(dir.path())
        .assert()
        .success();
    assert!(dir.path().join("summary.json").is_file());
}

#[test]
fn concurrent_climbs_into_one_directory_leave_one_runs_files() {
    let dir = tempfile::tempdir().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("stewart");
    let spawn = |seed: &str| {
        Process::new(&bin)
            .args([
                "climb",
                "--scenario",
                "pipe",
                "--json",
                "--seed",
                seed,
                "--out",
            ])
            .arg(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn("11"), spawn("12"));
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    // Either both ran one after the other, or one was refused; never a mix.
    let ok: Vec<_> = [&a, &b]
        .into_iter()
        .filter(|o| o.status.success())
        .collect();
    assert!(!ok.is_empty());
    for o in [&a, &b] {
        if !o.status.success() {
            assert_eq!(o.status.code(), Some(EXIT_OUTPUT));
            assert!(String::from_utf8_lossy(&o.stderr).contains("in use by another run"));
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let seed = summary["seed"].as_u64().unwrap();
    // The commands of that seed's climb are the ones on disk: rerun it alone and compare.
    let solo = tempfile::tempdir().unwrap();
    stewart()
        .args([
            "climb",
            "--scenario",
            "pipe",
            "--seed",
            &seed.to_string(),
            "--out",
        ])
        .arg(solo.path())
        .assert()
        .success();
    for f in ["commands.csv", "poses.csv", "summary.json"] {
        assert_eq!(
            fs::read(dir.path().join(f)).unwrap(),
            fs::read(solo.path().join(f)).unwrap(),
            "{f} is not from the run of seed {seed}"
        );
    }
    let hidden: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
}

#[test]
fn two_outputs_of_one_run_naming_one_file_are_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = stewart()
        .current_dir(dir.path())
        .args([
            "export",
            "mjcf",
            "--out",
            "same.xml",
            "--reference",
            "./same.xml",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out and --reference name the same file"),
        "{err}"
    );
    assert!(!dir.path().join("same.xml").exists());
}

#[test]
fn options_that_need_another_are_refused_naming_it() {
    for args in [
        vec!["export", "mjcf", "--poses", "5"],
        vec!["export", "mjcf", "--states", "3"],
        vec!["export", "mjcf", "--duration", "0.2"],
    ] {
        let out = stewart().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{err}");
        assert!(err.contains("--reference"), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn usage_errors_show_clap_s_whole_message() {
    for (args, needle) in [
        (vec![], "a subcommand is required"),
        (vec!["export"], "a subcommand is required"),
        (vec!["ik"], "--pose <POSE>"),
        (vec!["fk", "--bogus"], "--bogus"),
    ] {
        let out = stewart().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(err.contains("Usage: stewart"), "{args:?}: {err}");
        assert_eq!(err.matches("error:").count(), 1, "{err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn a_short_run_prints_its_real_duration() {
    let out = stewart()
        .args(["suspension", "--duration", "0.5"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("scenario fast-feed: 0.5 s,"), "{text}");
}

/// Spawns `stewart fk --batch - --out OUT` in `dir`, feeds it rows without closing its input,
/// waits for its temporary file, then sends `signal`: no file may be left behind.
fn signal_leaves_no_partial_file(signal: &str) {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let bin = assert_cmd::cargo::cargo_bin("stewart");
    let mut child = Process::new(&bin)
        .current_dir(dir.path())
        .args(["fk", "--batch", "-", "--out", "o.csv"])
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let rows = "0.65,0.66,0.64,0.67,0.65,0.66\n".repeat(20_000);
    stdin.write_all(rows.as_bytes()).unwrap();
    stdin.flush().unwrap();
    let started = std::time::Instant::now();
    let partial = || {
        fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().ends_with(".partial"))
    };
    while !partial() {
        assert!(
            started.elapsed().as_secs() < 30,
            "no temporary file appeared"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let pid = child.id().to_string();
    assert!(Process::new("kill")
        .args([signal, &pid])
        .status()
        .unwrap()
        .success());
    let status = child.wait().unwrap();
    drop(stdin);
    assert!(!status.success());
    use std::os::unix::process::ExitStatusExt;
    assert!(status.signal().is_some(), "ended by the signal: {status:?}");
    let left: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

#[test]
fn sigint_and_sigterm_leave_no_partial_file() {
    signal_leaves_no_partial_file("-INT");
    signal_leaves_no_partial_file("-TERM");
}

/// The mode of every file a run writes under `umask`.
fn modes_under_umask(mask: libc::mode_t) -> Vec<(String, u32)> {
    use std::os::unix::fs::PermissionsExt;
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    let batch = dir.path().join("b.csv");
    fs::write(&batch, "l1,l2,l3,l4,l5,l6\n0.65,0.65,0.65,0.65,0.65,0.65\n").unwrap();
    let runs: [Vec<std::ffi::OsString>; 3] = [
        vec![
            "fk".into(),
            "--batch".into(),
            batch.clone().into(),
            "--out".into(),
            dir.path().join("p.csv").into(),
        ],
        vec![
            "fk".into(),
            "--batch".into(),
            batch.into(),
            "--out".into(),
            dir.path().join("p.npy").into(),
        ],
        vec![
            "climb".into(),
            "--scenario".into(),
            "pipe".into(),
            "--out".into(),
            dir.path().join("run").into(),
        ],
    ];
    for args in runs {
        let mut cmd = Process::new(assert_cmd::cargo::cargo_bin("stewart"));
        cmd.args(&args);
        // SAFETY: umask is async-signal-safe and touches only the child's own state.
        unsafe {
            cmd.pre_exec(move || {
                libc::umask(mask);
                Ok(())
            });
        }
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let mut modes = Vec::new();
    for p in ["p.csv", "p.npy", "run/summary.json", "run/commands.csv"] {
        let m = fs::metadata(dir.path().join(p))
            .unwrap()
            .permissions()
            .mode();
        modes.push((p.to_string(), m & 0o777));
    }
    modes
}

#[test]
fn outputs_get_the_mode_of_a_new_file_under_the_umask() {
    // A file created by open(2) with 0666 under the umask, as `>` in a shell would: not
    // the 0600 of a temporary file.
    for (mask, want) in [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)] {
        for (path, mode) in modes_under_umask(mask) {
            assert_eq!(mode, want, "{path} under umask {mask:03o}: {mode:03o}");
        }
    }
}

#[test]
fn a_directory_out_that_is_a_symbolic_link_is_refused_and_left_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real");
    fs::create_dir(&real).unwrap();
    fs::write(real.join("keep.txt"), "keep me").unwrap();
    let link = dir.path().join("results");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    for args in [
        &["workspace", "--columns", "4", "--out"][..],
        &["climb", "--scenario", "pipe", "--out"][..],
        &["suspension", "--duration", "0.5", "--out"][..],
    ] {
        let out = stewart().args(args).arg(&link).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("is a symbolic link"), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let names: Vec<_> = fs::read_dir(&real)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["keep.txt"]);
    // The directory itself, given by its own name, is written.
    let out = stewart()
        .args(["workspace", "--columns", "4", "--out"])
        .arg(&real)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
