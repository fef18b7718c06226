//! The actuator path planner: from one vector of leg lengths to the next, synchronized
//! velocity profiles sampled at the control rate.
//!
//! * [`SyncMove`], rest to rest. The leg with the longest travel `D` sets the profile;
//!   every other leg follows the same normalized profile scaled to its own travel, so all
//!   six start and arrive together, each within the limits. The profile is either the
//!   trapezoid (accelerate at `a_max` to `v_max`, cruise, decelerate; a triangle when
//!   `D < v_max²/a_max`), whose acceleration steps, or the jerk-limited S-curve (seven
//!   segments: the acceleration ramps at `j_max` to `a_max`, holds, ramps back to zero,
//!   cruise, and the mirror image), whose acceleration is continuous. Its duration is
//!   rounded up to a whole number of control periods by stretching time, which only lowers
//!   the speeds, accelerations and jerks.
//! * [`BlendedPath`], steps joined into one another: the legs follow the straight segments
//!   between the steps' lengths at constant velocity and change velocity around each via
//!   point along a jerk-limited transition centred on it, so the robot comes to rest only
//!   where it is told to stop.
//!
//! Both are built from one velocity transition ([`transition_time`]): a change of velocity
//! `Δv` under `a_max` and `j_max` takes `Δv/a_max + a_max/j_max` when `Δv ≥ a_max²/j_max`
//! (the acceleration reaches its limit), `2 √(Δv/j_max)` otherwise, and `Δv/a_max` without
//! a jerk limit. The acceleration of the transition is a trapezoid in time (a triangle when
//! it does not reach `a_max`), symmetric, so the transition's position at its end equals
//! that of an instantaneous change of velocity at its middle.

/// Duration of a synchronized change of velocity by `dv` (the largest of the six legs'
/// changes, m/s) under `a_max` and `j_max` (`f64::INFINITY`: no jerk limit), s.
///
/// ```
/// use stewart_climb::trajectory::transition_time;
/// // 0.05 m/s at 0.1 m/s² and 1 m/s³: 0.5 s of acceleration plus 0.1 s of jerk ramps.
/// assert!((transition_time(0.05, 0.1, 1.0) - 0.6).abs() < 1e-12);
/// // Below a²/j = 0.01 m/s the acceleration never reaches its limit: 2 √(Δv/j).
/// assert!((transition_time(0.0025, 0.1, 1.0) - 0.1).abs() < 1e-12);
/// assert!((transition_time(0.05, 0.1, f64::INFINITY) - 0.5).abs() < 1e-12);
/// ```
pub fn transition_time(dv: f64, a_max: f64, j_max: f64) -> f64 {
    if dv.is_nan() || dv <= 0.0 {
        return 0.0;
    }
    if !j_max.is_finite() {
        dv / a_max
    } else if dv >= a_max * a_max / j_max {
        dv / a_max + a_max / j_max
    } else {
        2.0 * (dv / j_max).sqrt()
    }
}

/// The jerk fraction `r` of the transition of [`transition_time`]: the acceleration ramps
/// over the first and last `r` of it (`0 ≤ r ≤ 1/2`; 0 without a jerk limit).
fn jerk_fraction(dv: f64, a_max: f64, j_max: f64) -> f64 {
    let t = transition_time(dv, a_max, j_max);
    if t <= 0.0 || !j_max.is_finite() {
        0.0
    } else if dv >= a_max * a_max / j_max {
        (a_max / j_max) / t
    } else {
        0.5
    }
}

/// The normalized velocity transition of jerk fraction `r`: `σ(τ)` goes from 0 to 1 as `τ`
/// goes from 0 to 1, its derivative a symmetric trapezoid of height `1/(1 − r)`. Returns
/// `(σ(τ), S(τ))` with `S(τ) = ∫₀^τ σ` (`S(1) = 1/2` by symmetry).
fn transition(r: f64, tau: f64) -> (f64, f64) {
    let tau = tau.clamp(0.0, 1.0);
    let alpha = 1.0 / (1.0 - r);
    if r > 0.0 && tau < r {
        (
            alpha * tau * tau / (2.0 * r),
            alpha * tau * tau * tau / (6.0 * r),
        )
    } else if r > 0.0 && tau > 1.0 - r {
        let u = 1.0 - tau;
        (
            1.0 - alpha * u * u / (2.0 * r),
            0.5 - u + alpha * u * u * u / (6.0 * r),
        )
    } else {
        (
            alpha * (tau - 0.5 * r),
            alpha * (0.5 * tau * tau - 0.5 * r * tau + r * r / 6.0),
        )
    }
}

/// The velocity profile of a [`SyncMove`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// Trapezoid: ramp time, s.
    Trapezoid { t_acc: f64 },
    /// S-curve: the transition of `blend` s (unstretched), jerk fraction `r`, and the
    /// time-stretch factor `lambda ≥ 1` (`duration = lambda · (travel/v_peak + blend)`).
    SCurve { blend: f64, r: f64, lambda: f64 },
}

/// A synchronized move of the six actuators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyncMove {
    from: [f64; 6],
    to: [f64; 6],
    travel: f64,
    duration: f64,
    shape: Shape,
    v_peak: f64,
    ticks: usize,
    rate: f64,
}

impl SyncMove {
    /// Plans the move; `v_max`, `a_max` and `rate` must be positive (checked by the robot's
    /// validation).
    ///
    /// ```
    /// use stewart_climb::trajectory::SyncMove;
    /// let m = SyncMove::plan(&[0.5; 6], &[0.6, 0.55, 0.5, 0.45, 0.52, 0.58], 0.05, 0.1, 50.0);
    /// // 0.1 m at 0.05 m/s with 0.5 s ramps: 2.5 s, exactly 125 control periods.
    /// assert!((m.duration() - 2.5).abs() < 1e-12);
    /// assert_eq!(m.ticks(), 125);
    /// assert_eq!(m.at(m.duration()), [0.6, 0.55, 0.5, 0.45, 0.52, 0.58]);
    /// ```
    pub fn plan(from: &[f64; 6], to: &[f64; 6], v_max: f64, a_max: f64, rate: f64) -> SyncMove {
        let travel = (0..6).map(|i| (to[i] - from[i]).abs()).fold(0.0, f64::max);
        if travel.is_nan() || travel <= 0.0 {
            return SyncMove {
                from: *from,
                to: *to,
                travel: 0.0,
                duration: 0.0,
                shape: Shape::Trapezoid { t_acc: 0.0 },
                v_peak: 0.0,
                ticks: 0,
                rate,
            };
        }
        let (t_acc, duration) = if travel >= v_max * v_max / a_max {
            (v_max / a_max, travel / v_max + v_max / a_max)
        } else {
            let t = (travel / a_max).sqrt();
            (t, 2.0 * t)
        };
        // Round up to whole control periods (a tiny tolerance avoids an extra period from
        // rounding noise), then stretch time by the same factor.
        let ticks = ((duration * rate) - 1e-9).ceil().max(1.0) as usize;
        let stretched = ticks as f64 / rate;
        let t_acc = t_acc * stretched / duration;
        let v_peak = travel / (stretched - t_acc);
        SyncMove {
            from: *from,
            to: *to,
            travel,
            duration: stretched,
            shape: Shape::Trapezoid { t_acc },
            v_peak,
            ticks,
            rate,
        }
    }

    /// Plans the jerk-limited (seven-segment S-curve) move; `v_max`, `a_max`, `j_max` and
    /// `rate` must be positive. The longest leg's peak speed `v` is `v_max` when the travel
    /// allows it (`D ≥ v_max · T(v_max)`, with `T` the [`transition_time`]), else the largest
    /// `v` with `D = v · T(v)`: `v = (a/2)(√(a²/j² + 4D/a) − a/j)` when that is at least
    /// `a²/j`, else `v = (D √j / 2)^(2/3)`. The duration is `D/v + T(v)` (then rounded up to
    /// whole control periods); without a cruise and below `a²/j` it is `(32 D / j)^(1/3)`.
    ///
    /// ```
    /// use stewart_climb::trajectory::SyncMove;
    /// let m = SyncMove::plan_s_curve(&[0.5; 6], &[0.6; 6], 0.05, 0.1, 1.0, 50.0);
    /// // 0.1 m at 0.05 m/s: 2 s, plus 0.5 s of acceleration and 0.1 s of jerk ramps.
    /// assert!((m.duration() - 2.6).abs() < 1e-12);
    /// assert_eq!(m.ticks(), 130);
    /// assert_eq!(m.at(m.duration()), [0.6; 6]);
    /// ```
    pub fn plan_s_curve(
        from: &[f64; 6],
        to: &[f64; 6],
        v_max: f64,
        a_max: f64,
        j_max: f64,
        rate: f64,
    ) -> SyncMove {
        let travel = (0..6).map(|i| (to[i] - from[i]).abs()).fold(0.0, f64::max);
        if travel.is_nan() || travel <= 0.0 {
            return SyncMove::plan(from, to, v_max, a_max, rate);
        }
        let (a, j) = (a_max, j_max);
        let v = if travel >= v_max * transition_time(v_max, a, j) {
            v_max
        } else if !j.is_finite() {
            (travel * a).sqrt()
        } else {
            let v = 0.5 * a * ((a * a / (j * j) + 4.0 * travel / a).sqrt() - a / j);
            if v >= a * a / j {
                v
            } else {
                (0.5 * travel * j.sqrt()).powf(2.0 / 3.0)
            }
        };
        let blend = transition_time(v, a, j);
        let r = jerk_fraction(v, a, j);
        let duration = travel / v + blend;
        let ticks = ((duration * rate) - 1e-9).ceil().max(1.0) as usize;
        let stretched = ticks as f64 / rate;
        SyncMove {
            from: *from,
            to: *to,
            travel,
            duration: stretched,
            shape: Shape::SCurve {
                blend,
                r,
                lambda: stretched / duration,
            },
            v_peak: v * duration / stretched,
            ticks,
            rate,
        }
    }

    /// Duration of the move, s (a whole number of control periods).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of control periods.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// Travel of the longest-moving leg, m.
    pub fn travel(&self) -> f64 {
        self.travel
    }

    /// Peak speed of the longest-moving leg, m/s.
    pub fn peak_velocity(&self) -> f64 {
        self.v_peak
    }

    /// Peak acceleration of the longest-moving leg, m/s².
    pub fn acceleration(&self) -> f64 {
        match self.shape {
            Shape::Trapezoid { t_acc } if t_acc > 0.0 => self.v_peak / t_acc,
            Shape::SCurve { blend, r, lambda } if blend > 0.0 => {
                self.v_peak / ((1.0 - r) * blend * lambda)
            }
            _ => 0.0,
        }
    }

    /// Peak jerk of the longest-moving leg, m/s³ (infinite for a trapezoid that moves).
    pub fn jerk(&self) -> f64 {
        match self.shape {
            Shape::SCurve { blend, r, lambda } if blend > 0.0 && r > 0.0 => {
                self.acceleration() / (r * blend * lambda)
            }
            _ if self.travel > 0.0 => f64::INFINITY,
            _ => 0.0,
        }
    }

    /// Fraction `0..=1` of the travel done at time `t` (clamped to the move).
    pub fn progress(&self, t: f64) -> f64 {
        if self.travel == 0.0 || t >= self.duration {
            return 1.0;
        }
        if t <= 0.0 {
            return 0.0;
        }
        let (tt, v) = (self.duration, self.v_peak);
        let x = match self.shape {
            Shape::Trapezoid { t_acc: ta } => {
                let a = v / ta;
                if t < ta {
                    0.5 * a * t * t
                } else if t <= tt - ta {
                    0.5 * v * ta + v * (t - ta)
                } else {
                    self.travel - 0.5 * a * (tt - t) * (tt - t)
                }
            }
            Shape::SCurve { blend, r, lambda } => {
                // In the unstretched time u, at the unstretched peak speed.
                let (u, uu, vu) = (t / lambda, tt / lambda, v * lambda);
                if u < blend {
                    vu * blend * transition(r, u / blend).1
                } else if u <= uu - blend {
                    vu * (0.5 * blend + (u - blend))
                } else {
                    self.travel - vu * blend * transition(r, (uu - u) / blend).1
                }
            }
        };
        x / self.travel
    }

    /// The six commanded lengths at time `t` after the start (exactly `to` at the end).
    pub fn at(&self, t: f64) -> [f64; 6] {
        if t >= self.duration {
            return self.to;
        }
        let s = self.progress(t);
        std::array::from_fn(|i| self.from[i] + (self.to[i] - self.from[i]) * s)
    }

    /// The commanded lengths at the end of control period `k` (1-based; `ticks()` is the end).
    pub fn at_tick(&self, k: usize) -> [f64; 6] {
        if k >= self.ticks {
            return self.to;
        }
        self.at(k as f64 / self.rate)
    }
}

/// A change of velocity around a via point of a [`BlendedPath`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blend {
    /// Start time, s from the path's origin.
    start: f64,
    /// Duration, s.
    duration: f64,
    /// Jerk fraction of the transition.
    r: f64,
    /// Position at the start, m.
    at: [f64; 6],
    /// Velocity before, m/s.
    v0: [f64; 6],
    /// Change of velocity, m/s.
    dv: [f64; 6],
}

/// Steps joined into one another: straight segments in actuator space through the steps'
/// lengths, followed at constant velocity, the velocity changing around each via point
/// along a synchronized jerk-limited transition centred on it (so the path passes near the
/// via point, not through it, and is back on the next segment when the transition ends).
///
/// Time runs in control periods from the path's origin (the first setpoint is period 1).
/// Each segment lasts a whole number of periods, at least `D/v_max` and at least twice the
/// *lead* (the half-duration of a stop from `v_max`, rounded up to whole periods): so the
/// readings for the next step can be taken at the *reading point*, a lead before the via
/// point, where the transition to any next segment (or to rest) has not begun yet. A
/// transition whose velocity change needs more than two leads (a leg reversing) is not
/// blended: the path stops at the via point instead.
///
/// Within a transition each leg's velocity is a convex combination of its velocities on
/// the two segments (so within `v_max`), and its acceleration and jerk are those of the
/// longest change scaled down, within `a_max` and `j_max`.
///
/// ```
/// use stewart_climb::trajectory::BlendedPath;
/// let mut p = BlendedPath::new([0.5; 6], 0.05, 0.1, 1.0, 50.0);
/// p.push(&[0.55; 6]).unwrap();
/// // At the reading point the next step is known: the legs go on without stopping.
/// assert_eq!(p.reading_tick(), 15 + 50 - 15);
/// p.push(&[0.60; 6]).unwrap();
/// let end = p.stop();
/// // 0.1 m at 0.05 m/s in 2 s, plus one 0.6 s transition from rest and one to rest.
/// assert_eq!(end, 130);
/// assert_eq!(p.at_tick(end), [0.60; 6]);
/// assert!((p.at_tick(65)[0] - 0.55).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendedPath {
    v_max: f64,
    a_max: f64,
    j_max: f64,
    rate: f64,
    lead: usize,
    /// The current segment: from `via` at period `via_tick` to `target` at `end_tick`.
    via: [f64; 6],
    via_tick: usize,
    target: [f64; 6],
    end_tick: usize,
    velocity: [f64; 6],
    /// The transition onto the current segment (or to rest), while it is not over.
    blend: Option<Blend>,
    /// Whether the path has been told to stop at `target` (at period `stop_tick`).
    stop_tick: Option<usize>,
    /// The transition to rest, once told to stop.
    pending_stop: Option<Blend>,
    /// Whether a segment has been pushed.
    moving: bool,
}

impl BlendedPath {
    /// A path standing at `from`; the limits and rate must be positive (`j_max` may be
    /// `f64::INFINITY`: no jerk limit, linear velocity transitions).
    pub fn new(from: [f64; 6], v_max: f64, a_max: f64, j_max: f64, rate: f64) -> Self {
        let stop = transition_time(v_max, a_max, j_max);
        let lead = ((0.5 * stop * rate) - 1e-9).ceil().max(1.0) as usize;
        BlendedPath {
            v_max,
            a_max,
            j_max,
            rate,
            lead,
            via: from,
            via_tick: 0,
            target: from,
            end_tick: 0,
            velocity: [0.0; 6],
            blend: None,
            stop_tick: None,
            pending_stop: None,
            moving: false,
        }
    }

    /// Control periods from a reading point to its via point.
    pub fn lead(&self) -> usize {
        self.lead
    }

    /// Where the current segment ends (the last step's lengths).
    pub fn target(&self) -> [f64; 6] {
        self.target
    }

    /// The reading point of the current segment: `lead` periods before its via point.
    pub fn reading_tick(&self) -> usize {
        self.end_tick - self.lead
    }

    fn transition_to(&self, v: &[f64; 6], centre: usize) -> (Blend, f64) {
        let dv: [f64; 6] = std::array::from_fn(|i| v[i] - self.velocity[i]);
        let big = dv.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        let duration = transition_time(big, self.a_max, self.j_max);
        let r = jerk_fraction(big, self.a_max, self.j_max);
        let c = centre as f64 / self.rate;
        let start = c - 0.5 * duration;
        let at = std::array::from_fn(|i| {
            self.via[i] + self.velocity[i] * (start - self.via_tick as f64 / self.rate)
        });
        (
            Blend {
                start,
                duration,
                r,
                at,
                v0: self.velocity,
                dv,
            },
            duration,
        )
    }

    /// Appends the segment to `to`: from rest (the first, or after a stop) it starts with a
    /// transition from rest; else it is blended into the current one around the current
    /// via point. `Err(())` when that transition would be longer than two leads (the caller
    /// then stops and pushes again from rest); the path is unchanged.
    #[allow(clippy::result_unit_err)]
    pub fn push(&mut self, to: &[f64; 6]) -> Result<(), ()> {
        let d = (0..6)
            .map(|i| (to[i] - self.target[i]).abs())
            .fold(0.0, f64::max);
        let d = if d.is_nan() { 0.0 } else { d };
        let n = (((d / self.v_max) * self.rate - 1e-9).ceil() as usize).max(2 * self.lead);
        let t = n as f64 / self.rate;
        let v: [f64; 6] = std::array::from_fn(|i| (to[i] - self.target[i]) / t);
        let from_rest = !self.moving || self.stop_tick.is_some();
        if from_rest {
            // A transition from rest of whole periods on each side of its middle.
            let origin = self.stop_tick.unwrap_or(self.end_tick);
            let big = v.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
            let half = ((0.5 * transition_time(big, self.a_max, self.j_max) * self.rate) - 1e-9)
                .ceil()
                .max(0.0) as usize;
            self.via = self.target;
            self.velocity = [0.0; 6];
            self.via_tick = origin + half;
            let (mut b, _) = self.transition_to(&v, self.via_tick);
            b.duration = 2.0 * half as f64 / self.rate;
            b.start = origin as f64 / self.rate;
            b.at = self.target;
            self.blend = Some(b);
        } else {
            let (b, duration) = self.transition_to(&v, self.end_tick);
            if duration > 2.0 * self.lead as f64 / self.rate + 1e-12 {
                return Err(());
            }
            self.blend = Some(b);
            self.via = self.target;
            self.via_tick = self.end_tick;
        }
        self.target = *to;
        self.end_tick = self.via_tick + n;
        self.velocity = v;
        self.stop_tick = None;
        self.pending_stop = None;
        self.moving = true;
        Ok(())
    }

    /// Stops at the current segment's end: a transition to rest centred on the via point,
    /// of whole periods on each side. Returns the period at which the legs are at rest there.
    pub fn stop(&mut self) -> usize {
        if let Some(t) = self.stop_tick {
            return t;
        }
        let big = self.velocity.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        let half = ((0.5 * transition_time(big, self.a_max, self.j_max) * self.rate) - 1e-9)
            .ceil()
            .max(0.0) as usize;
        let (mut b, _) = self.transition_to(&[0.0; 6], self.end_tick);
        b.duration = 2.0 * half as f64 / self.rate;
        b.start = (self.end_tick - half) as f64 / self.rate;
        b.at = std::array::from_fn(|i| self.target[i] - self.velocity[i] * b.duration * 0.5);
        // The transition replaces the segment's end (the one onto the segment is over by the
        // reading point).
        let stop = self.end_tick + half;
        self.pending_stop = Some(b);
        self.stop_tick = Some(stop);
        stop
    }

    /// The commanded lengths at control period `k` from the origin (exactly the target once
    /// stopped).
    pub fn at_tick(&self, k: usize) -> [f64; 6] {
        if let Some(s) = self.stop_tick {
            if k >= s {
                return self.target;
            }
        }
        let t = k as f64 / self.rate;
        let on = |b: &Blend| -> [f64; 6] {
            if t < b.start {
                // Still on the segment before the transition.
                return std::array::from_fn(|i| b.at[i] + b.v0[i] * (t - b.start));
            }
            let (_, s) = transition(b.r, (t - b.start) / b.duration);
            std::array::from_fn(|i| b.at[i] + b.v0[i] * (t - b.start) + b.dv[i] * b.duration * s)
        };
        if let Some(b) = &self.pending_stop {
            if t >= b.start {
                return on(b);
            }
        }
        if let Some(b) = &self.blend {
            if t < b.start + b.duration {
                return on(b);
            }
        }
        std::array::from_fn(|i| {
            self.via[i] + self.velocity[i] * (t - self.via_tick as f64 / self.rate)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_axes_arrive_together_within_the_limits() {
        let from = [0.50, 0.61, 0.70, 0.55, 0.62, 0.58];
        let to = [0.56, 0.60, 0.62, 0.59, 0.62, 0.50];
        let (v, a, rate) = (0.05, 0.1, 200.0);
        let m = SyncMove::plan(&from, &to, v, a, rate);
        assert!(m.peak_velocity() <= v + 1e-12 && m.acceleration() <= a + 1e-12);
        let dt = 1.0 / rate;
        let samples: Vec<[f64; 6]> = (0..=m.ticks())
            .map(|k| if k == 0 { from } else { m.at_tick(k) })
            .collect();
        for i in 0..6 {
            // Arrives exactly, and not one period early unless it does not move.
            assert_eq!(samples[m.ticks()][i], to[i]);
            if from[i] != to[i] {
                assert!((samples[m.ticks() - 1][i] - to[i]).abs() > 0.0);
            }
            for k in 1..samples.len() {
                let vel = (samples[k][i] - samples[k - 1][i]) / dt;
                assert!(
                    vel.abs() <= v * (1.0 + 1e-9),
                    "leg {i} tick {k} speed {vel}"
                );
                if k >= 2 {
                    let acc =
                        (samples[k][i] - 2.0 * samples[k - 1][i] + samples[k - 2][i]) / (dt * dt);
                    assert!(acc.abs() <= a * (1.0 + 1e-6), "leg {i} tick {k} acc {acc}");
                }
            }
        }
    }

    /// Sampled speed, acceleration and jerk (backward differences, as the interlock takes
    /// them) of a stream of setpoints starting at rest; the largest of each over all legs.
    fn sampled(samples: &[[f64; 6]], dt: f64) -> (f64, f64, f64) {
        let (mut vm, mut am, mut jm) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..6 {
            let (mut v0, mut a0) = (0.0, 0.0);
            for k in 1..samples.len() {
                let v = (samples[k][i] - samples[k - 1][i]) / dt;
                let a = (v - v0) / dt;
                let j = (a - a0) / dt;
                vm = vm.max(v.abs());
                am = am.max(a.abs());
                jm = jm.max(j.abs());
                (v0, a0) = (v, a);
            }
        }
        (vm, am, jm)
    }

    #[test]
    fn s_curve_durations_match_the_closed_forms() {
        let (v, a, j, rate) = (0.05, 0.1, 1.0, 1000.0);
        let from = [0.5; 6];
        // Cruise: D/v + v/a + a/j.
        let m = SyncMove::plan_s_curve(&from, &[0.6; 6], v, a, j, rate);
        assert!((m.duration() - (2.0 + 0.5 + 0.1)).abs() < 1e-12);
        // No cruise, a reaches its limit: v² /a + v a/j = D gives v = 0.0270156 m/s for
        // D = 1 cm, duration 2 (v/a + a/j) = 0.740312 s.
        let m = SyncMove::plan_s_curve(&from, &[0.51; 6], v, a, j, rate);
        let vp = 0.05 * ((0.01f64 + 0.4).sqrt() - 0.1);
        assert!((vp - 0.027_015_6).abs() < 1e-7);
        let t = 2.0 * (vp / a + a / j);
        assert!((m.duration() - (t * rate).ceil() / rate).abs() < 1e-12);
        // Jerk only (D < 2 a³/j² = 2 mm): (32 D / j)^(1/3) = 0.317480 s for 1 mm.
        let m = SyncMove::plan_s_curve(&from, &[0.501; 6], v, a, j, rate);
        let t = (32.0 * 0.001 / j).cbrt();
        assert!((t - 0.317_480).abs() < 1e-6);
        assert!((m.duration() - (t * rate).ceil() / rate).abs() < 1e-12);
        assert!(m.jerk() <= j && m.acceleration() < a);
    }

    #[test]
    fn s_curves_stay_within_every_limit_and_end_exactly() {
        let from = [0.50, 0.61, 0.70, 0.55, 0.62, 0.58];
        let to = [0.56, 0.60, 0.62, 0.59, 0.62, 0.50];
        for (v, a, j, rate) in [
            (0.05, 0.1, 1.0, 50.0),
            (0.05, 0.1, 1.0, 200.0),
            (0.2, 0.1, 0.5, 50.0),
            (0.05, 1.0, 2.0, 50.0),
        ] {
            let m = SyncMove::plan_s_curve(&from, &to, v, a, j, rate);
            assert!(m.peak_velocity() <= v + 1e-12);
            assert!(m.acceleration() <= a * (1.0 + 1e-12));
            assert!(m.jerk() <= j * (1.0 + 1e-12));
            let samples: Vec<[f64; 6]> = (0..=m.ticks() + 3)
                .map(|k| if k == 0 { from } else { m.at_tick(k) })
                .collect();
            let (vs, as_, js) = sampled(&samples, 1.0 / rate);
            assert!(vs <= v * (1.0 + 1e-9), "{vs}");
            assert!(as_ <= a * (1.0 + 1e-9), "{as_}");
            assert!(js <= j * (1.0 + 1e-6), "{js}");
            assert_eq!(samples[m.ticks()], to);
            // Continuous velocity and acceleration: no jump larger than one period of the
            // limits.
            let dt = 1.0 / rate;
            for i in 0..6 {
                for k in 2..samples.len() {
                    let v1 = (samples[k][i] - samples[k - 1][i]) / dt;
                    let v0 = (samples[k - 1][i] - samples[k - 2][i]) / dt;
                    assert!((v1 - v0).abs() <= a * dt * (1.0 + 1e-9));
                }
            }
        }
    }

    #[test]
    fn blended_steps_keep_the_limits_and_save_the_ramps() {
        let (v, a, j, rate) = (0.05, 0.1, 1.0, 50.0);
        let dt = 1.0 / rate;
        let steps = [
            [0.55, 0.55, 0.54, 0.56, 0.55, 0.55],
            [0.60, 0.59, 0.59, 0.61, 0.60, 0.61],
            [0.65, 0.64, 0.63, 0.66, 0.66, 0.66],
        ];
        let mut p = BlendedPath::new([0.5; 6], v, a, j, rate);
        let mut samples = vec![[0.5; 6]];
        let mut k = 0;
        for (n, s) in steps.iter().enumerate() {
            p.push(s).unwrap();
            let until = if n + 1 == steps.len() {
                p.stop()
            } else {
                p.reading_tick()
            };
            while k < until {
                k += 1;
                samples.push(p.at_tick(k));
            }
        }
        assert_eq!(*samples.last().unwrap(), steps[2]);
        let (vs, as_, js) = sampled(&samples, dt);
        assert!(
            vs <= v * (1.0 + 1e-9) && as_ <= a * (1.0 + 1e-9) && js <= j * (1.0 + 1e-6),
            "{vs} {as_} {js}"
        );
        // Three 5-6 cm steps at full speed (1.2 s each, whole periods) and one transition from
        // rest and one to rest (0.6 s), against three rest-to-rest S-curves.
        assert_eq!(k, 3 * 60 + 30);
        let apart: usize = [[0.5; 6], steps[0], steps[1]]
            .iter()
            .zip(&steps)
            .map(|(f, t)| SyncMove::plan_s_curve(f, t, v, a, j, rate).ticks())
            .sum();
        assert_eq!(apart, 3 * 90);
        // A leg reversing is not blended: the path stops first.
        let mut q = BlendedPath::new([0.5; 6], v, a, j, rate);
        q.push(&[0.55; 6]).unwrap();
        assert!(q.push(&[0.50; 6]).is_err());
        let end = q.stop();
        assert_eq!(q.at_tick(end), [0.55; 6]);
        q.push(&[0.50; 6]).unwrap();
        assert_eq!(q.reading_tick(), end + 15 + 50 - 15);
    }

    #[test]
    fn short_moves_are_triangles_and_null_moves_take_no_time() {
        let m = SyncMove::plan(&[0.5; 6], &[0.51; 6], 0.05, 0.1, 1000.0);
        // 10 mm < v²/a = 25 mm: a triangle of 2 √(D/a) = 0.632 s, rounded up to 1 ms.
        assert!((m.duration() - 0.633).abs() < 1e-12);
        assert!((m.progress(m.duration() / 2.0) - 0.5).abs() < 1e-12);
        let z = SyncMove::plan(&[0.5; 6], &[0.5; 6], 0.05, 0.1, 50.0);
        assert_eq!((z.ticks(), z.duration()), (0, 0.0));
    }
}
