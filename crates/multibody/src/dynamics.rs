//! Forward dynamics of a [`System`] in the augmented (Lagrange-multiplier) form
//!
//! ```text
//! [ M    φ_qᵀ ] [ q̈ ]   [ Q                   ]
//! [ φ_q  0    ] [ λ  ] = [ γ − 2α φ̇ − β² φ    ]
//! ```
//!
//! with the Euler-parameter mass matrix `M_k = diag(m I, 4 Lᵀ J' L)`, the generalized
//! forces `Q_k = [m g + F, 2 Lᵀ (n' − ω' × J' ω')]` and Baumgarte stabilization of the
//! constraint drift (`φ̈ + 2α φ̇ + β² φ = 0`). Constraints are scleronomic (drivers hold
//! constant distances), so `φ̇ = φ_q q̇`. Dense: the reference formulation that
//! specialized simulators are checked against.

use nalgebra::{DMatrix, DVector, SVector, Vector3};

use crate::body::{BodyState, COORDS_PER_BODY};
use crate::error::{check_all_finite, MultibodyError};
use crate::euler::{b_matrix, euler_mass_matrix, l_matrix, omega_body, rotation_matrix};
use crate::system::System;

/// Baumgarte stabilization gains: the constraint violation obeys
/// `φ̈ + 2α φ̇ + β² φ = 0` (1/s and 1/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Baumgarte {
    /// Damping gain `α` (1/s).
    pub alpha: f64,
    /// Stiffness gain `β` (1/s).
    pub beta: f64,
}

impl Default for Baumgarte {
    /// `α = β = 10 /s`, critically damped drift correction over about 0.1 s.
    fn default() -> Self {
        Self {
            alpha: 10.0,
            beta: 10.0,
        }
    }
}

/// Accelerations and Lagrange multipliers of one forward-dynamics evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Accelerations {
    /// `q̈`.
    pub q_ddot: DVector<f64>,
    /// `λ`, one per constraint row (the joint reactions on the bodies are `−φ_qᵀ λ`).
    pub lambda: DVector<f64>,
}

impl System {
    /// The mass matrix `M = diag(m_k I, 4 L_kᵀ J'_k L_k)` (7nb × 7nb).
    pub fn mass_matrix(&self, q: &DVector<f64>) -> Result<DMatrix<f64>, MultibodyError> {
        self.check_coordinates("q", q)?;
        let n = self.coordinate_count();
        let mut m = DMatrix::zeros(n, n);
        for (k, body) in self.bodies().iter().enumerate() {
            let s = self.body_state(q, None, k);
            let o = COORDS_PER_BODY * k;
            for d in 0..3 {
                m[(o + d, o + d)] = body.mass();
            }
            m.view_mut((o + 3, o + 3), (4, 4))
                .copy_from(&euler_mass_matrix(&s.p, body.inertia()));
        }
        Ok(m)
    }

    /// Generalized forces of gravity and of the velocity-quadratic (gyroscopic) terms:
    /// `Q_k = [m_k g, −2 L_kᵀ (ω'_k × J'_k ω'_k)]`.
    pub fn generalized_forces(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
    ) -> Result<DVector<f64>, MultibodyError> {
        self.check_coordinates("q", q)?;
        self.check_coordinates("q_dot", q_dot)?;
        let mut f = DVector::zeros(self.coordinate_count());
        for (k, body) in self.bodies().iter().enumerate() {
            let s = self.body_state(q, Some(q_dot), k);
            let w = omega_body(&s.p, &s.p_dot);
            let gyro = -(l_matrix(&s.p).transpose() * w.cross(&(body.inertia() * w))) * 2.0;
            let o = COORDS_PER_BODY * k;
            f.rows_mut(o, 3).copy_from(&(self.gravity() * body.mass()));
            f.rows_mut(o + 3, 4).copy_from(&gyro);
        }
        Ok(f)
    }

    /// Kinetic energy `Σ ½ m |ṙ|² + ½ ω'ᵀ J' ω'` (J).
    pub fn kinetic_energy(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
    ) -> Result<f64, MultibodyError> {
        self.check_coordinates("q", q)?;
        self.check_coordinates("q_dot", q_dot)?;
        Ok(self
            .bodies()
            .iter()
            .enumerate()
            .map(|(k, body)| {
                let s = self.body_state(q, Some(q_dot), k);
                let w = omega_body(&s.p, &s.p_dot);
                0.5 * body.mass() * s.r_dot.norm_squared() + 0.5 * w.dot(&(body.inertia() * w))
            })
            .sum())
    }

    /// Potential energy of gravity `−Σ m g·r` (J, zero at the global origin).
    pub fn potential_energy(&self, q: &DVector<f64>) -> Result<f64, MultibodyError> {
        self.check_coordinates("q", q)?;
        Ok(self
            .bodies()
            .iter()
            .enumerate()
            .map(|(k, body)| -body.mass() * self.gravity().dot(&self.body_state(q, None, k).r))
            .sum())
    }

    /// Linear momentum `Σ m ṙ` and angular momentum about the global origin
    /// `Σ (r × m ṙ + A J' ω')`.
    pub fn momentum(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
    ) -> Result<(Vector3<f64>, Vector3<f64>), MultibodyError> {
        self.check_coordinates("q", q)?;
        self.check_coordinates("q_dot", q_dot)?;
        let mut linear = Vector3::zeros();
        let mut angular = Vector3::zeros();
        for (k, body) in self.bodies().iter().enumerate() {
            let s = self.body_state(q, Some(q_dot), k);
            let w = omega_body(&s.p, &s.p_dot);
            let p = s.r_dot * body.mass();
            linear += p;
            angular += s.r.cross(&p) + rotation_matrix(&s.p) * (body.inertia() * w);
        }
        Ok((linear, angular))
    }

    /// Forward dynamics: `q̈` and `λ` at `(q, q̇)` under gravity, the gyroscopic terms and
    /// the extra generalized forces `applied` (for instance from [`point_force`]).
    /// Fails when the augmented matrix is singular (redundant constraints or a singular
    /// configuration).
    ///
    /// ```
    /// use nalgebra::{DVector, Matrix3, Vector3};
    /// use stewart_multibody::{dynamics::Baumgarte, Body, BodyRef, Joint, Marker, System};
    ///
    /// // A 2 kg body hanging at rest from a spherical joint: the joint carries its weight.
    /// let mut sys = System::new(Vector3::new(0.0, 0.0, -9.81));
    /// let b = sys.add_body(Body::new(2.0, Matrix3::from_diagonal_element(0.1)).unwrap());
    /// sys.add_joint(Joint::Spherical {
    ///     i: Marker::at(BodyRef::Ground, Vector3::zeros()),
    ///     j: Marker::at(b, Vector3::new(0.0, 0.0, 0.5)),
    /// }).unwrap();
    /// let q = DVector::from_vec(vec![0.0, 0.0, -0.5, 1.0, 0.0, 0.0, 0.0]);
    /// let v = DVector::zeros(7);
    /// let acc = sys.accelerations(&q, &v, &DVector::zeros(7), &Baumgarte::default()).unwrap();
    /// assert!(acc.q_ddot.amax() < 1e-12);
    /// assert!((acc.lambda[2] + 2.0 * 9.81).abs() < 1e-12);
    /// ```
    pub fn accelerations(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
        applied: &DVector<f64>,
        baumgarte: &Baumgarte,
    ) -> Result<Accelerations, MultibodyError> {
        self.check_coordinates("applied", applied)?;
        check_all_finite("baumgarte", &[baumgarte.alpha, baumgarte.beta])?;
        let (n, m) = (self.coordinate_count(), self.constraint_count());
        let jac = self.jacobian(q)?;
        let phi = self.phi(q)?;
        let phi_dot = &jac * q_dot;
        let rhs_c = self.gamma(q, q_dot)?
            - phi_dot * (2.0 * baumgarte.alpha)
            - phi * (baumgarte.beta * baumgarte.beta);
        let mut a = DMatrix::zeros(n + m, n + m);
        a.view_mut((0, 0), (n, n)).copy_from(&self.mass_matrix(q)?);
        a.view_mut((0, n), (n, m)).copy_from(&jac.transpose());
        a.view_mut((n, 0), (m, n)).copy_from(&jac);
        let mut rhs = DVector::zeros(n + m);
        rhs.rows_mut(0, n)
            .copy_from(&(self.generalized_forces(q, q_dot)? + applied));
        rhs.rows_mut(n, m).copy_from(&rhs_c);
        let x = a
            .lu()
            .solve(&rhs)
            .filter(|x| x.iter().all(|v| v.is_finite()))
            .ok_or(MultibodyError::Singular {
                matrix: "augmented mass matrix",
                iteration: 0,
            })?;
        Ok(Accelerations {
            q_ddot: x.rows(0, n).into_owned(),
            lambda: x.rows(n, m).into_owned(),
        })
    }
}

/// Generalized force (7 components, on the body's own coordinates) of a force `force`
/// (global frame) applied at the body point `s'`: `[F, B(p, s')ᵀ F]`, from the virtual
/// work `F · δ(r + A s')`.
pub fn point_force(state: &BodyState, s: &Vector3<f64>, force: &Vector3<f64>) -> SVector<f64, 7> {
    let mut q = SVector::<f64, 7>::zeros();
    q.fixed_rows_mut::<3>(0).copy_from(force);
    q.fixed_rows_mut::<4>(3)
        .copy_from(&(b_matrix(&state.p, s).transpose() * force));
    q
}

/// Generalized force (7 components) of a torque `torque` (global frame) on a body:
/// `[0, 2 Lᵀ Aᵀ n]`.
pub fn body_torque(state: &BodyState, torque: &Vector3<f64>) -> SVector<f64, 7> {
    let mut q = SVector::<f64, 7>::zeros();
    let n_body = rotation_matrix(&state.p).transpose() * torque;
    q.fixed_rows_mut::<4>(3)
        .copy_from(&(l_matrix(&state.p).transpose() * n_body * 2.0));
    q
}
