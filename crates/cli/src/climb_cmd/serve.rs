//! `stewart climb serve (--listen ADDR | --stdio)`: the on-line controller, serving one
//! robot at a time over the protocol of docs/protocol.md.

use super::wire::{parse_listen_address, send_line, spawn_reader, Incoming};
use crate::error::{CliError, CliResult};
use crate::output;
use crossbeam_channel::{Receiver, RecvTimeoutError};
use std::collections::VecDeque;
use std::io::Write;
use std::net::{IpAddr, TcpListener};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use stewart_climb::controller::{Controller, Link, LinkError};
use stewart_climb::protocol::{
    Frame, OperatorCommand, Reject, ToController, ToRobot, Welcome, PROTOCOL,
};
use stewart_climb::StopReason;

/// The largest token file read, bytes: a token is a secret of a few dozen characters.
const MAX_TOKEN_BYTES: u64 = 4096;

/// Arguments of `stewart climb serve`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("transport").required(true).args(["listen", "stdio"])))]
pub struct ServeArgs {
    /// Listen on this address (host:port; port 0 picks a free one, printed on stderr).
    #[arg(long)]
    listen: Option<String>,
    /// Serve one robot on standard input and output.
    #[arg(long)]
    stdio: bool,
    /// File holding the secret a connection must present first (required for an address
    /// that is not loopback).
    #[arg(long)]
    token_file: Option<PathBuf>,
    /// Serve one robot and exit: 0 when its mission reached its goal, 1 when it stopped
    /// short of it (or the session failed), 2 when the session was refused at its start (a
    /// wrong token, an invalid hello).
    #[arg(long)]
    once: bool,
    /// Frame timeout, ms: a request unanswered this long is sent again, then the robot is
    /// held.
    #[arg(long, default_value_t = 2000)]
    frame_timeout_ms: u64,
}

/// Runs `stewart climb serve`.
pub fn run(a: &ServeArgs) -> CliResult {
    if !(1..=600_000).contains(&a.frame_timeout_ms) {
        return Err(CliError::input(format!(
            "--frame-timeout-ms = {} must be in 1..=600000",
            a.frame_timeout_ms
        )));
    }
    let token = match &a.token_file {
        None => None,
        Some(p) => {
            // A regular file of at most MAX_TOKEN_BYTES: not a FIFO, a device or /dev/zero.
            let t =
                stewart_formats::text::read_regular_text_capped(p, MAX_TOKEN_BYTES, "a token file")
                    .map_err(|e| CliError::input(format!("--token-file: {e}")))?;
            let t = t.trim().to_string();
            if t.is_empty() {
                return Err(CliError::input(format!(
                    "{}: the token file is empty",
                    p.display()
                )));
            }
            Some(t)
        }
    };
    let timeout = Duration::from_millis(a.frame_timeout_ms);
    if a.stdio {
        return serve_stdio(token.as_deref(), timeout);
    }
    let addr = a.listen.as_deref().unwrap_or("127.0.0.1:0");
    let sock = parse_listen_address("--listen", addr)?;
    if !is_loopback(sock.ip()) && token.is_none() {
        return Err(CliError::input(format!(
            "--listen = {addr} is not a loopback address: --token-file is required"
        )));
    }
    let listener = TcpListener::bind(sock)
        .map_err(|e| CliError::compute(format!("cannot listen on {addr}: {e}")))?;
    let local = listener
        .local_addr()
        .map_err(|e| CliError::compute(format!("cannot listen on {addr}: {e}")))?;
    note(&format!("listening on {local}"));
    loop {
        let (stream, peer) = match listener.accept() {
            Ok(x) => x,
            Err(e) => {
                note(&format!("accept failed: {e}"));
                continue;
            }
        };
        let _ = stream.set_nodelay(true);
        let Ok(read) = stream.try_clone() else {
            continue;
        };
        let rx = spawn_reader(read)?;
        let mut w = stream;
        let (line, outcome) = session(rx, &mut w, token.as_deref(), timeout);
        note(&format!("{peer}: {line}"));
        let _ = w.shutdown(std::net::Shutdown::Both);
        if a.once {
            return outcome.result();
        }
    }
}

/// How a session ended.
#[derive(Debug)]
enum Outcome {
    /// The mission ended, at its goal or short of it.
    Ended(StopReason),
    /// The session was refused at its start (a wrong token, an invalid hello): bad input.
    Refused(String),
    /// The robot left or the link failed, before or during the mission (the `error:`
    /// line's message).
    Failed(String),
}

impl Outcome {
    /// The result of `serve --once`: a mission that stopped short of its goal is a run
    /// that failed (exit code 1), a refused session bad input (exit code 2).
    fn result(self) -> CliResult {
        match self {
            Outcome::Ended(r) if r.is_goal() => Ok(()),
            Outcome::Ended(r) => Err(CliError::compute(format!(
                "the mission stopped short of its goal: {}",
                r.as_str()
            ))),
            Outcome::Refused(m) => Err(CliError::input(format!("session refused: {m}"))),
            Outcome::Failed(m) => Err(CliError::compute(m)),
        }
    }
}

/// `--stdio`: one robot on standard input and output. Standard output closed at the
/// start, or a write to it that failed, is an output error (exit code 74).
fn serve_stdio(token: Option<&str>, timeout: Duration) -> CliResult {
    let mut out = Watched {
        out: output::stdout(),
        failed: None,
    };
    out.flush().map_err(output::stdout_error)?;
    let rx = spawn_reader(std::io::stdin())?;
    let (line, _) = session(rx, &mut out, token, timeout);
    note(&line);
    match out.failed {
        Some(e) => Err(output::stdout_error(e)),
        None => Ok(()),
    }
}

/// Standard output that keeps the first error of a write or flush.
struct Watched {
    out: output::Stdout,
    failed: Option<std::io::Error>,
}

impl Watched {
    fn keep<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        r.map_err(|e| {
            let copy = std::io::Error::new(e.kind(), e.to_string());
            self.failed.get_or_insert(e);
            copy
        })
    }
}

impl Write for Watched {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.out.write(buf);
        self.keep(r)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.out.flush();
        self.keep(r)
    }
}

fn is_loopback(ip: IpAddr) -> bool {
    ip.is_loopback()
}

fn note(line: &str) {
    let mut e = std::io::stderr().lock();
    let _ = writeln!(e, "{line}");
}

/// One robot, from its first line to the end of its mission; returns a line for the log
/// and how it ended.
fn session(
    rx: Receiver<Incoming>,
    w: &mut dyn Write,
    token: Option<&str>,
    timeout: Duration,
) -> (String, Outcome) {
    let reject = |w: &mut dyn Write, message: String| {
        let _ = send_line(
            w,
            &ToRobot::Reject(Reject {
                message: message.clone(),
                fatal: true,
            }),
        );
        (format!("refused: {message}"), Outcome::Refused(message))
    };
    let failed = |m: String| {
        (
            m.clone(),
            Outcome::Failed(format!("the session failed: {m}")),
        )
    };
    let mut authed = token.is_none();
    let hello = loop {
        let line = match rx.recv_timeout(Duration::from_secs(60)) {
            Ok(Incoming::Line(l)) => l,
            Ok(Incoming::Oversized) => return reject(w, "message longer than the limit".into()),
            Ok(Incoming::Eof) | Err(_) => return failed("closed before hello".into()),
            Ok(Incoming::Failed(e)) => return failed(format!("read failed: {e}")),
        };
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<ToController>(&line) {
            Ok(ToController::Auth(a)) => {
                if token.is_some_and(|t| t == a.token) {
                    authed = true;
                } else {
                    return reject(w, "wrong token".into());
                }
            }
            Ok(ToController::Hello(h)) if authed => break h,
            Ok(_) if !authed => return reject(w, "the first message must be auth".into()),
            Ok(_) => return reject(w, "the first message must be hello".into()),
            Err(e) => return reject(w, format!("not a message: {e}")),
        }
    };
    let setup = match hello.setup() {
        Ok(s) => s,
        Err(e) => return reject(w, e),
    };
    let lengths = hello.lengths;
    if !lengths
        .iter()
        .all(|x| x.is_finite() && setup.limits.contains(*x))
    {
        return reject(
            w,
            "hello.lengths: six lengths within the stroke are required".into(),
        );
    }
    if send_line(
        w,
        &ToRobot::Welcome(Welcome {
            protocol: PROTOCOL.into(),
        }),
    )
    .is_err()
    {
        return failed("closed".into());
    }
    let controller = Controller::new(setup, lengths);
    let mut link = WireLink {
        rx,
        w,
        timeout,
        operators: VecDeque::new(),
        rejected: 0,
        ignored: 0,
        work: Vec::with_capacity(1 << 16),
        step_work: Duration::ZERO,
        back: None,
        messages: 0,
    };
    let outcome = controller.run(&mut link);
    let mut work: Vec<Duration> = std::mem::take(&mut link.work);
    work.sort_unstable();
    let pct = |p: f64| {
        work.get(((work.len() as f64 - 1.0) * p).round() as usize)
            .map_or(0.0, |d| d.as_secs_f64() * 1e6)
    };
    let figures = format!(
        "{} messages, {} rejected, {} stale frames ignored; controller work per step: median {:.1} µs, p99 {:.1} µs, max {:.1} µs over {} steps",
        link.messages,
        link.rejected,
        link.ignored,
        pct(0.5),
        pct(0.99),
        work.last().map_or(0.0, |d| d.as_secs_f64() * 1e6),
        work.len()
    );
    match outcome {
        Ok(reason) => (
            format!("{}; {figures}", reason.as_str()),
            Outcome::Ended(reason),
        ),
        Err(e) => (
            format!("{e}; {figures}"),
            Outcome::Failed(format!(
                "the mission stopped short of its goal: {} ({e})",
                StopReason::LostRobot.as_str()
            )),
        ),
    }
}

/// The controller's link over JSON lines.
struct WireLink<'w> {
    rx: Receiver<Incoming>,
    w: &'w mut dyn Write,
    timeout: Duration,
    operators: VecDeque<OperatorCommand>,
    rejected: usize,
    ignored: usize,
    /// Controller work per executed step (between frames, summed over the step).
    work: Vec<Duration>,
    step_work: Duration,
    /// When the last frame was handed to the controller.
    back: Option<Instant>,
    messages: usize,
}

impl WireLink<'_> {
    fn reject(&mut self, message: String) -> Result<(), LinkError> {
        self.rejected += 1;
        send_line(
            self.w,
            &ToRobot::Reject(Reject {
                message,
                fatal: false,
            }),
        )
        .map_err(|e| LinkError::Lost(e.to_string()))
    }
}

impl Link for WireLink<'_> {
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError> {
        if let Some(b) = self.back.take() {
            self.step_work += b.elapsed();
        }
        if matches!(msg, ToRobot::Report(_)) {
            self.work.push(std::mem::take(&mut self.step_work));
        }
        self.messages += 1;
        send_line(self.w, msg).map_err(|e| LinkError::Lost(e.to_string()))?;
        let Some(seq) = msg.seq() else {
            self.back = Some(Instant::now());
            return Ok(None);
        };
        let deadline = Instant::now() + self.timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let line = match self.rx.recv_timeout(left) {
                Ok(Incoming::Line(l)) => l,
                Ok(Incoming::Oversized) => {
                    self.reject("message longer than the limit".into())?;
                    continue;
                }
                Ok(Incoming::Eof) => {
                    return Err(LinkError::Lost("the robot closed the connection".into()))
                }
                Ok(Incoming::Failed(e)) => return Err(LinkError::Lost(e)),
                Err(RecvTimeoutError::Timeout) => {
                    self.back = Some(Instant::now());
                    return Ok(None);
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(LinkError::Lost("the robot closed the connection".into()))
                }
            };
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<ToController>(&line) {
                Ok(ToController::Frame(f)) if f.ack == seq => {
                    self.back = Some(Instant::now());
                    return Ok(Some(f));
                }
                Ok(ToController::Frame(_)) => self.ignored += 1,
                Ok(ToController::Operator(c)) => self.operators.push_back(c),
                Ok(ToController::Hello(_) | ToController::Auth(_)) => {
                    self.reject("out of order: the session has begun".into())?;
                }
                Err(e) => self.reject(format!("not a message: {e}"))?,
            }
        }
    }

    fn operator(&mut self) -> Option<OperatorCommand> {
        // Operator commands are collected while the controller waits for frames.
        self.operators.pop_front()
    }
}
