//! A state of the [`Mechanism`] in MuJoCo's joint coordinates (`qpos`, `qvel`) of the
//! exported model, joint by joint.
//!
//! * Free joints: `qpos = [origin, w, x, y, z]` of the ring frame, `qvel = [origin
//!   velocity (model frame), angular velocity (ring frame)]`.
//! * Hinges: the universal joint's angles `Rx(θ₁) Ry(θ₂)` from the home leg frame.
//! * Slides: the leg length (the joint's `ref` is the home length).

use std::collections::BTreeMap;

use nalgebra::{DVector, Isometry3, Vector3};
use serde::Serialize;
use stewart_multibody::euler::{omega_global, rotation_matrix};

use crate::error::MjcfError;
use crate::mechanism::{Mechanism, Twist, BASE_BODY};
use crate::motion::ring_twist;
use crate::names;

/// Joint positions and velocities by joint name.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct JointState {
    /// `qpos` of each joint (7 values for a free joint, 1 otherwise).
    pub qpos: BTreeMap<String, Vec<f64>>,
    /// `qvel` of each joint (6 values for a free joint, 1 otherwise).
    pub qvel: BTreeMap<String, Vec<f64>>,
}

impl Mechanism {
    /// The MuJoCo joint state of `(q, q̇)`.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use stewart_mjcf::{names, Mechanism, Model, Twist};
    /// let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
    /// let mech = Mechanism::new(&model).unwrap();
    /// let q = mech.assemble(&model.home_pose(), &Isometry3::identity()).unwrap();
    /// let v = mech.velocities(&q, &Twist::default(), &Twist::default()).unwrap();
    /// let s = mech.joint_state(&q, &v).unwrap();
    /// // At the home pose the slides stand at the home lengths and the hinges at zero.
    /// assert!((s.qpos[&names::slide(0)][0] - mech.legs()[0].length).abs() < 1e-12);
    /// assert!(s.qpos[&names::hinge(0, 1)][0].abs() < 1e-12);
    /// ```
    pub fn joint_state(
        &self,
        q: &DVector<f64>,
        q_dot: &DVector<f64>,
    ) -> Result<JointState, MjcfError> {
        let sys = self.system();
        let masses = self.model().masses();
        let mut out = JointState::default();
        let platform = self.platform_pose(q)?;
        let twist = self.platform_twist(q, q_dot);
        insert_free(&mut out, names::RING2_FREE, &platform, &twist);
        let base = self.base_pose(q)?;
        let base_twist = if self.base_moves() {
            let t = ring_twist(&sys.body_state(q, Some(q_dot), BASE_BODY), &masses.base.com);
            insert_free(&mut out, names::RING1_FREE, &base, &t);
            t
        } else {
            Twist::default()
        };
        let rb = base.rotation.to_rotation_matrix();
        let g = self.model().geometry();
        for (i, leg) in self.legs().iter().enumerate() {
            let k = self.cylinder_body(i);
            let cyl = sys.body_state(q, Some(q_dot), k);
            let rod = sys.body_state(q, Some(q_dot), k + 1);
            let rc = rotation_matrix(&cyl.p);
            let to_home = (rb * leg.rotation).inverse();
            let m = to_home.matrix() * rc;
            let (t1, t2) = crate::model::LegFrame::angles_towards(&m.column(2).into());
            let arm_a = rb * g.base()[i];
            let a = base.translation.vector + arm_a;
            let v_a = base_twist.linear + base_twist.angular.cross(&arm_a);
            let u = rc * Vector3::z();
            let tip_arm = rc * (Vector3::z() * masses.rod.com_distance);
            let tip = rod.r + tip_arm;
            let w_rod = omega_global(&rod.p, &rod.p_dot);
            let v_tip = rod.r_dot + w_rod.cross(&tip_arm);
            let w_rel = to_home * (omega_global(&cyl.p, &cyl.p_dot) - base_twist.angular);
            let (s1, c1) = t1.sin_cos();
            let values = [
                (names::hinge(i, 1), t1, w_rel.x),
                (names::hinge(i, 2), t2, w_rel.y * c1 + w_rel.z * s1),
                (names::slide(i), (tip - a).dot(&u), (v_tip - v_a).dot(&u)),
            ];
            for (name, pos, vel) in values {
                out.qpos.insert(name.clone(), vec![pos]);
                out.qvel.insert(name, vec![vel]);
            }
        }
        Ok(out)
    }
}

fn insert_free(out: &mut JointState, name: &str, pose: &Isometry3<f64>, twist: &Twist) {
    let t = pose.translation.vector;
    let r = &pose.rotation;
    let local = r.inverse() * twist.angular;
    out.qpos
        .insert(name.to_string(), vec![t.x, t.y, t.z, r.w, r.i, r.j, r.k]);
    out.qvel.insert(
        name.to_string(),
        vec![
            twist.linear.x,
            twist.linear.y,
            twist.linear.z,
            local.x,
            local.y,
            local.z,
        ],
    );
}
