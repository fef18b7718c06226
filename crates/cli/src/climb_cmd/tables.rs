//! The climb's CSV files and its JSON summary.

use serde_json::Value;
use std::fmt::Write;
use stewart_climb::{ClimbRun, CommandRow, ForcePhase, ForceRow, PoseRow, Rangers, Summary};
use stewart_kinematics::Isometry3;

/// `commands.csv`: time, clamp states (1 = clamped), the six actuator commands and the
/// controller's phase ([`stewart_climb::command_phases`]).
pub fn commands_csv(rows: &[CommandRow], poses: &[PoseRow]) -> String {
    let mut s = String::with_capacity(rows.len() * 100 + 64);
    s.push_str("time_s,clamp1,clamp2,l1,l2,l3,l4,l5,l6,phase\n");
    let phases = stewart_climb::command_phases(rows, poses);
    for (r, phase) in rows.iter().zip(phases) {
        let _ = write!(
            s,
            "{:.3},{},{}",
            r.time,
            u8::from(r.clamped[0]),
            u8::from(r.clamped[1])
        );
        for l in &r.lengths {
            let _ = write!(s, ",{l:.7}");
        }
        let _ = writeln!(s, ",{}", phase.map_or("", |p| p.as_str()));
    }
    s
}

/// `poses.csv`: per step, the true poses of both rings, the planner's estimate of the
/// moving ring, positions along the structure, centring error and clearance, the commanded
/// lengths, the rangers' readings (`d1..d3` ring 1, `d4..d6` ring 2; empty: no echo) and the
/// correction's deviation and radius (seed eq. 5), shortest round-trip; then the columns
/// of [`REPLAY_COLUMNS`]; then step 5's singularity measures along the move
/// (`legs_condition`, `phi_q_condition`, `phi_q_det`; empty: not computed) and the recovery
/// action the step was (empty: a step of the algorithm).
pub fn poses_csv(rows: &[PoseRow], rangers: &Rangers) -> String {
    let mut s = String::with_capacity(rows.len() * 400 + 512);
    s.push_str("time_s,semicycle,step,moving_ring");
    for p in ["ring1", "ring2", "estimate"] {
        for c in ["x", "y", "z", "qw", "qx", "qy", "qz"] {
            let _ = write!(s, ",{p}_{c}");
        }
    }
    s.push_str(
        ",ring1_s_m,ring2_s_m,centering_error_m,clearance_m,delta_m,correction,c1,c2,c3,c4,c5,c6,d1,d2,d3,d4,d5,d6,dx_m,dy_m,radius_m",
    );
    for c in REPLAY_COLUMNS {
        let _ = write!(s, ",{c}");
    }
    s.push_str(",legs_condition,phi_q_condition,phi_q_det,recovery\n");
    for r in rows {
        let _ = write!(
            s,
            "{:.3},{},{},{}",
            r.time,
            r.semicycle,
            r.step,
            r.moving.number()
        );
        for p in [&r.ring1, &r.ring2, &r.estimate] {
            push_pose(&mut s, p);
        }
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.7},{:.7},{:.5},{}",
            r.ring1_s,
            r.ring2_s,
            r.centering_error,
            r.clearance,
            r.delta,
            correction_name(r.correction)
        );
        for c in &r.commanded {
            let _ = write!(s, ",{c:.7}");
        }
        for d in &r.ranges {
            match d {
                Some(d) => {
                    let _ = write!(s, ",{d}");
                }
                None => s.push(','),
            }
        }
        for v in r.deviation {
            if v.is_finite() {
                let _ = write!(s, ",{v:e}");
            } else {
                s.push(',');
            }
        }
        match r.radius {
            Some(v) => {
                let _ = write!(s, ",{v}");
            }
            None => s.push(','),
        }
        push_replay_columns(&mut s, r, rangers);
        for v in [Some(r.legs_condition), r.phi_q_condition, r.phi_q_det] {
            match v {
                Some(v) if v.is_finite() => {
                    let _ = write!(s, ",{v:e}");
                }
                _ => s.push(','),
            }
        }
        let _ = writeln!(s, ",{}", r.recovery.unwrap_or(""));
    }
    s
}

/// The columns appended for the replay and the prediction: phase, turn, the encoder
/// lengths the step was planned from, the predicted pose in the clamped ring's frame (all
/// shortest round-trip, empty when not reported), then the estimate's and the prediction's
/// errors against the truth, and the sensed points of the six rangers in their ring's plane
/// (seed Fig. 4; `s1..s3` ring 1's, `s4..s6` ring 2's; empty: no echo).
fn push_replay_columns(s: &mut String, r: &PoseRow, rangers: &Rangers) {
    let _ = write!(s, ",{}", r.phase.map_or("", |p| p.as_str()));
    match r.turn {
        Some(v) => {
            let _ = write!(s, ",{v}");
        }
        None => s.push(','),
    }
    match r.encoders {
        Some(e) => {
            for v in e {
                let _ = write!(s, ",{v}");
            }
        }
        None => s.push_str(",,,,,,"),
    }
    match &r.predicted {
        Some(p) => {
            let t = p.translation.vector;
            let q = p.rotation.quaternion();
            for v in [t.x, t.y, t.z, q.w, q.i, q.j, q.k] {
                let _ = write!(s, ",{v}");
            }
        }
        None => s.push_str(",,,,,,,"),
    }
    let (e_m, e_deg) = r.estimate_error();
    let _ = write!(s, ",{e_m:.9},{e_deg:.6}");
    match r.prediction_error() {
        Some((p_m, p_deg)) => {
            let _ = write!(s, ",{p_m:.9},{p_deg:.6}");
        }
        None => s.push_str(",,"),
    }
    for p in r.sensed_points(rangers) {
        match p {
            Some(p) => {
                let _ = write!(s, ",{},{}", p.x, p.y);
            }
            None => s.push_str(",,"),
        }
    }
}

/// The columns [`poses_csv`] appends after `radius_m`.
pub const REPLAY_COLUMNS: [&str; 31] = [
    "phase",
    "turn_rad",
    "e1",
    "e2",
    "e3",
    "e4",
    "e5",
    "e6",
    "pred_x",
    "pred_y",
    "pred_z",
    "pred_qw",
    "pred_qx",
    "pred_qy",
    "pred_qz",
    "estimate_error_m",
    "estimate_error_deg",
    "prediction_error_m",
    "prediction_error_deg",
    "s1_x_m",
    "s1_y_m",
    "s2_x_m",
    "s2_y_m",
    "s3_x_m",
    "s3_y_m",
    "s4_x_m",
    "s4_y_m",
    "s5_x_m",
    "s5_y_m",
    "s6_x_m",
    "s6_y_m",
];

fn push_pose(s: &mut String, p: &Isometry3<f64>) {
    let t = p.translation.vector;
    let q = p.rotation.coords; // [x, y, z, w]
    let sign = if q[3] < 0.0 { -1.0 } else { 1.0 };
    let _ = write!(
        s,
        ",{:.7},{:.7},{:.7},{:.9},{:.9},{:.9},{:.9}",
        t.x,
        t.y,
        t.z,
        sign * q[3],
        sign * q[0],
        sign * q[1],
        sign * q[2]
    );
}

pub use stewart_climb::protocol::correction_name;

/// The summary's JSON object: the contract's keys, then the extra figures
/// ([`Summary::to_json`]).
pub fn summary_json(s: &Summary) -> Value {
    s.to_json()
}

/// `forces.csv`: after every step (the legs holding the moving ring, the clamp holding the
/// robot) and at every clamping (both rings clamped: held load plus fit-up).
pub fn forces_csv(rows: &[ForceRow]) -> String {
    let mut s = String::with_capacity(rows.len() * 110 + 64);
    s.push_str("time_s,semicycle,phase,ring,f1_n,f2_n,f3_n,f4_n,f5_n,f6_n,clamp_normal_n\n");
    for r in rows {
        let (phase, ring) = match r.phase {
            ForcePhase::Holding(m) => ("holding", m),
            ForcePhase::BothClamped(c) => ("both_clamped", c),
        };
        let _ = write!(s, "{:.3},{},{phase},{}", r.time, r.semicycle, ring.number());
        for f in &r.legs {
            let _ = write!(s, ",{f:.3}");
        }
        let _ = writeln!(s, ",{:.3}", r.clamp_normal_n);
    }
    s
}

/// `log.txt`: the run's events, one a line.
pub fn log_text(run: &ClimbRun) -> String {
    let mut s = String::new();
    for e in &run.events {
        let _ = writeln!(
            s,
            "t = {:9.2} s  semicycle {:4}  {}",
            e.time, e.semicycle, e.message
        );
    }
    s
}
