//! The leg controllers.
//!
//! Every active controller is the same PD servo on each actuator,
//!
//! ```text
//! F_i = F_i⁰ + K_p (C_i* − C_i) + K_d (Ċ_i* − Ċ_i),      |F_i| ≤ F_max
//! ```
//!
//! with `F_i⁰` the static leg load, `C_i`, `Ċ_i` from the encoders, and the reference
//! `C_i*` the inverse kinematics (seed eqs. 2–3) of the ring-2 target seen from an
//! estimate of the base pose, clamped into the stroke. They differ in the estimate:
//! `pd` takes the last measurement (and its backward difference for `Ċ*`), `pd-predict`
//! extrapolates a line through the last measurements to the present, `kalman` filters
//! the measurements with a constant-acceleration model and predicts with its velocity
//! and acceleration. `none` locks the legs at their nominal lengths.

use crate::config::ControllerKind;
use crate::dynamics::Actuation;
use crate::estimate::{extrapolate, last_measurement, BaseEstimate, PoseFilter};
use crate::fusion::{Fix, Fusion};
use crate::history::History;
use crate::sensor::{ImuSample, PoseSample};
use crate::tracking::SkyPath;
use nalgebra::{Isometry3, UnitQuaternion, Vector3, Vector6};
use stewart_kinematics::{jacobian, leg_lengths, Geometry};

/// The receiver platform's weight, for a feedforward that follows the leg geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlatformLoad {
    /// Platform mass, kg.
    pub mass: f64,
    /// Its centre of mass in the ring-2 frame, m.
    pub com: Vector3<f64>,
    /// Gravity (global), m/s².
    pub gravity: Vector3<f64>,
}

impl PlatformLoad {
    /// Leg forces that carry the platform's weight with ring 2 at `rel` in the ring-1
    /// frame, ring 1 oriented by `ring1` in the world: `Jᵀ F = −W` with `W` the gravity
    /// wrench about ring 2's origin (ring-1 axes).
    pub fn leg_forces(
        &self,
        g: &Geometry,
        ring1: &Isometry3<f64>,
        rel: &Isometry3<f64>,
    ) -> Option<[f64; 6]> {
        let weight = ring1.rotation.inverse() * (self.gravity * self.mass);
        let arm = rel.rotation * self.com;
        let w = Vector6::new(weight.x, weight.y, weight.z, 0.0, 0.0, 0.0);
        let m = arm.cross(&weight);
        let w = Vector6::new(w[0], w[1], w[2], m.x, m.y, m.z);
        let f = jacobian(g, rel).transpose().lu().solve(&(-w))?;
        Some(std::array::from_fn(|i| f[i]))
    }
}

/// Gains and limits of the leg servos.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoGains {
    /// Proportional gain, N/m.
    pub kp: f64,
    /// Derivative gain, N·s/m.
    pub kd: f64,
    /// Force limit, N.
    pub max_force: f64,
}

/// The motor side of an actuator: the force loop's lag and the motor's torque–speed
/// limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorDynamics {
    /// Force-loop bandwidth, Hz (`None`: ideal).
    pub bandwidth_hz: Option<f64>,
    /// No-load speed, m/s (`None`: unlimited).
    pub max_speed: Option<f64>,
}

impl ActuatorDynamics {
    /// The force an actuator can push at extension rate `v` in the direction of `f`:
    /// `F_max (1 − |v|/v_max)` when driving along the motion, `F_max` when braking.
    ///
    /// ```
    /// use stewart_suspension::controller::ActuatorDynamics;
    /// let a = ActuatorDynamics { bandwidth_hz: None, max_speed: Some(1.0) };
    /// assert_eq!(a.available(1e5, 0.25, 1e5), 0.75e5);
    /// assert_eq!(a.available(1e5, -0.25, 1e5), 1e5);
    /// assert_eq!(a.available(-1e5, 2.0, 1e5), 1e5);
    /// assert_eq!(a.available(1e5, 2.0, 1e5), 0.0);
    /// ```
    pub fn available(&self, f: f64, v: f64, max_force: f64) -> f64 {
        match self.max_speed {
            Some(vm) if f * v > 0.0 => max_force * (1.0 - v.abs() / vm).max(0.0),
            _ => max_force,
        }
    }
}

/// Settings of the estimators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorSettings {
    /// Measurements in the `pd-predict` line.
    pub window: usize,
    /// Extra prediction horizon, s.
    pub lead: f64,
    /// Jerk spectral densities (position, rotation) of the Kalman filter.
    pub jerk_psd: [f64; 2],
    /// Measurement variances (position m², rotation rad²).
    pub noise_var: [f64; 2],
}

/// A controller with its state.
#[derive(Clone, Debug)]
pub struct Controller {
    kind: ControllerKind,
    gains: ServoGains,
    feedforward: [f64; 6],
    nominal: [f64; 6],
    geometry: Geometry,
    mount: Isometry3<f64>,
    target: Isometry3<f64>,
    settings: EstimatorSettings,
    history: History,
    filter: Option<PoseFilter>,
    previous_encoder: Option<[f64; 6]>,
    saturated: usize,
    load: Option<(PlatformLoad, [f64; 6])>,
    fused: Option<Box<Fused>>,
    dynamics: ActuatorDynamics,
    applied: Option<[f64; 6]>,
    speed_limited: usize,
    path: Option<SkyPath>,
}

/// The noise of the pose fixes the fusion takes (standard deviations per axis, m and
/// rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixNoise {
    /// Base-pose sensor (total stations): position, orientation.
    pub base: [f64; 2],
    /// Laser trackers on ring 2: position, orientation.
    pub tracker: [f64; 2],
}

/// The state of the `fused` estimate: the fusion, the encoder readings of the recent
/// periods (a tracker fix of ring 2 becomes a fix of the car through the forward
/// kinematics of the legs as the encoders read them when it was taken), and the tracker
/// fixes waiting for their encoder reading.
#[derive(Clone, Debug)]
struct Fused {
    fusion: Fusion,
    noise: FixNoise,
    step: f64,
    encoders: Vec<(i64, [f64; 6])>,
    waiting: Vec<PoseSample>,
    lever: f64,
}

/// Most tracker fixes waiting for their encoder reading.
const WAITING: usize = 16;

/// Forward kinematics by Newton's method from `guess` (ring 2 in the ring-1 frame):
/// `δC = J [δt; δθ]` ([`jacobian`]), a few iterations from a nearby pose.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, leg_lengths};
/// use stewart_suspension::controller::forward_kinematics;
/// let g = builtin_cpr();
/// let home = g.home_pose();
/// let moved = stewart_kinematics::Isometry3::translation(0.01, -0.02, 0.0) * home;
/// let l = leg_lengths(&g, &moved);
/// let fk = forward_kinematics(&g, &l, &home).unwrap();
/// assert!((fk.translation.vector - moved.translation.vector).norm() < 1e-10);
/// ```
pub fn forward_kinematics(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
) -> Option<Isometry3<f64>> {
    let mut x = *guess;
    for _ in 0..8 {
        let l = leg_lengths(g, &x);
        let r = Vector6::from_fn(|i, _| lengths[i] - l[i]);
        if r.amax() < 1e-12 {
            return Some(x);
        }
        let d = jacobian(g, &x).lu().solve(&r)?;
        x.translation.vector += Vector3::new(d[0], d[1], d[2]);
        x.rotation = UnitQuaternion::from_scaled_axis(Vector3::new(d[3], d[4], d[5])) * x.rotation;
    }
    let l = leg_lengths(g, &x);
    (0..6)
        .all(|i| (l[i] - lengths[i]).abs() < 1e-9)
        .then_some(x)
}

/// Time step of the reference rates' forward difference, s.
const RATE_STEP: f64 = 1e-3;

/// Reference lengths and rates for a base estimate, ring 2's target being `target` now
/// and `next` [`RATE_STEP`] later (the rates carry the target's motion as a velocity
/// feedforward).
fn reference(
    g: &Geometry,
    mount: &Isometry3<f64>,
    target: &Isometry3<f64>,
    next: &Isometry3<f64>,
    e: &BaseEstimate,
) -> ([f64; 6], [f64; 6]) {
    let lengths_at =
        |pose: &Isometry3<f64>, t: &Isometry3<f64>| leg_lengths(g, &((pose * mount).inverse() * t));
    let l0 = lengths_at(&e.pose, target);
    let l1 = lengths_at(&e.advanced(RATE_STEP), next);
    (l0, std::array::from_fn(|i| (l1[i] - l0[i]) / RATE_STEP))
}

impl Controller {
    /// A controller holding ring 2 at `target` (global), for a car mounted via `mount`.
    /// `feedforward` are the static leg forces, `nominal` the locked lengths, and
    /// `(t0, car0)` the initial time and car pose (the history starts filled with it).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kind: ControllerKind,
        gains: ServoGains,
        feedforward: [f64; 6],
        nominal: [f64; 6],
        geometry: Geometry,
        mount: Isometry3<f64>,
        target: Isometry3<f64>,
        settings: EstimatorSettings,
        initial: &[PoseSample],
    ) -> Self {
        let mut history = History::default();
        for s in initial {
            history.push(*s);
        }
        let filter = (kind == ControllerKind::Kalman).then(|| {
            let first = initial.last().copied().unwrap_or(PoseSample {
                time: 0.0,
                pose: Isometry3::identity(),
            });
            PoseFilter::new(
                &first.pose,
                first.time,
                settings.jerk_psd,
                settings.noise_var,
            )
        });
        Controller {
            kind,
            gains,
            feedforward,
            nominal,
            geometry,
            mount,
            target,
            settings,
            history,
            filter,
            previous_encoder: None,
            saturated: 0,
            load: None,
            fused: None,
            dynamics: ActuatorDynamics {
                bandwidth_hz: None,
                max_speed: None,
            },
            applied: None,
            speed_limited: 0,
            path: None,
        }
    }

    /// Makes ring 2's target follow `path` (a tracked source, [`crate::tracking`]) instead
    /// of holding the pose given to [`Controller::new`].
    pub fn with_path(mut self, path: SkyPath) -> Self {
        self.path = Some(path);
        self
    }

    /// Ring 2's target at time `t`.
    pub fn target_at(&self, t: f64) -> Isometry3<f64> {
        self.path.map_or(self.target, |p| p.target(t))
    }

    /// Gives the controller the delayed-measurement fusion (used by `fused`): the base
    /// sensor's measurements and the tracker's become fixes of `fusion`, with the noise
    /// of `noise`; `step` is the control period and `slots` the periods of encoder
    /// readings kept for the tracker's fixes.
    pub fn with_fusion(mut self, fusion: Fusion, noise: FixNoise, step: f64, slots: usize) -> Self {
        let lever = (self.mount * self.relative_target(&self.target_car(), 0.0))
            .translation
            .vector
            .norm();
        self.fused = Some(Box::new(Fused {
            fusion,
            noise,
            step,
            encoders: vec![(i64::MIN, [0.0; 6]); slots.max(4)],
            waiting: Vec::with_capacity(WAITING),
            lever,
        }));
        self
    }

    /// The car pose at which ring 2 sits on its target with the legs at their nominal
    /// pose (for the lever arm of the tracker's orientation noise).
    fn target_car(&self) -> Isometry3<f64> {
        let rel = self.geometry.home_pose();
        self.target * (self.mount * rel).inverse()
    }

    /// The fusion, if the controller has one.
    pub fn fusion(&self) -> Option<&Fusion> {
        self.fused.as_ref().map(|f| &f.fusion)
    }

    /// Takes a newly delivered inertial increment (`fused` only).
    pub fn measure_imu(&mut self, s: &ImuSample) {
        if let Some(f) = &mut self.fused {
            f.fusion.imu(s);
        }
    }

    /// Takes a newly delivered tracker measurement of ring 2 (`fused` only).
    pub fn measure_tracker(&mut self, s: PoseSample) {
        if let Some(f) = &mut self.fused {
            if f.waiting.len() < WAITING {
                f.waiting.push(s);
            }
        }
    }

    /// Turns the waiting tracker fixes whose encoder readings are known into car fixes.
    fn tracker_fixes(&mut self) {
        let Some(mut f) = self.fused.take() else {
            return;
        };
        let n = f.encoders.len() as i64;
        let mut i = 0;
        while i < f.waiting.len() {
            let s = f.waiting[i];
            let k = (s.time / f.step).round() as i64;
            let (ke, enc) = f.encoders[k.rem_euclid(n) as usize];
            if ke != k {
                if k < ke || f.waiting.len() >= WAITING {
                    f.waiting.swap_remove(i);
                } else {
                    i += 1;
                }
                continue;
            }
            f.waiting.swap_remove(i);
            let est = f.fusion.predict(s.time);
            let guess = self.relative_target(&est.pose, s.time);
            if let Some(rel) = forward_kinematics(&self.geometry, &enc, &guess) {
                let car = s.pose * (self.mount * rel).inverse();
                let [sp, sr] = f.noise.tracker;
                f.fusion.fix(
                    s.time,
                    Fix {
                        pose: car,
                        sigma_position: (sp * sp + (f.lever * sr).powi(2)).sqrt(),
                        sigma_rotation: sr,
                    },
                );
            }
        }
        self.fused = Some(f);
    }

    /// Makes the feedforward follow the platform's weight through the current leg
    /// geometry (used by `kalman`): `F⁰(t) = F⁰ + F_W(now) − F_W(design)`, with `F_W` the
    /// forces of [`PlatformLoad::leg_forces`] and `design` the car pose at which the static
    /// forces `F⁰` were found.
    pub fn with_load_feedforward(mut self, load: PlatformLoad, design: &Isometry3<f64>) -> Self {
        let rel = self.relative_target(design, 0.0);
        if let Some(b) = load.leg_forces(&self.geometry, &self.ring1(design), &rel) {
            let offset = std::array::from_fn(|i| self.feedforward[i] - b[i]);
            self.load = Some((load, offset));
        }
        self
    }

    fn ring1(&self, car: &Isometry3<f64>) -> Isometry3<f64> {
        car * self.mount
    }

    /// Ring 2's target at time `t` in the frame of ring 1 on the car at `car`.
    fn relative_target(&self, car: &Isometry3<f64>, t: f64) -> Isometry3<f64> {
        self.ring1(car).inverse() * self.target_at(t)
    }

    /// Takes a newly delivered measurement.
    pub fn measure(&mut self, s: PoseSample) {
        self.history.push(s);
        if let Some(f) = &mut self.fused {
            let [sp, sr] = f.noise.base;
            f.fusion.fix(
                s.time,
                Fix {
                    pose: s.pose,
                    sigma_position: sp,
                    sigma_rotation: sr,
                },
            );
        }
        if let Some(f) = &mut self.filter {
            f.update(s.time, &s.pose);
        }
    }

    /// Gives the actuators a force-loop lag and a torque–speed limit.
    pub fn with_actuator(mut self, dynamics: ActuatorDynamics) -> Self {
        self.dynamics = dynamics;
        self
    }

    /// Control steps at which some actuator was held back by its torque–speed limit.
    pub fn speed_limited_steps(&self) -> usize {
        self.speed_limited
    }

    /// Control steps at which some force hit its limit.
    pub fn saturated_steps(&self) -> usize {
        self.saturated
    }

    /// The current estimate of the base pose at time `t` (`None` for `none`).
    pub fn estimate(&self, t: f64) -> Option<BaseEstimate> {
        let horizon = t + self.settings.lead;
        match self.kind {
            ControllerKind::None => None,
            ControllerKind::Pd => last_measurement(&self.history),
            ControllerKind::PdPredict => extrapolate(&self.history, self.settings.window, horizon),
            ControllerKind::Kalman => self.filter.as_ref().map(|f| f.predict(horizon)),
            ControllerKind::Fused => self.fused.as_ref().map(|f| f.fusion.predict(horizon)),
        }
    }

    /// The actuation for the next control period, from encoder readings `encoders`
    /// taken at time `t`, the control period being `dt`.
    pub fn command(&mut self, t: f64, encoders: &[f64; 6], dt: f64) -> Actuation {
        if let Some(f) = &mut self.fused {
            let k = (t / f.step).round() as i64;
            let n = f.encoders.len() as i64;
            f.encoders[k.rem_euclid(n) as usize] = (k, *encoders);
        }
        if self.fused.is_some() {
            self.tracker_fixes();
            if let Some(f) = &mut self.fused {
                f.fusion.advance();
            }
        }
        let Some(est) = self.estimate(t) else {
            return Actuation::Locked(self.nominal);
        };
        let (mut lref, rref) = reference(
            &self.geometry,
            &self.mount,
            &self.target_at(t),
            &self.target_at(t + RATE_STEP),
            &est,
        );
        if let Some(lim) = self.geometry.limits() {
            for l in &mut lref {
                *l = l.clamp(lim.min, lim.max);
            }
        }
        let rates: [f64; 6] = match self.previous_encoder {
            Some(p) => std::array::from_fn(|i| (encoders[i] - p[i]) / dt),
            None => [0.0; 6],
        };
        self.previous_encoder = Some(*encoders);
        let feedforward = match &self.load {
            Some((load, offset)) => {
                let rel = self.relative_target(&est.pose, t);
                match load.leg_forces(&self.geometry, &self.ring1(&est.pose), &rel) {
                    Some(f) => std::array::from_fn(|i| f[i] + offset[i]),
                    None => self.feedforward,
                }
            }
            None => self.feedforward,
        };
        let mut hit = false;
        let commanded: [f64; 6] = std::array::from_fn(|i| {
            let f = feedforward[i]
                + self.gains.kp * (lref[i] - encoders[i])
                + self.gains.kd * (rref[i] - rates[i]);
            if f.abs() > self.gains.max_force {
                hit = true;
            }
            f.clamp(-self.gains.max_force, self.gains.max_force)
        });
        if hit {
            self.saturated += 1;
        }
        // The force loop's first-order lag (exact over the period), then the motor's
        // torque-speed limit at the encoders' rate.
        let alpha = self
            .dynamics
            .bandwidth_hz
            .map_or(1.0, |b| 1.0 - (-std::f64::consts::TAU * b * dt).exp());
        let previous = self.applied.unwrap_or(self.feedforward);
        let mut limited = false;
        let forces: [f64; 6] = std::array::from_fn(|i| {
            let f = previous[i] + alpha * (commanded[i] - previous[i]);
            let avail = self.dynamics.available(f, rates[i], self.gains.max_force);
            if f.abs() > avail {
                limited = true;
                f.clamp(-avail, avail)
            } else {
                f
            }
        });
        if limited {
            self.speed_limited += 1;
        }
        self.applied = Some(forces);
        Actuation::Forces(forces)
    }
}
