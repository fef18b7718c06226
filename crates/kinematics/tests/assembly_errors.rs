//! Bad input is an error naming the offending field, never a panic.

mod assembly_support;

use assembly_support::random_instances;
use nalgebra::Vector3;
use proptest::prelude::*;
use stewart_kinematics::assembly::tracker::TrackSettings;
use stewart_kinematics::assembly::{solve_all, AllOptions, AssemblyError};

#[test]
fn non_finite_numbers_are_named() {
    let inst = random_instances(1, 1)[0];
    let opts = AllOptions::default();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut base = inst.base;
        base[3].y = bad;
        assert_eq!(
            solve_all(&base, &inst.platform, &inst.lengths, &opts),
            Err(AssemblyError::NotFinite {
                field: "base",
                index: 3
            })
        );
        let mut platform = inst.platform;
        platform[5].z = bad;
        assert_eq!(
            solve_all(&inst.base, &platform, &inst.lengths, &opts),
            Err(AssemblyError::NotFinite {
                field: "platform",
                index: 5
            })
        );
        let mut lengths = inst.lengths;
        lengths[0] = bad;
        assert_eq!(
            solve_all(&inst.base, &inst.platform, &lengths, &opts),
            Err(AssemblyError::NotFinite {
                field: "lengths",
                index: 0
            })
        );
    }
}

#[test]
fn lengths_must_be_positive() {
    let inst = random_instances(1, 1)[0];
    for value in [-0.5, 0.0, -0.0] {
        let mut lengths = inst.lengths;
        lengths[2] = value;
        let err = solve_all(&inst.base, &inst.platform, &lengths, &AllOptions::default());
        assert_eq!(
            err,
            Err(AssemblyError::NonPositiveLength { index: 2, value })
        );
    }
}

#[test]
fn huge_numbers_are_refused() {
    let inst = random_instances(1, 1)[0];
    let mut base = inst.base;
    base[1].x = 1e200;
    assert!(matches!(
        solve_all(&base, &inst.platform, &inst.lengths, &AllOptions::default()),
        Err(AssemblyError::TooLarge {
            field: "base",
            index: 1,
            ..
        })
    ));
}

#[test]
fn options_are_checked() {
    let inst = random_instances(1, 1)[0];
    let run = |opts: AllOptions| solve_all(&inst.base, &inst.platform, &inst.lengths, &opts);
    let bad = [
        AllOptions {
            max_attempts: 0,
            ..AllOptions::default()
        },
        AllOptions {
            imaginary_tolerance: f64::NAN,
            ..AllOptions::default()
        },
        AllOptions {
            residual_tolerance: -1.0,
            ..AllOptions::default()
        },
        AllOptions {
            duplicate_tolerance: 0.0,
            ..AllOptions::default()
        },
        AllOptions {
            tracking: TrackSettings {
                predictor_tolerance: f64::NAN,
                ..TrackSettings::default()
            },
            ..AllOptions::default()
        },
        AllOptions {
            tracking: TrackSettings {
                max_steps: usize::MAX,
                ..TrackSettings::default()
            },
            ..AllOptions::default()
        },
        AllOptions {
            tracking: TrackSettings {
                min_step: 0.5,
                max_step: 0.1,
                ..TrackSettings::default()
            },
            ..AllOptions::default()
        },
    ];
    let fields = [
        "max_attempts",
        "imaginary_tolerance",
        "residual_tolerance",
        "duplicate_tolerance",
        "tracking.predictor_tolerance",
        "tracking.max_steps",
        "tracking.min_step",
    ];
    for (opts, field) in bad.into_iter().zip(fields) {
        match run(opts) {
            Err(AssemblyError::InvalidOption { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn unreachable_lengths_give_no_real_mode() {
    // Legs far too short to span the gap between the rings: no real pose at all.
    let inst = random_instances(1, 1)[0];
    let mut base = inst.base;
    for p in base.iter_mut() {
        p.z -= 10.0 * inst.scale;
    }
    let lengths = [0.01 * inst.scale; 6];
    let all = solve_all(&base, &inst.platform, &lengths, &AllOptions::default()).unwrap();
    assert!(all.real.is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn arbitrary_numbers_never_panic(
        coords in proptest::collection::vec(proptest::num::f64::ANY, 36),
        lengths in proptest::collection::vec(proptest::num::f64::ANY, 6),
    ) {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(coords[18 + 3 * i], coords[19 + 3 * i], coords[20 + 3 * i]));
        let lengths: [f64; 6] = std::array::from_fn(|i| lengths[i]);
        let _ = solve_all(&base, &platform, &lengths, &AllOptions::default());
    }

    #[test]
    fn moderate_random_numbers_never_panic(
        coords in proptest::collection::vec(-2.0f64..2.0, 36),
        lengths in proptest::collection::vec(0.001f64..3.0, 6),
    ) {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(coords[18 + 3 * i], coords[19 + 3 * i], coords[20 + 3 * i]));
        let lengths: [f64; 6] = std::array::from_fn(|i| lengths[i]);
        if let Ok(all) = solve_all(&base, &platform, &lengths, &AllOptions::default()) {
            prop_assert!(all.finite_solutions <= 40);
            for m in &all.real {
                prop_assert!(m.residual <= 1e-12);
            }
        }
    }
}
