//! Forward dynamics against conservation laws and closed forms.

use nalgebra::{DVector, Matrix3, Vector3, Vector4};
use stewart_multibody::dynamics::{body_torque, point_force, Baumgarte};
use stewart_multibody::euler::{
    from_unit_quaternion, omega_body, p_dot_from_omega_body, rotation_matrix,
};
use stewart_multibody::integrate::State;
use stewart_multibody::{Body, BodyRef, Joint, Marker, System};

fn no_forces(n: usize) -> impl Fn(f64, &DVector<f64>, &DVector<f64>) -> DVector<f64> {
    move |_, _, _| DVector::zeros(n)
}

fn free_body_state(omega_body: Vector3<f64>, velocity: Vector3<f64>) -> State {
    let p = from_unit_quaternion(&nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1));
    let p_dot = p_dot_from_omega_body(&p, &omega_body);
    let mut q = DVector::zeros(7);
    let mut v = DVector::zeros(7);
    q.rows_mut(3, 4).copy_from(&p);
    v.rows_mut(0, 3).copy_from(&velocity);
    v.rows_mut(3, 4).copy_from(&p_dot);
    State {
        t: 0.0,
        q,
        q_dot: v,
    }
}

/// A tumbling asymmetric body (spin near its intermediate axis) keeps its kinetic energy
/// and angular momentum.
#[test]
fn free_rigid_body_conserves_energy_and_angular_momentum() {
    let mut sys = System::new(Vector3::zeros());
    sys.add_body(Body::new(3.0, Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3))).unwrap());
    let mut s = free_body_state(Vector3::new(0.05, 3.0, 0.05), Vector3::new(0.1, -0.2, 0.05));
    let e0 = sys.kinetic_energy(&s.q, &s.q_dot).unwrap();
    let (p0, h0) = sys.momentum(&s.q, &s.q_dot).unwrap();
    let forces = no_forces(7);
    let mut max_rotation_change: f64 = 0.0;
    let w_start = omega_body(
        &s.q.fixed_rows::<4>(3).into_owned(),
        &s.q_dot.fixed_rows::<4>(3).into_owned(),
    );
    for _ in 0..20_000 {
        sys.step_rk4(&mut s, 5e-4, &Baumgarte::default(), &forces)
            .unwrap();
        let w = omega_body(
            &s.q.fixed_rows::<4>(3).into_owned(),
            &s.q_dot.fixed_rows::<4>(3).into_owned(),
        );
        max_rotation_change = max_rotation_change.max((w - w_start).norm());
    }
    // The spin flips (intermediate-axis instability): the test exercises real tumbling.
    assert!(max_rotation_change > 3.0, "{max_rotation_change}");
    let e1 = sys.kinetic_energy(&s.q, &s.q_dot).unwrap();
    let (p1, h1) = sys.momentum(&s.q, &s.q_dot).unwrap();
    assert!(
        ((e1 - e0) / e0).abs() < 1e-9,
        "energy drift {}",
        (e1 - e0) / e0
    );
    assert!(
        (h1 - h0).norm() / h0.norm() < 1e-9,
        "momentum drift {}",
        (h1 - h0).norm() / h0.norm()
    );
    assert!((p1 - p0).norm() < 1e-12);
}

/// Under gravity a free body's total energy is constant and its momentum grows as m g t.
#[test]
fn free_body_under_gravity() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut sys = System::new(g);
    sys.add_body(Body::new(2.0, Matrix3::from_diagonal(&Vector3::new(0.3, 0.2, 0.1))).unwrap());
    let mut s = free_body_state(Vector3::new(1.0, -0.5, 2.0), Vector3::new(0.3, 0.0, 4.0));
    let total = |s: &State| {
        sys.kinetic_energy(&s.q, &s.q_dot).unwrap() + sys.potential_energy(&s.q).unwrap()
    };
    let e0 = total(&s);
    let (p0, _) = sys.momentum(&s.q, &s.q_dot).unwrap();
    let forces = no_forces(7);
    for _ in 0..2000 {
        sys.step_rk4(&mut s, 1e-3, &Baumgarte::default(), &forces)
            .unwrap();
    }
    assert!((total(&s) - e0).abs() < 1e-10 * e0.abs());
    let (p1, _) = sys.momentum(&s.q, &s.q_dot).unwrap();
    assert!((p1 - (p0 + g * 2.0 * s.t)).norm() < 1e-10);
}

/// A compound pendulum on a spherical joint: small-oscillation period
/// `T = 2π √((J + m L²) / (m g L)) (1 + θ0²/16)`.
#[test]
fn spherical_pendulum_matches_its_small_oscillation_period() {
    let (m, l, j, g) = (1.5, 0.4, 0.02, 9.81);
    let mut sys = System::new(Vector3::new(0.0, 0.0, -g));
    let b =
        sys.add_body(Body::new(m, Matrix3::from_diagonal(&Vector3::new(j, 0.03, 0.01))).unwrap());
    let s_pivot = Vector3::new(0.0, 0.0, l);
    sys.add_joint(Joint::Spherical {
        i: Marker::at(BodyRef::Ground, Vector3::zeros()),
        j: Marker::at(b, s_pivot),
    })
    .unwrap();
    let theta0: f64 = 0.01;
    let p = Vector4::new((theta0 / 2.0).cos(), (theta0 / 2.0).sin(), 0.0, 0.0);
    let r = -(rotation_matrix(&p) * s_pivot);
    let mut q = DVector::zeros(7);
    q.rows_mut(0, 3).copy_from(&r);
    q.rows_mut(3, 4).copy_from(&p);
    let mut s = State {
        t: 0.0,
        q,
        q_dot: DVector::zeros(7),
    };
    let forces = no_forces(7);
    let dt = 1e-3;
    let mut crossings = Vec::new();
    while crossings.len() < 3 {
        let y0 = s.q[1];
        sys.step_rk4(&mut s, dt, &Baumgarte::default(), &forces)
            .unwrap();
        let y1 = s.q[1];
        if y0 * y1 < 0.0 {
            crossings.push(s.t - dt * y1 / (y1 - y0));
        }
    }
    let period = crossings[2] - crossings[0];
    let t0 = 2.0 * std::f64::consts::PI * ((j + m * l * l) / (m * g * l)).sqrt();
    let expected = t0 * (1.0 + theta0 * theta0 / 16.0);
    // The next term of the series, 11 θ0⁴ / 3072, is 4·10⁻¹¹.
    assert!(
        ((period - expected) / expected).abs() < 1e-8,
        "{period} vs {expected}"
    );
    // The joint point stays on the pivot.
    let st = sys.body_state(&s.q, None, 0);
    assert!((st.r + rotation_matrix(&st.p) * s_pivot).norm() < 1e-12);
}

/// A double pendulum of two spherical joints swinging wide keeps its total energy.
#[test]
fn double_spherical_pendulum_conserves_energy() {
    let mut sys = System::new(Vector3::new(0.0, 0.0, -9.81));
    let inertia = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.002));
    let b1 = sys.add_body(Body::new(1.0, inertia).unwrap());
    let b2 = sys.add_body(Body::new(0.7, inertia).unwrap());
    let half = Vector3::new(0.0, 0.0, 0.25);
    sys.add_joint(Joint::Spherical {
        i: Marker::at(BodyRef::Ground, Vector3::zeros()),
        j: Marker::at(b1, half),
    })
    .unwrap();
    sys.add_joint(Joint::Spherical {
        i: Marker::at(b1, -half),
        j: Marker::at(b2, half),
    })
    .unwrap();
    // Both links horizontal along x, the second given a sideways velocity.
    let p = from_unit_quaternion(&nalgebra::UnitQuaternion::from_euler_angles(
        0.0,
        -std::f64::consts::FRAC_PI_2,
        0.0,
    ));
    let a = rotation_matrix(&p);
    let r1 = -(a * half);
    let r2 = r1 - a * half - a * half;
    let mut q = DVector::zeros(14);
    q.rows_mut(0, 3).copy_from(&r1);
    q.rows_mut(3, 4).copy_from(&p);
    q.rows_mut(7, 3).copy_from(&r2);
    q.rows_mut(10, 4).copy_from(&p);
    let mut v = DVector::zeros(14);
    v[8] = 0.5;
    let mut s = State {
        t: 0.0,
        q,
        q_dot: v,
    };
    sys.project(&mut s).unwrap();
    let total = |s: &State| {
        sys.kinetic_energy(&s.q, &s.q_dot).unwrap() + sys.potential_energy(&s.q).unwrap()
    };
    let e0 = total(&s);
    let scale = 1.7 * 9.81 * 0.5; // m g L, the energy scale of the swing
    let forces = no_forces(14);
    for _ in 0..3000 {
        sys.step_rk4(&mut s, 5e-4, &Baumgarte::default(), &forces)
            .unwrap();
    }
    assert!(
        ((total(&s) - e0) / scale).abs() < 1e-9,
        "{}",
        (total(&s) - e0) / scale
    );
    assert!(sys.phi(&s.q).unwrap().amax() < 1e-12);
}

/// A torque on a body at rest gives `J' ω̇' = n'`; a force at a point gives the
/// generalized force of its virtual work.
#[test]
fn applied_torque_and_point_force() {
    let inertia = Matrix3::new(0.3, 0.01, 0.0, 0.01, 0.2, 0.02, 0.0, 0.02, 0.1);
    let mut sys = System::new(Vector3::zeros());
    sys.add_body(Body::new(2.0, inertia).unwrap());
    let s = free_body_state(Vector3::zeros(), Vector3::zeros());
    let st = sys.body_state(&s.q, None, 0);
    let torque = Vector3::new(0.2, -0.1, 0.4);
    let applied = DVector::from_column_slice(body_torque(&st, &torque).as_slice());
    let acc = sys
        .accelerations(&s.q, &s.q_dot, &applied, &Baumgarte::default())
        .unwrap();
    let w_dot = stewart_multibody::euler::l_matrix(&st.p) * acc.q_ddot.fixed_rows::<4>(3) * 2.0;
    let expected = inertia.try_inverse().unwrap() * (rotation_matrix(&st.p).transpose() * torque);
    assert!((w_dot - expected).norm() < 1e-12);

    // Point force: Q = ∂(F · P)/∂q by central differences of the point.
    let s_local = Vector3::new(0.1, -0.3, 0.2);
    let force = Vector3::new(1.0, 2.0, -0.5);
    let gen = point_force(&st, &s_local, &force);
    let work = |q: &DVector<f64>| {
        let b = sys.body_state(q, None, 0);
        force.dot(&(b.r + rotation_matrix(&b.p) * s_local))
    };
    for c in 0..7 {
        let mut dq = DVector::zeros(7);
        dq[c] = 1e-6;
        let fd = (work(&(&s.q + &dq)) - work(&(&s.q - &dq))) / 2e-6;
        assert!((gen[c] - fd).abs() < 1e-8);
    }
}

#[test]
fn bad_dynamics_input_is_an_error() {
    let mut sys = System::new(Vector3::zeros());
    sys.add_body(Body::unit());
    let mut s = free_body_state(Vector3::zeros(), Vector3::zeros());
    let forces = no_forces(7);
    assert!(sys
        .step_rk4(&mut s, -1e-3, &Baumgarte::default(), &forces)
        .is_err());
    assert!(sys
        .step_rk4(&mut s, f64::NAN, &Baumgarte::default(), &forces)
        .is_err());
    let wrong = no_forces(3);
    assert!(sys
        .step_rk4(&mut s, 1e-3, &Baumgarte::default(), &wrong)
        .is_err());
    assert!(sys.kinetic_energy(&s.q, &DVector::zeros(6)).is_err());
    let bad = Baumgarte {
        alpha: f64::NAN,
        beta: 1.0,
    };
    assert!(sys
        .accelerations(&s.q, &s.q_dot, &DVector::zeros(7), &bad)
        .is_err());
    assert!(Body::new(
        1.0,
        Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    )
    .is_err());
}
