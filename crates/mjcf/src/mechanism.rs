//! The exported mechanism in the project's own formulation: bodies in Euler parameters and
//! joints as constraint equations (the multibody crate), with the same masses, joints
//! and frames as the MJCF model.
//!
//! Bodies: ring 2 (free), ring 1 when it is held by springs, then per leg a cylinder and a
//! rod. Joints per leg: a universal joint at `a_i` (ring 1 – cylinder), a translational
//! joint (cylinder – rod) and a spherical joint at `b_i` (rod – ring 2): 12 equations
//! per leg, which leave ring 2 its six degrees of freedom (seed eq. (4) with both parts of
//! each actuator kept).

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Rotation3, Translation3, Vector3};
use stewart_multibody::euler::{
    from_unit_quaternion, p_dot_from_omega_body, rotation_matrix, to_unit_quaternion,
};
use stewart_multibody::{Body, BodyRef, Joint, Marker, System, COORDS_PER_BODY};

use crate::error::MjcfError;
use crate::model::{Base, LegFrame, Model};

/// Velocity of a ring frame's origin and angular velocity, both in the model frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Twist {
    /// Velocity of the frame's origin (not its centre of mass), m/s.
    pub linear: Vector3<f64>,
    /// Angular velocity, rad/s.
    pub angular: Vector3<f64>,
}

/// The mechanism of a [`Model`] as a multibody [`System`].
#[derive(Clone, Debug)]
pub struct Mechanism {
    model: Model,
    system: System,
    legs: [LegFrame; 6],
}

/// Index of ring 2's body.
pub const PLATFORM_BODY: usize = 0;
/// Index of ring 1's body when it moves.
pub const BASE_BODY: usize = 1;
/// Constraint rows of one leg: universal (4), translational (5), spherical (3).
pub const ROWS_PER_LEG: usize = 12;

impl Mechanism {
    /// Builds the system.
    ///
    /// ```
    /// use stewart_mjcf::{Mechanism, Model};
    /// let m = Model::with_defaults(stewart_kinematics::builtin_cpr());
    /// let mech = Mechanism::new(&m).unwrap();
    /// // 13 bodies, 6 × 12 joint equations and 13 normalizations: 6 degrees of freedom.
    /// let sys = mech.system();
    /// assert_eq!(sys.coordinate_count() - sys.constraint_count(), 6);
    /// ```
    pub fn new(model: &Model) -> Result<Mechanism, MjcfError> {
        let masses = model.masses();
        let mut system = System::new(model.gravity());
        let body = |m: f64, j: Matrix3<f64>| Body::new(m, j);
        system.add_body(body(masses.platform.mass, masses.platform.inertia)?);
        let parent = match model.base() {
            Base::Fixed => BodyRef::Ground,
            Base::Springs(_) => system.add_body(body(masses.base.mass, masses.base.inertia)?),
        };
        let legs = model.home_legs();
        let g = model.geometry();
        let c_base = match parent {
            BodyRef::Ground => Vector3::zeros(),
            BodyRef::Body(_) => masses.base.com,
        };
        for (i, leg) in legs.iter().enumerate() {
            let cyl = system.add_body(body(masses.cylinder.mass, masses.cylinder.inertia())?);
            let rod = system.add_body(body(masses.rod.mass, masses.rod.inertia())?);
            let r0 = leg.rotation.matrix();
            let z = Vector3::z();
            system.add_joint(Joint::Universal {
                i: Marker::new(
                    parent,
                    g.base()[i] - c_base,
                    r0.column(0).into(),
                    r0.column(1).into(),
                )?,
                j: Marker::new(
                    cyl,
                    -z * masses.cylinder.com_distance,
                    Vector3::y(),
                    Vector3::z(),
                )?,
            })?;
            system.add_joint(Joint::Translational {
                i: Marker::new(cyl, Vector3::zeros(), z, Vector3::x())?,
                j: Marker::new(rod, Vector3::zeros(), z, Vector3::x())?,
            })?;
            system.add_joint(Joint::Spherical {
                i: Marker::at(rod, z * masses.rod.com_distance),
                j: Marker::at(
                    BodyRef::Body(PLATFORM_BODY),
                    g.platform()[i] - masses.platform.com,
                ),
            })?;
        }
        Ok(Mechanism {
            model: model.clone(),
            system,
            legs,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The multibody system.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The legs' cylinder frames at the home pose.
    pub fn legs(&self) -> &[LegFrame; 6] {
        &self.legs
    }

    /// Whether ring 1 is a moving body.
    pub fn base_moves(&self) -> bool {
        matches!(self.model.base(), Base::Springs(_))
    }

    /// Index of leg `i`'s cylinder body (its rod is the next one).
    pub fn cylinder_body(&self, i: usize) -> usize {
        let first = if self.base_moves() { 2 } else { 1 };
        first + 2 * i
    }

    /// The coordinates `q` of the mechanism with ring 1 at `base` and ring 2 at `platform`
    /// (frame poses in the model frame), the legs in closed form. A fixed ring 1 must be at
    /// the identity.
    pub fn assemble(
        &self,
        platform: &Isometry3<f64>,
        base: &Isometry3<f64>,
    ) -> Result<DVector<f64>, MjcfError> {
        if !self.base_moves()
            && (base.translation.vector.norm() > 0.0 || base.rotation.angle() > 0.0)
        {
            return Err(MjcfError::Unreachable {
                what: "a fixed ring 1 stays at its design pose".to_string(),
            });
        }
        let m = self.model.masses();
        let g = self.model.geometry();
        let mut q = DVector::zeros(self.system.coordinate_count());
        write_body(&mut q, PLATFORM_BODY, &frame_at(platform, &m.platform.com));
        if self.base_moves() {
            write_body(&mut q, BASE_BODY, &frame_at(base, &m.base.com));
        }
        let rb = base.rotation.to_rotation_matrix();
        for (i, leg) in self.legs.iter().enumerate() {
            let a = base * nalgebra::Point3::from(g.base()[i]);
            let b = platform * nalgebra::Point3::from(g.platform()[i]);
            let d = b - a;
            let length = d.norm();
            if length.is_nan() || length <= 0.0 {
                return Err(MjcfError::Unreachable {
                    what: format!("leg {} has zero length", i + 1),
                });
            }
            let w = (rb * leg.rotation).inverse() * (d / length);
            let (t1, t2) = LegFrame::angles_towards(&w);
            let rc = rb * leg.rotation * hinge_rotation(t1, t2);
            let cyl = Isometry3::from_parts(Translation3::from(a.coords), rc.into());
            let rod = Isometry3::from_parts(Translation3::from(b.coords), rc.into());
            let k = self.cylinder_body(i);
            write_body(
                &mut q,
                k,
                &frame_at(&cyl, &(Vector3::z() * m.cylinder.com_distance)),
            );
            write_body(
                &mut q,
                k + 1,
                &frame_at(&rod, &(-Vector3::z() * m.rod.com_distance)),
            );
        }
        Ok(q)
    }

    /// The rates `q̇` with ring 2 (and a moving ring 1) moving by the given twists, the
    /// legs' rates solved from `φ_q q̇ = 0`.
    pub fn velocities(
        &self,
        q: &DVector<f64>,
        platform: &Twist,
        base: &Twist,
    ) -> Result<DVector<f64>, MjcfError> {
        let m = self.model.masses();
        let n = self.system.coordinate_count();
        let mut v = DVector::zeros(n);
        write_rates(&mut v, q, PLATFORM_BODY, platform, &m.platform.com);
        let known = if self.base_moves() {
            write_rates(&mut v, q, BASE_BODY, base, &m.base.com);
            2
        } else {
            1
        };
        // Unknowns: the 12 leg bodies; equations: the 72 joint rows and their normalizations.
        let jac = self.system.jacobian(q)?;
        let first = COORDS_PER_BODY * known;
        let unknown = n - first;
        let rows: Vec<usize> = (0..6 * ROWS_PER_LEG)
            .chain((6 * ROWS_PER_LEG + known)..jac.nrows())
            .collect();
        let mut a = DMatrix::zeros(rows.len(), unknown);
        let mut rhs = DVector::zeros(rows.len());
        for (r, &row) in rows.iter().enumerate() {
            a.row_mut(r)
                .copy_from(&jac.view((row, first), (1, unknown)));
            rhs[r] = -(jac.view((row, 0), (1, first)) * v.rows(0, first))[0];
        }
        let x = a
            .lu()
            .solve(&rhs)
            .filter(|x| x.iter().all(|t| t.is_finite()))
            .ok_or_else(|| MjcfError::Unreachable {
                what: "the legs' rates are undetermined (a universal joint is singular)"
                    .to_string(),
            })?;
        v.rows_mut(first, unknown).copy_from(&x);
        Ok(v)
    }

    /// Ring 2's frame pose (its joints' frame, not its centre of mass) in `q`.
    pub fn platform_pose(&self, q: &DVector<f64>) -> Result<Isometry3<f64>, MjcfError> {
        frame_of(q, PLATFORM_BODY, &self.model.masses().platform.com)
    }

    /// Ring 1's frame pose in `q` (the identity on a fixed base).
    pub fn base_pose(&self, q: &DVector<f64>) -> Result<Isometry3<f64>, MjcfError> {
        if self.base_moves() {
            frame_of(q, BASE_BODY, &self.model.masses().base.com)
        } else {
            Ok(Isometry3::identity())
        }
    }
}

/// `Rx(θ₁) Ry(θ₂)`: the universal joint's rotation, first hinge about x, second about the
/// turned y.
pub fn hinge_rotation(theta1: f64, theta2: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), theta1)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), theta2)
}

/// The centre-of-mass frame of a body whose reference frame is at `frame` and whose centre
/// of mass sits at `com` in it.
fn frame_at(frame: &Isometry3<f64>, com: &Vector3<f64>) -> Isometry3<f64> {
    let p = frame * nalgebra::Point3::from(*com);
    Isometry3::from_parts(Translation3::from(p.coords), frame.rotation)
}

fn write_body(q: &mut DVector<f64>, k: usize, pose: &Isometry3<f64>) {
    let o = COORDS_PER_BODY * k;
    q.fixed_rows_mut::<3>(o).copy_from(&pose.translation.vector);
    q.fixed_rows_mut::<4>(o + 3)
        .copy_from(&from_unit_quaternion(&pose.rotation));
}

fn write_rates(v: &mut DVector<f64>, q: &DVector<f64>, k: usize, t: &Twist, com: &Vector3<f64>) {
    let o = COORDS_PER_BODY * k;
    let p = q.fixed_rows::<4>(o + 3).into_owned();
    let a = rotation_matrix(&p);
    let v_com = t.linear + t.angular.cross(&(a * com));
    v.fixed_rows_mut::<3>(o).copy_from(&v_com);
    v.fixed_rows_mut::<4>(o + 3)
        .copy_from(&p_dot_from_omega_body(&p, &(a.transpose() * t.angular)));
}

/// The reference-frame pose of body `k` whose centre of mass sits at `com` in that frame.
pub(crate) fn frame_of(
    q: &DVector<f64>,
    k: usize,
    com: &Vector3<f64>,
) -> Result<Isometry3<f64>, MjcfError> {
    let o = COORDS_PER_BODY * k;
    let rot = to_unit_quaternion(&q.fixed_rows::<4>(o + 3).into_owned())?;
    let r = q.fixed_rows::<3>(o).into_owned();
    Ok(Isometry3::from_parts(
        Translation3::from(r - rot * com),
        rot,
    ))
}
