//! The time series of a run as CSV.

use std::fmt::Write;
use stewart_suspension::sim::{Record, Run};

/// One line per recorded sample. Leg forces `f1_n … f6_n` count tension positive, as the
/// climb's `forces.csv`, `ik --wrench` and the sizing tables' `peak_pull_n` do (the
/// simulation's own actuator forces count extension positive: they are negated here).
pub fn csv(records: &[Record]) -> String {
    let mut s = String::with_capacity(records.len() * 400 + 512);
    s.push_str(
        "time_s,base_dx_m,base_dy_m,base_dz_m,base_rx_deg,base_ry_deg,base_rz_deg,\
         platform_ex_m,platform_ey_m,platform_ez_m,platform_rx_deg,platform_ry_deg,platform_rz_deg,\
         l1_m,l2_m,l3_m,l4_m,l5_m,l6_m,f1_n,f2_n,f3_n,f4_n,f5_n,f6_n,min_cable_tension_n,\
         wind_x_mps,wind_y_mps,wind_z_mps\n",
    );
    for r in records {
        let _ = write!(s, "{:.4}", r.time);
        for v in r
            .base_offset
            .iter()
            .chain(&r.base_rotation_deg)
            .chain(&r.platform_error)
            .chain(&r.platform_rotation_error_deg)
            .chain(&r.lengths)
        {
            let _ = write!(s, ",{v:.9}");
        }
        for f in r.forces {
            let _ = write!(s, ",{:.3}", tension(f));
        }
        for v in std::iter::once(&r.min_tension).chain(&r.wind) {
            let _ = write!(s, ",{v:.3}");
        }
        s.push('\n');
    }
    s
}

/// An actuator force (extension positive) as the tension it puts in its leg.
fn tension(extending: f64) -> f64 {
    // `0.0 - x` keeps a zero force `0` (not `-0`) in the table.
    0.0 - extending
}

/// Base and receiver displacement magnitudes of every controller, side by side.
pub fn compare_csv(runs: &[Run]) -> String {
    let mut s = String::from("time_s");
    for r in runs {
        let c = &r.summary.controller;
        let _ = write!(
            s,
            ",{c}_base_m,{c}_base_deg,{c}_platform_error_m,{c}_platform_error_deg"
        );
    }
    s.push('\n');
    let n = runs.iter().map(|r| r.records.len()).min().unwrap_or(0);
    let norm = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for k in 0..n {
        let _ = write!(s, "{:.4}", runs[0].records[k].time);
        for r in runs {
            let x = &r.records[k];
            let _ = write!(
                s,
                ",{:.9},{:.9},{:.9},{:.9}",
                norm(&x.base_offset),
                norm(&x.base_rotation_deg),
                norm(&x.platform_error),
                norm(&x.platform_rotation_error_deg)
            );
        }
        s.push('\n');
    }
    s
}
