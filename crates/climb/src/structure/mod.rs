//! Structures to climb: tubes of a (possibly varying) radius around a smooth centreline,
//! with optional bark roughness.
//!
//! The simulator holds a [`Structure`] as the truth; the robot only ever sees it through
//! its ultrasonic rangers ([`crate::sensor`]). The queries here are the truth's geometry:
//! the nearest axis point ([`Structure::project`]), the gap between a point and the surface
//! ([`Structure::gap`], positive outside) and the first surface point along a ray
//! ([`Structure::ray_cast`]).

mod bark;
mod builders;
mod centerline;
mod radius;
mod spline;

pub use bark::{Bark, BARK_WAVES};
pub use builders::{PalmParams, PalmRanges};
pub use centerline::{Centerline, CurvePoint};
pub use radius::{Narrowing, RadiusProfile};
pub use spline::CubicSpline;

use crate::error::ClimbError;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Longest structure accepted, m (a climb of it takes hours of simulated time already).
pub const MAX_LENGTH: f64 = 10_000.0;

/// A tube around a centreline: the structure the robot climbs.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    centerline: Centerline,
    radius: RadiusProfile,
    bark: Bark,
    length: f64,
    /// Centreline parameter of the last point.
    end: f64,
    lipschitz: f64,
}

/// The nearest point of the centreline to a point in space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// Centreline parameter of the nearest point.
    pub u: f64,
    /// The nearest centreline point, m.
    pub foot: Vector3<f64>,
    /// Unit tangent of the centreline there.
    pub tangent: Vector3<f64>,
    /// Distance from the point to the centreline, m.
    pub distance: f64,
    /// Radius of the smooth surface there, m.
    pub radius: f64,
}

impl Structure {
    /// A structure from its parts.
    ///
    /// Checks that the radius is positive and smaller than the smallest bend radius along the
    /// whole curve (otherwise the tube folds over itself and "the axis" is not defined).
    pub fn new(
        centerline: Centerline,
        radius: RadiusProfile,
        bark: Bark,
    ) -> Result<Structure, ClimbError> {
        let end = centerline.param_end();
        if !(end.is_finite() && end > 0.0 && end <= MAX_LENGTH) {
            return Err(ClimbError::param(
                "structure.length",
                end,
                format!("must be in (0, {MAX_LENGTH}]"),
            ));
        }
        let (r_min, r_max) = radius.range(end);
        if !(r_min.is_finite() && r_min > 0.0) {
            return Err(ClimbError::param(
                "structure.radius",
                r_min,
                "must be > 0 everywhere",
            ));
        }
        let bend = centerline.min_bend_radius(0.02);
        if r_max + bark.bound() >= bend {
            return Err(ClimbError::invalid(
                "structure",
                format!("radius {r_max:.4} m reaches the smallest bend radius {bend:.4} m: the tube folds over itself"),
            ));
        }
        let slope = radius_slope(&radius, end);
        let length = centerline.length();
        Ok(Structure {
            centerline,
            radius,
            bark,
            length,
            end,
            lipschitz: 1.0 + slope + bark.slope_bound(),
        })
    }

    /// Arc length of the centreline from its first point to its last, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The centreline.
    pub fn centerline(&self) -> &Centerline {
        &self.centerline
    }

    /// The radius profile.
    pub fn radius_profile(&self) -> &RadiusProfile {
        &self.radius
    }

    /// The bark texture.
    pub fn bark(&self) -> &Bark {
        &self.bark
    }

    /// Smallest and largest radius of the smooth surface, m.
    pub fn radius_range(&self) -> (f64, f64) {
        self.radius.range(self.centerline.param_end())
    }

    /// Smallest bend radius of the centreline, m.
    pub fn min_bend_radius(&self) -> f64 {
        self.centerline.min_bend_radius(0.02)
    }

    /// Arc length at centreline parameter `u`, m.
    pub fn arc_length(&self, u: f64) -> f64 {
        self.centerline.arc_length(u)
    }

    /// Centreline parameter at arc length `s`.
    pub fn param_at(&self, s: f64) -> f64 {
        self.centerline.param_at_arc_length(s)
    }

    /// A frame on the axis at parameter `u`: origin on the centreline, `z` along the tangent
    /// (climbing direction), `x` the world `x` axis made perpendicular to it.
    pub fn frame_at(&self, u: f64) -> Isometry3<f64> {
        let c = self.centerline.eval(u);
        let z = c.d1.normalize();
        let reference = if z.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let x = (reference - z * reference.dot(&z)).normalize();
        let y = z.cross(&x);
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Isometry3::from_parts(
            Translation3::from(c.p),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// The nearest centreline point to `p`, by a safeguarded Newton iteration on
    /// `(c(u) - p) · c'(u) = 0` started at parameter `hint`.
    pub fn project(&self, p: &Vector3<f64>, hint: f64) -> Projection {
        let mut u = hint;
        for _ in 0..40 {
            let c = self.centerline.eval(u);
            let diff = c.p - p;
            let g = diff.dot(&c.d1);
            let speed2 = c.d1.norm_squared();
            let curv = speed2 + diff.dot(&c.d2);
            let h = if curv > 0.1 * speed2 { curv } else { speed2 };
            let step = (g / h).clamp(-0.5, 0.5);
            u -= step;
            if step.abs() < 1e-12 {
                break;
            }
        }
        let c = self.centerline.eval(u);
        Projection {
            u,
            foot: c.p,
            tangent: c.d1.normalize(),
            distance: (p - c.p).norm(),
            radius: self.radius.at(u),
        }
    }

    /// [`Structure::project`] without a hint: the best of a coarse scan along the whole
    /// centreline (every 5 cm, continued 1 m past each end), then refined.
    pub fn project_global(&self, p: &Vector3<f64>) -> Projection {
        let end = self.centerline.param_end();
        let n = ((end + 2.0) / 0.05).ceil() as usize;
        let mut best = (f64::INFINITY, 0.0);
        for k in 0..=n {
            let u = -1.0 + (end + 2.0) * k as f64 / n as f64;
            let d = (self.centerline.eval(u).p - p).norm_squared();
            if d < best.0 {
                best = (d, u);
            }
        }
        self.project(p, best.1)
    }

    /// Distance from `p` to the true surface (positive outside the structure, negative
    /// inside), and the centreline parameter of the nearest axis point.
    ///
    /// It is the distance to the axis minus the local radius and bark height: exact for a
    /// smooth tube of constant radius, first-order accurate where the radius varies.
    #[inline]
    pub fn gap(&self, p: &Vector3<f64>, hint: f64) -> (f64, f64) {
        let pr = self.project(p, hint);
        (pr.distance - pr.radius - self.bark.height(p), pr.u)
    }

    /// Distance along the unit ray `origin + t dir` to the first surface point, if one lies
    /// within `max_range`; `None` if the ray starts inside the structure or misses it.
    ///
    /// The structure ends at its last point: a ray whose surface point lies beyond it (its
    /// nearest axis point past the end of the centreline) passes over the top and misses.
    /// Below the first point the tube goes on (into the ground).
    ///
    /// Sphere tracing on [`Structure::gap`] (steps divided by the gap's Lipschitz bound, so
    /// they never overshoot), finished by secant steps to 1e-10 m.
    pub fn ray_cast(
        &self,
        origin: &Vector3<f64>,
        dir: &Vector3<f64>,
        max_range: f64,
        hint: f64,
    ) -> Option<f64> {
        let mut u = hint;
        let mut t = 0.0;
        let (mut f, u0) = self.gap(origin, u);
        u = u0;
        if f <= 0.0 {
            return None;
        }
        let mut prev: Option<(f64, f64)> = None;
        for _ in 0..400 {
            if f < 1e-10 {
                return (u <= self.end).then_some(t);
            }
            let next = match prev {
                // Secant from the same side once close: superlinear, and the sphere-tracing
                // bound keeps it from jumping through the surface.
                Some((tp, fp)) if f < 1e-3 && fp > f => {
                    let s = t - f * (t - tp) / (f - fp);
                    s.min(t + 3.0 * f).max(t)
                }
                _ => t + f / self.lipschitz,
            };
            if next > max_range {
                return None;
            }
            prev = Some((t, f));
            t = next;
            let (g, ug) = self.gap(&(origin + dir * t), u);
            u = ug;
            if g < 0.0 {
                // Overshot by a secant step: bisect back onto the surface.
                let (mut lo, mut hi) = (prev.map(|p| p.0).unwrap_or(0.0), t);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let (gm, um) = self.gap(&(origin + dir * mid), u);
                    u = um;
                    if gm > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                    if hi - lo < 1e-11 {
                        break;
                    }
                }
                return (u <= self.end).then_some(0.5 * (lo + hi));
            }
            f = g;
        }
        None
    }
}

/// Upper bound of |dr/du| sampled every centimetre.
fn radius_slope(r: &RadiusProfile, end: f64) -> f64 {
    let n = ((end / 0.01).ceil() as usize).clamp(1, 10_000_000);
    let h = end / n as f64;
    (0..n)
        .map(|k| ((r.at(h * (k + 1) as f64) - r.at(h * k as f64)) / h).abs())
        .fold(0.0, f64::max)
        * 1.5
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pipe(r: f64) -> Structure {
        Structure::new(
            Centerline::Straight { length: 5.0 },
            RadiusProfile::Constant(r),
            Bark::smooth(),
        )
        .unwrap()
    }

    #[test]
    fn straight_pipe_queries_match_closed_forms() {
        let s = pipe(0.2);
        let p = Vector3::new(0.3, 0.4, 2.0);
        let pr = s.project(&p, 0.0);
        assert!((pr.u - 2.0).abs() < 1e-14 && (pr.distance - 0.5).abs() < 1e-15);
        assert!((s.gap(&p, 1.0).0 - 0.3).abs() < 1e-15);
        // A radial ray from 0.5 m out hits at 0.3 m; an oblique one at the chord distance.
        let dir = -p.xy().push(0.0).normalize();
        assert!((s.ray_cast(&p, &dir, 1.0, 2.0).unwrap() - 0.3).abs() < 1e-10);
        let o = Vector3::new(0.5, 0.1, 1.0);
        let d = Vector3::new(-1.0, 0.0, 0.0);
        // Hit at x = sqrt(0.04 - 0.01).
        let t = s.ray_cast(&o, &d, 1.0, 1.0).unwrap();
        assert!((t - (0.5 - 0.03_f64.sqrt())).abs() < 1e-10, "t = {t}");
        // Missing rays and rays from inside.
        assert!(s
            .ray_cast(&Vector3::new(0.5, 0.3, 1.0), &d, 2.0, 1.0)
            .is_none());
        assert!(s
            .ray_cast(&Vector3::new(0.05, 0.0, 1.0), &d, 2.0, 1.0)
            .is_none());
        assert!(s.ray_cast(&o, &d, 0.2, 1.0).is_none());
    }

    #[test]
    fn elbow_projection_finds_the_arc_point() {
        let e = Centerline::Elbow {
            lead_in: 1.0,
            bend_radius: 4.0,
            angle: 1.0,
            lead_out: 1.0,
        };
        let s = Structure::new(e, RadiusProfile::Constant(0.2), Bark::smooth()).unwrap();
        // A point at distance 0.3 outside the bend (further from the bend centre (4, 0, 1)).
        let phi: f64 = 0.6;
        let centre = Vector3::new(4.0, 0.0, 1.0);
        let on_axis = Vector3::new(4.0 * (1.0 - phi.cos()), 0.0, 1.0 + 4.0 * phi.sin());
        let p = on_axis + (on_axis - centre).normalize() * 0.3;
        let pr = s.project(&p, 0.0);
        assert!((pr.u - (1.0 + 4.0 * phi)).abs() < 1e-11, "u {}", pr.u);
        assert!((pr.distance - 0.3).abs() < 1e-12);
        let g = s.project_global(&p);
        assert!((g.u - pr.u).abs() < 1e-10);
    }

    #[test]
    fn rejects_a_tube_folding_over_itself() {
        let e = Centerline::Elbow {
            lead_in: 1.0,
            bend_radius: 0.3,
            angle: 1.0,
            lead_out: 1.0,
        };
        assert!(Structure::new(e, RadiusProfile::Constant(0.35), Bark::smooth()).is_err());
        assert!(Structure::new(
            Centerline::Straight { length: 2.0 },
            RadiusProfile::Constant(-0.1),
            Bark::smooth()
        )
        .is_err());
    }

    #[test]
    fn frame_is_orthonormal_along_the_tangent() {
        let h = Centerline::Helix {
            radius: 0.5,
            pitch: 8.4,
            length: 10.0,
        };
        let s = Structure::new(h, RadiusProfile::Constant(0.2), Bark::smooth()).unwrap();
        let f = s.frame_at(3.0);
        let z = f.rotation * Vector3::z();
        assert!((z - s.centerline().tangent(3.0)).norm() < 1e-14);
        assert!((f.translation.vector - s.centerline().eval(3.0).p).norm() < 1e-15);
    }
}
