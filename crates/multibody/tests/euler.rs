//! Euler-parameter primitives against nalgebra, finite differences and identities.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_multibody::euler::*;

fn random_unit_p(rng: &mut ChaCha8Rng) -> Vector4<f64> {
    let v = Vector4::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    v / v.norm()
}

fn random_vec3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

#[test]
fn rotation_is_orthonormal_with_unit_determinant() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..200 {
        let a = rotation_matrix(&random_unit_p(&mut rng));
        assert!((a.transpose() * a - Matrix3::identity()).norm() < 1e-14);
        assert!((a.determinant() - 1.0).abs() < 1e-14);
    }
}

#[test]
fn rotation_agrees_with_nalgebra_quaternion() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..200 {
        let p = random_unit_p(&mut rng);
        let q = to_unit_quaternion(&p).unwrap();
        let diff = rotation_matrix(&p) - q.to_rotation_matrix().into_inner();
        assert!(diff.norm() < 1e-14, "{diff}");
    }
}

#[test]
fn rotation_about_z_is_the_textbook_matrix() {
    let theta: f64 = 0.7;
    let p = Vector4::new((theta / 2.0).cos(), 0.0, 0.0, (theta / 2.0).sin());
    let (c, s) = (theta.cos(), theta.sin());
    let expected = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    assert!((rotation_matrix(&p) - expected).norm() < 1e-15);
}

#[test]
fn a_equals_g_l_transpose_and_identities_hold() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..100 {
        let p = random_unit_p(&mut rng);
        let (g, l) = (g_matrix(&p), l_matrix(&p));
        assert!((rotation_matrix(&p) - g * l.transpose()).norm() < 1e-14);
        assert!((g * g.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((l * l.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((g * p).norm() < 1e-15);
        assert!((l * p).norm() < 1e-15);
    }
}

/// Angular velocities from `2 G ṗ` and `2 L ṗ` against the finite-difference
/// `Ȧ Aᵀ = ω̃` and `Aᵀ Ȧ = ω̃'` along a unit-norm path `p(t) = normalize(p + t v)`.
#[test]
fn angular_velocities_match_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let h = 1e-6;
    for _ in 0..50 {
        let p = random_unit_p(&mut rng);
        let raw = Vector4::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let p_dot = raw - p * p.dot(&raw); // tangent to the unit sphere
        let path = |t: f64| {
            let v = p + p_dot * t;
            v / v.norm()
        };
        let a_dot = (rotation_matrix(&path(h)) - rotation_matrix(&path(-h))) / (2.0 * h);
        let a = rotation_matrix(&p);
        let w = omega_global(&p, &p_dot);
        let wb = omega_body(&p, &p_dot);
        assert!((a_dot * a.transpose() - skew(&w)).norm() < 1e-8);
        assert!((a.transpose() * a_dot - skew(&wb)).norm() < 1e-8);
        assert!((a * wb - w).norm() < 1e-14);
        // ṗ = ½ Lᵀ ω' inverts ω' = 2 L ṗ on the tangent space.
        assert!((p_dot_from_omega_body(&p, &wb) - p_dot).norm() < 1e-14);
    }
}

/// `B(p, s)` is the exact derivative of the seed's `A(p) s`, also off the unit sphere.
#[test]
fn b_matrix_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let h = 1e-6;
    for _ in 0..50 {
        let p = random_unit_p(&mut rng) * rng.random_range(0.5..1.5);
        let s = random_vec3(&mut rng);
        let b = b_matrix(&p, &s);
        for k in 0..4 {
            let mut dp = Vector4::zeros();
            dp[k] = h;
            let fd = (rotation_matrix(&(p + dp)) * s - rotation_matrix(&(p - dp)) * s) / (2.0 * h);
            // A(p) s is quadratic in p, so the central difference is exact up to rounding.
            assert!((b.column(k) - fd).norm() < 1e-9, "column {k}");
        }
    }
}

/// `B(ṗ, s) ṗ` is the second derivative of `A(p + t ṗ) s` in `t`.
#[test]
fn quadratic_term_matches_second_difference() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let h = 1e-3;
    for _ in 0..50 {
        let p = random_unit_p(&mut rng);
        let v = random_unit_p(&mut rng);
        let s = random_vec3(&mut rng);
        let f = |t: f64| rotation_matrix(&(p + v * t)) * s;
        let fd = (f(h) - f(0.0) * 2.0 + f(-h)) / (h * h);
        assert!((quadratic_term(&v, &s) - fd).norm() < 1e-8);
    }
}

#[test]
fn euler_mass_matrix_gives_rotational_kinetic_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let j = Matrix3::new(2.0, 0.1, -0.2, 0.1, 3.0, 0.3, -0.2, 0.3, 4.0);
    for _ in 0..50 {
        let p = random_unit_p(&mut rng);
        let wb = random_vec3(&mut rng);
        let p_dot = p_dot_from_omega_body(&p, &wb);
        let t_euler = 0.5 * (p_dot.transpose() * euler_mass_matrix(&p, &j) * p_dot)[0];
        let t_body = 0.5 * wb.dot(&(j * wb));
        assert!((t_euler - t_body).abs() < 1e-13);
    }
}

#[test]
fn quaternion_round_trip_with_non_negative_w() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for _ in 0..100 {
        let p = random_unit_p(&mut rng);
        let q = to_unit_quaternion(&p).unwrap();
        assert!(q.w >= 0.0);
        let back = from_unit_quaternion(&q);
        let same = (back - p).norm() < 1e-15 || (back + p).norm() < 1e-15;
        assert!(same);
        assert!((q.norm() - 1.0).abs() < 1e-15);
    }
    let q = UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1);
    assert_eq!(from_unit_quaternion(&q)[0], q.w);
}

#[test]
fn bad_euler_parameters_are_errors() {
    assert!(to_unit_quaternion(&Vector4::zeros()).is_err());
    assert!(to_unit_quaternion(&Vector4::new(1.0, f64::INFINITY, 0.0, 0.0)).is_err());
    assert!((normalization(&Vector4::new(0.6, 0.0, 0.8, 0.0))).abs() < 1e-15);
}
