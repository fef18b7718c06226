//! The metrology: the inertial unit's increments, the delayed-measurement fusion on
//! synthetic delayed fixes of a known trajectory, and the `fused` controller.

mod common;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use stewart_suspension::config::ControllerKind;
use stewart_suspension::fusion::{Fix, Fusion, FusionSettings};
use stewart_suspension::sensor::{true_increments, ImuSample};
use stewart_suspension::sim::{simulate, RunOptions};

#[test]
#[ignore = "long: a minute of the reference scenario per controller (release)"]
fn probe_controllers() {
    let sys = common::system(&common::reference());
    for c in [
        ControllerKind::Fused,
        ControllerKind::Kalman,
        ControllerKind::PdPredict,
    ] {
        let opts = RunOptions {
            controller: c,
            duration: 60.0,
            seed: 1,
            settle: 0.0,
        };
        match simulate(&sys, &opts, &mut |_| {}) {
            Ok(r) => eprintln!(
                "{}: {:?} {:?}",
                c.name(),
                r.summary.platform,
                r.summary.energy_drift_relative
            ),
            Err(e) => eprintln!("{}: {e}", c.name()),
        }
    }
}

/// A known trajectory: the car swaying 0.5 m at 0.2 Hz along x, 0.3 m at 0.27 Hz along
/// y, heaving 0.1 m at 0.31 Hz, and rocking 3° about a tilted axis at 0.23 Hz and 1° about
/// z at 0.17 Hz.
fn truth(t: f64) -> (Isometry3<f64>, Vector3<f64>) {
    use std::f64::consts::TAU;
    let (w1, w2, w3) = (TAU * 0.2, TAU * 0.27, TAU * 0.31);
    let p = Vector3::new(
        0.5 * (w1 * t).sin(),
        0.3 * (w2 * t).sin(),
        150.0 + 0.1 * (w3 * t).sin(),
    );
    let v = Vector3::new(
        0.5 * w1 * (w1 * t).cos(),
        0.3 * w2 * (w2 * t).cos(),
        0.1 * w3 * (w3 * t).cos(),
    );
    let phi = Vector3::new(0.8, 0.6, 0.0) * (3f64.to_radians() * (TAU * 0.23 * t).sin())
        + Vector3::new(0.0, 0.0, 1f64.to_radians() * (TAU * 0.17 * t).sin());
    (
        Isometry3::from_parts(Translation3::from(p), UnitQuaternion::from_scaled_axis(phi)),
        v,
    )
}

const H: f64 = 0.005;
const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

fn settings(slots: usize, noisy: bool) -> FusionSettings {
    FusionSettings {
        step: H,
        slots,
        gyro_arw: if noisy {
            0.125f64.to_radians() / 60.0
        } else {
            1e-9
        },
        gyro_bias: if noisy {
            1f64.to_radians() / 3600.0
        } else {
            1e-9
        },
        accel_vrw: if noisy { 0.0198 / 60.0 } else { 1e-9 },
        accel_bias: if noisy { 9.81e-3 } else { 1e-7 },
        bias_time: 60.0,
        gravity: G,
        prior: [1e-3, 1e-4],
    }
}

/// A fix of the truth taken at `t` with the given noise.
struct Fixes {
    rate: f64,
    latency: f64,
    sigma: [f64; 2],
}

/// Runs the fusion along the known trajectory for `duration` s: increments of the
/// truth (plus `imu_noise`'s noise and biases, if any) delivered 2 ms late, and every
/// sensor of `sensors` sampling the truth and delivering `latency` later; `deliver`
/// decides when a fix reaches the filter (its latency, or at once). Returns the RMS and
/// peak position (m) and rotation (rad) error of the present estimate after 10 s, and the
/// final filter.
fn run_fusion(
    duration: f64,
    sensors: &[Fixes],
    imu_noise: Option<u64>,
    delayed: bool,
    stamp_on_arrival: bool,
    stop: f64,
) -> ((f64, f64), (f64, f64), Fusion) {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(imu_noise.unwrap_or(7));
    let mut n = move || -> f64 { StandardNormal.sample(&mut rng) };
    let noisy = imu_noise.is_some();
    let s = settings(80, noisy);
    let (bg, ba) = if noisy {
        (
            Vector3::new(n(), n(), n()) * s.gyro_bias,
            Vector3::new(n(), n(), n()) * s.accel_bias,
        )
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    let (p0, v0) = truth(0.0);
    let mut f = Fusion::new(s, &p0, &v0, 0.0);
    let steps = (duration / H).round() as usize;
    let imu_delay = 1usize; // 2 ms after the period ends: one control period late
    let mut inc: Vec<ImuSample> = Vec::new();
    let mut queue: Vec<(f64, f64, Fix)> = Vec::new(); // (arrival, taken, fix)
    let mut next = vec![0.0; sensors.len()];
    let (mut sp, mut sr, mut pp, mut pr, mut count) = (0.0, 0.0, 0.0f64, 0.0f64, 0usize);
    for k in 0..steps {
        let t = k as f64 * H;
        for (i, sen) in sensors.iter().enumerate() {
            if t + 1e-9 >= next[i] && t < stop {
                next[i] += 1.0 / sen.rate;
                let (pose, _) = truth(t);
                let dp = Vector3::new(n(), n(), n()) * sen.sigma[0];
                let dr = Vector3::new(n(), n(), n()) * sen.sigma[1];
                let meas = Isometry3::from_parts(
                    Translation3::from(pose.translation.vector + dp),
                    pose.rotation * UnitQuaternion::from_scaled_axis(dr),
                );
                let arrival = if delayed { t + sen.latency } else { t };
                queue.push((
                    arrival,
                    t,
                    Fix {
                        pose: meas,
                        sigma_position: sen.sigma[0],
                        sigma_rotation: sen.sigma[1],
                    },
                ));
            }
        }
        queue.retain(|(arrival, taken, fix)| {
            if *arrival <= t + 1e-9 {
                f.fix(if stamp_on_arrival { t } else { *taken }, *fix);
                false
            } else {
                true
            }
        });
        if k >= imu_delay {
            let s = inc[k - imu_delay];
            f.imu(&s);
        }
        f.advance();
        if t >= 10.0 {
            let (pose, _) = truth(t);
            let e = f.predict(t);
            let ep = (e.pose.translation.vector - pose.translation.vector).norm();
            let er = (pose.rotation.inverse() * e.pose.rotation).angle();
            sp += ep * ep;
            sr += er * er;
            pp = pp.max(ep);
            pr = pr.max(er);
            count += 1;
        }
        let (a, va) = truth(t);
        let (b, vb) = truth(t + H);
        let (da, dv) = true_increments(&a, &va, &b, &vb, &G, H);
        let (na, nv) = if noisy {
            (
                Vector3::new(n(), n(), n()) * s.gyro_arw * H.sqrt(),
                Vector3::new(n(), n(), n()) * s.accel_vrw * H.sqrt(),
            )
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        inc.push(ImuSample {
            time: t,
            dt: H,
            delta_angle: da + bg * H + na,
            delta_velocity: dv + ba * H + nv,
        });
    }
    let c = count.max(1) as f64;
    (((sp / c).sqrt(), pp), ((sr / c).sqrt(), pr), f)
}

fn total_stations() -> Fixes {
    Fixes {
        rate: 8.0,
        latency: 0.24,
        sigma: [4e-4, 0.08f64.to_radians()],
    }
}

fn trackers() -> Fixes {
    Fixes {
        rate: 100.0,
        latency: 0.01,
        sigma: [3e-4, 0.009f64.to_radians()],
    }
}

#[test]
fn noise_free_increments_follow_the_trajectory_between_late_fixes() {
    // Exact fixes 240 ms late at 8 Hz and the exact increments: the present estimate
    // follows the truth to the propagation's second-order error.
    let (pos, rot, f) = run_fusion(
        20.0,
        &[Fixes {
            sigma: [1e-6, 1e-8],
            ..total_stations()
        }],
        None,
        true,
        false,
        f64::INFINITY,
    );
    assert_eq!(f.dropped(), 0);
    eprintln!("noise-free: position {pos:?} m, rotation {rot:?} rad");
    assert!(pos.1 < 2e-5, "position error {pos:?} m");
    assert!(rot.1 < 1e-6, "rotation error {rot:?} rad");
}

#[test]
fn late_fixes_out_of_order_give_the_same_estimate_as_fixes_applied_when_taken() {
    // Total stations 240 ms late and trackers 10 ms late arrive out of order; once every
    // fix has arrived the estimate equals that of a filter given each fix at the instant
    // it was taken (the same fixes, the same noisy, biased increments). The sensors stop
    // half a second before the end so that no fix is still in flight.
    let sensors = [total_stations(), trackers()];
    let (_, _, late) = run_fusion(12.0, &sensors, Some(3), true, false, 11.5);
    let (_, _, prompt) = run_fusion(12.0, &sensors, Some(3), false, false, 11.5);
    assert_eq!(late.dropped() + prompt.dropped(), 0);
    let t = late.time();
    assert_eq!(t, prompt.time());
    let (a, b) = (late.predict(t), prompt.predict(t));
    let dp = (a.pose.translation.vector - b.pose.translation.vector).norm();
    let dr = (a.pose.rotation.inverse() * b.pose.rotation).angle();
    let dv = (a.velocity - b.velocity).norm();
    eprintln!("late against prompt: {dp:e} m, {dr:e} rad, {dv:e} m/s");
    assert!(
        dp < 1e-10 && dr < 1e-12 && dv < 1e-10,
        "{dp} m, {dr} rad, {dv} m/s"
    );
    // The same fixes stamped with their arrival time instead: a different estimate.
    let (_, _, wrong) = run_fusion(12.0, &sensors, Some(3), true, true, 11.5);
    let c = wrong.predict(t);
    assert!((c.pose.translation.vector - b.pose.translation.vector).norm() > 1e3 * dp.max(1e-12));
}

#[test]
fn fused_estimate_under_published_noise_is_sub_millimetre_and_consistent() {
    // HG1700-class increments (noise and constant biases), total stations at 8 Hz,
    // 240 ms late, 0.4 mm / 0.08°, trackers at 100 Hz, 10 ms late: the present estimate
    // after 10 s of convergence errs by well under the 4 mm / 0.1° budget, and far less
    // than the same fixes applied when they arrive.
    let sensors = [total_stations(), trackers()];
    let (pos, rot, f) = run_fusion(60.0, &sensors, Some(11), true, false, f64::INFINITY);
    assert_eq!(f.dropped(), 0);
    eprintln!("fused: position {pos:?} m, rotation {rot:?} rad");
    assert!(
        pos.0 < 3e-4 && pos.1 < 1.5e-3,
        "position RMS, peak {pos:?} m"
    );
    assert!(
        rot.0 < 2e-4 && rot.1 < 1e-3,
        "rotation RMS, peak {rot:?} rad"
    );
    let (wpos, wrot, _) = run_fusion(60.0, &sensors, Some(11), true, true, f64::INFINITY);
    eprintln!("stamped on arrival: position {wpos:?} m, rotation {wrot:?} rad");
    assert!(
        wpos.0 > 3.0 * pos.0,
        "stamped on arrival: {wpos:?} against {pos:?}"
    );
    assert!(
        wrot.0 > 1.5 * rot.0,
        "stamped on arrival: {wrot:?} against {rot:?}"
    );
    // The filter's own standard deviation is of the size of its error.
    let (sp, _) = f.sigma();
    let s = (sp.iter().map(|x| x * x).sum::<f64>()).sqrt();
    assert!(
        s > 0.2 * pos.0 && s < 5.0 * pos.0,
        "sigma {s} against RMS error {}",
        pos.0
    );
}

#[test]
fn total_stations_alone_with_the_inertial_unit_bridge_the_quarter_second() {
    let (pos, rot, _) = run_fusion(
        60.0,
        &[total_stations()],
        Some(5),
        true,
        false,
        f64::INFINITY,
    );
    eprintln!("total stations alone: position {pos:?} m, rotation {rot:?} rad");
    assert!(pos.0 < 2e-3, "position RMS, peak {pos:?} m");
    assert!(
        rot.0 < 0.05f64.to_radians(),
        "rotation RMS, peak {rot:?} rad"
    );
}

#[test]
#[ignore = "long: stability analyses of the reference scenario (release)"]
fn probe_stability() {
    use stewart_suspension::stability::analyse;
    let sys = common::system(&common::reference());
    use stewart_suspension::stability::growth_rate;
    for c in [
        ControllerKind::Fused,
        ControllerKind::PdPredict,
        ControllerKind::None,
    ] {
        for hz in [40.0, 120.0] {
            eprintln!("{} {hz}: {:?}", c.name(), growth_rate(&sys, c, 0, hz));
        }
    }
    let _ = analyse;
}

#[test]
#[ignore = "long: stability against time-domain runs (release)"]
fn stability_agrees_with_time_domain_runs() {
    use stewart_suspension::stability::{growth_rate, UNSTABLE_GROWTH_PER_S};
    let sys = common::system(&common::reference());
    // Locked legs: the slowest decay is the lowest suspension mode's, -ζ ω.
    let g = growth_rate(&sys, ControllerKind::None, 0, 120.0).unwrap();
    let (f1, z1) = (sys.modes.frequencies[0], sys.modes.damping[0]);
    let expected = -z1 * std::f64::consts::TAU * f1;
    assert!(
        g < 0.0 && (g - expected).abs() < 0.005,
        "{g} against {expected}"
    );
    // pd-predict under the total stations: unstable, and its run diverges.
    let g = growth_rate(&sys, ControllerKind::PdPredict, 0, 120.0).unwrap();
    assert!(g > UNSTABLE_GROWTH_PER_S, "{g}");
    let opts = RunOptions {
        controller: ControllerKind::PdPredict,
        duration: 600.0,
        seed: 1,
        settle: 0.0,
    };
    assert!(simulate(&sys, &opts, &mut |_| {}).is_err());
    // fused: stable, and its run stays bounded.
    let g = growth_rate(&sys, ControllerKind::Fused, 0, 120.0).unwrap();
    assert!(g < UNSTABLE_GROWTH_PER_S, "{g}");
    let opts = RunOptions {
        controller: ControllerKind::Fused,
        duration: 120.0,
        seed: 1,
        settle: 0.0,
    };
    assert!(
        simulate(&sys, &opts, &mut |_| {})
            .unwrap()
            .summary
            .meets_spec
    );
}

#[test]
#[ignore = "long: the delay margin against time-domain runs in the wind (release)"]
fn the_delay_margin_is_where_time_domain_runs_lose_the_receivers() {
    use stewart_suspension::sim::{simulate_probe, Probe};
    use stewart_suspension::stability::{analyse, growth_rate, UNSTABLE_GROWTH_PER_S};
    let sys = common::system(&common::reference());
    let h = 1.0 / sys.scenario.control.rate_hz;
    let s = analyse(&sys, ControllerKind::Fused, true).unwrap();
    let margin = (s.delay_margin_s.unwrap() / h).round() as usize;
    let past = (s.unstable_delay_s.unwrap() / h).round() as usize;
    assert_eq!(past, margin + 1);
    // Whole runs in the wind with the sensors' noise, the actuation delayed by the margin
    // and by one period more.
    let run = |delay: usize| {
        let opts = RunOptions {
            controller: ControllerKind::Fused,
            duration: 120.0,
            seed: 1,
            settle: 0.0,
        };
        let probe = Probe {
            quiet: false,
            perturbation: 0.0,
            actuation_delay: delay,
        };
        simulate_probe(&sys, &opts, &probe, &mut |_| {}, &mut |_, _| true)
    };
    let at = run(margin).expect("at the margin the run stays bounded");
    assert!(at.summary.meets_spec, "{:?}", at.summary.platform);
    let g = growth_rate(&sys, ControllerKind::Fused, past, 40.0).unwrap();
    assert!(g > UNSTABLE_GROWTH_PER_S, "{g}");
    match run(past) {
        Ok(r) => assert!(
            !r.summary.meets_spec,
            "one period past the margin the receivers stayed within the spec: {:?}",
            r.summary.platform
        ),
        Err(e) => assert!(e.to_string().contains("divergence bound"), "{e}"),
    }
    // Further past it the run diverges.
    let e = run(past + 3).unwrap_err();
    assert!(e.to_string().contains("divergence bound"), "{e}");
}
