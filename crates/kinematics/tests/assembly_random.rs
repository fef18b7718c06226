//! All-modes forward kinematics on random general 6-6 robots: exactly 40 finite complex
//! solutions (Husty 1996, Wampler 1996), the generating pose always among the real ones,
//! every real mode satisfying the inverse kinematics to 1e-12 m.

mod assembly_support;

use assembly_support::{ik_residual, pose_distance, random_instances, Instance};
use stewart_kinematics::assembly::{solve_all, AllOptions};

/// Solves `inst` and checks everything the method promises; returns the number of real
/// modes.
fn check(inst: &Instance, opts: &AllOptions) -> usize {
    let all = solve_all(&inst.base, &inst.platform, &inst.lengths, opts).unwrap();
    assert_eq!(all.finite_solutions, 40, "{inst:?}: {all:?}");
    assert_eq!(all.paths_failed, 0, "{inst:?}");
    assert_eq!(all.paths_diverged, 0, "{inst:?}");
    for m in &all.real {
        // The residual is recomputed here from the pose, independently of the solver.
        let r = ik_residual(&inst.base, &inst.platform, &inst.lengths, &m.pose);
        assert!(r <= 1e-12, "{inst:?}: residual {r:e}");
        assert!(m.residual <= 1e-12 && (m.residual - r).abs() <= 1e-15);
        assert!(m.condition_number >= 1.0);
        // The polish starts from a path endpoint already refined by complex Newton to
        // rounding level: one real Newton step reaches rounding level in the pose, and the
        // polish goes on only while the residual still halves (at most two more steps in
        // the 5,000-robot sweep).
        assert!(m.iterations <= 3, "{inst:?}: {m:?}");
    }
    let found = all
        .real
        .iter()
        .any(|m| pose_distance(&m.pose, &inst.pose, inst.scale) <= 1e-9 * inst.scale);
    assert!(found, "generating pose missing: {inst:?}");
    // Real modes are distinct.
    for (i, a) in all.real.iter().enumerate() {
        for b in &all.real[..i] {
            assert!(pose_distance(&a.pose, &b.pose, inst.scale) > 1e-8 * inst.scale);
        }
    }
    // The real modes and the complex ones make up the 40 solutions; the complex ones come
    // in conjugate pairs, so the number of real modes has the parity of 40.
    if opts.include_complex {
        assert_eq!(all.real.len() + all.complex.len(), 40);
    }
    assert_eq!(all.real.len() % 2, 0, "{inst:?}");
    all.real.len()
}

#[test]
fn two_hundred_random_robots() {
    let opts = AllOptions::default();
    let mut counts = [0usize; 41];
    for inst in random_instances(1, 200) {
        counts[check(&inst, &opts)] += 1;
    }
    // Random robots have between 2 and 40 real modes; they are not all alike.
    assert!(counts.iter().filter(|&&c| c > 0).count() >= 3, "{counts:?}");
}

#[test]
fn sequential_and_parallel_agree() {
    for inst in random_instances(2, 5) {
        let par = solve_all(
            &inst.base,
            &inst.platform,
            &inst.lengths,
            &AllOptions::default(),
        );
        let seq = solve_all(
            &inst.base,
            &inst.platform,
            &inst.lengths,
            &AllOptions {
                parallel: false,
                ..AllOptions::default()
            },
        );
        assert_eq!(par.unwrap(), seq.unwrap());
    }
}

#[test]
fn complex_solutions_satisfy_the_leg_equations() {
    use num_complex::Complex64;
    let opts = AllOptions {
        include_complex: true,
        ..AllOptions::default()
    };
    for inst in random_instances(3, 10) {
        check(&inst, &opts);
        let all = solve_all(&inst.base, &inst.platform, &inst.lengths, &opts).unwrap();
        for s in &all.complex {
            // Independent check in quaternion arithmetic: C_i² = |t + e b e* − a|², with
            // round-off bounds relative to the sizes of the complex coordinates.
            let e = s.e;
            let e2: f64 = e.iter().map(|z| z.norm_sqr()).sum();
            let g2: f64 = s.g.iter().map(|z| z.norm_sqr()).sum();
            let ee: Complex64 = e.iter().map(|z| z * z).sum();
            assert!((ee - 1.0).norm() <= 1e-14 * e2, "e·e = {ee}");
            let eg: Complex64 = e.iter().zip(s.g.iter()).map(|(a, b)| a * b).sum();
            assert!(eg.norm() <= 1e-13 * (e2 * g2).sqrt(), "e·g = {eg}");
            let t = s.translation();
            let mut bound = 0.0f64;
            for i in 0..6 {
                let b = inst.platform[i];
                let rb = rotate(&e, &[b.x, b.y, b.z]);
                let r: [Complex64; 3] = std::array::from_fn(|k| t[k] + rb[k] - inst.base[i][k]);
                let c2: Complex64 = r.iter().map(|z| z * z).sum();
                let l2 = inst.lengths[i] * inst.lengths[i];
                let size =
                    (2.0 * g2.sqrt() * e2.sqrt() + e2 * b.norm() + inst.base[i].norm()).powi(2);
                assert!(
                    (c2 - l2).norm() <= 1e-12 * size,
                    "{} vs {size}",
                    (c2 - l2).norm()
                );
                bound = bound.max(1e-12 * size / (2.0 * inst.lengths[i]));
            }
            // The library's own residual, max |C_i² − l_i²| / (2 l_i), obeys the same bound.
            assert!(s.residual <= bound, "{} > {bound}", s.residual);
            // The conjugate is a solution too and is in the list.
            let gap = all
                .complex
                .iter()
                .map(|o| {
                    let de: f64 = (0..4).map(|k| (o.e[k] - s.e[k].conj()).norm_sqr()).sum();
                    let dg: f64 = (0..4).map(|k| (o.g[k] - s.g[k].conj()).norm_sqr()).sum();
                    (de / e2).sqrt() + (dg / g2).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(gap <= 1e-8, "conjugate missing: nearest at {gap:e}");
            assert!(s.imaginary_part() > 0.0);
        }
    }
}

/// `e v e*` for a pure quaternion `v` (the complexified rotation of seed eq. 2).
fn rotate(e: &[num_complex::Complex64; 4], v: &[f64; 3]) -> [num_complex::Complex64; 3] {
    let [w, x, y, z] = *e;
    let (a, b, c) = (v[0], v[1], v[2]);
    // p = e v
    let p0 = -x * a - y * b - z * c;
    let p1 = w * a + y * c - z * b;
    let p2 = w * b - x * c + z * a;
    let p3 = w * c + x * b - y * a;
    // p e*
    [
        -p0 * x + p1 * w - p2 * z + p3 * y,
        -p0 * y + p1 * z + p2 * w - p3 * x,
        -p0 * z - p1 * y + p2 * x + p3 * w,
    ]
}

#[test]
#[ignore = "long sweep, run in release"]
fn five_thousand_random_robots() {
    let opts = AllOptions::default();
    let mut attempts = 0;
    let mut counts = [0usize; 41];
    let mut worst_condition = 0.0f64;
    for inst in random_instances(11, 5000) {
        counts[check(&inst, &opts)] += 1;
        let all = solve_all(&inst.base, &inst.platform, &inst.lengths, &opts).unwrap();
        attempts += all.attempts;
        for m in &all.real {
            worst_condition = worst_condition.max(m.condition_number);
        }
    }
    eprintln!("homotopy runs: {attempts} for 5000 instances");
    eprintln!(
        "real modes: {:?}",
        counts
            .iter()
            .enumerate()
            .filter(|(_, &c)| c > 0)
            .collect::<Vec<_>>()
    );
    eprintln!("largest condition number of a returned mode: {worst_condition:.3e}");
    assert!(
        attempts < 5000 + 100,
        "{attempts} homotopy runs for 5000 instances"
    );
}
