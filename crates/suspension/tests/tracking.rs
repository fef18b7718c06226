//! Tracking a source (`[tracking]`): the path against its closed forms, the winches
//! against the statics, and tracked runs against the specification and the energy
//! balance.

mod common;

use nalgebra::{Isometry3, Vector3};
use stewart_suspension::config::ControllerKind;
use stewart_suspension::sim::{simulate, RunOptions};
use stewart_suspension::statics::{equilibrium, Hold};
use stewart_suspension::tracking::{Track, SIDEREAL_RATE};

fn tracking() -> stewart_suspension::config::Scenario {
    common::parse(common::FAST_FEED_TRACKING)
}

fn track_of(scn: &stewart_suspension::config::Scenario, duration: f64) -> Track {
    let sys = common::system(scn);
    Track::new(&sys, scn.tracking.as_ref().unwrap(), duration).unwrap()
}

#[test]
fn the_tracking_file_is_fast_feed_with_a_track() {
    let mut t = tracking();
    assert!(t.tracking.is_some());
    t.tracking = None;
    assert_eq!(t, common::reference());
}

#[test]
fn the_target_moves_over_the_focal_surface_at_the_sidereal_rate_and_keeps_pointing_at_the_centre() {
    let scn = tracking();
    let spec = scn.tracking.clone().unwrap();
    let track = track_of(&scn, 600.0);
    let p = &track.path;
    let c = Vector3::from(spec.sphere_center);
    let t0 = p.target(0.0);
    let r0 = t0.translation.vector - c;
    let radius = r0.norm();
    // The centre as ring 2 sees it: the feed's axis through the reflector's centre.
    let look = |t: &Isometry3<f64>| t.rotation.inverse() * (c - t.translation.vector).normalize();
    let phi = spec.latitude_deg.to_radians();
    let ramp = spec.ramp_s;
    for k in 0..=80 {
        let t = k as f64 * 7.5;
        let x = p.target(t);
        let r = x.translation.vector - c;
        assert!(((r.norm() - radius) / radius).abs() < 1e-13, "t = {t}");
        assert!((look(&x) - look(&t0)).norm() < 1e-12, "t = {t}");
        // The radius turns about the polar axis: its angle from the zenith's radius.
        let theta = p.angle(t);
        let cos_alpha = phi.sin().powi(2) + phi.cos().powi(2) * theta.cos();
        assert!(
            (r.dot(&r0) / (radius * radius) - cos_alpha).abs() < 1e-13,
            "t = {t}"
        );
        if t >= ramp {
            assert!(
                (theta - SIDEREAL_RATE * (t - 0.5 * ramp)).abs() < 1e-15,
                "t = {t}"
            );
        }
    }
    // Speed ω r cos φ after the ramp, towards the east (the source moves west).
    let (a, b) = (p.target(299.0), p.target(301.0));
    let v = (b.translation.vector - a.translation.vector) / 2.0;
    let speed = SIDEREAL_RATE * radius * phi.cos();
    assert!(
        (v.norm() / speed - 1.0).abs() < 1e-9,
        "{} vs {speed}",
        v.norm()
    );
    assert!((p.peak_speed() / speed - 1.0).abs() < 1e-12);
    assert!(v.x > 0.999 * v.norm(), "{v:?}");
    // The ramp starts from rest: the angle's rate is zero at t = 0 and ω after it.
    let d = 1e-3;
    assert!(p.angle(d) < 1e-12 * SIDEREAL_RATE / d);
    let rate = (p.angle(ramp + 2.0) - p.angle(ramp)) / 2.0;
    assert!((rate / SIDEREAL_RATE - 1.0).abs() < 1e-9);
    // The car moves with the focus and stays level.
    let car = p.car(400.0);
    let moved = p.target(400.0).translation.vector - t0.translation.vector;
    let d_car = car.translation.vector - p.car(0.0).translation.vector;
    assert!((d_car - moved).norm() < 1e-12);
    assert!(car.rotation.angle_to(&p.car(0.0).rotation) < 1e-15);
}

#[test]
fn at_the_pole_the_zenith_source_does_not_move_and_the_feed_turns_about_the_vertical() {
    let mut scn = tracking();
    scn.tracking.as_mut().unwrap().latitude_deg = 90.0;
    let track = track_of(&scn, 120.0);
    let p = &track.path;
    let t0 = p.target(0.0);
    let x = p.target(100.0);
    assert!((x.translation.vector - t0.translation.vector).norm() < 1e-9);
    let turn = x.rotation * t0.rotation.inverse();
    let axis = turn.axis().unwrap();
    assert!(axis.z.abs() > 1.0 - 1e-12, "{axis:?}");
    assert!((turn.angle() - p.angle(100.0)).abs() < 1e-12);
}

#[test]
fn the_winches_hang_the_car_on_its_planned_path() {
    let scn = tracking();
    let sys = common::system(&scn);
    let track = Track::new(&sys, scn.tracking.as_ref().unwrap(), 600.0).unwrap();
    assert_eq!(track.cables(), sys.model.cables.len());
    // At the start, the winches' lengths are the design cut's.
    for (i, c) in sys.model.cables.iter().enumerate() {
        let (l, rate) = track.winch(i, 0.0);
        assert!(
            (l - c.unstretched).abs() < 1e-9,
            "cable {i}: {l} vs {}",
            c.unstretched
        );
        assert!(rate.abs() < 1e-6, "cable {i} starts at {rate} m/s");
    }
    // Still air, ring 2 held on its target: the winched cables put the car where the
    // plan has it, at the waypoints (to the statics' tolerance) and between them (to the
    // Hermite curve's error: 5e-12 m at constant rate, 8.9 µm within the ramp, whose
    // rate changes over 30 s against 5 s waypoints).
    let p = &track.path;
    for (t, tol) in [
        (100.0, 1e-9),
        (300.0, 1e-9),
        (600.0, 1e-9),
        (302.5, 1e-9),
        (12.5, 2e-5),
    ] {
        let mut model = sys.model.clone();
        for (i, c) in model.cables.iter_mut().enumerate() {
            c.unstretched = track.winch(i, t).0;
            c.warm = None;
        }
        let car = p.car(t);
        let target = p.target(t);
        let eq = equilibrium(
            &model,
            &car,
            &model.platform_pose_for_ring2(&target),
            &Hold::Ring2(target),
            &Vector3::zeros(),
        )
        .unwrap();
        let off = (eq.car.translation.vector - car.translation.vector).norm();
        let tilt = eq.car.rotation.angle_to(&car.rotation);
        assert!(
            off < tol && tilt < tol,
            "t = {t}: {off} m, {tilt} rad off the plan"
        );
    }
    // The winches turn slowly: the path moves a few metres in ten minutes.
    let speed = (0..sys.model.cables.len())
        .map(|i| track.winch(i, 300.0).1.abs())
        .fold(0.0, f64::max);
    assert!((1e-3..0.02).contains(&speed), "{speed} m/s");
}

#[test]
fn a_tracked_run_holds_the_receivers_on_the_moving_target_and_balances_its_energy() {
    let scn = tracking();
    let sys = common::system(&scn);
    let opts = RunOptions {
        controller: ControllerKind::Fused,
        duration: 40.0,
        seed: 1,
        settle: 0.0,
    };
    let s = simulate(&sys, &opts, &mut |_| {}).unwrap().summary;
    assert!(s.meets_spec, "{:?}", s.platform);
    let t = s.tracking.expect("a tracked run reports its track");
    // 40 s with a 30 s ramp: θ = ω (40 − 15).
    assert!((t.angle_deg - (SIDEREAL_RATE * 25.0).to_degrees()).abs() < 1e-12);
    assert!(t.target_distance_m > 0.2, "{t:?}");
    // The winches' work is in the balance: a residual far below its share.
    let drift = s.energy_drift_relative.unwrap();
    assert!(t.winch_work_j.abs() > 1e3, "{t:?}");
    assert!(drift < 1e-4, "energy residual {drift}");
    // Fixed pointing reports no track.
    let fixed = common::system(&common::reference());
    let f = simulate(&fixed, &opts, &mut |_| {}).unwrap().summary;
    assert!(f.tracking.is_none());
}

#[test]
#[ignore = "8 runs of 600 s; run in release"]
fn fused_meets_the_spec_while_tracking_over_seeds_and_published_latencies() {
    let runs = (1..=6)
        .map(|seed| (0.24, seed))
        .chain([(0.195, 1), (0.295, 1)]);
    for (latency, seed) in runs {
        let mut scn = tracking();
        scn.sensor.latency_s = latency;
        let sys = common::system(&scn);
        let opts = RunOptions {
            controller: ControllerKind::Fused,
            duration: 600.0,
            seed,
            settle: 0.0,
        };
        let s = simulate(&sys, &opts, &mut |_| {}).unwrap().summary;
        let t = s.tracking.unwrap();
        assert!(t.angle_deg > 2.4, "{t:?}");
        assert!(
            s.meets_spec,
            "latency {latency} s, seed {seed}: {:?}",
            s.platform
        );
        assert!(s.workspace.inside, "{:?}", s.workspace);
        assert!(s.energy_drift_relative.unwrap() < 1e-3);
    }
}

/// A sphere's centre at the receivers' design position leaves no focal surface: the
/// scenario is refused when the system is built, naming the field, before any run.
#[test]
fn a_sphere_centre_at_the_receivers_is_refused_when_the_system_is_built() {
    let mut scn = tracking();
    let target = common::system(&scn).target.translation.vector;
    let spec = scn.tracking.as_mut().unwrap();
    spec.sphere_center = [target.x, target.y, target.z + 0.5];
    let Err(e) = stewart_suspension::build::build(&scn) else {
        panic!("a centre at the receivers must be refused")
    };
    let text = e.to_string();
    assert!(text.contains("tracking.sphere_center"), "{text}");
    assert!(text.contains("at least 1 m"), "{text}");
    // 1.5 m away is a sphere (a small one): accepted.
    scn.tracking.as_mut().unwrap().sphere_center = [target.x, target.y, target.z + 1.5];
    assert!(stewart_suspension::build::build(&scn).is_ok());
}
