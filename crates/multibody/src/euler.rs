//! Euler parameters `p = [e0, e1, e2, e3]` (a unit quaternion, `e0` the scalar part) and
//! the matrices of the spatial constraint formulation built on them.
//!
//! The rotation matrix is the seed's relation (step 3 of its algorithm)
//!
//! ```text
//! A(p) = (2 e0² − 1) I + 2 (e eᵀ + e0 ẽ),        e = [e1, e2, e3]ᵀ
//! ```
//!
//! where `ẽ` is the skew-symmetric matrix of `e` (`ẽ x = e × x`). It maps body-frame
//! vectors to the global frame. The velocity matrices follow Nikravesh:
//!
//! ```text
//! G(p) = [−e, ẽ + e0 I]   (3×4),   ω  = 2 G ṗ   (angular velocity, global frame)
//! L(p) = [−e, −ẽ + e0 I]  (3×4),   ω' = 2 L ṗ   (angular velocity, body frame)
//! A = G Lᵀ
//! ```
//!
//! (Haug names the same two matrices `E` and `G`, with `A = E Gᵀ` and `ω' = 2 G ṗ`.)
//! The rotational mass matrix of a body in Euler parameters is `4 Lᵀ J' L`
//! ([`euler_mass_matrix`]).
//!
//! Quaternions handed to other code follow the convention `w >= 0`
//! ([`to_unit_quaternion`]).
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3};
//! use stewart_multibody::euler;
//!
//! let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
//! let p = euler::from_unit_quaternion(&q);
//! let a = euler::rotation_matrix(&p);
//! assert!((a - q.to_rotation_matrix().into_inner()).norm() < 1e-15);
//! // A = G Lᵀ
//! assert!((a - euler::g_matrix(&p) * euler::l_matrix(&p).transpose()).norm() < 1e-15);
//! ```

use nalgebra::{Matrix3, Matrix3x4, Matrix4, Quaternion, UnitQuaternion, Vector3, Vector4};

use crate::error::MultibodyError;

/// The skew-symmetric (cross-product) matrix `ṽ`, with `ṽ x = v × x`.
///
/// ```
/// use nalgebra::Vector3;
/// let v = Vector3::new(1.0, 2.0, 3.0);
/// let x = Vector3::new(-0.5, 0.25, 4.0);
/// assert_eq!(stewart_multibody::euler::skew(&v) * x, v.cross(&x));
/// ```
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The vector part `e = [e1, e2, e3]` of Euler parameters.
pub fn vector_part(p: &Vector4<f64>) -> Vector3<f64> {
    Vector3::new(p[1], p[2], p[3])
}

/// The rotation matrix `A(p) = (2 e0² − 1) I + 2 (e eᵀ + e0 ẽ)` exactly as written in the
/// seed (step 3 of its algorithm). It is a rotation only when `|p| = 1`; the constraint
/// formulation keeps that true through the normalization constraint `pᵀp − 1 = 0`.
pub fn rotation_matrix(p: &Vector4<f64>) -> Matrix3<f64> {
    let e0 = p[0];
    let e = vector_part(p);
    Matrix3::identity() * (2.0 * e0 * e0 - 1.0) + (e * e.transpose() + skew(&e) * e0) * 2.0
}

/// `G(p) = [−e, ẽ + e0 I]`: the global angular velocity is `ω = 2 G ṗ`.
pub fn g_matrix(p: &Vector4<f64>) -> Matrix3x4<f64> {
    let (e0, e1, e2, e3) = (p[0], p[1], p[2], p[3]);
    Matrix3x4::new(-e1, e0, -e3, e2, -e2, e3, e0, -e1, -e3, -e2, e1, e0)
}

/// `L(p) = [−e, −ẽ + e0 I]`: the body-frame angular velocity is `ω' = 2 L ṗ`.
pub fn l_matrix(p: &Vector4<f64>) -> Matrix3x4<f64> {
    let (e0, e1, e2, e3) = (p[0], p[1], p[2], p[3]);
    Matrix3x4::new(-e1, e0, e3, -e2, -e2, -e3, e0, e1, -e3, e2, -e1, e0)
}

/// Angular velocity in the global frame, `ω = 2 G(p) ṗ`.
pub fn omega_global(p: &Vector4<f64>, p_dot: &Vector4<f64>) -> Vector3<f64> {
    g_matrix(p) * p_dot * 2.0
}

/// Angular velocity in the body frame, `ω' = 2 L(p) ṗ`.
pub fn omega_body(p: &Vector4<f64>, p_dot: &Vector4<f64>) -> Vector3<f64> {
    l_matrix(p) * p_dot * 2.0
}

/// The Euler-parameter rates of a body-frame angular velocity, `ṗ = ½ Lᵀ ω'` (valid for
/// `|p| = 1`, and giving `pᵀṗ = 0`).
pub fn p_dot_from_omega_body(p: &Vector4<f64>, omega_body: &Vector3<f64>) -> Vector4<f64> {
    l_matrix(p).transpose() * omega_body * 0.5
}

/// The rotational mass matrix `4 Lᵀ J' L` (4×4) of a body with inertia tensor `J'` about
/// its centre of mass, in its own frame: the rotational kinetic energy is
/// `½ ṗᵀ (4 Lᵀ J' L) ṗ = ½ ω'ᵀ J' ω'`.
pub fn euler_mass_matrix(p: &Vector4<f64>, inertia_body: &Matrix3<f64>) -> Matrix4<f64> {
    let l = l_matrix(p);
    l.transpose() * inertia_body * l * 4.0
}

/// `B(p, s') = ∂(A(p) s') / ∂p` (3×4) for the seed's form of `A`:
///
/// ```text
/// B = 2 [ 2 e0 s' + ẽ s',   (eᵀs') I + e s'ᵀ − e0 s̃' ]
/// ```
///
/// `A(p) s'` is quadratic in `p`, so `B` is linear in `p` and the second derivative of
/// `A(p) s'` along `ṗ` is `B(ṗ, s') ṗ` ([`quadratic_term`]).
pub fn b_matrix(p: &Vector4<f64>, s: &Vector3<f64>) -> Matrix3x4<f64> {
    let e0 = p[0];
    let e = vector_part(p);
    let first = (s * (2.0 * e0) + e.cross(s)) * 2.0;
    let rest = (Matrix3::identity() * e.dot(s) + e * s.transpose() - skew(s) * e0) * 2.0;
    let mut b = Matrix3x4::zeros();
    b.set_column(0, &first);
    b.fixed_view_mut::<3, 3>(0, 1).copy_from(&rest);
    b
}

/// The velocity-quadratic part of `d²(A(p) s')/dt²`, i.e. `B(ṗ, s') ṗ`: the full second
/// derivative is `B(p, s') p̈ + B(ṗ, s') ṗ`.
pub fn quadratic_term(p_dot: &Vector4<f64>, s: &Vector3<f64>) -> Vector3<f64> {
    b_matrix(p_dot, s) * p_dot
}

/// Euler parameters of a nalgebra unit quaternion: `[w, i, j, k]`.
pub fn from_unit_quaternion(q: &UnitQuaternion<f64>) -> Vector4<f64> {
    Vector4::new(q.w, q.i, q.j, q.k)
}

/// The unit quaternion of Euler parameters `p`, normalized, with the sign chosen so that
/// `w >= 0` (the JSON convention). Fails on non-finite or (near-)zero `p`.
///
/// ```
/// use nalgebra::Vector4;
/// use stewart_multibody::euler::to_unit_quaternion;
/// let q = to_unit_quaternion(&Vector4::new(-2.0, 0.0, 0.0, 0.0)).unwrap();
/// assert_eq!(q.w, 1.0);
/// assert!(to_unit_quaternion(&Vector4::new(f64::NAN, 0.0, 0.0, 1.0)).is_err());
/// ```
pub fn to_unit_quaternion(p: &Vector4<f64>) -> Result<UnitQuaternion<f64>, MultibodyError> {
    crate::error::check_all_finite("euler parameters", p.as_slice())?;
    let n = p.norm();
    if n < 1e-12 {
        return Err(MultibodyError::Degenerate {
            field: "euler parameters".to_string(),
            reason: "zero vector has no rotation",
        });
    }
    let s = if p[0] < 0.0 { -1.0 / n } else { 1.0 / n };
    Ok(UnitQuaternion::new_unchecked(Quaternion::new(
        p[0] * s,
        p[1] * s,
        p[2] * s,
        p[3] * s,
    )))
}

/// The normalization constraint of seed eq. (4)'s `φ^P` for one body: `pᵀp − 1`.
pub fn normalization(p: &Vector4<f64>) -> f64 {
    p.dot(p) - 1.0
}
