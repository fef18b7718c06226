//! The mechanism in the multibody formulation: assembly, rates, forces and motion checked
//! against constraint residuals, finite differences, virtual work and energy
//! conservation, and its MuJoCo joint state against an independent forward kinematics of
//! the exported joint chain.

mod common;

use common::xml::parse;
use common::{pos, quat};
use nalgebra::{DVector, Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_kinematics::{builtin_cpr, leg_lengths};
use stewart_mjcf::{names, to_mjcf, Actuators, Base, Mechanism, MjcfOptions, Model, Twist};

fn models() -> [Model; 2] {
    let fixed = Model::with_defaults(builtin_cpr());
    let springs = fixed.on_default_springs().unwrap();
    [fixed, springs]
}

fn random_vec(rng: &mut ChaCha8Rng, h: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-h..h),
        rng.random_range(-h..h),
        rng.random_range(-h..h),
    )
}

/// A random configuration: ring 2 near home (relative to ring 1), ring 1 near its design
/// pose when it moves, and random twists.
fn random_state(
    mech: &Mechanism,
    rng: &mut ChaCha8Rng,
) -> (Isometry3<f64>, Isometry3<f64>, Twist, Twist) {
    let home = mech.model().home_pose();
    let relative = Isometry3::new(random_vec(rng, 0.05), random_vec(rng, 0.15)) * home;
    let (base, base_twist) = if mech.base_moves() {
        (
            Isometry3::new(random_vec(rng, 0.01), random_vec(rng, 0.02)),
            Twist {
                linear: random_vec(rng, 0.05),
                angular: random_vec(rng, 0.2),
            },
        )
    } else {
        (Isometry3::identity(), Twist::default())
    };
    let twist = Twist {
        linear: random_vec(rng, 0.1),
        angular: random_vec(rng, 0.5),
    };
    (base * relative, base, twist, base_twist)
}

#[test]
fn assembled_states_satisfy_the_constraints_and_keep_the_twists() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for model in models() {
        let mech = Mechanism::new(&model).unwrap();
        for _ in 0..20 {
            let (platform, base, twist, base_twist) = random_state(&mech, &mut rng);
            let q = mech.assemble(&platform, &base).unwrap();
            let phi = mech.system().phi(&q).unwrap();
            assert!(phi.amax() < 1e-14, "phi {}", phi.amax());
            let v = mech.velocities(&q, &twist, &base_twist).unwrap();
            let drift = mech.system().jacobian(&q).unwrap() * &v;
            assert!(drift.amax() < 1e-13, "phi_q v {}", drift.amax());
            let back = mech.platform_twist(&q, &v);
            assert!((back.linear - twist.linear).norm() < 1e-14);
            assert!((back.angular - twist.angular).norm() < 1e-14);
            let back = mech.base_twist(&q, &v);
            assert!((back.linear - base_twist.linear).norm() < 1e-14);
            let p = mech.platform_pose(&q).unwrap();
            assert!((p.translation.vector - platform.translation.vector).norm() < 1e-14);
            assert!(p.rotation.angle_to(&platform.rotation) < 1e-14);
        }
    }
}

#[test]
fn a_fixed_base_cannot_be_moved() {
    let model = Model::with_defaults(builtin_cpr());
    let mech = Mechanism::new(&model).unwrap();
    let moved = Isometry3::translation(0.0, 0.0, 0.1);
    assert!(mech.assemble(&model.home_pose(), &moved).is_err());
}

/// Potential energy of gravity, the springs and constant leg forces (`−Σ f_i C_i`).
fn potential(mech: &Mechanism, q: &DVector<f64>, forces: &[f64; 6]) -> f64 {
    let g = mech.model().geometry();
    let base = mech.base_pose(q).unwrap();
    let relative = base.inverse() * mech.platform_pose(q).unwrap();
    let c = leg_lengths(g, &relative);
    let legs: f64 = (0..6).map(|i| -forces[i] * c[i]).sum();
    let springs = match mech.model().base() {
        Base::Fixed => 0.0,
        Base::Springs(s) => s
            .springs
            .iter()
            .map(|k| {
                let p = base * Point3::from(k.attachment);
                let stretch = (k.anchor - p.coords).norm() - k.rest_length;
                0.5 * k.stiffness * stretch * stretch
            })
            .sum(),
    };
    mech.system().potential_energy(q).unwrap() + springs + legs
}

/// Holding forces make the potential stationary: its derivative along each of ring 2's
/// six motions vanishes (virtual work), measured against the weight's own derivative.
#[test]
fn holding_forces_make_the_potential_stationary() {
    let model = Model::with_defaults(builtin_cpr());
    let mech = Mechanism::new(&model).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..5 {
        let (pose, base, _, _) = random_state(&mech, &mut rng);
        let q = mech.assemble(&pose, &base).unwrap();
        let hold = mech.holding_forces(&q).unwrap();
        let h = 1e-5;
        for k in 0..6 {
            let mut d = [0.0; 6];
            d[k] = h;
            let step = |s: f64| {
                let delta = Isometry3::new(
                    Vector3::new(d[0], d[1], d[2]) * s,
                    Vector3::new(d[3], d[4], d[5]) * s,
                );
                let moved = Isometry3::from_parts(
                    Translation3::from(pose.translation.vector + delta.translation.vector),
                    delta.rotation * pose.rotation,
                );
                mech.assemble(&moved, &base).unwrap()
            };
            let (qp, qm) = (step(1.0), step(-1.0));
            let dv = (potential(&mech, &qp, &hold) - potential(&mech, &qm, &hold)) / (2.0 * h);
            let dg = (mech.system().potential_energy(&qp).unwrap()
                - mech.system().potential_energy(&qm).unwrap())
                / (2.0 * h);
            let scale = model.masses().moving_mass() * 9.81 * 0.5;
            assert!(
                dv.abs() < 1e-7 * scale,
                "direction {k}: dV = {dv}, dV_gravity = {dg}"
            );
        }
    }
}

/// Constant leg forces, gravity and the springs are conservative: the total energy of a
/// free motion stays constant.
#[test]
fn motion_under_constant_leg_forces_conserves_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for model in models() {
        let mech = Mechanism::new(&model).unwrap();
        let (pose, base, twist, base_twist) = random_state(&mech, &mut rng);
        let q = mech.assemble(&pose, &base).unwrap();
        let v = mech.velocities(&q, &twist, &base_twist).unwrap();
        let hold = mech.holding_forces(&q).unwrap();
        let forces: [f64; 6] = std::array::from_fn(|i| hold[i] * (1.0 + 0.02 * (i as f64 - 2.5)));
        let energy = |q: &DVector<f64>, v: &DVector<f64>| {
            mech.system().kinetic_energy(q, v).unwrap() + potential(&mech, q, &forces)
        };
        let e0 = energy(&q, &v);
        let k0 = mech.system().kinetic_energy(&q, &v).unwrap();
        let mut state = stewart_multibody::integrate::State {
            t: 0.0,
            q: q.clone(),
            q_dot: v,
        };
        let applied = |_: f64, q: &DVector<f64>, _: &DVector<f64>| mech.applied_forces(q, &forces);
        let mut k_max: f64 = k0;
        for _ in 0..100 {
            mech.system()
                .step_rk4(&mut state, 2e-3, &Default::default(), &applied)
                .unwrap();
            k_max = k_max.max(
                mech.system()
                    .kinetic_energy(&state.q, &state.q_dot)
                    .unwrap(),
            );
        }
        let drift = (energy(&state.q, &state.q_dot) - e0).abs();
        assert!(
            drift < 1e-8 * k_max,
            "drift {drift} J, kinetic energy up to {k_max} J"
        );
        // The test is not idle: the motion exchanges energy.
        let k1 = mech
            .system()
            .kinetic_energy(&state.q, &state.q_dot)
            .unwrap();
        assert!((k1 - k0).abs() > 1e-3 * k0, "{k0} -> {k1}");
    }
}

/// `simulate` samples what stepping by hand gives.
#[test]
fn simulate_samples_the_motion() {
    let model = Model::with_defaults(builtin_cpr());
    let mech = Mechanism::new(&model).unwrap();
    let q = mech
        .assemble(&model.home_pose(), &Isometry3::identity())
        .unwrap();
    let v = DVector::zeros(q.len());
    let traj = mech.simulate(&q, &v, &[0.0; 6], 1e-3, 20, 5).unwrap();
    assert_eq!(traj.times.len(), 5);
    assert!((traj.times[4] - 0.02).abs() < 1e-15);
    // Without leg forces the ring sinks, and starts with the free-fall-like acceleration
    // found by the dynamics: z(t) ≈ z0 + a t² / 2.
    let a = mech
        .accelerations(&q, &v, &[0.0; 6])
        .unwrap()
        .platform
        .linear
        .z;
    let dz = traj.platform[1].translation.vector.z - traj.platform[0].translation.vector.z;
    let t = traj.times[1];
    assert!(
        (dz - 0.5 * a * t * t).abs() < 1e-3 * (0.5 * a * t * t).abs(),
        "{dz} vs {}",
        0.5 * a * t * t
    );
}

fn free_pose(v: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(v[3], v[4], v[5], v[6])),
    )
}

/// The joint state read through MuJoCo's conventions (body pose, then each hinge about its
/// local axis in order, then the slide along its axis from `ref`), computed here from the
/// exported XML: every rod tip lands on its ring-2 joint. Rates by finite differences.
#[test]
fn joint_state_closes_the_exported_chain_and_differentiates_its_positions() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for model in models() {
        let root = parse(&to_mjcf(&model, &MjcfOptions::new(Actuators::Force)).unwrap()).unwrap();
        let mech = Mechanism::new(&model).unwrap();
        for _ in 0..5 {
            let (pose, base, twist, base_twist) = random_state(&mech, &mut rng);
            let q = mech.assemble(&pose, &base).unwrap();
            let v = mech.velocities(&q, &twist, &base_twist).unwrap();
            let s = mech.joint_state(&q, &v).unwrap();
            let ring2 = free_pose(&s.qpos[names::RING2_FREE]);
            let ring1 = match s.qpos.get(names::RING1_FREE) {
                Some(p) => free_pose(p),
                None => Isometry3::identity(),
            };
            assert_eq!(s.qpos.len(), if mech.base_moves() { 20 } else { 19 });
            for i in 0..6 {
                let cyl = root.find("body", &names::cylinder(i));
                let rod = &cyl.kids("body")[0];
                let hinge = |k: usize| {
                    let j = root.find("joint", &names::hinge(i, k));
                    let a = j.numbers("axis");
                    let axis = nalgebra::Unit::new_normalize(Vector3::new(a[0], a[1], a[2]));
                    UnitQuaternion::from_axis_angle(&axis, s.qpos[&names::hinge(i, k)][0])
                };
                let slide = root.find("joint", &names::slide(i));
                let travel = s.qpos[&names::slide(i)][0] - slide.numbers("ref")[0];
                let cyl_pose = ring1
                    * Isometry3::from_parts(Translation3::from(pos(cyl)), quat(cyl))
                    * Isometry3::from_parts(Translation3::identity(), hinge(1) * hinge(2));
                let rod_pose = cyl_pose * Isometry3::translation(0.0, 0.0, pos(rod).z + travel);
                let tip = rod_pose * Point3::origin();
                let b = ring2 * Point3::from(pos(root.find("site", &names::platform_site(i))));
                assert!((tip - b).norm() < 1e-13, "leg {i}: {}", (tip - b).norm());
            }
            // Rates: central differences of the joint positions along the twists.
            let h = 1e-6;
            let moved = |sgn: f64| {
                let advance = |p: &Isometry3<f64>, t: &Twist| {
                    Isometry3::from_parts(
                        Translation3::from(p.translation.vector + t.linear * (sgn * h)),
                        UnitQuaternion::from_scaled_axis(t.angular * (sgn * h)) * p.rotation,
                    )
                };
                let b = if mech.base_moves() {
                    advance(&base, &base_twist)
                } else {
                    base
                };
                let q = mech.assemble(&advance(&pose, &twist), &b).unwrap();
                mech.joint_state(&q, &DVector::zeros(q.len())).unwrap()
            };
            let (sp, sm) = (moved(1.0), moved(-1.0));
            for (name, vel) in &s.qvel {
                if vel.len() == 1 {
                    let fd = (sp.qpos[name][0] - sm.qpos[name][0]) / (2.0 * h);
                    assert!((fd - vel[0]).abs() < 1e-7, "{name}: {fd} vs {}", vel[0]);
                } else {
                    // Free joint: origin velocity in the world, angular velocity in the body.
                    let fd: Vec<f64> = (0..3)
                        .map(|k| (sp.qpos[name][k] - sm.qpos[name][k]) / (2.0 * h))
                        .collect();
                    for k in 0..3 {
                        assert!((fd[k] - vel[k]).abs() < 1e-7, "{name}[{k}]");
                    }
                    let r = free_pose(&s.qpos[name]).rotation;
                    let w = r * Vector3::new(vel[3], vel[4], vel[5]);
                    let expected = if name == names::RING2_FREE {
                        twist.angular
                    } else {
                        base_twist.angular
                    };
                    assert!((w - expected).norm() < 1e-13, "{name}");
                }
            }
        }
    }
}
