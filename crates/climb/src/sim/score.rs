//! The climb's figures: per-step records and the summary.

use super::truth::{index, Sim};
use crate::correction::CorrectionMethod;
use crate::protocol::{parse_correction, StepReport};
use crate::report::{ClimbRun, PoseRow, StopReason, Summary};
use crate::rings::{free_pose, Ring};
use nalgebra::{Isometry3, Vector3};
use stewart_kinematics::conditioning;

/// Running figures.
#[derive(Debug, Default)]
pub(super) struct Tally {
    pub(super) steps: usize,
    pub(super) centring_sum2: f64,
    pub(super) centring_max: f64,
    pub(super) clamp_centring_max: f64,
    pub(super) min_clearance: f64,
    pub(super) min_leg_clearance: f64,
    pub(super) max_tilt: f64,
    pub(super) max_condition: f64,
    pub(super) max_s: [f64; 2],
    pub(super) stroke_violations: usize,
    pub(super) max_universal: f64,
    pub(super) max_spherical: f64,
    pub(super) joint_limit_violations: usize,
    pub(super) singular: usize,
    pub(super) lost_echoes: usize,
    pub(super) fallbacks: usize,
    pub(super) recoveries: usize,
}

/// The truth of the step just executed, waiting for the controller's report.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pending {
    moving: Ring,
    centring: f64,
    pub(super) clearance: f64,
}

impl Sim<'_> {
    /// The truth's figures after a move of `moving` (its centring, tilt, positions).
    pub(super) fn after_move(&mut self, moving: Ring, clearance: f64) -> Pending {
        let mi = index(moving);
        let pr = self
            .s
            .project(&self.world[mi].translation.vector, self.hint[mi]);
        self.hint[mi] = pr.u;
        let centring = pr.distance;
        self.tally.centring_sum2 += centring * centring;
        self.tally.centring_max = self.tally.centring_max.max(centring);
        let axis = self.world[mi].rotation * Vector3::z();
        let tilt = axis.dot(&pr.tangent).clamp(-1.0, 1.0).acos();
        self.tally.max_tilt = self.tally.max_tilt.max(tilt);
        for r in [Ring::One, Ring::Two] {
            let s = self.arc(r);
            let m = &mut self.tally.max_s[index(r)];
            *m = m.max(s);
        }
        Pending {
            moving,
            centring,
            clearance,
        }
    }

    /// The controller's report of the step whose truth is `p`.
    pub(super) fn record_step(&mut self, p: Pending, report: &StepReport) {
        self.tally.steps += 1;
        self.tally.max_condition = self.tally.max_condition.max(report.condition);
        self.record_holding(p.moving, report.semicycle);
        if self.cfg.record {
            let moving = p.moving;
            let ci = index(moving.other());
            let estimate = report
                .estimate
                .to_isometry()
                .unwrap_or(Isometry3::identity());
            let est_world = self.world[ci] * free_pose(moving.other(), &estimate);
            let sensing = report.sensing;
            self.poses.push(PoseRow {
                time: self.time,
                semicycle: report.semicycle,
                step: report.step,
                moving,
                ring1: self.world[0],
                ring2: self.world[1],
                estimate: est_world,
                ring1_s: self.arc(Ring::One),
                ring2_s: self.arc(Ring::Two),
                centering_error: p.centring,
                clearance: p.clearance,
                commanded: report.commanded,
                delta: report.delta,
                correction: parse_correction(&report.correction).unwrap_or(CorrectionMethod::None),
                ranges: sensing.map_or([None; 6], |x| {
                    let (m, c) = (moving.index(), moving.other().index());
                    std::array::from_fn(|k| {
                        if k / 3 == m {
                            x.d[k % 3]
                        } else if k / 3 == c {
                            x.clamped_d[k % 3]
                        } else {
                            None
                        }
                    })
                }),
                deviation: sensing.map_or([f64::NAN; 2], |x| x.deviation),
                radius: sensing.and_then(|x| x.radius),
                phase: report
                    .phase
                    .as_deref()
                    .and_then(crate::controller::Phase::parse),
                encoders: sensing.and_then(|x| x.encoders),
                predicted: sensing
                    .and_then(|x| x.predicted)
                    .and_then(|p| p.to_isometry()),
                turn: sensing.and_then(|x| x.turn_rad),
                legs_condition: report.singularity.map_or(f64::NAN, |x| x.legs_condition),
                // The controller sends it when it is its test; otherwise the log computes
                // it at the planned pose (ring 2 in ring 1, from the predicted free ring).
                phi_q_condition: report
                    .singularity
                    .and_then(|x| x.phi_q_condition)
                    .or_else(|| {
                        let predicted = sensing?.predicted?.to_isometry()?;
                        let kinematic = crate::rings::kinematic_pose(moving.other(), &predicted);
                        let c =
                            crate::planner::phi_q_condition_at(self.phi_q.as_ref()?, &kinematic);
                        Some(c)
                    }),
                phi_q_det: report.singularity.and_then(|x| x.phi_q_det),
                recovery: report
                    .recovery
                    .as_deref()
                    .and_then(crate::planner::Recovery::parse_name),
            });
        }
    }

    pub(super) fn finish(mut self, reason: StopReason) -> ClimbRun {
        self.log(format!("stopped: {}", reason.as_str()));
        let t = &self.tally;
        let top = self.s.length() - self.cfg.top_margin;
        let highest = t.max_s[1].max(self.arc(Ring::Two));
        let reached_top = highest >= top - 1e-9;
        let max_up = highest - self.start_s[1];
        // The climb's own duration: the turn and the descent that may follow do not count.
        let climb_time = self.climb_time.unwrap_or(self.time);
        let cond_now = conditioning(&self.robot.geometry, &self.kinematic).condition_number;
        let summary = Summary {
            reached_top,
            structure_length_m: self.s.length(),
            climbed_length_m: max_up,
            cycles: self.semicycles / 2,
            semicycles: self.semicycles,
            duration_s: self.time,
            mean_speed_m_per_min: if climb_time > 0.0 {
                max_up / climb_time * 60.0
            } else {
                0.0
            },
            max_centering_error_m: t.centring_max,
            rms_centering_error_m: if t.steps > 0 {
                (t.centring_sum2 / t.steps as f64).sqrt()
            } else {
                0.0
            },
            min_clearance_m: t.min_clearance,
            stroke_violations: t.stroke_violations,
            singular_configurations: t.singular,
            recoveries: t.recoveries,
            fk_failures: self.fk_failures,
            max_condition_number: t.max_condition.max(cond_now),
            stop_reason: reason,
            steps: t.steps,
            min_leg_clearance_m: t.min_leg_clearance,
            max_tilt_deg: t.max_tilt.to_degrees(),
            max_clamp_centering_error_m: t.clamp_centring_max,
            lost_echoes: t.lost_echoes,
            correction_fallbacks: t.fallbacks,
            // Both rings have turned at least this far (the one that turned less).
            turned_deg: if self.turned[0].abs() <= self.turned[1].abs() {
                self.turned[0]
            } else {
                self.turned[1]
            }
            .to_degrees(),
            descended_length_m: if self.cfg.descend {
                (t.max_s[0] - self.arc(Ring::One)).max(0.0)
            } else {
                0.0
            },
            structure_min_bend_radius_m: self.s.min_bend_radius(),
            max_universal_joint_angle_deg: t.max_universal.to_degrees(),
            max_spherical_joint_angle_deg: t.max_spherical.to_degrees(),
            joint_limit_violations: t.joint_limit_violations,
            sizing: self.force_tally.sizing(
                self.robot.mechanics.total_kg()
                    * stewart_kinematics::statics::STANDARD_GRAVITY.norm(),
                self.robot.mechanics.clamp_friction,
            ),
        };
        ClimbRun {
            summary,
            commands: self.commands,
            poses: self.poses,
            forces: self.force_rows,
            events: self.events,
        }
    }
}
