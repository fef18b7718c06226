//! What a run watches step by step: the platforms' motions, the cables, the legs, the
//! constraint drift and the energy balance.

use crate::body::Snapshot;
use crate::metrics::{BaseMetrics, PlatformMetrics, RmsPeak};
use crate::model::Model;

/// Accumulators of a run (allocated once, before the loop).
#[derive(Clone, Debug)]
pub struct RunMonitor {
    base_position: RmsPeak,
    base_rotation: RmsPeak,
    platform_position: RmsPeak,
    platform_rotation: RmsPeak,
    taut: Vec<bool>,
    /// Smallest cable tension seen, N.
    pub min_tension: f64,
    /// Times a cable went slack.
    pub slack_events: usize,
    /// Largest actuator excursion from its nominal length, m.
    pub stroke: f64,
    /// Largest actuator force magnitude, N.
    pub max_force: f64,
    /// Largest locked-length drift before projection, m.
    pub drift: f64,
    initial_energy: f64,
    worst_residual: f64,
    energy_scale: f64,
}

impl RunMonitor {
    /// A monitor for `cables` cables, the mechanical energy being `initial_energy` at the
    /// start.
    pub fn new(cables: usize, initial_energy: f64) -> Self {
        RunMonitor {
            base_position: RmsPeak::default(),
            base_rotation: RmsPeak::default(),
            platform_position: RmsPeak::default(),
            platform_rotation: RmsPeak::default(),
            taut: vec![true; cables],
            min_tension: f64::INFINITY,
            slack_events: 0,
            stroke: 0.0,
            max_force: 0.0,
            drift: 0.0,
            initial_energy,
            worst_residual: 0.0,
            energy_scale: 0.0,
        }
    }

    /// Cable tensions at the car snapshot; returns the smallest, N.
    pub fn cables(&mut self, model: &Model, car: &Snapshot) -> f64 {
        self.tensions(
            model
                .cables
                .iter()
                .map(|c| c.state(car).map_or(0.0, |s| s.tension)),
        )
    }

    /// The cables' smallest tensions (one per cable, e.g. along a moving chain); returns
    /// the smallest, N.
    pub fn tensions(&mut self, tensions: impl Iterator<Item = f64>) -> f64 {
        let mut tmin = f64::INFINITY;
        for (tension, taut) in tensions.zip(self.taut.iter_mut()) {
            tmin = tmin.min(tension);
            let now_taut = tension > 0.0;
            if *taut && !now_taut {
                self.slack_events += 1;
            }
            *taut = now_taut;
        }
        self.min_tension = self.min_tension.min(tmin);
        tmin
    }

    /// Actuator lengths (against their nominal values) and forces.
    pub fn legs(&mut self, lengths: &[f64; 6], nominal: &[f64; 6], forces: &[f64; 6]) {
        for ((l, l0), f) in lengths.iter().zip(nominal).zip(forces) {
            self.stroke = self.stroke.max((l - l0).abs());
            self.max_force = self.max_force.max(f.abs());
        }
    }

    /// Distances (m) and angles (degrees) of the car from its design pose and of the
    /// receivers from their target.
    pub fn motion(&mut self, base: (f64, f64), platform: (f64, f64)) {
        self.base_position.add(base.0);
        self.base_rotation.add(base.1);
        self.platform_position.add(platform.0);
        self.platform_rotation.add(platform.1);
    }

    /// Kinetic and potential energy and the non-conservative work so far, J.
    pub fn energy(&mut self, kinetic: f64, potential: f64, work: f64) {
        let change = kinetic + potential - self.initial_energy;
        self.worst_residual = self.worst_residual.max((change - work).abs());
        self.energy_scale = self
            .energy_scale
            .max(kinetic)
            .max(change.abs())
            .max(work.abs());
    }

    /// `max |E − E₀ − W_nc|` relative to the largest energy exchanged.
    pub fn energy_drift(&self) -> f64 {
        if self.energy_scale > 0.0 {
            self.worst_residual / self.energy_scale
        } else {
            0.0
        }
    }

    /// The car's motion metrics.
    pub fn base(&self) -> BaseMetrics {
        BaseMetrics {
            rms_position_m: self.base_position.rms(),
            rms_orientation_deg: self.base_rotation.rms(),
            peak_position_m: self.base_position.peak(),
            peak_orientation_deg: self.base_rotation.peak(),
        }
    }

    /// The receivers' error metrics.
    pub fn platform(&self) -> PlatformMetrics {
        PlatformMetrics {
            rms_position_error_m: self.platform_position.rms(),
            rms_orientation_error_deg: self.platform_rotation.rms(),
            peak_position_error_m: self.platform_position.peak(),
            peak_orientation_error_deg: self.platform_rotation.peak(),
        }
    }
}

/// Receiver position error beyond which an active controller's run counts as diverged, m
/// (60 times the 4 mm specification; the free car moves the receivers by about 0.6 m).
pub const DIVERGED_RECEIVER_M: f64 = 0.25;
/// Receiver orientation error beyond which an active controller's run counts as
/// diverged, degrees.
pub const DIVERGED_RECEIVER_DEG: f64 = 5.0;
/// Penetration of a leg into its end stop beyond which a run counts as diverged, m.
pub const DIVERGED_END_STOP_M: f64 = 0.02;
/// Energy-balance residual, relative to the largest energy exchanged, beyond which a
/// run counts as diverged (a healthy run closes it to 1e-8).
pub const DIVERGED_ENERGY_RELATIVE: f64 = 1e-2;

/// The divergence guard: a run stops with [`SuspensionError::Diverged`](crate::SuspensionError::Diverged) (exit code 1 from
/// the command line) as soon as the receivers leave a bound no working controller comes
/// near, a leg drives into its end stop, the energy balance stops closing or the state
/// is no longer finite.
///
/// ```
/// use stewart_suspension::monitor::Guard;
/// let g = Guard { receivers: true, limits: Some((2.3, 4.1)) };
/// assert!(g.check(1.0, (0.001, 0.01), &[3.2; 6], 1e-9).is_ok());
/// let e = g.check(12.5, (0.3, 0.2), &[3.2; 6], 1e-9).unwrap_err();
/// assert!(e.to_string().contains("receiver position error 0.300 m"), "{e}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guard {
    /// Whether the receivers are held (an active controller): their error is bounded.
    pub receivers: bool,
    /// Stroke of the legs `(min, max)`, m.
    pub limits: Option<(f64, f64)>,
}

impl Guard {
    /// Checks one instant: receiver error `(m, degrees)`, leg lengths, energy residual
    /// (relative, see [`RunMonitor::energy_drift`]).
    pub fn check(
        &self,
        time: f64,
        receiver: (f64, f64),
        lengths: &[f64; 6],
        energy_relative: f64,
    ) -> Result<(), crate::SuspensionError> {
        let fail = |why: String| Err(crate::SuspensionError::Diverged { time, why });
        if !(receiver.0.is_finite() && receiver.1.is_finite())
            || lengths.iter().any(|l| !l.is_finite())
        {
            return fail("the state is no longer finite".into());
        }
        if self.receivers && receiver.0 > DIVERGED_RECEIVER_M {
            return fail(format!(
                "receiver position error {:.3} m beyond the {DIVERGED_RECEIVER_M} m divergence bound (the closed loop is unstable)",
                receiver.0
            ));
        }
        if self.receivers && receiver.1 > DIVERGED_RECEIVER_DEG {
            return fail(format!(
                "receiver orientation error {:.2}° beyond the {DIVERGED_RECEIVER_DEG}° divergence bound (the closed loop is unstable)",
                receiver.1
            ));
        }
        if let Some((lo, hi)) = self.limits {
            for (i, l) in lengths.iter().enumerate() {
                let over = (lo - l).max(l - hi);
                if over > DIVERGED_END_STOP_M {
                    return fail(format!(
                        "leg {} at {l:.3} m, {:.0} mm into its end stop (stroke {lo}–{hi} m)",
                        i + 1,
                        over * 1e3
                    ));
                }
            }
        }
        if energy_relative > DIVERGED_ENERGY_RELATIVE {
            return fail(format!(
                "energy balance off by {energy_relative:.2e} of the energy exchanged (bound {DIVERGED_ENERGY_RELATIVE:.0e})"
            ));
        }
        Ok(())
    }
}
