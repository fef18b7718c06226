//! Readings outside the rangers' range are faults taken as lost echoes (not corrected
//! from, and the top still found from them), and a clamp close that fails once is retried
//! rather than taken for the top (docs/protocol.md, docs/climb.md).

use stewart_climb::controller::{Controller, Link, LinkError, CLAMP_RETRIES};
use stewart_climb::protocol::{Frame, Sample, ToRobot};
use stewart_climb::rings::Ring;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbConfig, ClimbRun, Robot, SimFaults, SimRobot, StopReason};

/// The largest step of the default rule, m.
const DELTA: f64 = 0.05;

/// What a scripted robot does to the simulated robot's frames.
#[derive(Clone, Copy)]
enum Script {
    /// Frames as the simulated robot writes them.
    Plain,
    /// From ring 2's `from`-th ranger sample on, ring 2's ranger `k` reads `value`.
    Ranger {
        k: usize,
        value: Option<f64>,
        from: usize,
    },
    /// Ring 2's rangers read `value` where they have no echo.
    NoEchoAs(f64),
    /// The first close of ring 2 once it has climbed this fraction of the structure does
    /// not take (the frame reports it open, with `clamp_failed`).
    FailCloseAt(f64),
}

struct Scripted<'a> {
    sim: SimRobot<'a>,
    script: Script,
    sent: Vec<ToRobot>,
    ring2_samples: usize,
    failed: bool,
}

impl Scripted<'_> {
    fn edit(&mut self, f: &mut Frame) {
        let Some(r) = f.ranges.as_mut().filter(|r| r.ring.0 == Ring::Two) else {
            return;
        };
        self.ring2_samples += 1;
        match self.script {
            Script::Ranger { k, value, from } if self.ring2_samples >= from => r.d[k] = value,
            Script::NoEchoAs(v) => {
                for d in r.d.iter_mut().filter(|d| d.is_none()) {
                    *d = Some(v);
                }
            }
            _ => {}
        }
    }
}

impl Link for Scripted<'_> {
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError> {
        self.sent.push(msg.clone());
        if self.sent.len() > 300_000 {
            return Err(LinkError::Lost("enough".into()));
        }
        if let (ToRobot::Clamp(c), Script::FailCloseAt(p)) = (msg, self.script) {
            if c.close && c.ring.0 == Ring::Two && !self.failed && self.sim.progress() >= p {
                self.failed = true;
                // Not acted on: the robot answers with its state as it is, ring 2 open.
                let nothing = ToRobot::Sample(Sample {
                    seq: c.seq,
                    ranges: None,
                    encoders: false,
                });
                let mut f = self.sim.handle(&nothing).expect("a frame");
                f.faults.push("clamp_failed".into());
                return Ok(Some(f));
            }
        }
        let Some(mut f) = self.sim.handle(msg) else {
            return Ok(None);
        };
        self.edit(&mut f);
        Ok(Some(f))
    }
}

/// Runs the controller against the simulated robot on a pipe of `length` under `script`:
/// the run and every message sent.
fn run(length: f64, script: Script, faults: SimFaults) -> (ClimbRun, Vec<ToRobot>) {
    let s = Structure::straight(length, 0.2).unwrap();
    let robot = Robot::builtin();
    let cfg = ClimbConfig::default();
    let mut sim = SimRobot::install(&s, &robot, &cfg).unwrap();
    sim.set_faults(faults);
    let hello = sim.hello();
    let controller = Controller::new(hello.setup().unwrap(), hello.lengths);
    let mut link = Scripted {
        sim,
        script,
        sent: Vec::new(),
        ring2_samples: 0,
        failed: false,
    };
    let reason = controller.run(&mut link).unwrap();
    (link.sim.finish(reason), link.sent)
}

/// The messages sent, the log left out.
fn commands(sent: &[ToRobot]) -> Vec<&ToRobot> {
    sent.iter()
        .filter(|m| !matches!(m, ToRobot::Event(_)))
        .collect()
}

fn events<'r>(run: &'r ClimbRun, needle: &str) -> Vec<&'r str> {
    run.events
        .iter()
        .map(|e| e.message.as_str())
        .filter(|m| m.contains(needle))
        .collect()
}

#[test]
fn implausible_ranges_are_lost_echoes_not_corrected_from() {
    let length = 2.5;
    let from = 20;
    let lost = Script::Ranger {
        k: 0,
        value: None,
        from,
    };
    let (base, base_sent) = run(length, lost, SimFaults::default());
    assert_eq!(base.summary.stop_reason, StopReason::ReachedTop);
    for v in [1e300, -1e300, 5e-324, f64::NAN, 0.51, 0.029] {
        let script = Script::Ranger {
            k: 0,
            value: Some(v),
            from,
        };
        let (r, sent) = run(length, script, SimFaults::default());
        // The same commands, reports and stop as with the echo lost: the steps are not
        // corrected from the reading.
        assert_eq!(r.summary.stop_reason, StopReason::ReachedTop, "{v}");
        assert!(commands(&sent) == commands(&base_sent), "{v}");
        // One fault run, logged once, naming the ring and the ranger.
        let logged = events(&r, "implausible range");
        assert_eq!(logged.len(), 1, "{v}: {logged:?}");
        assert!(logged[0].starts_with("ring 2 ranger 1: "), "{}", logged[0]);
    }
}

#[test]
fn rangers_reading_1e300_for_no_echo_find_the_top() {
    let length = 4.0;
    let (plain, plain_sent) = run(length, Script::Plain, SimFaults::default());
    let (r, sent) = run(length, Script::NoEchoAs(1e300), SimFaults::default());
    assert_eq!(r.summary.stop_reason, StopReason::ReachedTop);
    assert!(!events(&r, "top: at most one ranger of ring 2").is_empty());
    // Ring 2 went no further than where its rangers can still see the structure, plus a
    // step (as `the_rangers_find_the_top_of_pipes_of_any_length`), and the climb is the
    // one whose rangers report no echo as none.
    let cone = 0.16 * 7.5f64.to_radians().tan();
    let highest = r.poses.iter().map(|p| p.ring2_s).fold(f64::MIN, f64::max);
    assert!(
        highest <= length + cone + DELTA + 1e-3,
        "ring 2 went up to {highest}"
    );
    assert!(commands(&sent) == commands(&plain_sent));
    assert_eq!(r.poses.len(), plain.poses.len());
}

#[test]
fn one_failed_clamp_close_mid_climb_is_retried_and_the_climb_reaches_the_top() {
    let length = 4.0;
    let (r, _) = run(length, Script::FailCloseAt(0.4), SimFaults::default());
    assert_eq!(r.summary.stop_reason, StopReason::ReachedTop);
    let retried = events(
        &r,
        "the clamp did not close; opening it and closing it again",
    );
    assert_eq!(retried.len(), 1, "{retried:?}");
    // The top was found at the end of the pipe, not where the clamp failed.
    let last = r.poses.last().unwrap();
    assert!(
        last.ring2_s <= length && last.ring2_s >= length - 3.0 * DELTA - 1e-3,
        "ring 2 ends at {}",
        last.ring2_s
    );
}

#[test]
fn a_clamp_that_never_closes_below_the_top_is_a_clamp_failure_after_its_retries() {
    let faults = SimFaults {
        clamp_fails: Some(2),
        ..SimFaults::default()
    };
    let (r, sent) = run(2.5, Script::Plain, faults);
    assert_eq!(r.summary.stop_reason, StopReason::ClampFailure);
    // The first semicycle's failed close (after its retries) is taken for the end of the
    // pipe: ring 2 steps back and clamps there, fails again, and the climb stops.
    assert_eq!(events(&r, "top: ").len(), 1);
    let closes = sent
        .iter()
        .filter(|m| matches!(m, ToRobot::Clamp(c) if c.close && c.ring.0 == Ring::Two))
        .count();
    // Two closes with their retries, then the hold's close.
    assert_eq!(closes, 2 * (1 + CLAMP_RETRIES) + 1);
}

#[test]
fn the_hello_carries_the_rangers_range_and_old_hellos_still_parse() {
    use stewart_climb::protocol::{Hello, DEFAULT_RANGER_MAX_RANGE, DEFAULT_RANGER_MIN_RANGE};
    let s = Structure::straight(2.0, 0.2).unwrap();
    let robot = Robot::builtin();
    let cfg = ClimbConfig::default();
    let sim = SimRobot::install(&s, &robot, &cfg).unwrap();
    let hello = sim.hello();
    assert_eq!(hello.robot.ranger_min_range, Some(robot.rangers.min_range));
    assert_eq!(hello.robot.ranger_max_range, Some(robot.rangers.max_range));
    let r = hello.setup().unwrap().rangers;
    assert_eq!((r.min_range, r.max_range), (0.03, 0.5));
    // A hello without the fields parses and takes the documented defaults.
    let mut old = hello.clone();
    old.robot.ranger_min_range = None;
    old.robot.ranger_max_range = None;
    let line = serde_json::to_string(&old).unwrap();
    assert!(!line.contains("ranger_min_range") && !line.contains("ranger_max_range"));
    let parsed: Hello = serde_json::from_str(&line).unwrap();
    let r = parsed.setup().unwrap().rangers;
    assert_eq!(
        (r.min_range, r.max_range),
        (DEFAULT_RANGER_MIN_RANGE, DEFAULT_RANGER_MAX_RANGE)
    );
    assert_eq!((r.min_range, r.max_range), (0.0, 20.0));
    // Values out of their declared ranges, and a maximum not above the minimum, are refused
    // naming the field.
    for (min, max, field) in [
        (None, Some(1e300), "hello.robot.ranger_max_range"),
        (None, Some(-1.0), "hello.robot.ranger_max_range"),
        (Some(f64::NAN), None, "hello.robot.ranger_min_range"),
        (Some(11.0), None, "hello.robot.ranger_min_range"),
        (Some(0.6), Some(0.5), "hello.robot.ranger_max_range"),
    ] {
        let mut h = hello.clone();
        h.robot.ranger_min_range = min;
        h.robot.ranger_max_range = max;
        let e = h.setup().unwrap_err();
        assert!(e.contains(field), "{min:?} {max:?}: {e}");
    }
}
