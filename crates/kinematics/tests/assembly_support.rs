//! Helpers shared by the `assembly_*` tests, written independently of the library's
//! internals: inverse kinematics, the leg Jacobian, random instances, pose comparison.
#![allow(dead_code)]

use nalgebra::{Isometry3, Matrix6, Point3, Translation3, UnitQuaternion, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A forward-kinematics instance built from a known pose.
#[derive(Clone, Copy, Debug)]
pub struct Instance {
    pub base: [Vector3<f64>; 6],
    pub platform: [Vector3<f64>; 6],
    pub lengths: [f64; 6],
    pub pose: Isometry3<f64>,
    /// Size of the robot, m (largest joint radius).
    pub scale: f64,
}

/// Leg lengths `|t + R b_i − a_i|` (seed eqs. 2–3).
pub fn leg_lengths(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    pose: &Isometry3<f64>,
) -> [f64; 6] {
    std::array::from_fn(|i| (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm())
}

/// Largest `|C_i − l_i|` at `pose`.
pub fn ik_residual(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    pose: &Isometry3<f64>,
) -> f64 {
    let c = leg_lengths(base, platform, pose);
    (0..6)
        .map(|i| (c[i] - lengths[i]).abs())
        .fold(0.0, f64::max)
}

/// The leg Jacobian: row `i` is `[u_iᵀ, (R b_i × u_i)ᵀ]`.
pub fn leg_jacobian(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    pose: &Isometry3<f64>,
) -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    for i in 0..6 {
        let rb = pose.rotation * platform[i];
        let r = pose.translation.vector + rb - base[i];
        let u = r / r.norm();
        let m = rb.cross(&u);
        for k in 0..3 {
            j[(i, k)] = u[k];
            j[(i, 3 + k)] = m[k];
        }
    }
    j
}

/// `pose` moved by the twist `[δt; δθ]`: `t + δt`, `exp(δθ) R`.
pub fn displace(pose: &Isometry3<f64>, d: &Vector6<f64>) -> Isometry3<f64> {
    let t = pose.translation.vector + d.fixed_rows::<3>(0);
    let r = UnitQuaternion::from_scaled_axis(d.fixed_rows::<3>(3).into_owned()) * pose.rotation;
    Isometry3::from_parts(Translation3::from(t), r)
}

/// Distance between two poses: position difference plus `scale` times the rotation angle.
pub fn pose_distance(a: &Isometry3<f64>, b: &Isometry3<f64>, scale: f64) -> f64 {
    (a.translation.vector - b.translation.vector).norm() + scale * a.rotation.angle_to(&b.rotation)
}

fn point(rng: &mut ChaCha8Rng, radius: f64, height: f64) -> Vector3<f64> {
    loop {
        let x = rng.random_range(-radius..radius);
        let y = rng.random_range(-radius..radius);
        if x * x + y * y <= radius * radius {
            return Vector3::new(x, y, rng.random_range(-height..height));
        }
    }
}

/// A random general (non-planar) 6-6 robot of size `scale` and a random pose above it.
pub fn random_instance(rng: &mut ChaCha8Rng, scale: f64) -> Instance {
    let base: [Vector3<f64>; 6] = std::array::from_fn(|_| point(rng, scale, 0.2 * scale));
    let platform: [Vector3<f64>; 6] = std::array::from_fn(|_| point(rng, 0.7 * scale, 0.2 * scale));
    let t = Vector3::new(
        rng.random_range(-0.2..0.2),
        rng.random_range(-0.2..0.2),
        rng.random_range(0.5..1.0),
    ) * scale;
    let axis = Vector3::new(
        rng.random_range(-0.4..0.4),
        rng.random_range(-0.4..0.4),
        rng.random_range(-0.4..0.4),
    );
    let pose = Isometry3::new(t, axis);
    let lengths = leg_lengths(&base, &platform, &pose);
    Instance {
        base,
        platform,
        lengths,
        pose,
        scale,
    }
}

/// `n` random instances with sizes between 0.1 m and 10 m, from `seed`.
pub fn random_instances(seed: u64, n: usize) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let scale = 10f64.powf(rng.random_range(-1.0..1.0));
            random_instance(&mut rng, scale)
        })
        .collect()
}

/// Two planar hexagonal rings: ring 1's joints in pairs at `±alpha` degrees about 0°, 120°,
/// 240°, ring 2's at `∓beta` about 60°, 180°, 300°, leg `2k` from `120k − alpha` to
/// `120k − 60 + beta` (the zig-zag layout of the built-in climbing robot).
pub fn hexagonal_rings(
    base_radius: f64,
    platform_radius: f64,
    alpha: f64,
    beta: f64,
) -> ([Vector3<f64>; 6], [Vector3<f64>; 6]) {
    let on = |r: f64, deg: f64| {
        let a = deg.to_radians();
        Vector3::new(r * a.cos(), r * a.sin(), 0.0)
    };
    let mut base = [Vector3::zeros(); 6];
    let mut platform = [Vector3::zeros(); 6];
    for k in 0..3 {
        let c = 120.0 * k as f64;
        base[2 * k] = on(base_radius, c - alpha);
        base[2 * k + 1] = on(base_radius, c + alpha);
        platform[2 * k] = on(platform_radius, c - 60.0 + beta);
        platform[2 * k + 1] = on(platform_radius, c + 60.0 - beta);
    }
    (base, platform)
}

/// Newton's method on the six leg equations from `start`; `Some` when it converges to a
/// residual below `1e-12 · scale`.
pub fn newton_fk(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    start: &Isometry3<f64>,
    scale: f64,
) -> Option<Isometry3<f64>> {
    let mut pose = *start;
    for _ in 0..60 {
        let c = leg_lengths(base, platform, &pose);
        let res = Vector6::from_fn(|i, _| c[i] - lengths[i]);
        if res.amax() <= 1e-12 * scale {
            return Some(pose);
        }
        let step = leg_jacobian(base, platform, &pose).lu().solve(&res)?;
        // Damped: never move more than a tenth of the robot's size at once.
        let size = step.fixed_rows::<3>(0).norm() / scale + step.fixed_rows::<3>(3).norm();
        let damp = if size > 0.1 { 0.1 / size } else { 1.0 };
        pose = displace(&pose, &(-step * damp));
    }
    None
}

/// A singular pose found by bisection of `det J` along a random line in pose space.
pub fn singular_pose(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    start: &Isometry3<f64>,
    rng: &mut ChaCha8Rng,
) -> Option<Isometry3<f64>> {
    let det = |p: &Isometry3<f64>| leg_jacobian(base, platform, p).determinant();
    let w = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
    let at = |s: f64| displace(start, &(w * s));
    let d0 = det(start);
    let mut hi = None;
    for k in 1..=100 {
        let s = 0.02 * k as f64;
        if det(&at(s)).signum() != d0.signum() {
            hi = Some(s);
            break;
        }
    }
    let (mut lo, mut hi) = (0.0, hi?);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(&at(mid)).signum() == d0.signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let p = at(0.5 * (lo + hi));
    // Legs must not pass through the joints (no zero length) at the singular pose.
    leg_lengths(base, platform, &p)
        .iter()
        .all(|&l| l > 0.05)
        .then_some(p)
}
