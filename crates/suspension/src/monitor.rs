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
        let mut tmin = f64::INFINITY;
        for (c, taut) in model.cables.iter().zip(self.taut.iter_mut()) {
            let tension = c.state(car).map_or(0.0, |s| s.tension);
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
