//! Base-pose estimates for the controllers: the last measurement, a least-squares line
//! extrapolated across the latency (`pd-predict`), and a constant-acceleration Kalman
//! filter (`kalman`).

use crate::history::History;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use stewart_multibody::euler::skew;

/// The left Jacobian of SO(3), `J_l(φ) = I + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²`
/// (`θ = |φ|`): `d/dt Exp(φ) = [J_l(φ) φ̇]× Exp(φ)`, so a rotation `R₀ Exp(φ(t))` turns at
/// the global angular velocity `R₀ J_l(φ) φ̇`.
///
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use stewart_suspension::estimate::left_jacobian;
/// let (phi, rate) = (Vector3::new(0.4, -0.3, 0.2), Vector3::new(0.1, 0.5, -0.2));
/// let h = 1e-6;
/// let ahead = UnitQuaternion::from_scaled_axis(phi + rate * h);
/// let behind = UnitQuaternion::from_scaled_axis(phi - rate * h);
/// let omega = (ahead * behind.inverse()).scaled_axis() / (2.0 * h);
/// assert!((omega - left_jacobian(&phi) * rate).norm() < 1e-9);
/// ```
pub fn left_jacobian(phi: &Vector3<f64>) -> Matrix3<f64> {
    let t2 = phi.norm_squared();
    let (a, b) = if t2 < 1e-8 {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        ((1.0 - t.cos()) / t2, (t - t.sin()) / (t2 * t))
    };
    let k = skew(phi);
    Matrix3::identity() + k * a + k * k * b
}

/// A base pose with its velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseEstimate {
    /// Pose of the car.
    pub pose: Isometry3<f64>,
    /// Velocity of the car's centre, global, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, global, rad/s.
    pub omega: Vector3<f64>,
}

impl BaseEstimate {
    /// The pose moved on by `dt` at constant velocity.
    pub fn advanced(&self, dt: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.pose.translation.vector + self.velocity * dt),
            UnitQuaternion::from_scaled_axis(self.omega * dt) * self.pose.rotation,
        )
    }
}

/// The newest measurement held, with the velocity of the last two (a backward difference).
pub fn last_measurement(h: &History) -> Option<BaseEstimate> {
    let s0 = h.newest(0)?;
    let (velocity, omega) = match h.newest(1) {
        Some(s1) if s0.time > s1.time => {
            let dt = s0.time - s1.time;
            let v = (s0.pose.translation.vector - s1.pose.translation.vector) / dt;
            let w = (s0.pose.rotation * s1.pose.rotation.inverse()).scaled_axis() / dt;
            (v, w)
        }
        _ => (Vector3::zeros(), Vector3::zeros()),
    };
    Some(BaseEstimate {
        pose: s0.pose,
        velocity,
        omega,
    })
}

/// Least-squares straight line through the newest `window` measurements of each pose
/// coordinate (position, and rotation vector relative to the newest orientation),
/// evaluated at time `t`. With `window = 2` this is linear extrapolation.
pub fn extrapolate(h: &History, window: usize, t: f64) -> Option<BaseEstimate> {
    let s0 = h.newest(0)?;
    let n = window.min(h.len());
    if n < 2 {
        return last_measurement(h);
    }
    let r0_inv = s0.pose.rotation.inverse();
    let mut tm = 0.0;
    let mut ym = [0.0; 6];
    let coords = |k: usize| -> Option<(f64, [f64; 6])> {
        let s = h.newest(k)?;
        let p = s.pose.translation.vector;
        let phi = (r0_inv * s.pose.rotation).scaled_axis();
        Some((s.time - s0.time, [p.x, p.y, p.z, phi.x, phi.y, phi.z]))
    };
    for k in 0..n {
        let (tk, y) = coords(k)?;
        tm += tk / n as f64;
        for i in 0..6 {
            ym[i] += y[i] / n as f64;
        }
    }
    let mut stt = 0.0;
    let mut sty = [0.0; 6];
    for k in 0..n {
        let (tk, y) = coords(k)?;
        stt += (tk - tm) * (tk - tm);
        for i in 0..6 {
            sty[i] += (tk - tm) * (y[i] - ym[i]);
        }
    }
    if stt.is_nan() || stt <= 0.0 {
        return last_measurement(h);
    }
    let tau = t - s0.time;
    let slope: [f64; 6] = std::array::from_fn(|i| sty[i] / stt);
    let value: [f64; 6] = std::array::from_fn(|i| ym[i] + slope[i] * (tau - tm));
    let rot = s0.pose.rotation
        * UnitQuaternion::from_scaled_axis(Vector3::new(value[3], value[4], value[5]));
    Some(BaseEstimate {
        pose: Isometry3::from_parts(Translation3::new(value[0], value[1], value[2]), rot),
        velocity: Vector3::new(slope[0], slope[1], slope[2]),
        omega: s0.pose.rotation
            * (left_jacobian(&Vector3::new(value[3], value[4], value[5]))
                * Vector3::new(slope[3], slope[4], slope[5])),
    })
}

/// Constant-acceleration Kalman filter of one coordinate: state `[x, ẋ, ẍ]`, white jerk
/// of spectral density `q`, measurements of `x` with variance `r`.
///
/// ```
/// use stewart_suspension::estimate::AxisFilter;
/// // Noise-free samples of x = 0.5 t² at 100 Hz: the filter locks onto ẋ = t and ẍ = 1.
/// let mut f = AxisFilter::new(0.0, [1e-3, 1.0, 1.0], 1e-2, 1e-12);
/// for k in 1..=300 {
///     let t = k as f64 * 0.01;
///     f.propagate(0.01);
///     f.update(0.5 * t * t);
/// }
/// let s = f.state();
/// assert!((s[1] - 3.0).abs() < 1e-3 && (s[2] - 1.0).abs() < 1e-2, "{s}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisFilter {
    x: Vector3<f64>,
    p: Matrix3<f64>,
    q: f64,
    r: f64,
}

impl AxisFilter {
    /// A filter at rest at `x0`, with prior standard deviations `[x, ẋ, ẍ]`.
    pub fn new(x0: f64, prior: [f64; 3], q: f64, r: f64) -> Self {
        AxisFilter {
            x: Vector3::new(x0, 0.0, 0.0),
            p: Matrix3::from_diagonal(&Vector3::new(
                prior[0] * prior[0],
                prior[1] * prior[1],
                prior[2] * prior[2],
            )),
            q,
            r,
        }
    }

    /// Propagates the state by `dt` (exact discretization of the white-jerk model).
    pub fn propagate(&mut self, dt: f64) {
        let f = Matrix3::new(1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0);
        let (d2, d3) = (dt * dt, dt * dt * dt);
        let (d4, d5) = (d3 * dt, d3 * d2);
        let qm = Matrix3::new(
            d5 / 20.0,
            d4 / 8.0,
            d3 / 6.0,
            d4 / 8.0,
            d3 / 3.0,
            d2 / 2.0,
            d3 / 6.0,
            d2 / 2.0,
            dt,
        ) * self.q;
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + qm;
    }

    /// Incorporates a measurement `z` of the position.
    pub fn update(&mut self, z: f64) {
        let s = self.p[(0, 0)] + self.r;
        if s.is_nan() || s <= 0.0 {
            return;
        }
        let k = self.p.column(0) / s;
        let innovation = z - self.x[0];
        self.x += k * innovation;
        let row = self.p.row(0).into_owned();
        self.p -= k * row;
        self.p = (self.p + self.p.transpose()) * 0.5;
    }

    /// `[x, ẋ, ẍ]`.
    pub fn state(&self) -> Vector3<f64> {
        self.x
    }
}

/// Six axis filters on the car's position and rotation vector (relative to a reference
/// orientation), updated at the measurements' sampling times.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseFilter {
    axes: [AxisFilter; 6],
    reference: UnitQuaternion<f64>,
    time: f64,
}

impl PoseFilter {
    /// A filter at rest at `pose` at time `t`; `q_pos`, `q_rot` jerk densities, `r_pos`,
    /// `r_rot` measurement variances.
    pub fn new(pose: &Isometry3<f64>, t: f64, q: [f64; 2], r: [f64; 2]) -> Self {
        let p = pose.translation.vector;
        let axes = std::array::from_fn(|i| {
            if i < 3 {
                AxisFilter::new(p[i], [r[0].sqrt().max(1e-6), 1e-3, 1e-3], q[0], r[0])
            } else {
                AxisFilter::new(0.0, [r[1].sqrt().max(1e-8), 1e-5, 1e-5], q[1], r[1])
            }
        });
        PoseFilter {
            axes,
            reference: pose.rotation,
            time: t,
        }
    }

    /// Incorporates a measurement taken at `time`.
    pub fn update(&mut self, time: f64, pose: &Isometry3<f64>) {
        let dt = time - self.time;
        if dt < 0.0 {
            return;
        }
        self.time = time;
        let p = pose.translation.vector;
        let phi = (self.reference.inverse() * pose.rotation).scaled_axis();
        for (i, a) in self.axes.iter_mut().enumerate() {
            if dt > 0.0 {
                a.propagate(dt);
            }
            a.update(if i < 3 { p[i] } else { phi[i - 3] });
        }
    }

    /// The estimate extrapolated to time `t` with the filtered velocity and acceleration.
    pub fn predict(&self, t: f64) -> BaseEstimate {
        let tau = t - self.time;
        let at = |i: usize| {
            let s = self.axes[i].state();
            (
                s[0] + s[1] * tau + 0.5 * s[2] * tau * tau,
                s[1] + s[2] * tau,
            )
        };
        let v: [(f64, f64); 6] = std::array::from_fn(at);
        let phi = Vector3::new(v[3].0, v[4].0, v[5].0);
        let rot = self.reference * UnitQuaternion::from_scaled_axis(phi);
        BaseEstimate {
            pose: Isometry3::from_parts(Translation3::new(v[0].0, v[1].0, v[2].0), rot),
            velocity: Vector3::new(v[0].1, v[1].1, v[2].1),
            omega: self.reference * (left_jacobian(&phi) * Vector3::new(v[3].1, v[4].1, v[5].1)),
        }
    }
}
