//! Sensing: the base pose measured at a finite rate with latency and noise, and the
//! actuator encoders.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::collections::VecDeque;

/// A measured base pose and the time it was taken.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseSample {
    /// Sampling time, s.
    pub time: f64,
    /// Measured pose of the car.
    pub pose: Isometry3<f64>,
}

/// The base-pose sensor (for example a total station and inclinometers on the car).
#[derive(Clone, Debug)]
pub struct BaseSensor {
    period: f64,
    latency: f64,
    position_noise: f64,
    orientation_noise: f64,
    next: f64,
    rng: ChaCha8Rng,
    pending: VecDeque<PoseSample>,
}

/// Slack for comparing times on the step grid, s.
const TIME_EPS: f64 = 1e-9;

impl BaseSensor {
    /// A sensor sampling at `rate` Hz, with `latency` s and Gaussian noise (standard
    /// deviations per axis: m and rad), from `seed`.
    pub fn new(
        rate: f64,
        latency: f64,
        position_noise: f64,
        orientation_noise: f64,
        seed: u64,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(1);
        // Measurements in flight across the latency (capped: the queue grows if needed).
        let capacity = (latency * rate).ceil().min(1e5) as usize + 4;
        BaseSensor {
            period: 1.0 / rate,
            latency,
            position_noise,
            orientation_noise,
            next: 0.0,
            rng,
            pending: VecDeque::with_capacity(capacity),
        }
    }

    /// Sampling period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Takes a measurement of `truth` if one is due at `t`.
    pub fn sample(&mut self, t: f64, truth: &Isometry3<f64>) {
        if t + TIME_EPS < self.next {
            return;
        }
        self.next += self.period;
        let mut n = || -> f64 { StandardNormal.sample(&mut self.rng) };
        let dp = Vector3::new(n(), n(), n()) * self.position_noise;
        let dr = Vector3::new(n(), n(), n()) * self.orientation_noise;
        let pose = Isometry3::from_parts(
            Translation3::from(truth.translation.vector + dp),
            truth.rotation * UnitQuaternion::from_scaled_axis(dr),
        );
        self.pending.push_back(PoseSample { time: t, pose });
    }

    /// The oldest measurement that has become available by `t`, if any.
    pub fn deliver(&mut self, t: f64) -> Option<PoseSample> {
        match self.pending.front() {
            Some(s) if s.time + self.latency <= t + TIME_EPS => self.pending.pop_front(),
            _ => None,
        }
    }
}

/// An encoder reading: `l` rounded to the resolution (exact when it is zero).
///
/// ```
/// use stewart_suspension::sensor::encoder;
/// assert!((encoder(3.2000004, 1e-6) - 3.2).abs() < 1e-12);
/// assert_eq!(encoder(3.2000004, 0.0), 3.2000004);
/// ```
#[inline]
pub fn encoder(l: f64, resolution: f64) -> f64 {
    if resolution > 0.0 {
        (l / resolution).round() * resolution
    } else {
        l
    }
}
