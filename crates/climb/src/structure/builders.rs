//! Ready-made structures: straight pipe, elbow, helix, palm trunk (and a random palm
//! generator), and the contract's `polyline` form.

use super::{Bark, Centerline, CubicSpline, Narrowing, RadiusProfile, Structure};
use crate::error::ClimbError;
use crate::params::*;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

impl Structure {
    /// A straight vertical pipe of the given length and radius (m).
    ///
    /// ```
    /// use stewart_climb::structure::Structure;
    /// let pipe = Structure::straight(15.0, 0.2).unwrap();
    /// assert_eq!(pipe.length(), 15.0);
    /// ```
    pub fn straight(length: f64, radius: f64) -> Result<Structure, ClimbError> {
        STRUCTURE_LENGTH.check(length)?;
        STRUCTURE_RADIUS.check(radius)?;
        Structure::new(
            Centerline::Straight { length },
            RadiusProfile::Constant(radius),
            Bark::smooth(),
        )
    }

    /// A bent pipe: `lead_in` m straight up, an arc of `bend_radius` m through `angle_deg`
    /// degrees (bending towards `+x`), then `lead_out` m straight.
    pub fn elbow(
        lead_in: f64,
        bend_radius: f64,
        angle_deg: f64,
        lead_out: f64,
        radius: f64,
    ) -> Result<Structure, ClimbError> {
        STRUCTURE_LEAD.check_as("structure.lead_in", lead_in)?;
        STRUCTURE_BEND_RADIUS.check(bend_radius)?;
        STRUCTURE_ANGLE_DEG.check(angle_deg)?;
        STRUCTURE_LEAD.check_as("structure.lead_out", lead_out)?;
        STRUCTURE_RADIUS.check(radius)?;
        let c = Centerline::Elbow {
            lead_in,
            bend_radius,
            angle: angle_deg.to_radians(),
            lead_out,
        };
        Structure::new(c, RadiusProfile::Constant(radius), Bark::smooth())
    }

    /// A helical pipe around the vertical axis: helix radius, rise per turn and arc length (m).
    ///
    /// The coils must not touch: the pitch must exceed the tube diameter.
    pub fn helix(
        helix_radius: f64,
        pitch: f64,
        length: f64,
        radius: f64,
    ) -> Result<Structure, ClimbError> {
        STRUCTURE_HELIX_RADIUS.check(helix_radius)?;
        STRUCTURE_PITCH.check(pitch)?;
        STRUCTURE_LENGTH.check(length)?;
        STRUCTURE_RADIUS.check(radius)?;
        if pitch <= 2.0 * radius {
            return Err(ClimbError::param(
                "structure.pitch",
                pitch,
                "must exceed the tube diameter",
            ));
        }
        let c = Centerline::Helix {
            radius: helix_radius,
            pitch,
            length,
        };
        Structure::new(c, RadiusProfile::Constant(radius), Bark::smooth())
    }

    /// The contract's `polyline` structure: a tube around the natural cubic spline through
    /// `points` (at least 2, in climbing order), with one radius or one per point, and an
    /// optional bark roughness (RMS m, with its random seed).
    pub fn polyline(
        points: &[Vector3<f64>],
        radii: &[f64],
        roughness_rms: f64,
        seed: u64,
    ) -> Result<Structure, ClimbError> {
        if points.len() < 2 {
            return Err(ClimbError::invalid(
                "structure.centerline",
                "needs at least 2 points",
            ));
        }
        for (k, p) in points.iter().enumerate() {
            for (c, name) in p.iter().zip(["x", "y", "z"]) {
                STRUCTURE_COORDINATE.check_as(&format!("structure.centerline[{k}].{name}"), *c)?;
            }
        }
        for w in points.windows(2).enumerate() {
            if (w.1[1] - w.1[0]).norm() < 1e-6 {
                return Err(ClimbError::invalid(
                    format!("structure.centerline[{}]", w.0 + 1),
                    "repeats the previous point",
                ));
            }
        }
        let spline = CubicSpline::through(points).ok_or_else(|| {
            ClimbError::invalid(
                "structure.centerline",
                "cannot build a spline through the points",
            )
        })?;
        let radius = match radii {
            [r] => RadiusProfile::Constant(STRUCTURE_RADIUS.check(*r)?),
            rs if rs.len() == points.len() => {
                for (k, r) in rs.iter().enumerate() {
                    STRUCTURE_RADIUS.check_as(&format!("structure.radii[{k}]"), *r)?;
                }
                RadiusProfile::from_knots(spline.knots(), rs).ok_or_else(|| {
                    ClimbError::invalid("structure.radii", "cannot interpolate the radii")
                })?
            }
            rs => {
                return Err(ClimbError::invalid(
                    "structure.radii",
                    format!(
                        "has {} values for {} centerline points",
                        rs.len(),
                        points.len()
                    ),
                ))
            }
        };
        let bark = bark_from(roughness_rms, seed)?;
        Structure::new(Centerline::Spline(spline), radius, bark)
    }

    /// A palm trunk from its parameters (see [`PalmParams`]).
    ///
    /// ```
    /// use stewart_climb::structure::{PalmParams, Structure};
    /// let palm = Structure::palm(&PalmParams::default()).unwrap();
    /// assert!(palm.length() > 15.0 && palm.length() < 15.5);
    /// assert!(palm.min_bend_radius() >= 4.0);
    /// ```
    pub fn palm(p: &PalmParams) -> Result<Structure, ClimbError> {
        p.validate()?;
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        let lean = p.lean_deg.to_radians();
        let az = p.lean_azimuth_deg.to_radians();
        let axis = Vector3::new(lean.sin() * az.cos(), lean.sin() * az.sin(), lean.cos());
        // Two directions across the lean axis for the sweep.
        let e1 = Vector3::new(-az.sin(), az.cos(), 0.0);
        let e2 = axis.cross(&e1);
        let phase1 = rng.random_range(0.0..std::f64::consts::TAU);
        let phase2 = rng.random_range(0.0..std::f64::consts::TAU);
        let ratio = rng.random_range(0.3..0.7);
        let k = std::f64::consts::TAU / p.sweep_wavelength;
        // Offsets are measured from the foot so the trunk starts at the origin.
        let build = |amp: f64| -> Option<CubicSpline> {
            let n = (p.height / 0.25).ceil() as usize;
            let pts: Vec<Vector3<f64>> = (0..=n)
                .map(|i| {
                    let h = p.height * i as f64 / n as f64;
                    let o1 = amp * ((k * h + phase1).sin() - phase1.sin());
                    let o2 = amp * ratio * ((0.77 * k * h + phase2).sin() - phase2.sin());
                    axis * h + e1 * o1 + e2 * o2
                })
                .collect();
            CubicSpline::through(&pts)
        };
        // Keep the bend radius at or above the requested minimum: the sum of the two sway
        // waves can bend tighter than either alone, so measure and scale the amplitude.
        let mut amp = p.sweep_amplitude;
        let mut spline = build(amp)
            .ok_or_else(|| ClimbError::invalid("structure", "degenerate palm centreline"))?;
        for _ in 0..60 {
            let bend = Centerline::Spline(spline.clone()).min_bend_radius(0.05);
            if bend >= p.min_bend_radius {
                break;
            }
            amp *= 0.95 * (bend / p.min_bend_radius).max(0.5);
            spline = build(amp)
                .ok_or_else(|| ClimbError::invalid("structure", "degenerate palm centreline"))?;
        }
        let slots = p.narrowings.max(1) as f64;
        let narrowings = (0..p.narrowings)
            .map(|i| {
                let slot = (p.height - 2.0) / slots;
                Narrowing {
                    center: 1.0 + slot * (i as f64 + rng.random_range(0.25..0.75)),
                    depth: rng.random_range(-1.0..1.0) * p.narrowing_depth,
                    width: rng.random_range(0.25..0.5) * slot.min(2.0),
                }
            })
            .collect();
        let radius = RadiusProfile::Palm {
            base: p.diameter / 2.0,
            taper_per_m: p.taper * p.diameter / 2.0 / p.height,
            narrowings,
        };
        let bark = Bark::random(p.roughness_rms, 0.05, 0.15, &mut rng);
        Structure::new(Centerline::Spline(spline), radius, bark)
    }
}

fn bark_from(rms: f64, seed: u64) -> Result<Bark, ClimbError> {
    STRUCTURE_ROUGHNESS_RMS.check(rms)?;
    if rms == 0.0 {
        return Ok(Bark::smooth());
    }
    Ok(Bark::random(
        rms,
        0.05,
        0.15,
        &mut ChaCha8Rng::seed_from_u64(seed),
    ))
}

/// The shape of a palm trunk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmParams {
    /// Trunk height along its lean axis, m.
    pub height: f64,
    /// Diameter at the foot, m.
    pub diameter: f64,
    /// Relative loss of radius from foot to top (0 = constant).
    pub taper: f64,
    /// Lean of the trunk from vertical, degrees.
    pub lean_deg: f64,
    /// Direction of the lean (azimuth from `+x`), degrees.
    pub lean_azimuth_deg: f64,
    /// Amplitude of the gentle sway of the trunk across its lean axis, m.
    pub sweep_amplitude: f64,
    /// Wavelength of that sway along the trunk, m.
    pub sweep_wavelength: f64,
    /// Smallest bend radius allowed; the sway is scaled down until the centreline keeps it, m.
    pub min_bend_radius: f64,
    /// Number of local narrowings or swellings.
    pub narrowings: usize,
    /// Largest relative radius change of a narrowing (0.10 = ±10 %).
    pub narrowing_depth: f64,
    /// RMS bark roughness, m.
    pub roughness_rms: f64,
    /// Seed of the random features (sway phases, narrowings, bark).
    pub seed: u64,
}

impl Default for PalmParams {
    /// The default palm of `stewart climb`: a 15 m date palm leaning 12°, swaying gently
    /// (bend radius ≥ 4 m), 0.40 m across with ±10 % narrowings and 2 mm RMS bark.
    fn default() -> Self {
        PalmParams {
            height: 15.0,
            diameter: 0.40,
            taper: 0.0,
            lean_deg: 12.0,
            lean_azimuth_deg: 30.0,
            sweep_amplitude: 0.35,
            sweep_wavelength: 9.0,
            min_bend_radius: 4.0,
            narrowings: 4,
            narrowing_depth: 0.10,
            roughness_rms: 0.002,
            seed: 1,
        }
    }
}

impl PalmParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ClimbError> {
        PALM_HEIGHT.check(self.height)?;
        PALM_DIAMETER.check(self.diameter)?;
        PALM_TAPER.check(self.taper)?;
        PALM_LEAN_DEG.check(self.lean_deg)?;
        PALM_LEAN_AZIMUTH_DEG.check(self.lean_azimuth_deg)?;
        PALM_SWEEP_AMPLITUDE.check(self.sweep_amplitude)?;
        PALM_SWEEP_WAVELENGTH.check(self.sweep_wavelength)?;
        PALM_MIN_BEND_RADIUS.check(self.min_bend_radius)?;
        if self.min_bend_radius <= self.diameter {
            return Err(ClimbError::param(
                "structure.min_bend_radius",
                self.min_bend_radius,
                "must exceed the trunk diameter",
            ));
        }
        if self.narrowings > 1000 {
            return Err(ClimbError::param(
                "structure.narrowings",
                self.narrowings as f64,
                "must be <= 1000",
            ));
        }
        PALM_NARROWING_DEPTH.check(self.narrowing_depth)?;
        STRUCTURE_ROUGHNESS_RMS.check(self.roughness_rms)?;
        Ok(())
    }

    /// A random palm drawn uniformly from `ranges`, reproducible from `seed`.
    pub fn random(ranges: &PalmRanges, seed: u64) -> PalmParams {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9E37_79B9_7F4A_7C15);
        let mut pick = |(lo, hi): (f64, f64)| {
            if hi > lo {
                rng.random_range(lo..=hi)
            } else {
                lo
            }
        };
        let height = pick(ranges.height);
        let diameter = pick(ranges.diameter);
        let lean_deg = pick(ranges.lean_deg);
        let lean_azimuth_deg = pick((0.0, 360.0));
        let sweep_wavelength = pick(ranges.sweep_wavelength);
        let min_bend_radius = pick(ranges.min_bend_radius);
        // Sway amplitude of a sine of this wavelength with exactly that bend radius: λ²/(4π² ρ).
        let sweep_amplitude =
            sweep_wavelength.powi(2) / (4.0 * std::f64::consts::PI.powi(2) * min_bend_radius);
        let narrowing_depth = pick(ranges.narrowing_depth);
        let roughness_rms = pick(ranges.roughness_rms);
        let narrowings = pick((0.0, 6.0)).round() as usize;
        PalmParams {
            height,
            diameter,
            taper: 0.0,
            lean_deg,
            lean_azimuth_deg,
            sweep_amplitude,
            sweep_wavelength,
            min_bend_radius,
            narrowings,
            narrowing_depth,
            roughness_rms,
            seed,
        }
    }
}

/// Ranges of random palms: `(min, max)` of each feature.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmRanges {
    /// Trunk height, m.
    pub height: (f64, f64),
    /// Diameter, m.
    pub diameter: (f64, f64),
    /// Lean from vertical, degrees.
    pub lean_deg: (f64, f64),
    /// Sway wavelength, m.
    pub sweep_wavelength: (f64, f64),
    /// Smallest bend radius, m.
    pub min_bend_radius: (f64, f64),
    /// Relative depth of narrowings.
    pub narrowing_depth: (f64, f64),
    /// RMS bark roughness, m.
    pub roughness_rms: (f64, f64),
}

impl PalmRanges {
    /// The envelope the default robot must pass (SCENARIOS.md): diameter 0.25–0.50 m, bend
    /// radius down to 4 m, lean up to 20°, ±10 % diameter change, bark of a few mm, height up
    /// to 18 m.
    pub fn envelope() -> PalmRanges {
        PalmRanges {
            height: (12.0, 18.0),
            diameter: (0.25, 0.50),
            lean_deg: (0.0, 20.0),
            sweep_wavelength: (6.0, 14.0),
            min_bend_radius: (4.0, 20.0),
            narrowing_depth: (0.0, 0.10),
            roughness_rms: (0.0, 0.003),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_palms_stay_inside_the_envelope() {
        let env = PalmRanges::envelope();
        for seed in 0..20 {
            let p = PalmParams::random(&env, seed);
            let s = Structure::palm(&p).unwrap();
            assert!(
                s.min_bend_radius() >= 4.0 * 0.999,
                "seed {seed}: bend {}",
                s.min_bend_radius()
            );
            let (lo, hi) = s.radius_range();
            assert!(
                lo >= 0.125 * 0.9 - 1e-9 && hi <= 0.25 * 1.1 + 1e-9,
                "seed {seed}: radii {lo} {hi}"
            );
            assert!(s.length() >= 12.0 && s.length() < 18.0 * 1.05);
        }
    }

    #[test]
    fn polyline_validation_names_the_field() {
        let pts = [Vector3::zeros(), Vector3::new(0.0, 0.0, 1.0)];
        let e = Structure::polyline(&pts, &[0.1, 0.2, 0.3], 0.0, 0).unwrap_err();
        assert!(e.to_string().contains("structure.radii"), "{e}");
        let e = Structure::polyline(&pts, &[-0.1], 0.0, 0).unwrap_err();
        assert!(e.to_string().contains("structure.radius = -0.1"), "{e}");
        let e =
            Structure::polyline(&[Vector3::zeros(), Vector3::zeros()], &[0.1], 0.0, 0).unwrap_err();
        assert!(e.to_string().contains("centerline[1]"), "{e}");
    }
}
