//! The two forward-kinematics formulations must agree: Newton on the six leg equations and
//! Newton–Raphson on the seed's 49 constraint equations (eq. 4).

use proptest::prelude::*;
use stewart_kinematics::pose::from_xyz_rpy_deg;
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, Geometry, HexRings, LegLimits};

fn irregular() -> Geometry {
    // A general 6-6 layout: no symmetry, joints off the ring planes.
    let g = builtin_cpr();
    let mut base = *g.base();
    let mut platform = *g.platform();
    for i in 0..6 {
        base[i] *= 1.0 + 0.07 * (i as f64 - 2.5) / 2.5;
        base[i].z = 0.01 * (i as f64 - 3.0);
        platform[i] *= 0.8 - 0.05 * ((i * 5) % 6) as f64 / 5.0;
        platform[i].z = -0.008 * ((i * 7) % 6) as f64;
    }
    Geometry::new(base, platform, g.limits()).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn newton_and_constraints_agree(
        x in -0.06..0.06f64, y in -0.06..0.06f64, z in 0.5..0.75f64,
        r in -8.0..8.0f64, p in -8.0..8.0f64, w in -15.0..15.0f64,
        which in 0..2usize,
    ) {
        let g = if which == 0 { builtin_cpr() } else { irregular() };
        let truth = from_xyz_rpy_deg([x, y, z, r, p, w]);
        let l = leg_lengths(&g, &truth);
        let opts = fk::NewtonOptions::default();
        let home = g.home_pose();
        let n = fk::newton(&g, &l, &home, &opts).unwrap();
        let model = fk::ConstraintFk::new(&g).unwrap();
        let c = model.solve_detailed(&l, &home, &opts).unwrap();
        // Same pose to 1e-10 m and 1e-10 rad, both at the generating pose.
        prop_assert!((c.position - n.pose.translation.vector).norm() < 1e-10);
        prop_assert!(c.rotation.angle_to(&n.pose.rotation) < 1e-10);
        prop_assert!((c.position - truth.translation.vector).norm() < 1e-10);
        prop_assert!(c.rotation.angle_to(&truth.rotation) < 1e-10);
        // The multibody solution satisfies all 49 equations and gives the requested lengths.
        let phi = model.model().phi(&c.q, &l);
        prop_assert!(phi.amax() <= 1e-12, "max |phi| = {}", phi.amax());
        let back = leg_lengths(&g, &c.pose());
        for i in 0..6 {
            prop_assert!((back[i] - l[i]).abs() <= 1e-12);
        }
    }
}

#[test]
fn constraint_fk_flags_the_fichter_singularity() {
    let g = Geometry::hexagonal(
        &HexRings {
            base_radius: 0.5,
            platform_radius: 0.3,
            base_half_angle_deg: 10.0,
            platform_half_angle_deg: 25.0,
        },
        Some(LegLimits::new(0.3, 1.0).unwrap()),
    )
    .unwrap();
    let model = fk::ConstraintFk::new(&g).unwrap();
    let singular = from_xyz_rpy_deg([0.0, 0.0, 0.6, 0.0, 0.0, 90.0]);
    let regular = from_xyz_rpy_deg([0.0, 0.0, 0.6, 0.0, 0.0, 20.0]);
    let qs = model.model().initial_q(&singular).unwrap();
    let qr = model.model().initial_q(&regular).unwrap();
    let ms = model.singularity(&qs);
    let mr = model.singularity(&qr);
    assert!(ms.condition_number > 1e12, "{}", ms.condition_number);
    assert!(mr.condition_number < 1e4, "{}", mr.condition_number);
}

#[test]
fn constraint_fk_rejects_bad_lengths() {
    let g = builtin_cpr();
    let opts = fk::NewtonOptions::default();
    let mut l = leg_lengths(&g, &g.home_pose());
    l[5] = f64::INFINITY;
    assert!(fk::constraints(&g, &l, &g.home_pose(), &opts).is_err());
    let mut l = leg_lengths(&g, &g.home_pose());
    l[2] = 4.0;
    assert!(fk::constraints(&g, &l, &g.home_pose(), &opts).is_err());
}

/// A robot 20 km across: no residual can reach 1e-12 m (rounding alone is ~1e-12 m there),
/// so both formulations stop at the rounding floor `8 ε` × the largest length and agree on
/// the pose to rounding; the built-in robot keeps the requested 1e-12 m.
#[test]
fn both_formulations_converge_at_the_rounding_floor_of_a_huge_robot() {
    let scale = 2.0e4;
    let g = Geometry::hexagonal(
        &HexRings {
            base_radius: 0.5 * scale,
            platform_radius: 0.5 * scale,
            base_half_angle_deg: 15.0,
            platform_half_angle_deg: 15.0,
        },
        None,
    )
    .unwrap();
    let small = from_xyz_rpy_deg([0.05, -0.02, 0.65, 4.0, -3.0, 8.0]);
    let truth = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(small.translation.vector * scale),
        small.rotation,
    );
    let l = leg_lengths(&g, &truth);
    let floor = 8.0 * f64::EPSILON * l.iter().cloned().fold(0.0, f64::max).max(0.5 * scale);
    let opts = fk::NewtonOptions::default();
    let guess = stewart_kinematics::sample::nudged(&truth, 1e-3 * scale, 1e-3);
    let n = fk::newton(&g, &l, &guess, &opts).unwrap();
    let c = fk::constraints(&g, &l, &guess, &opts).unwrap();
    for s in [&n, &c] {
        assert!(s.residual <= floor, "{} > {floor}", s.residual);
        assert!((s.pose.translation.vector - truth.translation.vector).norm() < 1e3 * floor);
        assert!(s.pose.rotation.angle_to(&truth.rotation) < 1e-10);
    }
    assert!(floor > 1e-12);
    // The built-in robot: the requested tolerance, far above its rounding floor.
    let g = builtin_cpr();
    let l = leg_lengths(&g, &small);
    let s = fk::constraints(&g, &l, &g.home_pose(), &opts).unwrap();
    assert!(s.residual <= 1e-12);
}
