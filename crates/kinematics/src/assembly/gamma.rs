//! The seeded random constants `γ` of the homotopy.
//!
//! `γ` is a point of the unit circle drawn from a SplitMix64 stream (Steele, Lea & Flood
//! 2014) keyed by the seed and the attempt number, away from `−1`, where the parameter
//! path of [`super::path::ParameterPath`] would pass through infinity.

use num_complex::Complex64;

fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The `γ` of attempt `attempt` for `seed`: on the unit circle, with `|γ + 1| ≥ 0.5`.
///
/// ```
/// use stewart_kinematics::assembly::gamma;
/// let g = gamma(7, 0);
/// assert!((g.norm() - 1.0).abs() < 1e-15 && (g + 1.0).norm() >= 0.5);
/// assert_eq!(g, gamma(7, 0));
/// assert_ne!(g, gamma(7, 1));
/// ```
pub fn gamma(seed: u64, attempt: usize) -> Complex64 {
    let mut state = seed ^ (attempt as u64).wrapping_mul(0xD1B5_4A32_D192_ED03);
    loop {
        let unit = (splitmix64(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
        let g = Complex64::from_polar(1.0, std::f64::consts::TAU * unit);
        if (g + 1.0).norm() >= 0.5 {
            return g;
        }
    }
}
