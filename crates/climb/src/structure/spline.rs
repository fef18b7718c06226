//! Natural cubic splines through points, parameterized by cumulative chord length.
//!
//! The contract's `polyline` structure is "a tube around a smooth curve through the
//! points (C2, e.g. a cubic spline)": this is that curve. Beyond its ends the curve is
//! continued along its end tangents (a natural spline has zero curvature there, so the
//! continuation keeps the curve C2).

use nalgebra::Vector3;

/// One polynomial piece `p(t) = a + b t + c t² + d t³`, `t = u - u_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    a: Vector3<f64>,
    b: Vector3<f64>,
    c: Vector3<f64>,
    d: Vector3<f64>,
}

/// A C2 natural cubic spline in 3D.
///
/// ```
/// use nalgebra::Vector3;
/// use stewart_climb::structure::CubicSpline;
/// let pts = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.0, 0.0, 2.0)];
/// let s = CubicSpline::through(&pts).unwrap();
/// let (p, d1, _d2) = s.eval(1.5);
/// assert!((p - Vector3::new(0.0, 0.0, 1.5)).norm() < 1e-15);
/// assert!((d1 - Vector3::z()).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    knots: Vec<f64>,
    pieces: Vec<Piece>,
    /// Arc length from the start to each knot.
    arc: Vec<f64>,
}

impl CubicSpline {
    /// The natural cubic spline through `points` (at least 2, consecutive points distinct),
    /// with knots at the cumulative chord lengths. Returns `None` if there are fewer than two
    /// points, a point is not finite, or two consecutive points coincide.
    pub fn through(points: &[Vector3<f64>]) -> Option<CubicSpline> {
        let n = points.len();
        if n < 2 || points.iter().any(|p| !p.iter().all(|x| x.is_finite())) {
            return None;
        }
        let mut knots = Vec::with_capacity(n);
        knots.push(0.0);
        for k in 1..n {
            let h = (points[k] - points[k - 1]).norm();
            if h.is_nan() || h <= 1e-9 {
                return None;
            }
            knots.push(knots[k - 1] + h);
        }
        Self::with_knots(knots, points)
    }

    /// The natural cubic spline through `points` at the given increasing `knots` (same
    /// length, at least 2). Returns `None` on mismatched lengths, non-increasing knots or
    /// values that are not finite.
    pub fn with_knots(knots: Vec<f64>, points: &[Vector3<f64>]) -> Option<CubicSpline> {
        let n = points.len();
        if n < 2
            || knots.len() != n
            || knots.iter().any(|k| !k.is_finite())
            || knots.windows(2).any(|w| w[1] - w[0] <= 1e-9)
            || points.iter().any(|p| !p.iter().all(|x| x.is_finite()))
        {
            return None;
        }
        let m = second_derivatives(&knots, points);
        let pieces = (0..n - 1)
            .map(|k| {
                let h = knots[k + 1] - knots[k];
                let (p0, p1, m0, m1) = (points[k], points[k + 1], m[k], m[k + 1]);
                Piece {
                    a: p0,
                    b: (p1 - p0) / h - h * (2.0 * m0 + m1) / 6.0,
                    c: m0 / 2.0,
                    d: (m1 - m0) / (6.0 * h),
                }
            })
            .collect();
        let mut spline = CubicSpline {
            knots,
            pieces,
            arc: Vec::new(),
        };
        let mut arc = Vec::with_capacity(n);
        arc.push(0.0);
        for k in 0..n - 1 {
            arc.push(arc[k] + spline.piece_length(k, spline.knots[k + 1] - spline.knots[k]));
        }
        spline.arc = arc;
        Some(spline)
    }

    /// Arc length from `u = 0` to `u`: the tabulated length to the piece's knot plus a
    /// Gauss–Legendre integral of the speed over the rest (linear continuation outside).
    pub fn arc_length(&self, u: f64) -> f64 {
        let end = self.param_end();
        if u <= 0.0 {
            return u * self.eval(0.0).1.norm();
        }
        if u >= end {
            return self.arc[self.arc.len() - 1] + (u - end) * self.eval(end).1.norm();
        }
        let k = self.piece_index(u);
        self.arc[k] + self.piece_length(k, u - self.knots[k])
    }

    /// Length of piece `k` from its start to local parameter `t`: two 8-point Gauss panels
    /// (the speed of a cubic piece is smooth: accurate to round-off for pieces of decimetres
    /// to metres).
    fn piece_length(&self, k: usize, t: f64) -> f64 {
        let panel = |a: f64, b: f64| {
            let half = 0.5 * (b - a);
            let mid = 0.5 * (a + b);
            GL8.iter()
                .map(|&(x, w)| w * self.eval_piece(k, mid + half * x).1.norm())
                .sum::<f64>()
                * half
        };
        panel(0.0, 0.5 * t) + panel(0.5 * t, t)
    }

    fn piece_index(&self, u: f64) -> usize {
        self.knots
            .partition_point(|&x| x <= u)
            .saturating_sub(1)
            .min(self.pieces.len() - 1)
    }

    /// The parameter range end `U` (total chord length); the curve's own part is `[0, U]`.
    pub fn param_end(&self) -> f64 {
        *self.knots.last().unwrap_or(&0.0)
    }

    /// The knot parameters (cumulative chord lengths).
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// Point, first and second derivative with respect to the parameter at `u`
    /// (linear continuation outside `[0, U]`).
    pub fn eval(&self, u: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let end = self.param_end();
        if u < 0.0 {
            let (p, d1, _) = self.eval_piece(0, 0.0);
            return (p + d1 * u, d1, Vector3::zeros());
        }
        if u > end {
            let last = self.pieces.len() - 1;
            let (p, d1, _) = self.eval_piece(last, end - self.knots[last]);
            return (p + d1 * (u - end), d1, Vector3::zeros());
        }
        let k = self
            .knots
            .partition_point(|&x| x <= u)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        self.eval_piece(k, u - self.knots[k])
    }

    fn eval_piece(&self, k: usize, t: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let q = &self.pieces[k];
        let p = q.a + t * (q.b + t * (q.c + t * q.d));
        let d1 = q.b + t * (2.0 * q.c + 3.0 * t * q.d);
        let d2 = 2.0 * q.c + 6.0 * t * q.d;
        (p, d1, d2)
    }
}

/// Gauss–Legendre nodes and weights on [-1, 1], 8 points (exact for degree 15).
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887),
    (-0.183_434_642_495_650, 0.362_683_783_378_362),
    (0.183_434_642_495_650, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Second derivatives `M_k` of the natural spline (`M_0 = M_{n-1} = 0`), by the Thomas
/// algorithm on the tridiagonal continuity system.
fn second_derivatives(knots: &[f64], points: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let n = points.len();
    let mut m = vec![Vector3::zeros(); n];
    if n < 3 {
        return m;
    }
    // Interior equations k = 1..n-2:
    // h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (slope_k - slope_{k-1}).
    let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    let slope: Vec<Vector3<f64>> = (0..n - 1)
        .map(|k| (points[k + 1] - points[k]) / h[k])
        .collect();
    let mut diag = vec![0.0; n];
    let mut rhs = vec![Vector3::zeros(); n];
    for k in 1..n - 1 {
        diag[k] = 2.0 * (h[k - 1] + h[k]);
        rhs[k] = 6.0 * (slope[k] - slope[k - 1]);
    }
    for k in 2..n - 1 {
        let w = h[k - 1] / diag[k - 1];
        diag[k] -= w * h[k - 1];
        let prev = rhs[k - 1];
        rhs[k] -= w * prev;
    }
    for k in (1..n - 1).rev() {
        let upper = if k + 1 < n - 1 {
            h[k] * m[k + 1]
        } else {
            Vector3::zeros()
        };
        m[k] = (rhs[k] - upper) / diag[k];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_knots_and_is_c2() {
        let pts: Vec<Vector3<f64>> = (0..7)
            .map(|k| {
                let z = k as f64;
                Vector3::new((0.7 * z).sin(), 0.3 * z * z / 10.0, z)
            })
            .collect();
        let s = CubicSpline::through(&pts).unwrap();
        for (k, p) in pts.iter().enumerate() {
            assert!((s.eval(s.knots()[k]).0 - p).norm() < 1e-13);
        }
        // Continuity of first and second derivatives across interior knots.
        for &u in &s.knots()[1..s.knots().len() - 1] {
            let (pa, d1a, d2a) = s.eval(u - 1e-9);
            let (pb, d1b, d2b) = s.eval(u + 1e-9);
            assert!((pa - pb).norm() < 1e-8);
            assert!((d1a - d1b).norm() < 1e-7);
            assert!((d2a - d2b).norm() < 1e-6);
        }
        // Natural end conditions.
        assert!(s.eval(0.0).2.norm() < 1e-12);
        assert!(s.eval(s.param_end()).2.norm() < 1e-12);
    }

    #[test]
    fn reproduces_a_straight_line_exactly() {
        let pts: Vec<Vector3<f64>> = (0..5)
            .map(|k| Vector3::new(0.1, 0.2, 0.3) * k as f64)
            .collect();
        let s = CubicSpline::through(&pts).unwrap();
        let dir = Vector3::new(0.1, 0.2, 0.3).normalize();
        for i in 0..40 {
            let u = -1.0 + 0.1 * i as f64;
            let (p, d1, d2) = s.eval(u);
            assert!((p - dir * u).norm() < 1e-14);
            assert!((d1 - dir).norm() < 1e-14);
            assert!(d2.norm() < 1e-13);
        }
    }

    #[test]
    fn rejects_degenerate_input() {
        assert!(CubicSpline::through(&[Vector3::zeros()]).is_none());
        assert!(CubicSpline::through(&[Vector3::zeros(), Vector3::zeros()]).is_none());
        assert!(
            CubicSpline::through(&[Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 1.0)]).is_none()
        );
    }
}
