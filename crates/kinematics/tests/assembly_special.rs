//! Special geometries: planar rings, fewer than 40 finite solutions, refused continua.

mod assembly_support;

use assembly_support::{
    hexagonal_rings, ik_residual, leg_lengths, newton_fk, pose_distance, random_instances,
    singular_pose,
};
use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_kinematics::assembly::{solve_all, AllOptions, AllSolutions, AssemblyError};

fn solve(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    seed: u64,
) -> AllSolutions {
    let opts = AllOptions {
        gamma_seed: seed,
        include_complex: true,
        ..AllOptions::default()
    };
    solve_all(base, platform, lengths, &opts).unwrap()
}

/// Every real mode Newton's method reaches from many random starts is among `all.real`.
fn newton_finds_nothing_new(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    all: &AllSolutions,
    starts: usize,
) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut reached = 0;
    for _ in 0..starts {
        let start = Isometry3::new(
            Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.2..1.2),
            ),
            Vector3::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            ),
        );
        if let Some(p) = newton_fk(base, platform, lengths, &start, 1.0) {
            reached += 1;
            let known = all
                .real
                .iter()
                .any(|m| pose_distance(&m.pose, &p, 1.0) < 1e-7);
            assert!(known, "Newton found a mode the homotopy missed: {p:?}");
        }
    }
    reached
}

#[test]
fn planar_random_rings_have_forty_solutions() {
    // Flattening a general robot keeps the generic count (planar base and platform are
    // covered by Study coordinates).
    for mut inst in random_instances(5, 20) {
        for p in inst.base.iter_mut().chain(inst.platform.iter_mut()) {
            p.z = 0.0;
        }
        inst.lengths = leg_lengths(&inst.base, &inst.platform, &inst.pose);
        let all = solve(&inst.base, &inst.platform, &inst.lengths, 1);
        assert_eq!(all.finite_solutions, 40, "{inst:?}");
        assert!(all
            .real
            .iter()
            .any(|m| pose_distance(&m.pose, &inst.pose, inst.scale) < 1e-9 * inst.scale));
    }
}

#[test]
fn identical_hexagonal_rings_lose_solutions_to_infinity() {
    // The built-in climbing robot's layout: two equal planar rings. Some of the 40 paths go
    // to infinity; the rest are the same for every γ, and Newton's method from 2000 random
    // starts finds no real mode outside them.
    let (base, platform) = hexagonal_rings(0.5, 0.5, 15.0, 15.0);
    let pose = Isometry3::new(
        Vector3::new(0.01, -0.02, 0.62),
        Vector3::new(0.03, -0.02, 0.05),
    );
    let lengths = leg_lengths(&base, &platform, &pose);
    let first = solve(&base, &platform, &lengths, 1);
    assert!(first.finite_solutions < 40);
    assert_eq!(first.finite_solutions + first.paths_diverged, 40);
    assert_eq!(first.paths_failed, 0);
    assert_eq!(
        first.real.len() + first.complex.len(),
        first.finite_solutions
    );
    assert!(first
        .real
        .iter()
        .any(|m| pose_distance(&m.pose, &pose, 1.0) < 1e-9));
    for m in &first.real {
        assert!(ik_residual(&base, &platform, &lengths, &m.pose) <= 1e-12);
    }
    for seed in [2, 3] {
        let other = solve(&base, &platform, &lengths, seed);
        assert_eq!(other.finite_solutions, first.finite_solutions);
        assert_eq!(other.real.len(), first.real.len());
        for m in &other.real {
            assert!(first
                .real
                .iter()
                .any(|f| pose_distance(&f.pose, &m.pose, 1.0) < 1e-9));
        }
    }
    let reached = newton_finds_nothing_new(&base, &platform, &lengths, &first, 2000);
    assert!(reached > 100, "only {reached} Newton runs converged");
}

#[test]
fn generic_robot_agrees_with_newton_from_random_starts() {
    for inst in random_instances(6, 3) {
        if (inst.scale - 1.0).abs() > 0.5 {
            continue;
        }
        let all = solve(&inst.base, &inst.platform, &inst.lengths, 1);
        newton_finds_nothing_new(&inst.base, &inst.platform, &inst.lengths, &all, 1000);
    }
}

#[test]
fn continua_are_refused() {
    let (base, platform) = hexagonal_rings(0.5, 0.4, 15.0, 20.0);
    let lengths = [0.6; 6];
    let mut line = base;
    for (k, p) in line.iter_mut().enumerate() {
        *p = Vector3::new(0.1 * k as f64, 0.2 * k as f64, -0.05 * k as f64);
    }
    assert_eq!(
        solve_all(&line, &platform, &lengths, &AllOptions::default()),
        Err(AssemblyError::CollinearJoints { field: "base" })
    );
    assert_eq!(
        solve_all(&base, &line, &lengths, &AllOptions::default()),
        Err(AssemblyError::CollinearJoints { field: "platform" })
    );
    let mut same = [Vector3::new(0.3, 0.1, 0.0); 6];
    same[0].x += 1e-14;
    assert_eq!(
        solve_all(&same, &platform, &lengths, &AllOptions::default()),
        Err(AssemblyError::CollinearJoints { field: "base" })
    );
    let (mut b2, mut p2) = (base, platform);
    b2[4] = b2[1];
    p2[4] = p2[1];
    assert_eq!(
        solve_all(&b2, &p2, &lengths, &AllOptions::default()),
        Err(AssemblyError::DuplicateLeg {
            first: 1,
            second: 4
        })
    );
}

#[test]
fn a_singular_pose_is_found_to_the_accuracy_a_double_root_allows() {
    // At a fold of the singularity surface two assembly modes coincide: the leg lengths
    // pin the pose down only to about the square root of their own accuracy. The singular
    // pose must still come out among the real modes, with an enormous condition number and
    // the leg lengths met to the tolerance.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut checked = 0;
    for inst in random_instances(5, 12) {
        let Some(pose) = singular_pose(&inst.base, &inst.platform, &inst.pose, &mut rng) else {
            continue;
        };
        let lengths = leg_lengths(&inst.base, &inst.platform, &pose);
        let all = solve(&inst.base, &inst.platform, &lengths, 1);
        assert!(
            (39..=40).contains(&all.finite_solutions),
            "{}",
            all.finite_solutions
        );
        let nearest = all
            .real
            .iter()
            .min_by(|a, b| {
                let da = pose_distance(&a.pose, &pose, inst.scale);
                let db = pose_distance(&b.pose, &pose, inst.scale);
                da.total_cmp(&db)
            })
            .expect("real modes");
        let gap = pose_distance(&nearest.pose, &pose, inst.scale) / inst.scale;
        assert!(
            gap < 1e-6,
            "nearest mode {gap:.1e} (relative) from the singular pose"
        );
        assert!(
            nearest.condition_number > 1e7,
            "{}",
            nearest.condition_number
        );
        for m in &all.real {
            assert!(ik_residual(&inst.base, &inst.platform, &lengths, &m.pose) <= 1e-12);
        }
        checked += 1;
    }
    assert!(checked >= 6, "only {checked} singular poses built");
}
