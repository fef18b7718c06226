//! SVG plots of suspension runs: displacements over time, RMS bars, base-motion spectrum.

use crate::error::CliResult;
use crate::plot::{
    draw_legend, labelled_line, line_glyph, linear_chart, padded_range, plot_error, write_svg,
    Axes, Frame, LinearChart, FONT,
};
use plotters::prelude::*;
use std::path::Path;
use stewart_suspension::build::System;
use stewart_suspension::config::ControllerKind;
use stewart_suspension::metrics::{SPEC_ORIENTATION_DEG, SPEC_POSITION_M};
use stewart_suspension::sim::{Record, Run};
use stewart_suspension::spectrum::welch;

const AXES: [(&str, RGBColor); 3] = [
    ("x", RGBColor(31, 119, 180)),
    ("y", RGBColor(214, 39, 40)),
    ("z", RGBColor(44, 160, 44)),
];
/// The frame of the panels in `displacement.svg`.
const TIME_PANEL: Frame = Frame {
    caption: 18,
    margin: 12,
    x_labels: 36,
    y_labels: 64,
};

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    padded_range(values, 0.08, 1e-9)
}

/// The x, y and z components `value(record, k)` over time, one line each.
fn axis_lines<'a, 'b: 'a, 'r>(
    chart: &mut LinearChart<'a, 'b>,
    records: impl Iterator<Item = &'r Record> + Clone,
    value: impl Fn(&Record, usize) -> f64,
) -> CliResult {
    for (k, (name, color)) in AXES.iter().enumerate() {
        let points = records.clone().map(|r| (r.time, value(r, k)));
        labelled_line(chart, points, color, *name)?;
    }
    Ok(())
}

/// Car displacement and receiver position error over time, one row per controller.
pub fn displacement(path: &Path, runs: &[(ControllerKind, &Run)]) -> CliResult<()> {
    let rows = runs.len().max(1);
    write_svg(path, (1400, 320 * rows as u32), |root| {
        let panels = root.split_evenly((rows, 2));
        for (row, (kind, run)) in runs.iter().enumerate() {
            // Every sample for the ranges, at most ~3000 points per curve for the lines.
            let stride = (run.records.len() / 3000).max(1);
            let shown = run.records.iter().step_by(stride);
            let t_end = run.records.last().map(|r| r.time).unwrap_or(1.0);
            let (lo, hi) = range(run.records.iter().flat_map(|r| r.base_offset));
            let axes = Axes {
                x: 0.0..t_end,
                y: lo..hi,
                x_desc: "time (s)",
                y_desc: "displacement (m)",
            };
            let title = format!(
                "{}: cable car displacement from its design position",
                kind.name()
            );
            let mut chart = linear_chart(&panels[2 * row], &TIME_PANEL, title, axes)?;
            axis_lines(&mut chart, shown.clone(), |r, k| r.base_offset[k])?;
            draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
            let (lo, hi) = range(
                run.records
                    .iter()
                    .flat_map(|r| r.platform_error.map(|v| v * 1e3)),
            );
            let axes = Axes {
                x: 0.0..t_end,
                y: lo.min(-4.5)..hi.max(4.5),
                x_desc: "time (s)",
                y_desc: "error (mm)",
            };
            let title = format!("{}: receiver position error", kind.name());
            let mut chart = linear_chart(&panels[2 * row + 1], &TIME_PANEL, title, axes)?;
            axis_lines(&mut chart, shown, |r, k| r.platform_error[k] * 1e3)?;
            let spec = SPEC_POSITION_M * 1e3;
            for s in [spec, -spec] {
                chart
                    .draw_series(LineSeries::new(
                        vec![(0.0, s), (t_end, s)],
                        BLACK.mix(0.5).stroke_width(1),
                    ))
                    .map_err(plot_error)?;
            }
            draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        }
        Ok(())
    })
}

/// RMS of the car's motion and the receivers' error for each controller (log scale),
/// position and orientation side by side, with the specification.
pub fn rms_bars(path: &Path, runs: &[(ControllerKind, &Run)]) -> CliResult<()> {
    write_svg(path, (1300, 520), |root| {
        let panels = root.split_evenly((1, 2));
        let n = runs.len();
        let base = RGBColor(120, 120, 120);
        let recv = RGBColor(31, 119, 180);
        type Getter = fn(&Run) -> (f64, f64);
        let specs: [(&str, &str, f64, Getter); 2] = [
            (
                "RMS position: car motion and receiver error",
                "RMS (mm, log scale)",
                SPEC_POSITION_M * 1e3,
                |r| {
                    (
                        r.summary.base.rms_position_m * 1e3,
                        r.summary.platform.rms_position_error_m * 1e3,
                    )
                },
            ),
            (
                "RMS orientation: car motion and receiver error",
                "RMS (deg, log scale)",
                SPEC_ORIENTATION_DEG,
                |r| {
                    (
                        r.summary.base.rms_orientation_deg,
                        r.summary.platform.rms_orientation_error_deg,
                    )
                },
            ),
        ];
        for (panel, (title, ylabel, spec, get)) in panels.iter().zip(specs.iter()) {
            let values: Vec<(f64, f64)> = runs.iter().map(|(_, r)| get(r)).collect();
            let lo = values
                .iter()
                .flat_map(|v| [v.0, v.1])
                .filter(|v| *v > 0.0)
                .fold(*spec, f64::min)
                / 3.0;
            let hi = values.iter().flat_map(|v| [v.0, v.1]).fold(*spec, f64::max) * 3.0;
            let mut chart = ChartBuilder::on(panel)
                .caption(*title, (FONT, 18))
                .margin(14)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..n as f64, (lo..hi).log_scale())
                .map_err(plot_error)?;
            let names: Vec<&str> = runs.iter().map(|(k, _)| k.name()).collect();
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_labels(n * 2 + 1)
                .x_label_formatter(&|x| {
                    let i = x.floor() as usize;
                    if (x - x.floor() - 0.5).abs() < 0.01 && i < names.len() {
                        names[i].to_string()
                    } else {
                        String::new()
                    }
                })
                .x_desc("controller")
                .y_desc(*ylabel)
                .y_label_formatter(&|v| format!("{v}"))
                .draw()
                .map_err(plot_error)?;
            for (i, (b, r)) in values.iter().enumerate() {
                let x = i as f64;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x + 0.12, lo), (x + 0.48, b.max(lo))],
                        base.filled(),
                    )))
                    .map_err(plot_error)?;
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x + 0.52, lo), (x + 0.88, r.max(lo))],
                        recv.filled(),
                    )))
                    .map_err(plot_error)?;
            }
            labelled_line(
                &mut chart,
                vec![(0.0, *spec), (n as f64, *spec)],
                RED.stroke_width(2),
                "receiver specification",
            )?;
            // Empty bars, only for their legend entries.
            for (color, label) in [(base, "cable car"), (recv, "receivers (error)")] {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, lo), (0.0, lo)],
                        color.filled(),
                    )))
                    .map_err(plot_error)?
                    .label(label)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 20, y + 5)], color.filled())
                    });
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

/// Power spectral density of the car's displacement, with the natural frequencies.
pub fn spectrum(path: &Path, run: &Run, sys: &System) -> CliResult<()> {
    let recs = &run.records;
    let fs = if recs.len() > 1 {
        1.0 / (recs[1].time - recs[0].time)
    } else {
        1.0
    };
    let segment = 4096.min(recs.len().next_power_of_two() / 2).max(8);
    let curves: Vec<(Vec<f64>, Vec<f64>)> = (0..3)
        .map(|k| {
            let x: Vec<f64> = recs.iter().map(|r| r.base_offset[k]).collect();
            welch(&x, fs, segment, 1.0)
        })
        .collect();
    write_svg(path, (1000, 560), |root| {
        let positive = curves
            .iter()
            .flat_map(|c| c.1.iter().copied())
            .filter(|v| *v > 0.0);
        let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (lo, hi) = if lo.is_finite() && hi > 0.0 {
            ((lo.max(hi * 1e-9)) / 2.0, hi * 3.0)
        } else {
            (1e-9, 1.0)
        };
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Spectrum of the cable car's displacement, with the suspension modes",
                (FONT, 20),
            )
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(90)
            .build_cartesian_2d(0.0..1.0, (lo..hi).log_scale())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("frequency (Hz)")
            .y_desc("PSD (m²/Hz)")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(plot_error)?;
        for ((name, color), (f, p)) in AXES.iter().zip(&curves) {
            let points = f
                .iter()
                .zip(p.iter())
                .filter(|(_, v)| **v > 0.0)
                .map(|(a, b)| (*a, *b));
            labelled_line(&mut chart, points, color, format!("{name} displacement"))?;
        }
        // With moving cables, the cabin–cable modes (at least 5 % of the energy on the car).
        let freqs: Vec<f64> = match &sys.chains {
            None => sys.modes.frequencies.to_vec(),
            Some(c) => c
                .modes
                .frequencies
                .iter()
                .zip(&c.modes.cabin_share)
                .filter(|(_, s)| **s >= stewart_suspension::summary::CABIN_MODE_SHARE)
                .map(|(f, _)| *f)
                .collect(),
        };
        for (n, f) in freqs.iter().enumerate() {
            if *f < 1.0 {
                let style = BLACK.mix(0.45).stroke_width(1);
                let series = chart
                    .draw_series(LineSeries::new(vec![(*f, lo), (*f, hi)], style))
                    .map_err(plot_error)?;
                if n == 0 {
                    series
                        .label("natural frequencies (legs locked)")
                        .legend(line_glyph(style));
                }
            }
        }
        draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)
    })
}
