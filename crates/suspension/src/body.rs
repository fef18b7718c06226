//! Rigid bodies: inertia, state in Euler parameters, and a per-evaluation snapshot.
//!
//! A body's configuration is its centre-of-mass position `r` and Euler parameters
//! `p = [e0, e1, e2, e3]` with the seed's rotation matrix
//! `A(p) = (2e0² − 1)I + 2(eeᵀ + e0ẽ)`. Velocities are the centre-of-mass velocity `ṙ`
//! (global frame) and the angular velocity `ω'` in the body frame, with `ṗ = ½ Lᵀ(p) ω'`.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3, Vector4};
use stewart_multibody::euler;

/// Mass and principal moments of inertia about the centre of mass (body axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass, kg.
    pub mass: f64,
    /// Principal moments `[Jx, Jy, Jz]` about the centre of mass, kg·m².
    pub moments: Vector3<f64>,
}

impl Inertia {
    /// A body with the given mass and principal moments.
    pub fn new(mass: f64, moments: [f64; 3]) -> Self {
        Inertia {
            mass,
            moments: Vector3::from(moments),
        }
    }
}

/// Position and velocity of one rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Centre-of-mass position, global frame, m.
    pub position: Vector3<f64>,
    /// Euler parameters `[e0, e1, e2, e3]` (unit after every step).
    pub euler: Vector4<f64>,
    /// Centre-of-mass velocity, global frame, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity in the body frame `ω'`, rad/s.
    pub omega: Vector3<f64>,
}

impl BodyState {
    /// A body at rest at `pose`.
    pub fn at_rest(pose: &Isometry3<f64>) -> Self {
        BodyState {
            position: pose.translation.vector,
            euler: euler::from_unit_quaternion(&pose.rotation),
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        }
    }

    /// The pose as an isometry (Euler parameters normalized).
    pub fn pose(&self) -> Isometry3<f64> {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(
            self.euler[0],
            self.euler[1],
            self.euler[2],
            self.euler[3],
        ));
        Isometry3::from_parts(Translation3::from(self.position), q)
    }

    /// The rotation matrix `A(p)` of the normalized Euler parameters.
    pub fn rotation(&self) -> Matrix3<f64> {
        euler::rotation_matrix(&normalized(&self.euler))
    }

    /// Snapshot (rotation matrix evaluated once) for force and constraint evaluations.
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            r: self.position,
            a: self.rotation(),
            v: self.velocity,
            w: self.omega,
        }
    }

    /// Applies a small displacement: `δr` (global) and a rotation `δθ'` about body axes,
    /// `p ← p ⊗ exp(δθ'/2)` (renormalized).
    pub fn displaced(&self, dr: &Vector3<f64>, dtheta: &Vector3<f64>) -> Self {
        let mut s = *self;
        s.position += dr;
        let p = Quaternion::new(s.euler[0], s.euler[1], s.euler[2], s.euler[3]);
        let dq = UnitQuaternion::from_scaled_axis(*dtheta);
        let q = p * dq.into_inner();
        s.euler = normalized(&Vector4::new(q.w, q.i, q.j, q.k));
        s
    }
}

/// `p / |p|`, or the identity for a zero vector.
pub fn normalized(p: &Vector4<f64>) -> Vector4<f64> {
    let n = p.norm();
    if n > 0.0 && n.is_finite() {
        p / n
    } else {
        Vector4::new(1.0, 0.0, 0.0, 0.0)
    }
}

/// Position, rotation matrix and velocities of a body at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot {
    /// Centre-of-mass position, global, m.
    pub r: Vector3<f64>,
    /// Rotation matrix, body to global.
    pub a: Matrix3<f64>,
    /// Centre-of-mass velocity, global, m/s.
    pub v: Vector3<f64>,
    /// Angular velocity, body frame, rad/s.
    pub w: Vector3<f64>,
}

impl Snapshot {
    /// Global position of the body point `s'`.
    #[inline]
    pub fn point(&self, s: &Vector3<f64>) -> Vector3<f64> {
        self.r + self.a * s
    }

    /// Global velocity of the body point `s'`: `ṙ + A(ω' × s')`.
    #[inline]
    pub fn point_velocity(&self, s: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.a * self.w.cross(s)
    }

    /// Generalized force `[F; s' × AᵀF]` of a global force `F` applied at body point `s'`.
    #[inline]
    pub fn wrench_of(&self, s: &Vector3<f64>, f: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (*f, s.cross(&(self.a.transpose() * f)))
    }
}
