//! `stewart suspension envelope`: the receivers' RMS errors against the mean wind speed and
//! the base sensor's latency, one run per pair, in parallel.

use super::{library_error, parse_controller, CliError, CliResult};
use crate::output;
use crate::plot::{draw_legend, labelled_line, linear_chart, plot_error, write_svg, Axes, Frame};
use crate::progress::{self, Count};
use plotters::prelude::*;
use rayon::prelude::*;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use stewart_suspension::build::build;
use stewart_suspension::metrics::{Summary, SPEC_ORIENTATION_DEG, SPEC_POSITION_M};
use stewart_suspension::sim::{simulate, RunOptions};
use stewart_suspension::SuspensionError;

/// Arguments of `stewart suspension envelope`.
#[derive(clap::Args, Debug)]
pub struct EnvelopeArgs {
    /// Scenario file (default: the built-in `fast-feed`).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Controller: none, pd, pd-predict, kalman or fused (default: the scenario's).
    #[arg(long)]
    controller: Option<String>,
    /// Mean wind speeds, m/s, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [5.0, 10.0, 15.0, 20.0, 25.0], allow_hyphen_values = true)]
    winds: Vec<f64>,
    /// Latencies of the base sensor (the total stations), s, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [0.195, 0.24, 0.295], allow_hyphen_values = true)]
    latencies: Vec<f64>,
    /// Simulated time of each run, s (default: the scenario's).
    #[arg(long, allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Seed of the wind and the sensor noise (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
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
    wind: f64,
    latency: f64,
    outcome: Result<Summary, String>,
}

fn check_list(name: &str, values: &[f64], lo: f64, hi: f64, unit: &str) -> CliResult {
    if values.is_empty() {
        return Err(CliError::input(format!(
            "--{name} needs at least one value"
        )));
    }
    for (k, &v) in values.iter().enumerate() {
        if !(v.is_finite() && v >= lo && v <= hi) {
            return Err(CliError::input(format!(
                "--{name}: item {} = {v} must be in [{lo}, {hi}] {unit}",
                k + 1
            )));
        }
    }
    Ok(())
}

/// Runs `stewart suspension envelope`.
pub fn run(a: &EnvelopeArgs) -> CliResult {
    check_list("winds", &a.winds, 0.5, 60.0, "m/s")?;
    check_list("latencies", &a.latencies, 0.0, 2.0, "s")?;
    let runs = a.winds.len() * a.latencies.len();
    if runs > MAX_RUNS {
        return Err(CliError::input(format!(
            "--winds × --latencies = {runs} runs, at most {MAX_RUNS}"
        )));
    }
    let loaded = super::load_scenario(a.scenario.as_deref(), a.duration)?;
    let seed = a.seed.unwrap_or(loaded.scenario.simulation.seed);
    let kind = match &a.controller {
        Some(n) => parse_controller(n)?,
        None => loaded.scenario.control.controller,
    };
    // Every pair is built and validated before any run starts.
    let mut systems = Vec::with_capacity(runs);
    for &latency in &a.latencies {
        for &wind in &a.winds {
            let mut s = loaded.scenario.clone();
            s.wind.mean_speed = wind;
            s.sensor.latency_s = latency;
            let sys = build(&s).map_err(|e| {
                library_error(
                    &format!("{} at wind {wind} m/s, latency {latency} s", loaded.origin),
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
    let cells: Vec<Cell> = systems
        .par_iter()
        .map(|(wind, latency, sys)| {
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
                wind: *wind,
                latency: *latency,
                outcome,
            }
        })
        .collect();
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let wall_s = t0.elapsed().as_secs_f64();
    let doc = report(&loaded.name, kind.name(), seed, duration, &cells, wall_s);
    if let Some(d) = &a.out {
        output::write_atomic(&d.join("envelope.csv"), csv(&cells).as_bytes())?;
        plot(&d.join("envelope.svg"), kind.name(), a, &cells)?;
        output::write_json(&d.join("summary.json"), &doc)?;
    }
    if a.json {
        output::print(&output::json_string(&doc)?)?;
    } else {
        output::print(&table(
            &loaded.name,
            kind.name(),
            duration,
            a,
            &cells,
            wall_s,
        ))?;
    }
    let failed: Vec<String> = cells
        .iter()
        .filter_map(|c| {
            c.outcome
                .as_ref()
                .err()
                .map(|e| format!("wind {} m/s, latency {} s: {e}", c.wind, c.latency))
        })
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::compute(format!(
            "{} of {runs} runs of {} did not complete ({})",
            failed.len(),
            kind.name(),
            failed.join("; ")
        )))
    }
}

fn report(
    scenario: &str,
    controller: &str,
    seed: u64,
    duration: f64,
    cells: &[Cell],
    wall_s: f64,
) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = cells
        .iter()
        .map(|c| match &c.outcome {
            Ok(s) => json!({
                "wind_m_per_s": c.wind,
                "latency_s": c.latency,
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
                "wind_m_per_s": c.wind,
                "latency_s": c.latency,
                "completed": false,
                "meets_spec": false,
                "diverged": e,
            }),
        })
        .collect();
    let ok: Vec<&Summary> = cells
        .iter()
        .filter_map(|c| c.outcome.as_ref().ok())
        .collect();
    // The strongest wind met at every latency tried.
    let winds_met = |w: f64| {
        cells
            .iter()
            .filter(|c| c.wind == w)
            .all(|c| c.outcome.as_ref().is_ok_and(|s| s.meets_spec))
    };
    let mut winds: Vec<f64> = cells.iter().map(|c| c.wind).collect();
    winds.sort_by(f64::total_cmp);
    winds.dedup();
    let max_wind_met = winds.iter().copied().take_while(|&w| winds_met(w)).last();
    json!({
        "scenario": scenario,
        "controller": controller,
        "seed": seed,
        "duration_s": duration,
        "runs": cells.len(),
        "completed": ok.len(),
        "meets_spec_everywhere": cells.iter().all(|c| c.outcome.as_ref().is_ok_and(|s| s.meets_spec)),
        "max_wind_meeting_spec_m_per_s": max_wind_met,
        "spec_position_m": SPEC_POSITION_M,
        "spec_orientation_deg": SPEC_ORIENTATION_DEG,
        "grid": rows,
        "wall_s": wall_s,
    })
}

fn table(
    scenario: &str,
    controller: &str,
    duration: f64,
    a: &EnvelopeArgs,
    cells: &[Cell],
    wall_s: f64,
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "receiver RMS error of {controller} on {scenario} ({duration} s per run, {} runs in {wall_s:.1} s; spec {} mm, {} deg)",
        cells.len(),
        SPEC_POSITION_M * 1e3,
        SPEC_ORIENTATION_DEG
    );
    let _ = write!(out, "{:>10}", "wind m/s");
    for l in &a.latencies {
        let _ = write!(out, " | {:>24}", format!("latency {l} s"));
    }
    out.push('\n');
    for &w in &a.winds {
        let _ = write!(out, "{w:>10}");
        for &l in &a.latencies {
            let c = cells.iter().find(|c| c.wind == w && c.latency == l);
            let text = match c.map(|c| &c.outcome) {
                Some(Ok(s)) => format!(
                    "{:.2} mm {:.4} deg{}",
                    s.platform.rms_position_error_m * 1e3,
                    s.platform.rms_orientation_error_deg,
                    if s.meets_spec { "" } else { " ✗" }
                ),
                Some(Err(_)) => "diverged".to_string(),
                None => String::new(),
            };
            let _ = write!(out, " | {text:>24}");
        }
        out.push('\n');
    }
    out
}

fn csv(cells: &[Cell]) -> String {
    let mut s = String::from(
        "wind_m_per_s,latency_s,completed,meets_spec,rms_position_error_m,rms_orientation_error_deg,base_peak_position_m,min_stroke_margin_m,peak_leg_force_n,peak_leg_power_w\n",
    );
    for c in cells {
        let _ = match &c.outcome {
            Ok(x) => writeln!(
                s,
                "{},{},true,{},{:.9},{:.7},{:.6},{:.6},{:.3},{:.3}",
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
            Err(_) => writeln!(s, "{},{},false,false,,,,,,", c.wind, c.latency),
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
const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// `envelope.svg`: RMS position and orientation error against the wind, one line per
/// latency, the specification dashed; runs that diverged as crosses on the top edge.
fn plot(path: &Path, controller: &str, a: &EnvelopeArgs, cells: &[Cell]) -> CliResult {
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
    write_svg(path, (1400, 560), |root| {
        let areas = root.split_evenly((1, 2));
        for (area, (title, ylabel, spec, get)) in areas.iter().zip(panels.iter()) {
            let hi = cells
                .iter()
                .filter_map(|c| c.outcome.as_ref().ok().map(get))
                .fold(*spec, f64::max)
                * 1.15;
            let title = format!("{controller}: {title} against the mean wind");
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
                labelled_line(&mut chart, points.clone(), color, format!("latency {l} s"))?;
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
