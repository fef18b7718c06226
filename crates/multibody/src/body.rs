//! Rigid bodies and references to them.

use nalgebra::{Matrix3, Vector3, Vector4};

use crate::error::{check_all_finite, MultibodyError};

/// Number of generalized coordinates of a body: `q_k = [x, y, z, e0, e1, e2, e3]`
/// (position of the body frame's origin, then Euler parameters).
pub const COORDS_PER_BODY: usize = 7;

/// Which body a joint marker is fixed in: the ground (fixed, no coordinates) or the
/// moving body with the given index in its [`System`](crate::System).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyRef {
    /// The fixed reference body (ring 1 in the seed's robot).
    Ground,
    /// A moving body, by index.
    Body(usize),
}

/// A moving rigid body. Its frame's origin is its centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    mass: f64,
    inertia: Matrix3<f64>,
}

impl Body {
    /// A body of `mass` (kg, > 0) and inertia tensor `inertia` (kg m², about the centre of
    /// mass, in the body frame; symmetric positive definite).
    ///
    /// ```
    /// use nalgebra::Matrix3;
    /// use stewart_multibody::Body;
    /// let b = Body::new(2.0, Matrix3::from_diagonal_element(0.1)).unwrap();
    /// assert_eq!(b.mass(), 2.0);
    /// assert!(Body::new(-1.0, Matrix3::identity()).is_err());
    /// ```
    pub fn new(mass: f64, inertia: Matrix3<f64>) -> Result<Self, MultibodyError> {
        check_all_finite("body.mass", &[mass])?;
        check_all_finite("body.inertia", inertia.as_slice())?;
        if mass <= 0.0 {
            return Err(MultibodyError::OutOfRange {
                field: "body.mass".to_string(),
                value: mass,
                reason: "must be > 0",
            });
        }
        let asym = (inertia - inertia.transpose()).abs().max();
        if asym > 1e-12 * inertia.abs().max() {
            return Err(MultibodyError::Degenerate {
                field: "body.inertia".to_string(),
                reason: "must be symmetric",
            });
        }
        if inertia.cholesky().is_none() {
            return Err(MultibodyError::Degenerate {
                field: "body.inertia".to_string(),
                reason: "must be positive definite",
            });
        }
        Ok(Self { mass, inertia })
    }

    /// A unit-mass body with unit inertia, for purely kinematic systems.
    pub fn unit() -> Self {
        Self {
            mass: 1.0,
            inertia: Matrix3::identity(),
        }
    }

    /// Mass in kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Inertia tensor about the centre of mass, body frame.
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }
}

/// Position, Euler parameters and their rates of one body, read from the system vectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Position of the body origin, global frame.
    pub r: Vector3<f64>,
    /// Euler parameters.
    pub p: Vector4<f64>,
    /// Velocity of the body origin.
    pub r_dot: Vector3<f64>,
    /// Euler-parameter rates.
    pub p_dot: Vector4<f64>,
}

impl BodyState {
    /// The state of body `k` from the stacked coordinates `q` and rates `q_dot`
    /// (`q_dot = None` means at rest). The slices must hold at least `7 (k + 1)` values.
    pub(crate) fn read(q: &[f64], q_dot: Option<&[f64]>, k: usize) -> Self {
        let o = COORDS_PER_BODY * k;
        let r = Vector3::new(q[o], q[o + 1], q[o + 2]);
        let p = Vector4::new(q[o + 3], q[o + 4], q[o + 5], q[o + 6]);
        let (r_dot, p_dot) = match q_dot {
            Some(v) => (
                Vector3::new(v[o], v[o + 1], v[o + 2]),
                Vector4::new(v[o + 3], v[o + 4], v[o + 5], v[o + 6]),
            ),
            None => (Vector3::zeros(), Vector4::zeros()),
        };
        Self { r, p, r_dot, p_dot }
    }
}
