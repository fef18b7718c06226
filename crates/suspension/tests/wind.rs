//! The synthesized wind: its mean and variance, its spectrum, and its seed.

use stewart_suspension::spectrum::welch;
use stewart_suspension::wind::{spectral_density, Spectrum, WindField, WindParams};

fn params(spectrum: Spectrum) -> WindParams {
    WindParams {
        mean_speed: 12.0,
        direction_deg: 30.0,
        spectrum,
        turbulence_intensity: 0.15,
        length_scale: 340.2,
        lateral_ratio: 0.8,
        vertical_ratio: 0.5,
        harmonics: 1024,
        max_frequency: 2.0,
        sample_interval: 0.125,
    }
}

#[test]
fn turbulence_has_the_requested_mean_deviation_and_spectrum() {
    for spectrum in [Spectrum::Kaimal, Spectrum::Davenport] {
        let p = params(spectrum);
        let duration = 10_000.0;
        let w = WindField::generate(&p, duration, 42);
        let n = (duration / p.sample_interval) as usize;
        let dir = p.direction_deg.to_radians();
        let along: Vec<f64> = (0..n)
            .map(|k| {
                let v = w.velocity(k as f64 * p.sample_interval);
                v.x * dir.cos() + v.y * dir.sin()
            })
            .collect();
        let mean = along.iter().sum::<f64>() / n as f64;
        let var = along.iter().map(|u| (u - mean) * (u - mean)).sum::<f64>() / n as f64;
        let sigma = p.turbulence_intensity * p.mean_speed;
        assert!(
            (mean - p.mean_speed).abs() < 0.05 * sigma,
            "{spectrum:?} mean {mean}"
        );
        assert!(
            (var.sqrt() / sigma - 1.0).abs() < 0.05,
            "{spectrum:?} sigma {} vs {sigma}",
            var.sqrt()
        );
        // Power in frequency bands follows the target shape (scaled to the band's variance).
        let band: f64 = (1..200_000)
            .map(|k| spectral_density(spectrum, k as f64 * 1e-5, 12.0, sigma, 340.2) * 1e-5)
            .sum();
        let scale = sigma * sigma / band;
        let (f, psd) = welch(&along, 1.0 / p.sample_interval, 8192, 1.0);
        let df = f[1] - f[0];
        for (lo, hi) in [(0.01, 0.03), (0.03, 0.1), (0.1, 0.3), (0.3, 1.0)] {
            let got: f64 = f
                .iter()
                .zip(psd.iter())
                .filter(|(f, _)| **f > lo && **f <= hi)
                .map(|(_, p)| p * df)
                .sum();
            let steps = 10_000;
            let dn = (hi - lo) / steps as f64;
            let want: f64 = (0..steps)
                .map(|k| {
                    spectral_density(spectrum, lo + (k as f64 + 0.5) * dn, 12.0, sigma, 340.2) * dn
                })
                .sum::<f64>()
                * scale;
            assert!(
                (got / want - 1.0).abs() < 0.15,
                "{spectrum:?} {lo}-{hi} Hz: {got} vs {want}"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_wind() {
    let p = params(Spectrum::Kaimal);
    let a = WindField::generate(&p, 100.0, 9);
    let b = WindField::generate(&p, 100.0, 9);
    let c = WindField::generate(&p, 100.0, 10);
    assert_eq!(a.velocity(37.3), b.velocity(37.3));
    assert!((a.velocity(37.3) - c.velocity(37.3)).norm() > 1e-6);
}
