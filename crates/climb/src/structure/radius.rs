//! The structure's radius along its centreline.

use super::spline::CubicSpline;
use nalgebra::Vector3;

/// A local narrowing (or swelling) of a trunk: the radius is multiplied by
/// `1 + depth · exp(-((u - center) / width)²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Narrowing {
    /// Where along the centreline parameter, m.
    pub center: f64,
    /// Relative change at the centre: negative narrows ("pencil necking"), positive swells.
    pub depth: f64,
    /// Gaussian half-width, m.
    pub width: f64,
}

/// The radius of the (smooth) surface as a function of the centreline parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum RadiusProfile {
    /// The same radius everywhere, m.
    Constant(f64),
    /// Radii given at knots, joined by a natural cubic spline (held constant beyond the ends).
    Knots(CubicSpline),
    /// A palm trunk: a base radius with a linear taper and local narrowings.
    Palm {
        /// Radius at the foot, m.
        base: f64,
        /// Radius lost per metre of height (positive = thinner upwards), m/m.
        taper_per_m: f64,
        /// Local narrowings and swellings.
        narrowings: Vec<Narrowing>,
    },
}

impl RadiusProfile {
    /// Radii at the given knots (the centreline's knot parameters).
    pub fn from_knots(knots: &[f64], radii: &[f64]) -> Option<RadiusProfile> {
        let pts: Vec<Vector3<f64>> = radii.iter().map(|&r| Vector3::new(r, 0.0, 0.0)).collect();
        CubicSpline::with_knots(knots.to_vec(), &pts).map(RadiusProfile::Knots)
    }

    /// Radius at parameter `u`, m.
    pub fn at(&self, u: f64) -> f64 {
        match self {
            RadiusProfile::Constant(r) => *r,
            RadiusProfile::Knots(s) => s.eval(u.clamp(0.0, s.param_end())).0.x,
            RadiusProfile::Palm {
                base,
                taper_per_m,
                narrowings,
            } => {
                let factor: f64 = narrowings
                    .iter()
                    .map(|n| {
                        let x = (u - n.center) / n.width;
                        n.depth * (-x * x).exp()
                    })
                    .sum();
                (base - taper_per_m * u.max(0.0)) * (1.0 + factor)
            }
        }
    }

    /// Smallest and largest radius over `[0, end]`, sampled every centimetre.
    pub fn range(&self, end: f64) -> (f64, f64) {
        let n = ((end / 0.01).ceil() as usize).clamp(1, 10_000_000);
        (0..=n)
            .map(|k| self.at(end * k as f64 / n as f64))
            .fold((f64::INFINITY, 0.0), |(lo, hi), r| (lo.min(r), hi.max(r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knots_interpolate_and_palm_formula_holds() {
        let r = RadiusProfile::from_knots(&[0.0, 1.0, 3.0], &[0.2, 0.25, 0.2]).unwrap();
        assert!((r.at(1.0) - 0.25).abs() < 1e-15);
        assert!((r.at(-5.0) - 0.2).abs() < 1e-15);
        let p = RadiusProfile::Palm {
            base: 0.2,
            taper_per_m: 0.001,
            narrowings: vec![Narrowing {
                center: 5.0,
                depth: -0.1,
                width: 0.5,
            }],
        };
        assert!((p.at(5.0) - 0.195 * 0.9).abs() < 1e-15);
        assert!((p.at(5.5) - 0.1945 * (1.0 - 0.1 * (-1.0_f64).exp())).abs() < 1e-15);
        let (lo, hi) = p.range(10.0);
        assert!((lo - 0.195 * 0.9).abs() < 1e-4 && (hi - 0.2).abs() < 1e-12);
    }
}
