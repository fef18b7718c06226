//! The actuator path planner: from one vector of leg lengths to the next, synchronized
//! trapezoidal velocity profiles sampled at the control rate.
//!
//! The leg with the longest travel `D` sets the profile: accelerate at `a_max` to `v_max`,
//! cruise, decelerate (or a triangle when `D < v_max²/a_max`). Its duration is rounded up to
//! a whole number of control periods by stretching time, which only lowers the speeds and
//! accelerations. Every other leg follows the same normalized profile scaled to its own
//! travel, so all six start and arrive together, each within the limits.

/// A synchronized move of the six actuators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyncMove {
    from: [f64; 6],
    to: [f64; 6],
    travel: f64,
    duration: f64,
    t_acc: f64,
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
                t_acc: 0.0,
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
            t_acc,
            v_peak,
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

    /// Acceleration of the longest-moving leg during the ramps, m/s².
    pub fn acceleration(&self) -> f64 {
        if self.t_acc > 0.0 {
            self.v_peak / self.t_acc
        } else {
            0.0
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
        let (ta, tt, v) = (self.t_acc, self.duration, self.v_peak);
        let a = v / ta;
        let x = if t < ta {
            0.5 * a * t * t
        } else if t <= tt - ta {
            0.5 * v * ta + v * (t - ta)
        } else {
            self.travel - 0.5 * a * (tt - t) * (tt - t)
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
