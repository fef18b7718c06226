//! `stewart climb envelope`: the range of trunk diameters the rings clamp, the smallest bend
//! radius and the largest lean the robot climbs, by bisection over generated trunks
//! ([`stewart_climb::envelope`]), against the design envelope.

use super::scenario;
use crate::error::{CliError, CliResult};
use crate::geometry_file::load_geometry;
use crate::output;
use crate::plot::{draw_legend, line_glyph, padded_range, plot_error, write_svg, Frame};
use crate::progress::{self, Count};
use plotters::prelude::*;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
use stewart_climb::envelope::{
    envelope, Bound, Envelope, EnvelopeOptions, Limit, Quantity, MAX_SEEDS,
};
use stewart_climb::Robot;

/// Arguments of `stewart climb envelope`.
#[derive(clap::Args, Debug)]
pub struct EnvelopeArgs {
    /// Geometry file (TOML) replacing the scenario robot's joints and actuator stroke; the
    /// ring opening, rangers, joint ranges and drive stay the scenario's.
    #[arg(long)]
    geometry: Option<PathBuf>,
    /// Scenario whose robot and climb settings are used (its structure is ignored);
    /// default: palm.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Seeds per trial: a trial passes only if the robot climbs with every seed.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// The first seed (the seeds are first_seed, first_seed + 1, ...).
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Directory for summary.json, envelope.csv and envelope.svg.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the envelope as one JSON document on stdout.
    #[arg(long)]
    json: bool,
}

const FILES: [&str; 3] = ["summary.json", "envelope.csv", "envelope.svg"];

/// Runs `stewart climb envelope`.
pub fn run(a: &EnvelopeArgs) -> CliResult {
    if a.seeds == 0 || a.seeds > MAX_SEEDS {
        return Err(CliError::input(format!(
            "--seeds = {} must be in 1..={MAX_SEEDS}",
            a.seeds
        )));
    }
    if a.first_seed.checked_add(a.seeds).is_none() {
        return Err(CliError::input(format!(
            "--first-seed = {} is too large",
            a.first_seed
        )));
    }
    let loaded = scenario::load(a.scenario.as_deref())?;
    let mut robot = loaded.robot.clone();
    if let Some(path) = &a.geometry {
        robot.geometry = load_geometry(Some(path))?;
        check_geometry(&robot, path, &loaded.name)?;
    }
    let options = EnvelopeOptions {
        seeds: a.seeds,
        first_seed: a.first_seed,
        ..EnvelopeOptions::default()
    };
    let _lock = output::prepare_dir(a.out.as_deref(), &FILES)?;
    let pb = progress::bar(a.json, options.max_climbs(), "envelope", Count::OutOf);
    let tick = || {
        if let Some(pb) = &pb {
            pb.inc(1);
        }
    };
    let start = Instant::now();
    let found = envelope(&robot, &loaded.config, &options, &tick).map_err(|e| loaded.error(e))?;
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(pb) = pb {
        pb.finish_and_clear();
    }
    let geometry = a.geometry.as_ref().map(|p| p.display().to_string());
    let doc = report_json(&found, &options, &loaded.name, geometry.as_deref(), wall_s);
    if let Some(d) = &a.out {
        output::write_atomic(&d.join("envelope.csv"), csv(&found).as_bytes())?;
        plot(&d.join("envelope.svg"), &found, &loaded.name)?;
        output::write_json(&d.join("summary.json"), &doc)?;
    }
    if a.json {
        output::print(&output::json_string(&doc)?)
    } else {
        output::print(&table(
            &found,
            &options,
            &loaded.name,
            geometry.as_deref(),
            wall_s,
        ))
    }
}

/// A `--geometry` must give a climber: an actuator stroke, and joints outside the ring body
/// (beyond the rangers' mount radius, itself outside the ring opening).
fn check_geometry(robot: &Robot, path: &Path, scenario: &str) -> CliResult {
    let file = path.display();
    if robot.geometry.limits().is_none() {
        return Err(CliError::input(format!(
            "--geometry {file}: has no actuator stroke ([actuators] min_length and max_length): a climber needs one"
        )));
    }
    let mount = robot.rangers.mount_radius;
    let rings = [
        ("a", robot.geometry.base()),
        ("b", robot.geometry.platform()),
    ];
    for (name, joints) in rings {
        for (i, p) in joints.iter().enumerate() {
            let r = p.xy().norm();
            if r <= mount {
                return Err(CliError::input(format!(
                    "--geometry {file}: joint {name}_{} lies {r:.4} m from the ring axis, inside the rangers' sensors.mount_radius = {} m of scenario {scenario}: the joints must stand outside the ring body",
                    i + 1,
                    stewart_kinematics::fmt::number(mount)
                )));
            }
        }
    }
    Ok(())
}

/// The value of a limit as reported: the bracket end with `≤` / `≥` when the limit lies
/// beyond it, nothing when the robot fails at the easy end.
fn shown(l: &Limit, unit: &str, digits: usize) -> String {
    let below = l.search.hard < l.search.easy;
    match (l.bound, l.passed) {
        (Bound::Found, Some(v)) => format!("{v:.digits$} {unit}"),
        (Bound::BeyondBracket, Some(v)) => {
            format!("{} {v:.digits$} {unit}", if below { "≤" } else { "≥" })
        }
        _ => format!("none (fails at {:.digits$} {unit})", l.search.easy),
    }
}

fn digits(q: Quantity) -> usize {
    match q {
        Quantity::DiameterMin | Quantity::DiameterMax => 3,
        Quantity::MinBendRadius => 2,
        Quantity::MaxLean => 1,
    }
}

/// The reason code of a binding explanation (`installation: cannot ...` → `installation`).
fn code(binding: &str) -> &str {
    binding.split(": ").next().unwrap_or(binding)
}

fn table(
    e: &Envelope,
    o: &EnvelopeOptions,
    scenario: &str,
    geometry: Option<&str>,
    wall_s: f64,
) -> String {
    let mut out = String::new();
    let robot = geometry.map_or(String::new(), |g| format!(" with the geometry of {g}"));
    let _ = writeln!(
        out,
        "climber's envelope of scenario {scenario}{robot}: {} seed{} per trial, {} climbs in {wall_s:.1} s",
        o.seeds,
        if o.seeds == 1 { "" } else { "s" },
        e.trials.len()
    );
    let _ = writeln!(
        out,
        "  {:<28} {:>23} {:>10}  {:<4} binding limit (first failing trial)",
        "limit", "found", "design", "met"
    );
    for q in Quantity::ALL {
        let l = e.limit(q);
        let d = digits(q);
        let design = e.design.value(q);
        let binding = match (&l.binding, l.failed) {
            (Some(b), Some(f)) => format!("{} at {f:.d$} {}", code(b), q.unit()),
            _ => "none within the bracket".to_string(),
        };
        let _ = writeln!(
            out,
            "  {:<28} {:>23} {:>10}  {:<4} {binding}",
            q.title(),
            shown(l, q.unit(), d),
            format!("{design:.d$} {}", q.unit()),
            if l.meets(design) { "yes" } else { "no" },
        );
    }
    let _ = writeln!(
        out,
        "  meets the design envelope: {}",
        if e.meets_design_envelope() {
            "yes"
        } else {
            "no"
        }
    );
    let _ = writeln!(
        out,
        "  trunks {} m long with {} mm RMS bark; bends and leans on a {} m trunk",
        o.length,
        o.roughness_rms * 1e3,
        o.trunk_diameter
    );
    if e.max_lean.bound == Bound::BeyondBracket {
        let _ = writeln!(
            out,
            "  lean: the kinematic climb of a leaning trunk is the upright one's; only the forces change"
        );
    }
    for q in Quantity::ALL {
        if let Some((legs, clamp)) = loads_at_found(e, q) {
            let l = e.limit(q);
            let _ = writeln!(
                out,
                "  at the {} found ({:.d$} {}): legs up to {legs:.0} N, clamps need up to {clamp:.0} N",
                q.title().trim_start_matches("smallest ").trim_start_matches("largest "),
                l.passed.unwrap_or(f64::NAN),
                q.unit(),
                d = digits(q)
            );
        }
    }
    out
}

/// The largest leg force and clamp normal force over the seeds of the value found for `q`,
/// N.
fn loads_at_found(e: &Envelope, q: Quantity) -> Option<(f64, f64)> {
    let v = e.limit(q).passed?;
    let sizes: Vec<_> = e
        .trials
        .iter()
        .filter(|t| t.quantity == q && t.value == v)
        .filter_map(|t| t.summary.as_ref().map(|s| s.sizing))
        .collect();
    if sizes.is_empty() {
        return None;
    }
    Some(sizes.iter().fold((0.0f64, 0.0f64), |(a, b), z| {
        (
            a.max(z.peak_leg_force_n()),
            b.max(z.peak_clamp_normal_force_n),
        )
    }))
}

fn limit_json(e: &Envelope, q: Quantity) -> serde_json::Value {
    let l = e.limit(q);
    let design = e.design.value(q);
    json!({
        "value": l.passed,
        "bound": l.bound.as_str(),
        "passed": l.passed,
        "failed": l.failed,
        "bracket": [l.search.easy, l.search.hard],
        "tolerance": l.search.tolerance,
        "binding": l.binding,
        "design": design,
        "meets_design": l.meets(design),
        "trials": l.trials,
        "peak_leg_force_n": loads_at_found(e, q).map(|x| x.0),
        "peak_clamp_normal_force_n": loads_at_found(e, q).map(|x| x.1),
    })
}

fn report_json(
    e: &Envelope,
    o: &EnvelopeOptions,
    scenario: &str,
    geometry: Option<&str>,
    wall_s: f64,
) -> serde_json::Value {
    let mut doc = json!({
        "scenario": scenario,
        "geometry": geometry,
        "seeds": o.seeds,
        "first_seed": o.first_seed,
        "trunk_length_m": o.length,
        "roughness_rms_m": o.roughness_rms,
        "trunk_diameter_m": o.trunk_diameter,
        "meets_design_envelope": e.meets_design_envelope(),
        "trials": e.trials.len(),
        "wall_s": wall_s,
    });
    if let Some(m) = doc.as_object_mut() {
        for q in Quantity::ALL {
            m.insert(q.key().into(), limit_json(e, q));
        }
    }
    doc
}

fn csv(e: &Envelope) -> String {
    let mut s = String::from(
        "quantity,value,seed,passed,stop_reason,min_clearance_m,max_centering_error_m,max_tilt_deg,climbed_length_m,peak_leg_force_n,peak_clamp_normal_force_n\n",
    );
    for t in &e.trials {
        let _ = write!(
            s,
            "{},{:.6},{},{},{},",
            t.quantity.key(),
            t.value,
            t.seed,
            t.passed,
            t.reason
        );
        let _ = match &t.summary {
            Some(x) => writeln!(
                s,
                "{:.6},{:.6},{:.3},{:.4},{:.3},{:.3}",
                x.min_clearance_m,
                x.max_centering_error_m,
                x.max_tilt_deg,
                x.climbed_length_m,
                x.sizing.peak_leg_force_n(),
                x.sizing.peak_clamp_normal_force_n
            ),
            None => writeln!(s, ",,,,,"),
        };
    }
    s
}

const PASS: RGBColor = RGBColor(44, 160, 44);
const FAIL: RGBColor = RGBColor(214, 39, 40);
const FOUND: RGBColor = RGBColor(31, 119, 180);
const PANEL: Frame = Frame {
    caption: 18,
    margin: 14,
    x_labels: 44,
    y_labels: 56,
};

/// `envelope.svg`: per limit, every trial (passed or failed) against its value, one row per
/// seed, with the design value and the limit found.
fn plot(file: &Path, e: &Envelope, scenario: &str) -> CliResult {
    write_svg(file, (1400, 900), |root| {
        let (title, body) = root.split_vertically(36);
        title
            .draw_text(
                &format!("Climber's envelope, scenario {scenario}: trials by seed (green: climbed, red: did not)"),
                &(crate::plot::FONT, 20).into_font().color(&BLACK),
                (14, 8),
            )
            .map_err(plot_error)?;
        let panels = body.split_evenly((2, 2));
        let seeds: Vec<u64> = {
            let mut s: Vec<u64> = e.trials.iter().map(|t| t.seed).collect();
            s.sort_unstable();
            s.dedup();
            s
        };
        let row = |seed: u64| seeds.iter().position(|&s| s == seed).unwrap_or(0) as f64;
        for (q, area) in Quantity::ALL.iter().zip(panels.iter()) {
            let l = e.limit(*q);
            let design = e.design.value(*q);
            let values = e
                .trials
                .iter()
                .filter(|t| t.quantity == *q)
                .map(|t| t.value)
                .chain([design, l.search.easy, l.search.hard]);
            let (x0, x1) = padded_range(values, 0.04, 1e-3);
            // Room above the seeds' rows for the legend.
            let y = -0.5..(seeds.len() as f64 + 1.5);
            let unit = q.unit();
            let x_desc = format!("{} ({unit})", q.title());
            let title = format!("{}: {}", q.title(), shown(l, unit, digits(*q)));
            let label_seed = |v: &f64| {
                let k = v.round();
                match seeds.get(k as usize) {
                    Some(s) if (v - k).abs() < 1e-6 && k >= 0.0 => s.to_string(),
                    _ => String::new(),
                }
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, (crate::plot::FONT, PANEL.caption))
                .margin(PANEL.margin)
                .x_label_area_size(PANEL.x_labels)
                .y_label_area_size(PANEL.y_labels)
                .build_cartesian_2d(x0..x1, y.clone())
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc(x_desc.as_str())
                .y_desc("seed")
                .y_labels(seeds.len() + 3)
                .y_label_formatter(&label_seed)
                .draw()
                .map_err(plot_error)?;
            let rows = -0.5..(seeds.len() as f64 - 0.5);
            for (passed, colour, label) in [(true, PASS, "climbed"), (false, FAIL, "did not")] {
                let pts: Vec<(f64, f64)> = e
                    .trials
                    .iter()
                    .filter(|t| t.quantity == *q && t.passed == passed)
                    .map(|t| (t.value, row(t.seed)))
                    .collect();
                let series =
                    chart
                        .draw_series(pts.iter().map(|&p| {
                            EmptyElement::at(p) + Circle::new((0, 0), 5, colour.filled())
                        }))
                        .map_err(plot_error)?;
                series
                    .label(label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
            }
            chart
                .draw_series(DashedLineSeries::new(
                    [(design, rows.start), (design, rows.end)],
                    8,
                    6,
                    BLACK.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(format!("design {design} {unit}"))
                // Two dashes, as the line is drawn.
                .legend(|(x, y)| {
                    let s = BLACK.stroke_width(2);
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (8, 0)], s)
                        + PathElement::new(vec![(13, 0), (20, 0)], s)
                });
            if let Some(v) = l.passed {
                chart
                    .draw_series(LineSeries::new(
                        [(v, rows.start), (v, rows.end)],
                        FOUND.stroke_width(2),
                    ))
                    .map_err(plot_error)?
                    .label("limit found (last pass)")
                    .legend(line_glyph(FOUND.stroke_width(2)));
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}
