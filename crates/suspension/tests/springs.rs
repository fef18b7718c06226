//! A single rigid body on linear springs: the linearization against closed-form
//! frequencies `√(4k/m)` and `√(4kb²/J)`.

use nalgebra::{Isometry3, Vector3};
use stewart_kinematics::{Geometry, HexRings};
use stewart_suspension::body::Inertia;
use stewart_suspension::cable::{Cable, CableKind};
use stewart_suspension::modal::modes;
use stewart_suspension::model::Model;
use stewart_suspension::wind::Drag;

/// Two springs pulling a body point in `±dir` towards anchors far away (so that the
/// pretension's geometric stiffness `T/L` is negligible).
fn pair(point: Vector3<f64>, dir: Vector3<f64>, k: f64) -> [Cable; 2] {
    let far = 1e4;
    let pre = 1e-3;
    [1.0, -1.0].map(|s| {
        let anchor = point + dir * (s * far);
        let length = far;
        Cable {
            kind: CableKind::Suspension,
            anchor,
            attachment: point,
            unstretched: length - pre,
            ea: k * (length - pre),
            weight: 0.0,
            damping: 0.0,
            warm: None,
        }
    })
}

#[test]
fn rigid_body_on_springs_has_closed_form_frequencies() {
    let (m, j, k, b) = (1200.0, [300.0, 450.0, 800.0], 5.0e4, 1.3);
    let mut cables = Vec::new();
    cables.extend(pair(Vector3::new(0.0, b, 0.0), Vector3::x(), k));
    cables.extend(pair(Vector3::new(0.0, -b, 0.0), Vector3::x(), k));
    cables.extend(pair(Vector3::new(0.0, 0.0, b), Vector3::y(), k));
    cables.extend(pair(Vector3::new(0.0, 0.0, -b), Vector3::y(), k));
    cables.extend(pair(Vector3::new(b, 0.0, 0.0), Vector3::z(), k));
    cables.extend(pair(Vector3::new(-b, 0.0, 0.0), Vector3::z(), k));
    let geometry = Geometry::hexagonal(
        &HexRings {
            base_radius: 0.5,
            platform_radius: 0.3,
            base_half_angle_deg: 10.0,
            platform_half_angle_deg: 10.0,
        },
        None,
    )
    .unwrap();
    let home = geometry.home_pose();
    let mount = Isometry3::identity();
    let ring2 = Isometry3::identity();
    let no_drag = Drag {
        area: Vector3::zeros(),
        center: Vector3::zeros(),
        density: 0.0,
    };
    // A vanishing platform on massless legs: the car alone carries the inertia.
    let model = Model {
        gravity: Vector3::zeros(),
        car: Inertia::new(m, j),
        platform: Inertia::new(1e-9, [1e-9; 3]),
        legs: Model::legs_from_geometry(&geometry, &mount, &ring2, &home),
        leg_bodies: None,
        cables,
        car_drag: no_drag,
        platform_drag: no_drag,
        geometry,
        mount,
        ring2,
        end_stops: None,
        friction: None,
        point_loads: Vec::new(),
    };
    let car = Isometry3::identity();
    let plat = model.platform_pose_from_relative(&car, &home);
    let got = modes(&model, &car, &plat, &Vector3::zeros()).unwrap();
    let mut expected = [
        (4.0 * k / m).sqrt(),
        (4.0 * k / m).sqrt(),
        (4.0 * k / m).sqrt(),
        (4.0 * k * b * b / j[0]).sqrt(),
        (4.0 * k * b * b / j[1]).sqrt(),
        (4.0 * k * b * b / j[2]).sqrt(),
    ]
    .map(|w| w / (2.0 * std::f64::consts::PI));
    expected.sort_by(f64::total_cmp);
    for (g, e) in got.frequencies.iter().zip(expected.iter()) {
        assert!(
            (g / e - 1.0).abs() < 1e-6,
            "got {:?}, expected {:?}",
            got.frequencies,
            expected
        );
    }
}
