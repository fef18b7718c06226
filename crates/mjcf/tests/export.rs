//! The exported MJCF read back with an independent XML reader: structure, masses, and the
//! reference configuration assembled at the home pose.

mod common;

use common::xml::{parse, Element};
use common::{pos, quat};
use nalgebra::Vector3;
use stewart_kinematics::{builtin_cpr, leg_lengths, Geometry, HexRings, LegLimits};
use stewart_mjcf::{names, to_mjcf, Actuators, MjcfOptions, Model};

fn export(model: &Model, actuators: Actuators) -> Element {
    let text = to_mjcf(model, &MjcfOptions::new(actuators)).unwrap();
    parse(&text).unwrap_or_else(|e| panic!("not well-formed XML: {e}"))
}

fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// An irregular 6-6 geometry without limits, to exercise the general paths.
fn irregular() -> Geometry {
    let base = [
        [0.52, -0.11, 0.01],
        [0.47, 0.16, -0.02],
        [-0.09, 0.49, 0.0],
        [-0.38, 0.31, 0.03],
        [-0.33, -0.37, 0.0],
        [-0.14, -0.5, -0.01],
    ]
    .map(Vector3::from);
    let platform = [
        [0.21, -0.3, 0.0],
        [0.3, 0.18, 0.02],
        [0.06, 0.36, 0.0],
        [-0.33, 0.12, -0.01],
        [-0.29, -0.2, 0.0],
        [0.02, -0.37, 0.01],
    ]
    .map(Vector3::from);
    Geometry::new(base, platform, None).unwrap()
}

#[test]
fn structure_has_the_expected_bodies_joints_and_constraints() {
    let model = Model::with_defaults(builtin_cpr());
    let root = export(&model, Actuators::default_position(&model));
    assert_eq!(root.name, "mujoco");
    let world = &root.kids("worldbody")[0];
    assert_eq!(
        root.all("body").len(),
        14,
        "ring 1, ring 2, 6 cylinders, 6 rods"
    );
    assert_eq!(world.kids("body").len(), 2);
    let joints = root.all("joint");
    assert_eq!(joints.len(), 18);
    let hinges = joints
        .iter()
        .filter(|j| j.attr("type") == Some("hinge"))
        .count();
    let slides = joints
        .iter()
        .filter(|j| j.attr("type") == Some("slide"))
        .count();
    assert_eq!((hinges, slides), (12, 6));
    assert_eq!(
        root.all("freejoint").len(),
        1,
        "only ring 2 on a fixed base"
    );
    assert_eq!(root.find("body", names::RING2).kids("freejoint").len(), 1);
    assert_eq!(root.all("connect").len(), 6);
    assert_eq!(root.all("position").len(), 6);
    assert!(root.all("motor").is_empty());
    assert!(root.all("tendon").is_empty());
    // Each connect joins a rod tip to a ring-2 site that exist.
    for c in root.all("connect") {
        let (s1, s2) = (c.attr("site1").unwrap(), c.attr("site2").unwrap());
        assert!(s1.ends_with("_tip"), "{s1}");
        root.find("site", s1);
        root.find("site", s2);
        assert!(root
            .find("body", names::RING2)
            .kids("site")
            .iter()
            .any(|s| s.attr("name") == Some(s2)));
    }
    // Every body has explicit mass properties.
    for b in root.all("body") {
        assert_eq!(b.kids("inertial").len(), 1, "{:?}", b.attr("name"));
    }
}

#[test]
fn springs_add_a_free_base_and_nine_tendons() {
    let model = Model::with_defaults(builtin_cpr())
        .on_default_springs()
        .unwrap();
    let root = export(&model, Actuators::Force);
    assert_eq!(root.all("freejoint").len(), 2);
    assert_eq!(root.find("body", names::RING1).kids("freejoint").len(), 1);
    assert_eq!(root.all("spatial").len(), 9);
    assert_eq!(root.all("motor").len(), 6);
    // Tendon ends: a world site and a ring-1 site.
    let world = &root.kids("worldbody")[0];
    let ring1 = root.find("body", names::RING1);
    for t in root.all("spatial") {
        let ends: Vec<&str> = t
            .kids("site")
            .iter()
            .map(|s| s.attr("site").unwrap())
            .collect();
        assert_eq!(ends.len(), 2);
        assert!(world
            .kids("site")
            .iter()
            .any(|s| s.attr("name") == Some(ends[0])));
        assert!(ring1
            .kids("site")
            .iter()
            .any(|s| s.attr("name") == Some(ends[1])));
        assert!(t.numbers("stiffness")[0] > 0.0);
    }
}

#[test]
fn masses_sum_to_the_model_total() {
    for g in [builtin_cpr(), irregular()] {
        let model = Model::with_defaults(g);
        let root = export(&model, Actuators::Force);
        let sum: f64 = root
            .all("inertial")
            .iter()
            .map(|i| i.numbers("mass")[0])
            .sum();
        let m = model.masses();
        let expected = m.platform.mass + m.base.mass + 6.0 * (m.cylinder.mass + m.rod.mass);
        assert!(
            (sum - expected).abs() < 1e-12 * expected,
            "{sum} vs {expected}"
        );
    }
}

/// The built-in robot's default ring, by hand: an aluminium tube of mean radius 0.5 m with
/// a 0.04 m square section.
#[test]
fn default_ring_mass_matches_the_hand_computation() {
    let model = Model::with_defaults(builtin_cpr());
    let root = export(&model, Actuators::Force);
    let ring2 = root.find("body", names::RING2).kids("inertial")[0].numbers("mass")[0];
    let by_hand = 2700.0 * 2.0 * std::f64::consts::PI * 0.5 * 0.04 * 0.04;
    assert!((ring2 - by_hand).abs() < 1e-10, "{ring2} vs {by_hand}");
}

/// At the model's reference configuration (every hinge at 0, slides at their `ref`) each
/// rod tip sits on its ring-2 joint and each slide reads the inverse-kinematics length.
#[test]
fn home_configuration_is_assembled_at_the_ik_lengths() {
    for g in [builtin_cpr(), irregular()] {
        let model = Model::with_defaults(g.clone());
        let root = export(&model, Actuators::Force);
        let lengths = leg_lengths(&g, &g.home_pose());
        let ring2 = root.find("body", names::RING2);
        let (t2, r2) = (pos(ring2), quat(ring2));
        for (i, length) in lengths.iter().enumerate() {
            let slide = root.find("joint", &names::slide(i));
            let reference = slide.numbers("ref")[0];
            assert!((reference - length).abs() < 1e-12, "leg {i}");
            let cyl = root.find("body", &names::cylinder(i));
            let rod = &cyl.kids("body")[0];
            let tip_local = pos(rod) + quat(rod) * pos(rod.kids("site")[0]);
            let tip = pos(cyl) + quat(cyl) * tip_local;
            let b = root.find("site", &names::platform_site(i));
            let joint = t2 + r2 * pos(b);
            assert!(
                (tip - joint).norm() < 1e-12,
                "leg {i}: {}",
                (tip - joint).norm()
            );
            // The slide runs along the leg: the rod's offset is along the cylinder's z.
            assert_eq!(slide.numbers("axis"), vec![0.0, 0.0, 1.0]);
            assert!((pos(rod) - Vector3::new(0.0, 0.0, reference)).norm() < 1e-15);
            // The universal joint's axes are perpendicular to the leg and to each other.
            let hinges = cyl.kids("joint");
            let (h1, h2) = (
                vec3(&hinges[0].numbers("axis")),
                vec3(&hinges[1].numbers("axis")),
            );
            assert!(h1.dot(&h2).abs() < 1e-15 && h1.z == 0.0 && h2.z == 0.0);
        }
    }
}

#[test]
fn slide_ranges_and_servo_ranges_follow_the_limits() {
    let model = Model::with_defaults(builtin_cpr());
    let root = export(&model, Actuators::Position { kp: 1e4, kv: 10.0 });
    for i in 0..6 {
        let slide = root.find("joint", &names::slide(i));
        assert_eq!(slide.numbers("range"), vec![0.45, 0.85]);
        let servo = root.find("position", &names::actuator(i));
        assert_eq!(servo.numbers("ctrlrange"), vec![0.45, 0.85]);
        assert_eq!(servo.numbers("kp"), vec![1e4]);
        assert_eq!(servo.attr("joint"), Some(names::slide(i).as_str()));
    }
    // Without limits: no ranges.
    let root = export(&Model::with_defaults(irregular()), Actuators::Force);
    assert!(root.all("joint").iter().all(|j| j.attr("range").is_none()));
}

#[test]
fn loop_closures_use_the_stiffest_settings_for_the_time_step() {
    let model = Model::with_defaults(builtin_cpr());
    let mut options = MjcfOptions::new(Actuators::Force);
    options.timestep = 2e-4;
    let root = parse(&to_mjcf(&model, &options).unwrap()).unwrap();
    assert_eq!(root.kids("option")[0].numbers("timestep"), vec![2e-4]);
    for c in root.all("connect") {
        assert_eq!(c.numbers("solref"), vec![4e-4, 1.0]);
        assert_eq!(c.numbers("solimp"), vec![0.9999, 0.9999, 0.001, 0.5, 2.0]);
    }
    assert_eq!(
        root.kids("option")[0].numbers("gravity"),
        vec![0.0, 0.0, -9.81]
    );
}

#[test]
fn bad_options_are_rejected_with_their_name() {
    let model = Model::with_defaults(builtin_cpr());
    let mut options = MjcfOptions::new(Actuators::Force);
    options.timestep = 0.0;
    let e = to_mjcf(&model, &options).unwrap_err().to_string();
    assert!(e.contains("timestep = 0"), "{e}");
    let options = MjcfOptions::new(Actuators::Position {
        kp: f64::NAN,
        kv: 1.0,
    });
    let e = to_mjcf(&model, &options).unwrap_err().to_string();
    assert!(e.contains("kp"), "{e}");
    let options = MjcfOptions::new(Actuators::Position { kp: 1.0, kv: -1.0 });
    let e = to_mjcf(&model, &options).unwrap_err().to_string();
    assert!(e.contains("kv = -1"), "{e}");
}

#[test]
fn model_names_are_escaped() {
    let model = Model::with_defaults(
        Geometry::hexagonal(
            &HexRings {
                base_radius: 0.4,
                platform_radius: 0.3,
                base_half_angle_deg: 12.0,
                platform_half_angle_deg: 20.0,
            },
            Some(LegLimits::new(0.3, 0.6).unwrap()),
        )
        .unwrap(),
    );
    let mut options = MjcfOptions::new(Actuators::Force);
    options.name = "a<b & \"c\"".to_string();
    let root = parse(&to_mjcf(&model, &options).unwrap()).unwrap();
    assert_eq!(root.attr("model"), Some("a<b & \"c\""));
}
