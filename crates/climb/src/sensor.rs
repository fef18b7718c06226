//! Ultrasonic rangers modelled as real ones: a narrow cone of rays cast against the true
//! surface, the first echo kept, Gaussian noise, quantization, a blind zone, a maximum
//! range and lost echoes.

use crate::robot::Rangers;
use crate::structure::Structure;
use nalgebra::{Isometry3, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Why a ranger returned no echo.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LostEcho {
    /// The echo was lost (absorbed, scattered away): a random dropout.
    Dropout,
    /// Nothing within the maximum range.
    OutOfRange,
    /// The surface is inside the blind zone.
    Blind,
}

/// One ranger reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Echo {
    /// A range, m (noisy and quantized).
    Range(f64),
    /// No echo.
    Lost(LostEcho),
}

impl Echo {
    /// The range, if there was an echo.
    pub fn range(&self) -> Option<f64> {
        match self {
            Echo::Range(d) => Some(*d),
            Echo::Lost(_) => None,
        }
    }
}

/// Number of rays on the rim of a beam cone (plus the central ray).
const CONE_RAYS: usize = 6;

/// Position of ranger `k` and its unit look direction, in the ring's frame.
pub fn ranger_in_ring(r: &Rangers, k: usize) -> (Vector3<f64>, Vector3<f64>) {
    let a = r.azimuths_deg[k].to_radians();
    let u = Vector3::new(a.cos(), a.sin(), 0.0);
    (u * r.mount_radius, -u)
}

/// Exact distance from ranger `k` of a ring at world pose `ring` to the first surface point
/// inside its beam cone (no noise, no range limits beyond `reach`), if any.
///
/// `hint` is a centreline parameter near the ring (for the surface queries).
pub fn true_range(
    s: &Structure,
    ring: &Isometry3<f64>,
    r: &Rangers,
    k: usize,
    reach: f64,
    hint: f64,
) -> Option<f64> {
    let (o, d) = ranger_in_ring(r, k);
    let origin = ring * nalgebra::Point3::from(o);
    let dir = ring.rotation * d;
    let mut best = s.ray_cast(&origin.coords, &dir, reach, hint);
    let half = r.beam_half_angle_deg.to_radians();
    if half > 0.0 {
        let e1 = ring.rotation * Vector3::z();
        let e2 = dir.cross(&e1);
        let (sa, ca) = half.sin_cos();
        for j in 0..CONE_RAYS {
            let phi = std::f64::consts::TAU * j as f64 / CONE_RAYS as f64;
            let ray = dir * ca + (e1 * phi.cos() + e2 * phi.sin()) * sa;
            if let Some(t) = s.ray_cast(&origin.coords, &ray, best.unwrap_or(reach), hint) {
                best = Some(best.map_or(t, |b: f64| b.min(t)));
            }
        }
    }
    best
}

/// A reading of ranger `k`: the true range with Gaussian noise, rounded to the resolution,
/// then checked against the blind zone and the maximum range; lost at random with the
/// dropout probability ([`reading`]).
pub fn measure(
    s: &Structure,
    ring: &Isometry3<f64>,
    r: &Rangers,
    k: usize,
    hint: f64,
    rng: &mut ChaCha8Rng,
) -> Echo {
    let d = true_range(s, ring, r, k, r.max_range * 1.5 + 0.1, hint);
    reading(d, r, r.max_range, rng)
}

/// What a ranger of `r` reads of the true range `d` (`None`: no surface in its beam): lost
/// at random with the dropout probability, else `d` with Gaussian noise rounded to the
/// resolution, lost in the blind zone and beyond `max_range`. The two random numbers are
/// drawn first, whatever the geometry, so that the noise sequence does not depend on it.
pub fn reading(d: Option<f64>, r: &Rangers, max_range: f64, rng: &mut ChaCha8Rng) -> Echo {
    let dropout = rng.random::<f64>() < r.lost_echo_probability;
    let noise: f64 = StandardNormal.sample(rng);
    if dropout {
        return Echo::Lost(LostEcho::Dropout);
    }
    let Some(d) = d else {
        return Echo::Lost(LostEcho::OutOfRange);
    };
    let mut m = d + r.noise_sigma * noise;
    if r.resolution > 0.0 {
        m = (m / r.resolution).round() * r.resolution;
    }
    if m < r.min_range {
        Echo::Lost(LostEcho::Blind)
    } else if m > max_range {
        Echo::Lost(LostEcho::OutOfRange)
    } else {
        Echo::Range(m)
    }
}

/// The three readings of a ring.
pub fn measure_ring(
    s: &Structure,
    ring: &Isometry3<f64>,
    r: &Rangers,
    hint: f64,
    rng: &mut ChaCha8Rng,
) -> [Echo; 3] {
    std::array::from_fn(|k| measure(s, ring, r, k, hint, rng))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;
    use nalgebra::{Translation3, UnitQuaternion};
    use rand::SeedableRng;

    #[test]
    fn centred_ring_on_a_pipe_reads_mount_radius_minus_pipe_radius() {
        let s = Structure::straight(5.0, 0.2).unwrap();
        let mut r = Robot::builtin().rangers;
        let ring =
            Isometry3::from_parts(Translation3::new(0.0, 0.0, 2.0), UnitQuaternion::identity());
        for k in 0..3 {
            assert!((true_range(&s, &ring, &r, k, 1.0, 2.0).unwrap() - 0.16).abs() < 1e-10);
        }
        // Off-centre by 2 cm towards +y: ranger 0 (at 90°) moved 2 cm away from the pipe.
        let off = Isometry3::from_parts(
            Translation3::new(0.0, 0.02, 2.0),
            UnitQuaternion::identity(),
        );
        assert!((true_range(&s, &off, &r, 0, 1.0, 2.0).unwrap() - 0.18).abs() < 1e-10);
        // A quantized noise-free reading is a multiple of the resolution.
        r.noise_sigma = 0.0;
        r.lost_echo_probability = 0.0;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let e = measure(&s, &off, &r, 1, 2.0, &mut rng).range().unwrap();
        assert!((e / 0.001 - (e / 0.001).round()).abs() < 1e-9);
        // Blind zone and maximum range.
        let fat = Structure::straight(5.0, 0.34).unwrap();
        assert_eq!(
            measure(&fat, &ring, &r, 0, 2.0, &mut rng),
            Echo::Lost(LostEcho::Blind)
        );
        let thin = Structure::straight(5.0, 0.01).unwrap();
        r.max_range = 0.2;
        assert_eq!(
            measure(&thin, &ring, &r, 0, 2.0, &mut rng),
            Echo::Lost(LostEcho::OutOfRange)
        );
    }

    #[test]
    fn cone_returns_the_perpendicular_echo_of_a_tilted_ring() {
        // Ring tilted by 5° about x: ranger 0 (at +y) looks down-slanted at the pipe. A single
        // ray meets it at 0.36 − 0.2 / cos 5°; the 7.5° cone contains the perpendicular,
        // whose echo (the distance from the transducer to the surface) comes first.
        let s = Structure::straight(5.0, 0.2).unwrap();
        let mut r = Robot::builtin().rangers;
        let tilt = UnitQuaternion::from_euler_angles(5f64.to_radians(), 0.0, 0.0);
        let ring = Isometry3::from_parts(Translation3::new(0.0, 0.0, 2.0), tilt);
        let (o, _) = ranger_in_ring(&r, 0);
        let origin = ring * nalgebra::Point3::from(o);
        let perpendicular = origin.coords.xy().norm() - 0.2;
        let cone = true_range(&s, &ring, &r, 0, 1.0, 2.0).unwrap();
        // The 6-ray rim samples the cone: within a few tenths of a millimetre of the
        // perpendicular distance, never below it.
        assert!(
            cone >= perpendicular - 1e-9 && cone - perpendicular < 5e-4,
            "{cone} vs {perpendicular}"
        );
        r.beam_half_angle_deg = 0.0;
        let ray = true_range(&s, &ring, &r, 0, 1.0, 2.0).unwrap();
        assert!(
            (ray - (0.36 - 0.2 / 5f64.to_radians().cos())).abs() < 1e-9,
            "{ray}"
        );
    }
}
