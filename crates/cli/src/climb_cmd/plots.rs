//! SVG plots of a climb: the structure and the rings' paths in three projections, the leg
//! lengths over time, the centring error and the clearance along the structure, the leg and
//! clamp forces; the correction's sensed points and fitted circles (seed Fig. 4) and the
//! predicted frames (seed Fig. 6). The controller's phases (climb, turn, descend) are shaded
//! along the time and step axes and marked on the other plots.

use crate::error::CliResult;
use crate::plot::{
    draw_legend, labelled_line, line_glyph, linear_chart, padded_range, plot_error, write_svg,
    Area, Axes, Frame, LinearChart, FONT,
};
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;
use stewart_climb::controller::Phase;
use stewart_climb::correction::{sensed_point, CorrectionMethod};
use stewart_climb::rings::Ring;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbRun, PoseRow, Robot};

const RING1: RGBColor = RGBColor(31, 119, 180);
const RING2: RGBColor = RGBColor(214, 39, 40);
const TRUNK: RGBColor = RGBColor(140, 110, 80);
const LEGS: [RGBColor; 6] = crate::plot::PALETTE;

/// The frame of the projections in `path.svg`.
const VIEW: Frame = Frame {
    caption: 18,
    margin: 12,
    x_labels: 40,
    y_labels: 56,
};
/// The frame of the panels in `legs.svg`.
const LEG_PANEL: Frame = Frame {
    caption: 20,
    margin: 14,
    x_labels: 44,
    y_labels: 64,
};
/// The frame of the panels in `centering.svg`.
const STEP_PANEL: Frame = Frame {
    caption: 20,
    margin: 14,
    x_labels: 40,
    y_labels: 64,
};

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    padded_range(values, 0.06, 1e-6)
}

/// Equal-scale ranges for a projection: the larger extent sets both.
fn square(xs: (f64, f64), ys: (f64, f64), aspect: f64) -> ((f64, f64), (f64, f64)) {
    let (wx, wy) = (xs.1 - xs.0, ys.1 - ys.0);
    let w = wx.max(wy / aspect);
    let h = w * aspect;
    let (cx, cy) = (0.5 * (xs.0 + xs.1), 0.5 * (ys.0 + ys.1));
    ((cx - w / 2.0, cx + w / 2.0), (cy - h / 2.0, cy + h / 2.0))
}

/// The structure's axis points and radii `[x, y, z, r]`, every `spacing` metres of arc
/// length (between 2 and `max` intervals).
fn axis_samples(s: &Structure, spacing: f64, max: usize) -> Vec<[f64; 4]> {
    let n = ((s.length() / spacing).ceil() as usize).clamp(2, max);
    (0..=n)
        .map(|k| {
            let u = s.param_at(s.length() * k as f64 / n as f64);
            let p = s.centerline().eval(u).p;
            [p.x, p.y, p.z, s.radius_profile().at(u)]
        })
        .collect()
}

/// `path.svg`: the structure's axis and outline with the centres of both rings after each
/// step, seen from the side (x–z), from the front (y–z) and from above (x–y), to scale.
pub fn path(file: &Path, s: &Structure, run: &ClimbRun) -> CliResult<()> {
    let axis = axis_samples(s, 0.05, 20_000);
    let r1: Vec<[f64; 3]> = run
        .poses
        .iter()
        .map(|p| p.ring1.translation.vector.into())
        .collect();
    let r2: Vec<[f64; 3]> = run
        .poses
        .iter()
        .map(|p| p.ring2.translation.vector.into())
        .collect();
    write_svg(file, (1500, 900), |root| {
        let (title, body) = root.split_vertically(40);
        title
            .titled(
                "Structure and ring centres after each step (to scale)",
                (FONT, 22),
            )
            .map_err(plot_error)?;
        let panels = body.split_evenly((1, 3));
        let views = [
            (0, 2, "side view", "x (m)", "z (m)"),
            (1, 2, "front view", "y (m)", "z (m)"),
            (0, 1, "top view", "x (m)", "y (m)"),
        ];
        for (panel, (i, j, name, xl, yl)) in panels.iter().zip(views) {
            let xs = range(axis.iter().flat_map(|a| [a[i] - a[3], a[i] + a[3]]));
            let ys = range(axis.iter().flat_map(|a| [a[j] - a[3], a[j] + a[3]]));
            let aspect = if j == 2 { 2.2 } else { 1.0 };
            let (xs, ys) = square(xs, ys, aspect);
            let axes = Axes {
                x: xs.0..xs.1,
                y: ys.0..ys.1,
                x_desc: xl,
                y_desc: yl,
            };
            let mut chart = linear_chart(panel, &VIEW, name, axes)?;
            if j == 2 {
                // Outline: the axis offset by ± radius across the view.
                for side in [-1.0, 1.0] {
                    chart
                        .draw_series(LineSeries::new(
                            axis.iter().map(|a| (a[i] + side * a[3], a[j])),
                            TRUNK.stroke_width(1),
                        ))
                        .map_err(plot_error)?;
                }
            }
            chart
                .draw_series(LineSeries::new(
                    axis.iter().map(|a| (a[i], a[j])),
                    TRUNK.mix(0.6).stroke_width(2),
                ))
                .map_err(plot_error)?
                .label("structure axis")
                .legend(line_glyph(TRUNK.stroke_width(2)));
            chart
                .draw_series(
                    r1.iter()
                        .map(|p| Circle::new((p[i], p[j]), 4, RING1.stroke_width(1))),
                )
                .map_err(plot_error)?
                .label("ring 1")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, RING1.stroke_width(1)));
            chart
                .draw_series(
                    r2.iter()
                        .map(|p| Circle::new((p[i], p[j]), 2, RING2.filled())),
                )
                .map_err(plot_error)?
                .label("ring 2")
                .legend(|(x, y)| Circle::new((x + 10, y), 3, RING2.filled()));
            phase_marks(&mut chart, run, |p| {
                let v = p.moving_truth().translation.vector;
                (v[i], v[j])
            })?;
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    })
}

/// `legs.svg`: the six actuator commands over time with the stroke limits: the whole climb,
/// and its first two minutes where the synchronized trapezoidal profiles can be seen.
pub fn legs(file: &Path, robot: &Robot, run: &ClimbRun) -> CliResult<()> {
    let t_end = run.commands.last().map(|r| r.time).unwrap_or(1.0).max(1e-3);
    write_svg(file, (1400, 900), |root| {
        let (top, bottom) = root.split_vertically(450);
        leg_panel(
            &top,
            robot,
            run,
            t_end,
            "Actuator length commands, whole climb",
        )?;
        leg_panel(
            &bottom,
            robot,
            run,
            t_end.min(120.0),
            "First two minutes: synchronized trapezoidal profiles, clamp swaps as flat steps",
        )
    })
}

fn leg_panel(
    area: &Area<'_>,
    robot: &Robot,
    run: &ClimbRun,
    t_max: f64,
    title: &str,
) -> CliResult<()> {
    let rows: Vec<_> = run.commands.iter().filter(|r| r.time <= t_max).collect();
    let every = (rows.len() / 4000).max(1);
    let limits = robot.limits().ok();
    let (lo, hi) = match limits {
        Some(l) => range([l.min, l.max].into_iter()),
        None => range(rows.iter().flat_map(|r| r.lengths)),
    };
    let axes = Axes {
        x: 0.0..t_max,
        y: lo..hi,
        x_desc: "time (s)",
        y_desc: "leg length (m)",
    };
    let mut chart = linear_chart(area, &LEG_PANEL, title, axes)?;
    phase_bands(&mut chart, &time_spans(run), lo..hi)?;
    for (i, color) in LEGS.iter().enumerate() {
        labelled_line(
            &mut chart,
            rows.iter().step_by(every).map(|r| (r.time, r.lengths[i])),
            color,
            format!("l{}", i + 1),
        )?;
    }
    if let Some(l) = limits {
        for (v, name) in [(l.min, "min length"), (l.max, "max length")] {
            dashed_level(&mut chart, 0.0..t_max, v, name)?;
        }
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// A dashed black horizontal line at height `y` across `x`, named `label` in the legend.
fn dashed_level<'a, 'b: 'a>(
    chart: &mut LinearChart<'a, 'b>,
    x: Range<f64>,
    y: f64,
    label: &str,
) -> CliResult {
    chart
        .draw_series(DashedLineSeries::new(
            [(x.start, y), (x.end, y)],
            8,
            6,
            BLACK.stroke_width(1),
        ))
        .map_err(plot_error)?
        .label(label)
        // Two dashes, as the line is drawn.
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (8, 0)], BLACK)
                + PathElement::new(vec![(13, 0), (20, 0)], BLACK)
        });
    Ok(())
}

/// The moving ring's position after each step drawn as dots, one colour per ring, at
/// `point(pose)`.
fn ring_dots(
    chart: &mut LinearChart<'_, '_>,
    run: &ClimbRun,
    point: impl Fn(&PoseRow) -> (f64, f64),
) -> CliResult {
    for (ring, color, label) in [(Ring::One, RING1, "ring 1"), (Ring::Two, RING2, "ring 2")] {
        chart
            .draw_series(
                run.poses
                    .iter()
                    .filter(|p| p.moving == ring)
                    .map(|p| Circle::new(point(p), 2, color.filled())),
            )
            .map_err(plot_error)?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
    }
    Ok(())
}

/// `centering.svg`: after each step, the moving ring's distance from the true axis and the
/// smallest ring clearance along the step, against the ring's position along the structure.
pub fn centering(file: &Path, run: &ClimbRun) -> CliResult<()> {
    let at = |p: &PoseRow| {
        if p.moving == Ring::One {
            p.ring1_s
        } else {
            p.ring2_s
        }
    };
    let (s_lo, s_hi) = range(run.poses.iter().map(at));
    write_svg(file, (1400, 800), |root| {
        let (top, bottom) = root.split_vertically(400);
        let err_hi = run
            .poses
            .iter()
            .map(|p| p.centering_error * 1e3)
            .fold(1.0, f64::max)
            * 1.1;
        let axes = Axes {
            x: s_lo..s_hi,
            y: 0.0..err_hi,
            x_desc: "position along the structure (m)",
            y_desc: "distance from the true axis (mm)",
        };
        let title = "Centring error of the moving ring after each step";
        let mut chart = linear_chart(&top, &STEP_PANEL, title, axes)?;
        ring_dots(&mut chart, run, |p| (at(p), p.centering_error * 1e3))?;
        phase_marks(&mut chart, run, |p| (at(p), p.centering_error * 1e3))?;
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        let (c_lo, c_hi) = range(run.poses.iter().map(|p| p.clearance * 1e3).chain([0.0]));
        let axes = Axes {
            x: s_lo..s_hi,
            y: c_lo..c_hi,
            x_desc: "position along the structure (m)",
            y_desc: "clearance (mm)",
        };
        let title = "Smallest clearance between the moving ring's inner face and the bark envelope";
        let mut chart = linear_chart(&bottom, &STEP_PANEL, title, axes)?;
        ring_dots(&mut chart, run, |p| (at(p), p.clearance * 1e3))?;
        phase_marks(&mut chart, run, |p| (at(p), p.clearance * 1e3))?;
        dashed_level(&mut chart, s_lo..s_hi, 0.0, "contact")?;
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    })
}

/// `forces.svg`: the six leg forces holding the moving ring after each step (with the
/// forces while both rings were clamped as crosses), and the normal force the clamped
/// ring's pads need, against time.
pub fn forces(file: &Path, run: &ClimbRun) -> CliResult<()> {
    use stewart_climb::ForcePhase;
    let t_end = run.forces.last().map(|r| r.time).unwrap_or(1.0).max(1e-3);
    let holding: Vec<_> = run
        .forces
        .iter()
        .filter(|r| matches!(r.phase, ForcePhase::Holding(_)))
        .collect();
    let both: Vec<_> = run
        .forces
        .iter()
        .filter(|r| matches!(r.phase, ForcePhase::BothClamped(_)))
        .collect();
    let z = &run.summary.sizing;
    write_svg(file, (1400, 900), |root| {
        let (top, bottom) = root.split_vertically(500);
        let (lo, hi) = range(run.forces.iter().flat_map(|r| r.legs).chain([0.0]));
        let axes = Axes {
            x: 0.0..t_end,
            y: lo..hi,
            x_desc: "time (s)",
            y_desc: "leg force (N, tension > 0)",
        };
        let title =
            "Leg forces holding the moving ring after each step; crosses: both rings clamped";
        let mut chart = linear_chart(&top, &LEG_PANEL, title, axes)?;
        phase_bands(&mut chart, &time_spans(run), lo..hi)?;
        let every = (holding.len() / 4000).max(1);
        for (i, color) in LEGS.iter().enumerate() {
            labelled_line(
                &mut chart,
                holding.iter().step_by(every).map(|r| (r.time, r.legs[i])),
                color,
                format!("f{}", i + 1),
            )?;
            chart
                .draw_series(
                    both.iter()
                        .step_by(every)
                        .map(|r| Cross::new((r.time, r.legs[i]), 3, color.stroke_width(1))),
                )
                .map_err(plot_error)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        let level = z.robot_weight_n / z.clamp_friction;
        let (lo, hi) = range(
            holding
                .iter()
                .map(|r| r.clamp_normal_n)
                .chain([0.0, level * 1.05]),
        );
        let axes = Axes {
            x: 0.0..t_end,
            y: lo..hi,
            x_desc: "time (s)",
            y_desc: "clamp normal force (N)",
        };
        let title = format!(
            "Normal force the clamped ring's pads need (friction {}); peak {:.0} N",
            z.clamp_friction, z.peak_clamp_normal_force_n
        );
        let mut chart = linear_chart(&bottom, &STEP_PANEL, &title, axes)?;
        phase_bands(&mut chart, &time_spans(run), lo..hi)?;
        labelled_line(
            &mut chart,
            holding
                .iter()
                .step_by(every)
                .map(|r| (r.time, r.clamp_normal_n)),
            RING1,
            "needed",
        )?;
        dashed_level(&mut chart, 0.0..t_end, level, "weight / friction")?;
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    })
}

/// The phase bands' colours: climb, turn, descend.
fn phase_color(p: Phase) -> RGBColor {
    match p {
        Phase::Up => RGBColor(44, 160, 44),
        Phase::Turn => RGBColor(255, 127, 14),
        Phase::Down => RGBColor(148, 103, 189),
        Phase::Top => RGBColor(214, 39, 40),
    }
}

/// The controller's phases as spans `(from, to, phase)` of `key` (time or step number):
/// each span runs from the end of the previous phase's last step to the end of its own
/// last step (the first from `start`).
fn phase_spans(
    run: &ClimbRun,
    start: f64,
    key: impl Fn(usize, &PoseRow) -> f64,
) -> Vec<(f64, f64, Phase)> {
    let mut spans: Vec<(f64, f64, Phase)> = Vec::new();
    for (i, p) in run.poses.iter().enumerate() {
        let Some(phase) = p.phase else { continue };
        let at = key(i, p);
        match spans.last_mut() {
            Some(last) if last.2 == phase => last.1 = at,
            Some(last) => {
                let from = last.1;
                spans.push((from, at, phase));
            }
            None => spans.push((start, at, phase)),
        }
    }
    spans
}

/// Shades the phase spans across the chart's height, names each span at its top when
/// it is wide enough, and puts one legend entry per phase present.
fn phase_bands(
    chart: &mut LinearChart<'_, '_>,
    spans: &[(f64, f64, Phase)],
    y: Range<f64>,
) -> CliResult {
    // A run of one phase gets no bands: a band over the whole plot says nothing.
    if spans.iter().all(|s| s.2 == spans[0].2) {
        return Ok(());
    }
    let x = chart.x_range();
    let width = (x.end - x.start).max(1e-12);
    let mut named = [false; 4];
    for (i, &(a, b, phase)) in spans.iter().enumerate() {
        // The last phase lasts to the end of the run (the clamp swap after its last step).
        let b = if i + 1 == spans.len() { x.end } else { b };
        let (a, b) = (a.max(x.start), b.min(x.end));
        if b <= a {
            continue;
        }
        let color = phase_color(phase);
        let k = match phase {
            Phase::Up => 0,
            Phase::Turn => 1,
            Phase::Down => 2,
            Phase::Top => 3,
        };
        let band = chart
            .draw_series(std::iter::once(Rectangle::new(
                [(a, y.start), (b, y.end)],
                color.mix(0.12).filled(),
            )))
            .map_err(plot_error)?;
        if !named[k] {
            named[k] = true;
            band.label(format!("phase: {}", phase.as_str()))
                .legend(move |(px, py)| {
                    Rectangle::new([(px, py - 5), (px + 20, py + 5)], color.mix(0.35).filled())
                });
        }
        if (b - a) / width > 0.06 {
            chart
                .draw_series(std::iter::once(Text::new(
                    phase.as_str().to_string(),
                    (a + 0.01 * width, y.end - 0.01 * (y.end - y.start)),
                    (FONT, 13).into_font().color(&color.mix(0.9)),
                )))
                .map_err(plot_error)?;
        }
    }
    Ok(())
}

/// The phase spans of a run along time, s.
fn time_spans(run: &ClimbRun) -> Vec<(f64, f64, Phase)> {
    phase_spans(run, 0.0, |_, p| p.time)
}

/// The phase spans of a run along the step number (1-based).
fn step_spans(run: &ClimbRun) -> Vec<(f64, f64, Phase)> {
    phase_spans(run, 0.5, |i, _| i as f64 + 1.5)
}

/// Marks the steps of the turning and descending phases on a chart whose points are at
/// `point(pose)`: triangles for a turn, crosses for a descent, with legend entries.
fn phase_marks(
    chart: &mut LinearChart<'_, '_>,
    run: &ClimbRun,
    point: impl Fn(&PoseRow) -> (f64, f64),
) -> CliResult {
    for phase in [Phase::Turn, Phase::Down, Phase::Top] {
        let color = phase_color(phase);
        let pts: Vec<(f64, f64)> = run
            .poses
            .iter()
            .filter(|p| p.phase == Some(phase))
            .map(&point)
            .collect();
        if pts.is_empty() {
            continue;
        }
        let label = format!("phase: {}", phase.as_str());
        if phase == Phase::Turn {
            chart
                .draw_series(
                    pts.iter()
                        .map(|&q| TriangleMarker::new(q, 5, color.stroke_width(1))),
                )
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 5, color.stroke_width(1)));
        } else {
            chart
                .draw_series(pts.iter().map(|&q| Cross::new(q, 4, color.stroke_width(1))))
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| Cross::new((x + 10, y), 4, color.stroke_width(1)));
        }
    }
    Ok(())
}

/// The steps shown in `sensing.svg`: up to six three-point corrections spread over the run
/// (the first, the last and evenly between), the one with the largest deviation among them.
fn sensing_steps(run: &ClimbRun) -> Vec<usize> {
    let three: Vec<usize> = run
        .poses
        .iter()
        .enumerate()
        .filter(|(_, p)| p.correction == CorrectionMethod::ThreePoints)
        .map(|(i, _)| i)
        .collect();
    let pool = if three.is_empty() {
        (0..run.poses.len()).collect()
    } else {
        three
    };
    if pool.is_empty() {
        return Vec::new();
    }
    let n = pool.len().min(6);
    let mut pick: Vec<usize> = (0..n)
        .map(|k| pool[(k * (pool.len() - 1)) / (n - 1).max(1)])
        .collect();
    let largest = pool
        .iter()
        .copied()
        .max_by(|&a, &b| {
            let d = |i: usize| run.poses[i].deviation[0].hypot(run.poses[i].deviation[1]);
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(pool[0]);
    if !pick.contains(&largest) && n > 2 {
        pick[n / 2] = largest;
    }
    pick.sort_unstable();
    pick.dedup();
    pick
}

/// `sensing.svg`, in the spirit of the seed's Fig. 4: for several steps, the moving ring's
/// plane seen along its axis, to scale: the ring's opening, the three rangers and their
/// beams, the three sensed points, the circle fitted through them (seed eq. 5), the ring's
/// centre and the deviation `(Δx, Δy)` to the fitted centre (drawn ten times longer).
pub fn sensing(file: &Path, robot: &Robot, run: &ClimbRun) -> CliResult<()> {
    let picks = sensing_steps(run);
    let r = &robot.rangers;
    let half = 1e3 * r.mount_radius.max(robot.ring.inner_radius) * 1.12;
    write_svg(file, (1500, 1240), |root| {
        let (title, body) = root.split_vertically(44);
        title
            .titled(
                "Correction function (seed eq. 5): sensed points and fitted circle in the moving ring's plane",
                (FONT, 22),
            )
            .map_err(plot_error)?;
        let panels = body.split_evenly((2, 3));
        for (panel, &i) in panels.iter().zip(&picks) {
            let p = &run.poses[i];
            let mi = p.moving.index();
            let pts: Vec<(f64, f64)> = (0..3)
                .filter_map(|k| {
                    p.ranges[3 * mi + k].map(|d| {
                        let q = sensed_point(r, k, d);
                        (q.x * 1e3, q.y * 1e3)
                    })
                })
                .collect();
            let (dx, dy) = (p.deviation[0] * 1e3, p.deviation[1] * 1e3);
            let caption = format!(
                "ring {}, semicycle {}, step {} ({}): Δ = ({:.2}, {:.2}) mm, R = {}",
                p.moving.number(),
                p.semicycle,
                p.step,
                p.phase.map_or("?", |x| x.as_str()),
                dx,
                dy,
                p.radius
                    .map_or("?".to_string(), |v| format!("{:.1} mm", v * 1e3))
            );
            let frame = Frame {
                caption: 14,
                margin: 10,
                x_labels: 36,
                y_labels: 52,
            };
            // Equal axes: the x span from the plotting area's shape; room for the legend
            // below the ring.
            let (pw, ph) = panel.dim_in_pixel();
            let plot_w = f64::from(pw.saturating_sub(frame.y_labels + 2 * frame.margin).max(1));
            let plot_h = f64::from(
                ph.saturating_sub(frame.x_labels + 2 * frame.margin + frame.caption + 8)
                    .max(1),
            );
            let (y_lo, y_hi) = (-1.75 * half, 1.0 * half);
            let x_half = 0.5 * (y_hi - y_lo) * plot_w / plot_h;
            let axes = Axes {
                x: -x_half..x_half,
                y: y_lo..y_hi,
                x_desc: "x in the ring plane (mm)",
                y_desc: "y (mm)",
            };
            let mut chart = linear_chart(panel, &frame, caption, axes)?;
            let circle = |c: (f64, f64), rad: f64| {
                (0..=180).map(move |k| {
                    let a = std::f64::consts::TAU * k as f64 / 180.0;
                    (c.0 + rad * a.cos(), c.1 + rad * a.sin())
                })
            };
            chart
                .draw_series(LineSeries::new(
                    circle((0.0, 0.0), robot.ring.inner_radius * 1e3),
                    BLACK.mix(0.35).stroke_width(1),
                ))
                .map_err(plot_error)?
                .label("ring opening")
                .legend(line_glyph(BLACK.mix(0.35)));
            for k in 0..3 {
                let a = r.azimuths_deg[k].to_radians();
                let m = (
                    1e3 * r.mount_radius * a.cos(),
                    1e3 * r.mount_radius * a.sin(),
                );
                if let Some(q) = p.ranges[3 * mi + k].map(|d| {
                    let s = sensed_point(r, k, d);
                    (s.x * 1e3, s.y * 1e3)
                }) {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [m, q],
                            5,
                            4,
                            RING2.mix(0.6).stroke_width(1),
                        ))
                        .map_err(plot_error)?;
                }
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(m.0 - 8.0, m.1 - 8.0), (m.0 + 8.0, m.1 + 8.0)],
                        RING2.filled(),
                    )))
                    .map_err(plot_error)?;
            }
            if let Some(rad) = p.radius {
                chart
                    .draw_series(LineSeries::new(
                        circle((dx, dy), rad * 1e3),
                        TRUNK.stroke_width(2),
                    ))
                    .map_err(plot_error)?
                    .label("fitted circle (eq. 5)")
                    .legend(line_glyph(TRUNK.stroke_width(2)));
            }
            if p.radius.is_some() {
                chart
                    .draw_series(std::iter::once(Circle::new((dx, dy), 4, TRUNK.filled())))
                    .map_err(plot_error)?
                    .label("fitted centre (the structure's axis)")
                    .legend(|(x, y)| Circle::new((x + 10, y), 4, TRUNK.filled()));
            }
            chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 5, RING1.filled())))
                .map_err(plot_error)?
                .label("sensed points")
                .legend(|(x, y)| Circle::new((x + 10, y), 5, RING1.filled()));
            chart
                .draw_series(std::iter::once(Cross::new(
                    (0.0, 0.0),
                    6,
                    BLACK.stroke_width(2),
                )))
                .map_err(plot_error)?
                .label("ring centre")
                .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.0), (10.0 * dx, 10.0 * dy)],
                    RGBColor(214, 39, 40).stroke_width(3),
                ))
                .map_err(plot_error)?
                .label("deviation (Δx, Δy) ×10")
                .legend(line_glyph(RGBColor(214, 39, 40).stroke_width(3)));
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(-1.0, -1.0), (1.0, 1.0)],
                    RING2.filled(),
                )))
                .map_err(plot_error)?
                .label("rangers and beams")
                .legend(|(x, y)| Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], RING2.filled()));
            draw_legend(&mut chart, SeriesLabelPosition::LowerMiddle)?;
        }
        if picks.is_empty() {
            panels[0]
                .titled("no step recorded", (FONT, 18))
                .map_err(plot_error)?;
        }
        Ok(())
    })
}

/// `prediction.svg`, in the spirit of the seed's Fig. 6: ring 2's predicted frames (seed
/// eqs. 6–8: the centre, the approach axis `a` and the normal axis `n`, placed on the true
/// clamped ring) and the frames it reached, on the structure's side view (x–z, to scale):
/// the whole climb, and a window of about 1.2 m around its middle where each frame can be
/// seen; right, against the step number with the phases shaded, the lateral correction
/// `|(Δx, Δy)|` the prediction applied with the centring error left after the step, and the
/// estimate's error against the truth.
pub fn prediction(file: &Path, s: &Structure, run: &ClimbRun) -> CliResult<()> {
    use stewart_kinematics::Vector3;
    let axis = axis_samples(s, 0.02, 50_000);
    let ring2: Vec<&PoseRow> = run.poses.iter().filter(|p| p.moving == Ring::Two).collect();
    // Axis lengths: a shorter than a step's rise, n across the ring.
    let frame = |pose: &stewart_kinematics::Isometry3<f64>| {
        let c = pose.translation.vector;
        (
            c,
            pose.rotation * Vector3::z() * 0.035,
            pose.rotation * Vector3::x() * 0.07,
        )
    };
    let reached: Vec<_> = ring2.iter().map(|p| frame(p.moving_truth())).collect();
    let predicted: Vec<_> = ring2
        .iter()
        .filter_map(|p| p.predicted_world().map(|q| frame(&q)))
        .collect();
    let gap = ring2
        .iter()
        .filter_map(|p| {
            p.predicted_world()
                .map(|q| (q.translation.vector - p.moving_truth().translation.vector).norm())
        })
        .fold(0.0, f64::max);
    // The window: 1.2 m of height around the middle of ring 2's steps.
    let mid_z = ring2
        .get(ring2.len() / 2)
        .map_or(0.5 * s.length(), |p| p.moving_truth().translation.vector.z);
    write_svg(file, (1600, 1000), |root| {
        let (title, body) = root.split_vertically(40);
        title
            .titled(
                &format!(
                    "Prediction (seed eqs. 6-8): ring 2's predicted frames and the frames it reached (largest gap {:.1e} m)",
                    gap
                ),
                (FONT, 20),
            )
            .map_err(plot_error)?;
        let (whole, rest) = body.split_horizontally(330);
        let (zoom, right) = rest.split_horizontally(520);
        for (area, window, title) in [
            (&whole, None, "side view, whole climb"),
            (
                &zoom,
                Some((mid_z - 0.6, mid_z + 0.6)),
                "side view, 1.2 m window (to scale)",
            ),
        ] {
            let inside = |z: f64| window.is_none_or(|(lo, hi)| z >= lo && z <= hi);
            let pts: Vec<&[f64; 4]> = axis.iter().filter(|a| inside(a[2])).collect();
            let xs = range(pts.iter().flat_map(|a| [a[0] - a[3], a[0] + a[3]]));
            let zs = match window {
                Some(w) => w,
                None => range(pts.iter().map(|a| a[2])),
            };
            let aspect =
                (area.dim_in_pixel().1 as f64 - 60.0) / (area.dim_in_pixel().0 as f64 - 80.0);
            let (xs, zs) = square(xs, zs, aspect);
            let axes = Axes {
                x: xs.0..xs.1,
                y: zs.0..zs.1,
                x_desc: "x (m)",
                y_desc: "z (m)",
            };
            let mut chart = linear_chart(area, &VIEW, title, axes)?;
            let visible = |a: &&[f64; 4]| a[2] >= zs.0 && a[2] <= zs.1;
            for side in [-1.0, 1.0] {
                chart
                    .draw_series(LineSeries::new(
                        axis.iter()
                            .filter(visible)
                            .map(|a| (a[0] + side * a[3], a[2])),
                        TRUNK.stroke_width(1),
                    ))
                    .map_err(plot_error)?;
            }
            chart
                .draw_series(LineSeries::new(
                    axis.iter().filter(visible).map(|a| (a[0], a[2])),
                    TRUNK.mix(0.6).stroke_width(2),
                ))
                .map_err(plot_error)?
                .label("structure axis and outline")
                .legend(line_glyph(TRUNK.stroke_width(2)));
            let every = if window.is_some() {
                1
            } else {
                (ring2.len() / 60).max(1)
            };
            let shown = |set: &Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)>| {
                set.iter()
                    .step_by(every)
                    .filter(|(c, _, _)| c.z >= zs.0 && c.z <= zs.1)
                    .copied()
                    .collect::<Vec<_>>()
            };
            for (set, color, width, label) in [
                (
                    shown(&predicted),
                    RING2,
                    4,
                    "predicted (eqs. 6-8): centre, a and n axes",
                ),
                (shown(&reached), BLACK, 1, "reached after the step"),
            ] {
                chart
                    .draw_series(set.iter().map(|(c, _, n)| {
                        PathElement::new(
                            vec![(c.x, c.z), (c.x + n.x, c.z + n.z)],
                            color.mix(0.7).stroke_width(width.max(2) - 1),
                        )
                    }))
                    .map_err(plot_error)?;
                chart
                    .draw_series(set.iter().map(|(c, a, _)| {
                        PathElement::new(
                            vec![(c.x, c.z), (c.x + a.x, c.z + a.z)],
                            color.stroke_width(width),
                        )
                    }))
                    .map_err(plot_error)?
                    .label(label)
                    .legend(line_glyph(color.stroke_width(width)));
                chart
                    .draw_series(set.iter().map(|(c, _, _)| {
                        Circle::new((c.x, c.z), (width + 1) as i32, color.filled())
                    }))
                    .map_err(plot_error)?;
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        let (top, bottom) = right.split_vertically(480);
        let steps = run.poses.len().max(1) as f64;
        let spans = step_spans(run);
        let correction: Vec<(f64, f64, f64)> = run
            .poses
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let d = p.deviation[0].hypot(p.deviation[1]);
                let d = if d.is_finite() { d } else { 0.0 };
                (i as f64 + 1.0, d * 1e3, p.centering_error * 1e3)
            })
            .collect();
        let hi = correction.iter().map(|e| e.1.max(e.2)).fold(0.1, f64::max) * 1.15;
        let axes = Axes {
            x: 0.5..steps + 0.5,
            y: 0.0..hi,
            x_desc: "step",
            y_desc: "distance (mm)",
        };
        let mut chart = linear_chart(
            &top,
            &STEP_PANEL,
            "Lateral correction |(Δx, Δy)| in the prediction; centring error after the step",
            axes,
        )?;
        phase_bands(&mut chart, &spans, 0.0..hi)?;
        labelled_line(
            &mut chart,
            correction.iter().map(|e| (e.0, e.1)),
            RING2.mix(0.8),
            "|(Δx, Δy)| (eq. 5, used by eq. 6)",
        )?;
        labelled_line(
            &mut chart,
            correction.iter().map(|e| (e.0, e.2)),
            BLACK.mix(0.7),
            "distance from the true axis after the step",
        )?;
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        let est: Vec<(f64, f64, f64)> = run
            .poses
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let (m, deg) = p.estimate_error();
                (i as f64 + 1.0, m * 1e3, deg)
            })
            .collect();
        let hi = est.iter().map(|e| e.1.max(e.2)).fold(0.01, f64::max) * 1.15;
        let axes = Axes {
            x: 0.5..steps + 0.5,
            y: 0.0..hi,
            x_desc: "step",
            y_desc: "error (mm or degrees)",
        };
        let mut chart = linear_chart(
            &bottom,
            &STEP_PANEL,
            "Estimate (encoders and forward kinematics) against the truth",
            axes,
        )?;
        phase_bands(&mut chart, &spans, 0.0..hi)?;
        labelled_line(
            &mut chart,
            est.iter().map(|e| (e.0, e.1)),
            RING1,
            "centre error (mm)",
        )?;
        labelled_line(
            &mut chart,
            est.iter().map(|e| (e.0, e.2)),
            RGBColor(255, 127, 14),
            "axis angle error (degrees)",
        )?;
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}
