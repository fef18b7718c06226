//! Run metrics: RMS and peak motions of both platforms, cable and actuator extremes, and
//! the summary with the contract's keys.

use serde::Serialize;

/// Running RMS and peak of a non-negative magnitude.
///
/// ```
/// use stewart_suspension::metrics::RmsPeak;
/// let mut m = RmsPeak::default();
/// for x in [3.0, 4.0] { m.add(x); }
/// assert_eq!(m.peak(), 4.0);
/// assert!((m.rms() - 12.5f64.sqrt()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RmsPeak {
    sum_sq: f64,
    count: usize,
    peak: f64,
}

impl RmsPeak {
    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, x: f64) {
        self.sum_sq += x * x;
        self.count += 1;
        self.peak = self.peak.max(x.abs());
    }

    /// Root mean square (0 without samples).
    pub fn rms(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        }
    }

    /// Largest magnitude.
    pub fn peak(&self) -> f64 {
        self.peak
    }
}

/// Motion of the cable car relative to its still-air design pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BaseMetrics {
    /// RMS distance of the car's centre from its design position, m.
    pub rms_position_m: f64,
    /// RMS rotation angle from the design orientation, degrees.
    pub rms_orientation_deg: f64,
    /// Largest distance, m.
    pub peak_position_m: f64,
    /// Largest rotation angle, degrees.
    pub peak_orientation_deg: f64,
}

/// Error of the receivers (ring 2) relative to their target pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlatformMetrics {
    /// RMS position error, m.
    pub rms_position_error_m: f64,
    /// RMS orientation error angle, degrees.
    pub rms_orientation_error_deg: f64,
    /// Largest position error, m.
    pub peak_position_error_m: f64,
    /// Largest orientation error angle, degrees.
    pub peak_orientation_error_deg: f64,
}

/// What one actuator did over a run: force, speed, power and energy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LegMetrics {
    /// Largest force magnitude (servo, friction and end stop), N.
    pub peak_force_n: f64,
    /// RMS force, N.
    pub rms_force_n: f64,
    /// Largest extension speed, m/s.
    pub peak_speed_m_s: f64,
    /// RMS extension speed, m/s.
    pub rms_speed_m_s: f64,
    /// Largest mechanical power magnitude `|F v|`, W.
    pub peak_power_w: f64,
    /// RMS mechanical power, W.
    pub rms_power_w: f64,
    /// Energy the actuator delivered while driving (`∫ max(F v, 0) dt`; what it
    /// absorbs while braking is not counted back), J.
    pub energy_j: f64,
    /// Net work done on the structure, `∫ F v dt`, J.
    pub net_work_j: f64,
    /// Largest pushing force (the leg in compression, `F > 0` extends it), N.
    pub peak_push_n: f64,
    /// Largest pulling force (the leg in tension), N.
    pub peak_pull_n: f64,
}

/// Running accumulators of one actuator's [`LegMetrics`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LegAccumulator {
    force: RmsPeak,
    speed: RmsPeak,
    power: RmsPeak,
    energy: f64,
    net: f64,
    push: f64,
    pull: f64,
}

impl LegAccumulator {
    /// Adds one control period of length `dt` with force `f` and speed `v`.
    ///
    /// ```
    /// use stewart_suspension::metrics::LegAccumulator;
    /// let mut a = LegAccumulator::default();
    /// a.add(1000.0, 0.5, 0.1);
    /// a.add(1000.0, -0.5, 0.1);
    /// let m = a.metrics();
    /// assert_eq!((m.peak_power_w, m.energy_j, m.net_work_j), (500.0, 50.0, 0.0));
    /// ```
    #[inline]
    pub fn add(&mut self, f: f64, v: f64, dt: f64) {
        let p = f * v;
        self.force.add(f);
        self.speed.add(v);
        self.power.add(p);
        self.energy += p.max(0.0) * dt;
        self.net += p * dt;
        self.push = self.push.max(f);
        self.pull = self.pull.max(-f);
    }

    /// The metrics so far.
    pub fn metrics(&self) -> LegMetrics {
        LegMetrics {
            peak_force_n: self.force.peak(),
            rms_force_n: self.force.rms(),
            peak_speed_m_s: self.speed.peak(),
            rms_speed_m_s: self.speed.rms(),
            peak_power_w: self.power.peak(),
            rms_power_w: self.power.rms(),
            energy_j: self.energy,
            net_work_j: self.net,
            peak_push_n: self.push,
            peak_pull_n: self.pull,
        }
    }
}

/// How far the receiver poses that cancel the car's motion stay inside the Stewart
/// platform's workspace over a run ([`WorkspaceMonitor`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct WorkspaceMetrics {
    /// Control periods checked (after the settling time).
    pub samples: usize,
    /// Whether every needed pose was inside every limit.
    pub inside: bool,
    /// Smallest distance of a leg from its end of stroke, m (negative: beyond it).
    pub min_stroke_margin_m: f64,
    /// Smallest margin of the joints to their largest angle, degrees.
    pub min_joint_angle_margin_deg: f64,
    /// Largest dimensionless condition number of the needed poses.
    pub max_condition_number: f64,
    /// The limit nearest to binding at the worst pose (`stroke`, `joint_angle`,
    /// `interference`, `singularity`).
    pub binding: String,
    /// When the worst pose was needed, s.
    pub worst_time_s: f64,
}

/// Running check of the receiver poses needed to cancel the car's motion (ring 2 at its
/// target, seen from ring 1 on the moving car) against the Stewart platform's limits
/// ([`stewart_kinematics::workspace::margins`]): stroke, joint angles, leg interference
/// when the geometry gives a leg radius, and the singularity margin.
#[derive(Clone, Debug)]
pub struct WorkspaceMonitor {
    limits: stewart_kinematics::workspace::Limits,
    m: WorkspaceMetrics,
    worst_relative: f64,
}

impl WorkspaceMonitor {
    /// A monitor of the limits of `g` ([`stewart_kinematics::workspace::Limits::for_geometry`]).
    pub fn new(g: &stewart_kinematics::Geometry) -> Self {
        WorkspaceMonitor {
            limits: stewart_kinematics::workspace::Limits::for_geometry(g),
            m: WorkspaceMetrics {
                inside: true,
                min_stroke_margin_m: f64::INFINITY,
                min_joint_angle_margin_deg: f64::INFINITY,
                ..WorkspaceMetrics::default()
            },
            worst_relative: f64::INFINITY,
        }
    }

    /// Checks the pose `needed` of ring 2 in ring 1 at time `t`.
    ///
    /// ```
    /// use stewart_suspension::metrics::WorkspaceMonitor;
    /// use stewart_kinematics::builtin_cpr;
    /// let g = builtin_cpr();
    /// let mut w = WorkspaceMonitor::new(&g);
    /// w.observe(&g, 0.0, &g.home_pose());
    /// let m = w.metrics();
    /// assert!(m.inside && (m.min_stroke_margin_m - 0.2).abs() < 1e-9); // mid-stroke
    /// // 0.3 m higher every leg is 0.28 m longer: 0.08 m beyond the longest stroke.
    /// let high = nalgebra::Translation3::new(0.0, 0.0, 0.3) * g.home_pose();
    /// w.observe(&g, 1.0, &high);
    /// let m = w.metrics();
    /// assert!(!m.inside && m.min_stroke_margin_m < -0.05);
    /// assert_eq!((m.binding.as_str(), m.worst_time_s), ("stroke", 1.0));
    /// ```
    pub fn observe(
        &mut self,
        g: &stewart_kinematics::Geometry,
        t: f64,
        needed: &nalgebra::Isometry3<f64>,
    ) {
        use stewart_kinematics::workspace::{margins, Limit};
        let ms = margins(g, &self.limits, needed);
        let m = &mut self.m;
        m.samples += 1;
        m.inside &= ms.feasible();
        for e in &ms.entries {
            match e.limit {
                Limit::Stroke => m.min_stroke_margin_m = m.min_stroke_margin_m.min(e.margin),
                Limit::JointAngle => {
                    m.min_joint_angle_margin_deg =
                        m.min_joint_angle_margin_deg.min(e.margin.to_degrees())
                }
                Limit::Singularity => m.max_condition_number = m.max_condition_number.max(e.value),
                Limit::Interference => {}
            }
            if e.relative < self.worst_relative {
                self.worst_relative = e.relative;
                m.binding = e.limit.name().to_string();
                m.worst_time_s = t;
            }
        }
    }

    /// The figures so far.
    pub fn metrics(&self) -> WorkspaceMetrics {
        self.m.clone()
    }
}

/// One actuator's line of the sizing table (the keys of the climber's table).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct LegSizing {
    /// Actuator number, 1 to 6.
    pub leg: usize,
    /// Largest force magnitude, N.
    pub peak_force_n: f64,
    /// Largest pull, N.
    pub peak_tension_n: f64,
    /// Largest push, N.
    pub peak_compression_n: f64,
    /// Largest speed, m/s.
    pub peak_speed_m_per_s: f64,
    /// Largest mechanical power, W.
    pub peak_power_w: f64,
}

/// The actuator sizing table of a run: what each leg must deliver, in the format of the
/// climber's `sizing` table.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sizing {
    /// One line per actuator (empty when the legs are locked).
    pub legs: Vec<LegSizing>,
    /// Largest force of any leg, N.
    pub peak_leg_force_n: f64,
    /// Largest speed of any leg, m/s.
    pub peak_leg_speed_m_per_s: f64,
    /// Largest power of any leg, W.
    pub peak_leg_power_w: f64,
}

impl Sizing {
    /// The table of the per-actuator metrics `legs`.
    ///
    /// ```
    /// use stewart_suspension::metrics::{LegAccumulator, Sizing};
    /// let mut a = LegAccumulator::default();
    /// a.add(-2000.0, 0.5, 0.1);
    /// a.add(1500.0, -0.2, 0.1);
    /// let z = Sizing::of(&[a.metrics()]);
    /// assert_eq!((z.legs[0].peak_tension_n, z.legs[0].peak_compression_n), (2000.0, 1500.0));
    /// assert_eq!((z.peak_leg_force_n, z.peak_leg_power_w), (2000.0, 1000.0));
    /// ```
    pub fn of(legs: &[LegMetrics]) -> Sizing {
        let lines: Vec<LegSizing> = legs
            .iter()
            .enumerate()
            .map(|(i, l)| LegSizing {
                leg: i + 1,
                peak_force_n: l.peak_force_n,
                peak_tension_n: l.peak_pull_n,
                peak_compression_n: l.peak_push_n,
                peak_speed_m_per_s: l.peak_speed_m_s,
                peak_power_w: l.peak_power_w,
            })
            .collect();
        let max = |f: fn(&LegSizing) -> f64| lines.iter().map(f).fold(0.0, f64::max);
        Sizing {
            peak_leg_force_n: max(|l| l.peak_force_n),
            peak_leg_speed_m_per_s: max(|l| l.peak_speed_m_per_s),
            peak_leg_power_w: max(|l| l.peak_power_w),
            legs: lines,
        }
    }
}

/// Receiver accuracy required: RMS position error, m.
pub const SPEC_POSITION_M: f64 = 0.004;
/// Receiver accuracy required: RMS orientation error, degrees.
pub const SPEC_ORIENTATION_DEG: f64 = 0.1;

/// Everything a run reports (the contract's summary keys and a few more).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Controller name.
    pub controller: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Car motion.
    pub base: BaseMetrics,
    /// Receiver errors.
    pub platform: PlatformMetrics,
    /// RMS errors within 4 mm and 0.1°.
    pub meets_spec: bool,
    /// Smallest cable tension seen, N.
    pub min_cable_tension_n: f64,
    /// Times a cable went slack (tension reached zero).
    pub slack_events: usize,
    /// Largest actuator excursion from its nominal length, m.
    pub max_leg_stroke_used_m: f64,
    /// Largest actuator force magnitude, N.
    pub max_leg_force_n: f64,
    /// Control periods with a force at its limit.
    pub force_saturation_steps: usize,
    /// Control periods with an actuator held back by its torque–speed limit.
    pub speed_saturation_steps: usize,
    /// Per actuator: peak and RMS force, speed and power, energy (empty for `none`).
    pub legs: Vec<LegMetrics>,
    /// The actuator sizing table (peak force, push, pull, speed and power per leg).
    pub sizing: Sizing,
    /// The receiver poses needed to cancel the car's motion against the workspace.
    pub workspace: WorkspaceMetrics,
    /// Energy the six actuators delivered while driving, J.
    pub actuator_energy_j: f64,
    /// Lowest natural frequency of the suspension (legs locked), Hz.
    pub lowest_natural_frequency_hz: f64,
    /// Energy-balance residual `max |E − E₀ − W_nc|` relative to the largest energy
    /// exchanged (kinetic energy, `|E − E₀|` or `|W_nc|`); `None` for a prescribed car.
    pub energy_drift_relative: Option<f64>,
    /// Largest drift of the locked lengths per step before projection, m (0 unless locked).
    pub max_constraint_drift_m: f64,
    /// Seed of the wind and the sensor noise.
    pub seed: u64,
    /// Integration (and control) step, s.
    pub step_s: f64,
    /// What the track did, for a tracked source (`[tracking]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracking: Option<crate::tracking::TrackingMetrics>,
}

impl Summary {
    /// Whether the receiver errors meet the 4 mm / 0.1° RMS specification.
    pub fn within_spec(p: &PlatformMetrics) -> bool {
        p.rms_position_error_m <= SPEC_POSITION_M
            && p.rms_orientation_error_deg <= SPEC_ORIENTATION_DEG
    }
}
