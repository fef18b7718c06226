//! A simulation run: wind, sensing, control and the integrator stepped together at the
//! control rate, with the metrics and a time series recorded along the way.
//!
//! Each control period `h`: the sensor samples the car if due and delivers the
//! measurements whose latency has passed; the controller reads the encoders and sets the
//! actuation, held over the period (zero-order hold); one Runge–Kutta step advances the
//! mechanics ([`crate::integrator`]). The run starts from the static equilibrium in the
//! mean wind: with locked legs for `none`, with ring 2 on its target otherwise. With
//! moving cables (`[cable_dynamics] model = "chain"`) the period is the staggered step of
//! [`crate::chain_coupling`] (the car, the chains, the car again), the start the coupled
//! equilibrium, and the energy balance counts the chains' energy and work.

use crate::body::Snapshot;
use crate::build::System;
use crate::cable_chain::CableChain;
use crate::chain_coupling::{coupled_equilibrium, settle_at};
use crate::config::ControllerKind;
use crate::controller::FixNoise;
use crate::controller::{Controller, EstimatorSettings, ServoGains};
use crate::dynamics::{mechanical_energy, Drive};
use crate::error::SuspensionError;
use crate::fusion::{Fusion, FusionSettings};
use crate::integrator::step;
use crate::metrics::Summary;
use crate::model::Model;
use crate::monitor::{Guard, RunMonitor};
use crate::motion::BaseMotion;
use crate::sensor::{encoder, BaseSensor, Imu, PoseSample, STANDARD_GRAVITY};
use crate::state::State;
use crate::statics::{equilibrium, Hold};
use crate::tracking::{Track, TrackingMetrics, SIDEREAL_RATE};
use crate::wind::{WindField, WindParams};
use nalgebra::{Isometry3, Vector3};

/// What to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    /// Controller.
    pub controller: ControllerKind,
    /// Simulated time, s.
    pub duration: f64,
    /// Seed of the wind and the sensor noise.
    pub seed: u64,
    /// Metrics are taken from this time on, s.
    pub settle: f64,
}

/// One row of the recorded time series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// Time, s.
    pub time: f64,
    /// Car position minus its design position, m.
    pub base_offset: [f64; 3],
    /// Car rotation from its design orientation (rotation vector), degrees.
    pub base_rotation_deg: [f64; 3],
    /// Ring-2 position minus its target, m.
    pub platform_error: [f64; 3],
    /// Ring-2 rotation from its target (rotation vector), degrees.
    pub platform_rotation_error_deg: [f64; 3],
    /// Actuator lengths, m.
    pub lengths: [f64; 6],
    /// Actuator forces, N.
    pub forces: [f64; 6],
    /// Smallest cable tension, N.
    pub min_tension: f64,
    /// Wind velocity, m/s.
    pub wind: [f64; 3],
}

/// The outcome of a run.
#[derive(Clone, Debug)]
pub struct Run {
    /// The summary.
    pub summary: Summary,
    /// The time series at the scenario's output rate.
    pub records: Vec<Record>,
}

/// Most wind samples a run may synthesize (24 bytes each).
pub const MAX_WIND_SAMPLES: f64 = 4e6;
/// Correlation time of the inertial biases' random walks in the fusion, s.
pub const FUSION_BIAS_TIME_S: f64 = 60.0;

/// Most time-series rows a run may record.
pub const MAX_RECORDS: f64 = 1e6;

/// Checks that a run of `duration` seconds stays within what it may allocate: the wind
/// samples, the measurements in flight across the latency, the recorded rows. The error
/// names the field that would make it too large.
pub fn check_run_size(sys: &System, duration: f64) -> Result<(), SuspensionError> {
    sys.scenario.check_run_size(duration)
}

/// The wind of a scenario for `duration` seconds from `seed` (see [`check_run_size`]
/// for the number of samples this allocates).
pub fn wind_field(sys: &System, duration: f64, seed: u64) -> WindField {
    let w = &sys.scenario.wind;
    if w.mean_speed == 0.0 {
        return WindField::calm();
    }
    let p = WindParams {
        mean_speed: w.mean_speed,
        direction_deg: w.direction_deg,
        spectrum: w.spectrum,
        turbulence_intensity: w.turbulence_intensity,
        length_scale: w.length_scale,
        lateral_ratio: w.lateral_ratio,
        vertical_ratio: w.vertical_ratio,
        harmonics: w.harmonics,
        max_frequency: w.max_frequency_hz,
        sample_interval: 0.25 / w.max_frequency_hz,
    };
    WindField::generate(&p, duration + 1.0, seed)
}

/// The prescribed car motion of a scenario, if it has one.
pub fn drive_of(sys: &System) -> Drive {
    match &sys.scenario.base_motion {
        None => Drive::Suspended,
        Some(b) => Drive::Prescribed(BaseMotion {
            center: sys.design.car,
            amplitude: Vector3::from(b.amplitude_m),
            rotation: Vector3::from(b.rotation_amplitude_deg).map(f64::to_radians),
            frequency: b.frequency_hz,
        }),
    }
}

fn angle_deg(a: &Isometry3<f64>, b: &Isometry3<f64>) -> ([f64; 3], [f64; 3], f64, f64) {
    let dp = b.translation.vector - a.translation.vector;
    let dr = (a.rotation.inverse() * b.rotation)
        .scaled_axis()
        .map(f64::to_degrees);
    ([dp.x, dp.y, dp.z], [dr.x, dr.y, dr.z], dp.norm(), dr.norm())
}

/// One control period of the car on moving cables ([`crate::chain_coupling`]): a
/// predictor step of the car with the chains' last end forces, the chains' steps to the
/// predicted attachment points, the car's step again with their new end forces.
#[allow(clippy::too_many_arguments)]
fn step_with_chains(
    mech: &mut Model,
    chains: &mut [CableChain],
    state: &State,
    t: f64,
    h: f64,
    act: &crate::dynamics::Actuation,
    wind: &WindField,
    drive: &Drive,
) -> Result<(State, crate::integrator::StepReport), SuspensionError> {
    let (pred, _) = step(mech, state, t, h, act, wind, drive)?;
    let ps = pred.car.snapshot();
    let wm = wind.velocity(t + 0.5 * h);
    for (i, (ch, pl)) in chains
        .iter_mut()
        .zip(mech.point_loads.iter_mut())
        .enumerate()
    {
        ch.step(h, &ps.point(&pl.attachment), &wm)
            .map_err(|e| SuspensionError::Diverged {
                time: t + h,
                why: format!("cable {}: {e}", i + 1),
            })?;
        pl.force = ch.end_force();
    }
    step(mech, state, t, h, act, wind, drive)
}

/// The winches of a tracked run: they set the cables' unstretched lengths each period and
/// keep the work they do on them.
struct WinchLog {
    start: Vec<f64>,
    travel: f64,
    speed: f64,
    work: f64,
    next_warm: f64,
}

impl WinchLog {
    fn new(mech: &Model) -> Self {
        WinchLog {
            start: mech.cables.iter().map(|c| c.unstretched).collect(),
            travel: 0.0,
            speed: 0.0,
            work: 0.0,
            next_warm: 0.0,
        }
    }

    /// Sets every cable's unstretched length for the period `[t, t + h]` (its value at
    /// the midpoint, held), adding the jump of the cables' energy at the car's snapshot
    /// `car` to the winches' work; the catenaries' warm starts follow the planned pose.
    fn drive(&mut self, track: &Track, mech: &mut Model, car: &Snapshot, t: f64, h: f64) {
        // At each waypoint the catenaries' warm starts move to the planned pose.
        let planned = (t >= self.next_warm).then(|| {
            self.next_warm = t + track.waypoint_interval();
            crate::body::BodyState::at_rest(&track.path.car(t)).snapshot()
        });
        for (i, c) in mech.cables.iter_mut().enumerate() {
            let (l, rate) = track.winch(i, t + 0.5 * h);
            let before = c.energy(car);
            c.unstretched = l;
            if let (Some(p), true) = (&planned, c.weight > 0.0) {
                c.warm = c.warm_start_at(p).or(c.warm);
            }
            if let (Some(a), Some(b)) = (before, c.energy(car)) {
                self.work += b - a;
            }
            self.travel = self.travel.max((l - self.start[i]).abs());
            self.speed = self.speed.max(rate.abs());
        }
    }

    fn metrics(&self, track: &Track, duration: f64) -> TrackingMetrics {
        let p = &track.path;
        let (a, b) = (p.target(0.0), p.target(duration));
        TrackingMetrics {
            sidereal_rate_rad_s: SIDEREAL_RATE,
            angle_deg: p.angle(duration).to_degrees(),
            target_distance_m: (b.translation.vector - a.translation.vector).norm(),
            target_speed_m_s: p.peak_speed(),
            max_winch_travel_m: self.travel,
            max_winch_speed_m_s: self.speed,
            winch_work_j: self.work,
        }
    }
}

/// Runs a scenario; `progress` is told the simulated fraction done now and then.
pub fn simulate(
    sys: &System,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Run, SuspensionError> {
    simulate_probe(sys, opts, &Probe::default(), progress, &mut |_, _| true)
}

/// How [`simulate_probe`] departs from a plain run, for the stability analysis
/// ([`crate::stability`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Probe {
    /// No wind and noise-free sensors (the filters keep their noise models).
    pub quiet: bool,
    /// Initial displacement of the car from its equilibrium along a fixed direction
    /// (all six coordinates excited), m (and rad).
    pub perturbation: f64,
    /// Extra delay of the actuation, control periods (the delay margin's test delay).
    pub actuation_delay: usize,
}

/// A run as [`simulate`] with the departures of `probe`; `observe` is told each period's
/// time and the size of the state's deviation from the start (car pose and receiver
/// error, m + rad) and stops the run by returning `false`.
pub fn simulate_probe(
    sys: &System,
    opts: &RunOptions,
    probe: &Probe,
    progress: &mut dyn FnMut(f64),
    observe: &mut dyn FnMut(f64, f64) -> bool,
) -> Result<Run, SuspensionError> {
    check_run_size(sys, opts.duration)?;
    let noise_scale = if probe.quiet { 0.0 } else { 1.0 };
    let scn = &sys.scenario;
    let model = &sys.model;
    let h = 1.0 / scn.control.rate_hz;
    let steps = (opts.duration / h).round().max(1.0) as usize;
    let wind = if probe.quiet {
        WindField::calm()
    } else {
        wind_field(sys, opts.duration, opts.seed)
    };
    let drive = drive_of(sys);
    let locked = opts.controller == ControllerKind::None;
    // A tracked source (the stability probe linearizes about the fixed design pose).
    let track = match &scn.tracking {
        Some(spec) if !probe.quiet && probe.perturbation == 0.0 => {
            Some(Track::new(sys, spec, opts.duration)?)
        }
        _ => None,
    };
    // The mechanics the integrator steps: the scenario's model, or with moving cables
    // the car's model whose point loads are the chains' end forces (allocated once).
    let chain_sys = sys.chains.as_ref();
    let mut chains: Vec<CableChain> = chain_sys.map(|c| c.chains.clone()).unwrap_or_default();
    let mut mech: Model = chain_sys.map_or_else(|| sys.model.clone(), |c| c.model.clone());
    if probe.quiet {
        // The loop is linearized about its operating state, in which the legs slide (0.1 to
        // 1 m/s against the friction's 0.01 m/s smoothing): the Coulomb force then has a
        // constant magnitude and no slope. About rest its smoothing's slope, F_c / 0.01 m/s,
        // would count as a damper that no moving leg has.
        if let Some(f) = &mut mech.friction {
            f.coulomb = 0.0;
        }
    }
    let mut state = match &drive {
        Drive::Suspended => {
            let hold = if locked {
                Hold::Locked(sys.nominal_lengths)
            } else {
                Hold::Ring2(sys.target)
            };
            let eq = match chain_sys {
                None => equilibrium(
                    model,
                    &sys.design.car,
                    &sys.design.platform,
                    &hold,
                    &wind.mean(),
                )?,
                Some(c) => {
                    let mut statics = c.statics.clone();
                    coupled_equilibrium(
                        &mut statics,
                        &mut chains,
                        &c.design.car,
                        &c.design.platform,
                        &hold,
                        &wind.mean(),
                    )?
                }
            };
            State {
                car: crate::body::BodyState::at_rest(&eq.car),
                platform: crate::body::BodyState::at_rest(&eq.platform),
                work: 0.0,
            }
        }
        Drive::Prescribed(m) => {
            if locked {
                return Err(SuspensionError::Layout {
                    field: "base_motion".into(),
                    why: "a prescribed car motion needs an active controller (not `none`)".into(),
                });
            }
            State {
                car: m.at(0.0).state,
                platform: crate::body::BodyState::at_rest(
                    &model.platform_pose_for_ring2(&sys.target),
                ),
                work: 0.0,
            }
        }
    };
    if let (Some(c), Drive::Prescribed(_)) = (chain_sys, &drive) {
        settle_at(&c.statics, &mut chains, &state.car.pose(), &wind.mean())?;
    }
    for (pl, ch) in mech.point_loads.iter_mut().zip(&chains) {
        pl.force = ch.end_force();
    }
    let sensor_spec = &scn.sensor;
    let mut sensor = BaseSensor::new(
        sensor_spec.rate_hz,
        sensor_spec.latency_s,
        sensor_spec.position_noise_m * noise_scale,
        sensor_spec.orientation_noise_deg.to_radians() * noise_scale,
        opts.seed,
    );
    let start = state.car.pose();
    if probe.perturbation != 0.0 {
        let d = probe.perturbation;
        state.car.position += Vector3::new(d, 0.7 * d, -0.5 * d);
        state.car.omega += Vector3::new(0.3 * d, -0.2 * d, 0.4 * d);
        state.car.velocity += Vector3::new(-0.4 * d, 0.6 * d, 0.2 * d);
    }
    if !chains.is_empty() {
        // The perturbed car takes its cables' ends along (their last segments stretch).
        let cs = state.car.snapshot();
        for (ch, pl) in chains.iter_mut().zip(&mech.point_loads) {
            ch.set_end(&cs.point(&pl.attachment));
        }
    }
    let car0 = state.car.pose();
    let past: Vec<PoseSample> = (0..=scn.control.prediction_window)
        .rev()
        .map(|k| PoseSample {
            time: -(k as f64) * sensor.period() - sensor_spec.latency_s,
            pose: car0,
        })
        .collect();
    let sig_p = sensor_spec.position_noise_m.max(1e-6);
    let sig_r = sensor_spec.orientation_noise_deg.to_radians().max(1e-8);
    let q = scn.control.kalman_jerk_psd;
    let settings = EstimatorSettings {
        window: scn.control.prediction_window,
        lead: scn.control.prediction_lead_s,
        jerk_psd: [q, q * (sig_r / sig_p).powi(2)],
        noise_var: [sig_p * sig_p, sig_r * sig_r],
    };
    let gains = ServoGains {
        kp: scn.actuator.kp,
        kd: scn.actuator.kd,
        max_force: scn.actuator.max_force,
    };
    let mut controller = Controller::new(
        opts.controller,
        gains,
        sys.design.leg_forces,
        sys.nominal_lengths,
        model.geometry.clone(),
        model.mount,
        sys.target,
        settings,
        &past,
    );
    controller = controller.with_actuator(crate::controller::ActuatorDynamics {
        bandwidth_hz: scn.actuator.bandwidth_hz,
        max_speed: scn.actuator.max_speed,
    });
    if let Some(tr) = &track {
        controller = controller.with_path(tr.path);
    }
    let mut imu = None;
    let mut tracker = None;
    if opts.controller == ControllerKind::Fused {
        let Some(spec) = &sensor_spec.imu else {
            return Err(SuspensionError::Layout {
                field: "sensor.imu".into(),
                why: "the `fused` controller needs an inertial unit ([sensor.imu])".into(),
            });
        };
        let mut quiet_spec = spec.clone();
        if probe.quiet {
            quiet_spec.gyro_arw_deg_per_sqrt_h = 0.0;
            quiet_spec.gyro_bias_deg_per_h = 0.0;
            quiet_spec.accel_vrw_m_per_s_per_sqrt_h = 0.0;
            quiet_spec.accel_bias_mg = 0.0;
        }
        let unit = Imu::new(&quiet_spec, h, opts.seed);
        let latest = [
            sensor_spec.latency_s,
            spec.latency_s + h,
            sensor_spec.tracker.as_ref().map_or(0.0, |t| t.latency_s),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        let slots = (latest / h).ceil() as usize + 8;
        let fs = FusionSettings {
            step: h,
            slots,
            gyro_arw: spec.gyro_arw_deg_per_sqrt_h.to_radians() / 60.0,
            gyro_bias: (spec.gyro_bias_deg_per_h.to_radians() / 3600.0).max(1e-9),
            accel_vrw: (spec.accel_vrw_m_per_s_per_sqrt_h / 60.0).max(1e-9),
            accel_bias: (spec.accel_bias_mg * 1e-3 * STANDARD_GRAVITY).max(1e-7),
            bias_time: FUSION_BIAS_TIME_S,
            gravity: model.gravity,
            prior: [sig_p, sig_r],
        };
        let tr = sensor_spec.tracker.as_ref();
        let noise = FixNoise {
            base: [sig_p, sig_r],
            tracker: tr.map_or([1.0, 1.0], |t| {
                [
                    t.position_noise_m.max(1e-6),
                    t.orientation_noise_deg.to_radians().max(1e-8),
                ]
            }),
        };
        let fusion = Fusion::new(fs, &car0, &state.car.velocity, 0.0);
        controller = controller
            .with_fusion(fusion, noise, h, slots)
            .with_load_feedforward(
                crate::controller::PlatformLoad {
                    mass: model.platform.mass,
                    com: -model.ring2.translation.vector,
                    gravity: model.gravity,
                },
                &sys.design.car,
            );
        imu = Some(unit);
        tracker = tr.map(|t| {
            BaseSensor::new(
                t.rate_hz,
                t.latency_s,
                t.position_noise_m * noise_scale,
                t.orientation_noise_deg.to_radians() * noise_scale,
                opts.seed,
            )
            .with_stream(3)
        });
    }
    if opts.controller == ControllerKind::Kalman {
        controller = controller.with_load_feedforward(
            crate::controller::PlatformLoad {
                mass: model.platform.mass,
                com: -model.ring2.translation.vector,
                gravity: model.gravity,
            },
            &sys.design.car,
        );
    }
    let out_every = ((scn.control.rate_hz / scn.simulation.output_rate_hz).round() as usize).max(1);
    let mut records = Vec::with_capacity(steps / out_every + 2);
    let energy_applies = matches!(drive, Drive::Suspended);
    let e0 = mechanical_energy(&mech, &state)
        .map(|(k, p)| k + p)
        .unwrap_or(0.0)
        + chains.iter().map(CableChain::energy).sum::<f64>();
    let mut monitor = RunMonitor::new(model.cables.len(), e0);
    let report_every = (steps / 100).max(1);
    let mut legs_acc = [crate::metrics::LegAccumulator::default(); 6];
    let mut workspace = crate::metrics::WorkspaceMonitor::new(&model.geometry);
    let mut delayed: std::collections::VecDeque<crate::dynamics::Actuation> =
        std::collections::VecDeque::with_capacity(probe.actuation_delay + 1);
    for _ in 0..probe.actuation_delay {
        delayed.push_back(if locked {
            crate::dynamics::Actuation::Locked(sys.nominal_lengths)
        } else {
            crate::dynamics::Actuation::Forces(sys.design.leg_forces)
        });
    }
    let guard = Guard {
        receivers: !locked,
        limits: model.geometry.limits().map(|l| (l.min, l.max)),
    };
    let mut winches = WinchLog::new(&mech);
    for k in 0..steps {
        let t = k as f64 * h;
        if let Some(tr) = &track {
            winches.drive(tr, &mut mech, &state.car.snapshot(), t, h);
        }
        let car_before = state.car.pose();
        sensor.sample(t, &car_before);
        while let Some(s) = sensor.deliver(t) {
            controller.measure(s);
        }
        if let Some(unit) = &mut imu {
            while let Some(s) = unit.deliver(t) {
                controller.measure_imu(&s);
            }
        }
        if let Some(tr) = &mut tracker {
            tr.sample(t, &model.ring2_pose(&state.platform.pose()));
            while let Some(s) = tr.deliver(t) {
                controller.measure_tracker(s);
            }
        }
        let lengths = model.leg_lengths(&state.car.snapshot(), &state.platform.snapshot());
        let enc_true = lengths;
        let enc = lengths.map(|l| encoder(l, sensor_spec.encoder_resolution_m));
        let mut act = controller.command(t, &enc, h);
        if probe.actuation_delay > 0 {
            delayed.push_back(act);
            act = delayed.pop_front().unwrap_or(act);
        }
        let (next, rep) = if chains.is_empty() {
            step(&mech, &state, t, h, &act, &wind, &drive)?
        } else {
            step_with_chains(&mut mech, &mut chains, &state, t, h, &act, &wind, &drive)?
        };
        if let Some(unit) = &mut imu {
            unit.sample(
                t,
                h,
                &car_before,
                &state.car.velocity,
                &next.car.pose(),
                &next.car.velocity,
                &model.gravity,
            );
        }
        state = next;
        let tn = t + h;
        let (cs, ps) = (state.car.snapshot(), state.platform.snapshot());
        monitor.drift = monitor.drift.max(rep.length_drift);
        let tmin = if chains.is_empty() {
            monitor.cables(&mech, &cs)
        } else {
            monitor.tensions(chains.iter().map(CableChain::min_tension))
        };
        let lengths_before = enc_true;
        let lengths = model.leg_lengths(&cs, &ps);
        monitor.legs(&lengths, &sys.nominal_lengths, &rep.leg_forces);
        for i in 0..6 {
            legs_acc[i].add(rep.leg_forces[i], (lengths[i] - lengths_before[i]) / h, h);
        }
        let ring2 = model.ring2_pose(&state.platform.pose());
        let (target, planned_car) = match &track {
            Some(tr) => (tr.path.target(tn), tr.path.car(tn)),
            None => (sys.target, sys.design.car),
        };
        let (bo, br, bp, bang) = angle_deg(&planned_car, &state.car.pose());
        let (po, pr, pp, pang) = angle_deg(&target, &ring2);
        if tn >= opts.settle - 1e-9 {
            monitor.motion((bp, bang), (pp, pang));
            let needed = (state.car.pose() * model.mount).inverse() * target;
            workspace.observe(&model.geometry, tn, &needed);
        }
        if energy_applies && ((k + 1) % scn.simulation.energy_every == 0 || k + 1 == steps) {
            if let Some((kin, pot)) = mechanical_energy(&mech, &state) {
                let (mut e, mut w) = (0.0, 0.0);
                for ch in &chains {
                    e += ch.energy();
                    w += ch.work_end() + ch.work_nc();
                }
                monitor.energy(kin, pot + e, state.work + w + winches.work);
            }
        }
        // A probe run exchanges micro-joules: its energy residual is rounding, not a check.
        let energy_relative = if tn > 1.0 && !probe.quiet {
            monitor.energy_drift()
        } else {
            0.0
        };
        guard.check(tn, (pp, pang), &lengths, energy_relative)?;
        let (_, _, sp, sang) = angle_deg(&start, &state.car.pose());
        if !observe(tn, sp + sang.to_radians() + pp + pang.to_radians()) {
            break;
        }
        if (k + 1) % out_every == 0 {
            let wv = wind.velocity(tn);
            records.push(Record {
                time: tn,
                base_offset: bo,
                base_rotation_deg: br,
                platform_error: po,
                platform_rotation_error_deg: pr,
                lengths,
                forces: rep.leg_forces,
                min_tension: tmin,
                wind: [wv.x, wv.y, wv.z],
            });
        }
        if (k + 1) % report_every == 0 {
            progress((k + 1) as f64 / steps as f64);
        }
    }
    let platform = monitor.platform();
    let leg_metrics: Vec<crate::metrics::LegMetrics> = if locked {
        Vec::new()
    } else {
        legs_acc.iter().map(|a| a.metrics()).collect()
    };
    let summary = Summary {
        controller: opts.controller.name().to_string(),
        duration_s: steps as f64 * h,
        base: monitor.base(),
        meets_spec: Summary::within_spec(&platform),
        platform,
        min_cable_tension_n: monitor.min_tension,
        slack_events: monitor.slack_events,
        max_leg_stroke_used_m: monitor.stroke,
        max_leg_force_n: monitor.max_force,
        force_saturation_steps: controller.saturated_steps(),
        speed_saturation_steps: controller.speed_limited_steps(),
        actuator_energy_j: leg_metrics.iter().map(|m| m.energy_j).sum(),
        sizing: crate::metrics::Sizing::of(&leg_metrics),
        legs: leg_metrics,
        workspace: workspace.metrics(),
        lowest_natural_frequency_hz: sys.lowest_frequency(),
        energy_drift_relative: energy_applies.then(|| monitor.energy_drift()),
        max_constraint_drift_m: monitor.drift,
        seed: opts.seed,
        step_s: h,
        tracking: track
            .as_ref()
            .map(|tr| winches.metrics(tr, steps as f64 * h)),
    };
    Ok(Run { summary, records })
}
