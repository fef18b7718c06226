//! A system of bodies and joints: the stacked constraint vector `φ(q)`, its Jacobian
//! `φ_q` and the acceleration right-hand side `γ`.

use nalgebra::{DMatrix, DVector, Vector3};

use crate::body::{Body, BodyRef, BodyState, COORDS_PER_BODY};
use crate::error::{check_all_finite, MultibodyError};
use crate::joint::Joint;
use crate::primitives::normalization;

/// Bodies, joints and gravity. The generalized coordinates stack
/// `q = [q_1, …, q_nb]`, `q_k = [x, y, z, e0, e1, e2, e3]`; the constraint vector stacks
/// the joints' equations in the order they were added, then one Euler normalization per
/// body (seed eq. (4)'s `φ^P`).
///
/// ```
/// use nalgebra::{DVector, Vector3};
/// use stewart_multibody::{Body, BodyRef, Joint, Marker, System};
///
/// // A body hanging from a spherical joint 1 m above its centre of mass.
/// let mut sys = System::new(Vector3::new(0.0, 0.0, -9.81));
/// let b = sys.add_body(Body::unit());
/// sys.add_joint(Joint::Spherical {
///     i: Marker::at(BodyRef::Ground, Vector3::zeros()),
///     j: Marker::at(b, Vector3::new(0.0, 0.0, 1.0)),
/// }).unwrap();
/// let q = DVector::from_vec(vec![0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0]);
/// assert!(sys.phi(&q).unwrap().amax() < 1e-15);
/// assert_eq!(sys.jacobian(&q).unwrap().shape(), (4, 7));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    bodies: Vec<Body>,
    joints: Vec<Joint>,
    gravity: Vector3<f64>,
}

impl System {
    /// An empty system with the given gravity vector (m/s², global frame).
    pub fn new(gravity: Vector3<f64>) -> Self {
        Self {
            bodies: Vec::new(),
            joints: Vec::new(),
            gravity,
        }
    }

    /// Adds a moving body and returns its reference.
    pub fn add_body(&mut self, body: Body) -> BodyRef {
        self.bodies.push(body);
        BodyRef::Body(self.bodies.len() - 1)
    }

    /// Adds a joint after checking its bodies exist and differ and its numbers are
    /// finite; returns its index.
    pub fn add_joint(&mut self, joint: Joint) -> Result<usize, MultibodyError> {
        let (mi, mj) = joint.markers();
        for (name, m) in [("first marker", mi), ("second marker", mj)] {
            check_all_finite(&format!("joint {name} point"), m.point.as_slice())?;
            check_all_finite(&format!("joint {name} axis"), m.axis.as_slice())?;
            check_all_finite(&format!("joint {name} reference"), m.reference.as_slice())?;
            if let BodyRef::Body(k) = m.body {
                if k >= self.bodies.len() {
                    return Err(MultibodyError::UnknownBody {
                        field: format!("joint {name}"),
                        index: k,
                        count: self.bodies.len(),
                    });
                }
            }
        }
        if mi.body == mj.body {
            return Err(MultibodyError::Degenerate {
                field: "joint".to_string(),
                reason: "both markers are on the same body",
            });
        }
        if let Joint::AxialDistance { distance, .. } = joint {
            check_all_finite("joint distance", &[distance])?;
        }
        self.joints.push(joint);
        Ok(self.joints.len() - 1)
    }

    /// Changes the prescribed distance of an [`Joint::AxialDistance`] driver.
    pub fn set_distance(&mut self, joint: usize, value: f64) -> Result<(), MultibodyError> {
        check_all_finite("distance", &[value])?;
        match self.joints.get_mut(joint) {
            Some(Joint::AxialDistance { distance, .. }) => {
                *distance = value;
                Ok(())
            }
            _ => Err(MultibodyError::Degenerate {
                field: format!("joint {joint}"),
                reason: "is not an axial-distance driver",
            }),
        }
    }

    /// The bodies, in index order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The joints, in the order added.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Gravity (m/s², global frame).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Number of generalized coordinates, `7 nb`.
    pub fn coordinate_count(&self) -> usize {
        COORDS_PER_BODY * self.bodies.len()
    }

    /// Number of constraint equations: the joints' plus one normalization per body.
    pub fn constraint_count(&self) -> usize {
        self.joints.iter().map(Joint::equation_count).sum::<usize>() + self.bodies.len()
    }

    /// The state of body `k`.
    pub fn body_state(
        &self,
        q: &DVector<f64>,
        q_dot: Option<&DVector<f64>>,
        k: usize,
    ) -> BodyState {
        BodyState::read(q.as_slice(), q_dot.map(|v| v.as_slice()), k)
    }

    /// Checks the length and finiteness of a coordinate-sized vector.
    pub(crate) fn check_coordinates(
        &self,
        field: &str,
        v: &DVector<f64>,
    ) -> Result<(), MultibodyError> {
        if v.len() != self.coordinate_count() {
            return Err(MultibodyError::WrongSize {
                field: field.to_string(),
                got: v.len(),
                expected: self.coordinate_count(),
            });
        }
        check_all_finite(field, v.as_slice())
    }

    /// Evaluates every equation and hands `(row, equation, first body, second body)` on.
    fn for_each_equation(
        &self,
        q: &DVector<f64>,
        q_dot: Option<&DVector<f64>>,
        mut visit: impl FnMut(usize, &crate::primitives::ScalarEquation, BodyRef, BodyRef),
    ) {
        let state = |b: BodyRef| match b {
            BodyRef::Ground => None,
            BodyRef::Body(k) => Some(self.body_state(q, q_dot, k)),
        };
        let mut row = 0;
        for joint in &self.joints {
            let (bi, bj) = joint.bodies();
            let (si, sj) = (state(bi), state(bj));
            let eqs = joint.equations(si.as_ref(), sj.as_ref());
            for eq in eqs.iter().take(joint.equation_count()) {
                visit(row, eq, bi, bj);
                row += 1;
            }
        }
        for k in 0..self.bodies.len() {
            let (phi, jac, gamma) = normalization(&self.body_state(q, q_dot, k));
            let eq = crate::primitives::ScalarEquation {
                phi,
                jac_i: jac,
                jac_j: jac * 0.0,
                gamma,
            };
            visit(row, &eq, BodyRef::Body(k), BodyRef::Ground);
            row += 1;
        }
    }

    /// The constraint vector `φ(q)`.
    pub fn phi(&self, q: &DVector<f64>) -> Result<DVector<f64>, MultibodyError> {
        self.check_coordinates("q", q)?;
        let mut phi = DVector::zeros(self.constraint_count());
        self.for_each_equation(q, None, |row, eq, _, _| phi[row] = eq.phi);
        Ok(phi)
    }

    /// The constraint Jacobian `φ_q(q)` (analytic).
    pub fn jacobian(&self, q: &DVector<f64>) -> Result<DMatrix<f64>, MultibodyError> {
        self.check_coordinates("q", q)?;
        let mut jac = DMatrix::zeros(self.constraint_count(), self.coordinate_count());
        self.for_each_equation(q, None, |row, eq, bi, bj| {
            for (b, block) in [(bi, &eq.jac_i), (bj, &eq.jac_j)] {
                if let BodyRef::Body(k) = b {
                    let mut dst = jac.view_mut((row, COORDS_PER_BODY * k), (1, COORDS_PER_BODY));
                    dst += block;
                }
            }
        });
        Ok(jac)
    }

    /// The acceleration right-hand side `γ(q, q̇)`, with `φ_q q̈ = γ` on the motion.
    pub fn gamma(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
    ) -> Result<DVector<f64>, MultibodyError> {
        self.check_coordinates("q", q)?;
        self.check_coordinates("q_dot", q_dot)?;
        let mut gamma = DVector::zeros(self.constraint_count());
        self.for_each_equation(q, Some(q_dot), |row, eq, _, _| gamma[row] = eq.gamma);
        Ok(gamma)
    }
}
