//! Many random palms in parallel: the Monte Carlo test of the robot against the envelope.

use crate::config::ClimbConfig;
use crate::report::{StopReason, Summary};
use crate::robot::Robot;
use crate::sim::climb;
use crate::structure::{PalmParams, PalmRanges, Structure};
use rayon::prelude::*;

/// The outcome of one random trunk.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Seed of the trunk's shape and of the run's noise.
    pub seed: u64,
    /// The trunk's parameters.
    pub palm: PalmParams,
    /// The climb's figures, or why it could not start.
    pub outcome: Result<Summary, String>,
}

/// The figures of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepReport {
    /// Every run, in seed order.
    pub runs: Vec<SweepRun>,
    /// Runs that reached the top.
    pub reached_top: usize,
    /// `reached_top / runs`.
    pub success_rate: f64,
    /// Runs that ended in a collision.
    pub collisions: usize,
    /// Stroke violations over all runs.
    pub stroke_violations: usize,
    /// FK failures over all runs.
    pub fk_failures: usize,
    /// Smallest ring clearance over all runs, m.
    pub worst_min_clearance_m: f64,
    /// Largest centring error over all runs, m.
    pub worst_max_centering_error_m: f64,
    /// Largest per-run RMS centring error, m.
    pub worst_rms_centering_error_m: f64,
    /// Worst Jacobian condition number over all runs.
    pub worst_condition_number: f64,
    /// Slowest mean speed, m/min.
    pub slowest_speed_m_per_min: f64,
    /// Largest universal-joint angle over all runs, degrees.
    pub worst_universal_joint_angle_deg: f64,
    /// Largest spherical-joint angle over all runs, degrees.
    pub worst_spherical_joint_angle_deg: f64,
    /// Joint-range violations over all runs.
    pub joint_limit_violations: usize,
    /// Recovery steps over all runs ([`crate::planner::Recovery`]).
    pub recoveries: usize,
    /// Runs that needed at least one recovery step.
    pub runs_with_recoveries: usize,
}

/// Climbs one random palm per seed in `seeds` (shape from `ranges`, noise from the same
/// seed), in parallel; `progress` is called once per finished trunk (from any thread).
///
/// ```
/// use stewart_climb::{sweep::sweep, structure::PalmRanges, ClimbConfig, Robot};
/// let mut ranges = PalmRanges::envelope();
/// ranges.height = (2.0, 3.0);
/// let report = sweep(0..4, &Robot::builtin(), &ClimbConfig::default(), &ranges, &|| {});
/// assert_eq!(report.runs.len(), 4);
/// assert_eq!(report.success_rate, 1.0);
/// ```
pub fn sweep(
    seeds: std::ops::Range<u64>,
    robot: &Robot,
    cfg: &ClimbConfig,
    ranges: &PalmRanges,
    progress: &(dyn Fn() + Sync),
) -> SweepReport {
    let runs: Vec<SweepRun> = seeds
        .into_par_iter()
        .map(|seed| {
            let palm = PalmParams::random(ranges, seed);
            let run_cfg = ClimbConfig {
                seed,
                record: false,
                ..cfg.clone()
            };
            let outcome = Structure::palm(&palm)
                .and_then(|s| climb(&s, robot, &run_cfg))
                .map(|r| r.summary)
                .map_err(|e| e.to_string());
            progress();
            SweepRun {
                seed,
                palm,
                outcome,
            }
        })
        .collect();
    report(runs)
}

fn report(runs: Vec<SweepRun>) -> SweepReport {
    let ok: Vec<&Summary> = runs
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok())
        .collect();
    let reached_top = ok.iter().filter(|s| s.reached_top).count();
    let fold = |f: &dyn Fn(&Summary) -> f64, init: f64, pick: fn(f64, f64) -> f64| {
        ok.iter().map(|s| f(s)).fold(init, pick)
    };
    SweepReport {
        reached_top,
        success_rate: if runs.is_empty() {
            0.0
        } else {
            reached_top as f64 / runs.len() as f64
        },
        collisions: ok
            .iter()
            .filter(|s| s.stop_reason == StopReason::Collision)
            .count(),
        stroke_violations: ok.iter().map(|s| s.stroke_violations).sum(),
        fk_failures: ok.iter().map(|s| s.fk_failures).sum(),
        worst_min_clearance_m: fold(&|s| s.min_clearance_m, f64::INFINITY, f64::min),
        worst_max_centering_error_m: fold(&|s| s.max_centering_error_m, 0.0, f64::max),
        worst_rms_centering_error_m: fold(&|s| s.rms_centering_error_m, 0.0, f64::max),
        worst_condition_number: fold(&|s| s.max_condition_number, 0.0, f64::max),
        slowest_speed_m_per_min: fold(&|s| s.mean_speed_m_per_min, f64::INFINITY, f64::min),
        worst_universal_joint_angle_deg: fold(&|s| s.max_universal_joint_angle_deg, 0.0, f64::max),
        worst_spherical_joint_angle_deg: fold(&|s| s.max_spherical_joint_angle_deg, 0.0, f64::max),
        joint_limit_violations: ok.iter().map(|s| s.joint_limit_violations).sum(),
        recoveries: ok.iter().map(|s| s.recoveries).sum(),
        runs_with_recoveries: ok.iter().filter(|s| s.recoveries > 0).count(),
        runs,
    }
}
