//! Interlocks that no message sequence can break: checked by the controller on everything
//! it sends and by the simulated robot on everything it receives.
//!
//! * never both clamps open: a ring may be released only while the other ring is
//!   confirmed closed (by the last frame) and commanded closed;
//! * the legs never move while both rings are clamped, nor while a clamp is still on its
//!   way (commanded and confirmed states differ);
//! * setpoints are finite, within the stroke, and their finite differences within the
//!   drive's velocity and acceleration limits (and the jerk limit when one is set); time
//!   never goes back, and lengths change only with time. Setpoint times are the
//!   controller's clock (0 at the start, the legs at rest); the robot's `t` is data, only
//!   checked never to go back ([`Interlock::observe`]).
//!
//! ```
//! use stewart_climb::interlock::{Interlock, Verdict};
//! use stewart_climb::protocol::{Clamp, RingId, ToRobot};
//! use stewart_climb::{rings::Ring, Robot};
//! let r = Robot::builtin();
//! let mut lock = Interlock::new(r.limits().unwrap(), r.drive, [0.65; 6]);
//! // Both rings start clamped: releasing ring 2 is allowed, then ring 1 is not.
//! let open = |ring, seq| ToRobot::Clamp(Clamp { seq, ring: RingId(ring), close: false });
//! assert_eq!(lock.check(&open(Ring::Two, 1)), Verdict::Pass);
//! assert!(matches!(lock.check(&open(Ring::One, 2)), Verdict::Refuse(_)));
//! ```

use crate::protocol::{Frame, ToRobot};
use crate::rings::Ring;
use crate::robot::Drive;
use stewart_kinematics::LegLimits;

/// Relative tolerance of the velocity, acceleration and jerk checks (the sampled profiles
/// reach their limits up to rounding).
pub const TOLERANCE: f64 = 1e-6;

/// The interlock's answer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// The message may go (and the state has been updated as if it went).
    Pass,
    /// It must not; why.
    Refuse(String),
}

/// The interlock state.
#[derive(Debug, Clone, PartialEq)]
pub struct Interlock {
    limits: LegLimits,
    drive: Drive,
    /// Largest jerk, m/s³ (`None`: unchecked).
    pub max_jerk: Option<f64>,
    commanded: [f64; 6],
    velocity: [f64; 6],
    acceleration: [f64; 6],
    /// The time of the last setpoint let through, on the controller's clock (0 at the
    /// start, the legs then at rest).
    t: f64,
    /// The robot's time in the last frame (its own clock: only checked not to go back).
    robot_t: Option<f64>,
    confirmed: [bool; 2],
    closing: [bool; 2],
}

fn idx(r: Ring) -> usize {
    match r {
        Ring::One => 0,
        Ring::Two => 1,
    }
}

impl Interlock {
    /// The interlock of a robot with `limits` and `drive` whose legs hold `lengths` and both
    /// clamps closed.
    pub fn new(limits: LegLimits, drive: Drive, lengths: [f64; 6]) -> Self {
        Interlock {
            limits,
            drive,
            max_jerk: None,
            commanded: lengths,
            velocity: [0.0; 6],
            acceleration: [0.0; 6],
            t: 0.0,
            robot_t: None,
            confirmed: [true, true],
            closing: [true, true],
        }
    }

    /// The last lengths let through.
    pub fn commanded(&self) -> [f64; 6] {
        self.commanded
    }

    /// Clamp states as the last frame confirmed them.
    pub fn confirmed(&self) -> [bool; 2] {
        self.confirmed
    }

    /// Takes in a frame from the robot: the confirmed clamp states, and its time, which is
    /// data: the setpoints run on the controller's clock, and the robot's `t` is only
    /// checked not to go back (any offset, drift or jitter of a clock that never runs
    /// backwards passes). A `t` that is not finite or earlier than the last frame's is
    /// refused (the clamp states are taken all the same).
    pub fn observe(&mut self, f: &Frame) -> Verdict {
        self.confirmed = f.clamps;
        if !f.t.is_finite() {
            return Verdict::Refuse(format!("the robot's clock reads t = {}", f.t));
        }
        if let Some(t0) = self.robot_t.filter(|t0| f.t < *t0) {
            return Verdict::Refuse(format!(
                "the robot's clock went back from t = {t0} s to t = {} s",
                f.t
            ));
        }
        self.robot_t = Some(f.t);
        Verdict::Pass
    }

    /// Checks `msg`; when it passes, the state advances as if it was sent.
    pub fn check(&mut self, msg: &ToRobot) -> Verdict {
        match msg {
            ToRobot::Clamp(c) => {
                let r = idx(c.ring.0);
                if c.close {
                    self.closing[r] = true;
                    return Verdict::Pass;
                }
                let o = 1 - r;
                if !(self.confirmed[o] && self.closing[o]) {
                    return Verdict::Refuse(format!(
                        "ring {} may not be released: ring {} is not confirmed closed",
                        c.ring.0.number(),
                        c.ring.0.other().number()
                    ));
                }
                self.closing[r] = false;
                Verdict::Pass
            }
            ToRobot::Setpoint(s) => self.setpoint(s.t, &s.lengths),
            _ => Verdict::Pass,
        }
    }

    fn setpoint(&mut self, t: f64, lengths: &[f64; 6]) -> Verdict {
        if !t.is_finite() {
            return Verdict::Refuse(format!("setpoint time {t} is not finite"));
        }
        for (i, l) in lengths.iter().enumerate() {
            if !(l.is_finite() && self.limits.contains(*l)) {
                return Verdict::Refuse(format!(
                    "setpoint l{} = {l} outside the stroke [{}, {}]",
                    i + 1,
                    self.limits.min,
                    self.limits.max
                ));
            }
        }
        let moves = lengths != &self.commanded;
        let dt = t - self.t;
        if dt < 0.0 || (dt == 0.0 && moves) {
            return Verdict::Refuse(format!("setpoint time {t} goes back or stands still"));
        }
        if moves {
            let closed = [
                self.confirmed[0] && self.closing[0],
                self.confirmed[1] && self.closing[1],
            ];
            let settled = self.confirmed == self.closing;
            if closed[0] && closed[1] {
                return Verdict::Refuse(
                    "the legs may not move while both rings are clamped".into(),
                );
            }
            if !settled || !(closed[0] || closed[1]) {
                return Verdict::Refuse(
                    "the legs may not move while no ring is confirmed clamped".into(),
                );
            }
        }
        if dt == 0.0 {
            return Verdict::Pass;
        }
        let d = &self.drive;
        let mut v = [0.0; 6];
        let mut a = [0.0; 6];
        for i in 0..6 {
            v[i] = if dt.is_finite() {
                (lengths[i] - self.commanded[i]) / dt
            } else {
                0.0
            };
            a[i] = if dt.is_finite() {
                (v[i] - self.velocity[i]) / dt
            } else {
                0.0
            };
            if v[i].abs() > d.max_velocity * (1.0 + TOLERANCE) {
                return Verdict::Refuse(format!(
                    "setpoint l{} moves at {:.6} m/s, beyond {} m/s",
                    i + 1,
                    v[i].abs(),
                    d.max_velocity
                ));
            }
            if a[i].abs() > d.max_acceleration * (1.0 + TOLERANCE) + 1e-12 {
                return Verdict::Refuse(format!(
                    "setpoint l{} accelerates at {:.6} m/s², beyond {} m/s²",
                    i + 1,
                    a[i].abs(),
                    d.max_acceleration
                ));
            }
            if let Some(j) = self.max_jerk {
                let jerk = (a[i] - self.acceleration[i]) / dt;
                // The rounding floor of a third difference of lengths of this size.
                let floor = 16.0 * f64::EPSILON * self.limits.max.abs() / (dt * dt * dt);
                if jerk.abs() > j * (1.0 + TOLERANCE) + floor {
                    return Verdict::Refuse(format!(
                        "setpoint l{} jerk {:.6} m/s³ beyond {j} m/s³",
                        i + 1,
                        jerk.abs()
                    ));
                }
            }
        }
        self.commanded = *lengths;
        self.velocity = v;
        self.acceleration = a;
        self.t = t;
        Verdict::Pass
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::{Clamp, RingId, Setpoint};
    use crate::trajectory::SyncMove;
    use crate::Robot;

    /// An interlock with ring 2 released and confirmed open, checking `jerk`.
    fn released(jerk: Option<f64>) -> (Interlock, Drive) {
        let r = Robot::builtin();
        let mut lock = Interlock::new(r.limits().unwrap(), r.drive, [0.65; 6]);
        lock.max_jerk = jerk;
        let open = ToRobot::Clamp(Clamp {
            seq: 1,
            ring: RingId(Ring::Two),
            close: false,
        });
        assert_eq!(lock.check(&open), Verdict::Pass);
        lock.observe(&Frame {
            seq: 1,
            ack: 1,
            t: 0.0,
            clamps: [true, false],
            encoders: None,
            ranges: None,
            top: false,
            bottom: false,
            faults: Vec::new(),
        });
        (lock, r.drive)
    }

    fn stream(lock: &mut Interlock, mv: &SyncMove, rate: f64) -> Verdict {
        for k in 1..=mv.ticks() {
            let v = lock.check(&ToRobot::Setpoint(Setpoint {
                seq: 1 + k as u64,
                t: k as f64 / rate,
                lengths: mv.at_tick(k),
                last: k == mv.ticks(),
                via: false,
            }));
            if v != Verdict::Pass {
                return v;
            }
        }
        Verdict::Pass
    }

    #[test]
    fn the_jerk_limit_refuses_trapezoids_and_passes_s_curves() {
        let to = [0.70, 0.69, 0.70, 0.71, 0.70, 0.70];
        let (mut lock, d) = released(Some(DEFAULT_JERK_FOR_TEST));
        let trapezoid = SyncMove::plan(
            &[0.65; 6],
            &to,
            d.max_velocity,
            d.max_acceleration,
            d.control_rate_hz,
        );
        // The first period of a trapezoid steps the acceleration from 0: a sampled jerk of
        // about a_max / dt / 2 = 2.5 m/s³ > 1 m/s³.
        match stream(&mut lock, &trapezoid, d.control_rate_hz) {
            Verdict::Refuse(why) => assert!(why.contains("jerk"), "{why}"),
            Verdict::Pass => panic!("a trapezoid passed a 1 m/s³ jerk limit"),
        }
        let (mut lock, d) = released(Some(DEFAULT_JERK_FOR_TEST));
        let s = SyncMove::plan_s_curve(
            &[0.65; 6],
            &to,
            d.max_velocity,
            d.max_acceleration,
            d.max_jerk,
            d.control_rate_hz,
        );
        assert_eq!(stream(&mut lock, &s, d.control_rate_hz), Verdict::Pass);
        // Without a jerk limit the trapezoid passes.
        let (mut lock, d) = released(None);
        assert_eq!(
            stream(&mut lock, &trapezoid, d.control_rate_hz),
            Verdict::Pass
        );
    }

    const DEFAULT_JERK_FOR_TEST: f64 = crate::robot::DEFAULT_MAX_JERK;
}
