//! `stewart ik`: leg lengths of a pose (seed eqs. 2–3).

use crate::error::{CliError, CliResult};
use crate::geometry_file::{load_geometry, parse_numbers};
use crate::output::json_string;
use serde::Serialize;
use std::path::PathBuf;
use stewart_kinematics::{conditioning, joint_angles, leg_lengths, pose, within_limits};

/// Arguments of `stewart ik`.
#[derive(clap::Args)]
pub struct IkArgs {
    /// Geometry file (TOML); the built-in climbing robot when left out.
    #[arg(long)]
    geometry: Option<PathBuf>,
    /// Pose of ring 2 in ring 1's frame: x,y,z,roll,pitch,yaw (m, degrees; R = Rz Ry Rx).
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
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
}

/// Runs `stewart ik`.
pub fn run(args: &IkArgs) -> CliResult {
    let g = load_geometry(args.geometry.as_deref())?;
    let v = parse_numbers::<6>(&args.pose, "--pose", "x,y,z,roll,pitch,yaw")?;
    let p = pose::from_xyz_rpy_deg(v);
    let lengths = leg_lengths(&g, &p);
    if let Some((i, l)) = lengths.iter().enumerate().find(|(_, l)| !l.is_finite()) {
        return Err(CliError::input(format!(
            "--pose {:?}: leg length l{} = {l} is not finite (pose out of range)",
            args.pose,
            i + 1
        )));
    }
    let angles = joint_angles(&g, &p);
    let out = IkOutput {
        lengths,
        within_limits: within_limits(&g, &lengths),
        condition_number: conditioning(&g, &p).condition_number,
        universal_joint_angles_deg: angles.universal.map(f64::to_degrees),
        spherical_joint_angles_deg: angles.spherical.map(f64::to_degrees),
    };
    if args.json {
        print!("{}", json_string(&out)?);
    } else {
        for (i, l) in lengths.iter().enumerate() {
            println!(
                "l{} = {l:.9} m   joint angles {:6.2} deg (universal), {:6.2} deg (spherical)",
                i + 1,
                out.universal_joint_angles_deg[i],
                out.spherical_joint_angles_deg[i]
            );
        }
        match g.limits() {
            Some(lim) => println!(
                "within limits [{}, {}] m: {}",
                lim.min,
                lim.max,
                if out.within_limits { "yes" } else { "NO" }
            ),
            None => println!("no actuator limits given"),
        }
        println!(
            "condition number (dimensionless Jacobian): {:.3}",
            out.condition_number
        );
    }
    Ok(())
}
