//! Forces, accelerations and trajectories of the [`Mechanism`]: leg forces along the
//! slides, the springs of a spring-held ring 1, forward dynamics with Lagrange multipliers
//! and RK4 with projection (the multibody crate).

use nalgebra::{DVector, Isometry3, Matrix6, Vector3, Vector6};
use stewart_multibody::dynamics::{point_force, Baumgarte};
use stewart_multibody::euler::{g_matrix, omega_global, rotation_matrix};
use stewart_multibody::integrate::State;
use stewart_multibody::{BodyState, COORDS_PER_BODY};

use crate::error::{finite, positive, MjcfError};
use crate::mechanism::{Mechanism, Twist, BASE_BODY, PLATFORM_BODY};
use crate::model::Base;

/// Linear acceleration of a ring frame's origin and angular acceleration, model frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RingAcceleration {
    /// Acceleration of the frame's origin, m/s².
    pub linear: Vector3<f64>,
    /// Angular acceleration, rad/s².
    pub angular: Vector3<f64>,
}

/// Accelerations of both rings (ring 1's are zero on a fixed base).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Accelerations {
    /// Ring 2.
    pub platform: RingAcceleration,
    /// Ring 1.
    pub base: RingAcceleration,
}

/// Ring poses sampled along a simulated motion.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample times, s (the first is 0).
    pub times: Vec<f64>,
    /// Ring 2's frame pose at each sample.
    pub platform: Vec<Isometry3<f64>>,
    /// Ring 1's frame pose at each sample.
    pub base: Vec<Isometry3<f64>>,
}

impl Mechanism {
    /// Generalized forces of the leg forces `forces` (N, positive extends the leg: the rod
    /// is pushed away from the cylinder along their common axis) and of the springs of a
    /// spring-held ring 1.
    pub fn applied_forces(&self, q: &DVector<f64>, forces: &[f64; 6]) -> DVector<f64> {
        let sys = self.system();
        let mut out = DVector::zeros(sys.coordinate_count());
        let mut add = |k: usize, f: nalgebra::SVector<f64, 7>| {
            let mut dst = out.fixed_rows_mut::<7>(COORDS_PER_BODY * k);
            dst += f;
        };
        for (i, &f) in forces.iter().enumerate() {
            let k = self.cylinder_body(i);
            let cyl = sys.body_state(q, None, k);
            let rod = sys.body_state(q, None, k + 1);
            let u = rotation_matrix(&cyl.p) * Vector3::z();
            add(k, point_force(&cyl, &Vector3::zeros(), &(-u * f)));
            add(k + 1, point_force(&rod, &Vector3::zeros(), &(u * f)));
        }
        if let Base::Springs(springs) = self.model().base() {
            let base = sys.body_state(q, None, BASE_BODY);
            let a = rotation_matrix(&base.p);
            let com = self.model().masses().base.com;
            for s in &springs.springs {
                let arm = s.attachment - com;
                let force = s.force_at(&(base.r + a * arm));
                add(BASE_BODY, point_force(&base, &arm, &force));
            }
        }
        out
    }

    /// Accelerations of the rings at `(q, q̇)` under gravity and the leg forces.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use stewart_mjcf::{Mechanism, Model, Twist};
    /// let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
    /// let mech = Mechanism::new(&model).unwrap();
    /// let q = mech.assemble(&model.home_pose(), &Isometry3::identity()).unwrap();
    /// let v = mech.velocities(&q, &Twist::default(), &Twist::default()).unwrap();
    /// // Without leg forces ring 2 starts to fall (the legs fold on their joints).
    /// let a = mech.accelerations(&q, &v, &[0.0; 6]).unwrap();
    /// assert!(a.platform.linear.z < 0.0);
    /// ```
    pub fn accelerations(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
        forces: &[f64; 6],
    ) -> Result<Accelerations, MjcfError> {
        finite("leg forces", forces)?;
        let applied = self.applied_forces(q, forces);
        let acc = self
            .system()
            .accelerations(q, q_dot, &applied, &Baumgarte::default())?;
        let m = self.model().masses();
        let platform = ring_acceleration(
            &self.system().body_state(q, Some(q_dot), PLATFORM_BODY),
            &acc.q_ddot,
            PLATFORM_BODY,
            &m.platform.com,
        );
        let base = if self.base_moves() {
            ring_acceleration(
                &self.system().body_state(q, Some(q_dot), BASE_BODY),
                &acc.q_ddot,
                BASE_BODY,
                &m.base.com,
            )
        } else {
            RingAcceleration::default()
        };
        Ok(Accelerations { platform, base })
    }

    /// The leg forces that hold ring 2 still at rest in configuration `q` (its six
    /// accelerations are affine in the forces: solved from seven evaluations).
    pub fn holding_forces(&self, q: &DVector<f64>) -> Result<[f64; 6], MjcfError> {
        let rest = DVector::zeros(self.system().coordinate_count());
        let six = |f: &[f64; 6]| -> Result<Vector6<f64>, MjcfError> {
            let a = self.accelerations(q, &rest, f)?.platform;
            Ok(Vector6::new(
                a.linear.x,
                a.linear.y,
                a.linear.z,
                a.angular.x,
                a.angular.y,
                a.angular.z,
            ))
        };
        let a0 = six(&[0.0; 6])?;
        let mut b = Matrix6::zeros();
        for k in 0..6 {
            let mut f = [0.0; 6];
            f[k] = 1.0;
            b.set_column(k, &(six(&f)? - a0));
        }
        let f = b.lu().solve(&(-a0)).ok_or_else(|| MjcfError::Unreachable {
            what: "the legs cannot hold ring 2 (singular pose)".to_string(),
        })?;
        Ok([f[0], f[1], f[2], f[3], f[4], f[5]])
    }

    /// Integrates the motion from `(q, q̇)` under gravity, the springs and constant leg
    /// forces for `steps` RK4 steps of `dt` (with projection onto the constraints),
    /// sampling the ring poses every `sample_every` steps (and at the start).
    pub fn simulate(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
        forces: &[f64; 6],
        dt: f64,
        steps: usize,
        sample_every: usize,
    ) -> Result<Trajectory, MjcfError> {
        positive("dt", dt)?;
        finite("leg forces", forces)?;
        let every = sample_every.max(1);
        let mut state = State {
            t: 0.0,
            q: q.clone(),
            q_dot: q_dot.clone(),
        };
        let applied = |_: f64, q: &DVector<f64>, _: &DVector<f64>| self.applied_forces(q, forces);
        let mut out = Trajectory::default();
        let sample = |s: &State, out: &mut Trajectory| -> Result<(), MjcfError> {
            out.times.push(s.t);
            out.platform.push(self.platform_pose(&s.q)?);
            out.base.push(self.base_pose(&s.q)?);
            Ok(())
        };
        sample(&state, &mut out)?;
        for step in 1..=steps {
            self.system()
                .step_rk4(&mut state, dt, &Baumgarte::default(), &applied)?;
            state.t = step as f64 * dt;
            if step % every == 0 {
                sample(&state, &mut out)?;
            }
        }
        Ok(out)
    }

    /// Ring 2's twist (frame origin velocity and angular velocity) in `(q, q̇)`.
    pub fn platform_twist(&self, q: &DVector<f64>, q_dot: &DVector<f64>) -> Twist {
        ring_twist(
            &self.system().body_state(q, Some(q_dot), PLATFORM_BODY),
            &self.model().masses().platform.com,
        )
    }

    /// Ring 1's twist in `(q, q̇)` (zero on a fixed base).
    pub fn base_twist(&self, q: &DVector<f64>, q_dot: &DVector<f64>) -> Twist {
        if self.base_moves() {
            ring_twist(
                &self.system().body_state(q, Some(q_dot), BASE_BODY),
                &self.model().masses().base.com,
            )
        } else {
            Twist::default()
        }
    }
}

/// The twist of a ring frame whose centre of mass is at `com` in it.
pub(crate) fn ring_twist(s: &BodyState, com: &Vector3<f64>) -> Twist {
    let w = omega_global(&s.p, &s.p_dot);
    let arm = rotation_matrix(&s.p) * com;
    Twist {
        linear: s.r_dot - w.cross(&arm),
        angular: w,
    }
}

/// Origin and angular accelerations of a ring frame from its body's `q̈`:
/// `α = 2 G(p) p̈` (the `2 Ġ ṗ` term vanishes) and `a_o = r̈ − α × (A c) − ω × (ω × A c)`.
fn ring_acceleration(
    s: &BodyState,
    q_ddot: &DVector<f64>,
    k: usize,
    com: &Vector3<f64>,
) -> RingAcceleration {
    let o = COORDS_PER_BODY * k;
    let r_dd = q_ddot.fixed_rows::<3>(o).into_owned();
    let p_dd = q_ddot.fixed_rows::<4>(o + 3).into_owned();
    let w = omega_global(&s.p, &s.p_dot);
    let alpha = g_matrix(&s.p) * p_dd * 2.0;
    let arm = rotation_matrix(&s.p) * com;
    RingAcceleration {
        linear: r_dd - alpha.cross(&arm) - w.cross(&w.cross(&arm)),
        angular: alpha,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    /// Ring 2 held at rest by the holding forces does not accelerate.
    #[test]
    fn holding_forces_hold() {
        let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
        let mech = Mechanism::new(&model).unwrap();
        let q = mech
            .assemble(&model.home_pose(), &Isometry3::identity())
            .unwrap();
        let rest = DVector::zeros(q.len());
        let f = mech.holding_forces(&q).unwrap();
        let a = mech.accelerations(&q, &rest, &f).unwrap();
        assert!(a.platform.linear.norm() < 1e-10, "{}", a.platform.linear);
        assert!(a.platform.angular.norm() < 1e-10, "{}", a.platform.angular);
    }
}
