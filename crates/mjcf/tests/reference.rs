//! The reference numbers: seeded, self-consistent and in the exported model's joints.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, within_limits};
use stewart_mjcf::{names, reference, Model, ReferenceOptions, REFERENCE_FORMAT};

fn small(seed: u64) -> ReferenceOptions {
    ReferenceOptions {
        seed,
        poses: 3,
        states: 2,
        duration: 0.02,
        ..ReferenceOptions::default()
    }
}

fn pose(p: &[f64; 3], q: &[f64; 4]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
    )
}

#[test]
fn cases_are_consistent_with_the_kinematics() {
    let g = builtin_cpr();
    let model = Model::with_defaults(g.clone());
    let r = reference(&model, &small(11)).unwrap();
    assert_eq!(r.format, REFERENCE_FORMAT);
    assert_eq!(r.kinematics.len(), 3);
    for k in &r.kinematics {
        let p = pose(&k.position, &k.quaternion);
        // Lengths are the inverse kinematics of the pose (seed eqs. 2-3) ...
        let ik = leg_lengths(&g, &p);
        for (a, b) in ik.iter().zip(&k.lengths) {
            assert!((a - b).abs() < 1e-15);
        }
        assert!(within_limits(&g, &k.lengths));
        // ... and the pose is the assembly mode reached from home.
        let sol = fk::newton(&g, &k.lengths, &g.home_pose(), &Default::default()).unwrap();
        assert!((sol.pose.translation.vector - p.translation.vector).norm() < 1e-9);
        assert!(k.quaternion[0] >= 0.0);
    }
    for (set, moving) in [(&r.fixed, false), (&r.springs, true)] {
        assert_eq!(set.states.len(), 2);
        for c in &set.states {
            assert_eq!(c.joints.qpos.len(), if moving { 20 } else { 19 });
            assert_eq!(c.joints.qvel.len(), c.joints.qpos.len());
            assert_eq!(c.joints.qpos[names::RING2_FREE].len(), 7);
            assert_eq!(c.joints.qvel[names::RING2_FREE].len(), 6);
            assert_eq!(c.ring1.is_some(), moving);
            let a = c.ring2.linear_acceleration;
            assert!(a
                .iter()
                .chain(&c.ring2.angular_acceleration)
                .all(|x| x.is_finite()));
            assert!(c.leg_forces.iter().all(|f| f.is_finite() && *f != 0.0));
        }
        let t = &set.trajectory;
        assert_eq!(t.times.len(), t.ring2.position.len());
        assert_eq!(t.times.len(), 3, "0, 10 and 20 ms");
        // The first sample is the initial state.
        let q0 = &t.joints.qpos[names::RING2_FREE];
        let p0 = t.ring2.position[0];
        assert!((Vector3::new(q0[0], q0[1], q0[2]) - Vector3::from(p0)).norm() < 1e-15);
        assert_eq!(t.ring1.is_some(), moving);
    }
}

#[test]
fn the_seed_decides_the_cases() {
    let model = Model::with_defaults(builtin_cpr());
    let a = reference(&model, &small(3)).unwrap();
    let b = reference(&model, &small(3)).unwrap();
    let c = reference(&model, &small(4)).unwrap();
    assert_eq!(a.kinematics[0].lengths, b.kinematics[0].lengths);
    assert_eq!(
        a.springs.trajectory.ring2.position,
        b.springs.trajectory.ring2.position
    );
    assert_ne!(a.kinematics[0].lengths, c.kinematics[0].lengths);
}

#[test]
fn bad_options_name_the_field() {
    let model = Model::with_defaults(builtin_cpr());
    let mut o = small(1);
    o.duration = -1.0;
    let e = reference(&model, &o).unwrap_err().to_string();
    assert!(e.contains("duration = -1"), "{e}");
    let mut o = small(1);
    o.dt = f64::NAN;
    assert!(reference(&model, &o)
        .unwrap_err()
        .to_string()
        .contains("dt"));
}
