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
mod params_cmd;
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
    /// Every declared parameter: its unit, its range and why (docs/parameters.md).
    Params(params_cmd::ParamsArgs),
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

/// The usage lines of the (sub)command that `args` name, `Usage: stewart fk [OPTIONS]`:
/// each argument that names a subcommand of the command reached so far descends into it.
fn usage_of(args: &[std::ffi::OsString]) -> String {
    use clap::CommandFactory;
    let mut cmd = Cli::command();
    cmd.build();
    let mut at = &cmd;
    for a in args.iter().skip(1).filter_map(|a| a.to_str()) {
        if let Some(sub) = at.find_subcommand(a) {
            at = sub;
        }
    }
    // `build` gave every subcommand its full name (`stewart fk`).
    at.clone().render_usage().to_string()
}

/// clap's usage error as one `error:` line with its tips, the usage lines of the command
/// (added where clap leaves them out, as for `--lengths` given no value) and the pointer
/// to `--help`.
fn usage_error(e: &clap::Error, args: &[std::ffi::OsString]) -> String {
    let text = e.render().to_string();
    if text.contains("Usage:") {
        return text;
    }
    let usage = usage_of(args);
    match text.find("\nFor more information") {
        Some(at) => format!("{}\n{}\n{}", &text[..at], usage.trim_end(), &text[at..]),
        None => format!("{}\n{}\n", text.trim_end(), usage.trim_end()),
    }
}

/// `--help` and `--version`, printed on standard output by the program itself, so that a
/// failed write (a closed standard output, a full disk) is exit code 74 as for any
/// other output. In colour on a terminal, as clap would print them.
fn print_help_or_version(e: &clap::Error) -> ExitCode {
    use std::io::IsTerminal;
    let styled = e.render();
    let colour = std::io::stdout().is_terminal()
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
        && std::env::var_os("TERM").is_none_or(|t| t != "dumb");
    let text = if colour {
        styled.ansi().to_string()
    } else {
        styled.to_string()
    };
    match output::print(&text) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn main() -> ExitCode {
    restore_sigpipe();
    ignore_sigxfsz();
    report_panics_in_one_line();
    output::install_signal_cleanup();
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => print_help_or_version(&e),
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    // `stewart`, `stewart export`: name what is missing, then the help.
                    eprintln!("error: a subcommand is required\n\n{}", e.render());
                    ExitCode::from(2)
                }
                _ => {
                    // clap's whole usage error: the `error:` line, what was expected, usage.
                    eprint!("{}", usage_error(&e, &args));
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
        Command::Params(a) => params_cmd::run(&a),
    };
    // Whatever is still buffered for standard output must reach it too.
    match result.and_then(|()| output::flush_stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
