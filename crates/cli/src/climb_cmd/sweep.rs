//! `stewart climb sweep`: random palms of the envelope, climbed in parallel.

use super::scenario;
use crate::error::{CliError, CliResult};
use crate::output;
use crate::progress::{self, Count};
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;
use stewart_climb::structure::PalmRanges;
use stewart_climb::sweep::{sweep, SweepReport};

/// Arguments of `stewart climb sweep`.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Number of random trunks.
    #[arg(long, default_value_t = 100)]
    count: u64,
    /// Seed of the first trunk (trunk k uses seed first_seed + k for shape and noise).
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Scenario whose robot and climb settings are used (its structure is ignored).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Directory for summary.json and sweep.csv.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the report as one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

const FILES: [&str; 2] = ["summary.json", "sweep.csv"];

/// Runs the sweep.
pub fn run(a: &SweepArgs) -> CliResult {
    if a.count == 0 || a.count > 1_000_000 {
        return Err(CliError::input(format!(
            "--count = {} must be in 1..=1000000",
            a.count
        )));
    }
    let end = a
        .first_seed
        .checked_add(a.count)
        .ok_or_else(|| CliError::input(format!("--first-seed = {} is too large", a.first_seed)))?;
    let loaded = scenario::load(a.scenario.as_deref())?;
    let _lock = output::prepare_dir(a.out.as_deref(), &FILES)?;
    let pb = progress::bar(a.json, a.count, "sweep", Count::OutOf);
    let tick = || {
        if let Some(pb) = &pb {
            pb.inc(1);
        }
    };
    let report = sweep(
        a.first_seed..end,
        &loaded.robot,
        &loaded.config,
        &PalmRanges::envelope(),
        &tick,
    );
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let doc = report_json(&report, &loaded.name);
    if let Some(d) = &a.out {
        output::write_atomic(&d.join("sweep.csv"), csv(&report).as_bytes())?;
        output::write_json(&d.join("summary.json"), &doc)?;
    }
    if a.json {
        output::print(&output::json_string(&doc)?)?;
    } else {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "sweep of {} random palms (seeds {}..{}): {:.2} % reached the top",
            report.runs.len(),
            a.first_seed,
            end,
            100.0 * report.success_rate
        );
        let _ = writeln!(
            out,
            "  collisions {}, stroke violations {}, joint-range violations {}, FK failures {}, recoveries {} (in {} climbs)",
            report.collisions,
            report.stroke_violations,
            report.joint_limit_violations,
            report.fk_failures,
            report.recoveries,
            report.runs_with_recoveries
        );
        let _ = writeln!(
            out,
            "  worst: clearance {:.1} mm, centring error {:.2} mm (RMS {:.2} mm), condition number {:.2}, speed {:.3} m/min, joint angles {:.1} / {:.1} deg",
            report.worst_min_clearance_m * 1e3,
            report.worst_max_centering_error_m * 1e3,
            report.worst_rms_centering_error_m * 1e3,
            report.worst_condition_number,
            report.slowest_speed_m_per_min,
            report.worst_universal_joint_angle_deg,
            report.worst_spherical_joint_angle_deg
        );
        for r in &report.runs {
            let _ = match &r.outcome {
                Ok(s) if s.reached_top => Ok(()),
                Ok(s) => writeln!(out, "  seed {}: {}", r.seed, s.stop_reason.as_str()),
                Err(e) => writeln!(out, "  seed {}: {e}", r.seed),
            };
        }
        output::print(&out)?;
    }
    Ok(())
}

fn report_json(r: &SweepReport, scenario: &str) -> serde_json::Value {
    let failures: Vec<serde_json::Value> = r
        .runs
        .iter()
        .filter_map(|run| match &run.outcome {
            Ok(s) if s.reached_top => None,
            Ok(s) => Some(json!({"seed": run.seed, "stop_reason": s.stop_reason.as_str()})),
            Err(e) => Some(json!({"seed": run.seed, "error": e})),
        })
        .collect();
    json!({
        "scenario": scenario,
        "trunks": r.runs.len(),
        "reached_top": r.reached_top,
        "success_rate": r.success_rate,
        "collisions": r.collisions,
        "stroke_violations": r.stroke_violations,
        "fk_failures": r.fk_failures,
        "worst_min_clearance_m": r.worst_min_clearance_m,
        "worst_max_centering_error_m": r.worst_max_centering_error_m,
        "worst_rms_centering_error_m": r.worst_rms_centering_error_m,
        "worst_condition_number": r.worst_condition_number,
        "slowest_speed_m_per_min": r.slowest_speed_m_per_min,
        "joint_limit_violations": r.joint_limit_violations,
        "recoveries": r.recoveries,
        "runs_with_recoveries": r.runs_with_recoveries,
        "worst_universal_joint_angle_deg": r.worst_universal_joint_angle_deg,
        "worst_spherical_joint_angle_deg": r.worst_spherical_joint_angle_deg,
        "failures": failures,
    })
}

fn csv(r: &SweepReport) -> String {
    let mut s = String::from(
        "seed,height_m,diameter_m,lean_deg,sweep_amplitude_m,sweep_wavelength_m,min_bend_radius_m,narrowings,narrowing_depth,roughness_rms_m,",
    );
    s.push_str("reached_top,stop_reason,climbed_length_m,duration_s,max_centering_error_m,rms_centering_error_m,min_clearance_m,stroke_violations,fk_failures,max_universal_joint_angle_deg,max_spherical_joint_angle_deg,joint_limit_violations\n");
    for run in &r.runs {
        let p = &run.palm;
        let _ = write!(
            s,
            "{},{:.4},{:.4},{:.3},{:.4},{:.4},{:.3},{},{:.4},{:.5},",
            run.seed,
            p.height,
            p.diameter,
            p.lean_deg,
            p.sweep_amplitude,
            p.sweep_wavelength,
            p.min_bend_radius,
            p.narrowings,
            p.narrowing_depth,
            p.roughness_rms
        );
        match &run.outcome {
            Ok(x) => {
                let _ = writeln!(
                    s,
                    "{},{},{:.4},{:.1},{:.6},{:.6},{:.6},{},{},{:.3},{:.3},{}",
                    x.reached_top,
                    x.stop_reason.as_str(),
                    x.climbed_length_m,
                    x.duration_s,
                    x.max_centering_error_m,
                    x.rms_centering_error_m,
                    x.min_clearance_m,
                    x.stroke_violations,
                    x.fk_failures,
                    x.max_universal_joint_angle_deg,
                    x.max_spherical_joint_angle_deg,
                    x.joint_limit_violations
                );
            }
            Err(e) => {
                let _ = writeln!(s, "false,error: {},,,,,,,,,,", e.replace(',', ";"));
            }
        }
    }
    s
}
