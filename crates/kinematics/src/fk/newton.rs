//! Forward kinematics by Newton–Raphson on the six leg equations.

use super::solve6::solve6;
use crate::{Geometry, Vector3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector6};
use thiserror::Error;

/// Stopping rules of [`newton`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Converged when every leg-length residual `|C_i − l_i|` is at most this, m.
    pub tolerance: f64,
    /// Iterations allowed before giving up.
    pub max_iterations: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tolerance: 1e-12,
            max_iterations: 50,
        }
    }
}

/// A converged forward-kinematics solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FkSolution {
    /// Pose of ring 2 in the ring-1 frame.
    pub pose: Isometry3<f64>,
    /// Newton iterations taken (0 when the guess already satisfied the tolerance).
    pub iterations: usize,
    /// Largest leg-length residual `max_i |C_i − l_i|` at `pose`, m.
    pub residual: f64,
}

/// Why forward kinematics gave no answer. Never a silent wrong pose.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum FkError {
    /// A requested leg length is not a finite positive number.
    #[error("leg length l{} = {value} must be a finite number > 0", index + 1)]
    InvalidLength {
        /// Leg index, 0-based.
        index: usize,
        /// The offending length.
        value: f64,
    },
    /// The guess is not a finite pose.
    #[error("the initial guess is not a finite pose")]
    InvalidGuess,
    /// The Jacobian became singular on the way.
    #[error("singular Jacobian after {iterations} iterations (residual {residual:.3e} m)")]
    Singular {
        /// Iterations done.
        iterations: usize,
        /// Leg-length residual reached, m.
        residual: f64,
    },
    /// The constraint formulation refused its input (message of the multibody model).
    #[error("constraint formulation: {0}")]
    Constraints(String),
    /// The iteration limit was reached, or no step reduced the residual (the lengths are
    /// probably unreachable).
    #[error("no convergence after {iterations} iterations (residual {residual:.3e} m); the lengths may be unreachable")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Leg-length residual reached, m.
        residual: f64,
    },
}

/// The leg residuals `C_i − l_i` and the leg vectors at a pose.
#[inline(always)]
fn residuals(
    g: &Geometry,
    lengths: &[f64; 6],
    t: &Vector3<f64>,
    q: &UnitQuaternion<f64>,
    rb: &mut [Vector3<f64>; 6],
    u: &mut [Vector3<f64>; 6],
    f: &mut Vector6<f64>,
) {
    let rot = q.to_rotation_matrix();
    for i in 0..6 {
        rb[i] = rot * g.platform()[i];
        let r = t + rb[i] - g.base()[i];
        let c = r.norm();
        u[i] = r * (1.0 / c); // one division instead of three
        f[i] = c - lengths[i];
    }
}

/// The unit quaternion `exp(θ/2)` of a rotation vector `θ`.
///
/// For `|θ| < 0.01` rad (every step near convergence) the half-angle sine and cosine come
/// from their Taylor series, truncated where the next term is below 1e-25: exact to
/// rounding and without the cost of `sin`/`cos`. Larger steps use the library's exact map.
#[inline(always)]
fn exp_rotation(theta: &Vector3<f64>) -> UnitQuaternion<f64> {
    let t2 = theta.norm_squared();
    if t2 < 1e-4 {
        // cos(θ/2) and sin(θ/2)/θ as polynomials in θ².
        // Products with constant reciprocals: no division on the hot path.
        let c = 1.0
            - t2 * (1.0 / 8.0)
                * (1.0
                    - t2 * (1.0 / 48.0) * (1.0 - t2 * (1.0 / 120.0) * (1.0 - t2 * (1.0 / 224.0))));
        let s = 0.5
            * (1.0 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 80.0) * (1.0 - t2 * (1.0 / 168.0))));
        let v = theta * s;
        // |(c, v)| = 1 to rounding; the constructor renormalizes nothing.
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, v.x, v.y, v.z))
    } else {
        UnitQuaternion::from_scaled_axis(*theta)
    }
}

/// Forward kinematics by Newton–Raphson from `guess`.
///
/// Each step solves `J δ = −f` with the analytic leg Jacobian ([`crate::jacobian`]) and
/// updates the pose exactly on SE(3): `t ← t + α δt`, `R ← exp(α δθ) R`, with no Euler
/// angles to wrap or lock. A backtracking line search (α halved until the residual norm
/// decreases) keeps cold starts from far guesses on course; near the solution the full
/// step is always taken and convergence is quadratic. Allocation-free.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, fk, leg_lengths, pose::from_xyz_rpy_deg};
/// let g = builtin_cpr();
/// let truth = from_xyz_rpy_deg([0.05, 0.02, 0.70, 5.0, -4.0, 10.0]);
/// let l = leg_lengths(&g, &truth);
/// let s = fk::newton(&g, &l, &g.home_pose(), &fk::NewtonOptions::default()).unwrap();
/// assert!(s.residual <= 1e-12);
/// assert!(s.pose.rotation.angle_to(&truth.rotation) < 1e-10);
/// ```
pub fn newton(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
    opts: &NewtonOptions,
) -> Result<FkSolution, FkError> {
    super::check_lengths(lengths)?;
    let mut t = guess.translation.vector;
    if !(t.iter().all(|v| v.is_finite()) && guess.rotation.coords.iter().all(|v| v.is_finite())) {
        return Err(FkError::InvalidGuess);
    }
    // Renormalized on entry and on return, so that rounding cannot build up across
    // warm-started chains of solves.
    let mut q = UnitQuaternion::new_normalize(guess.rotation.into_inner());
    let mut rb = [Vector3::zeros(); 6];
    let mut u = [Vector3::zeros(); 6];
    let mut f = Vector6::zeros();
    residuals(g, lengths, &t, &q, &mut rb, &mut u, &mut f);
    let mut norm2 = f.norm_squared();
    let (mut rb_n, mut u_n, mut f_n) = (rb, u, f);
    for it in 0..=opts.max_iterations {
        let residual = f.amax();
        if residual <= opts.tolerance {
            return Ok(FkSolution {
                pose: Isometry3::from_parts(
                    Translation3::from(t),
                    UnitQuaternion::new_normalize(q.into_inner()),
                ),
                iterations: it,
                residual,
            });
        }
        if it == opts.max_iterations || !residual.is_finite() {
            return Err(FkError::NotConverged {
                iterations: it,
                residual,
            });
        }
        // The leg Jacobian, rows [u_iᵀ, (R b_i × u_i)ᵀ] (see crate::jacobian).
        let mut j = [[0.0; 6]; 6];
        let mut delta: [f64; 6] = std::array::from_fn(|i| -f[i]);
        for i in 0..6 {
            let m = rb[i].cross(&u[i]);
            j[i] = [u[i].x, u[i].y, u[i].z, m.x, m.y, m.z];
        }
        if !solve6(&mut j, &mut delta) {
            return Err(FkError::Singular {
                iterations: it,
                residual,
            });
        }
        let dt = Vector3::new(delta[0], delta[1], delta[2]);
        let dth = Vector3::new(delta[3], delta[4], delta[5]);
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let t_n = t + dt * alpha;
            let q_n = exp_rotation(&(dth * alpha)) * q;
            residuals(g, lengths, &t_n, &q_n, &mut rb_n, &mut u_n, &mut f_n);
            let n2 = f_n.norm_squared();
            // Armijo condition on ½|f|²; the exact-zero case accepts a perfect step.
            if n2 <= (1.0 - 1e-4 * alpha) * norm2 || n2 == 0.0 {
                t = t_n;
                q = q_n;
                (rb, u, f, norm2) = (rb_n, u_n, f_n, n2);
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if !accepted {
            // No step reduces the residual: a local minimum of |f| (unreachable lengths)
            // or the rounding floor above the tolerance.
            return Err(FkError::NotConverged {
                iterations: it + 1,
                residual,
            });
        }
    }
    Err(FkError::NotConverged {
        iterations: opts.max_iterations,
        residual: f.amax(),
    })
}

#[cfg(test)]
mod tests {
    use super::exp_rotation;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn small_angle_series_matches_the_exact_map() {
        for &t in &[0.0, 1e-9, 1e-6, 1e-4, 3e-3, 9.9e-3] {
            let theta = Vector3::new(0.3, -0.8, 0.52).normalize() * t;
            let a = exp_rotation(&theta);
            let b = UnitQuaternion::from_scaled_axis(theta);
            assert!((a.coords - b.coords).amax() < 2e-16, "t = {t}");
            assert!((a.coords.norm() - 1.0).abs() < 2e-16);
        }
    }
}
