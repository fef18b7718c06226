//! The interlocks against random message sequences: whatever the controller is asked to
//! send and whatever the robot answers, what passes the interlock never opens both clamps,
//! never moves the legs while both rings are clamped or a clamp is unconfirmed, and stays
//! within the stroke and the drive's limits; and the controller, fed random frames, only
//! ever sends what an independent interlock lets through.

use proptest::prelude::*;
use stewart_climb::controller::{Controller, Link, LinkError};
use stewart_climb::interlock::{Interlock, Verdict};
use stewart_climb::protocol::{Clamp, Frame, RingId, RingRanges, Setpoint, ToRobot};
use stewart_climb::rings::Ring;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbConfig, Robot, SimRobot};

/// A robot that obeys what it receives, its clamps confirming (or failing) at random.
#[derive(Debug, Clone)]
struct Model {
    clamps: [bool; 2],
    lengths: [f64; 6],
    t: f64,
}

#[derive(Debug, Clone)]
enum Op {
    Set { dt: f64, dl: [f64; 6] },
    Clamp { ring: u8, close: bool, works: bool },
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        (
            prop_oneof![Just(0.02), Just(0.0), -0.01..0.1f64],
            prop::array::uniform6(prop_oneof![Just(0.0), -0.003..0.003f64, -0.5..0.5f64])
        )
            .prop_map(|(dt, dl)| Op::Set { dt, dl }),
        (1u8..=2, any::<bool>(), prop::bool::weighted(0.8))
            .prop_map(|(ring, close, works)| Op::Clamp { ring, close, works }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn no_sequence_breaks_the_interlocks(ops in prop::collection::vec(op(), 1..200)) {
        let robot = Robot::builtin();
        let limits = robot.limits().unwrap();
        let d = robot.drive;
        let mut lock = Interlock::new(limits, d, [0.65; 6]);
        let mut m = Model { clamps: [true, true], lengths: [0.65; 6], t: 0.0 };
        let mut v_prev = [0.0; 6];
        for (seq, o) in ops.iter().enumerate() {
            let seq = seq as u64 + 1;
            match o {
                Op::Set { dt, dl } => {
                    let t = m.t + dt;
                    let lengths: [f64; 6] = std::array::from_fn(|i| m.lengths[i] + dl[i]);
                    let msg = ToRobot::Setpoint(Setpoint { seq, t, lengths, last: false, via: false });
                    if lock.check(&msg) == Verdict::Pass {
                        prop_assert!(lengths.iter().all(|l| limits.contains(*l)));
                        if lengths != m.lengths {
                            prop_assert!(m.clamps[0] != m.clamps[1], "legs moved with clamps {:?}", m.clamps);
                            prop_assert!(t > m.t);
                        }
                        if t > m.t {
                            for i in 0..6 {
                                let v = (lengths[i] - m.lengths[i]) / (t - m.t);
                                prop_assert!(v.abs() <= d.max_velocity * (1.0 + 1e-6));
                                let a = (v - v_prev[i]) / (t - m.t);
                                prop_assert!(a.abs() <= d.max_acceleration * (1.0 + 1e-6) + 1e-9);
                                v_prev[i] = v;
                            }
                            m.t = t;
                        }
                        m.lengths = lengths;
                    }
                }
                Op::Clamp { ring, close, works } => {
                    let r = if *ring == 1 { Ring::One } else { Ring::Two };
                    let msg = ToRobot::Clamp(Clamp { seq, ring: RingId(r), close: *close });
                    if lock.check(&msg) == Verdict::Pass {
                        let i = usize::from(*ring - 1);
                        if *works {
                            m.clamps[i] = *close;
                        }
                        prop_assert!(m.clamps[0] || m.clamps[1], "both clamps open");
                    }
                    // The robot's frame: the clamps as they are.
                    lock.observe(&Frame { seq, ack: seq, t: m.t, clamps: m.clamps, encoders: None, ranges: None, top: false, bottom: false, faults: vec![] });
                }
            }
        }
    }
}

/// A link answering the controller with the simulated robot, its frames then corrupted at
/// random (clamps misreported, encoders and ranges perturbed or missing, frames lost);
/// every message the controller sends is checked by an interlock of its own.
struct Chaos<'a> {
    sim: SimRobot<'a>,
    check: Interlock,
    rng: rand_chacha::ChaCha8Rng,
    sent: usize,
    violations: Vec<String>,
}

impl Link for Chaos<'_> {
    fn send(&mut self, msg: &ToRobot) -> Result<Option<Frame>, LinkError> {
        use rand::Rng;
        self.sent += 1;
        if self.sent > 20_000 {
            return Err(LinkError::Lost("enough".into()));
        }
        if let Verdict::Refuse(why) = self.check.check(msg) {
            self.violations.push(why);
        }
        let Some(mut f) = self.sim.handle(msg) else {
            return Ok(None);
        };
        let r: f64 = self.rng.random();
        if r < 0.02 {
            return Ok(None);
        }
        if r < 0.04 {
            f.clamps = [self.rng.random(), self.rng.random()];
        }
        if r < 0.06 {
            if let Some(e) = &mut f.encoders {
                e[self.rng.random_range(0..6)] += self.rng.random_range(-0.2..0.2);
            }
        }
        if r < 0.08 {
            f.ranges = Some(RingRanges {
                ground: None,
                ring: RingId(Ring::One),
                d: [Some(self.rng.random_range(-1.0..1.0)), None, Some(f64::NAN)],
            });
        }
        if r < 0.09 {
            f.encoders = None;
        }
        self.check.observe(&f);
        Ok(Some(f))
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn the_controller_fed_random_frames_sends_only_what_the_interlock_passes(seed in any::<u64>()) {
        use rand::SeedableRng;
        let s = Structure::straight(1.5, 0.2).unwrap();
        let robot = Robot::builtin();
        let cfg = ClimbConfig { record: false, ..ClimbConfig::default() };
        let sim = SimRobot::install(&s, &robot, &cfg).unwrap();
        let hello = sim.hello();
        let setup = hello.setup().unwrap();
        let check = Interlock::new(setup.limits, setup.drive, hello.lengths);
        let controller = Controller::new(setup, hello.lengths);
        let mut link = Chaos { sim, check, rng: rand_chacha::ChaCha8Rng::seed_from_u64(seed), sent: 0, violations: vec![] };
        let _ = controller.run(&mut link);
        prop_assert!(link.violations.is_empty(), "{:?}", link.violations);
    }
}
