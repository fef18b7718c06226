//! `stewart suspension envelope`: the receivers' RMS errors against the mean wind speed and
//! the base sensor's latency, one run per pair, in parallel.

use super::{parse_controller, CliError, CliResult};
use crate::output;
use crate::plot::{draw_legend, labelled_line, linear_chart, plot_error, write_svg, Axes, Frame};
use crate::progress::{self, Count};
use plotters::prelude::*;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use stewart_kinematics::fmt::number;
use stewart_kinematics::param::Param;
use stewart_suspension::build::{build, System};
use stewart_suspension::config::ControllerKind;
use stewart_suspension::metrics::{Summary, SPEC_ORIENTATION_DEG, SPEC_POSITION_M};
use stewart_suspension::params::{ENVELOPE_LATENCY, ENVELOPE_WIND};
use stewart_suspension::sim::{simulate, RunOptions};
use stewart_suspension::SuspensionError;

/// Arguments of `stewart suspension envelope`.
#[derive(clap::Args, Debug)]
pub struct EnvelopeArgs {
    /// Scenario file or built-in name (default: the built-in `fast-feed`).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Controllers, comma-separated, or `all`: none, pd, pd-predict, kalman, fused
    /// (default: the scenario's).
    #[arg(long, value_delimiter = ',')]
    controller: Vec<String>,
    /// Mean wind speeds, m/s, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [5.0, 10.0, 15.0, 20.0, 25.0], allow_hyphen_values = true)]
    winds: Vec<f64>,
    /// Latencies of the base sensor (the total stations), s, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.195, 0.24, 0.295], allow_hyphen_values = true)]
    latencies: Vec<f64>,
    /// Simulated time of each run, s (default: the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Seeds of the wind and the sensor noise, comma-separated: every cell is run once
    /// per seed (default: the scenario's).
    #[arg(long, value_delimiter = ',', alias = "seeds")]
    seed: Vec<u64>,
    /// Directory for summary.json, envelope.csv and envelope.svg.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the report as one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

const FILES: [&str; 3] = ["summary.json", "envelope.csv", "envelope.svg"];
/// Largest number of runs of one envelope.
const MAX_RUNS: usize = 400;

/// One run of the grid.
struct Cell {
    controller: ControllerKind,
    wind: f64,
    latency: f64,
    seed: u64,
    outcome: Result<Summary, String>,
}

impl Cell {
    fn meets_spec(&self) -> bool {
        self.outcome.as_ref().is_ok_and(|s| s.meets_spec)
    }
}

/// The controllers of `--controller` (`all`: every one), each once.
fn controllers(names: &[String], default: ControllerKind) -> CliResult<Vec<ControllerKind>> {
    if names.is_empty() {
        return Ok(vec![default]);
    }
    let mut out: Vec<ControllerKind> = Vec::new();
    for n in names {
        let add: Vec<ControllerKind> = if n == "all" {
            ControllerKind::ALL.to_vec()
        } else {
            vec![parse_controller(n)?]
        };
        for c in add {
            if !out.contains(&c) {
                out.push(c);
            }
        }
    }
    Ok(out)
}

fn check_list(values: &[f64], range: Param) -> CliResult {
    if values.is_empty() {
        return Err(CliError::input(format!(
            "{} needs at least one value",
            range.field
        )));
    }
    for (k, &v) in values.iter().enumerate() {
        range
            .check_as(&format!("{}: item {}", range.field, k + 1), v)
            .map_err(|e| CliError::input(e.to_string()))?;
    }
    Ok(())
}

/// Runs `stewart suspension envelope`.
pub fn run(a: &EnvelopeArgs) -> CliResult {
    check_list(&a.winds, ENVELOPE_WIND)?;
    check_list(&a.latencies, ENVELOPE_LATENCY)?;
    let loaded = super::load_scenario(a.scenario.as_deref(), a.duration)?;
    let kinds = controllers(&a.controller, loaded.scenario.control.controller)?;
    let mut seeds = a.seed.clone();
    if seeds.is_empty() {
        seeds.push(loaded.scenario.simulation.seed);
    }
    let mut seen = std::collections::HashSet::new();
    seeds.retain(|s| seen.insert(*s));
    let runs = a.winds.len() * a.latencies.len() * kinds.len() * seeds.len();
    if runs > MAX_RUNS {
        return Err(CliError::input(format!(
            "--winds × --latencies × --controller × --seed = {runs} runs, at most {MAX_RUNS}"
        )));
    }
    // Every pair is built and validated before any run starts.
    let mut systems = Vec::with_capacity(runs);
    for &latency in &a.latencies {
        for &wind in &a.winds {
            let mut s = loaded.scenario.clone();
            s.wind.mean_speed = wind;
            s.sensor.latency_s = latency;
            let sys = build(&s).map_err(|e| {
                loaded.error(
                    &format!(
                        "at wind {} m/s, latency {} s",
                        number(wind),
                        number(latency)
                    ),
                    e,
                )
            })?;
            systems.push((wind, latency, sys));
        }
    }
    let _lock = output::prepare_dir(a.out.as_deref(), &FILES)?;
    let pb = progress::bar(a.json, runs as u64, "envelope", Count::OutOf);
    let t0 = std::time::Instant::now();
    let duration = loaded.scenario.simulation.duration_s;
    let jobs: Vec<(ControllerKind, u64, &(f64, f64, System))> = kinds
        .iter()
        .flat_map(|&k| {
            let systems = &systems;
            seeds
                .iter()
                .flat_map(move |&seed| systems.iter().map(move |s| (k, seed, s)))
        })
        .collect();
    let cells: Vec<Cell> = jobs
        .par_iter()
        .map(|&(kind, seed, (wind, latency, sys))| {
            let opts = RunOptions {
                controller: kind,
                duration,
                seed,
                settle: 0.0,
            };
            let outcome = match simulate(sys, &opts, &mut |_| {}) {
                Ok(r) => Ok(r.summary),
                Err(e @ SuspensionError::Diverged { .. }) => Err(e.to_string()),
                Err(e) => Err(format!("failed: {e}")),
            };
            if let Some(pb) = &pb {
                pb.inc(1);
            }
            Cell {
                controller: kind,
                wind: *wind,
                latency: *latency,
                seed,
                outcome,
            }
        })
        .collect();
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let doc = report(&loaded.name, &kinds, &seeds, duration, &cells, wall_s);
    if let Some(d) = &a.out {
        output::write_atomic(&d.join("envelope.csv"), csv(&cells).as_bytes())?;
        plot(&d.join("envelope.svg"), &kinds, a, &cells)?;
        output::write_json(&d.join("summary.json"), &doc)?;
    }
    if a.json {
        output::print(&output::json_string(&doc)?)?;
    } else {
        output::print(&table(
            &loaded.name,
            &kinds,
            &seeds,
            duration,
            a,
            &cells,
            wall_s,
        ))?;
    }
    let failed: Vec<String> = cells
        .iter()
        .filter_map(|c| {
            c.outcome.as_ref().err().map(|e| {
                format!(
                    "{}, wind {} m/s, latency {} s, seed {}: {e}",
                    c.controller.name(),
                    c.wind,
                    c.latency,
                    c.seed
                )
            })
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::compute(format!(
            "{} of {runs} runs did not complete ({})",
            failed.len(),
            failed.join("; ")
        )))
    }
}

/// Sorted distinct values.
fn distinct(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Where one controller loses the specification: the strongest wind met at every latency
/// and seed (counting up from the lightest), the lightest wind at which some run fails,
/// and the same for the latency.
fn spec_limits(cells: &[&Cell]) -> serde_json::Value {
    let winds = distinct(cells.iter().map(|c| c.wind).collect());
    let latencies = distinct(cells.iter().map(|c| c.latency).collect());
    let all_met = |f: &dyn Fn(&Cell) -> bool| cells.iter().filter(|c| f(c)).all(|c| c.meets_spec());
    let max_wind = winds
        .iter()
        .copied()
        .take_while(|&w| all_met(&|c| c.wind == w))
        .last();
    let lost_wind = winds.iter().copied().find(|&w| !all_met(&|c| c.wind == w));
    let max_latency = latencies
        .iter()
        .copied()
        .take_while(|&l| all_met(&|c| c.latency == l))
        .last();
    let lost_latency = latencies
        .iter()
        .copied()
        .find(|&l| !all_met(&|c| c.latency == l));
    json!({
        "meets_spec_everywhere": cells.iter().all(|c| c.meets_spec()),
        "max_wind_meeting_spec_m_per_s": max_wind,
        "spec_lost_at_wind_m_per_s": lost_wind,
        "max_latency_meeting_spec_s": max_latency,
        "spec_lost_at_latency_s": lost_latency,
    })
}

/// The worst over the seeds of each (wind, latency) of one controller: `(wind, latency,
/// worst RMS position m, worst RMS orientation deg, runs completed, runs meeting the spec)`.
fn worst_over_seeds(cells: &[&Cell]) -> Vec<(f64, f64, f64, f64, usize, usize)> {
    let winds = distinct(cells.iter().map(|c| c.wind).collect());
    let latencies = distinct(cells.iter().map(|c| c.latency).collect());
    let mut out = Vec::new();
    for &w in &winds {
        for &l in &latencies {
            let these: Vec<&&Cell> = cells
                .iter()
                .filter(|c| c.wind == w && c.latency == l)
                .collect();
            let ok: Vec<&Summary> = these
                .iter()
                .filter_map(|c| c.outcome.as_ref().ok())
                .collect();
            let worst = |f: fn(&Summary) -> f64| ok.iter().map(|s| f(s)).fold(f64::NAN, f64::max);
            out.push((
                w,
                l,
                worst(|s| s.platform.rms_position_error_m),
                worst(|s| s.platform.rms_orientation_error_deg),
                ok.len(),
                these.iter().filter(|c| c.meets_spec()).count(),
            ));
        }
    }
    out
}

fn report(
    scenario: &str,
    kinds: &[ControllerKind],
    seeds: &[u64],
    duration: f64,
    cells: &[Cell],
    wall_s: f64,
) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = cells
        .iter()
        .map(|c| match &c.outcome {
            Ok(s) => json!({
                "controller": c.controller.name(),
                "wind_m_per_s": c.wind,
                "latency_s": c.latency,
                "seed": c.seed,
                "completed": true,
                "meets_spec": s.meets_spec,
                "rms_position_error_m": s.platform.rms_position_error_m,
                "rms_orientation_error_deg": s.platform.rms_orientation_error_deg,
                "peak_position_error_m": s.platform.peak_position_error_m,
                "base_rms_position_m": s.base.rms_position_m,
                "base_peak_position_m": s.base.peak_position_m,
                "base_peak_orientation_deg": s.base.peak_orientation_deg,
                "min_stroke_margin_m": s.workspace.min_stroke_margin_m,
                "workspace_inside": s.workspace.inside,
                "peak_leg_force_n": s.sizing.peak_leg_force_n,
                "peak_leg_speed_m_per_s": s.sizing.peak_leg_speed_m_per_s,
                "peak_leg_power_w": s.sizing.peak_leg_power_w,
                "min_cable_tension_n": s.min_cable_tension_n,
            }),
            Err(e) => json!({
                "controller": c.controller.name(),
                "wind_m_per_s": c.wind,
                "latency_s": c.latency,
                "seed": c.seed,
                "completed": false,
                "meets_spec": false,
                "diverged": e,
            }),
        })
        .collect();
    let by_controller: Vec<serde_json::Value> = kinds
        .iter()
        .map(|&k| {
            let mine: Vec<&Cell> = cells.iter().filter(|c| c.controller == k).collect();
            let mut v = spec_limits(&mine);
            let worst: Vec<serde_json::Value> = worst_over_seeds(&mine)
                .into_iter()
                .map(|(w, l, p, o, done, met)| {
                    json!({
                        "wind_m_per_s": w,
                        "latency_s": l,
                        "completed": done,
                        "meeting_spec": met,
                        "worst_rms_position_error_m": (done > 0).then_some(p),
                        "worst_rms_orientation_error_deg": (done > 0).then_some(o),
                    })
                })
                .collect();
            v["controller"] = json!(k.name());
            v["runs"] = json!(mine.len());
            v["completed"] = json!(mine.iter().filter(|c| c.outcome.is_ok()).count());
            v["worst_over_seeds"] = json!(worst);
            v
        })
        .collect();
    json!({
        "scenario": scenario,
        "controllers": kinds.iter().map(|k| k.name()).collect::<Vec<_>>(),
        "seeds": seeds,
        "duration_s": duration,
        "runs": cells.len(),
        "completed": cells.iter().filter(|c| c.outcome.is_ok()).count(),
        "meets_spec_everywhere": cells.iter().all(|c| c.meets_spec()),
        "spec_position_m": SPEC_POSITION_M,
        "spec_orientation_deg": SPEC_ORIENTATION_DEG,
        "by_controller": by_controller,
        "grid": rows,
        "wall_s": wall_s,
    })
}

fn table(
    scenario: &str,
    kinds: &[ControllerKind],
    seeds: &[u64],
    duration: f64,
    a: &EnvelopeArgs,
    cells: &[Cell],
    wall_s: f64,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "receivers' RMS error on {scenario} ({duration} s per run, {} runs in {wall_s:.1} s; spec {} mm, {} deg){}",
        cells.len(),
        SPEC_POSITION_M * 1e3,
        SPEC_ORIENTATION_DEG,
        if seeds.len() > 1 {
            format!("; worst of {} seeds per cell", seeds.len())
        } else {
            format!("; seed {}", seeds[0])
        }
    );
    for &k in kinds {
        let mine: Vec<&Cell> = cells.iter().filter(|c| c.controller == k).collect();
        let worst = worst_over_seeds(&mine);
        let limits = spec_limits(&mine);
        let _ = writeln!(
            out,
            "\n{}: {}",
            k.name(),
            match (
                limits["spec_lost_at_wind_m_per_s"].as_f64(),
                limits["spec_lost_at_latency_s"].as_f64()
            ) {
                (None, _) => "meets the spec in every run".to_string(),
                (Some(w), Some(l)) => format!("spec lost from {w} m/s and from {l} s latency"),
                (Some(w), None) => format!("spec lost from {w} m/s"),
            }
        );
        let _ = write!(out, "{:>10}", "wind m/s");
        for l in &a.latencies {
            let _ = write!(out, " | {:>24}", format!("latency {l} s"));
        }
        out.push('\n');
        for &w in &a.winds {
            let _ = write!(out, "{w:>10}");
            for &l in &a.latencies {
                let text = match worst.iter().find(|c| c.0 == w && c.1 == l) {
                    Some(&(_, _, p, o, done, met)) if done == seeds.len() => format!(
                        "{:.2} mm {:.4} deg{}",
                        p * 1e3,
                        o,
                        if met == done { "" } else { " ✗" }
                    ),
                    Some(&(_, _, _, _, done, _)) => {
                        format!("diverged {}/{}", seeds.len() - done, seeds.len())
                    }
                    None => String::new(),
                };
                let _ = write!(out, " | {text:>24}");
            }
            out.push('\n');
        }
    }
    out
}

fn csv(cells: &[Cell]) -> String {
    let mut s = String::from(
        "wind_m_per_s,latency_s,completed,meets_spec,rms_position_error_m,rms_orientation_error_deg,base_peak_position_m,min_stroke_margin_m,peak_leg_force_n,peak_leg_power_w,controller,seed\n",
    );
    for c in cells {
        let (k, seed) = (c.controller.name(), c.seed);
        let _ = match &c.outcome {
            Ok(x) => writeln!(
                s,
                "{},{},true,{},{:.9},{:.7},{:.6},{:.6},{:.3},{:.3},{k},{seed}",
                c.wind,
                c.latency,
                x.meets_spec,
                x.platform.rms_position_error_m,
                x.platform.rms_orientation_error_deg,
                x.base.peak_position_m,
                x.workspace.min_stroke_margin_m,
                x.sizing.peak_leg_force_n,
                x.sizing.peak_leg_power_w
            ),
            Err(_) => writeln!(s, "{},{},false,false,,,,,,,{k},{seed}", c.wind, c.latency),
        };
    }
    s
}

const PANEL: Frame = Frame {
    caption: 18,
    margin: 14,
    x_labels: 44,
    y_labels: 64,
};
const COLORS: [RGBColor; 6] = crate::plot::PALETTE;

/// `envelope.svg`: RMS position and orientation error against the wind, one line per
/// latency, the specification dashed; runs that diverged as crosses on the top edge.
fn plot(path: &Path, kinds: &[ControllerKind], a: &EnvelopeArgs, cells: &[Cell]) -> CliResult {
    let (w_lo, w_hi) = a
        .winds
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &w| {
            (l.min(w), h.max(w))
        });
    let (w_lo, w_hi) = if w_hi > w_lo {
        (w_lo - 0.05 * (w_hi - w_lo), w_hi + 0.05 * (w_hi - w_lo))
    } else {
        (w_lo - 1.0, w_hi + 1.0)
    };
    type Get = fn(&Summary) -> f64;
    let panels: [(&str, &str, f64, Get); 2] = [
        (
            "receivers' RMS position error",
            "RMS position error (mm)",
            SPEC_POSITION_M * 1e3,
            |s| s.platform.rms_position_error_m * 1e3,
        ),
        (
            "receivers' RMS orientation error",
            "RMS orientation error (deg)",
            SPEC_ORIENTATION_DEG,
            |s| s.platform.rms_orientation_error_deg,
        ),
    ];
    let several_seeds = cells.iter().any(|c| c.seed != cells[0].seed);
    write_svg(path, (1400, 560 * kinds.len() as u32), |root| {
        let areas = root.split_evenly((kinds.len(), 2));
        for (n, area) in areas.iter().enumerate() {
            let kind = kinds[n / 2];
            let (title, ylabel, spec, get) = &panels[n % 2];
            let cells: Vec<&Cell> = cells.iter().filter(|c| c.controller == kind).collect();
            let hi = cells
                .iter()
                .filter_map(|c| c.outcome.as_ref().ok().map(get))
                .fold(*spec, f64::max)
                * 1.15;
            let title = format!(
                "{}: {title} against the mean wind{}",
                kind.name(),
                if several_seeds {
                    " (line: worst seed)"
                } else {
                    ""
                }
            );
            let axes = Axes {
                x: w_lo..w_hi,
                y: 0.0..hi,
                x_desc: "mean wind speed (m/s)",
                y_desc: ylabel,
            };
            let mut chart = linear_chart(area, &PANEL, &title, axes)?;
            for (k, &l) in a.latencies.iter().enumerate() {
                let color = COLORS[k % COLORS.len()];
                let mut points: Vec<(f64, f64)> = cells
                    .iter()
                    .filter(|c| c.latency == l)
                    .filter_map(|c| c.outcome.as_ref().ok().map(|s| (c.wind, get(s))))
                    .collect();
                points.sort_by(|p, q| p.0.total_cmp(&q.0));
                // The line through the worst seed of each wind; every seed a dot.
                let mut line: Vec<(f64, f64)> = Vec::new();
                for p in &points {
                    match line.last_mut() {
                        Some(q) if q.0 == p.0 => q.1 = q.1.max(p.1),
                        _ => line.push(*p),
                    }
                }
                labelled_line(&mut chart, line, color, format!("latency {l} s"))?;
                chart
                    .draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))
                    .map_err(plot_error)?;
                chart
                    .draw_series(
                        cells
                            .iter()
                            .filter(|c| c.latency == l && c.outcome.is_err())
                            .map(|c| Cross::new((c.wind, hi * 0.97), 6, color.stroke_width(2))),
                    )
                    .map_err(plot_error)?;
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(w_lo, *spec), (w_hi, *spec)],
                    8,
                    6,
                    BLACK.stroke_width(1),
                ))
                .map_err(plot_error)?
                .label("specification")
                .legend(crate::plot::line_glyph(BLACK));
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    })
}
