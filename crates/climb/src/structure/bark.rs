//! Surface roughness (palm bark): a sum of plane waves in space.
//!
//! `h(p) = Σ a_k sin(k_k · p + φ_k)` is added to the tube radius. Built from plane waves it
//! needs no surface frame, is smooth (so the rangers' rays meet it cleanly) and bounded by
//! `Σ |a_k|`, which makes clearance guarantees easy to state.

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Number of plane waves in a bark texture.
pub const BARK_WAVES: usize = 8;

/// A roughness texture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bark {
    waves: [(Vector3<f64>, f64, f64); BARK_WAVES],
}

impl Bark {
    /// A smooth surface (no roughness).
    pub fn smooth() -> Bark {
        Bark {
            waves: [(Vector3::zeros(), 0.0, 0.0); BARK_WAVES],
        }
    }

    /// A random texture of RMS height `rms` (m) with wavelengths drawn in
    /// `[wavelength_min, wavelength_max]` (m) and random directions and phases.
    pub fn random(
        rms: f64,
        wavelength_min: f64,
        wavelength_max: f64,
        rng: &mut ChaCha8Rng,
    ) -> Bark {
        // Each of N unit-amplitude sines has mean square 1/2: a = rms √(2/N).
        let amplitude = rms * (2.0 / BARK_WAVES as f64).sqrt();
        let mut waves = [(Vector3::zeros(), 0.0, 0.0); BARK_WAVES];
        for w in &mut waves {
            let dir = loop {
                let v = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                let n = v.norm();
                if n > 0.1 && n <= 1.0 {
                    break v / n;
                }
            };
            let lambda = if wavelength_max > wavelength_min {
                rng.random_range(wavelength_min..wavelength_max)
            } else {
                wavelength_min
            };
            let phase = rng.random_range(0.0..std::f64::consts::TAU);
            *w = (dir * (std::f64::consts::TAU / lambda), phase, amplitude);
        }
        Bark { waves }
    }

    /// Height of the bark at point `p`, m (added to the radius).
    #[inline]
    pub fn height(&self, p: &Vector3<f64>) -> f64 {
        self.waves
            .iter()
            .map(|(k, phase, a)| a * (k.dot(p) + phase).sin())
            .sum()
    }

    /// Upper bound of `|height|`, m.
    pub fn bound(&self) -> f64 {
        self.waves.iter().map(|w| w.2.abs()).sum()
    }

    /// Upper bound of the height's gradient norm (its Lipschitz constant), m/m.
    pub fn slope_bound(&self) -> f64 {
        self.waves.iter().map(|w| w.2.abs() * w.0.norm()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn rms_matches_the_request() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let b = Bark::random(0.003, 0.05, 0.15, &mut rng);
        // Average over many points spread over several wavelengths.
        let mut sum2 = 0.0;
        let n = 200_000;
        for i in 0..n {
            let t = i as f64;
            let p = Vector3::new(
                (t * 0.618).sin() * 3.1,
                (t * 0.377).cos() * 2.9,
                t * 7.3e-5 * 50.0,
            );
            sum2 += b.height(&p).powi(2);
        }
        let rms = (sum2 / n as f64).sqrt();
        assert!((rms - 0.003).abs() < 0.0003, "rms {rms}");
        assert!(
            b.bound() >= 0.003 && b.bound() <= 0.003 * (2.0 * BARK_WAVES as f64).sqrt() + 1e-12
        );
        assert_eq!(Bark::smooth().height(&Vector3::new(1.0, 2.0, 3.0)), 0.0);
    }
}
