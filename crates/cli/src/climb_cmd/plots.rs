//! SVG plots of a climb: the structure and the rings' paths in three projections, the leg
//! lengths over time, the centring error and the clearance along the structure.

use crate::error::CliResult;
use crate::output;
use crate::plot::{padded_range, plot_error};
use plotters::prelude::*;
use std::path::Path;
use stewart_climb::rings::Ring;
use stewart_climb::structure::Structure;
use stewart_climb::{ClimbRun, Robot};

const FONT: &str = "sans-serif";
const RING1: RGBColor = RGBColor(31, 119, 180);
const RING2: RGBColor = RGBColor(214, 39, 40);
const TRUNK: RGBColor = RGBColor(140, 110, 80);
const LEGS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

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

/// `path.svg`: the structure's axis and outline with the centres of both rings after each
/// step, seen from the side (x–z), from the front (y–z) and from above (x–y), to scale.
pub fn path(file: &Path, s: &Structure, run: &ClimbRun) -> CliResult<()> {
    let n = ((s.length() / 0.05).ceil() as usize).clamp(2, 20_000);
    let axis: Vec<[f64; 4]> = (0..=n)
        .map(|k| {
            let u = s.param_at(s.length() * k as f64 / n as f64);
            let p = s.centerline().eval(u).p;
            [p.x, p.y, p.z, s.radius_profile().at(u)]
        })
        .collect();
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
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1500, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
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
            let mut chart = ChartBuilder::on(panel)
                .caption(name, (FONT, 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(56)
                .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc(xl)
                .y_desc(yl)
                .draw()
                .map_err(plot_error)?;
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
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], TRUNK.stroke_width(2))
                });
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
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(plot_error)?;
        }
    }
    output::write_atomic(file, svg.as_bytes())
}

/// `legs.svg`: the six actuator commands over time with the stroke limits: the whole climb,
/// and its first two minutes where the synchronized trapezoidal profiles can be seen.
pub fn legs(file: &Path, robot: &Robot, run: &ClimbRun) -> CliResult<()> {
    let t_end = run.commands.last().map(|r| r.time).unwrap_or(1.0).max(1e-3);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1400, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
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
        )?;
    }
    output::write_atomic(file, svg.as_bytes())
}

fn leg_panel(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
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
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 20))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_max, lo..hi)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("leg length (m)")
        .draw()
        .map_err(plot_error)?;
    for (i, color) in LEGS.iter().enumerate() {
        chart
            .draw_series(LineSeries::new(
                rows.iter().step_by(every).map(|r| (r.time, r.lengths[i])),
                color,
            ))
            .map_err(plot_error)?
            .label(format!("l{}", i + 1))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
    }
    if let Some(l) = limits {
        for (v, name) in [(l.min, "min length"), (l.max, "max length")] {
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, v), (t_max, v)],
                    8,
                    6,
                    BLACK.stroke_width(1),
                ))
                .map_err(plot_error)?
                .label(name)
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error)
}

/// `centering.svg`: after each step, the moving ring's distance from the true axis and the
/// smallest ring clearance along the step, against the ring's position along the structure.
pub fn centering(file: &Path, run: &ClimbRun) -> CliResult<()> {
    let at = |p: &stewart_climb::PoseRow| {
        if p.moving == Ring::One {
            p.ring1_s
        } else {
            p.ring2_s
        }
    };
    let (s_lo, s_hi) = range(run.poses.iter().map(at));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1400, 800)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (top, bottom) = root.split_vertically(400);
        let err_hi = run
            .poses
            .iter()
            .map(|p| p.centering_error * 1e3)
            .fold(1.0, f64::max)
            * 1.1;
        let mut chart = ChartBuilder::on(&top)
            .caption(
                "Centring error of the moving ring after each step",
                (FONT, 20),
            )
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(s_lo..s_hi, 0.0..err_hi)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("position along the structure (m)")
            .y_desc("distance from the true axis (mm)")
            .draw()
            .map_err(plot_error)?;
        for (ring, color, label) in [(Ring::One, RING1, "ring 1"), (Ring::Two, RING2, "ring 2")] {
            chart
                .draw_series(
                    run.poses
                        .iter()
                        .filter(|p| p.moving == ring)
                        .map(|p| Circle::new((at(p), p.centering_error * 1e3), 2, color.filled())),
                )
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        let (c_lo, c_hi) = range(run.poses.iter().map(|p| p.clearance * 1e3).chain([0.0]));
        let mut chart = ChartBuilder::on(&bottom)
            .caption(
                "Smallest clearance between the moving ring's inner face and the bark envelope",
                (FONT, 20),
            )
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(s_lo..s_hi, c_lo..c_hi)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("position along the structure (m)")
            .y_desc("clearance (mm)")
            .draw()
            .map_err(plot_error)?;
        for (ring, color, label) in [(Ring::One, RING1, "ring 1"), (Ring::Two, RING2, "ring 2")] {
            chart
                .draw_series(
                    run.poses
                        .iter()
                        .filter(|p| p.moving == ring)
                        .map(|p| Circle::new((at(p), p.clearance * 1e3), 2, color.filled())),
                )
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
        }
        chart
            .draw_series(DashedLineSeries::new(
                [(s_lo, 0.0), (s_hi, 0.0)],
                8,
                6,
                BLACK.stroke_width(1),
            ))
            .map_err(plot_error)?
            .label("contact")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
    }
    output::write_atomic(file, svg.as_bytes())
}
