//! Static equilibrium under gravity against hand calculations for the symmetric layout.

mod common;

use nalgebra::Vector3;
use stewart_suspension::cable::CableKind;
use stewart_suspension::statics::{equilibrium, Hold};

/// Sine of a cable's elevation at the design position (chord from attachment to anchor).
fn chord(s: &stewart_suspension::config::Scenario, i: usize) -> (Vector3<f64>, f64) {
    let c = &s.cables[i];
    let p = Vector3::from(s.car.position) + Vector3::from(c.attachment);
    let d = Vector3::from(c.anchor) - p;
    (d / d.norm(), d.norm())
}

#[test]
fn symmetric_layout_tensions_match_the_vertical_balance() {
    let s = common::reference();
    let sys = common::system(&s);
    let weight = sys.model.total_mass() * s.environment.gravity;
    assert!(
        (sys.model.total_mass() - 30_000.0).abs() < 1.0,
        "suspended mass {}",
        sys.model.total_mass()
    );
    // 8 T sinθ = W + Σ T_st (−sinφ_st), every suspension cable at the same elevation.
    let mut pull_down = 0.0;
    let mut sin_up = Vec::new();
    for (i, c) in s.cables.iter().enumerate() {
        let (u, _) = chord(&s, i);
        match c.kind {
            CableKind::Stabilizing => pull_down += c.pretension.unwrap() * (-u.z),
            CableKind::Suspension => sin_up.push(u.z),
        }
    }
    let expected = (weight + pull_down) / (sin_up.len() as f64 * sin_up[0]);
    for (i, c) in s.cables.iter().enumerate() {
        if c.kind == CableKind::Suspension {
            let t = sys.design_tensions[i];
            assert!(
                (t / expected - 1.0).abs() < 1e-9,
                "cable {i}: {t} N, hand calculation {expected} N"
            );
        }
    }
    // The cut cables hold the car exactly at its design position in still air.
    let d = sys.design.car.translation.vector - Vector3::from(s.car.position);
    assert!(d.norm() < 1e-9, "design equilibrium off by {d}");
    assert!(sys.design.car.rotation.angle() < 1e-9);
}

#[test]
fn heavier_car_sags_by_the_hand_calculated_vertical_stiffness() {
    let s = common::reference();
    let sys = common::system(&s);
    // k_z = Σ k_i sin²θ_i + (T_i / L_i) cos²θ_i for a purely vertical displacement of a
    // symmetric layout (axial plus geometric stiffness of every cable).
    let mut kz = 0.0;
    for (i, c) in sys.model.cables.iter().enumerate() {
        let (u, l) = chord(&s, i);
        let t = sys.design_tensions[i];
        kz += c.stiffness * u.z * u.z + t / l * (1.0 - u.z * u.z);
    }
    let dm = 100.0;
    let mut model = sys.model.clone();
    model.car.mass += dm;
    let eq = equilibrium(
        &model,
        &sys.design.car,
        &sys.design.platform,
        &Hold::Locked(sys.nominal_lengths),
        &Vector3::zeros(),
    )
    .unwrap();
    let sag = sys.design.car.translation.vector.z - eq.car.translation.vector.z;
    let expected = dm * s.environment.gravity / kz;
    println!("sag {sag:.6e} m, hand calculation {expected:.6e} m");
    assert!(
        (sag / expected - 1.0).abs() < 1e-2,
        "sag {sag} m, expected {expected} m"
    );
    let drift = (eq.car.translation.vector.xy() - sys.design.car.translation.vector.xy()).norm();
    assert!(drift < 1e-6 * sag.abs().max(1e-3), "sideways drift {drift}");
}
