//! The seed's 49-equation forward kinematics: Jacobian, agreement with the general joint
//! library and its dense Newton, round trips through hand-written IK, singularities and
//! bad input.

mod common;

use common::*;
use nalgebra::{DVector, Isometry3, SVector, Vector3};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stewart_multibody::cpr::{CprModel, CprOptions, N, SINGULAR_CONDITION};
use stewart_multibody::{position, MultibodyError};

fn random_q(rng: &mut ChaCha8Rng, model: &CprModel) -> SVector<f64, N> {
    let p = pose(
        rng.random_range(-0.05..0.05),
        rng.random_range(-0.05..0.05),
        rng.random_range(0.4..0.6),
        rng.random_range(-0.2..0.2),
        rng.random_range(-0.2..0.2),
        rng.random_range(-0.2..0.2),
    );
    let mut q = model.initial_q(&p).unwrap();
    // Move off the constraint manifold so every term of the Jacobian is exercised.
    for v in q.iter_mut() {
        *v += rng.random_range(-0.05..0.05);
    }
    q
}

#[test]
fn phi_q_matches_central_differences() {
    let model = model();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let lengths = [0.5; 6];
    let h = 1e-6;
    for _ in 0..5 {
        let q = random_q(&mut rng, &model);
        let jac = model.phi_q(&q);
        for c in 0..N {
            let mut dq = SVector::<f64, N>::zeros();
            dq[c] = h;
            let fd = (model.phi(&(q + dq), &lengths) - model.phi(&(q - dq), &lengths)) / (2.0 * h);
            let err = (jac.column(c) - fd).amax();
            assert!(err < 1e-8, "column {c}: {err}");
        }
    }
}

/// The specialized equations and the general joint library are two codings of the same
/// seed eq. (4): they agree row for row.
#[test]
fn cpr_equations_equal_the_general_system() {
    let model = model();
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let lengths = [0.51, 0.52, 0.53, 0.54, 0.55, 0.56];
    let sys = model.system(&lengths).unwrap();
    assert_eq!(sys.constraint_count(), 49);
    assert_eq!(sys.coordinate_count(), 49);
    for _ in 0..10 {
        let q = random_q(&mut rng, &model);
        let qd = DVector::from_column_slice(q.as_slice());
        let phi_general = sys.phi(&qd).unwrap();
        let phi_cpr = model.phi(&q, &lengths);
        assert!((phi_general - DVector::from_column_slice(phi_cpr.as_slice())).amax() < 1e-15);
        let jac_general = sys.jacobian(&qd).unwrap();
        let jac_cpr = model.phi_q(&q);
        let diff = jac_general - nalgebra::DMatrix::from_column_slice(N, N, jac_cpr.as_slice());
        assert!(diff.amax() < 1e-15, "{}", diff.amax());
    }
}

/// The block-eliminated Newton and the dense SVD Newton of the general library reach the
/// same 49 coordinates.
#[test]
fn block_newton_equals_dense_newton() {
    let model = model();
    let (base, platform) = layout();
    let target = pose(0.02, -0.01, 0.52, 0.05, -0.08, 0.12);
    let lengths = ik(&base, &platform, &target);
    let guess = pose(0.0, 0.0, HOME_HEIGHT, 0.0, 0.0, 0.0);
    let fast = model
        .solve(&lengths, &guess, &CprOptions::default())
        .unwrap();
    let sys = model.system(&lengths).unwrap();
    let q0 = DVector::from_column_slice(model.initial_q(&guess).unwrap().as_slice());
    let dense = position::solve(&sys, &q0, &Default::default()).unwrap();
    let diff = (DVector::from_column_slice(fast.q.as_slice()) - dense.q).amax();
    assert!(diff < 1e-12, "{diff}");
}

#[test]
fn solution_satisfies_all_49_equations_and_the_lengths() {
    let model = model();
    let (base, platform) = layout();
    let target = pose(-0.03, 0.04, 0.47, -0.1, 0.07, -0.15);
    let lengths = ik(&base, &platform, &target);
    let sol = model
        .solve(
            &lengths,
            &pose(0.0, 0.0, HOME_HEIGHT, 0.0, 0.0, 0.0),
            &CprOptions::default(),
        )
        .unwrap();
    let phi = model.phi(&sol.q, &lengths);
    assert!(phi.amax() <= 1e-12, "{}", phi.amax());
    assert_eq!(sol.residual, phi.amax());
    let again = ik(&base, &platform, &sol.pose());
    for i in 0..6 {
        assert!((again[i] - lengths[i]).abs() <= 1e-12);
    }
    assert!(sol.length_residual <= 1e-12);
    let (dp, dr) = pose_error(&sol.pose(), &target);
    assert!(dp < 1e-12 && dr < 1e-12, "{dp} {dr}");
    assert!(sol.rotation.w >= 0.0);
    // Each leg body's origin is at its universal joint and its axis points at B_i.
    for (k, a) in base.iter().enumerate() {
        let r_k = sol.q.fixed_rows::<3>(7 * k).into_owned();
        assert!((r_k - a).norm() < 1e-12);
    }
}

/// Warm start from the previous 49-vector after a small change of lengths.
#[test]
fn warm_start_from_previous_coordinates() {
    let model = model();
    let (base, platform) = layout();
    let a = pose(0.0, 0.01, 0.5, 0.02, 0.0, 0.03);
    let b = pose(0.001, 0.011, 0.501, 0.021, 0.0, 0.031);
    let first = model
        .solve(&ik(&base, &platform, &a), &a, &CprOptions::default())
        .unwrap();
    let second = model
        .solve_from(&ik(&base, &platform, &b), &first.q, &CprOptions::default())
        .unwrap();
    let (dp, dr) = pose_error(&second.pose(), &b);
    assert!(dp < 1e-12 && dr < 1e-12);
    assert!(second.iterations <= 5, "{}", second.iterations);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// IK (seed eqs. 2–3, by hand) then FK from a guess 1 mm / 1 mrad away returns the
    /// generating pose.
    #[test]
    fn ik_then_fk_returns_the_pose(
        x in -0.06..0.06f64, y in -0.06..0.06f64, z in 0.42..0.60f64,
        roll in -0.2..0.2f64, pitch in -0.2..0.2f64, yaw in -0.3..0.3f64,
        dir in prop::array::uniform3(-1.0..1.0f64), axis in prop::array::uniform3(-1.0..1.0f64),
    ) {
        let dir = Vector3::from(dir);
        let axis = Vector3::from(axis);
        prop_assume!(dir.norm() > 0.1 && axis.norm() > 0.1);
        let model = model();
        let (base, platform) = layout();
        let target = pose(x, y, z, roll, pitch, yaw);
        let lengths = ik(&base, &platform, &target);
        let guess = perturbed(&target, dir, axis, 1e-3, 1e-3);
        let sol = model.solve(&lengths, &guess, &CprOptions::default()).unwrap();
        let (dp, dr) = pose_error(&sol.pose(), &target);
        prop_assert!(dp < 1e-11 && dr < 1e-11, "{} {}", dp, dr);
        prop_assert!(sol.length_residual <= 1e-12);
        prop_assert!(sol.residual <= 1e-13);
        prop_assert!(sol.iterations <= 4, "{}", sol.iterations);
    }

    /// The same from the home pose (cold start).
    #[test]
    fn fk_from_home_returns_the_pose(
        x in -0.05..0.05f64, y in -0.05..0.05f64, z in 0.44..0.58f64,
        roll in -0.15..0.15f64, pitch in -0.15..0.15f64, yaw in -0.2..0.2f64,
    ) {
        let model = model();
        let (base, platform) = layout();
        let target = pose(x, y, z, roll, pitch, yaw);
        let lengths = ik(&base, &platform, &target);
        let home = pose(0.0, 0.0, HOME_HEIGHT, 0.0, 0.0, 0.0);
        let sol = model.solve(&lengths, &home, &CprOptions::default()).unwrap();
        let (dp, dr) = pose_error(&sol.pose(), &target);
        prop_assert!(dp < 1e-11 && dr < 1e-11, "{} {}", dp, dr);
        prop_assert!(sol.length_residual <= 1e-12);
    }
}

/// The 6×6 matrix of the legs' Plücker lines (unit direction, moment about the origin),
/// an independent test of singularity.
fn line_matrix_det(
    base: &[Vector3<f64>; 6],
    platform: &[Vector3<f64>; 6],
    pose: &Isometry3<f64>,
) -> f64 {
    let mut m = nalgebra::Matrix6::zeros();
    for i in 0..6 {
        let b = pose.translation.vector + pose.rotation * platform[i];
        let u = (b - base[i]).normalize();
        let moment = b.cross(&u);
        for c in 0..3 {
            m[(i, c)] = u[c];
            m[(i, c + 3)] = moment[c];
        }
    }
    m.determinant()
}

/// Ring 2 turned 90° about z over a symmetric hexagonal base is singular at any height
/// (rotation about z coupled with heave leaves every length stationary).
#[test]
fn rotation_of_ninety_degrees_about_z_is_flagged() {
    let model = model();
    let (base, platform) = layout();
    let regular = pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
    let m_regular = model.singularity(&model.initial_q(&regular).unwrap());
    assert!(
        !m_regular.is_near_singular(SINGULAR_CONDITION),
        "{}",
        m_regular.condition_number
    );
    assert!(line_matrix_det(&base, &platform, &regular).abs() > 1e-3);
    for height in [0.35, 0.5, 0.65] {
        let singular = pose(0.0, 0.0, height, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
        assert!(line_matrix_det(&base, &platform, &singular).abs() < 1e-15);
        let q = model.initial_q(&singular).unwrap();
        // Not a universal-joint lock: every leg is well away from its first cross axis.
        for k in 0..6 {
            let z_axis = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q[7 * k + 3],
                q[7 * k + 4],
                q[7 * k + 5],
                q[7 * k + 6],
            )) * Vector3::z();
            assert!(z_axis.dot(&model.universal_axes()[k]).abs() < 0.9);
        }
        let m = model.singularity(&q);
        assert!(
            m.is_near_singular(SINGULAR_CONDITION),
            "{}",
            m.condition_number
        );
        assert!(m.condition_number > 1e12, "{}", m.condition_number);
        assert!(m.log10_abs_det < m_regular.log10_abs_det - 8.0);
    }
}

/// All legs in the plane of both rings: out-of-plane motion is unconstrained to first
/// order.
#[test]
fn coplanar_legs_are_flagged() {
    let model = model();
    let (base, platform) = layout();
    let flat = pose(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    assert!(line_matrix_det(&base, &platform, &flat).abs() < 1e-15);
    let m = model.singularity(&model.initial_q(&flat).unwrap());
    assert!(
        m.is_near_singular(SINGULAR_CONDITION),
        "{}",
        m.condition_number
    );
}

/// A universal joint whose first axis is along its leg is locked.
#[test]
fn universal_joint_lock_is_flagged_or_refused() {
    let (base, platform) = layout();
    let home = pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
    let mut axes = *model().universal_axes();
    axes[2] = home.translation.vector + platform[2] - base[2];
    let locked = CprModel::with_universal_axes(&base, &platform, &axes).unwrap();
    assert!(matches!(
        locked.initial_q(&home),
        Err(MultibodyError::Singular { .. })
    ));
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let model = model();
    let (base, platform) = layout();
    let home = pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
    let good = ik(&base, &platform, &home);
    let opts = CprOptions::default();
    let mut nan = good;
    nan[3] = f64::NAN;
    assert!(matches!(
        model.solve(&nan, &home, &opts),
        Err(MultibodyError::NonFinite { .. })
    ));
    let mut negative = good;
    negative[1] = -0.5;
    assert!(matches!(
        model.solve(&negative, &home, &opts),
        Err(MultibodyError::OutOfRange { .. })
    ));
    let mut zero = good;
    zero[0] = 0.0;
    assert!(model.solve(&zero, &home, &opts).is_err());
    // Unreachable: legs 0 and 1 start 0.12 m apart and end 0.37 m apart, so they cannot
    // both be 0.05 m long; one leg of 3 m cannot be met by five of about 0.5 m.
    assert!(matches!(
        model.solve(&[0.05; 6], &home, &opts),
        Err(MultibodyError::NotConverged { .. } | MultibodyError::Singular { .. })
    ));
    let mut stretched = good;
    stretched[4] = 3.0;
    assert!(model.solve(&stretched, &home, &opts).is_err());
    let mut bad_guess = home;
    bad_guess.translation.vector.x = f64::INFINITY;
    assert!(matches!(
        model.solve(&good, &bad_guess, &opts),
        Err(MultibodyError::NonFinite { .. })
    ));
    let bad_opts = CprOptions {
        tolerance: f64::NAN,
        ..opts
    };
    assert!(model.solve(&good, &home, &bad_opts).is_err());
    let mut q = model.initial_q(&home).unwrap();
    q[10] = f64::NAN;
    assert!(model.solve_from(&good, &q, &opts).is_err());
    // Degenerate layouts.
    let mut collinear = base;
    for (i, p) in collinear.iter_mut().enumerate() {
        *p = Vector3::new(i as f64, 0.0, 0.0);
    }
    assert!(matches!(
        CprModel::new(&collinear, &platform),
        Err(MultibodyError::Degenerate { .. })
    ));
    let mut nan_layout = platform;
    nan_layout[5].y = f64::NAN;
    assert!(matches!(
        CprModel::new(&base, &nan_layout),
        Err(MultibodyError::NonFinite { .. })
    ));
    let zero_axes = [Vector3::zeros(); 6];
    assert!(CprModel::with_universal_axes(&base, &platform, &zero_axes).is_err());
}

/// The block-eliminated determinant equals the dense LU determinant of `φ_q`, sign
/// included.
#[test]
fn fast_determinant_equals_dense_determinant() {
    let model = model();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for _ in 0..20 {
        let q = random_q(&mut rng, &model);
        let dense = model.singularity(&q).determinant;
        let fast = model.determinant(&q);
        assert!(
            (fast - dense).abs() <= 1e-10 * dense.abs(),
            "{fast} vs {dense}"
        );
    }
    let singular = pose(0.0, 0.0, 0.5, 0.0, 0.0, std::f64::consts::FRAC_PI_2);
    let regular = pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
    let ratio = model.determinant(&model.initial_q(&singular).unwrap())
        / model.determinant(&model.initial_q(&regular).unwrap());
    assert!(ratio.abs() < 1e-12, "{ratio}");
}

/// The scaled condition number is the same for a robot and its scaled copies, so the
/// threshold means the same for a robot of millimetres as for one of kilometres; the
/// unscaled one is not (a millimetre-sized copy would be flagged at home).
#[test]
fn scaled_condition_number_does_not_depend_on_the_size() {
    let reference = {
        let m = model();
        m.singularity(&m.initial_q(&pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.3)).unwrap())
    };
    for scale in [1e-3, 10.0, 1e3] {
        let (base, platform) = layout();
        let copy = CprModel::new(&base.map(|a| a * scale), &platform.map(|b| b * scale)).unwrap();
        let q = copy
            .initial_q(&pose(0.0, 0.0, 0.5 * scale, 0.0, 0.0, 0.3))
            .unwrap();
        let m = copy.singularity(&q);
        let gap = (m.scaled_condition_number / reference.scaled_condition_number - 1.0).abs();
        assert!(gap < 1e-9, "scale {scale}: {gap:.1e}");
        assert!(!m.is_near_singular(SINGULAR_CONDITION), "scale {scale}");
        assert!(
            (m.condition_number / reference.condition_number - 1.0).abs() > 0.5,
            "scale {scale}: the unscaled measure should change"
        );
    }
}
