//! Joint equations of the general constraint library: analytic Jacobians against finite
//! differences, `γ` against the second derivative along a motion, and position analysis.

use nalgebra::{DVector, Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_multibody::{position, Body, BodyRef, Joint, Marker, MultibodyError, System};

fn vec3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

fn marker(rng: &mut ChaCha8Rng, body: BodyRef) -> Marker {
    Marker::new(body, vec3(rng), vec3(rng), vec3(rng)).unwrap()
}

/// Random coordinates with Euler parameters of norm between 0.8 and 1.2: the Jacobian is
/// the exact derivative of `φ` everywhere, not only on the unit sphere.
fn random_q(rng: &mut ChaCha8Rng, bodies: usize) -> DVector<f64> {
    let mut q = DVector::zeros(7 * bodies);
    for k in 0..bodies {
        let r = vec3(rng);
        let p = Vector4::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let p = p / p.norm() * rng.random_range(0.8..1.2);
        q.rows_mut(7 * k, 3).copy_from(&r);
        q.rows_mut(7 * k + 3, 4).copy_from(&p);
    }
    q
}

type JointMaker = fn(Marker, Marker) -> Joint;

fn all_joint_kinds() -> Vec<(&'static str, JointMaker)> {
    vec![
        ("spherical", |i, j| Joint::Spherical { i, j }),
        ("universal", |i, j| Joint::Universal { i, j }),
        ("translational", |i, j| Joint::Translational { i, j }),
        ("point on line", |line, point| Joint::PointOnLine {
            line,
            point,
        }),
        ("axial distance", |line, point| Joint::AxialDistance {
            line,
            point,
            distance: 0.37,
        }),
        ("perpendicular", |i, j| Joint::Perpendicular { i, j }),
    ]
}

/// One system per joint kind, body–body and ground–body, each Jacobian column checked.
#[test]
fn every_joint_jacobian_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let h = 1e-6;
    for (name, make) in all_joint_kinds() {
        for first in [BodyRef::Body(0), BodyRef::Ground] {
            for _ in 0..10 {
                let mut sys = System::new(Vector3::zeros());
                sys.add_body(Body::unit());
                sys.add_body(Body::unit());
                sys.add_joint(make(
                    marker(&mut rng, first),
                    marker(&mut rng, BodyRef::Body(1)),
                ))
                .unwrap();
                let q = random_q(&mut rng, 2);
                let jac = sys.jacobian(&q).unwrap();
                for c in 0..q.len() {
                    let mut dq = DVector::zeros(q.len());
                    dq[c] = h;
                    let fd =
                        (sys.phi(&(&q + &dq)).unwrap() - sys.phi(&(&q - &dq)).unwrap()) / (2.0 * h);
                    let err = (jac.column(c) - fd).amax();
                    assert!(err < 1e-8, "{name}: column {c} differs by {err}");
                }
            }
        }
    }
}

/// Along `q(t) = q + t v` (so `q̈ = 0`), `d²φ/dt² = −γ(q, v)`.
#[test]
fn every_joint_gamma_is_minus_the_second_derivative_along_a_straight_motion() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let h = 1e-4;
    for (name, make) in all_joint_kinds() {
        for first in [BodyRef::Body(0), BodyRef::Ground] {
            for _ in 0..10 {
                let mut sys = System::new(Vector3::zeros());
                sys.add_body(Body::unit());
                sys.add_body(Body::unit());
                sys.add_joint(make(
                    marker(&mut rng, first),
                    marker(&mut rng, BodyRef::Body(1)),
                ))
                .unwrap();
                let q = random_q(&mut rng, 2);
                let v = random_q(&mut rng, 2);
                let phi = |t: f64| sys.phi(&(&q + &v * t)).unwrap();
                let second = (phi(h) - phi(0.0) * 2.0 + phi(-h)) / (h * h);
                let gamma = sys.gamma(&q, &v).unwrap();
                let err = (second + gamma).amax();
                assert!(err < 1e-6, "{name}: gamma differs by {err}");
            }
        }
    }
}

#[test]
fn equation_counts_follow_the_joint_kinds() {
    let m = Marker::at(BodyRef::Ground, Vector3::zeros());
    let counts: Vec<usize> = all_joint_kinds()
        .iter()
        .map(|(_, make)| make(m, m).equation_count())
        .collect();
    assert_eq!(counts, vec![3, 4, 5, 2, 1, 1]);
}

/// One body held to a fixed guide along x by `joint` (guide marker, slider marker) and
/// driven to `distance` along the guide by an axial-distance driver.
fn driven_slider(joint: impl Fn(Marker, Marker) -> Joint, distance: f64) -> System {
    let mut sys = System::new(Vector3::zeros());
    let b = sys.add_body(Body::unit());
    let guide = Marker::new(
        BodyRef::Ground,
        Vector3::zeros(),
        Vector3::x(),
        Vector3::y(),
    )
    .unwrap();
    let slider = Marker::new(b, Vector3::zeros(), Vector3::x(), Vector3::y()).unwrap();
    sys.add_joint(joint(guide, slider)).unwrap();
    sys.add_joint(Joint::AxialDistance {
        line: guide,
        point: slider,
        distance,
    })
    .unwrap();
    sys
}

/// A slider on a fixed guide along x, driven to 0.25 m: the only solution near the
/// guess has the slider's origin at (0.25, 0, 0) and no rotation.
#[test]
fn translational_joint_with_driver_assembles_to_the_driven_position() {
    let sys = driven_slider(|i, j| Joint::Translational { i, j }, 0.25);
    assert_eq!(sys.constraint_count(), sys.coordinate_count());
    let q0 = DVector::from_vec(vec![0.2, 0.03, -0.02, 0.99, 0.05, -0.04, 0.03]);
    let sol = position::solve(&sys, &q0, &Default::default()).unwrap();
    assert!(sol.residual <= 1e-13);
    let expected = DVector::from_vec(vec![0.25, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    assert!((&sol.q - expected).amax() < 1e-12, "{}", sol.q);
    assert!(sol.iterations <= 8);
}

/// A body on a spherical joint has 3 free rotations: the least-norm Newton step lands on
/// the constraint manifold with the joint point coinciding.
#[test]
fn underdetermined_system_reaches_the_manifold() {
    let mut sys = System::new(Vector3::zeros());
    let b = sys.add_body(Body::unit());
    let s = Vector3::new(0.1, -0.2, 0.3);
    let pivot = Vector3::new(1.0, 2.0, 3.0);
    sys.add_joint(Joint::Spherical {
        i: Marker::at(BodyRef::Ground, pivot),
        j: Marker::at(b, s),
    })
    .unwrap();
    let q0 = DVector::from_vec(vec![0.8, 2.1, 2.9, 0.9, 0.2, 0.1, -0.3]);
    let sol = position::solve(&sys, &q0, &Default::default()).unwrap();
    let st = sys.body_state(&sol.q, None, 0);
    let joint_point = st.r + stewart_multibody::euler::rotation_matrix(&st.p) * s;
    assert!((joint_point - pivot).norm() < 1e-13);
    assert!((st.p.norm() - 1.0).abs() < 1e-13);
}

#[test]
fn bad_systems_and_inputs_are_errors() {
    let mut sys = System::new(Vector3::zeros());
    let b = sys.add_body(Body::unit());
    let on_b = Marker::at(b, Vector3::zeros());
    let missing = Marker::at(BodyRef::Body(3), Vector3::zeros());
    assert!(matches!(
        sys.add_joint(Joint::Spherical {
            i: on_b,
            j: missing
        }),
        Err(MultibodyError::UnknownBody { index: 3, .. })
    ));
    assert!(sys
        .add_joint(Joint::Spherical { i: on_b, j: on_b })
        .is_err());
    let nan = Marker::at(BodyRef::Ground, Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        sys.add_joint(Joint::Spherical { i: nan, j: on_b }),
        Err(MultibodyError::NonFinite { .. })
    ));
    assert!(Marker::new(
        BodyRef::Ground,
        Vector3::zeros(),
        Vector3::x(),
        Vector3::x() * 2.0
    )
    .is_err());
    assert!(Marker::new(
        BodyRef::Ground,
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::x()
    )
    .is_err());
    assert!(matches!(
        sys.phi(&DVector::zeros(5)),
        Err(MultibodyError::WrongSize {
            got: 5,
            expected: 7,
            ..
        })
    ));
    let mut q = DVector::zeros(7);
    q[4] = f64::INFINITY;
    assert!(sys.jacobian(&q).is_err());
    assert!(sys.set_distance(0, 1.0).is_err());
}

/// Two contradictory drivers on one slider cannot be met: a clear error, not a panic.
#[test]
fn inconsistent_constraints_do_not_converge() {
    // A spherical joint pins the slider's origin to the guide's, the driver wants it
    // 0.5 m along the guide.
    let sys = driven_slider(|i, j| Joint::Spherical { i, j }, 0.5);
    let q0 = DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let err = position::solve(&sys, &q0, &Default::default()).unwrap_err();
    assert!(matches!(
        err,
        MultibodyError::NotConverged { .. } | MultibodyError::Singular { .. }
    ));
}
