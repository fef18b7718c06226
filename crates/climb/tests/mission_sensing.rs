//! The mission logic from what the robot senses: the top found by the rangers (or by a clamp
//! that does not close), the foot by dead reckoning on the encoder lengths, and an
//! installation the controller is not told about, corrected in the first cycle.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_climb::config::Installation;
use stewart_climb::controller::{Controller, Link, LinkError, Phase, TOP_RETREAT_STEPS};
use stewart_climb::protocol::{Frame, OperatorCommand, ToRobot};
use stewart_climb::rings::Ring;
use stewart_climb::structure::{PalmParams, Structure};
use stewart_climb::{climb, ClimbConfig, Robot, StopReason};

/// The largest step of the default rule, m.
const DELTA: f64 = 0.05;

#[test]
fn the_rangers_find_the_top_of_pipes_of_any_length() {
    // Lengths that put the end at different points of a step.
    for length in [2.0, 2.513, 3.027, 3.349, 4.11] {
        let pipe = Structure::straight(length, 0.2).unwrap();
        let run = climb(&pipe, &Robot::builtin(), &ClimbConfig::default()).unwrap();
        let s = &run.summary;
        assert_eq!(s.stop_reason, StopReason::ReachedTop, "L = {length}");
        // The upper ring never went more than one step past where its rangers can still
        // see the structure: the lower rim of the 7.5° beam cone meets the pipe up to
        // 0.16 m · tan 7.5° = 21 mm below the ring's plane.
        let cone = 0.16 * 7.5f64.to_radians().tan();
        let highest = run.poses.iter().map(|p| p.ring2_s).fold(f64::MIN, f64::max);
        assert!(
            highest <= length + cone + DELTA + 1e-3,
            "L = {length}: ring 2 went up to {highest}"
        );
        // It ends clamped on the structure, within three steps of its end.
        let last = run.poses.last().unwrap();
        assert!(
            last.ring2_s <= length && last.ring2_s >= length - 3.0 * DELTA - 1e-3,
            "L = {length}: ring 2 ends at {}",
            last.ring2_s
        );
        // Found by the rangers or by the clamp, logged, and stepped back from in phase `top`.
        assert!(
            run.events.iter().any(|e| e.message.starts_with("top: ")),
            "L = {length}"
        );
        let back = run
            .poses
            .iter()
            .filter(|p| p.phase == Some(Phase::Top))
            .count();
        assert!(
            (1..=TOP_RETREAT_STEPS).contains(&back),
            "L = {length}: {back}"
        );
    }
}

#[test]
fn the_mission_does_not_depend_on_the_simulators_top_margin() {
    // `top_margin` is only the simulator's judgement of `reached_top`: the controller is
    // not told it, so the commands are the same whatever it is.
    let pipe = Structure::straight(3.0, 0.2).unwrap();
    let a = climb(&pipe, &Robot::builtin(), &ClimbConfig::default()).unwrap();
    let b = climb(
        &pipe,
        &Robot::builtin(),
        &ClimbConfig {
            top_margin: 2.0,
            ..ClimbConfig::default()
        },
    )
    .unwrap();
    assert_eq!(a.commands, b.commands);
    assert_eq!(a.summary.stop_reason, b.summary.stop_reason);
}

#[test]
fn the_descent_ends_at_the_start_height_by_dead_reckoning() {
    for length in [2.0, 3.349] {
        let pipe = Structure::straight(length, 0.2).unwrap();
        let cfg = ClimbConfig {
            descend: true,
            ..ClimbConfig::default()
        };
        let run = climb(&pipe, &Robot::builtin(), &cfg).unwrap();
        assert_eq!(run.summary.stop_reason, StopReason::ReachedBottom);
        // Ring 1 started at arc 0; it stops at the first step at or below it, so within
        // one step below (the dead reckoning's drift is micrometres here).
        let last = run.poses.last().unwrap();
        assert_eq!(last.moving, Ring::One);
        assert!(
            last.ring1_s <= 1e-3 && last.ring1_s > -DELTA - 1e-3,
            "L = {length}: ring 1 ends at {}",
            last.ring1_s
        );
    }
}

/// An installation drawn uniformly: each ring off the axis by up to `offset` m (uniform in
/// the disc) and tilted by up to `tilt` degrees (about a random horizontal axis).
fn random_installation(rng: &mut ChaCha8Rng, offset: f64, tilt: f64) -> Installation {
    let mut inst = Installation::default();
    for r in 0..2 {
        let (rho, a) = (
            offset * rng.random::<f64>().sqrt(),
            rng.random::<f64>() * std::f64::consts::TAU,
        );
        inst.offset_m[r] = [rho * a.cos(), rho * a.sin()];
        let (t, b) = (
            tilt * rng.random::<f64>(),
            rng.random::<f64>() * std::f64::consts::TAU,
        );
        inst.tilt_deg[r] = [t * b.cos(), t * b.sin()];
    }
    inst
}

#[test]
fn unknown_installations_are_corrected_in_the_first_cycle() {
    let palm = Structure::palm(&PalmParams {
        height: 5.0,
        ..PalmParams::default()
    })
    .unwrap();
    let pipe = Structure::straight(3.0, 0.2).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut worst_after = 0.0f64;
    let mut worst_install = 0.0f64;
    for trial in 0..12 {
        let installation = random_installation(&mut rng, 0.03, 5.0);
        let cfg = ClimbConfig {
            installation,
            seed: trial,
            ..ClimbConfig::default()
        };
        let structure = if trial % 2 == 0 { &palm } else { &pipe };
        let run = climb(structure, &Robot::builtin(), &cfg).unwrap();
        assert_eq!(
            run.summary.stop_reason,
            StopReason::ReachedTop,
            "trial {trial}: {installation:?}"
        );
        worst_install = worst_install.max(
            installation
                .offset_m
                .iter()
                .map(|o| o[0].hypot(o[1]))
                .fold(0.0, f64::max),
        );
        // After the first cycle (each ring has moved once) the centring errors are those of
        // a centred installation: the 2 mm range noise's few millimetres.
        let after = run
            .poses
            .iter()
            .filter(|p| p.semicycle > 2)
            .map(|p| p.centering_error)
            .fold(0.0, f64::max);
        worst_after = worst_after.max(after);
    }
    assert!(worst_install > 0.02, "{worst_install}");
    assert!(
        worst_after < 0.012,
        "worst centring error after one cycle {worst_after}"
    );
}

/// The in-process link with an operator: `schedule[k]` is the command given at the start
/// of semicycle `k + 1` (the controller reads commands between semicycles).
struct Operated<'r, 'a> {
    robot: &'r mut stewart_climb::SimRobot<'a>,
    schedule: Vec<Option<OperatorCommand>>,
    semicycle: usize,
    /// The clamp states of the last frame.
    clamps: [bool; 2],
}

impl Link for Operated<'_, '_> {
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError> {
        let f = self.robot.handle(msg);
        if let Some(f) = &f {
            self.clamps = f.clamps;
        }
        Ok(f)
    }
    fn operator(&mut self) -> Option<OperatorCommand> {
        self.semicycle += 1;
        self.schedule.get(self.semicycle - 1).copied().flatten()
    }
}

/// A climb of `structure` with `command` given at the start of semicycle `at`, and the
/// clamp states the robot last confirmed.
fn operated(
    structure: &Structure,
    at: usize,
    command: OperatorCommand,
) -> (stewart_climb::ClimbRun, [bool; 2]) {
    let (robot, cfg) = (Robot::builtin(), ClimbConfig::default());
    let mut sim = stewart_climb::SimRobot::install(structure, &robot, &cfg).unwrap();
    let setup = sim.hello().setup().unwrap();
    let controller = Controller::new(setup, sim.lengths());
    let mut schedule = vec![None; at];
    schedule[at - 1] = Some(command);
    let mut link = Operated {
        robot: &mut sim,
        schedule,
        semicycle: 0,
        clamps: [true, true],
    };
    let reason = controller.run(&mut link).unwrap();
    let clamps = link.clamps;
    (sim.finish(reason), clamps)
}

fn phases(run: &stewart_climb::ClimbRun) -> Vec<&'static str> {
    let mut v: Vec<&'static str> = run
        .poses
        .iter()
        .map(|p| p.phase.map_or("?", |p| p.as_str()))
        .collect();
    v.dedup();
    v
}

#[test]
fn the_operator_turns_descends_holds_and_aborts_at_any_height() {
    let pipe = Structure::straight(3.0, 0.2).unwrap();
    // A turn half-way up: 30° in three semicycles per ring, then the climb goes on.
    let (run, _) = operated(&pipe, 5, OperatorCommand::Turn { deg: 30.0 });
    assert_eq!(run.summary.stop_reason, StopReason::ReachedTop);
    assert!(
        (run.summary.turned_deg - 30.0).abs() < 1e-9,
        "{}",
        run.summary.turned_deg
    );
    assert_eq!(phases(&run), ["climb", "turn", "climb", "top"]);
    let turn_at = run
        .poses
        .iter()
        .find(|p| p.phase == Some(Phase::Turn))
        .unwrap();
    assert!(
        turn_at.ring2_s > 1.0 && turn_at.ring2_s < 2.0,
        "{}",
        turn_at.ring2_s
    );
    // A descent from half-way: back to the foot without ever reaching the top.
    let (run, _) = operated(&pipe, 5, OperatorCommand::Descend);
    assert_eq!(run.summary.stop_reason, StopReason::ReachedBottom);
    assert_eq!(phases(&run), ["climb", "descend"]);
    let highest = run.poses.iter().map(|p| p.ring2_s).fold(f64::MIN, f64::max);
    assert!(highest < 2.0, "{highest}");
    let last = run.poses.last().unwrap();
    assert!(
        last.ring1_s <= 1e-3 && last.ring1_s > -DELTA - 1e-3,
        "{}",
        last.ring1_s
    );
    // Hold and abort: both clamps closed, the legs where they were.
    for (command, reason) in [
        (OperatorCommand::Hold, StopReason::Held),
        (OperatorCommand::Abort, StopReason::Aborted),
    ] {
        let (run, clamps) = operated(&pipe, 6, command);
        assert_eq!(run.summary.stop_reason, reason);
        assert_eq!(run.summary.semicycles, 5);
        assert_eq!(clamps, [true, true], "{command:?}");
    }
}

#[test]
fn with_a_ground_ranger_the_descent_ends_where_it_reads_its_first_range() {
    let mut robot = Robot::builtin();
    robot.rangers.ground = true;
    for length in [2.0, 3.349] {
        let pipe = Structure::straight(length, 0.2).unwrap();
        let cfg = ClimbConfig {
            descend: true,
            ..ClimbConfig::default()
        };
        let run = climb(&pipe, &robot, &cfg).unwrap();
        assert_eq!(run.summary.stop_reason, StopReason::ReachedBottom);
        assert!(
            run.events
                .iter()
                .any(|e| e.message.starts_with("foot: ring 1's ground ranger reads")),
            "L = {length}"
        );
        // The ground is 0.5 m below the start; ring 1 stops at its first step within
        // GROUND_TOLERANCE (5 mm) of its first reading, the range noise (2 mm) and the
        // 1 mm resolution: at most 5 + 3 · 2 + 1 mm above its start, at most a step below.
        let last = run.poses.last().unwrap();
        assert!(
            last.ring1_s <= 0.012 && last.ring1_s > -DELTA - 1e-3,
            "L = {length}: ring 1 ends at {}",
            last.ring1_s
        );
    }
    // A bad ground range is refused with its field.
    robot.rangers.ground_max_range = 0.0;
    assert!(robot
        .validate()
        .unwrap_err()
        .to_string()
        .contains("sensors.ground_max_range"));
}
