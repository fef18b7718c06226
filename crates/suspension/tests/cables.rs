//! The heavy cables: the elastic catenary against its limits (the taut string, the
//! inextensible catenary), its energy against its force, the design cables against an
//! independent integration of the cable's shape, and the damping of the lowest mode.

mod common;

use nalgebra::Vector3;
use stewart_suspension::body::BodyState;
use stewart_suspension::cable::{Cable, CableKind};
use stewart_suspension::catenary::Catenary;

fn cable(weight: f64) -> Cable {
    Cable {
        kind: CableKind::Suspension,
        anchor: Vector3::new(240.0, -150.0, 180.0),
        attachment: Vector3::new(1.0, 0.5, 0.2),
        unstretched: 330.0,
        ea: 1e8,
        weight,
        damping: 0.0,
        warm: None,
    }
}

#[test]
fn weightless_limit_is_the_straight_spring() {
    let car = BodyState::at_rest(&nalgebra::Isometry3::translation(0.3, -0.2, 0.1)).snapshot();
    let straight = cable(0.0).state(&car).unwrap();
    let light = cable(1e-6).state(&car).unwrap();
    // The straight spring by hand: T = EA (L − L₀)/L₀ along the chord.
    let d = cable(0.0).anchor - car.point(&cable(0.0).attachment);
    let t = 1e8 * (d.norm() - 330.0) / 330.0;
    let by_hand = d / d.norm() * t;
    assert!(t > 1e5, "the test cable must be taut ({t} N)");
    assert!((straight.force - by_hand).norm() < 1e-9 * t);
    let rel = (light.force - by_hand).norm() / t;
    println!("w = 1e-6 N/m against the straight spring: {rel:.2e}");
    // The weight changes the end force by about wL/T.
    assert!(rel < 1e-8, "{rel:e}");
    let e_straight = cable(0.0).energy(&car).unwrap();
    let e_light = cable(1e-6).energy(&car).unwrap() - 1e-6 * 330.0 * 180.0;
    assert!(
        (e_light / e_straight - 1.0).abs() < 1e-7,
        "{e_light} J vs {e_straight} J"
    );
}

#[test]
fn inextensible_limit_matches_the_classical_catenary() {
    // z = a cosh((x − x_v)/a) through (0, 0) and (l, h) with a = H/w: the length is
    // L² = h² + (2a sinh(l/2a))², the vertex x_v = l/2 − a asinh(h / (2a sinh(l/2a))),
    // and the end force at x = 0 is (H, H sinh(−x_v/a)).
    let (l, h, w): (f64, f64, f64) = (298.0, 129.5, 294.3);
    for horizontal in [5e4f64, 2e5, 1e6] {
        let a = horizontal / w;
        let s = (l / (2.0 * a)).sinh();
        let length = (h * h + (2.0 * a * s).powi(2)).sqrt();
        let xv = 0.5 * l - a * (h / (2.0 * a * s)).asinh();
        let v = horizontal * (-xv / a).sinh();
        let cat = Catenary {
            unstretched: length,
            ea: 1e22,
            weight: w,
        };
        let f = cat.solve(l, h, None).expect("solves");
        println!(
            "H {horizontal:.0} N: {:.6} N, V {v:.6} N: {:.6} N",
            f.horizontal, f.vertical
        );
        assert!((f.horizontal / horizontal - 1.0).abs() < 1e-9);
        assert!((f.vertical - v).abs() < 1e-9 * horizontal);
    }
}

#[test]
fn catenary_potential_is_the_potential_of_its_end_force() {
    let cat = Catenary {
        unstretched: 330.0,
        ea: 1e8,
        weight: 294.3,
    };
    let (l, h) = (298.0, 129.5);
    let psi = |l: f64, h: f64| {
        let f = cat.solve(l, h, None).unwrap();
        cat.potential(l, h, &f)
    };
    let f = cat.solve(l, h, None).unwrap();
    let d = 1e-4;
    let dl = (psi(l + d, h) - psi(l - d, h)) / (2.0 * d);
    let dh = (psi(l, h + d) - psi(l, h - d)) / (2.0 * d);
    println!(
        "dΨ/dl {dl:.4} vs H {:.4}, dΨ/dh {dh:.4} vs V {:.4}",
        f.horizontal, f.vertical
    );
    assert!((dl / f.horizontal - 1.0).abs() < 1e-6);
    assert!((dh - f.vertical).abs() < 1e-6 * f.horizontal);
    // The flexibility against central differences of the span.
    let (_, flex) = cat.span(f.horizontal, f.vertical);
    let e = 1.0;
    let (sp, _) = cat.span(f.horizontal + e, f.vertical);
    let (sm, _) = cat.span(f.horizontal - e, f.vertical);
    let (tp, _) = cat.span(f.horizontal, f.vertical + e);
    let (tm, _) = cat.span(f.horizontal, f.vertical - e);
    let fd = nalgebra::Matrix2::from_columns(&[(sp - sm) / (2.0 * e), (tp - tm) / (2.0 * e)]);
    assert!((fd - flex).norm() < 1e-7 * flex.norm(), "{fd} vs {flex}");
    assert!((flex[(0, 1)] - flex[(1, 0)]).abs() < 1e-15 * flex.norm());
}

/// The end of a cable integrated from the car along `s` with the end force `(H, V)`:
/// `dx/ds = (H/T)(1 + T/EA)`, `dz/ds = ((V + ws)/T)(1 + T/EA)` (Simpson's rule).
fn integrate(c: &Cable, horizontal: f64, vertical: f64) -> (f64, f64) {
    let n = 20_000;
    let ds = c.unstretched / n as f64;
    let f = |s: f64| {
        let vz = vertical + c.weight * s;
        let t = horizontal.hypot(vz);
        let stretch = 1.0 + t / c.ea;
        (horizontal / t * stretch, vz / t * stretch)
    };
    let (mut x, mut z) = (0.0, 0.0);
    for k in 0..=n {
        let wgt = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (dx, dz) = f(k as f64 * ds);
        x += wgt * dx;
        z += wgt * dz;
    }
    (x * ds / 3.0, z * ds / 3.0)
}

#[test]
fn design_cables_reach_their_anchors_and_hold_the_car() {
    let s = common::reference();
    let sys = common::system(&s);
    let car = BodyState::at_rest(&sys.design.car).snapshot();
    let mut force = Vector3::zeros();
    let mut moment = Vector3::zeros();
    for c in &sys.model.cables {
        let st = c.state(&car).unwrap();
        let p = car.point(&c.attachment);
        let d = c.anchor - p;
        let e = Vector3::new(d.x, d.y, 0.0).normalize();
        let (hh, v) = (st.elastic.dot(&e), st.elastic.z);
        let (x, z) = integrate(c, hh, v);
        let miss = (x - d.xy().norm()).hypot(z - d.z);
        assert!(
            miss < 1e-8,
            "{:?} cable misses its anchor by {miss:e} m",
            c.kind
        );
        force += st.elastic;
        moment += (p - sys.design.car.translation.vector).cross(&st.elastic);
    }
    // The cables carry the whole assembly: the car, the legs, the platform.
    let weight = sys.model.total_mass() * s.environment.gravity;
    let platform = sys.design.platform.translation.vector - sys.design.car.translation.vector;
    println!("cable force {force:?}, weight {weight:.1} N");
    assert!((force.z / weight - 1.0).abs() < 1e-9);
    assert!(force.xy().norm() < 1e-9 * weight);
    // The assembly's centre of mass sits under the car's on the axis: no moment.
    assert!(platform.xy().norm() < 1e-9);
    assert!(moment.norm() < 1e-8 * weight);
}

#[test]
fn lowest_mode_has_the_scenarios_damping_ratio() {
    let s = common::reference();
    let sys = common::system(&s);
    let zeta = s.environment.cable_damping_ratio;
    println!("modal damping {:?}", sys.modes.damping);
    assert!(
        (sys.modes.damping[0] / zeta - 1.0).abs() < 1e-9,
        "{} vs {zeta}",
        sys.modes.damping[0]
    );
}

#[test]
fn slack_and_steep_catenaries_solve_from_a_cold_start() {
    // From nearly taut to three times the chord, rising, level and falling, short spans.
    let mut worst = 0.0f64;
    for (l, h) in [
        (300.0, 180.0),
        (300.0, 0.0),
        (150.0, -150.0),
        (5.0, 200.0),
        (200.0, -20.0),
    ] {
        let chord = f64::hypot(l, h);
        for ratio in [0.999, 1.0, 1.001, 1.05, 1.5, 3.0] {
            for (ea, weight) in [(1e8, 294.3), (2.4e7, 12.8), (4e8, 1e-3)] {
                let cat = Catenary {
                    unstretched: chord * ratio,
                    ea,
                    weight,
                };
                let f = cat
                    .solve(l, h, None)
                    .unwrap_or_else(|| panic!("l {l}, h {h}, L0/chord {ratio}, w {weight}"));
                let (span, _) = cat.span(f.horizontal, f.vertical);
                let miss = (span - nalgebra::Vector2::new(l, h)).norm();
                worst = worst.max(miss / chord);
                assert!(f.horizontal > 0.0);
            }
        }
    }
    println!("worst span residual {worst:.2e} of the chord");
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn flat_catenary_stiffness_is_ernsts_at_small_sag() {
    // Ernst: k = (EA/l) / (1 + (wl)² EA / (12 T³)) for a level span of small sag (the
    // inextensible parabola's dl/dH = w²l³/(12H³) in series with l/EA); the elastic
    // catenary differs by the sag's and the strain's higher orders (sag/span 1/50, 1/160).
    let (l, ea, w): (f64, f64, f64) = (300.0, 1e8, 50.0);
    for horizontal in [1e5, 3e5] {
        // Unstretched length for about this H: the span shortened by the stretch, plus
        // the parabola's excess arc w²l³/(24H²).
        let cat = Catenary {
            unstretched: l / (1.0 + horizontal / ea) + l * (w * l / horizontal).powi(2) / 24.0,
            ea,
            weight: w,
        };
        let f = cat.solve(l, 0.0, None).unwrap();
        let k = f.flexibility.try_inverse().unwrap()[(0, 0)];
        let ernst =
            stewart_suspension::cable::ernst_stiffness(ea, w / 9.81, 9.81, l, f.horizontal) / l;
        println!(
            "H {:.0} N: catenary {k:.1} N/m, Ernst {ernst:.1} N/m",
            f.horizontal
        );
        assert!((k / ernst - 1.0).abs() < 1e-2, "{k} vs {ernst}");
    }
}
