//! Wind: a mean speed plus turbulence drawn from a standard spectrum, as a uniform field.
//!
//! The turbulence is synthesized by the spectral representation method: each component is
//! a sum of `N` cosines of frequencies `n_k` (one per band `Δn = n_max / N`, jittered inside
//! its band so that the signal does not repeat), amplitudes `√(2 S(n_k) Δn)` and random
//! phases from a seeded generator, scaled so that the band-limited variance equals `σ²`
//! exactly. The along-wind standard deviation is `σ_u = I·U` (turbulence intensity `I`),
//! the lateral and vertical ones `σ_v = r_v σ_u`, `σ_w = r_w σ_u`, all with the same
//! spectral shape.

use nalgebra::Vector3;
use rand::Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The turbulence spectrum's shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Spectrum {
    /// Kaimal (IEC 61400-1 form): `S(n) = 4σ²(L/U) / (1 + 6nL/U)^(5/3)`.
    Kaimal,
    /// Davenport: `n S(n) = (2/3) σ² x² / (1 + x²)^(4/3)`, `x = 1200 n / U`.
    Davenport,
}

/// One-sided power spectral density of the along-wind turbulence, (m/s)²/Hz.
///
/// Both shapes integrate to `σ²` over `0 < n < ∞`:
///
/// ```
/// use stewart_suspension::wind::{spectral_density, Spectrum};
/// for s in [Spectrum::Kaimal, Spectrum::Davenport] {
///     // ∫ S dn by the midpoint rule on a log grid
///     let (mut sum, mut n) = (0.0, 1e-7_f64);
///     while n < 1e3 {
///         let dn = n * 1e-3;
///         sum += spectral_density(s, n + 0.5 * dn, 10.0, 1.5, 340.2) * dn;
///         n += dn;
///     }
///     assert!((sum / (1.5 * 1.5) - 1.0).abs() < 1e-2, "{s:?}: {sum}");
/// }
/// ```
pub fn spectral_density(
    spectrum: Spectrum,
    n: f64,
    mean_speed: f64,
    sigma: f64,
    length_scale: f64,
) -> f64 {
    match spectrum {
        Spectrum::Kaimal => {
            let a = length_scale / mean_speed;
            4.0 * sigma * sigma * a / (1.0 + 6.0 * n * a).powf(5.0 / 3.0)
        }
        Spectrum::Davenport => {
            let x = 1200.0 * n / mean_speed;
            (2.0 / 3.0) * sigma * sigma * x * x / (1.0 + x * x).powf(4.0 / 3.0) / n
        }
    }
}

/// What generates the wind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindParams {
    /// Mean speed at the cabin, m/s.
    pub mean_speed: f64,
    /// Direction the wind blows towards, degrees from +x towards +y.
    pub direction_deg: f64,
    /// Spectrum shape.
    pub spectrum: Spectrum,
    /// Turbulence intensity `σ_u / U`.
    pub turbulence_intensity: f64,
    /// Kaimal length scale `L`, m (unused by Davenport).
    pub length_scale: f64,
    /// `σ_v / σ_u`.
    pub lateral_ratio: f64,
    /// `σ_w / σ_u`.
    pub vertical_ratio: f64,
    /// Number of harmonics per component.
    pub harmonics: usize,
    /// Highest frequency synthesized, Hz.
    pub max_frequency: f64,
    /// Spacing of the stored samples (linearly interpolated between), s.
    pub sample_interval: f64,
}

/// A precomputed wind history: velocity samples on a regular grid.
#[derive(Clone, Debug)]
pub struct WindField {
    mean: Vector3<f64>,
    samples: Vec<Vector3<f64>>,
    dt: f64,
}

impl WindField {
    /// Still air.
    pub fn calm() -> Self {
        WindField {
            mean: Vector3::zeros(),
            samples: vec![Vector3::zeros()],
            dt: 1.0,
        }
    }

    /// Synthesizes `duration` seconds of wind from `seed`.
    pub fn generate(p: &WindParams, duration: f64, seed: u64) -> Self {
        let dir = p.direction_deg.to_radians();
        let eu = Vector3::new(dir.cos(), dir.sin(), 0.0);
        let ev = Vector3::new(-dir.sin(), dir.cos(), 0.0);
        let ew = Vector3::z();
        let mean = eu * p.mean_speed;
        let count = (duration / p.sample_interval).ceil() as usize + 2;
        let mut samples = vec![mean; count];
        let sigma_u = p.turbulence_intensity * p.mean_speed;
        if sigma_u > 0.0 && p.harmonics > 0 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let ratios = [1.0, p.lateral_ratio, p.vertical_ratio];
            let axes = [eu, ev, ew];
            let dn = p.max_frequency / p.harmonics as f64;
            for (ratio, axis) in ratios.iter().zip(axes.iter()) {
                let sigma = sigma_u * ratio;
                let series = synthesize(p, sigma, dn, count, &mut rng);
                for (s, u) in samples.iter_mut().zip(series.iter()) {
                    *s += axis * *u;
                }
            }
        }
        WindField {
            mean,
            samples,
            dt: p.sample_interval,
        }
    }

    /// The mean wind vector, m/s.
    pub fn mean(&self) -> Vector3<f64> {
        self.mean
    }

    /// Wind velocity at time `t` (linear interpolation; held beyond the ends), m/s.
    #[inline]
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        let last = self.samples.len() - 1;
        let x = (t / self.dt).max(0.0);
        let k = x.floor();
        let i = k as usize;
        if i >= last {
            return self.samples[last];
        }
        let f = x - k;
        self.samples[i] * (1.0 - f) + self.samples[i + 1] * f
    }
}

/// One turbulence component on the sample grid, with standard deviation `sigma`.
fn synthesize(p: &WindParams, sigma: f64, dn: f64, count: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let mut amp = Vec::with_capacity(p.harmonics);
    let mut phasor = Vec::with_capacity(p.harmonics);
    let mut step = Vec::with_capacity(p.harmonics);
    for k in 0..p.harmonics {
        let n = (k as f64 + rng.random::<f64>()) * dn;
        let s = spectral_density(p.spectrum, n, p.mean_speed, sigma, p.length_scale);
        amp.push((2.0 * s * dn).sqrt());
        let phase = 2.0 * PI * rng.random::<f64>();
        phasor.push((phase.cos(), phase.sin()));
        let w = 2.0 * PI * n * p.sample_interval;
        step.push((w.cos(), w.sin()));
    }
    let variance: f64 = amp.iter().map(|a| 0.5 * a * a).sum();
    let scale = if variance > 0.0 {
        sigma / variance.sqrt()
    } else {
        0.0
    };
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let mut sum = 0.0;
        for k in 0..p.harmonics {
            let (c, s) = phasor[k];
            sum += amp[k] * c;
            let (dc, ds) = step[k];
            phasor[k] = (c * dc - s * ds, c * ds + s * dc);
        }
        out.push(sum * scale);
    }
    out
}

/// Aerodynamic drag of a body: quadratic in the relative air velocity, per body axis.
///
/// `F_b = ½ ρ |v_rel| diag(C_d A) A(p)ᵀ v_rel`, applied at the centre of pressure `c'`
/// (body frame) with `v_rel = wind − Ṗ_c`; the relative velocity makes the drag damp the
/// body's motion as well as drive it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    /// Drag areas `C_d A` along the body axes, m².
    pub area: Vector3<f64>,
    /// Centre of pressure in the body frame, m.
    pub center: Vector3<f64>,
    /// Air density, kg/m³.
    pub density: f64,
}

impl Drag {
    /// Global force at the centre of pressure and its power on the body.
    #[inline]
    pub fn force(&self, body: &crate::body::Snapshot, wind: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let vc = body.point_velocity(&self.center);
        let rel = wind - vc;
        let rel_b = body.a.transpose() * rel;
        let fb = rel_b.component_mul(&self.area) * (0.5 * self.density * rel.norm());
        let f = body.a * fb;
        (f, f.dot(&vc))
    }
}
