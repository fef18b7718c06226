//! The prediction function (seed eqs. 6–8): the next planned pose of the moving ring.
//!
//! Poses are of the moving ring in the frame of the clamped one (the planner's reference
//! frame `X-Y-Z`).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};

/// Seed eqs. (6)–(8) as written.
///
/// The ring moves by `(Δx, Δy, Δ)` in its own frame (eq. 6): `r⁽ⁱ⁾ = r⁽ⁱ⁻¹⁾ + A⁽ⁱ⁻¹⁾ [Δx, Δy,
/// Δ]ᵀ`; its new approach axis is the unit vector from the old position to the new one, and
/// `n = y⁽ⁱ⁻¹⁾ × a / |y⁽ⁱ⁻¹⁾ × a|`, `s = a × n` (eq. 7), `A⁽ⁱ⁾ = [n, s, a]` (eq. 8).
///
/// A negative `Δ` (descending) keeps the ring's `z` axis pointing up the structure: the
/// approach vector is then the reverse of the displacement. Returns `None` when the
/// displacement is zero or parallel to the old `y` axis (eq. 7 is undefined there).
///
/// ```
/// use nalgebra::{Isometry3, Vector2, Vector3};
/// use stewart_climb::prediction::predict;
/// let next = predict(&Isometry3::identity(), Vector2::new(0.0, 0.0), 0.05).unwrap();
/// assert!((next.translation.vector - Vector3::new(0.0, 0.0, 0.05)).norm() < 1e-15);
/// assert!(next.rotation.angle() < 1e-15);
/// ```
pub fn predict(
    pose: &Isometry3<f64>,
    deviation: Vector2<f64>,
    delta: f64,
) -> Option<Isometry3<f64>> {
    let rot = pose.rotation.to_rotation_matrix();
    let r_prev = pose.translation.vector;
    let r_new = r_prev + rot * Vector3::new(deviation.x, deviation.y, delta);
    let step = r_new - r_prev;
    let len = step.norm();
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let a = step / len * if delta < 0.0 { -1.0 } else { 1.0 };
    let y_prev = rot * Vector3::y();
    frame_from_approach(&a, &y_prev).map(|r| pose_from(r_new, r))
}

/// The variant the simulator uses by default: the ring is first centred on the sensed
/// axis point `r + A [Δx, Δy, 0]`, then advanced by `Δ` along an approach direction `a`
/// estimated from the sensed axis points of both rings; the orientation follows eqs. (7)–(8)
/// with that `a`.
///
/// Eq. (7) takes `a` from the displacement itself, so a lateral correction also tilts the
/// ring, and the tilt is corrected only by the next lateral error: the loop is marginally
/// stable (see `docs/climb.md`). Estimating the axis from two sensed centres a ring-spacing
/// apart keeps sensor noise out of the orientation.
pub fn predict_along(
    pose: &Isometry3<f64>,
    deviation: Vector2<f64>,
    approach: &Vector3<f64>,
    delta: f64,
) -> Option<Isometry3<f64>> {
    let rot = pose.rotation.to_rotation_matrix();
    let n = approach.norm();
    if n.is_nan() || n <= 0.0 {
        return None;
    }
    let a = approach / n;
    let centre = pose.translation.vector + rot * Vector3::new(deviation.x, deviation.y, 0.0);
    let y_prev = rot * Vector3::y();
    frame_from_approach(&a, &y_prev).map(|r| pose_from(centre + a * delta, r))
}

/// `[n, s, a]` of eqs. (7)–(8) from the approach vector and the previous `y` axis.
fn frame_from_approach(a: &Vector3<f64>, y_prev: &Vector3<f64>) -> Option<Rotation3<f64>> {
    let n = y_prev.cross(a);
    let nn = n.norm();
    if nn.is_nan() || nn <= 1e-9 {
        return None;
    }
    let n = n / nn;
    let s = a.cross(&n);
    Some(Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
        n, s, *a,
    ])))
}

fn pose_from(r: Vector3<f64>, rot: Rotation3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(r),
        UnitQuaternion::from_rotation_matrix(&rot),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(t: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )
    }

    #[test]
    fn equals_eqs_6_to_8_and_keeps_a_orthonormal() {
        let p = pose([0.01, -0.02, 0.6], [0.05, -0.03, 0.4]);
        let (dx, dy, delta) = (0.004, -0.007, 0.05);
        let next = predict(&p, Vector2::new(dx, dy), delta).unwrap();
        // Eq. (6) by hand.
        let a_prev = p.rotation.to_rotation_matrix().into_inner();
        let r_new = p.translation.vector + a_prev * Vector3::new(dx, dy, delta);
        assert!((next.translation.vector - r_new).norm() < 1e-15);
        // Eq. (7) by hand.
        let a = (r_new - p.translation.vector).normalize();
        let y_prev = a_prev.column(1).into_owned();
        let n = y_prev.cross(&a).normalize();
        let s = a.cross(&n);
        let m = next.rotation.to_rotation_matrix().into_inner();
        for (col, v) in [(0, n), (1, s), (2, a)] {
            assert!((m.column(col) - v).norm() < 1e-15, "column {col}");
        }
        // Orthonormal with determinant +1.
        assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-15);
        assert!((m.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn descending_keeps_z_up_and_degenerate_steps_are_refused() {
        let next = predict(&Isometry3::identity(), Vector2::new(0.0, 0.0), -0.05).unwrap();
        assert!((next.rotation * Vector3::z() - Vector3::z()).norm() < 1e-15);
        assert!((next.translation.vector.z + 0.05).abs() < 1e-15);
        assert!(predict(&Isometry3::identity(), Vector2::zeros(), 0.0).is_none());
        assert!(predict(&Isometry3::identity(), Vector2::new(0.0, 0.01), 0.0).is_none());
    }

    #[test]
    fn predict_along_centres_then_advances() {
        let p = pose([0.0, 0.0, 0.5], [0.0, 0.0, 0.3]);
        let a = Vector3::new(0.1, 0.0, 1.0).normalize();
        let next = predict_along(&p, Vector2::new(0.01, 0.0), &a, 0.05).unwrap();
        let centre = p.translation.vector + p.rotation * Vector3::new(0.01, 0.0, 0.0);
        assert!((next.translation.vector - (centre + a * 0.05)).norm() < 1e-15);
        assert!((next.rotation * Vector3::z() - a).norm() < 1e-15);
    }
}
