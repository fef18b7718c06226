//! Cables from a fixed anchor to a point of the car: elastic catenaries with their weight
//! ([`crate::catenary`]), or straight tension-only springs when weightless.
//!
//! A cable of weight `w > 0` per length is solved as Irvine's elastic catenary between the
//! attachment and the anchor at every evaluation (quasi-static: the cable's own inertia is
//! not modelled); it pulls the car along the end tangent with `H ê + V ẑ`. A weightless
//! cable of unstretched length `L_u` and stiffness `k = EA/L_u` pulls along the chord with
//! `T = k (L − L_u)` when `L > L_u` and is slack (`T = 0`) otherwise. Either way the
//! damping is stiffness-proportional: `F_d = β Ḟ_el`, `β` times the rate of the elastic end
//! force along the motion (`β K v` with `K` the cable's full tangent stiffness), which
//! dissipates `β vᵀKv ≥ 0`.

use crate::body::Snapshot;
use crate::catenary::{Catenary, EndForce};
use nalgebra::{Matrix2, Vector2, Vector3};

/// What a cable is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CableKind {
    /// A load-carrying suspension cable from a tower top.
    Suspension,
    /// A pretension stabilizing cable, usually pulling down and out.
    Stabilizing,
}

/// A catenary solution kept as the start of later solves: its span, end force and end
/// stiffness, from which a first-order prediction starts Newton's method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarmStart {
    /// Span `(l, h)`, m.
    pub span: Vector2<f64>,
    /// End force `(H, V)`, N.
    pub force: Vector2<f64>,
    /// `∂(H, V)/∂(l, h)`, N/m.
    pub stiffness: Matrix2<f64>,
}

/// One cable of the built model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cable {
    /// What the cable is for.
    pub kind: CableKind,
    /// Fixed anchor, global, m.
    pub anchor: Vector3<f64>,
    /// Attachment point on the car, car body frame, m.
    pub attachment: Vector3<f64>,
    /// Unstretched length `L_u`, m.
    pub unstretched: f64,
    /// Axial stiffness `EA`, N.
    pub ea: f64,
    /// Weight per unstretched length `w`, N/m (0: a straight spring).
    pub weight: f64,
    /// Stiffness-proportional damping factor `β`, s.
    pub damping: f64,
    /// Where the catenary solves start from (the design solution), if known.
    pub warm: Option<WarmStart>,
}

/// A cable's state at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableState {
    /// Elastic end force on the car (zero when slack), N.
    pub elastic: Vector3<f64>,
    /// Total end force on the car, elastic plus damping, N.
    pub force: Vector3<f64>,
    /// Tension at the car, `|force|` (zero when slack), N.
    pub tension: f64,
    /// Power of the damping force on the car (≤ 0), W.
    pub damping_power: f64,
}

/// Horizontal unit vector `ê`, horizontal distance `l` and height `h` of the anchor seen
/// from the attachment point `p`.
#[inline]
fn span_of(anchor: &Vector3<f64>, p: &Vector3<f64>) -> (Vector3<f64>, f64, f64) {
    let d = anchor - p;
    let l = d.x.hypot(d.y);
    (Vector3::new(d.x / l, d.y / l, 0.0), l, d.z)
}

impl Cable {
    /// The catenary of this cable.
    #[inline]
    pub fn catenary(&self) -> Catenary {
        Catenary {
            unstretched: self.unstretched,
            ea: self.ea,
            weight: self.weight,
        }
    }

    /// The end force of the catenary spanning `(l, h)`, started from the warm start's
    /// first-order prediction.
    #[inline]
    pub fn end_force(&self, l: f64, h: f64) -> Option<EndForce> {
        let cat = self.catenary();
        let start = self.warm.map(|w| {
            let f = w.force + w.stiffness * (Vector2::new(l, h) - w.span);
            (f.x, f.y)
        });
        cat.solve(l, h, start).or_else(|| cat.solve(l, h, None))
    }

    /// The warm start at the car pose `car` (the catenary's solution there).
    pub fn warm_start_at(&self, car: &Snapshot) -> Option<WarmStart> {
        let (_, l, h) = span_of(&self.anchor, &car.point(&self.attachment));
        let f = self.catenary().solve(l, h, None)?;
        Some(WarmStart {
            span: Vector2::new(l, h),
            force: Vector2::new(f.horizontal, f.vertical),
            stiffness: f.flexibility.try_inverse()?,
        })
    }

    /// End forces and tension for the car snapshot; `None` if the catenary has no
    /// solution (a vertical cable, or no convergence).
    #[inline]
    pub fn state(&self, car: &Snapshot) -> Option<CableState> {
        let p = car.point(&self.attachment);
        let v = car.point_velocity(&self.attachment);
        let (elastic, rate) = if self.weight > 0.0 {
            let (e, l, h) = span_of(&self.anchor, &p);
            let f = self.end_force(l, h)?;
            let elastic = e * f.horizontal + Vector3::z() * f.vertical;
            let rate = if self.damping != 0.0 {
                let vh = Vector3::new(v.x, v.y, 0.0);
                let dspan = Vector2::new(-e.dot(&vh), -v.z);
                let df = f.flexibility.try_inverse()? * dspan;
                let de = -(vh - e * e.dot(&vh)) / l;
                e * df.x + de * f.horizontal + Vector3::z() * df.y
            } else {
                Vector3::zeros()
            };
            (elastic, rate)
        } else {
            let d = self.anchor - p;
            let length = d.norm();
            let pull = d / length;
            let stretch = length - self.unstretched;
            if stretch <= 0.0 {
                return Some(CableState {
                    elastic: Vector3::zeros(),
                    force: Vector3::zeros(),
                    tension: 0.0,
                    damping_power: 0.0,
                });
            }
            let k = self.ea / self.unstretched;
            let t = k * stretch;
            let axial = pull.dot(&v);
            let rate = -pull * (k * axial) - (v - pull * axial) * (t / length);
            (pull * t, rate)
        };
        let damping = rate * self.damping;
        let force = elastic + damping;
        Some(CableState {
            elastic,
            force,
            tension: force.norm(),
            damping_power: damping.dot(&v),
        })
    }

    /// The cable's shape from its attachment at the global point `p` to its anchor:
    /// `n ≥ 2` points evenly spaced in unstretched length `s`. A weighted cable's points
    /// are those of its elastic catenary (the span of the catenary's first `s` metres
    /// under the same end force, Irvine's equations in [`crate::catenary`]), a weightless
    /// cable's lie on the chord. `None` when the catenary has no solution.
    ///
    /// ```
    /// use stewart_suspension::cable::{Cable, CableKind};
    /// use nalgebra::Vector3;
    /// let c = Cable {
    ///     kind: CableKind::Suspension,
    ///     anchor: Vector3::new(300.0, 0.0, 200.0),
    ///     attachment: Vector3::zeros(),
    ///     unstretched: 370.0,
    ///     ea: 1.2e9,
    ///     weight: 200.0,
    ///     damping: 0.0,
    ///     warm: None,
    /// };
    /// let pts = c.shape(&Vector3::new(0.0, 0.0, 140.0), 33).unwrap();
    /// // It ends at the anchor and sags below the chord.
    /// assert!((pts[32] - c.anchor).norm() < 1e-6);
    /// let mid_chord = 0.5 * (pts[0] + pts[32]);
    /// assert!(pts[16].z < mid_chord.z - 1.0);
    /// ```
    pub fn shape(&self, p: &Vector3<f64>, n: usize) -> Option<Vec<Vector3<f64>>> {
        let n = n.max(2);
        let last = (n - 1) as f64;
        if self.weight <= 0.0 {
            return Some(
                (0..n)
                    .map(|k| p + (self.anchor - p) * (k as f64 / last))
                    .collect(),
            );
        }
        let (e, l, h) = span_of(&self.anchor, p);
        let f = self.end_force(l, h)?;
        let mut pts = Vec::with_capacity(n);
        pts.push(*p);
        for k in 1..n {
            let part = Catenary {
                unstretched: self.unstretched * k as f64 / last,
                ..self.catenary()
            };
            let (span, _) = part.span(f.horizontal, f.vertical);
            pts.push(p + e * span.x + Vector3::z() * span.y);
        }
        Some(pts)
    }

    /// Elastic and gravitational energy of the cable, J: `Ψ + W z_B` of the catenary
    /// (strain energy plus `∫ w z ds`), or `½ k (L − L_u)²` for a weightless taut cable.
    pub fn energy(&self, car: &Snapshot) -> Option<f64> {
        let p = car.point(&self.attachment);
        if self.weight > 0.0 {
            let (_, l, h) = span_of(&self.anchor, &p);
            let f = self.end_force(l, h)?;
            let cat = self.catenary();
            Some(cat.potential(l, h, &f) + self.weight * self.unstretched * self.anchor.z)
        } else {
            let stretch = (self.anchor - p).norm() - self.unstretched;
            Some(if stretch > 0.0 {
                0.5 * self.ea / self.unstretched * stretch * stretch
            } else {
                0.0
            })
        }
    }
}

/// Ernst's equivalent axial stiffness of a sagging cable, `EA_eff = EA / (1 + (w g l)² EA /
/// (12 T³))`, with `w` the mass per length, `l` the horizontal span and `T` the tension.
///
/// ```
/// use stewart_suspension::cable::ernst_stiffness;
/// // No weight: the elastic stiffness itself.
/// assert_eq!(ernst_stiffness(4e8, 0.0, 9.81, 300.0, 1e5), 4e8);
/// // A heavy, long, lightly loaded cable is far softer than its steel.
/// assert!(ernst_stiffness(4e8, 20.0, 9.81, 300.0, 1e5) < 1e7);
/// ```
pub fn ernst_stiffness(ea: f64, mass_per_length: f64, g: f64, span: f64, tension: f64) -> f64 {
    let wl = mass_per_length * g * span;
    ea / (1.0 + wl * wl * ea / (12.0 * tension * tension * tension))
}
