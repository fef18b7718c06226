//! Every stop is a hold (the controller's own interlock refusals included), and the
//! robot's clock is data: the controller runs on the setpoint times it planned, checking
//! only that the robot's `t` never goes back (docs/protocol.md, "Time").

use stewart_climb::controller::{Controller, Link, LinkError};
use stewart_climb::protocol::{Frame, ToRobot};
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbConfig, Robot, SimRobot};

/// What a scripted robot does to the simulated robot's frames.
#[derive(Clone, Copy)]
enum Script {
    /// Frames as the simulated robot writes them.
    Plain,
    /// From the `n`-th setpoint on, every frame reports both clamps open.
    BothOpenAfter(usize),
    /// The robot's clock: `t · (1 + drift) + offset`, plus a jitter of up to `jitter`
    /// either way (kept monotonic, as a clock is).
    Clock {
        offset: f64,
        drift: f64,
        jitter: f64,
    },
    /// The robot's clock goes back by 1 s at the `n`-th frame.
    BackAt(usize),
}

/// The simulated robot behind a script; every message the controller sends is kept.
struct Scripted<'a> {
    sim: SimRobot<'a>,
    script: Script,
    sent: Vec<ToRobot>,
    setpoints: usize,
    frames: usize,
    last_t: f64,
}

impl Link for Scripted<'_> {
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError> {
        self.sent.push(msg.clone());
        if self.sent.len() > 200_000 {
            return Err(LinkError::Lost("enough".into()));
        }
        if matches!(msg, ToRobot::Setpoint(_)) {
            self.setpoints += 1;
        }
        let Some(mut f) = self.sim.handle(msg) else {
            return Ok(None);
        };
        self.frames += 1;
        match self.script {
            Script::Plain => {}
            Script::BothOpenAfter(n) => {
                if self.setpoints >= n {
                    f.clamps = [false, false];
                }
            }
            Script::Clock {
                offset,
                drift,
                jitter,
            } => {
                // A deterministic jitter in [-jitter, jitter].
                let j = jitter * ((self.frames as f64 * 0.618_033_988_75).fract() * 2.0 - 1.0);
                let t = f.t * (1.0 + drift) + offset + j;
                self.last_t = self.last_t.max(t);
                f.t = self.last_t;
            }
            Script::BackAt(n) => {
                if self.frames >= n {
                    f.t -= 1.0;
                }
            }
        }
        Ok(Some(f))
    }
}

/// Runs the controller against the simulated robot on a 1.5 m pipe under `script`.
fn run(script: Script) -> (String, Vec<ToRobot>) {
    let s = Structure::straight(1.5, 0.2).unwrap();
    let robot = Robot::builtin();
    let cfg = ClimbConfig {
        record: false,
        ..ClimbConfig::default()
    };
    let sim = SimRobot::install(&s, &robot, &cfg).unwrap();
    let hello = sim.hello();
    let controller = Controller::new(hello.setup().unwrap(), hello.lengths);
    let mut link = Scripted {
        sim,
        script,
        sent: Vec::new(),
        setpoints: 0,
        frames: 0,
        last_t: f64::NEG_INFINITY,
    };
    let reason = controller.run(&mut link).unwrap();
    (reason.as_str().to_string(), link.sent)
}

/// The messages from the first `event` whose message contains `needle` to the `end`.
fn after<'m>(sent: &'m [ToRobot], needle: &str) -> &'m [ToRobot] {
    let k = sent
        .iter()
        .position(|m| matches!(m, ToRobot::Event(e) if e.message.contains(needle)))
        .unwrap_or_else(|| panic!("no event containing {needle:?}"));
    &sent[k..]
}

/// The rings commanded closed in `msgs`, and whether a setpoint is among them.
fn closes_and_setpoints(msgs: &[ToRobot]) -> (Vec<u8>, bool) {
    let closes = msgs
        .iter()
        .filter_map(|m| match m {
            ToRobot::Clamp(c) if c.close => Some(c.ring.0.number()),
            _ => None,
        })
        .collect();
    (
        closes,
        msgs.iter().any(|m| matches!(m, ToRobot::Setpoint(_))),
    )
}

#[test]
fn both_clamps_reported_open_mid_move_are_held_closed_before_the_end() {
    let (reason, sent) = run(Script::BothOpenAfter(5));
    assert_eq!(reason, "interlock");
    let tail = after(&sent, "no ring is confirmed clamped");
    let (closes, setpoints) = closes_and_setpoints(tail);
    assert_eq!(closes, vec![1, 2], "both rings commanded closed");
    assert!(!setpoints, "no leg motion after the refusal");
    let ToRobot::End(end) = tail.last().unwrap() else {
        panic!("the last message is not the end: {:?}", tail.last())
    };
    assert_eq!(end.reason, "interlock");
}

#[test]
fn a_robot_clock_ahead_offset_drifting_or_jittering_climbs_as_the_echo_does() {
    let (echo, plain) = run(Script::Plain);
    assert_eq!(echo, "reached_top");
    let period = 1.0 / Robot::builtin().drive.control_rate_hz;
    for (label, script) in [
        (
            "1 ms ahead",
            Script::Clock {
                offset: 0.001,
                drift: 0.0,
                jitter: 0.0,
            },
        ),
        (
            "offset, drift and jitter",
            Script::Clock {
                offset: -1234.5,
                drift: 1e-3,
                jitter: 0.5 * period,
            },
        ),
    ] {
        let (reason, sent) = run(script);
        assert_eq!(reason, echo, "{label}");
        assert_eq!(sent.len(), plain.len(), "{label}: the same messages");
    }
}

#[test]
fn a_robot_clock_that_goes_back_is_a_fault_and_a_hold() {
    let (reason, sent) = run(Script::BackAt(40));
    assert_eq!(reason, "lost_robot");
    let tail = after(&sent, "clock went back");
    let (closes, setpoints) = closes_and_setpoints(tail);
    assert!(!closes.is_empty(), "the moving ring commanded closed");
    assert!(!setpoints);
    assert!(matches!(tail.last(), Some(ToRobot::End(_))));
}
