//! `stewart`: inverse and forward kinematics, climbing and suspension simulations of
//! Stewart–Gough (6-UPS) parallel robots. See the README for a tour of the commands.

mod bench_cmd;
mod builtin_scenarios;
mod climb_cmd;
mod error;
mod export_cmd;
mod files;
mod fk_cmd;
mod geometry_file;
mod ik_cmd;
mod output;
mod plot;
mod progress;
mod suspension_cmd;
mod workspace_cmd;

use clap::{Parser, Subcommand};
use error::CliError;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "stewart",
    version = env!("STEWART_VERSION"),
    about = "Kinematics, climbing and vibration control of Stewart–Gough platforms"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inverse kinematics: leg lengths of a pose (seed eqs. 2–3).
    Ik(ik_cmd::IkArgs),
    /// Forward kinematics: the pose (or every assembly mode) of given leg lengths.
    Fk(fk_cmd::FkArgs),
    /// Climb a structure with the climbing parallel robot.
    Climb(climb_cmd::ClimbArgs),
    /// Simulate the receiver platform on the cable-suspended cabin.
    Suspension(suspension_cmd::SuspensionArgs),
    /// Export the robot model to other tools (MuJoCo MJCF).
    Export(export_cmd::ExportArgs),
    /// The workspace: volume, bounding box, binding limits, slices, boundary mesh.
    Workspace(workspace_cmd::WorkspaceArgs),
    /// Time the kinematics on a fixed seeded set of poses.
    Bench(bench_cmd::BenchArgs),
}

/// Restores the default action of SIGPIPE, as Unix command-line tools have it: a reader
/// that closes the pipe early (`stewart fk --batch F | head`) ends the process quietly
/// instead of making every later write fail with a panic.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_DFL at start-up, before any thread
    // exists, has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Ignores SIGXFSZ, so that a write past the file-size limit (`ulimit -f`) fails with
/// `EFBIG` and is reported as an output error (exit code 74, the temporary file removed)
/// instead of ending the process with a core dump and a partial file.
fn ignore_sigxfsz() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN at start-up, before any thread
    // exists, has no preconditions. (An ignored signal stays ignored across exec; the
    // program starts no other programs.)
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

/// A panic is a defect of the program, never the user's fault; should one happen, it is
/// reported as one `error:` line (exit code 101, as Rust gives a panic) instead of a
/// backtrace.
fn report_panics_in_one_line() {
    std::panic::set_hook(Box::new(|info| {
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!(
            "error: internal error (please report it): {}{at}",
            what.replace('\n', " ")
        );
    }));
}

fn main() -> ExitCode {
    restore_sigpipe();
    ignore_sigxfsz();
    report_panics_in_one_line();
    output::install_signal_cleanup();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    ExitCode::SUCCESS
                }
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    // `stewart`, `stewart export`: name what is missing, then the help.
                    eprintln!("error: a subcommand is required\n\n{}", e.render());
                    ExitCode::from(2)
                }
                _ => {
                    // clap's whole usage error: the `error:` line, what was expected, usage.
                    eprint!("{}", e.render());
                    ExitCode::from(2)
                }
            };
        }
    };
    let result: Result<(), CliError> = match cli.command {
        Command::Ik(a) => ik_cmd::run(&a),
        Command::Fk(a) => fk_cmd::run(&a),
        Command::Climb(a) => climb_cmd::run(&a),
        Command::Suspension(a) => suspension_cmd::run(&a),
        Command::Export(a) => export_cmd::run(&a),
        Command::Bench(a) => bench_cmd::run(&a),
        Command::Workspace(a) => workspace_cmd::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
