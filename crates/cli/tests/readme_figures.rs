//! The figures README.md and the docs quote from a built-in job are the job's own: each is
//! recomputed here from the command's JSON and looked up, as written, in the text, so a
//! change that moves a figure fails until the text moves with it.

mod common;

use common::{json_stdout, stewart};

fn read(doc: &str) -> String {
    std::fs::read_to_string(format!("{}/../../{doc}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn quoted(doc: &str, text: &str, figure: &str) {
    assert!(
        text.contains(figure),
        "{doc} does not quote the run's figure {figure:?}"
    );
}

#[test]
fn the_palm_climb_s_forces_are_the_ones_quoted() {
    let v = json_stdout(stewart().args(["climb", "--json"]));
    let sizing = &v["sizing"];
    let legs = sizing["legs"].as_array().unwrap();
    let each = |key: &str| -> Vec<f64> { legs.iter().map(|l| l[key].as_f64().unwrap()).collect() };
    let lo = |v: &[f64]| v.iter().cloned().fold(f64::MAX, f64::min);
    let hi = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
    let force = each("peak_force_n");
    let power = each("peak_power_w");
    let clamp = sizing["peak_clamp_normal_force_n"].as_f64().unwrap();
    let speed = sizing["peak_leg_speed_m_per_s"].as_f64().unwrap();
    let readme = read("README.md");
    quoted(
        "README.md",
        &readme,
        &format!("legs up to {:.0} N", hi(&force)),
    );
    quoted(
        "README.md",
        &readme,
        &format!("clamps pressing up to {clamp:.0} N"),
    );
    quoted(
        "README.md",
        &readme,
        &format!("{:.0} mm/s, {:.1} W", speed * 1e3, hi(&power)),
    );
    let climb = read("docs/climb.md");
    quoted(
        "docs/climb.md",
        &climb,
        &format!("clamp normal force up to\n{clamp:.0} N"),
    );
    quoted(
        "docs/climb.md",
        &climb,
        &format!("legs up to {:.0}–{:.0} N", lo(&force), hi(&force)),
    );
    quoted(
        "docs/climb.md",
        &climb,
        &format!("peak power {:.1}–{:.1} W per leg", lo(&power), hi(&power)),
    );
    // W/μ: the robot's weight over the pads' friction, the clamps' need on an upright trunk.
    let weight = 38.0 * 9.81;
    quoted(
        "README.md",
        &readme,
        &format!("clamps need {:.0} N (W/μ)", weight / 0.5),
    );
}

/// The uncontrolled car's motion under the reference wind (600 s, seed 1), which README
/// quotes as peaks from its rest pose, and the default controller's receivers.
#[test]
#[ignore = "two 600 s suspension runs, run in release"]
fn the_reference_wind_s_figures_are_the_ones_quoted() {
    let none = json_stdout(stewart().args(["suspension", "--controller", "none", "--json"]));
    let peak_m = none["base"]["peak_position_m"].as_f64().unwrap();
    let peak_deg = none["base"]["peak_orientation_deg"].as_f64().unwrap();
    let readme = read("README.md");
    quoted(
        "README.md",
        &readme,
        &format!("peaks of {peak_m:.2} m and {peak_deg:.2}° from its rest pose"),
    );
    let fused = json_stdout(stewart().args(["suspension", "--json"]));
    let p = &fused["platform"];
    quoted(
        "README.md",
        &readme,
        &format!(
            "`fused` controller: {:.2} mm, {:.4}° RMS",
            p["rms_position_error_m"].as_f64().unwrap() * 1e3,
            p["rms_orientation_error_deg"].as_f64().unwrap()
        ),
    );
}
