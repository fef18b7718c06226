//! The elastic catenary: a cable of unstretched length `L₀`, axial stiffness `EA` and
//! weight `w` per unstretched length hung between two points (Irvine, *Cable
//! Structures*, 1981, §2.2).
//!
//! Lagrangian coordinate `s ∈ [0, L₀]` from the first end `A` (the car) to the second `B`
//! (the anchor); `H` is the horizontal component of the tension (constant along the
//! cable), `V` the vertical component at `A` in the direction of increasing `s`, so that
//! the tension at `s` is `T(s) = √(H² + (V + ws)²)` and the cable pulls `A` with
//! `H ê + V ẑ` (`ê` the horizontal unit vector from `A` towards `B`). With `W = wL₀` the
//! end `B` sits at the horizontal distance `l` and the height `h` above `A`:
//!
//! ```text
//! l = H L₀/EA + (H/w) [asinh((V+W)/H) − asinh(V/H)]
//! h = L₀ (V + W/2)/EA + (1/w) [√(H² + (V+W)²) − √(H² + V²)]
//! ```
//!
//! These are the gradient of the complementary energy
//! `C(H, V) = L₀(H² + V² + VW + W²/3)/(2EA) + ∫₀^L₀ T ds`, so the flexibility
//! `∂(l, h)/∂(H, V)` is symmetric and `Ψ(l, h) = H l + V h − C` (the Legendre transform)
//! is a potential of the end force: `dΨ = H dl + V dh`. `Ψ + W z_B` is exactly the cable's
//! strain energy plus its gravitational energy `∫ w z ds` (heights from `z = 0`).
//!
//! The brackets are evaluated as divided differences without cancellation, so the
//! taut-string limit `w → 0` (`l = H L/T · (1 + T/EA)…`) is reached smoothly.

use nalgebra::{Matrix2, Vector2};

/// A cable's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenary {
    /// Unstretched length `L₀`, m.
    pub unstretched: f64,
    /// Axial stiffness `EA`, N.
    pub ea: f64,
    /// Weight per unstretched length `w`, N/m (> 0).
    pub weight: f64,
}

/// The end force of a catenary at its first end, with its flexibility.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndForce {
    /// Horizontal tension `H`, N.
    pub horizontal: f64,
    /// Vertical component `V` at the first end (along the cable leaving it), N.
    pub vertical: f64,
    /// `∂(l, h)/∂(H, V)`, m/N (symmetric positive definite).
    pub flexibility: Matrix2<f64>,
}

impl EndForce {
    /// Tension at the first end, `√(H² + V²)`, N.
    pub fn tension(&self) -> f64 {
        self.horizontal.hypot(self.vertical)
    }
}

/// Divided differences over `[a, a + d]` (`d ≥ 0`) of `asinh x`, `x/√(1+x²)` and
/// `G(x) = ½(x√(1+x²) + asinh x)`, without cancellation.
fn divided(a: f64, d: f64) -> (f64, f64, f64) {
    let sa = (1.0 + a * a).sqrt();
    if d == 0.0 {
        return (1.0 / sa, 1.0 / (sa * sa * sa), sa);
    }
    let b = a + d;
    let sb = (1.0 + b * b).sqrt();
    if a * b > 0.0 {
        // asinh b − asinh a = asinh(b sa − a sb) and b sa − a sb = d (a + b)/(b sa + a sb).
        let r = (a + b) / (b * sa + a * sb);
        let x = d * r;
        let q_asinh = if x == 0.0 { r } else { r * x.asinh() / x };
        let q_sigma = r / (sa * sb);
        let q_g = 0.5 * ((a + b) * (1.0 + a * a + b * b) / (b * sb + a * sa) + q_asinh);
        (q_asinh, q_sigma, q_g)
    } else {
        // a ≤ 0 ≤ b: every difference is a sum of terms of one sign.
        let q_asinh = (b.asinh() - a.asinh()) / d;
        let q_sigma = (b / sb - a / sa) / d;
        let q_g = 0.5 * ((b * sb - a * sa) + (b.asinh() - a.asinh())) / d;
        (q_asinh, q_sigma, q_g)
    }
}

impl Catenary {
    /// The span `(l, h)` reached with the end force `(H, V)`, `H > 0`, and its
    /// flexibility `∂(l, h)/∂(H, V)` (Irvine's equations, module docs).
    ///
    /// ```
    /// use stewart_suspension::catenary::Catenary;
    /// // A nearly weightless cable is a straight spring: T = EA (L − L₀)/L₀ along the chord.
    /// let c = Catenary { unstretched: 100.0, ea: 1e8, weight: 1e-9 };
    /// let (t, dir) = (1e5, nalgebra::Vector2::new(0.8, 0.6));
    /// let (span, _) = c.span(t * dir.x, t * dir.y);
    /// let expected = dir * 100.0 * (1.0 + t / 1e8);
    /// assert!((span - expected).norm() < 1e-9);
    /// ```
    pub fn span(&self, h: f64, v: f64) -> (Vector2<f64>, Matrix2<f64>) {
        let (l0, ea) = (self.unstretched, self.ea);
        let w_total = self.weight * l0;
        let (a, d) = (v / h, w_total / h);
        let (q_asinh, q_sigma, _) = divided(a, d);
        let ta = h.hypot(v);
        let tb = h.hypot(v + w_total);
        let mid = (2.0 * v + w_total) / (ta + tb);
        let span = Vector2::new(
            h * l0 / ea + l0 * q_asinh,
            l0 * (v + 0.5 * w_total) / ea + l0 * mid,
        );
        let dl_dh = l0 / ea + l0 / h * (q_asinh - q_sigma);
        let cross = -h * l0 * mid / (ta * tb);
        let dh_dv = l0 / ea + l0 / h * q_sigma;
        (span, Matrix2::new(dl_dh, cross, cross, dh_dv))
    }

    /// Complementary energy `C(H, V)` (module docs), J.
    pub fn complementary_energy(&self, h: f64, v: f64) -> f64 {
        let (l0, ea) = (self.unstretched, self.ea);
        let w_total = self.weight * l0;
        let (_, _, q_g) = divided(v / h, w_total / h);
        l0 * (h * h + v * v + v * w_total + w_total * w_total / 3.0) / (2.0 * ea) + h * l0 * q_g
    }

    /// Potential of the end force `Ψ = H l + V h − C(H, V)` at the solution `f` of the
    /// span `(l, h)`, J (add `W z_B` for the cable's absolute energy).
    pub fn potential(&self, l: f64, h: f64, f: &EndForce) -> f64 {
        f.horizontal * l + f.vertical * h - self.complementary_energy(f.horizontal, f.vertical)
    }

    /// A cold first guess for the span `(l, h)`: the parabola's horizontal tension for the
    /// sag that the length allows (or a taut cable's), and its end slope.
    pub fn guess(&self, l: f64, h: f64) -> (f64, f64) {
        let chord = l.hypot(h);
        let w_total = self.weight * self.unstretched;
        let excess = self.unstretched * self.unstretched - h * h;
        let lambda = if self.unstretched > chord {
            (3.0 * (excess / (l * l) - 1.0)).sqrt().max(1e-3)
        } else {
            0.2
        };
        let taut = self.ea * ((chord - self.unstretched) / self.unstretched).max(0.0) * l / chord;
        let hh = (self.weight * l / (2.0 * lambda)).max(taut);
        (hh, hh * h / l - 0.5 * w_total)
    }

    /// The end force that spans `(l, h)` (`l > 0`), by Newton's method on Irvine's
    /// equations from `start` (or [`Catenary::guess`]), the step halved until the
    /// residual decreases and `H` stays positive. `None` if it does not converge.
    ///
    /// ```
    /// use stewart_suspension::catenary::Catenary;
    /// let c = Catenary { unstretched: 330.0, ea: 4e8, weight: 294.0 };
    /// let f = c.solve(298.0, 129.5, None).unwrap();
    /// let (span, _) = c.span(f.horizontal, f.vertical);
    /// assert!((span.x - 298.0).abs() < 1e-9 && (span.y - 129.5).abs() < 1e-9);
    /// ```
    pub fn solve(&self, l: f64, h: f64, start: Option<(f64, f64)>) -> Option<EndForce> {
        if !(l > 0.0 && h.is_finite() && self.weight > 0.0) {
            return None;
        }
        let target = Vector2::new(l, h);
        let (mut hh, mut v) = match start {
            Some((h0, v0)) if h0 > 0.0 && v0.is_finite() => (h0, v0),
            _ => self.guess(l, h),
        };
        let (span, mut flex) = self.span(hh, v);
        let mut res = span - target;
        for _ in 0..100 {
            let step = -flex.try_inverse()? * res;
            if !step.iter().all(|x| x.is_finite()) {
                return None;
            }
            let scale = hh + v.abs();
            if step.norm() <= 1e-9 * scale {
                // Quadratic convergence: the full step lands at rounding level.
                let (hn, vn) = (hh + step.x, v + step.y);
                if hn <= 0.0 {
                    return None;
                }
                return Some(EndForce {
                    horizontal: hn,
                    vertical: vn,
                    flexibility: self.span(hn, vn).1,
                });
            }
            let (x, rn, fln) = backtrack(
                Vector2::new(hh, v),
                step,
                res.norm(),
                |x| x.x > 0.0,
                |x| {
                    let (sn, fln) = self.span(x.x, x.y);
                    (sn - target, fln)
                },
            )?;
            (hh, v, flex, res) = (x.x, x.y, fln, rn);
        }
        None
    }
}

/// The halving line search of the two Newton solves: the first of `x + step`,
/// `x + step/2`, … (at most 60 halvings) that stays `admissible` and brings the residual
/// norm below `norm`, with the residual and what else `eval` returned there; `None` if
/// no such point is found.
fn backtrack<T>(
    x: Vector2<f64>,
    step: Vector2<f64>,
    norm: f64,
    admissible: impl Fn(&Vector2<f64>) -> bool,
    eval: impl Fn(&Vector2<f64>) -> (Vector2<f64>, T),
) -> Option<(Vector2<f64>, Vector2<f64>, T)> {
    let mut alpha = 1.0;
    for _ in 0..60 {
        let xn = x + step * alpha;
        if admissible(&xn) {
            let (rn, extra) = eval(&xn);
            if rn.norm() < norm {
                return Some((xn, rn, extra));
            }
        }
        alpha *= 0.5;
    }
    None
}

/// The catenary of stiffness `ea` and weight `weight` per length that spans `(l, h)`
/// with the horizontal tension `horizontal`: its unstretched length and end force (a
/// design step: Newton's method on Irvine's equations in `(V, L₀)`).
///
/// ```
/// use stewart_suspension::catenary::hung;
/// let (cat, f) = hung(4e8, 294.0, 298.0, 129.5, 2.3e5).unwrap();
/// let g = cat.solve(298.0, 129.5, None).unwrap();
/// assert!((g.horizontal / 2.3e5 - 1.0).abs() < 1e-12);
/// assert!((g.vertical - f.vertical).abs() < 1e-6);
/// ```
pub fn hung(ea: f64, weight: f64, l: f64, h: f64, horizontal: f64) -> Option<(Catenary, EndForce)> {
    if !(l > 0.0 && horizontal > 0.0 && weight > 0.0 && ea > 0.0) {
        return None;
    }
    let target = Vector2::new(l, h);
    let chord = l.hypot(h);
    let mut l0 = chord;
    let mut v = horizontal * h / l - 0.5 * weight * chord;
    let eval = |l0: f64, v: f64| {
        let cat = Catenary {
            unstretched: l0,
            ea,
            weight,
        };
        let (span, flex) = cat.span(horizontal, v);
        let tb = horizontal.hypot(v + weight * l0);
        let d_l0 = Vector2::new(
            horizontal / ea + horizontal / tb,
            (v + weight * l0) / ea + (v + weight * l0) / tb,
        );
        (
            span - target,
            Matrix2::new(flex[(0, 1)], d_l0.x, flex[(1, 1)], d_l0.y),
        )
    };
    let (mut res, mut jac) = eval(l0, v);
    for _ in 0..100 {
        let step = -jac.try_inverse()? * res;
        if !step.iter().all(|x| x.is_finite()) {
            return None;
        }
        if step.x.abs() <= 1e-9 * (horizontal + v.abs()) && step.y.abs() <= 1e-12 * l0 {
            let cat = Catenary {
                unstretched: l0 + step.y,
                ea,
                weight,
            };
            let vn = v + step.x;
            let flexibility = cat.span(horizontal, vn).1;
            return Some((
                cat,
                EndForce {
                    horizontal,
                    vertical: vn,
                    flexibility,
                },
            ));
        }
        let (x, rn, jn) = backtrack(
            Vector2::new(v, l0),
            step,
            res.norm(),
            |x| x.y > 0.0,
            |x| eval(x.y, x.x),
        )?;
        (v, l0, res, jac) = (x.x, x.y, rn, jn);
    }
    None
}
