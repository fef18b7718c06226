//! Helpers shared by the commands' SVG plots: the picture and its file, a linear chart with
//! its frame and axis names, labelled lines and the legend box.

use crate::error::{CliError, CliResult};
use crate::output;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// The font of every title, label and legend.
pub const FONT: &str = "sans-serif";

/// Six distinct line colours (one per leg, latency, ...), in a fixed order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// A drawing area of an SVG picture.
pub type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

/// A chart with linear axes on an SVG picture.
pub type LinearChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A plotting-backend error as a failed computation (exit code 1).
pub fn plot_error<E: std::fmt::Debug>(e: E) -> CliError {
    CliError::compute(format!("cannot draw plot: {e:?}"))
}

/// The range of `values` widened on both sides by `fraction` of its span (at least
/// `min_pad`); `(-1, 1)` when there is no finite value.
pub fn padded_range(values: impl Iterator<Item = f64>, fraction: f64, min_pad: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * fraction).max(min_pad);
    (lo - pad, hi + pad)
}

/// Draws an SVG picture of `size` pixels on white with `draw`, then writes it to `file`
/// (atomically, see [`output::write_atomic`]).
pub fn write_svg(
    file: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> CliResult,
) -> CliResult {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        draw(&root)?;
        root.present().map_err(plot_error)?;
    }
    output::write_atomic(file, svg.as_bytes())
}

/// The frame of a chart, in pixels: title font size, margin, and the room for the labels
/// below the x axis and left of the y axis.
pub struct Frame {
    /// Font size of the title.
    pub caption: u32,
    /// Margin around the chart.
    pub margin: u32,
    /// Height of the x-axis label area.
    pub x_labels: u32,
    /// Width of the y-axis label area.
    pub y_labels: u32,
}

/// What a linear chart shows: the axes' ranges and names.
pub struct Axes<'s> {
    /// Range of the x axis.
    pub x: Range<f64>,
    /// Range of the y axis.
    pub y: Range<f64>,
    /// Name of the x axis.
    pub x_desc: &'s str,
    /// Name of the y axis.
    pub y_desc: &'s str,
}

/// A chart with linear axes on `area`, titled `title`, its mesh and axis names drawn.
pub fn linear_chart<'a, 'b>(
    area: &'a Area<'b>,
    frame: &Frame,
    title: impl AsRef<str>,
    axes: Axes<'_>,
) -> CliResult<LinearChart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, frame.caption))
        .margin(frame.margin)
        .x_label_area_size(frame.x_labels)
        .y_label_area_size(frame.y_labels)
        .build_cartesian_2d(axes.x, axes.y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}

/// A legend entry's picture of a line drawn in `style`: a 20-pixel stroke.
pub fn line_glyph(style: impl Into<ShapeStyle>) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    let style = style.into();
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style)
}

/// Draws `points` joined by a line in `style`, named `label` in the legend.
pub fn labelled_line<'a, DB: DrawingBackend + 'a, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    points: impl IntoIterator<Item = CT::From>,
    style: impl Into<ShapeStyle>,
    label: impl Into<String>,
) -> CliResult
where
    CT: CoordTranslate,
    CT::From: Clone + 'static,
{
    let style = style.into();
    chart
        .draw_series(LineSeries::new(points, style))
        .map_err(plot_error)?
        .label(label)
        .legend(line_glyph(style));
    Ok(())
}

/// Draws the legend of `chart` at `position`: a translucent white box with a black border.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> CliResult {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_error)
}
