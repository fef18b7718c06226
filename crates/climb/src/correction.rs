//! The correction function (seed eq. 5): from the three ranges to the deviation
//! `(Δx, Δy)` of the structure's centre from the ring's centre, and its radius `R`.
//!
//! Each range `d_k` of a ranger at azimuth `θ_k` and mount radius `ρ` gives the surface
//! point `(ρ − d_k) (cos θ_k, sin θ_k)` in the ring plane. The three points define a circle
//! whose centre is the structure's: solving `R² = (x_k − Δx)² + (y_k − Δy)²`, `k = 1..3`,
//! is a 2×2 linear system once the equations are subtracted pairwise.
//!
//! With an echo lost the function falls back and says so ([`CorrectionMethod`]). Two
//! points put the centre on their perpendicular bisector; of its points the one nearest the
//! ring's centre is taken (the planner re-centres the ring at every step, so it expects a
//! small deviation; trusting an old radius instead moves the centre by twice the radius
//! error, and trunks narrow and swell). One point and the last known radius give the
//! deviation along that ranger's axis only; none gives no correction.

use crate::robot::Rangers;
use crate::sensor::Echo;
use nalgebra::Vector2;

/// A circle in the ring plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre `(Δx, Δy)` in the ring frame, m.
    pub center: Vector2<f64>,
    /// Radius, m.
    pub radius: f64,
}

/// The circle through three points, seed eq. (5) solved exactly; `None` when the points
/// are (nearly) collinear.
///
/// ```
/// use nalgebra::Vector2;
/// use stewart_climb::correction::circle_through;
/// let c = Vector2::new(0.01, -0.02);
/// let on = |deg: f64| c + 0.2 * Vector2::new(deg.to_radians().cos(), deg.to_radians().sin());
/// let fit = circle_through(&on(90.0), &on(200.0), &on(340.0)).unwrap();
/// assert!((fit.center - c).norm() < 1e-15 && (fit.radius - 0.2).abs() < 1e-15);
/// ```
pub fn circle_through(p1: &Vector2<f64>, p2: &Vector2<f64>, p3: &Vector2<f64>) -> Option<Circle> {
    // Relative to p1 for accuracy: 2 (p_j − p1) · c' = |p_j − p1|², c = p1 + c'.
    let (a, b) = (p2 - p1, p3 - p1);
    let det = 2.0 * (a.x * b.y - a.y * b.x);
    let scale = a.norm_squared().max(b.norm_squared());
    if det.is_nan() || det.abs() <= 1e-9 * scale {
        return None;
    }
    let (na, nb) = (a.norm_squared(), b.norm_squared());
    let c = Vector2::new((na * b.y - nb * a.y) / det, (nb * a.x - na * b.x) / det);
    Some(Circle {
        center: p1 + c,
        radius: c.norm(),
    })
}

/// The circle of radius `radius` through two points whose centre is nearer the origin (the
/// ring's centre); `None` if the points are farther apart than the diameter or coincide.
pub fn circle_through_two(p1: &Vector2<f64>, p2: &Vector2<f64>, radius: f64) -> Option<Circle> {
    let chord = p2 - p1;
    let half = chord.norm() / 2.0;
    if !(half > 1e-9 && half <= radius) {
        return None;
    }
    let mid = (p1 + p2) / 2.0;
    let normal = Vector2::new(-chord.y, chord.x) / (2.0 * half);
    let h = (radius * radius - half * half).sqrt();
    let (c1, c2) = (mid + normal * h, mid - normal * h);
    let center = if c1.norm() <= c2.norm() { c1 } else { c2 };
    Some(Circle { center, radius })
}

/// The circle through two points whose centre is the point of their perpendicular bisector
/// nearest the origin (the smallest deviation the two points allow); `None` if they coincide.
pub fn nearest_circle_through_two(p1: &Vector2<f64>, p2: &Vector2<f64>) -> Option<Circle> {
    let chord = p2 - p1;
    let len = chord.norm();
    if len.is_nan() || len <= 1e-9 {
        return None;
    }
    let dir = chord / len;
    let mid = (p1 + p2) / 2.0;
    // Bisector: mid + t n with n ⟂ dir; its point nearest the origin has no component of
    // the origin-to-mid offset along n, i.e. centre = dir (dir · mid).
    let center = dir * dir.dot(&mid);
    Some(Circle {
        center,
        radius: (p1 - center).norm(),
    })
}

/// How a correction was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CorrectionMethod {
    /// Three echoes: the circle through the three points (seed eq. 5).
    ThreePoints,
    /// Two echoes: the centre on their bisector nearest the ring's centre.
    TwoPoints,
    /// One echo and the last known radius: deviation along that ranger only.
    OnePoint,
    /// No usable echo (or no radius known yet): no correction.
    None,
}

/// The output of the correction function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// Deviation `(Δx, Δy)` of the structure's centre in the ring frame, m.
    pub deviation: Vector2<f64>,
    /// Radius of the structure seen (the last known one when it could not be measured), m.
    pub radius: Option<f64>,
    /// How it was obtained.
    pub method: CorrectionMethod,
}

/// The surface point seen by ranger `k` at range `d`, in the ring plane.
pub fn sensed_point(r: &Rangers, k: usize, d: f64) -> Vector2<f64> {
    let a = r.azimuths_deg[k].to_radians();
    Vector2::new(a.cos(), a.sin()) * (r.mount_radius - d)
}

/// The correction function with its fallbacks (see the module documentation).
///
/// A three-point circle is accepted only if it is plausible: its centre within half the
/// mount radius of the ring's centre and, when a radius is already known, its radius within
/// 10 % of it (a trunk's ±10 % narrowings spread over decimetres, while the rings step by
/// centimetres); otherwise the best plausible two-point circle is used instead.
pub fn correct(echoes: &[Echo; 3], r: &Rangers, last_radius: Option<f64>) -> Correction {
    let pts: [Option<Vector2<f64>>; 3] =
        std::array::from_fn(|k| echoes[k].range().map(|d| sensed_point(r, k, d)));
    let plausible = |c: &Circle| {
        c.center.norm() <= 0.5 * r.mount_radius
            && c.radius > 0.0
            && last_radius.is_none_or(|lr| (c.radius - lr).abs() <= 0.1 * lr)
    };
    if let [Some(a), Some(b), Some(c)] = pts {
        if let Some(circle) = circle_through(&a, &b, &c).filter(plausible) {
            return Correction {
                deviation: circle.center,
                radius: Some(circle.radius),
                method: CorrectionMethod::ThreePoints,
            };
        }
    }
    // Two points: of the plausible pairs, the one asking for the smallest correction.
    let mut best: Option<Circle> = None;
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        if let (Some(a), Some(b)) = (pts[i], pts[j]) {
            if let Some(c) = nearest_circle_through_two(&a, &b).filter(plausible) {
                if best.is_none_or(|bc| c.center.norm() < bc.center.norm()) {
                    best = Some(c);
                }
            }
        }
    }
    if let Some(c) = best {
        return Correction {
            deviation: c.center,
            radius: last_radius,
            method: CorrectionMethod::TwoPoints,
        };
    }
    let Some(radius) = last_radius else {
        return Correction {
            deviation: Vector2::zeros(),
            radius: None,
            method: CorrectionMethod::None,
        };
    };
    // One point: the centre lies one radius behind the surface point along that ranger.
    for (k, p) in pts.iter().enumerate() {
        if let Some(p) = p {
            let a = r.azimuths_deg[k].to_radians();
            let u = Vector2::new(a.cos(), a.sin());
            let along = p.dot(&u) - radius;
            if along.abs() <= 0.5 * r.mount_radius {
                return Correction {
                    deviation: u * along,
                    radius: Some(radius),
                    method: CorrectionMethod::OnePoint,
                };
            }
        }
    }
    Correction {
        deviation: Vector2::zeros(),
        radius: Some(radius),
        method: CorrectionMethod::None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;
    use crate::sensor::LostEcho;

    /// Exact ranges of the three rangers to a circle of radius `rad` centred at `c`
    /// (intersection of each ranger's radial line with the circle).
    fn ranges_to(r: &Rangers, c: Vector2<f64>, rad: f64) -> [Echo; 3] {
        std::array::from_fn(|k| {
            let a = r.azimuths_deg[k].to_radians();
            let u = Vector2::new(a.cos(), a.sin());
            // Points ρ' u on the circle: |ρ' u − c| = rad, the root on u's side.
            let b = u.dot(&c);
            let rho = b + (b * b - c.norm_squared() + rad * rad).sqrt();
            Echo::Range(r.mount_radius - rho)
        })
    }

    #[test]
    fn exact_on_noise_free_points() {
        let r = Robot::builtin().rangers;
        for (c, rad) in [
            (Vector2::new(0.0, 0.0), 0.2),
            (Vector2::new(0.013, -0.027), 0.125),
            (Vector2::new(-0.04, 0.031), 0.27),
        ] {
            let k = correct(&ranges_to(&r, c, rad), &r, None);
            assert_eq!(k.method, CorrectionMethod::ThreePoints);
            assert!(
                (k.deviation - c).norm() < 1e-15,
                "{:?} vs {c:?}",
                k.deviation
            );
            assert!((k.radius.unwrap() - rad).abs() < 1e-15);
        }
    }

    #[test]
    fn lost_echoes_fall_back_and_say_so() {
        let r = Robot::builtin().rangers;
        let c = Vector2::new(0.01, 0.02);
        let full = ranges_to(&r, c, 0.2);
        // Two echoes recover the centre's component along their chord exactly (the centre
        // is on the chord's perpendicular bisector), and nothing across it.
        let mut two = full;
        two[1] = Echo::Lost(LostEcho::Dropout);
        let k = correct(&two, &r, Some(0.2));
        assert_eq!(k.method, CorrectionMethod::TwoPoints);
        let (p0, p2) = (
            sensed_point(&r, 0, full[0].range().unwrap()),
            sensed_point(&r, 2, full[2].range().unwrap()),
        );
        let along = (p2 - p0).normalize();
        assert!(
            (k.deviation - along * along.dot(&c)).norm() < 1e-15,
            "{:?}",
            k.deviation
        );
        assert!(k.deviation.norm() < c.norm());
        // With the known radius, the two-point circle recovers the centre exactly.
        assert!((circle_through_two(&p0, &p2, 0.2).unwrap().center - c).norm() < 1e-15);
        // One echo: the component along that ranger's axis (90°: the y component) only.
        let one = [
            full[0],
            Echo::Lost(LostEcho::Blind),
            Echo::Lost(LostEcho::OutOfRange),
        ];
        let k = correct(&one, &r, Some(0.2));
        assert_eq!(k.method, CorrectionMethod::OnePoint);
        assert!(k.deviation.x.abs() < 1e-15);
        // The true y offset projected on the line: p_y − R with p on the circle at x = 0.
        let py = c.y + (0.04 - c.x * c.x).sqrt();
        assert!((k.deviation.y - (py - 0.2)).abs() < 1e-15);
        // Without a radius, one echo gives no correction.
        assert_eq!(correct(&one, &r, None).method, CorrectionMethod::None);
        let none = [Echo::Lost(LostEcho::Dropout); 3];
        let k = correct(&none, &r, Some(0.2));
        assert_eq!(
            (k.method, k.deviation),
            (CorrectionMethod::None, Vector2::zeros())
        );
    }

    #[test]
    fn implausible_fits_are_rejected() {
        let r = Robot::builtin().rangers;
        let mut e = ranges_to(&r, Vector2::zeros(), 0.2);
        // A spurious short echo (a bird, a frond) on ranger 2.
        e[2] = Echo::Range(0.04);
        let k = correct(&e, &r, Some(0.2));
        assert_eq!(k.method, CorrectionMethod::TwoPoints);
        assert!(k.deviation.norm() < 1e-14);
        assert!(circle_through(
            &Vector2::zeros(),
            &Vector2::new(1.0, 1.0),
            &Vector2::new(2.0, 2.0)
        )
        .is_none());
    }
}
