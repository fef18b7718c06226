//! The scene rebuilt from a record's columns: the inverse of the record's pose
//! differences, the legs at their nominal lengths at the design pose, every cable's shape
//! ending at its anchor and leaving the car along its pull.

mod common;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use stewart_suspension::body::BodyState;
use stewart_suspension::view::{car_pose, ring2_pose, scene};

#[test]
fn the_record_differences_are_inverted() {
    let sys = common::system(&common::reference());
    let d = &sys.design.car;
    let car = Isometry3::from_parts(
        Translation3::from(d.translation.vector + Vector3::new(0.3, -0.2, 0.05)),
        d.rotation * UnitQuaternion::from_euler_angles(0.02, -0.03, 0.01),
    );
    // The record's columns, as the simulation computes them.
    let dp = car.translation.vector - d.translation.vector;
    let dr = (d.rotation.inverse() * car.rotation)
        .scaled_axis()
        .map(f64::to_degrees);
    let back = car_pose(&sys, dp.into(), dr.into());
    assert!((back.translation.vector - car.translation.vector).norm() < 1e-12);
    assert!(back.rotation.angle_to(&car.rotation) < 1e-12);
    let t = &sys.target;
    let ring2 = t * Isometry3::rotation(Vector3::new(1e-3, 2e-3, -1e-3));
    let de = ring2.translation.vector - t.translation.vector;
    let re = (t.rotation.inverse() * ring2.rotation)
        .scaled_axis()
        .map(f64::to_degrees);
    let back = ring2_pose(&sys, de.into(), re.into());
    assert!((back.translation.vector - ring2.translation.vector).norm() < 1e-12);
    assert!(back.rotation.angle_to(&ring2.rotation) < 1e-12);
}

#[test]
fn at_the_design_pose_the_legs_are_nominal_and_the_cables_reach_their_anchors() {
    let sys = common::system(&common::reference());
    let s = scene(&sys, &sys.design.car, &sys.target, 41);
    for i in 0..6 {
        let l = (s.ring2_joints[i] - s.ring1_joints[i]).norm();
        assert!((l - sys.nominal_lengths[i]).abs() < 1e-9, "leg {i}: {l}");
    }
    assert_eq!(s.cables.len(), sys.model.cables.len());
    let snap = BodyState::at_rest(&sys.design.car).snapshot();
    for (c, pts) in sys.model.cables.iter().zip(&s.cables) {
        assert_eq!(pts.len(), 41);
        let span = (c.anchor - pts[0]).norm();
        assert!(
            (pts[40] - c.anchor).norm() < 1e-9 * span,
            "{:?} vs {:?}",
            pts[40],
            c.anchor
        );
        let pull = c.state(&snap).unwrap().elastic.normalize();
        let first = (pts[1] - pts[0]).normalize();
        assert!(first.dot(&pull) > 1.0 - 1e-4, "{first} vs {pull}");
    }
}

#[test]
fn a_tracked_run_is_rebuilt_on_its_path_with_the_winched_cables() {
    use stewart_suspension::config::ControllerKind;
    use stewart_suspension::sim::{simulate, RunOptions};
    use stewart_suspension::view::Frames;
    let scn = common::parse(common::FAST_FEED_TRACKING);
    let sys = common::system(&scn);
    let opts = RunOptions {
        controller: ControllerKind::Fused,
        duration: 60.0,
        seed: 2,
        settle: 0.0,
    };
    let run = simulate(&sys, &opts, &mut |_| {}).unwrap();
    let frames = Frames::new(&sys, opts.duration).unwrap();
    let h = 1.0 / scn.control.rate_hz;
    let track = stewart_suspension::tracking::Track::new(
        &sys,
        scn.tracking.as_ref().unwrap(),
        opts.duration,
    )
    .unwrap();
    let mut moved: f64 = 0.0;
    for r in run.records.iter().step_by(50) {
        let car = frames.car_pose(r.time, r.base_offset, r.base_rotation_deg);
        let ring2 = frames.ring2_pose(r.time, r.platform_error, r.platform_rotation_error_deg);
        let s = frames.scene(r.time, &car, &ring2, 9);
        // The legs between the rebuilt rings have the recorded lengths.
        for i in 0..6 {
            let l = (s.ring2_joints[i] - s.ring1_joints[i]).norm();
            assert!((l - r.lengths[i]).abs() < 1e-9, "t = {}: leg {i}", r.time);
        }
        // The cables at the winches' lengths: the smallest tension is the recorded one, less
        // the cables' damping on the moving car that the record includes (8e-4 at most
        // here; the design lengths would miss by the winches' travel times EA/L).
        let snap = BodyState::at_rest(&car).snapshot();
        let tmin = track
            .cables_at(&sys.model.cables, r.time, h)
            .iter()
            .map(|c| c.state(&snap).unwrap().tension)
            .fold(f64::INFINITY, f64::min);
        assert!(
            (tmin / r.min_tension - 1.0).abs() < 2e-3,
            "t = {}: {tmin} vs {}",
            r.time,
            r.min_tension
        );
        for (c, pts) in sys.model.cables.iter().zip(&s.cables) {
            assert!((pts[8] - c.anchor).norm() < 1e-6, "t = {}", r.time);
        }
        moved = moved.max((car.translation.vector - sys.design.car.translation.vector).norm());
    }
    assert!(moved > 0.4, "the car moved {moved} m");
    // A fixed pointing's frames are the plain reconstruction.
    let fixed = common::system(&common::reference());
    let f = Frames::new(&fixed, 10.0).unwrap();
    let (dp, dr) = ([0.1, -0.2, 0.05], [0.5, -0.3, 0.2]);
    assert_eq!(f.car_pose(3.0, dp, dr), car_pose(&fixed, dp, dr));
    assert_eq!(f.ring2_pose(3.0, dp, dr), ring2_pose(&fixed, dp, dr));
}
