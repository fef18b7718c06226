//! Forward kinematics by Newton–Raphson on the six leg equations.

use super::legsolve::solve_legs;
use super::solve6::solve6;
use crate::{Geometry, Vector3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use thiserror::Error;

/// Stopping rules of [`newton`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions {
    /// Converged when every leg-length residual `|C_i − l_i|` is at most this, m (or at
    /// most the residual's rounding floor, `8 ε` times the largest length or joint
    /// coordinate, when that is larger).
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
    #[error("leg length l{} = {} must be a finite number > 0", index + 1, crate::fmt::number(*value))]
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

#[cfg(test)]
thread_local! {
    /// Whether the thread's last [`newton`] stayed on the common path that
    /// [`super::newton4`] keeps in its lanes: converged, every step the full one, the
    /// elimination of [`solve_legs`] used and the series of [`exp_rotation`].
    pub(super) static COMMON_PATH: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// Records (in tests) that [`newton`] left the common path.
#[inline(always)]
fn off_path() {
    #[cfg(test)]
    COMMON_PATH.set(false);
}

/// The six leg equations of seed eqs. (2)–(3) at one pose, with their Newton system.
///
/// `f_i = C_i − l_i` with `C_i = |r_i|`, `r_i = t + R b_i − a_i`. The leg Jacobian's row
/// `i` is `[r_iᵀ, m_iᵀ] / C_i` with `m_i = R b_i × r_i` ([`crate::jacobian`]); the system
/// `J δ = −f` is kept with row `i` multiplied by `C_i`: rows `[r_i, m_i]`, right-hand
/// side `y_i = −C_i f_i`. Same solution, no division.
#[derive(Clone, Copy)]
struct LegEquations {
    r: [Vector3<f64>; 6],
    m: [Vector3<f64>; 6],
    /// `C_i`, m.
    c: [f64; 6],
    /// `f_i`, m.
    f: [f64; 6],
    /// `y_i = −C_i f_i`, m².
    y: [f64; 6],
    /// `Σ f_i²`, the merit function of the line search, m².
    merit: f64,
}

impl LegEquations {
    const ZERO: LegEquations = LegEquations {
        r: [Vector3::new(0.0, 0.0, 0.0); 6],
        m: [Vector3::new(0.0, 0.0, 0.0); 6],
        c: [0.0; 6],
        f: [0.0; 6],
        y: [0.0; 6],
        merit: 0.0,
    };

    /// Evaluates the equations at position `t` and rotation `q`, in place (the struct is
    /// too large to move around cheaply).
    #[inline(always)]
    fn evaluate(
        &mut self,
        g: &Geometry,
        lengths: &[f64; 6],
        t: &Vector3<f64>,
        q: &UnitQuaternion<f64>,
    ) {
        let rot = q.to_rotation_matrix();
        let e = self;
        e.merit = 0.0;
        for (i, l) in lengths.iter().enumerate() {
            let p = rot * g.platform()[i];
            let r = t + p - g.base()[i];
            let c = r.norm();
            let f = c - l;
            e.m[i] = p.cross(&r);
            e.r[i] = r;
            e.c[i] = c;
            e.f[i] = f;
            e.y[i] = -c * f;
            e.merit += f * f;
        }
    }

    /// `max_i |C_i − l_i|`, m; NaN when the pose is not finite.
    #[inline(always)]
    fn residual(&self) -> f64 {
        self.f.iter().fold(0.0f64, |worst, e| {
            let e = e.abs();
            if e > worst || e.is_nan() {
                e
            } else {
                worst
            }
        })
    }

    /// The Newton step `[δt, δθ]`, or `None` when the Jacobian is singular.
    ///
    /// Eliminating the translation through three legs ([`solve_legs`]) is the fast path;
    /// pivoted elimination of the whole 6×6 system covers the layouts it refuses.
    #[inline(always)]
    fn step(&self) -> Option<[f64; 6]> {
        if let Some(x) = solve_legs(&self.r, &self.m, &self.c, &self.y) {
            return Some(x);
        }
        off_path();
        let mut j: [[f64; 6]; 6] = std::array::from_fn(|i| {
            [
                self.r[i].x,
                self.r[i].y,
                self.r[i].z,
                self.m[i].x,
                self.m[i].y,
                self.m[i].z,
            ]
        });
        let mut x = self.y;
        solve6(&mut j, &mut x).then_some(x)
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
        let (c, s) = exp_series(t2);
        let v = theta * s;
        // |(c, v)| = 1 to rounding; the constructor renormalizes nothing.
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, v.x, v.y, v.z))
    } else {
        UnitQuaternion::from_scaled_axis(*theta)
    }
}

/// `cos(θ/2)` and `sin(θ/2)/θ` as polynomials in `θ² = t2`, for `t2 < 1e-4`: products with
/// constant reciprocals, no division on the hot path.
#[inline(always)]
pub(super) fn exp_series(t2: f64) -> (f64, f64) {
    let c = 1.0
        - t2 * (1.0 / 8.0)
            * (1.0 - t2 * (1.0 / 48.0) * (1.0 - t2 * (1.0 / 120.0) * (1.0 - t2 * (1.0 / 224.0))));
    let s =
        0.5 * (1.0 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 80.0) * (1.0 - t2 * (1.0 / 168.0))));
    (c, s)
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
    #[cfg(test)]
    COMMON_PATH.set(true);
    let r = newton_from(g, lengths, guess, opts);
    if r.is_err() {
        off_path();
    }
    r
}

#[inline(always)]
fn newton_from(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
    opts: &NewtonOptions,
) -> Result<FkSolution, FkError> {
    super::check_lengths(lengths)?;
    let tolerance = super::effective_tolerance(g.size(), opts.tolerance, lengths);
    let mut t = guess.translation.vector;
    if !(t.iter().all(|v| v.is_finite()) && guess.rotation.coords.iter().all(|v| v.is_finite())) {
        return Err(FkError::InvalidGuess);
    }
    // Renormalized on entry and on return, so that rounding cannot build up across
    // warm-started chains of solves.
    let mut q = UnitQuaternion::new_normalize(guess.rotation.into_inner());
    let (mut here, mut there) = (LegEquations::ZERO, LegEquations::ZERO);
    let (mut cur, mut next) = (&mut here, &mut there);
    cur.evaluate(g, lengths, &t, &q);
    for it in 0..=opts.max_iterations {
        let residual = cur.residual();
        if residual <= tolerance {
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
        let Some(delta) = cur.step() else {
            return Err(FkError::Singular {
                iterations: it,
                residual,
            });
        };
        let dt = Vector3::new(delta[0], delta[1], delta[2]);
        let dth = Vector3::new(delta[3], delta[4], delta[5]);
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            if alpha < 1.0 || (dth * alpha).norm_squared() >= 1e-4 {
                off_path();
            }
            let t_n = t + dt * alpha;
            let q_n = exp_rotation(&(dth * alpha)) * q;
            next.evaluate(g, lengths, &t_n, &q_n);
            // Armijo condition on ½ Σ f²; the exact-zero case accepts a perfect step.
            if next.merit <= (1.0 - 1e-4 * alpha) * cur.merit || next.merit == 0.0 {
                (t, q) = (t_n, q_n);
                std::mem::swap(&mut cur, &mut next);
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
        residual: cur.residual(),
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::{exp_rotation, newton, LegEquations, NewtonOptions};
    use crate::fk::legsolve::solve_legs;
    use crate::{leg_lengths, sample, Geometry};
    use nalgebra::{Isometry3, UnitQuaternion, Vector3};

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

    /// A robot whose legs 0, 2, 4 lie in the xz plane and 1, 3, 5 in the yz plane at
    /// `pose`: neither alternating triple spans space, so the Newton step near the
    /// solution comes from the pivoted 6×6 elimination.
    pub(crate) fn coplanar_triples() -> (Geometry, Isometry3<f64>) {
        tilted_triples(0.0)
    }

    /// [`coplanar_triples`] with legs 4 and 5 tilted by `tilt` out of their planes: the
    /// normalized volume of each triple is then about `1.3 tilt`.
    pub(crate) fn tilted_triples(tilt: f64) -> (Geometry, Isometry3<f64>) {
        let pose = Isometry3::translation(0.0, 0.0, 0.6);
        let legs = [
            Vector3::new(0.3, 0.0, 0.6),
            Vector3::new(0.0, 0.3, 0.6),
            Vector3::new(-0.3, 0.0, 0.6),
            Vector3::new(0.0, -0.3, 0.6),
            Vector3::new(0.1, tilt, 0.6),
            Vector3::new(tilt, 0.1, 0.6),
        ];
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|i| {
            let a = i as f64 * std::f64::consts::FRAC_PI_3 + 0.2;
            Vector3::new(0.4 * a.cos(), 0.4 * a.sin(), 0.0)
        });
        // r_i = t + b_i − a_i.
        let base = std::array::from_fn(|i| pose.translation.vector + platform[i] - legs[i]);
        (Geometry::new(base, platform, None).unwrap(), pose)
    }

    #[test]
    fn pivoted_fallback_converges_where_no_leg_triple_spans_space() {
        let (g, truth) = coplanar_triples();
        let lengths = leg_lengths(&g, &truth);
        let mut e = LegEquations::ZERO;
        e.evaluate(&g, &lengths, &truth.translation.vector, &truth.rotation);
        assert_eq!(solve_legs(&e.r, &e.m, &e.c, &e.y), None);
        assert!(e.step().is_some(), "the Jacobian itself is regular");
        let guess = sample::nudged(&truth, 1e-3, 1e-3);
        let s = newton(&g, &lengths, &guess, &NewtonOptions::default()).unwrap();
        assert!(s.residual <= 1e-12);
        assert!((s.pose.translation.vector - truth.translation.vector).norm() < 1e-10);
        assert!(s.pose.rotation.angle_to(&truth.rotation) < 1e-10);
        assert!(s.iterations <= 4, "{} iterations", s.iterations);
    }

    #[test]
    fn the_fast_step_equals_the_pivoted_step() {
        let g = crate::builtin_cpr();
        let bx = sample::PoseBox::for_geometry(&g);
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
        for _ in 0..200 {
            let truth = sample::workspace_pose(&g, &bx, &mut rng).unwrap();
            let lengths = leg_lengths(&g, &truth);
            let guess = sample::nudged(&truth, 2e-2, 2e-2);
            let mut e = LegEquations::ZERO;
            e.evaluate(&g, &lengths, &guess.translation.vector, &guess.rotation);
            let fast = solve_legs(&e.r, &e.m, &e.c, &e.y).expect("regular triple");
            let mut j: [[f64; 6]; 6] = std::array::from_fn(|i| {
                [e.r[i].x, e.r[i].y, e.r[i].z, e.m[i].x, e.m[i].y, e.m[i].z]
            });
            let mut pivoted = e.y;
            assert!(crate::fk::solve6::solve6(&mut j, &mut pivoted));
            let scale = pivoted.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for k in 0..6 {
                assert!((fast[k] - pivoted[k]).abs() <= 1e-12 * scale);
            }
        }
    }
}
