//! `stewart workspace`: the constant-orientation workspace (volume, box, limits' shares,
//! slices, boundary mesh), the orientation workspace at a position and the transmission
//! extremes over the workspace.

use crate::error::{CliError, CliResult};
use crate::geometry_file::{load_geometry, parse_numbers};
use crate::output::{self, json_string};
use crate::plot::{self, Axes, Frame};
use plotters::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};
use stewart_kinematics::param::geometry::{LEG_RADIUS, MAX_JOINT_ANGLE_DEG};
use stewart_kinematics::param::{self, Param};
use stewart_kinematics::statics::{transmission_extremes, TransmissionExtremes};
use stewart_kinematics::workspace::{
    boundary_mesh, constant_orientation, orientation_workspace, slice, Bounds, Checker, Limit,
    Limits, MeshOptions, OrientationOptions, VolumeOptions,
};
use stewart_kinematics::{Geometry, Isometry3, UnitQuaternion, Vector3};

/// The limits a pose must respect, shared by `stewart workspace` and `stewart ik`.
#[derive(clap::Args, Clone, Debug)]
pub struct LimitArgs {
    /// Largest angle between a leg and its ring's normal at either joint, degrees
    /// [default: the geometry's `[actuators] max_joint_angle_deg`, else 90: legs between
    /// the rings].
    #[arg(long, allow_hyphen_values = true)]
    pub max_joint_angle_deg: Option<f64>,
    /// Radius of the legs as cylinders, for leg–leg interference, m (0: not checked)
    /// [default: the geometry's `[actuators] leg_radius`, else 0.025].
    #[arg(long, allow_hyphen_values = true)]
    pub leg_radius: Option<f64>,
    /// Largest dimensionless condition number of the leg Jacobian (singularity margin;
    /// `inf`: not checked).
    #[arg(long, allow_hyphen_values = true, default_value_t = stewart_kinematics::DEFAULT_SINGULAR_CONDITION)]
    pub max_condition: f64,
}

/// The leg radius checked when neither the option nor the geometry gives one, m.
const DEFAULT_LEG_RADIUS: f64 = 0.025;

impl LimitArgs {
    /// The limits for geometry `g`: its stroke, these options, else the joint angle and
    /// leg radius the geometry gives, else the defaults; checked.
    pub fn limits(&self, g: &Geometry) -> CliResult<Limits> {
        let design = g.design_limits();
        let option = |p: Param, flag: &'static str, v: f64| {
            p.named(flag)
                .check(v)
                .map_err(|e| CliError::input(e.to_string()))
        };
        let a = match self.max_joint_angle_deg {
            Some(a) => option(MAX_JOINT_ANGLE_DEG, "--max-joint-angle-deg", a)?.to_radians(),
            None => design
                .max_joint_angle
                .unwrap_or(stewart_kinematics::workspace::DEFAULT_MAX_JOINT_ANGLE),
        };
        let r = match self.leg_radius {
            Some(r) => option(LEG_RADIUS, "--leg-radius", r)?,
            None => design.leg_radius.unwrap_or(DEFAULT_LEG_RADIUS),
        };
        let max_condition = param::geometry::max_condition("--max-condition", self.max_condition)
            .map_err(|e| CliError::input(e.to_string()))?;
        Ok(Limits {
            stroke: g.limits(),
            max_joint_angle: Some(a),
            leg_radius: (r > 0.0).then_some(r),
            max_condition,
        })
    }
}

/// The limits as reported.
#[derive(Serialize)]
pub struct LimitsOut {
    stroke_m: Option<[f64; 2]>,
    max_joint_angle_deg: Option<f64>,
    leg_radius_m: Option<f64>,
    max_condition: Option<f64>,
}

impl LimitsOut {
    /// The report of `l`.
    pub fn of(l: &Limits) -> Self {
        LimitsOut {
            stroke_m: l.stroke.map(|s| [s.min, s.max]),
            max_joint_angle_deg: l.max_joint_angle.map(f64::to_degrees),
            leg_radius_m: l.leg_radius,
            max_condition: l.max_condition.is_finite().then_some(l.max_condition),
        }
    }

    /// The limits as one line of a report: `limits: stroke [0.45, 0.85] m, joints at most
    /// 40 deg, legs 0.025 m in radius, condition at most 1000`.
    pub fn line(&self) -> String {
        use stewart_kinematics::fmt::number;
        let stroke = match self.stroke_m {
            Some([a, b]) => format!("stroke [{}, {}] m", number(a), number(b)),
            None => "no stroke".into(),
        };
        let joints = match self.max_joint_angle_deg {
            Some(a) => format!("joints at most {} deg", number((a * 1e9).round() / 1e9)),
            None => "joint angles unchecked".into(),
        };
        let legs = match self.leg_radius_m {
            Some(r) => format!("legs {} m in radius", number(r)),
            None => "leg interference unchecked".into(),
        };
        let cond = match self.max_condition {
            Some(c) => format!("condition at most {}", number(c)),
            None => "condition unchecked".into(),
        };
        format!("limits: {stroke}, {joints}, {legs}, {cond}")
    }
}

/// Arguments of `stewart workspace`.
#[derive(clap::Args)]
pub struct WorkspaceArgs {
    /// Geometry file (TOML); the built-in climbing robot when left out.
    #[arg(long)]
    geometry: Option<PathBuf>,
    /// Orientation of ring 2 for the constant-orientation workspace, and the reference of
    /// the orientation workspace: roll,pitch,yaw (degrees; R = Rz Ry Rx).
    #[arg(long, allow_hyphen_values = true, default_value = "0,0,0")]
    orientation: String,
    /// Position of the orientation workspace: x,y,z (m); the home position when left out.
    #[arg(long, allow_hyphen_values = true)]
    position: Option<String>,
    #[command(flatten)]
    limits: LimitArgs,
    /// Column-grid intervals per side for the volume (even, 4 to 2048).
    #[arg(long, default_value_t = 96)]
    columns: usize,
    /// Grid cells per side for the boundary mesh (2 to 256).
    #[arg(long, default_value_t = 48)]
    mesh_cells: usize,
    /// Write workspace.json, slices.svg, tilt.svg and boundary.ply to this directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct BoxOut {
    min: [f64; 3],
    max: [f64; 3],
}

impl From<Bounds> for BoxOut {
    fn from(b: Bounds) -> Self {
        BoxOut {
            min: b.min.into(),
            max: b.max.into(),
        }
    }
}

#[derive(Serialize)]
struct Shares {
    stroke: f64,
    joint_angle: f64,
    interference: f64,
    singularity: f64,
}

#[derive(Serialize)]
struct MeshOut {
    vertices: usize,
    triangles: usize,
    volume_m3: f64,
    area_m2: f64,
    file: Option<String>,
}

#[derive(Serialize)]
struct OrientationOut {
    position: [f64; 3],
    azimuth_deg: Vec<f64>,
    max_tilt_deg: Vec<f64>,
    tilt_limit: Vec<Option<&'static str>>,
    min_max_tilt_deg: f64,
    torsion_deg: [f64; 2],
    torsion_limit: [Option<&'static str>; 2],
}

#[derive(Serialize)]
struct TransmissionOut {
    poses: usize,
    worst_force_per_force: f64,
    worst_force_per_moment_n_per_nm: f64,
    worst_force_per_moment_scaled: f64,
    force_ellipsoid_semi_axes: [f64; 2],
    velocity_ellipsoid_semi_axes: [f64; 2],
}

impl From<TransmissionExtremes> for TransmissionOut {
    fn from(t: TransmissionExtremes) -> Self {
        TransmissionOut {
            poses: t.poses,
            worst_force_per_force: t.worst_force_per_force,
            worst_force_per_moment_n_per_nm: t.worst_force_per_moment,
            worst_force_per_moment_scaled: t.worst_force_per_moment_scaled,
            force_ellipsoid_semi_axes: t.force_ellipsoid,
            velocity_ellipsoid_semi_axes: t.velocity_ellipsoid,
        }
    }
}

#[derive(Serialize)]
struct WorkspaceOut {
    orientation_deg: [f64; 3],
    limits: LimitsOut,
    volume_m3: f64,
    volume_error_estimate_m3: f64,
    bounding_box: Option<BoxOut>,
    boundary_shares: Shares,
    mesh: MeshOut,
    orientation_workspace: Option<OrientationOut>,
    transmission: Option<TransmissionOut>,
    evaluations: u64,
    files: Vec<String>,
}

const FILES: [&str; 4] = ["workspace.json", "slices.svg", "tilt.svg", "boundary.ply"];

/// Runs `stewart workspace`.
pub fn run(args: &WorkspaceArgs) -> CliResult {
    let g = load_geometry(args.geometry.as_deref())?;
    let origin = args
        .geometry
        .as_ref()
        .map_or("the built-in robot".to_string(), |p| {
            p.display().to_string()
        });
    if g.limits().is_none() {
        return Err(CliError::input(format!(
            "{origin}: no [actuators] min_length and max_length: without stroke limits the workspace is unbounded"
        )));
    }
    let limits = args.limits.limits(&g)?;
    let rpy = parse_numbers::<3>(&args.orientation, "--orientation", "roll,pitch,yaw")?;
    if args.columns < 4 || args.columns > 2048 || !args.columns.is_multiple_of(2) {
        return Err(CliError::input(format!(
            "--columns = {}: must be even and lie in [4, 2048]",
            args.columns
        )));
    }
    if !(2..=256).contains(&args.mesh_cells) {
        return Err(CliError::input(format!(
            "--mesh-cells = {}: must lie in [2, 256]",
            args.mesh_cells
        )));
    }
    let position = args
        .position
        .as_deref()
        .map(|p| parse_numbers::<3>(p, "--position", "x,y,z"))
        .transpose()?;
    let q = UnitQuaternion::from_euler_angles(
        rpy[0].to_radians(),
        rpy[1].to_radians(),
        rpy[2].to_radians(),
    );
    let _lock = output::prepare_dir(args.out.as_deref(), &FILES)?;
    let compute =
        |e: stewart_kinematics::workspace::WorkspaceError| CliError::compute(e.to_string());
    let opts = VolumeOptions {
        columns: args.columns,
        ..VolumeOptions::default()
    };
    let w = constant_orientation(&g, &limits, &q, &opts).map_err(compute)?;
    let mesh = boundary_mesh(
        &g,
        &limits,
        &q,
        w.region().as_ref(),
        &MeshOptions {
            cells: args.mesh_cells,
            ..MeshOptions::default()
        },
    )
    .map_err(compute)?;
    let bounds = match (w.bounds, mesh.bounds()) {
        (Some(a), Some(b)) => Some(Bounds {
            min: a.min.inf(&b.min),
            max: a.max.sup(&b.max),
        }),
        (a, b) => a.or(b),
    };
    let s = mesh.shares();
    // The orientation workspace: at the given position (which must be reachable), else at
    // the home position, or the reachable grid node nearest to it.
    let checker = Checker::new(&g, &limits);
    let home = g.home_pose().translation.vector;
    let centre = match position {
        Some(p) => {
            let p = Vector3::from(p);
            if let Some(l) = checker.check_rotation(&p, &q) {
                return Err(CliError::compute(format!(
                    "--position {:?}: not reachable at orientation {:?}: it violates the {} limit",
                    args.position.as_deref().unwrap_or_default(),
                    args.orientation,
                    l.name()
                )));
            }
            Some(p)
        }
        None if checker.check_rotation(&home, &q).is_none() => Some(home),
        None => mesh
            .inside
            .iter()
            .min_by(|a, b| (*a - home).norm().total_cmp(&(*b - home).norm()))
            .copied(),
    };
    let ow = match centre {
        Some(c) => Some((
            c,
            orientation_workspace(&g, &limits, &c, &q, &OrientationOptions::default())
                .map_err(compute)?,
        )),
        None => None,
    };
    let stride = mesh.inside.len().div_ceil(20_000).max(1);
    let samples: Vec<Isometry3<f64>> = mesh
        .inside
        .iter()
        .step_by(stride)
        .map(|t| Isometry3::from_parts((*t).into(), q))
        .collect();
    let transmission = transmission_extremes(&g, &samples);
    let name = |l: Option<Limit>| l.map(Limit::name);
    let mut out = WorkspaceOut {
        orientation_deg: rpy,
        limits: LimitsOut::of(&limits),
        volume_m3: w.volume,
        volume_error_estimate_m3: w.error_estimate,
        bounding_box: bounds.map(BoxOut::from),
        boundary_shares: Shares {
            stroke: s[0],
            joint_angle: s[1],
            interference: s[2],
            singularity: s[3],
        },
        mesh: MeshOut {
            vertices: mesh.vertices.len(),
            triangles: mesh.triangles.len(),
            volume_m3: mesh.volume(),
            area_m2: mesh.area(),
            file: None,
        },
        orientation_workspace: ow.as_ref().map(|(c, o)| OrientationOut {
            position: (*c).into(),
            azimuth_deg: o.azimuth.iter().map(|a| a.to_degrees()).collect(),
            max_tilt_deg: o.max_tilt.iter().map(|a| a.to_degrees()).collect(),
            tilt_limit: o.tilt_limit.iter().map(|l| name(*l)).collect(),
            min_max_tilt_deg: o
                .max_tilt
                .iter()
                .fold(f64::INFINITY, |m, a| m.min(*a))
                .to_degrees(),
            torsion_deg: o.torsion.map(f64::to_degrees),
            torsion_limit: o.torsion_limit.map(name),
        }),
        transmission: transmission.map(TransmissionOut::from),
        evaluations: w.evaluations,
        files: Vec::new(),
    };
    if let Some(dir) = &args.out {
        if let Some(b) = bounds {
            write_slices(&dir.join("slices.svg"), &g, &limits, &q, &b)?;
            out.files.push("slices.svg".into());
        }
        if let (Some((_, o)), Some(oo)) = (&ow, &out.orientation_workspace) {
            write_tilt(&dir.join("tilt.svg"), oo, o)?;
            out.files.push("tilt.svg".into());
        }
        output::write_atomic(&dir.join("boundary.ply"), &mesh.to_ply())?;
        out.mesh.file = Some("boundary.ply".into());
        out.files.push("boundary.ply".into());
        out.files.push("workspace.json".into());
        output::write_json(&dir.join("workspace.json"), &out)?;
    }
    let text = if args.json {
        json_string(&out)?
    } else {
        text_report(&out)
    };
    output::print(&text)
}

fn text_report(o: &WorkspaceOut) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let r = o.orientation_deg;
    let _ = writeln!(
        s,
        "constant-orientation workspace at roll {} pitch {} yaw {} deg",
        r[0], r[1], r[2]
    );
    let _ = writeln!(s, "{}", o.limits.line());
    let _ = writeln!(
        s,
        "volume: {:.6e} m^3 (estimated error {:.1e} m^3); boundary mesh {:.6e} m^3, {} triangles",
        o.volume_m3, o.volume_error_estimate_m3, o.mesh.volume_m3, o.mesh.triangles
    );
    match &o.bounding_box {
        Some(b) => {
            let _ = writeln!(
                s,
                "bounding box: x [{:.4}, {:.4}]  y [{:.4}, {:.4}]  z [{:.4}, {:.4}] m",
                b.min[0], b.max[0], b.min[1], b.max[1], b.min[2], b.max[2]
            );
        }
        None => {
            let _ = writeln!(s, "no reachable position at this orientation");
        }
    }
    let sh = &o.boundary_shares;
    let _ = writeln!(
        s,
        "boundary shares: stroke {:.1} %, joint angle {:.1} %, interference {:.1} %, singularity {:.1} %",
        100.0 * sh.stroke,
        100.0 * sh.joint_angle,
        100.0 * sh.interference,
        100.0 * sh.singularity
    );
    if let Some(w) = &o.orientation_workspace {
        let p = w.position;
        let _ = writeln!(
            s,
            "orientation workspace at ({:.4}, {:.4}, {:.4}) m: tilt at least {:.3} deg in every direction; torsion [{:.3}, {:.3}] deg ({} / {})",
            p[0],
            p[1],
            p[2],
            w.min_max_tilt_deg,
            w.torsion_deg[0],
            w.torsion_deg[1],
            w.torsion_limit[0].unwrap_or("none"),
            w.torsion_limit[1].unwrap_or("none")
        );
    }
    if let Some(t) = &o.transmission {
        let _ = writeln!(
            s,
            "over {} workspace poses: worst leg force {:.3} N per N, {:.3} N per N m ({:.3} scaled); force ellipsoid [{:.3}, {:.3}], velocity ellipsoid [{:.3}, {:.3}]",
            t.poses,
            t.worst_force_per_force,
            t.worst_force_per_moment_n_per_nm,
            t.worst_force_per_moment_scaled,
            t.force_ellipsoid_semi_axes[0],
            t.force_ellipsoid_semi_axes[1],
            t.velocity_ellipsoid_semi_axes[0],
            t.velocity_ellipsoid_semi_axes[1]
        );
    }
    if !o.files.is_empty() {
        let _ = writeln!(s, "wrote {}", o.files.join(", "));
    }
    s
}

fn limit_colour(l: Limit) -> RGBColor {
    match l {
        Limit::Stroke => RGBColor(31, 119, 180),
        Limit::JointAngle => RGBColor(44, 160, 44),
        Limit::Interference => RGBColor(255, 127, 14),
        Limit::Singularity => RGBColor(214, 39, 40),
    }
}

/// Six horizontal sections through the box: reachable cells grey, the unreachable cells
/// next to them coloured by the limit they violate.
fn write_slices(
    file: &Path,
    g: &Geometry,
    limits: &Limits,
    q: &UnitQuaternion<f64>,
    b: &Bounds,
) -> CliResult {
    let n = 120;
    let pad = 0.05 * (b.max - b.min).xy().amax().max(1e-9);
    let (min, max) = (
        [b.min.x - pad, b.min.y - pad],
        [b.max.x + pad, b.max.y + pad],
    );
    let slices = (0..6)
        .map(|k| {
            let z = b.min.z + (k as f64 + 0.5) / 6.0 * (b.max.z - b.min.z);
            slice(g, limits, q, z, min, max, [n, n]).map_err(|e| CliError::compute(e.to_string()))
        })
        .collect::<CliResult<Vec<_>>>()?;
    plot::write_svg(file, (1200, 820), |root| {
        let panels = root.split_evenly((2, 3));
        for (k, (area, s)) in panels.iter().zip(&slices).enumerate() {
            let frame = Frame {
                caption: 18,
                margin: 8,
                x_labels: 36,
                y_labels: 52,
            };
            let mut chart = plot::linear_chart(
                area,
                &frame,
                format!("z = {:.3} m", s.z),
                Axes {
                    x: min[0]..max[0],
                    y: min[1]..max[1],
                    x_desc: "x (m)",
                    y_desc: "y (m)",
                },
            )?;
            let [cx, cy] = s.cell;
            let corner = |i: usize, j: usize| {
                (
                    s.min[0] + cx * (i as f64 - 0.5),
                    s.min[1] + cy * (j as f64 - 0.5),
                )
            };
            // Reachable runs along x, one rectangle each.
            let mut rects = Vec::new();
            for j in 0..n {
                let mut i = 0;
                while i < n {
                    if s.at(i, j).is_none() {
                        let start = i;
                        while i < n && s.at(i, j).is_none() {
                            i += 1;
                        }
                        let (x0, y0) = corner(start, j);
                        let (x1, y1) = corner(i, j + 1);
                        rects.push(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            RGBColor(200, 200, 200).filled(),
                        ));
                    } else {
                        i += 1;
                    }
                }
            }
            chart.draw_series(rects).map_err(plot::plot_error)?;
            let mut edge = Vec::new();
            for j in 0..n {
                for i in 0..n {
                    let Some(l) = s.at(i, j) else { continue };
                    let near = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                        .iter()
                        .any(|(di, dj)| {
                            let (a, b) = (i as i64 + di, j as i64 + dj);
                            a >= 0
                                && b >= 0
                                && (a as usize) < n
                                && (b as usize) < n
                                && s.at(a as usize, b as usize).is_none()
                        });
                    if near {
                        let (x0, y0) = corner(i, j);
                        let (x1, y1) = corner(i + 1, j + 1);
                        edge.push(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            limit_colour(l).filled(),
                        ));
                    }
                }
            }
            chart.draw_series(edge).map_err(plot::plot_error)?;
            if k == 0 {
                for l in Limit::ALL {
                    plot::labelled_line(
                        &mut chart,
                        std::iter::empty::<(f64, f64)>(),
                        limit_colour(l).stroke_width(6),
                        l.name(),
                    )?;
                }
                plot::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
            }
        }
        Ok(())
    })
}

/// The largest tilt against its azimuth.
fn write_tilt(
    file: &Path,
    ow: &OrientationOut,
    o: &stewart_kinematics::workspace::OrientationWorkspace,
) -> CliResult {
    let top = o.max_tilt.iter().fold(0.0f64, |m, a| m.max(a.to_degrees()));
    plot::write_svg(file, (900, 560), |root| {
        let frame = Frame {
            caption: 20,
            margin: 12,
            x_labels: 40,
            y_labels: 56,
        };
        let mut chart = plot::linear_chart(
            root,
            &frame,
            format!(
                "largest tilt at ({:.3}, {:.3}, {:.3}) m; torsion [{:.2}, {:.2}] deg",
                ow.position[0],
                ow.position[1],
                ow.position[2],
                ow.torsion_deg[0],
                ow.torsion_deg[1]
            ),
            Axes {
                x: 0.0..360.0,
                y: 0.0..(1.1 * top).max(1.0),
                x_desc: "azimuth of the tilt (deg)",
                y_desc: "largest tilt (deg)",
            },
        )?;
        let mut pts: Vec<(f64, f64)> = ow
            .azimuth_deg
            .iter()
            .copied()
            .zip(ow.max_tilt_deg.iter().copied())
            .collect();
        if let Some(first) = pts.first().copied() {
            pts.push((360.0, first.1));
        }
        plot::labelled_line(&mut chart, pts, BLUE.stroke_width(2), "largest tilt")?;
        chart
            .draw_series(
                ow.azimuth_deg
                    .iter()
                    .zip(&o.tilt_limit)
                    .zip(&ow.max_tilt_deg)
                    .filter_map(|((a, l), t)| {
                        l.map(|l| Circle::new((*a, *t), 3, limit_colour(l).filled()))
                    }),
            )
            .map_err(plot::plot_error)?;
        plot::draw_legend(&mut chart, SeriesLabelPosition::LowerRight)
    })
}
