//! Speed of the seed's 49-equation forward kinematics.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_multibody::cpr::{hexagonal_layout, CprModel, CprOptions};

struct Case {
    lengths: [f64; 6],
    guess: Isometry3<f64>,
}

fn unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if v.norm() > 0.1 && v.norm() < 1.0 {
            return v.normalize();
        }
    }
}

/// 256 seeded poses inside the workspace with guesses 1 mm / 1 mrad away.
fn cases(base: &[Vector3<f64>; 6], platform: &[Vector3<f64>; 6]) -> Vec<Case> {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    (0..256)
        .map(|_| {
            let pose = Isometry3::from_parts(
                Translation3::new(
                    rng.random_range(-0.05..0.05),
                    rng.random_range(-0.05..0.05),
                    rng.random_range(0.44..0.58),
                ),
                UnitQuaternion::from_euler_angles(
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.15..0.15),
                    rng.random_range(-0.2..0.2),
                ),
            );
            let lengths = std::array::from_fn(|i| {
                (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm()
            });
            let t = pose.translation.vector + unit(&mut rng) * 1e-3;
            let r = UnitQuaternion::from_scaled_axis(unit(&mut rng) * 1e-3) * pose.rotation;
            Case {
                lengths,
                guess: Isometry3::from_parts(t.into(), r),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (base, platform) = hexagonal_layout(0.30, 0.25, 0.2, 0.2);
    let model = CprModel::new(&base, &platform).unwrap();
    let cases = cases(&base, &platform);
    let opts = CprOptions::default();
    let home = Isometry3::translation(0.0, 0.0, 0.5);

    let mut k = 0;
    c.bench_function("cpr_solve_warm_1mm_1mrad", |b| {
        b.iter(|| {
            let case = &cases[k % cases.len()];
            k += 1;
            black_box(model.solve(black_box(&case.lengths), &case.guess, &opts)).unwrap()
        })
    });
    let mut k = 0;
    c.bench_function("cpr_solve_cold_from_home", |b| {
        b.iter(|| {
            let case = &cases[k % cases.len()];
            k += 1;
            black_box(model.solve(black_box(&case.lengths), &home, &opts)).unwrap()
        })
    });
    let q = model.initial_q(&home).unwrap();
    c.bench_function("cpr_phi_q_dense_49x49", |b| {
        b.iter(|| black_box(model.phi_q(black_box(&q))))
    });
    c.bench_function("cpr_determinant_blocks", |b| {
        b.iter(|| black_box(model.determinant(black_box(&q))))
    });
    c.bench_function("cpr_singularity_svd", |b| {
        b.iter(|| black_box(model.singularity(black_box(&q))))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
