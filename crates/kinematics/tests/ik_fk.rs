//! Inverse and forward kinematics against closed forms, finite differences and round trips.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use stewart_kinematics::pose::{
    euler_parameters, from_euler_parameters, from_xyz_rpy_deg, rotation_from_euler_parameters,
    to_xyz_rpy_deg,
};
use stewart_kinematics::{
    builtin_cpr, conditioning, fk, is_near_singular, jacobian, joint_angles, leg_lengths,
    leg_vectors, within_limits, Geometry, GeometryError, HexRings, LegLimits,
    DEFAULT_SINGULAR_CONDITION,
};

fn symmetric() -> Geometry {
    Geometry::hexagonal(
        &HexRings {
            base_radius: 0.5,
            platform_radius: 0.3,
            base_half_angle_deg: 10.0,
            platform_half_angle_deg: 25.0,
        },
        Some(LegLimits::new(0.4, 0.9).unwrap()),
    )
    .unwrap()
}

/// Leg 1 by hand: a = R_b (cos −10°, sin −10°, 0), b = R_p (cos(−60°+25°), sin(−35°), 0).
#[test]
fn ik_matches_hand_computation_for_symmetric_platform() {
    let g = symmetric();
    let z = 0.6;
    let pose = Isometry3::translation(0.0, 0.0, z);
    let a = 0.5
        * Vector3::new(
            (-10f64).to_radians().cos(),
            (-10f64).to_radians().sin(),
            0.0,
        );
    let b = 0.3
        * Vector3::new(
            (-35f64).to_radians().cos(),
            (-35f64).to_radians().sin(),
            0.0,
        );
    // |b − a|² = Rb² + Rp² − 2 Rb Rp cos(25°) in the plane, plus z².
    let planar2 = 0.25 + 0.09 - 2.0 * 0.5 * 0.3 * (25f64).to_radians().cos();
    let expected = (planar2 + z * z).sqrt();
    let l = leg_lengths(&g, &pose);
    assert!(((b - a).norm_squared() - planar2).abs() < 1e-15);
    for li in l {
        // By symmetry all six legs are equal at a centred level pose.
        assert!((li - expected).abs() < 1e-15, "{li} vs {expected}");
    }
    // A pure vertical offset δz changes each length by z δz / C to first order.
    let l2 = leg_lengths(&g, &Isometry3::translation(0.0, 0.0, z + 1e-7));
    assert!(((l2[0] - l[0]) / 1e-7 - z / expected).abs() < 1e-6);
    assert!(within_limits(&g, &l));
}

#[test]
fn ik_pure_yaw_closed_form() {
    // Rotating ring 2 by ψ about z at height z: the planar angle between a_i and b_i grows by ψ
    // for the legs whose b_i lies counter-clockwise of a_i.
    let g = symmetric();
    let (z, psi) = (0.55f64, 12f64.to_radians());
    let pose = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), psi),
    );
    let l = leg_lengths(&g, &pose);
    let gap = |d: f64| (0.25 + 0.09 - 2.0 * 0.15 * d.cos() + z * z).sqrt();
    // Leg 2 (index 1): a at +10°, b at +35°: gap 25° + ψ. Leg 1 (index 0): gap −25° + ψ.
    assert!((l[1] - gap(25f64.to_radians() + psi)).abs() < 1e-14);
    assert!((l[0] - gap(-25f64.to_radians() + psi)).abs() < 1e-14);
}

/// Joint angles against three closed forms: parallel rings see the same angle at both ends
/// of every leg; turning ring 2 upside down makes the spherical angle the supplement of the
/// universal one; and the universal angle of leg 1 of the symmetric platform by hand.
#[test]
fn joint_angles_match_closed_forms() {
    let g = symmetric();
    let shifted = Isometry3::translation(0.03, -0.05, 0.6);
    let a = joint_angles(&g, &shifted);
    for i in 0..6 {
        assert!((a.universal[i] - a.spherical[i]).abs() < 1e-14);
    }
    let flipped = Isometry3::from_parts(
        Translation3::new(0.01, 0.02, 0.6),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    let f = joint_angles(&g, &flipped);
    for i in 0..6 {
        assert!((f.universal[i] + f.spherical[i] - std::f64::consts::PI).abs() < 1e-14);
    }
    // Leg 1 at the shifted pose: r = t + b − a, angle from z = atan(|r_xy| / r_z).
    let (pa, pb) = (-10f64.to_radians(), -35f64.to_radians());
    let r = Vector3::new(
        0.03 + 0.3 * pb.cos() - 0.5 * pa.cos(),
        -0.05 + 0.3 * pb.sin() - 0.5 * pa.sin(),
        0.6,
    );
    assert!((leg_vectors(&g, &shifted)[0] - r).norm() < 1e-15);
    let by_hand = (r.x.hypot(r.y) / r.z).atan();
    assert!((a.universal[0] - by_hand).abs() < 1e-15);
    assert_eq!(
        a.max_universal(),
        a.universal.iter().cloned().fold(0.0, f64::max)
    );
}

#[test]
fn jacobian_matches_finite_differences() {
    let g = symmetric();
    let pose = from_xyz_rpy_deg([0.03, -0.02, 0.62, 4.0, -3.0, 8.0]);
    let j = jacobian(&g, &pose);
    let h = 1e-6;
    for k in 0..6 {
        let mut dv = Vector3::zeros();
        let (mut tp, mut tm) = (pose, pose);
        if k < 3 {
            dv[k] = h;
            tp.translation.vector += dv;
            tm.translation.vector -= dv;
        } else {
            dv[k - 3] = h;
            tp.rotation = UnitQuaternion::from_scaled_axis(dv) * pose.rotation;
            tm.rotation = UnitQuaternion::from_scaled_axis(-dv) * pose.rotation;
        }
        let (lp, lm) = (leg_lengths(&g, &tp), leg_lengths(&g, &tm));
        for i in 0..6 {
            let fd = (lp[i] - lm[i]) / (2.0 * h);
            assert!(
                (fd - j[(i, k)]).abs() < 1e-8,
                "J[{i},{k}] = {} vs {fd}",
                j[(i, k)]
            );
        }
    }
}

/// Fichter's singularity: a symmetric 6-6 platform rotated by 90° about its normal gains an
/// infinitesimal mobility at any height.
#[test]
fn fichter_ninety_degree_twist_is_singular() {
    let g = symmetric();
    for z in [0.4, 0.6, 0.8] {
        let singular = from_xyz_rpy_deg([0.0, 0.0, z, 0.0, 0.0, 90.0]);
        let c = conditioning(&g, &singular);
        assert!(c.condition_number > 1e10, "cond {}", c.condition_number);
        assert!(c.determinant.abs() < 1e-12, "det {}", c.determinant);
        assert!(is_near_singular(&g, &singular, DEFAULT_SINGULAR_CONDITION));
        let regular = from_xyz_rpy_deg([0.0, 0.0, z, 0.0, 0.0, 0.0]);
        assert!(!is_near_singular(&g, &regular, DEFAULT_SINGULAR_CONDITION));
        // The determinant changes sign across the singularity.
        let before = conditioning(&g, &from_xyz_rpy_deg([0.0, 0.0, z, 0.0, 0.0, 89.0]));
        let after = conditioning(&g, &from_xyz_rpy_deg([0.0, 0.0, z, 0.0, 0.0, 91.0]));
        assert!(before.determinant * after.determinant < 0.0);
    }
}

#[test]
fn euler_parameter_relation_matches_quaternion_rotation() {
    let q = UnitQuaternion::from_euler_angles(0.3, -1.1, 2.5);
    let e = euler_parameters(&q);
    assert!(e[0] >= 0.0);
    let a = rotation_from_euler_parameters(e);
    // Agreement to a few units of rounding (|A| entries ≤ 1, ~10 operations each).
    assert!((a - q.to_rotation_matrix().into_inner()).amax() < 4e-16 * 10.0);
    assert!((a.transpose() * a - nalgebra::Matrix3::identity()).amax() < 4e-15);
    assert!((a.determinant() - 1.0).abs() < 4e-15);
    assert!((from_euler_parameters(e).coords - q.coords).amax() < 4e-16 * 4.0);
    // −e is the same rotation; the JSON form keeps w ≥ 0.
    let neg = UnitQuaternion::new_unchecked(-*q.quaternion());
    assert_eq!(euler_parameters(&neg), e);
}

#[test]
fn rpy_text_form_is_rz_ry_rx() {
    let p = from_xyz_rpy_deg([0.0, 0.0, 0.0, 10.0, 20.0, 30.0]);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 10f64.to_radians());
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians());
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians());
    assert!(p.rotation.angle_to(&(rz * ry * rx)) < 1e-15);
    let back = to_xyz_rpy_deg(&p);
    assert!((back[3] - 10.0).abs() < 1e-12 && (back[4] - 20.0).abs() < 1e-12);
}

/// Coordinates and lengths beyond 1000 km are refused with their field, in plain numbers.
#[test]
fn absurd_sizes_are_refused_with_their_field() {
    let g = symmetric();
    let mut base = *g.base();
    base[0].x = 1e300;
    let e = Geometry::new(base, *g.platform(), None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "joints.base[0][0] = 1e300 must be a finite number of at most 1e6 m in size"
    );
    let e = LegLimits::new(0.5, 1e308).unwrap_err();
    assert_eq!(
        e.to_string(),
        "actuators.max_length = 1e308 must be at most 1e6 m"
    );
}

#[test]
fn geometry_validation_names_the_field() {
    let good = *builtin_cpr().base();
    let mut bad = good;
    bad[2].y = f64::NAN;
    let e = Geometry::new(bad, good, None).unwrap_err();
    assert!(e.to_string().contains("joints.base[2][1]"), "{e}");
    let mut same = good;
    same[4] = same[1];
    assert!(matches!(
        Geometry::new(good, same, None),
        Err(GeometryError::Degenerate { .. })
    ));
    let line: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(i as f64, 0.0, 0.0));
    assert!(Geometry::new(line, good, None).is_err());
    assert!(LegLimits::new(0.9, 0.4)
        .unwrap_err()
        .to_string()
        .contains("max_length"));
    assert!(LegLimits::new(-1.0, 0.4).is_err());
    let rings = HexRings {
        base_radius: 0.5,
        platform_radius: 0.5,
        base_half_angle_deg: 75.0,
        platform_half_angle_deg: 10.0,
    };
    assert!(Geometry::hexagonal(&rings, None)
        .unwrap_err()
        .to_string()
        .contains("rings.base_half_angle_deg"));
}

#[test]
fn fk_rejects_bad_lengths_and_unreachable_ones() {
    let g = builtin_cpr();
    let home = g.home_pose();
    let opts = fk::NewtonOptions::default();
    let mut l = leg_lengths(&g, &home);
    l[3] = f64::NAN;
    assert!(matches!(
        fk::newton(&g, &l, &home, &opts),
        Err(fk::FkError::InvalidLength { index: 3, .. })
    ));
    l[3] = -0.5;
    assert!(fk::newton(&g, &l, &home, &opts).is_err());
    // One leg far longer than the others can reach: no pose exists.
    let mut l = leg_lengths(&g, &home);
    l[0] = 5.0;
    assert!(fk::newton(&g, &l, &home, &opts).is_err());
}

fn workspace_pose() -> impl Strategy<Value = Isometry3<f64>> {
    (
        -0.08..0.08f64,
        -0.08..0.08f64,
        0.45..0.75f64,
        -10.0..10.0f64,
        -10.0..10.0f64,
        -20.0..20.0f64,
    )
        .prop_map(|(x, y, z, r, p, w)| from_xyz_rpy_deg([x, y, z, r, p, w]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn newton_round_trip_cold_from_home(pose in workspace_pose()) {
        let g = builtin_cpr();
        let l = leg_lengths(&g, &pose);
        let s = fk::newton(&g, &l, &g.home_pose(), &fk::NewtonOptions::default()).unwrap();
        prop_assert!(s.residual <= 1e-12);
        prop_assert!((s.pose.translation.vector - pose.translation.vector).norm() < 1e-10);
        prop_assert!(s.pose.rotation.angle_to(&pose.rotation) < 1e-10);
    }

    #[test]
    fn newton_round_trip_warm(pose in workspace_pose(), d in prop::array::uniform6(-1e-3..1e-3f64)) {
        let g = symmetric();
        let l = leg_lengths(&g, &pose);
        let mut guess = pose;
        guess.translation.vector += Vector3::new(d[0], d[1], d[2]);
        guess.rotation = UnitQuaternion::from_scaled_axis(Vector3::new(d[3], d[4], d[5])) * guess.rotation;
        let s = fk::newton(&g, &l, &guess, &fk::NewtonOptions::default()).unwrap();
        prop_assert!(s.iterations <= 4, "{} iterations", s.iterations);
        prop_assert!((s.pose.translation.vector - pose.translation.vector).norm() < 1e-10);
        prop_assert!(s.pose.rotation.angle_to(&pose.rotation) < 1e-10);
    }
}

#[test]
fn zero_length_leg_gives_an_infinite_condition_number_not_a_hang() {
    let g = builtin_cpr();
    // Ring 2 placed so that its joint b_1 sits exactly on a_1: that leg has length zero.
    let pose = Isometry3::translation(
        g.base()[0].x - g.platform()[0].x,
        g.base()[0].y - g.platform()[0].y,
        0.0,
    );
    let l = leg_lengths(&g, &pose);
    assert_eq!(l[0], 0.0);
    let c = conditioning(&g, &pose);
    assert!(c.condition_number.is_infinite());
    assert!(is_near_singular(&g, &pose, DEFAULT_SINGULAR_CONDITION));
}

#[test]
fn limits_too_short_for_a_home_pose_are_refused() {
    let g = builtin_cpr();
    let e = g
        .with_limits(Some(LegLimits::new(0.1, 0.2).unwrap()))
        .unwrap_err();
    assert!(e.to_string().contains("actuators.max_length"), "{e}");
    // The home pose of any accepted geometry is a regular pose at mid-stroke.
    let home = g.home_pose();
    assert!(!is_near_singular(&g, &home, DEFAULT_SINGULAR_CONDITION));
    assert!(home.translation.vector.z > 0.0);
}

#[test]
fn long_warm_started_chains_keep_a_unit_quaternion() {
    let g = builtin_cpr();
    let opts = fk::NewtonOptions::default();
    let mut guess = g.home_pose();
    for k in 0..20_000 {
        let s = k as f64 * 1e-3;
        let truth = from_xyz_rpy_deg([
            0.02 * s.sin(),
            0.02 * s.cos(),
            0.62 + 0.05 * (0.7 * s).sin(),
            3.0 * s.sin(),
            2.0 * s.cos(),
            10.0 * (0.3 * s).sin(),
        ]);
        let sol = fk::newton(&g, &leg_lengths(&g, &truth), &guess, &opts).unwrap();
        guess = sol.pose;
    }
    assert!((guess.rotation.coords.norm() - 1.0).abs() < 1e-15);
}
