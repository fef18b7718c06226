//! Smooth centrelines: the axis curves the structures are tubes around.
//!
//! Every curve is evaluated by a parameter `u` with point, first and second derivative.
//! For the straight pipe, the elbow and the helix `u` is the arc length itself; for a
//! spline it is the cumulative chord length of its knots, and [`Centerline::arc_length`]
//! converts. Outside `[0, U]` each curve continues straight along its end tangent.

use super::spline::CubicSpline;
use nalgebra::Vector3;

/// A smooth centreline.
#[derive(Debug, Clone, PartialEq)]
pub enum Centerline {
    /// A straight segment from the origin along `+z`, of the given length.
    Straight {
        /// Length, m.
        length: f64,
    },
    /// An elbow: a straight run along `+z`, a circular arc bending towards `+x`, and a
    /// straight run out of it.
    Elbow {
        /// Straight length before the bend, m.
        lead_in: f64,
        /// Bend (centreline) radius, m.
        bend_radius: f64,
        /// Bend angle, rad.
        angle: f64,
        /// Straight length after the bend, m.
        lead_out: f64,
    },
    /// A helix around the `z` axis starting at `(radius, 0, 0)` and rising along `+z`.
    Helix {
        /// Radius of the helix (distance of the centreline from the `z` axis), m.
        radius: f64,
        /// Rise per turn, m.
        pitch: f64,
        /// Arc length, m.
        length: f64,
    },
    /// A natural cubic spline through points (palms and polyline files).
    Spline(CubicSpline),
}

/// A point of a centreline with its first two parameter derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Position, m.
    pub p: Vector3<f64>,
    /// First derivative with respect to the parameter.
    pub d1: Vector3<f64>,
    /// Second derivative with respect to the parameter.
    pub d2: Vector3<f64>,
}

impl Centerline {
    /// End of the curve's own parameter range `[0, U]`.
    pub fn param_end(&self) -> f64 {
        match self {
            Centerline::Straight { length } => *length,
            Centerline::Elbow {
                lead_in,
                bend_radius,
                angle,
                lead_out,
            } => lead_in + bend_radius * angle + lead_out,
            Centerline::Helix { length, .. } => *length,
            Centerline::Spline(s) => s.param_end(),
        }
    }

    /// Evaluates the curve at parameter `u` (any real number).
    pub fn eval(&self, u: f64) -> CurvePoint {
        match self {
            Centerline::Straight { .. } => CurvePoint {
                p: Vector3::new(0.0, 0.0, u),
                d1: Vector3::z(),
                d2: Vector3::zeros(),
            },
            Centerline::Elbow {
                lead_in,
                bend_radius,
                angle,
                ..
            } => elbow(*lead_in, *bend_radius, *angle, u),
            Centerline::Helix { radius, pitch, .. } => helix(*radius, *pitch, u),
            Centerline::Spline(s) => {
                let (p, d1, d2) = s.eval(u);
                CurvePoint { p, d1, d2 }
            }
        }
    }

    /// Arc length from `u = 0` to `u` (negative before the start).
    pub fn arc_length(&self, u: f64) -> f64 {
        match self {
            Centerline::Spline(s) => s.arc_length(u),
            _ => u,
        }
    }

    /// Total arc length of the curve's own part.
    pub fn length(&self) -> f64 {
        self.arc_length(self.param_end())
    }

    /// The parameter whose arc length from the start is `s`.
    pub fn param_at_arc_length(&self, s: f64) -> f64 {
        match self {
            Centerline::Spline(_) => {
                // Newton on arc_length(u) = s; d(arc)/du = |p'(u)|, close to 1 for chord
                // parameters, so a handful of iterations reach machine precision.
                let mut u = s;
                for _ in 0..30 {
                    let f = self.arc_length(u) - s;
                    let speed = self.eval(u).d1.norm().max(1e-6);
                    let step = f / speed;
                    u -= step;
                    if step.abs() < 1e-13 * (1.0 + u.abs()) {
                        break;
                    }
                }
                u
            }
            _ => s,
        }
    }

    /// Unit tangent at `u`.
    pub fn tangent(&self, u: f64) -> Vector3<f64> {
        self.eval(u).d1.normalize()
    }

    /// Curvature `|p' × p''| / |p'|³` at `u`, 1/m.
    pub fn curvature(&self, u: f64) -> f64 {
        let c = self.eval(u);
        let speed = c.d1.norm();
        c.d1.cross(&c.d2).norm() / (speed * speed * speed)
    }

    /// Smallest radius of curvature over the curve's own part, sampled every `step` metres of
    /// parameter (infinite for a straight curve). A curve that stops or turns back on itself
    /// between two samples (its speed zero, or its tangent reversed: a cusp, where the
    /// curvature formula sees a straight line) has a bend radius of 0.
    pub fn min_bend_radius(&self, step: f64) -> f64 {
        let end = self.param_end();
        let n = ((end / step.max(1e-3)).ceil() as usize).clamp(1, 1_000_000);
        let mut curvature = 0.0_f64;
        let mut last_tangent: Option<Vector3<f64>> = None;
        for k in 0..=n {
            let c = self.eval(end * k as f64 / n as f64);
            let speed = c.d1.norm();
            if speed.is_nan() || speed <= 1e-12 {
                return 0.0;
            }
            let tangent = c.d1 / speed;
            if last_tangent.is_some_and(|t| t.dot(&tangent) <= 0.0) {
                return 0.0;
            }
            last_tangent = Some(tangent);
            curvature = curvature.max(c.d1.cross(&c.d2).norm() / (speed * speed * speed));
        }
        curvature.recip()
    }
}

fn elbow(lead_in: f64, rho: f64, angle: f64, u: f64) -> CurvePoint {
    let arc_end = lead_in + rho * angle;
    if u <= lead_in {
        return CurvePoint {
            p: Vector3::new(0.0, 0.0, u),
            d1: Vector3::z(),
            d2: Vector3::zeros(),
        };
    }
    if u <= arc_end {
        let phi = (u - lead_in) / rho;
        let (s, c) = phi.sin_cos();
        return CurvePoint {
            p: Vector3::new(rho * (1.0 - c), 0.0, lead_in + rho * s),
            d1: Vector3::new(s, 0.0, c),
            d2: Vector3::new(c, 0.0, -s) / rho,
        };
    }
    let (s, c) = angle.sin_cos();
    let end = Vector3::new(rho * (1.0 - c), 0.0, lead_in + rho * s);
    let t = Vector3::new(s, 0.0, c);
    CurvePoint {
        p: end + t * (u - arc_end),
        d1: t,
        d2: Vector3::zeros(),
    }
}

fn helix(radius: f64, pitch: f64, u: f64) -> CurvePoint {
    let b = pitch / std::f64::consts::TAU;
    let c = (radius * radius + b * b).sqrt();
    let phi = u / c;
    let (s, co) = phi.sin_cos();
    CurvePoint {
        p: Vector3::new(radius * co, radius * s, b * phi),
        d1: Vector3::new(-radius * s / c, radius * co / c, b / c),
        d2: Vector3::new(-radius * co / (c * c), -radius * s / (c * c), 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helix_is_unit_speed_with_closed_form_curvature() {
        let (a, pitch) = (0.5, 8.4);
        let h = Centerline::Helix {
            radius: a,
            pitch,
            length: 15.0,
        };
        let b = pitch / std::f64::consts::TAU;
        for k in 0..20 {
            let u = 0.7 * k as f64;
            let c = h.eval(u);
            assert!((c.d1.norm() - 1.0).abs() < 1e-14);
            assert!((h.curvature(u) - a / (a * a + b * b)).abs() < 1e-14);
            // Finite-difference check of the derivatives.
            let e = 1e-5;
            let fd1 = (h.eval(u + e).p - h.eval(u - e).p) / (2.0 * e);
            let fd2 = (h.eval(u + e).d1 - h.eval(u - e).d1) / (2.0 * e);
            assert!((fd1 - c.d1).norm() < 1e-9);
            assert!((fd2 - c.d2).norm() < 1e-9);
        }
    }

    #[test]
    fn elbow_is_c1_with_the_bend_radius() {
        let e = Centerline::Elbow {
            lead_in: 1.0,
            bend_radius: 4.0,
            angle: 0.5,
            lead_out: 2.0,
        };
        assert!((e.param_end() - 5.0).abs() < 1e-15);
        assert!((e.curvature(2.0) - 0.25).abs() < 1e-14);
        assert_eq!(e.curvature(0.5), 0.0);
        for u in [1.0, 3.0] {
            let a = e.eval(u - 1e-12);
            let b = e.eval(u + 1e-12);
            assert!((a.p - b.p).norm() < 1e-11);
            assert!((a.d1 - b.d1).norm() < 1e-11);
        }
        // End point of the arc from geometry: (R (1 - cos θ), 0, lead_in + R sin θ).
        let p = e.eval(3.0).p;
        assert!(
            (p - Vector3::new(4.0 * (1.0 - 0.5_f64.cos()), 0.0, 1.0 + 4.0 * 0.5_f64.sin())).norm()
                < 1e-14
        );
    }

    #[test]
    fn spline_arc_length_of_a_sampled_circle_matches_the_circle() {
        // A quarter circle of radius 5 sampled at 31 points: the spline length equals the
        // arc 5 π / 2 to the interpolation error (~1e-6 relative for this spacing).
        let pts: Vec<Vector3<f64>> = (0..=30)
            .map(|k| {
                let t = std::f64::consts::FRAC_PI_2 * k as f64 / 30.0;
                Vector3::new(5.0 * (1.0 - t.cos()), 0.0, 5.0 * t.sin())
            })
            .collect();
        let c = Centerline::Spline(CubicSpline::through(&pts).unwrap());
        let exact = 5.0 * std::f64::consts::FRAC_PI_2;
        assert!(
            (c.length() - exact).abs() / exact < 1e-5,
            "length {}",
            c.length()
        );
        let u = c.param_at_arc_length(3.0);
        assert!((c.arc_length(u) - 3.0).abs() < 1e-12);
    }
}
