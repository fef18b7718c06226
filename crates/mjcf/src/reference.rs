//! Our numbers for a cross-check against MuJoCo: for a seeded set of cases, the inverse
//! kinematics of random poses, the rings' accelerations under given leg forces at given
//! states, and short trajectories, on a fixed base and on a base held by springs. States
//! are given in the exported model's joint coordinates ([`JointState`]).

use nalgebra::{DVector, Isometry3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use stewart_kinematics::sample::{workspace_pose, PoseBox};
use stewart_kinematics::{conditioning, fk, leg_lengths, within_limits};

use crate::error::{positive, MjcfError};
use crate::mechanism::{Mechanism, Twist};
use crate::model::{Base, Model};
use crate::motion::Accelerations;
use crate::mujoco_state::JointState;

/// What to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceOptions {
    /// Seed of the random cases.
    pub seed: u64,
    /// Number of random poses for the kinematic check.
    pub poses: usize,
    /// Number of random states per base for the acceleration check.
    pub states: usize,
    /// Length of each trajectory, s.
    pub duration: f64,
    /// Our integration step (RK4 with projection), s.
    pub dt: f64,
    /// Interval between trajectory samples, s (a multiple of `dt`).
    pub sample_interval: f64,
}

impl Default for ReferenceOptions {
    /// Seed 5, 20 poses, 10 states per base, 0.5 s trajectories integrated at 2 ms and
    /// sampled every 10 ms.
    fn default() -> Self {
        ReferenceOptions {
            seed: 5,
            poses: 20,
            states: 10,
            duration: 0.5,
            dt: 2e-3,
            sample_interval: 1e-2,
        }
    }
}

/// The format tag of [`Reference`].
pub const REFERENCE_FORMAT: &str = "stewart-mujoco-reference/1";

/// Our numbers, ready to be written as JSON.
#[derive(Clone, Debug, Serialize)]
pub struct Reference {
    /// [`REFERENCE_FORMAT`].
    pub format: &'static str,
    /// Seed of the cases.
    pub seed: u64,
    /// Gravity in the model frame, m/s².
    pub gravity: [f64; 3],
    /// Mass of the whole mechanism, kg.
    pub total_mass: f64,
    /// Kinematic cases: a pose of ring 2 and its leg lengths (seed eqs. 2–3).
    pub kinematics: Vec<KinematicCase>,
    /// Dynamics on a fixed base.
    pub fixed: DynamicsSet,
    /// Dynamics on a base held by springs.
    pub springs: DynamicsSet,
}

/// A pose of ring 2 (frame origin and `[w, x, y, z]`) and its inverse kinematics.
#[derive(Clone, Debug, Serialize)]
pub struct KinematicCase {
    /// Leg lengths, m.
    pub lengths: [f64; 6],
    /// Position of ring 2's frame, m.
    pub position: [f64; 3],
    /// Orientation of ring 2's frame.
    pub quaternion: [f64; 4],
}

/// Acceleration cases and a trajectory on one kind of base.
#[derive(Clone, Debug, Serialize)]
pub struct DynamicsSet {
    /// `fixed` or `springs`.
    pub base: &'static str,
    /// States with their accelerations.
    pub states: Vec<DynamicCase>,
    /// A short motion.
    pub trajectory: TrajectoryCase,
}

/// Accelerations of a ring frame, model frame.
#[derive(Clone, Debug, Serialize)]
pub struct RingAccelerationOut {
    /// Acceleration of the frame origin, m/s².
    pub linear_acceleration: [f64; 3],
    /// Angular acceleration, rad/s².
    pub angular_acceleration: [f64; 3],
}

/// A state, the leg forces applied in it and the rings' accelerations.
#[derive(Clone, Debug, Serialize)]
pub struct DynamicCase {
    /// The state in the exported model's joints.
    pub joints: JointState,
    /// Leg forces (the force actuators' controls), N.
    pub leg_forces: [f64; 6],
    /// Ring 2's accelerations.
    pub ring2: RingAccelerationOut,
    /// Ring 1's accelerations (spring-held base only).
    pub ring1: Option<RingAccelerationOut>,
}

/// Ring poses over time.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PoseSeries {
    /// Frame positions, m.
    pub position: Vec<[f64; 3]>,
    /// Frame orientations `[w, x, y, z]`.
    pub quaternion: Vec<[f64; 4]>,
}

/// A motion from a state under constant leg forces.
#[derive(Clone, Debug, Serialize)]
pub struct TrajectoryCase {
    /// The initial state.
    pub joints: JointState,
    /// Constant leg forces, N.
    pub leg_forces: [f64; 6],
    /// Our integration step, s.
    pub dt: f64,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Ring 2's poses.
    pub ring2: PoseSeries,
    /// Ring 1's poses (spring-held base only).
    pub ring1: Option<PoseSeries>,
}

/// Attempts at drawing a usable case before giving up.
const ATTEMPTS: usize = 200;
/// Largest dimensionless condition number of the leg Jacobian in a case.
const MAX_CONDITION: f64 = 100.0;

/// Our numbers for `model` (its masses, geometry and gravity; both bases are computed, the
/// spring-held one with the model's springs or the default ones).
pub fn reference(model: &Model, options: &ReferenceOptions) -> Result<Reference, MjcfError> {
    positive("duration", options.duration)?;
    positive("dt", options.dt)?;
    positive("sample_interval", options.sample_interval)?;
    let fixed = model.with_base(Base::Fixed)?;
    let springs = match model.base() {
        Base::Springs(_) => model.clone(),
        Base::Fixed => model.on_default_springs()?,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let kinematics = (0..options.poses)
        .map(|_| kinematic_case(&fixed, &mut rng))
        .collect::<Result<Vec<_>, _>>()?;
    let fixed_set = dynamics_set(&fixed, options, &mut rng)?;
    let springs_set = dynamics_set(&springs, options, &mut rng)?;
    let g = model.gravity();
    Ok(Reference {
        format: REFERENCE_FORMAT,
        seed: options.seed,
        gravity: [g.x, g.y, g.z],
        total_mass: model.masses().total_mass(),
        kinematics,
        fixed: fixed_set,
        springs: springs_set,
    })
}

/// A pose in the workspace box, well conditioned, that Newton's forward kinematics from
/// the home pose brings back (so that a mechanism driven there from home reaches it).
fn draw_pose(model: &Model, rng: &mut ChaCha8Rng) -> Result<Isometry3<f64>, MjcfError> {
    let g = model.geometry();
    let bx = PoseBox::for_geometry(g);
    for _ in 0..ATTEMPTS {
        let Some(pose) = workspace_pose(g, &bx, rng) else {
            continue;
        };
        if conditioning(g, &pose).condition_number > MAX_CONDITION {
            continue;
        }
        let lengths = leg_lengths(g, &pose);
        let Ok(sol) = fk::newton(g, &lengths, &model.home_pose(), &Default::default()) else {
            continue;
        };
        let back = sol.pose.translation.vector - pose.translation.vector;
        if back.norm() < 1e-9 && sol.pose.rotation.angle_to(&pose.rotation) < 1e-9 {
            return Ok(pose);
        }
    }
    Err(MjcfError::NoSample {
        what: "pose",
        attempts: ATTEMPTS,
    })
}

fn kinematic_case(model: &Model, rng: &mut ChaCha8Rng) -> Result<KinematicCase, MjcfError> {
    let pose = draw_pose(model, rng)?;
    let t = pose.translation.vector;
    Ok(KinematicCase {
        lengths: leg_lengths(model.geometry(), &pose),
        position: [t.x, t.y, t.z],
        quaternion: quaternion(&pose.rotation),
    })
}

fn quaternion(r: &UnitQuaternion<f64>) -> [f64; 4] {
    let s = if r.w < 0.0 { -1.0 } else { 1.0 };
    [s * r.w, s * r.i, s * r.j, s * r.k]
}

/// Mean home leg length: the scale of the random velocities, m.
fn scale(model: &Model) -> f64 {
    model.home_legs().iter().map(|l| l.length).sum::<f64>() / 6.0
}

fn symmetric(rng: &mut ChaCha8Rng, h: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-h..h),
        rng.random_range(-h..h),
        rng.random_range(-h..h),
    )
}

/// A random state: ring 2 in the workspace box (relative to ring 1), ring 1 slightly off
/// its design pose when it moves, and random twists of `speed` times the reference ones
/// (0.2 leg lengths/s and 0.5 rad/s for ring 2, half that for ring 1).
fn draw_state(
    mech: &Mechanism,
    rng: &mut ChaCha8Rng,
    speed: f64,
) -> Result<(DVector<f64>, DVector<f64>), MjcfError> {
    let model = mech.model();
    let l = scale(model);
    let relative = draw_pose(model, rng)?;
    let (base, base_twist) = if mech.base_moves() {
        let offset = symmetric(rng, 0.02 * l);
        let tilt = symmetric(rng, 1f64.to_radians());
        let pose = Isometry3::new(offset, tilt);
        let twist = Twist {
            linear: symmetric(rng, 0.1 * l * speed),
            angular: symmetric(rng, 0.25 * speed),
        };
        (pose, twist)
    } else {
        (Isometry3::identity(), Twist::default())
    };
    let platform = base * relative;
    let twist = Twist {
        linear: symmetric(rng, 0.2 * l * speed),
        angular: symmetric(rng, 0.5 * speed),
    };
    let q = mech.assemble(&platform, &base)?;
    let v = mech.velocities(&q, &twist, &base_twist)?;
    Ok((q, v))
}

/// Holding forces of ring 2 in `q` (computed as on a fixed base at the same relative pose)
/// plus a random part of `± spread` times a sixth of the moving weight.
fn draw_forces(
    mech: &Mechanism,
    q: &DVector<f64>,
    rng: &mut ChaCha8Rng,
    spread: f64,
) -> Result<[f64; 6], MjcfError> {
    let model = mech.model();
    let fixed = Mechanism::new(&model.with_base(Base::Fixed)?)?;
    let relative = mech.base_pose(q)?.inverse() * mech.platform_pose(q)?;
    let q_fixed = fixed.assemble(&relative, &Isometry3::identity())?;
    let hold = fixed.holding_forces(&q_fixed)?;
    let g = model.gravity().norm();
    let weight = model.masses().moving_mass() * if g > 0.0 { g } else { 9.81 };
    let h = spread * weight / 6.0;
    Ok(std::array::from_fn(|i| hold[i] + rng.random_range(-h..h)))
}

fn ring_out(a: &crate::motion::RingAcceleration) -> RingAccelerationOut {
    RingAccelerationOut {
        linear_acceleration: [a.linear.x, a.linear.y, a.linear.z],
        angular_acceleration: [a.angular.x, a.angular.y, a.angular.z],
    }
}

fn dynamics_set(
    model: &Model,
    options: &ReferenceOptions,
    rng: &mut ChaCha8Rng,
) -> Result<DynamicsSet, MjcfError> {
    let mech = Mechanism::new(model)?;
    let moving = mech.base_moves();
    let mut states = Vec::with_capacity(options.states);
    for _ in 0..options.states {
        let (q, v) = draw_state(&mech, rng, 1.0)?;
        let forces = draw_forces(&mech, &q, rng, 0.5)?;
        let Accelerations { platform, base } = mech.accelerations(&q, &v, &forces)?;
        states.push(DynamicCase {
            joints: mech.joint_state(&q, &v)?,
            leg_forces: forces,
            ring2: ring_out(&platform),
            ring1: moving.then(|| ring_out(&base)),
        });
    }
    Ok(DynamicsSet {
        base: if moving { "springs" } else { "fixed" },
        states,
        trajectory: trajectory_case(&mech, options, rng)?,
    })
}

/// A slow motion (a tenth of the random twists, forces within 5 % of a sixth of the weight
/// of holding) that keeps every leg within its limits.
fn trajectory_case(
    mech: &Mechanism,
    options: &ReferenceOptions,
    rng: &mut ChaCha8Rng,
) -> Result<TrajectoryCase, MjcfError> {
    let every = (options.sample_interval / options.dt).round().max(1.0) as usize;
    let steps = (options.duration / options.dt).round() as usize;
    let g = mech.model().geometry();
    for _ in 0..ATTEMPTS {
        let (q, v) = draw_state(mech, rng, 0.1)?;
        let forces = draw_forces(mech, &q, rng, 0.05)?;
        let traj = mech.simulate(&q, &v, &forces, options.dt, steps, every)?;
        let inside = traj
            .platform
            .iter()
            .zip(&traj.base)
            .all(|(p, b)| within_limits(g, &leg_lengths(g, &(b.inverse() * p))));
        if !inside {
            continue;
        }
        let series = |poses: &[Isometry3<f64>]| PoseSeries {
            position: poses
                .iter()
                .map(|p| {
                    let t = p.translation.vector;
                    [t.x, t.y, t.z]
                })
                .collect(),
            quaternion: poses.iter().map(|p| quaternion(&p.rotation)).collect(),
        };
        return Ok(TrajectoryCase {
            joints: mech.joint_state(&q, &v)?,
            leg_forces: forces,
            dt: options.dt,
            times: traj.times.clone(),
            ring2: series(&traj.platform),
            ring1: mech.base_moves().then(|| series(&traj.base)),
        });
    }
    Err(MjcfError::NoSample {
        what: "trajectory within the leg limits",
        attempts: ATTEMPTS,
    })
}
