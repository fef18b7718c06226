//! The simulator's forces: the statics of [`crate::statics`] on the true poses, gathered
//! into the force log and the sizing table.

use super::truth::Sim;
use crate::report::{ForcePhase, ForceRow, LegSizing, Sizing};
use crate::rings::Ring;
use crate::statics::{clamp_load, fit_up, hold, Stance};
use nalgebra::Vector3;

/// Running force figures.
#[derive(Debug, Default)]
pub(super) struct ForceTally {
    legs: [LegSizing; 6],
    clamp_normal_max: f64,
    both_clamped_max: f64,
    /// Largest |force| of each leg along the move in progress.
    move_force: [f64; 6],
    /// Largest speed of each leg along the move in progress.
    move_speed: [f64; 6],
    /// The last setpoint: its time and lengths.
    last_setpoint: Option<(f64, [f64; 6])>,
}

impl ForceTally {
    fn leg_force(&mut self, f: &[f64; 6]) {
        for (i, &fi) in f.iter().enumerate() {
            let l = &mut self.legs[i];
            l.peak_force_n = l.peak_force_n.max(fi.abs());
            l.peak_tension_n = l.peak_tension_n.max(fi);
            l.peak_compression_n = l.peak_compression_n.max(-fi);
        }
    }

    /// A setpoint at `t` (after the previous one): the legs' speeds since it.
    pub(super) fn setpoint(&mut self, t: f64, lengths: &[f64; 6]) {
        if let Some((t0, l0)) = self.last_setpoint {
            let dt = t - t0;
            if dt > 0.0 {
                for i in 0..6 {
                    let v = (lengths[i] - l0[i]).abs() / dt;
                    self.move_speed[i] = self.move_speed[i].max(v);
                    let l = &mut self.legs[i];
                    l.peak_speed_m_per_s = l.peak_speed_m_per_s.max(v);
                }
            }
        }
        self.last_setpoint = Some((t, *lengths));
    }

    /// A move has settled: its power bound, and a fresh start for the next.
    pub(super) fn end_move(&mut self) {
        for i in 0..6 {
            let p = self.move_force[i] * self.move_speed[i];
            let l = &mut self.legs[i];
            l.peak_power_w = l.peak_power_w.max(p);
        }
        self.move_force = [0.0; 6];
        self.move_speed = [0.0; 6];
    }

    pub(super) fn sizing(&self, weight_n: f64, friction: f64) -> Sizing {
        Sizing {
            legs: self.legs,
            peak_clamp_normal_force_n: self.clamp_normal_max,
            peak_both_clamped_force_n: self.both_clamped_max,
            robot_weight_n: weight_n,
            clamp_friction: friction,
        }
    }
}

impl Sim<'_> {
    fn stance(&self) -> Stance<'_> {
        Stance {
            geometry: &self.robot.geometry,
            world: self.world,
        }
    }

    /// The structure's axis and radius at `ring`, and the ring's centre's offset from it.
    fn axis_at(&self, ring: Ring) -> (Vector3<f64>, f64, Vector3<f64>) {
        let c = self.world[ring.index()].translation.vector;
        let p = self.s.project(&c, self.hint[ring.index()]);
        (p.tangent, p.radius, c - p.foot)
    }

    /// The legs holding the free ring and the clamp holding the robot, `clamped` being the
    /// only clamped ring, at the present poses; counted in the tally. `None` at a pose the
    /// legs cannot hold (singular).
    pub(super) fn holding(&mut self, clamped: Ring) -> Option<([f64; 6], f64)> {
        let m = self.robot.mechanics;
        let st = self.stance();
        let f = hold(&st, &m, clamped)?;
        let (axis, radius, _) = self.axis_at(clamped);
        let n = clamp_load(&st, &m, clamped, &axis, radius).normal_force_n;
        let t = &mut self.force_tally;
        t.leg_force(&f);
        for (i, fi) in f.iter().enumerate() {
            t.move_force[i] = t.move_force[i].max(fi.abs());
        }
        t.clamp_normal_max = t.clamp_normal_max.max(n);
        Some((f, n))
    }

    /// The ring `ring` has just clamped while the other was clamped: the legs keep the load
    /// they held and take the fit-up of the clamp closing off the axis.
    pub(super) fn both_clamped(&mut self, ring: Ring) {
        let m = self.robot.mechanics;
        let st = self.stance();
        let Some(held) = hold(&st, &m, ring.other()) else {
            return;
        };
        // The structure at each ring, projected once: [ring 1, ring 2].
        let at = [Ring::One, Ring::Two].map(|r| self.axis_at(r));
        let offset = at[ring.index()].2;
        let radius = at.map(|(_, r, _)| r);
        let Some(df) = fit_up(&st, &m, ring, &offset, radius) else {
            return;
        };
        let legs: [f64; 6] = std::array::from_fn(|i| held[i] + df[i]);
        // Either clamp alone could be the one to hold next: the larger need.
        let need = [ring, ring.other()]
            .map(|c| {
                let (axis, radius, _) = at[c.index()];
                clamp_load(&st, &m, c, &axis, radius).normal_force_n
            })
            .into_iter()
            .fold(0.0, f64::max);
        let t = &mut self.force_tally;
        t.leg_force(&legs);
        let peak = legs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        t.both_clamped_max = t.both_clamped_max.max(peak);
        if self.cfg.record {
            self.force_rows.push(ForceRow {
                time: self.time,
                semicycle: self.semicycles,
                phase: ForcePhase::BothClamped(ring),
                legs,
                clamp_normal_n: need,
            });
        }
    }

    /// The force row at the end of a step of `moving`.
    pub(super) fn record_holding(&mut self, moving: Ring, semicycle: usize) {
        if let Some((legs, n)) = self.holding(moving.other()) {
            if self.cfg.record {
                self.force_rows.push(ForceRow {
                    time: self.time,
                    semicycle,
                    phase: ForcePhase::Holding(moving),
                    legs,
                    clamp_normal_n: n,
                });
            }
        }
    }
}
