//! `stewart ik`: leg lengths of a pose (seed eqs. 2–3), its margin to every limit, the
//! farthest reachable pose on the way to it (`--from`), and leg forces (`--wrench`,
//! `--mass`).

use crate::error::{CliError, CliResult};
use crate::geometry_file::{load_geometry, parse_declared, parse_numbers};
use crate::output::{self, json_string};
use crate::workspace_cmd::{LimitArgs, LimitsOut};
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;
use stewart_kinematics::param::statics::{COM, GRAVITY, MASS, WRENCH};
use stewart_kinematics::reach::{farthest_along, ReachOptions};
use stewart_kinematics::statics::{gravity_wrench, leg_forces, transmission};
use stewart_kinematics::workspace::{margins, Limit};
use stewart_kinematics::{
    conditioning, joint_angles, leg_lengths, pose, within_limits, Vector3, Vector6,
};

/// Arguments of `stewart ik`.
#[derive(clap::Args)]
pub struct IkArgs {
    /// Geometry file (TOML); the built-in climbing robot when left out.
    #[arg(long)]
    geometry: Option<PathBuf>,
    /// Pose of ring 2 in ring 1's frame: x,y,z,roll,pitch,yaw (m, degrees; R = Rz Ry Rx).
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// A reachable start pose: report the farthest reachable pose on the straight path
    /// from it towards --pose (position linear, orientation by slerp).
    #[arg(long, allow_hyphen_values = true)]
    from: Option<String>,
    /// External wrench on ring 2: fx,fy,fz,mx,my,mz (N, N m; force at ring 2's origin,
    /// moment about it, ring 1's frame): prints the six leg forces (tension positive).
    #[arg(long, allow_hyphen_values = true)]
    wrench: Option<String>,
    /// Mass carried by ring 2 (ring 2 and payload), kg: its weight is added to the wrench.
    #[arg(long, allow_hyphen_values = true)]
    mass: Option<f64>,
    /// Centre of that mass in ring 2's frame: x,y,z (m).
    #[arg(long, allow_hyphen_values = true, default_value = "0,0,0")]
    com: String,
    /// Gravity in ring 1's frame: gx,gy,gz (m/s²).
    #[arg(long, allow_hyphen_values = true, default_value = "0,0,-9.81")]
    gravity: String,
    #[command(flatten)]
    limits: LimitArgs,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct MarginOut {
    /// In the limit's unit: m (stroke, interference), degrees (joint angle), ln of the
    /// condition-number headroom (singularity).
    margin: f64,
    relative: f64,
    value: f64,
    legs: Vec<usize>,
}

#[derive(Serialize)]
struct ReachOut {
    status: &'static str,
    limit: Option<&'static str>,
    fraction: f64,
    pose: [f64; 6],
    tolerance_m: f64,
}

#[derive(Serialize)]
struct StaticsOut {
    wrench: [f64; 6],
    leg_forces: [f64; 6],
}

#[derive(Serialize)]
struct TransmissionOut {
    worst_force_per_force: f64,
    worst_force_per_moment_n_per_nm: f64,
    worst_force_per_moment_scaled: f64,
    force_ellipsoid_semi_axes: [f64; 6],
    velocity_ellipsoid_semi_axes: [f64; 6],
}

#[derive(Serialize)]
struct IkOutput {
    lengths: [f64; 6],
    within_limits: bool,
    condition_number: f64,
    /// How far each leg leans from ring 1's normal at its universal joint, degrees.
    universal_joint_angles_deg: [f64; 6],
    /// How far each leg leans from ring 2's normal at its spherical joint, degrees.
    spherical_joint_angles_deg: [f64; 6],
    limits: LimitsOut,
    margins: BTreeMap<&'static str, MarginOut>,
    feasible: bool,
    binding_limit: Option<&'static str>,
    transmission: Option<TransmissionOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reach: Option<ReachOut>,
    #[serde(skip_serializing_if = "Option::is_none")]
    statics: Option<StaticsOut>,
}

/// Runs `stewart ik`.
pub fn run(args: &IkArgs) -> CliResult {
    let g = load_geometry(args.geometry.as_deref())?;
    let limits = args.limits.limits(&g)?;
    let v = crate::geometry_file::parse_pose(&args.pose, "--pose")?;
    let p = pose::from_xyz_rpy_deg(v);
    let lengths = leg_lengths(&g, &p);
    if let Some((i, l)) = lengths.iter().enumerate().find(|(_, l)| !l.is_finite()) {
        return Err(CliError::input(format!(
            "--pose {:?}: leg length l{} = {l} is not finite (pose out of range)",
            args.pose,
            i + 1
        )));
    }
    let from = args
        .from
        .as_deref()
        .map(|f| parse_numbers::<6>(f, "--from", "x,y,z,roll,pitch,yaw"))
        .transpose()?;
    let wrench = args
        .wrench
        .as_deref()
        .map(|w| {
            parse_declared(w, "--wrench", ["fx", "fy", "fz", "mx", "my", "mz"], |_| {
                WRENCH
            })
        })
        .transpose()?;
    if let Some(m) = args.mass {
        MASS.check_as("--mass", m)
            .map_err(|e| CliError::input(e.to_string()))?;
    }
    let com = Vector3::from(parse_declared(&args.com, "--com", ["x", "y", "z"], |_| {
        COM
    })?);
    let gravity = Vector3::from(parse_declared(
        &args.gravity,
        "--gravity",
        ["gx", "gy", "gz"],
        |_| GRAVITY,
    )?);

    let angles = joint_angles(&g, &p);
    let m = margins(&g, &limits, &p);
    let margins_out = m
        .entries
        .iter()
        .map(|e| {
            let deg = e.limit == Limit::JointAngle;
            let conv = |x: f64| if deg { x.to_degrees() } else { x };
            (
                e.limit.name(),
                MarginOut {
                    margin: conv(e.margin),
                    relative: e.relative,
                    value: conv(e.value),
                    legs: e
                        .leg
                        .into_iter()
                        .chain(e.other_leg)
                        .map(|i| i + 1)
                        .collect(),
                },
            )
        })
        .collect();
    let reach = match from {
        Some(f) => {
            let opts = ReachOptions::default();
            let r = farthest_along(&g, &limits, &pose::from_xyz_rpy_deg(f), &p, &opts)
                .map_err(|e| CliError::input(e.to_string()))?;
            Some(ReachOut {
                status: r.status.name(),
                limit: r.status.limit().map(Limit::name),
                fraction: r.fraction,
                pose: pose::to_xyz_rpy_deg(&r.pose),
                tolerance_m: opts.tolerance,
            })
        }
        None => None,
    };
    let statics = if wrench.is_some() || args.mass.is_some() {
        let mut w = wrench
            .map(|w| Vector6::from_column_slice(&w))
            .unwrap_or_else(Vector6::zeros);
        if let Some(mass) = args.mass {
            w += gravity_wrench(&p, mass, &com, &gravity);
        }
        let f = leg_forces(&g, &p, &w)
            .map_err(|e| CliError::compute(format!("--pose {:?}: {e}", args.pose)))?;
        Some(StaticsOut {
            wrench: std::array::from_fn(|k| w[k]),
            leg_forces: f,
        })
    } else {
        None
    };
    let out = IkOutput {
        lengths,
        within_limits: within_limits(&g, &lengths),
        condition_number: conditioning(&g, &p).condition_number,
        universal_joint_angles_deg: angles.universal.map(f64::to_degrees),
        spherical_joint_angles_deg: angles.spherical.map(f64::to_degrees),
        limits: LimitsOut::of(&limits),
        margins: margins_out,
        feasible: m.feasible(),
        binding_limit: m.binding().map(Limit::name),
        transmission: transmission(&g, &p).ok().map(|t| TransmissionOut {
            worst_force_per_force: t.worst_force_per_force,
            worst_force_per_moment_n_per_nm: t.worst_force_per_moment,
            worst_force_per_moment_scaled: t.worst_force_per_moment_scaled,
            force_ellipsoid_semi_axes: t.force_ellipsoid,
            velocity_ellipsoid_semi_axes: t.velocity_ellipsoid,
        }),
        reach,
        statics,
    };
    let text = if args.json {
        json_string(&out)?
    } else {
        text_report(&g, &out)
    };
    output::print(&text)
}

fn text_report(g: &stewart_kinematics::Geometry, out: &IkOutput) -> String {
    let mut s = String::new();
    for (i, l) in out.lengths.iter().enumerate() {
        let _ = writeln!(
            s,
            "l{} = {l:.9} m   joint angles {:6.2} deg (universal), {:6.2} deg (spherical)",
            i + 1,
            out.universal_joint_angles_deg[i],
            out.spherical_joint_angles_deg[i]
        );
    }
    match g.limits() {
        Some(lim) => {
            let _ = writeln!(
                s,
                "within limits [{}, {}] m: {}",
                lim.min,
                lim.max,
                if out.within_limits { "yes" } else { "NO" }
            );
        }
        None => {
            let _ = writeln!(s, "no actuator limits given");
        }
    }
    let _ = writeln!(s, "{}", out.limits.line());
    let _ = writeln!(
        s,
        "condition number (dimensionless Jacobian): {:.3}",
        out.condition_number
    );
    for (name, m) in &out.margins {
        let unit = match *name {
            "joint_angle" => "deg",
            "singularity" => "(ln of condition headroom)",
            _ => "m",
        };
        let legs: Vec<String> = m.legs.iter().map(|l| format!("l{l}")).collect();
        let _ = writeln!(
            s,
            "margin {name}: {:.6} {unit} (relative {:.4}){}",
            m.margin,
            m.relative,
            if legs.is_empty() {
                String::new()
            } else {
                format!(" at {}", legs.join("-"))
            }
        );
    }
    let _ = writeln!(
        s,
        "feasible: {}; binding limit: {}",
        if out.feasible { "yes" } else { "NO" },
        out.binding_limit.unwrap_or("none")
    );
    if let Some(r) = &out.reach {
        let p = r.pose;
        let _ = writeln!(
            s,
            "reach from --from: {}{} at fraction {:.9} of the path: {:.9},{:.9},{:.9},{:.6},{:.6},{:.6}",
            r.status,
            r.limit.map(|l| format!(" ({l})")).unwrap_or_default(),
            r.fraction,
            p[0],
            p[1],
            p[2],
            p[3],
            p[4],
            p[5]
        );
    }
    if let Some(st) = &out.statics {
        let w = st.wrench;
        let _ = writeln!(
            s,
            "wrench on ring 2: F = ({:.4}, {:.4}, {:.4}) N, M = ({:.4}, {:.4}, {:.4}) N m",
            w[0], w[1], w[2], w[3], w[4], w[5]
        );
        for (i, f) in st.leg_forces.iter().enumerate() {
            let _ = writeln!(
                s,
                "f{} = {f:.6} N ({})",
                i + 1,
                if *f < 0.0 { "compression" } else { "tension" }
            );
        }
    }
    s
}
