//! Static equilibrium under gravity against hand calculations for the symmetric layout.

mod common;

use nalgebra::Vector3;
use stewart_suspension::body::BodyState;
use stewart_suspension::cable::CableKind;
use stewart_suspension::statics::{equilibrium, Hold};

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
    // 8 V = W + Σ (−V_st): every suspension cable lifts the car by the same vertical end
    // force V (its catenary's, with its own weight), the stabilizers pull it down.
    let car = BodyState::at_rest(&sys.design.car).snapshot();
    let mut pull_down = 0.0;
    let mut lift = Vec::new();
    for (i, c) in sys.model.cables.iter().enumerate() {
        let f = c.state(&car).unwrap().elastic;
        match c.kind {
            CableKind::Stabilizing => {
                pull_down -= f.z;
                let t = s.cables[i].pretension.unwrap();
                assert!(
                    (f.norm() / t - 1.0).abs() < 1e-12,
                    "stabilizer {i}: {} N",
                    f.norm()
                );
            }
            CableKind::Suspension => lift.push(f.z),
        }
    }
    let expected = (weight + pull_down) / lift.len() as f64;
    for v in &lift {
        assert!(
            (v / expected - 1.0).abs() < 1e-9,
            "vertical pull {v} N, hand calculation {expected} N"
        );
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
    // k_z = Σ ∂V/∂h for a purely vertical displacement of a symmetric layout: the (h, h)
    // entry of each catenary's end stiffness, the inverse of Irvine's flexibility (the
    // horizontal changes cancel by symmetry).
    let car = BodyState::at_rest(&sys.design.car).snapshot();
    let kz: f64 = sys
        .model
        .cables
        .iter()
        .map(|c| c.warm_start_at(&car).unwrap().stiffness[(1, 1)])
        .sum();
    let dm = 10.0;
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
        (sag / expected - 1.0).abs() < 1e-3,
        "sag {sag} m, expected {expected} m"
    );
    let drift = (eq.car.translation.vector.xy() - sys.design.car.translation.vector.xy()).norm();
    assert!(drift < 1e-6 * sag.abs().max(1e-3), "sideways drift {drift}");
}
