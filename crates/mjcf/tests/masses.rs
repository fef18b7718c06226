//! Mass properties and springs against closed forms and limits.

use nalgebra::{Isometry3, Matrix3, Vector3};
use stewart_kinematics::builtin_cpr;
use stewart_mjcf::{BaseSprings, LegBody, MassModel, RigidInertia, DEFAULT_SPRING_FREQUENCY_HZ};

/// A thin tube tends to the hoop: `I_z = m r²`, `I_x = m r² / 2`.
#[test]
fn thin_tube_tends_to_the_hoop() {
    let (m, r) = (3.0, 0.7);
    let t = RigidInertia::tube(m, r, 1e-6, 1e-6, Vector3::zeros());
    assert!((t.inertia[(2, 2)] - m * r * r).abs() < 1e-11);
    assert!((t.inertia[(0, 0)] - m * r * r / 2.0).abs() < 1e-11);
}

/// A long thin solid cylinder tends to the slender rod `m ℓ² / 12`.
#[test]
fn slender_cylinder_tends_to_the_rod() {
    let b = LegBody::solid_cylinder(2.0, 1e-6, 0.9);
    assert!((b.transverse - 2.0 * 0.81 / 12.0).abs() < 1e-12);
    assert!(b.axial < 1e-11);
}

#[test]
fn invalid_masses_name_their_field() {
    let good = MassModel::default_for(&builtin_cpr());
    assert!(good.validate().is_ok());
    let mut m = good.clone();
    m.platform.mass = -3.0;
    assert_eq!(
        m.validate().unwrap_err().to_string(),
        "platform.mass = -3 must be a finite number > 0"
    );
    let mut m = good.clone();
    m.base.inertia = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 2.5));
    assert!(m
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("base.inertia"));
    let mut m = good.clone();
    m.base.inertia[(0, 1)] = 0.5;
    assert!(m.validate().unwrap_err().to_string().contains("symmetric"));
    let mut m = good.clone();
    m.cylinder.axial = 3.0 * m.cylinder.transverse;
    assert!(m
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("legs.cylinder_inertia"));
    let mut m = good.clone();
    m.rod.com_distance = f64::INFINITY;
    assert!(m
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("legs.rod_com"));
    let mut m = good;
    m.platform.com.y = f64::NAN;
    assert!(m
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("platform.com[1]"));
}

/// The default springs carry the weight at the design pose and bounce the whole mass at
/// 2 Hz vertically (stiffness by finite differences of the spring forces).
#[test]
fn default_springs_carry_the_weight_at_two_hertz() {
    let g = builtin_cpr();
    let mass = 44.0;
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let s = BaseSprings::default_for(&g, mass, &gravity).unwrap();
    let total = |z: f64| -> Vector3<f64> {
        s.springs
            .iter()
            .map(|k| k.force_on_base(&Isometry3::translation(0.0, 0.0, z)).1)
            .sum()
    };
    let f0 = total(0.0);
    assert!(
        (f0 - Vector3::new(0.0, 0.0, mass * 9.81)).norm() < 1e-9,
        "{f0}"
    );
    let h = 1e-6;
    let k = -(total(h).z - total(-h).z) / (2.0 * h);
    let f = (k / mass).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((f - DEFAULT_SPRING_FREQUENCY_HZ).abs() < 1e-6, "{f} Hz");
    // No net moment at the design pose about the centroid of the attachments.
    let moment: Vector3<f64> = s
        .springs
        .iter()
        .map(|k| {
            let (p, f) = k.force_on_base(&Isometry3::identity());
            p.cross(&f)
        })
        .sum();
    assert!(moment.norm() < 1e-9, "{moment}");
    assert!(BaseSprings::default_for(&g, -1.0, &gravity).is_err());
}
