//! `stewart climb robot --connect ADDR [--scenario S] --out DIR`: the simulated robot on
//! the wire, with faults injected on request.

use super::wire::{check_connect_address, send_line, spawn_reader, Incoming};
use super::{climb_error, finish, load_run, RunArgs, FILES};
use crate::error::{CliError, CliResult};
use crate::output;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write;
use std::net::TcpStream;
use std::path::PathBuf;
use std::time::Duration;
use stewart_climb::protocol::{Auth, Frame, ToController, ToRobot, PROTOCOL};
use stewart_climb::SimFaults as Faults;
use stewart_climb::{SimRobot, StopReason};

/// Arguments of `stewart climb robot`.
#[derive(clap::Args, Debug)]
pub struct RobotArgs {
    /// The controller's address (host:port).
    #[arg(long)]
    connect: String,
    /// File holding the secret to present to the controller.
    #[arg(long)]
    token_file: Option<PathBuf>,
    #[command(flatten)]
    run: RunArgs,
    /// Probability that a frame is dropped (never sent).
    #[arg(long, default_value_t = 0.0)]
    drop_frames: f64,
    /// Probability that a frame is sent twice.
    #[arg(long, default_value_t = 0.0)]
    duplicate_frames: f64,
    /// Probability that a frame is sent late (after --late-ms).
    #[arg(long, default_value_t = 0.0)]
    late_frames: f64,
    /// Delay of a late frame, ms (at most 60000).
    #[arg(long, default_value_t = 100)]
    late_ms: u64,
    /// Close the connection after this many frames.
    #[arg(long)]
    disconnect_after: Option<u64>,
    /// Ranger stuck at its last reading: RING:K (ring 1 or 2, ranger 1..3).
    #[arg(long)]
    stuck_ranger: Option<String>,
    /// Extra Gaussian noise on every range, m.
    #[arg(long, default_value_t = 0.0)]
    ranger_noise: f64,
    /// This ring's clamp never closes (1 or 2).
    #[arg(long)]
    clamp_fails: Option<u8>,
    /// Actuator lag: the legs reach a setpoint only this fraction of the way per period
    /// before settling (0 = none).
    #[arg(long, default_value_t = 0.0)]
    actuator_lag: f64,
    /// Seed of the injected faults.
    #[arg(long, default_value_t = 1)]
    fault_seed: u64,
}

/// The declared ranges of the simulated robot's injected faults (this command's own
/// options: no file or protocol field stands for them).
pub(crate) mod fault_params {
    use stewart_kinematics::param::Param;
    /// A probability per reading or per command.
    pub const PROBABILITY: Param = Param::closed("probability", "", 0.0, 1.0, "a probability");
    /// `--ranger-noise`: added to every range reading.
    pub const RANGER_NOISE: Param = Param::closed(
        "--ranger-noise",
        "m",
        0.0,
        0.1,
        "a ranger whose noise passes 0.1 m no longer sees a trunk's curvature",
    );
    /// `--actuator-lag`: the fraction of a setpoint step the legs fall behind.
    pub const ACTUATOR_LAG: Param = Param::closed(
        "--actuator-lag",
        "",
        0.0,
        0.999,
        "a fraction of each step; at 1 the legs would never move",
    );
    /// Every declared fault parameter.
    pub const ALL: &[Param] = &[PROBABILITY, RANGER_NOISE, ACTUATOR_LAG];
}

fn declared(p: stewart_kinematics::param::Param, field: &str, v: f64) -> CliResult<f64> {
    p.check_as(field, v)
        .map_err(|e| CliError::input(e.to_string()))
}

fn probability(name: &str, p: f64) -> CliResult<f64> {
    declared(fault_params::PROBABILITY, &format!("--{name}"), p)
}

fn faults(a: &RobotArgs) -> CliResult<Faults> {
    let stuck = match &a.stuck_ranger {
        None => None,
        Some(s) => {
            let bad = || {
                CliError::input(format!(
                    "--stuck-ranger = {s} must be RING:K with RING 1 or 2, K 1..3"
                ))
            };
            let (r, k) = s.split_once(':').ok_or_else(bad)?;
            let (r, k): (u8, usize) =
                (r.parse().map_err(|_| bad())?, k.parse().map_err(|_| bad())?);
            if !(1..=2).contains(&r) || !(1..=3).contains(&k) {
                return Err(bad());
            }
            Some((r, k - 1))
        }
    };
    declared(fault_params::RANGER_NOISE, "--ranger-noise", a.ranger_noise)?;
    if let Some(r) = a.clamp_fails {
        if !(1..=2).contains(&r) {
            return Err(CliError::input(format!(
                "--clamp-fails = {r} must be 1 or 2"
            )));
        }
    }
    declared(fault_params::ACTUATOR_LAG, "--actuator-lag", a.actuator_lag)?;
    Ok(Faults {
        stuck_ranger: stuck,
        ranger_noise: a.ranger_noise,
        clamp_fails: a.clamp_fails,
        actuator_lag: a.actuator_lag,
        seed: a.fault_seed,
    })
}

/// The longest delay of a late frame, ms (`--late-ms`): a minute, far beyond any frame
/// timeout worth testing, and short enough that the robot always ends.
pub const MAX_LATE_MS: u64 = 60_000;

/// Runs `stewart climb robot`.
pub fn run(a: &RobotArgs) -> CliResult {
    check_connect_address("--connect", &a.connect)?;
    if a.late_ms > MAX_LATE_MS {
        return Err(CliError::input(format!(
            "--late-ms = {} must be in 0..={MAX_LATE_MS}",
            a.late_ms
        )));
    }
    let drop = probability("drop-frames", a.drop_frames)?;
    let dup = probability("duplicate-frames", a.duplicate_frames)?;
    let late = probability("late-frames", a.late_frames)?;
    let faults = faults(a)?;
    let token = match &a.token_file {
        None => None,
        Some(p) => Some(
            std::fs::read_to_string(p)
                .map_err(|e| {
                    CliError::input(format!("{}: cannot read the token: {e}", p.display()))
                })?
                .trim()
                .to_string(),
        ),
    };
    let (loaded, structure) = load_run(&a.run)?;
    let _lock = output::prepare_dir(a.run.out.as_deref(), &FILES)?;
    let mut sim = SimRobot::install(&structure, &loaded.robot, &loaded.config)
        .map_err(|e| climb_error(&loaded, e))?;
    sim.set_faults(faults);
    let stream = TcpStream::connect(&a.connect)
        .map_err(|e| CliError::compute(format!("cannot connect to {}: {e}", a.connect)))?;
    let _ = stream.set_nodelay(true);
    let rx = spawn_reader(
        stream
            .try_clone()
            .map_err(|e| CliError::compute(format!("{}: {e}", a.connect)))?,
    )?;
    let mut w = std::io::BufWriter::new(stream);
    let lost =
        |e: std::io::Error| CliError::compute(format!("connection to the controller lost: {e}"));
    if let Some(t) = token {
        send_line(&mut w, &ToController::Auth(Auth { token: t })).map_err(lost)?;
    }
    send_line(&mut w, &ToController::Hello(Box::new(sim.hello()))).map_err(lost)?;
    let mut rng = ChaCha8Rng::seed_from_u64(a.fault_seed ^ 0x5eed_f417);
    let mut last: Option<(u64, Frame)> = None;
    let mut frames = 0u64;
    let mut welcomed = false;
    let reason = loop {
        let line = match rx.recv() {
            Ok(Incoming::Line(l)) => l,
            Ok(Incoming::Oversized) => continue,
            Ok(Incoming::Eof | Incoming::Failed(_)) | Err(_) => break StopReason::LostRobot,
        };
        let msg: ToRobot = match serde_json::from_str(&line) {
            Ok(m) => m,
            Err(_) => continue,
        };
        match &msg {
            ToRobot::Welcome(wl) => {
                if wl.protocol != PROTOCOL {
                    return Err(CliError::compute(format!(
                        "the controller speaks {}, not {PROTOCOL}",
                        wl.protocol
                    )));
                }
                welcomed = true;
                continue;
            }
            ToRobot::Reject(r) if r.fatal => {
                return Err(CliError::compute(format!(
                    "the controller refused the session: {}",
                    r.message
                )));
            }
            _ if !welcomed => continue,
            _ => {}
        }
        let frame = match (msg.seq(), &last) {
            // A request sent again (its frame was lost or late): the same answer, not acted
            // on twice; an older one is stale.
            (Some(s), Some((ls, f))) if s == *ls => Some(f.clone()),
            (Some(s), Some((ls, _))) if s < *ls => None,
            _ => {
                let f = sim.handle(&msg);
                if let (Some(s), Some(f)) = (msg.seq(), &f) {
                    last = Some((s, f.clone()));
                }
                f
            }
        };
        if sim.ended() {
            break StopReason::LostRobot;
        }
        let Some(f) = frame else { continue };
        frames += 1;
        if a.disconnect_after.is_some_and(|n| frames > n) {
            break StopReason::LostRobot;
        }
        if rng.random::<f64>() < drop {
            continue;
        }
        if rng.random::<f64>() < late {
            std::thread::sleep(Duration::from_millis(a.late_ms));
        }
        let m = ToController::Frame(f);
        send_line(&mut w, &m).map_err(lost)?;
        if rng.random::<f64>() < dup {
            send_line(&mut w, &m).map_err(lost)?;
        }
    };
    let _ = w.flush();
    drop_stream(w);
    let ended = sim.ended();
    let run = sim.finish(reason);
    finish(&a.run, &loaded, &structure, &run)?;
    if ended {
        Ok(())
    } else {
        Err(CliError::compute(format!(
            "the connection to the controller ended before the mission did (after {frames} frames); the outputs so far are written"
        )))
    }
}

fn drop_stream(w: std::io::BufWriter<TcpStream>) {
    if let Ok(s) = w.into_inner() {
        let _ = s.shutdown(std::net::Shutdown::Both);
    }
}
