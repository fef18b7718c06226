//! Speed of the export and of our side of the cross-check.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Isometry3;
use std::hint::black_box;
use stewart_mjcf::{to_mjcf, Actuators, Mechanism, MjcfOptions, Model, Twist};

fn benches(c: &mut Criterion) {
    let model = Model::with_defaults(stewart_kinematics::builtin_cpr());
    let options = MjcfOptions::new(Actuators::Force);
    c.bench_function("to_mjcf (built-in robot)", |b| {
        b.iter(|| to_mjcf(black_box(&model), &options).unwrap())
    });
    for (name, m) in [
        ("fixed base", model.clone()),
        ("spring-held base", model.on_default_springs().unwrap()),
    ] {
        let mech = Mechanism::new(&m).unwrap();
        let q = mech
            .assemble(&m.home_pose(), &Isometry3::identity())
            .unwrap();
        let v = mech
            .velocities(&q, &Twist::default(), &Twist::default())
            .unwrap();
        let f = mech.holding_forces(&q).unwrap();
        c.bench_function(&format!("accelerations ({name})"), |b| {
            b.iter(|| mech.accelerations(black_box(&q), &v, &f).unwrap())
        });
        c.bench_function(&format!("joint_state ({name})"), |b| {
            b.iter(|| mech.joint_state(black_box(&q), &v).unwrap())
        });
    }
}

criterion_group!(mjcf, benches);
criterion_main!(mjcf);
