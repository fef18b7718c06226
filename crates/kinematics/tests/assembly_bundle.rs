//! The bundled tracker (several paths per SIMD register, on rayon's threads) against the
//! one-path tracker. Without fused multiply-add every path must end at the same point, bit
//! for bit, after the same number of steps, whatever the instance does (finite ends,
//! paths to infinity, failures); with it, every path must end the same way, finite ends
//! at the same point to rounding.
mod assembly_support;

use assembly_support::{hexagonal_rings, leg_lengths, random_instances};
use nalgebra::{Isometry3, Vector3};
use stewart_kinematics::assembly::bundle::track_all;
use stewart_kinematics::assembly::path::ParameterPath;
use stewart_kinematics::assembly::start::StartSystem;
use stewart_kinematics::assembly::tracker::{track, PathEnd, TrackSettings};
use stewart_kinematics::assembly::{gamma, published::dietmaier, target_params};

/// Tracks all 40 paths both ways and returns how many ended finite, at infinity, failed.
fn compare(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    lengths: &[f64; 6],
    s: &TrackSettings,
    seed: u64,
) -> [usize; 3] {
    let start = StartSystem::builtin();
    let target = target_params(base, platform, lengths).expect("valid instance");
    let path = ParameterPath::new(&start.params, &target, gamma(seed, 0));
    let one: Vec<PathEnd> = start
        .solutions
        .iter()
        .map(|x| track(&path, &start.patch, x, s))
        .collect();
    let exact = TrackSettings {
        fused_multiply_add: false,
        ..*s
    };
    for parallel in [false, true] {
        let all = track_all(&path, &start.patch, &start.solutions, &exact, parallel);
        assert_eq!(all, one, "parallel: {parallel}");
    }
    let fused = track_all(&path, &start.patch, &start.solutions, s, true);
    for (k, (f, o)) in fused.iter().zip(&one).enumerate() {
        match (f, o) {
            (PathEnd::Finite { x: a, .. }, PathEnd::Finite { x: b, .. }) => {
                let gap = (a - b).norm() / (1.0 + b.norm());
                assert!(gap < 1e-10, "path {k}: ends {gap:.1e} apart");
            }
            (PathEnd::Diverged { .. }, PathEnd::Diverged { .. }) => {}
            (PathEnd::Failed { .. }, PathEnd::Failed { .. }) => {}
            _ => panic!("path {k}: {f:?} fused, {o:?} one at a time"),
        }
    }
    let mut counts = [0; 3];
    for end in &one {
        counts[match end {
            PathEnd::Finite { .. } => 0,
            PathEnd::Diverged { .. } => 1,
            PathEnd::Failed { .. } => 2,
        }] += 1;
    }
    counts
}

#[test]
fn random_instances_end_identically() {
    let s = TrackSettings::default();
    for (k, inst) in random_instances(41, 24).iter().enumerate() {
        let counts = compare(&inst.base, &inst.platform, &inst.lengths, &s, k as u64);
        assert_eq!(counts, [40, 0, 0], "instance {k}");
    }
}

#[test]
fn forty_real_modes_end_identically() {
    let (base, platform, lengths) = dietmaier();
    for seed in 0..3 {
        let counts = compare(&base, &platform, &lengths, &TrackSettings::default(), seed);
        assert_eq!(counts, [40, 0, 0]);
    }
}

#[test]
fn paths_to_infinity_end_identically() {
    let (base, platform) = hexagonal_rings(0.5, 0.5, 15.0, 15.0);
    let pose = Isometry3::new(
        Vector3::new(0.01, -0.02, 0.62),
        Vector3::new(0.03, -0.02, 0.05),
    );
    let lengths = leg_lengths(&base, &platform, &pose);
    let counts = compare(&base, &platform, &lengths, &TrackSettings::default(), 0);
    assert!(counts[1] > 0, "{counts:?}");
}

#[test]
fn failed_paths_end_identically() {
    // A step budget too small for most paths, and a singular pose (parallel identical
    // rings, every leg vertical: double roots).
    let inst = random_instances(7, 1)[0];
    let tight = TrackSettings {
        max_steps: 20,
        ..TrackSettings::default()
    };
    let counts = compare(&inst.base, &inst.platform, &inst.lengths, &tight, 0);
    assert!(counts[2] > 0 && counts[0] > 0, "{counts:?}");

    let (base, platform) = hexagonal_rings(0.5, 0.5, 15.0, 45.0);
    let lengths = leg_lengths(&base, &platform, &Isometry3::translation(0.0, 0.0, 0.6));
    let counts = compare(&base, &platform, &lengths, &TrackSettings::default(), 0);
    assert!(counts[2] > 0, "{counts:?}");
}

#[test]
fn a_panic_on_a_helper_thread_surfaces_instead_of_hanging() {
    // The calling thread waits for the paths the pool's threads hold; if one of those
    // threads panics, the wait must end and the panic reach the caller. The caller holds
    // on to its first end until a helper thread has had one (or a generous time has
    // passed), so that a helper surely takes paths.
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};
    use stewart_kinematics::assembly::bundle::track_all_then;
    let (base, platform, lengths) = dietmaier();
    let start = StartSystem::builtin();
    let target = target_params(&base, &platform, &lengths).expect("valid instance");
    let path = ParameterPath::new(&start.params, &target, gamma(0, 0));
    let caller = std::thread::current().id();
    let helped = AtomicBool::new(false);
    let outcome = std::panic::catch_unwind(|| {
        track_all_then(
            &path,
            &start.patch,
            &start.solutions,
            &TrackSettings::default(),
            true,
            |_| {
                if std::thread::current().id() == caller {
                    let clock = Instant::now();
                    while !helped.load(Ordering::Acquire)
                        && clock.elapsed() < Duration::from_secs(10)
                    {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                } else {
                    helped.store(true, Ordering::Release);
                    panic!("an end on a helper thread");
                }
            },
        )
    });
    assert!(
        helped.load(Ordering::Acquire),
        "no helper thread took a path"
    );
    assert!(outcome.is_err());
}

/// The ends of [`track_all`] (unfused) and of the baseline code, for the first `n` start
/// solutions, against the one-path tracker.
fn same_ends_for_the_first(n: usize, parallel: bool) {
    use stewart_kinematics::assembly::bundle::track_all_baseline;
    let inst = random_instances(3, 1)[0];
    let start = StartSystem::builtin();
    let target = target_params(&inst.base, &inst.platform, &inst.lengths).expect("valid");
    let path = ParameterPath::new(&start.params, &target, gamma(5, 0));
    let s = TrackSettings {
        fused_multiply_add: false,
        ..TrackSettings::default()
    };
    let starts = &start.solutions[..n];
    let one: Vec<PathEnd> = starts
        .iter()
        .map(|x| track(&path, &start.patch, x, &s))
        .collect();
    assert_eq!(
        track_all(&path, &start.patch, starts, &s, parallel),
        one,
        "n = {n}"
    );
    assert_eq!(
        track_all_baseline(&path, &start.patch, starts, &s, parallel),
        one,
        "n = {n}"
    );
}

#[test]
fn any_pool_size_any_number_of_paths_and_nested_calls_end_identically() {
    for threads in [1, 3, 8] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            for n in [0, 1, 3, 5, 40] {
                same_ends_for_the_first(n, true);
            }
        });
    }
    same_ends_for_the_first(40, false);
    // Called from inside rayon's workers, several at once.
    use rayon::prelude::*;
    (0..4)
        .into_par_iter()
        .for_each(|k| same_ends_for_the_first([40, 7, 40, 2][k], true));
}
