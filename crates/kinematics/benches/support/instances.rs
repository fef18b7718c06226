//! The random general 6-6 instances of the `fk_all` benchmark, shared with the
//! `assembly_profile` example: joints in discs of radius 1 m (ring 1) and 0.7 m (ring 2),
//! ±0.2 m out of plane, and a random pose above the base, from fixed seeds.

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Joints of ring 1, joints of ring 2, leg lengths.
pub type Instance = ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]);

/// The first `n` instances.
pub fn instances(n: usize) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut disc = |r: f64| loop {
        let (x, y) = (rng.random_range(-r..r), rng.random_range(-r..r));
        if x * x + y * y <= r * r {
            break Vector3::new(x, y, rng.random_range(-0.2..0.2));
        }
    };
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(1.0));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|_| disc(0.7));
        out.push((base, platform));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    out.into_iter()
        .map(|(base, platform)| {
            let t = Vector3::new(
                rng.random_range(-0.2..0.2),
                rng.random_range(-0.2..0.2),
                rng.random_range(0.5..1.0),
            );
            let r = Vector3::new(
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
                rng.random_range(-0.4..0.4),
            );
            let pose = Isometry3::new(t, r);
            let lengths = std::array::from_fn(|i| {
                (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm()
            });
            (base, platform, lengths)
        })
        .collect()
}
