//! The forward-kinematics equations in Study (soma) coordinates.
//!
//! A pose is the pair of quaternions `(e, g)`: `e` the rotation (any non-zero multiple of a
//! unit quaternion), `g = ½ t e` with `t` the translation as a pure quaternion. They satisfy
//! the Study quadric `e·g = 0`, and the pose is recovered as
//! `R = e (·) e* / (e·e)`, `t = 2 g e* / (e·e)`.
//!
//! With `u_i = 2g + e b_i − a_i e`, one has `u_i e* = (e·e)(t + R b_i − a_i)` (seed eq. 2),
//! so the leg condition `C_i = l_i` (seed eq. 3) becomes the quadric
//!
//! ```text
//! F_i(e, g) = u_i·u_i − l_i² e·e = 0,      u_i = 2g + K_i e,
//! K_i e = e b_i − a_i e = ( d_i·ē,  −d_i e₀ + ē × s_i ),   d_i = a_i − b_i,  s_i = a_i + b_i,
//! ```
//!
//! where `ē = (e₁, e₂, e₃)`. `K_i` is a skew-symmetric 4×4 matrix, linear in `(d_i, s_i)`.
//! The seven quadrics (Study quadric and six legs) in the eight unknowns `(e, g)` are
//! homogeneous; a linear patch `c·(e, g) = 1` with a fixed complex `c` makes the solution
//! set finite: 40 points for generic data (Husty 1996; Wampler 1996).
//!
//! All products `·` are the bilinear (not Hermitian) sums `Σ x_k y_k`, so the equations
//! stay polynomial over the complex numbers.

use super::chart::{to_array, Chart};
use super::field::Field;
use nalgebra::{SVector, Vector3};
use num_complex::Complex64;

/// Number of unknowns once the patch has eliminated `e₃`: `(e₀, e₁, e₂, g₀, g₁, g₂, g₃)`.
pub const UNKNOWNS: usize = 7;

/// A point in patch coordinates `(e₀, e₁, e₂, g₀, g₁, g₂, g₃)`.
pub type Point = SVector<Complex64, UNKNOWNS>;

/// The 7×7 Jacobian of the system with respect to the patch coordinates, row-major.
pub type Jacobian = [[Complex64; UNKNOWNS]; UNKNOWNS];

/// A quaternion `(w, x, y, z)` with complex entries.
pub type Quat = [Complex64; 4];

pub(super) const ZERO: Complex64 = Complex64::new(0.0, 0.0);

/// The parameters of one instance: per leg `d_i = a_i − b_i`, `s_i = a_i + b_i` and
/// `λ_i = l_i²`. The equations are linear in each of them, which makes the straight line
/// between two instances a parameter homotopy.
///
/// `T` is [`Complex64`] for one instance, or [`super::field::Lanes`] for one instance per
/// SIMD lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params<T = Complex64> {
    /// `d_i = a_i − b_i` for each leg.
    pub d: [[T; 3]; 6],
    /// `s_i = a_i + b_i` for each leg.
    pub s: [[T; 3]; 6],
    /// `λ_i = l_i²` for each leg.
    pub lambda: [T; 6],
}

impl Params {
    /// The parameters of joints `a_i` (base), `b_i` (platform) and squared lengths `λ_i`.
    ///
    /// ```
    /// use num_complex::Complex64;
    /// use stewart_kinematics::assembly::study::Params;
    /// let a = [[Complex64::new(1.0, 0.0); 3]; 6];
    /// let b = [[Complex64::new(0.5, 0.0); 3]; 6];
    /// let p = Params::from_joints(&a, &b, &[Complex64::new(4.0, 0.0); 6]);
    /// assert_eq!(p.d[0][0], Complex64::new(0.5, 0.0));
    /// assert_eq!(p.s[5][2], Complex64::new(1.5, 0.0));
    /// ```
    pub fn from_joints(
        base: &[[Complex64; 3]; 6],
        platform: &[[Complex64; 3]; 6],
        lambda: &[Complex64; 6],
    ) -> Self {
        let mut d = [[ZERO; 3]; 6];
        let mut s = [[ZERO; 3]; 6];
        for i in 0..6 {
            for k in 0..3 {
                d[i][k] = base[i][k] - platform[i][k];
                s[i][k] = base[i][k] + platform[i][k];
            }
        }
        Params {
            d,
            s,
            lambda: *lambda,
        }
    }

    /// The parameters of a real robot: joints `a_i`, `b_i` and leg lengths `l_i`.
    pub fn from_real(
        base: &[Vector3<f64>; 6],
        platform: &[Vector3<f64>; 6],
        lengths: &[f64; 6],
    ) -> Self {
        let to_c = |v: &Vector3<f64>| [v.x, v.y, v.z].map(|x| Complex64::new(x, 0.0));
        Params::from_joints(
            &base.each_ref().map(to_c),
            &platform.each_ref().map(to_c),
            &lengths.map(|l| Complex64::new(l * l, 0.0)),
        )
    }

    /// `self + tau (other − self)`: the point at `tau` on the line from `self` to `other`.
    pub fn lerp(&self, other: &Params, tau: Complex64) -> Params {
        let mut p = *self;
        for i in 0..6 {
            for k in 0..3 {
                p.d[i][k] += tau * (other.d[i][k] - self.d[i][k]);
                p.s[i][k] += tau * (other.s[i][k] - self.s[i][k]);
            }
            p.lambda[i] += tau * (other.lambda[i] - self.lambda[i]);
        }
        p
    }

    /// `self − other`, componentwise.
    pub fn minus(&self, other: &Params) -> Params {
        let mut p = *self;
        for i in 0..6 {
            for k in 0..3 {
                p.d[i][k] -= other.d[i][k];
                p.s[i][k] -= other.s[i][k];
            }
            p.lambda[i] -= other.lambda[i];
        }
        p
    }
}

/// The linear patch `c·(e, g) = 1` that picks one representative of each pose.
///
/// It weighs all eight Study coordinates, so that a path along which the translation grows
/// (`g` large, `e·e` small: a pose going to infinity) keeps bounded coordinates and a
/// well-conditioned Jacobian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Coefficients of `(e₀, e₁, e₂, e₃, g₀, g₁, g₂, g₃)`; `c[3]` must be non-zero since
    /// `e₃` is eliminated with it.
    pub c: [Complex64; 8],
}

impl Patch {
    /// The full Study coordinates `(e, g)` of a point, with
    /// `e₃ = (1 − Σ_{k≠3} c_k z_k)/c₃` over the other seven coordinates `z`.
    pub fn expand(&self, x: &Point) -> (Quat, Quat) {
        let c = &self.c;
        let mut s = Complex64::new(1.0, 0.0);
        for k in 0..3 {
            s -= c[k] * x[k];
        }
        for k in 3..7 {
            s -= c[k + 1] * x[k];
        }
        ([x[0], x[1], x[2], s / c[3]], [x[3], x[4], x[5], x[6]])
    }

    /// Patch coordinates of the pose `(e, g)`, scaled so that `c·(e, g) = 1`; `None` when
    /// `c·(e, g)` is zero or not finite.
    pub fn reduce(&self, e: &Quat, g: &Quat) -> Option<Point> {
        let c = &self.c;
        let ce = c[0] * e[0]
            + c[1] * e[1]
            + c[2] * e[2]
            + c[3] * e[3]
            + c[4] * g[0]
            + c[5] * g[1]
            + c[6] * g[2]
            + c[7] * g[3];
        if ce.norm() == 0.0 || !ce.is_finite() {
            return None;
        }
        let k = ce.inv();
        Some(Point::from([
            e[0] * k,
            e[1] * k,
            e[2] * k,
            g[0] * k,
            g[1] * k,
            g[2] * k,
            g[3] * k,
        ]))
    }

    /// `∂e₃/∂x_j` for the seven patch coordinates.
    pub(super) fn e3_slopes(&self) -> [Complex64; UNKNOWNS] {
        let c = &self.c;
        let m = -c[3].inv();
        [
            c[0] * m,
            c[1] * m,
            c[2] * m,
            c[4] * m,
            c[5] * m,
            c[6] * m,
            c[7] * m,
        ]
    }
}

/// Bilinear dot product `Σ x_k y_k` of two quaternions.
#[inline(always)]
pub fn dot<T: Field>(x: &[T; 4], y: &[T; 4]) -> T {
    (x[0] * y[0])
        .add_mul(x[1], y[1])
        .add_mul(x[2], y[2])
        .add_mul(x[3], y[3])
}

/// `K q = q b − a q = (d·q̄, −d q₀ + q̄ × s)` for `d = a − b`, `s = a + b`.
#[inline(always)]
pub(super) fn apply_k<T: Field>(d: &[T; 3], s: &[T; 3], q: &[T; 4]) -> [T; 4] {
    [
        (d[0] * q[1]).add_mul(d[1], q[2]).add_mul(d[2], q[3]),
        (-d[0] * q[0]).add_mul(q[2], s[2]).sub_mul(q[3], s[1]),
        (-d[1] * q[0]).add_mul(q[3], s[0]).sub_mul(q[1], s[2]),
        (-d[2] * q[0]).add_mul(q[1], s[1]).sub_mul(q[2], s[0]),
    ]
}

/// Residual of the Study quadric and the six leg equations at `x`.
pub fn residual(p: &Params, patch: &Patch, x: &Point) -> Point {
    Point::from(Chart::new(patch).residual(p, &to_array(x)))
}

/// Residual and Jacobian of the Study quadric and the six leg equations at `x`.
///
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use num_complex::Complex64;
/// use stewart_kinematics::assembly::study::{evaluate, Params, Patch};
///
/// // A real pose written in Study coordinates satisfies all seven equations.
/// let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
/// let t = Vector3::new(0.1, 0.2, 0.9);
/// let base: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(i as f64, 1.0, 0.0));
/// let platform: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(0.0, i as f64, 0.5));
/// let lengths = std::array::from_fn(|i| (t + q * platform[i] - base[i]).norm());
/// let p = Params::from_real(&base, &platform, &lengths);
/// let c = |re: f64, im: f64| Complex64::new(re, im);
/// let patch = Patch { c: [c(0.3, 0.1), c(-0.2, 0.5), c(0.7, -0.4), c(1.0, 0.2),
///                          c(0.1, 0.6), c(-0.5, 0.2), c(0.4, 0.4), c(0.2, -0.7)] };
/// let e = [q.w, q.i, q.j, q.k].map(|v| c(v, 0.0));
/// let tq = nalgebra::Quaternion::new(0.0, t.x, t.y, t.z) * q.into_inner() * 0.5;
/// let g = [tq.w, tq.i, tq.j, tq.k].map(|v| c(v, 0.0));
/// let x = patch.reduce(&e, &g).unwrap();
/// let (f, _jac) = evaluate(&p, &patch, &x);
/// assert!(f.norm() < 1e-12);
/// ```
pub fn evaluate(p: &Params, patch: &Patch, x: &Point) -> (Point, Jacobian) {
    let (f, jac) = Chart::new(patch).evaluate(p, &to_array(x));
    (Point::from(f), jac)
}
