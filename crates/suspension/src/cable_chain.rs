//! A cable with mass that moves: a lumped-mass chain between two attachment points.
//!
//! The cable of unstretched length `L₀` is cut into `N + 1` equal segments of unstretched
//! length `l₀ = L₀/(N + 1)`; its mass `μ L₀` sits on the `N` interior nodes (`μ l₀` each)
//! and on the two ends (`μ l₀ / 2` each: the fixed end's half goes to its support, the
//! moving end's half belongs to the body that moves it). Point `P₀` is the fixed anchor,
//! `P_{N+1}` the moving attachment (the cabin's hub), whose motion the caller prescribes
//! step by step; the chain returns the force it exerts there.
//!
//! **Forces.** A segment of stretched length `ℓ` has the strain `ε = ℓ/l₀ − 1` and carries
//! the tension (Kelvin–Voigt, tension only)
//!
//! ```text
//! T = EA ε + EA β ε̇   when ε > 0 (clipped at T ≥ 0),    T = 0 when ε ≤ 0 (slack)
//! ```
//!
//! with `β` the retardation time of the axial damper (s). Gravity acts on every node. The
//! wind drags every segment with the cross-flow (normal) part of the relative air velocity,
//! `F = ½ ρ C_d D ℓ |v_n| v_n`, `v_n = (I − t tᵀ)(w − v̄)`, `t` the segment's direction,
//! `v̄` its mean velocity, shared equally by its two end nodes (skin friction along the
//! cable is neglected).
//!
//! **Integrator.** The axial modes of the chain are stiff (a 56 mm strand cut into 16 m
//! segments has its highest axial mode near 70 Hz, `2√(k/m)` with `k = EA/l₀`, which an
//! explicit scheme resolves only below `h = 2/ω ≈ 4.6 ms`, 2.3 ms with twice the nodes)
//! while the cable's motion of interest is below a few hertz. [`CableChain::step`] is the
//! implicit midpoint rule with the elastic forces in *discrete-gradient* form
//! (Gonzalez 1996; Simo & Tarnow 1992): over a step a segment pulls with the secant
//! tension `(φ(ℓ₁) − φ(ℓ₀))/(ℓ₁ − ℓ₀)` of its strain energy `φ` along `d̄/ℓ̄` (`d̄` the
//! mean of its end-to-end vectors, `ℓ̄` the mean of its lengths), gravity, damping and drag
//! at the midpoint. Without damping and drag the step conserves the chain's energy
//! exactly (to the Newton tolerance), whatever the step and through slack and taut
//! phases: it is unconditionally stable and needs no step smaller than what the motion
//! of interest requires (for the cabin: the 5 ms control period; the midpoint rule's
//! frequency error is `(ωh)²/24`, 4e-5 at 1 Hz and 5 ms). The unresolved segment-scale
//! axial modes are not damped by the scheme; the Kelvin–Voigt damper damps them. The
//! step is a Newton iteration on the midpoint velocities with the block-tridiagonal
//! (3×3 blocks) matrix `(2m/h) I + (h/2) K + C` (`K` the tangent stiffness, `C` the
//! damper's) solved by block elimination along the chain: `O(N)` per iteration, into
//! buffers allocated once, so a step allocates nothing.
//!
//! **Energy.** [`CableChain::energy`] is the kinetic, strain and gravitational energy of
//! the interior nodes and the segments; the chain keeps the work done on it by the moving
//! end ([`CableChain::work_end`]) and by damping and drag ([`CableChain::work_nc`]), so
//! that `E − E₀ = W_end + W_nc` holds to the Newton tolerance at every step.
//!
//! **Static state.** [`CableChain::from_catenary`] puts the nodes on Irvine's elastic
//! catenary (the quasi-static cable of [`crate::catenary`]) at their Lagrangian
//! coordinates, then [`CableChain::settle`] moves them to the chain's own discrete
//! equilibrium (Newton on the static equations). The chain's end force (plus the weight
//! of the moving end's half segment) then matches the catenary's `H ê + V ẑ` to `O(N⁻²)`.

use crate::catenary::Catenary;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The constants of a lumped-mass cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainSpec {
    /// Unstretched length `L₀`, m.
    pub unstretched: f64,
    /// Axial stiffness `EA`, N.
    pub ea: f64,
    /// Mass per unstretched length `μ`, kg/m.
    pub mass_per_length: f64,
    /// Retardation time `β` of the axial Kelvin–Voigt damper (`T_d = EA β ε̇`), s.
    pub damping: f64,
    /// Diameter `D` exposed to the wind, m.
    pub diameter: f64,
    /// Drag coefficient `C_d` of the cross flow.
    pub drag_coefficient: f64,
    /// Air density `ρ`, kg/m³.
    pub air_density: f64,
    /// Gravity, m/s² (global).
    pub gravity: Vector3<f64>,
    /// Interior nodes `N` (≥ 1).
    pub nodes: usize,
}

impl ChainSpec {
    /// Unstretched segment length `l₀ = L₀/(N + 1)`, m.
    pub fn segment(&self) -> f64 {
        self.unstretched / (self.nodes + 1) as f64
    }

    /// Mass of an interior node, `μ l₀`, kg.
    pub fn node_mass(&self) -> f64 {
        self.mass_per_length * self.segment()
    }
}

/// Why a chain step or a static solve failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ChainError {
    /// Newton's method did not converge (a non-finite state, or a step far too long).
    #[error("the cable chain's Newton iteration did not converge")]
    NoConvergence,
    /// The catenary of the initial state has no solution.
    #[error("no elastic catenary spans the cable's ends")]
    NoCatenary,
}

/// Newton tolerance on the midpoint velocities, relative to the velocity scale.
const STEP_TOL: f64 = 1e-12;
/// Tolerance of the static solve on the nodes' force balance, relative to the largest
/// tension (or node weight).
const STATIC_TOL: f64 = 1e-13;
/// Most Newton iterations per step or static solve.
const MAX_ITER: usize = 50;

/// A lumped-mass cable: `N` nodes between a fixed anchor and a moving attachment.
#[derive(Clone, Debug)]
pub struct CableChain {
    spec: ChainSpec,
    anchor: Vector3<f64>,
    end: Vector3<f64>,
    end_velocity: Vector3<f64>,
    x: Vec<Vector3<f64>>,
    v: Vec<Vector3<f64>>,
    end_force: Vector3<f64>,
    work_end: f64,
    work_nc: f64,
    // Scratch of the step (allocated once).
    x1: Vec<Vector3<f64>>,
    u: Vec<Vector3<f64>>,
    res: Vec<Vector3<f64>>,
    diag: Vec<Matrix3<f64>>,
    off: Vec<Matrix3<f64>>,
    seg: Vec<Segment>,
}

/// One segment's forces over a step.
#[derive(Clone, Copy, Debug, Default)]
struct Segment {
    /// Force on the segment's second end (`P_{j+1}`); the first end gets its opposite.
    elastic: Vector3<f64>,
    /// Damper force on the second end.
    damper: Vector3<f64>,
    /// Drag on each of the two ends.
    drag: Vector3<f64>,
    /// Twice the derivative of the elastic force with respect to the end-of-step
    /// positions (the tangent stiffness for small steps), and the damper's block.
    k: Matrix3<f64>,
    c: Matrix3<f64>,
}

/// The strain energy `φ(ℓ)` and tension `φ'(ℓ)` of a tension-only segment.
#[inline]
fn strain(ea: f64, l0: f64, l: f64) -> (f64, f64) {
    if l > l0 {
        let e = l - l0;
        (0.5 * ea / l0 * e * e, ea * e / l0)
    } else {
        (0.0, 0.0)
    }
}

/// The secant tension `(φ(ℓ₁) − φ(ℓ₀))/(ℓ₁ − ℓ₀)` (the tension at the mean length when
/// both lengths are taut, or when they are equal).
#[inline]
fn secant_tension(ea: f64, l0: f64, la: f64, lb: f64) -> f64 {
    if (la > l0 && lb > l0) || (la - lb).abs() <= 1e-14 * l0 {
        strain(ea, l0, 0.5 * (la + lb)).1
    } else {
        (strain(ea, l0, lb).0 - strain(ea, l0, la).0) / (lb - la)
    }
}

/// The drag on each end of a still segment `d` in the wind `w`: half of
/// `½ ρ C_d D ℓ |w_n| w_n` (`drag_k = ½ ρ C_d D`), `w_n` the part of `w` across the segment.
#[inline]
fn still_drag(drag_k: f64, d: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    let l = d.norm();
    let t = d / l;
    let vn = w - t * t.dot(w);
    vn * (0.5 * drag_k * l * vn.norm())
}

impl CableChain {
    /// A chain with its nodes at `positions` (interior nodes, from the anchor's side) and
    /// at rest, between `anchor` and `end`.
    ///
    /// # Panics
    /// If `positions.len() != spec.nodes` or `spec.nodes == 0`.
    pub fn new(
        spec: ChainSpec,
        anchor: Vector3<f64>,
        end: Vector3<f64>,
        positions: &[Vector3<f64>],
    ) -> CableChain {
        let n = spec.nodes;
        assert!(n >= 1 && positions.len() == n, "one position per node");
        CableChain {
            spec,
            anchor,
            end,
            end_velocity: Vector3::zeros(),
            x: positions.to_vec(),
            v: vec![Vector3::zeros(); n],
            end_force: Vector3::zeros(),
            work_end: 0.0,
            work_nc: 0.0,
            x1: vec![Vector3::zeros(); n],
            u: vec![Vector3::zeros(); n],
            res: vec![Vector3::zeros(); n],
            diag: vec![Matrix3::zeros(); n],
            off: vec![Matrix3::zeros(); n + 1],
            seg: vec![Segment::default(); n + 1],
        }
    }

    /// A chain on the straight line from `anchor` to `end`, nodes equally spaced, at rest.
    pub fn straight(spec: ChainSpec, anchor: Vector3<f64>, end: Vector3<f64>) -> CableChain {
        let n = spec.nodes;
        let p: Vec<Vector3<f64>> = (1..=n)
            .map(|k| anchor + (end - anchor) * (k as f64 / (n + 1) as f64))
            .collect();
        CableChain::new(spec, anchor, end, &p)
    }

    /// A chain whose nodes lie on the elastic catenary (gravity `spec.gravity`, along
    /// −z) from `end` to `anchor` at their Lagrangian coordinates, at rest: the starting
    /// point of [`CableChain::settle`], which finds the chain's own equilibrium.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use stewart_suspension::cable_chain::{CableChain, ChainSpec};
    /// let spec = ChainSpec { unstretched: 105.0, ea: 1e7, mass_per_length: 2.0, damping: 0.0,
    ///     diameter: 0.02, drag_coefficient: 1.2, air_density: 1.2,
    ///     gravity: Vector3::new(0.0, 0.0, -9.81), nodes: 30 };
    /// let mut c = CableChain::from_catenary(spec, Vector3::new(100.0, 0.0, 20.0), Vector3::zeros()).unwrap();
    /// c.settle().unwrap();
    /// // The settled chain pulls its end as the elastic catenary does, to O(N⁻²) (1.8e-3 at
    /// // 15 nodes, 4.7e-4 at 30, 1.2e-4 at 60), with half the last segment's weight less
    /// // (that half belongs to the body at the end).
    /// use stewart_suspension::catenary::Catenary;
    /// let f = Catenary { unstretched: 105.0, ea: 1e7, weight: 2.0 * 9.81 }
    ///     .solve(100.0, 20.0, None).unwrap();
    /// let half = 0.5 * 2.0 * 9.81 * 105.0 / 31.0;
    /// let e = c.end_force();
    /// assert!((e.x - f.horizontal).abs() < 6e-4 * f.horizontal);
    /// assert!((e.z - (f.vertical + half)).abs() < 6e-4 * f.horizontal);
    /// ```
    ///
    /// The nodes start on the continuous catenary, whose chords are shorter than its arcs:
    /// with a stiff cable that strain error is large (here the start pulls 14 % less than the
    /// equilibrium), so settle before using the chain's forces.
    pub fn from_catenary(
        spec: ChainSpec,
        anchor: Vector3<f64>,
        end: Vector3<f64>,
    ) -> Result<CableChain, ChainError> {
        let g = spec.gravity.norm();
        let cat = Catenary {
            unstretched: spec.unstretched,
            ea: spec.ea,
            weight: spec.mass_per_length * g,
        };
        let d = anchor - end;
        let l = d.x.hypot(d.y);
        let e = Vector3::new(d.x / l, d.y / l, 0.0);
        let f = cat.solve(l, d.z, None).ok_or(ChainError::NoCatenary)?;
        let n = spec.nodes;
        let p: Vec<Vector3<f64>> = (1..=n)
            .map(|k| {
                // Node k (from the anchor) sits at s = (N + 1 − k) l₀ from the end.
                let s = (n + 1 - k) as f64 * spec.segment();
                let part = Catenary {
                    unstretched: s,
                    ..cat
                };
                let (span, _) = part.span(f.horizontal, f.vertical);
                end + e * span.x + Vector3::z() * span.y
            })
            .collect();
        let mut c = CableChain::new(spec, anchor, end, &p);
        c.end_force = c.static_end_force();
        Ok(c)
    }

    /// The constants.
    pub fn spec(&self) -> &ChainSpec {
        &self.spec
    }

    /// Interior node positions, from the anchor's side, m.
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.x
    }

    /// Interior node velocities, m/s.
    pub fn velocities(&self) -> &[Vector3<f64>] {
        &self.v
    }

    /// Sets the node velocities (e.g. an initial disturbance), m/s.
    ///
    /// # Panics
    /// If `v.len()` differs from the number of nodes.
    pub fn set_velocities(&mut self, v: &[Vector3<f64>]) {
        self.v.copy_from_slice(v);
    }

    /// Sets the node positions, m.
    ///
    /// # Panics
    /// If `x.len()` differs from the number of nodes.
    pub fn set_positions(&mut self, x: &[Vector3<f64>]) {
        self.x.copy_from_slice(x);
    }

    /// Moves the moving end to `end` without a step (for a static solve: follow with
    /// [`CableChain::settle_in`]); the nodes stay where they are, m.
    pub fn set_end(&mut self, end: &Vector3<f64>) {
        self.end = *end;
        self.end_velocity = Vector3::zeros();
    }

    /// The fixed anchor, m.
    pub fn anchor(&self) -> Vector3<f64> {
        self.anchor
    }

    /// The moving end's position, m.
    pub fn end(&self) -> Vector3<f64> {
        self.end
    }

    /// The force the chain exerted on the moving end over the last step (its impulse over
    /// the step divided by the step; after construction or [`CableChain::settle`], the
    /// static force), N. It excludes the weight of the end's half segment
    /// (`μ l₀ g / 2`), which the moving body carries as part of its mass.
    pub fn end_force(&self) -> Vector3<f64> {
        self.end_force
    }

    /// The smallest segment tension at the current positions (elastic part), N: zero
    /// when a segment is slack.
    pub fn min_tension(&self) -> f64 {
        let s = &self.spec;
        (0..=s.nodes)
            .map(|j| {
                let d = self.point(&self.x, j + 1, &self.end) - self.point(&self.x, j, &self.end);
                strain(s.ea, s.segment(), d.norm()).1
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Work done on the chain by the moving end since the start, J.
    pub fn work_end(&self) -> f64 {
        self.work_end
    }

    /// Work done on the chain by its damper and the wind since the start, J.
    pub fn work_nc(&self) -> f64 {
        self.work_nc
    }

    fn point(&self, x: &[Vector3<f64>], j: usize, end: &Vector3<f64>) -> Vector3<f64> {
        if j == 0 {
            self.anchor
        } else if j == self.spec.nodes + 1 {
            *end
        } else {
            x[j - 1]
        }
    }

    /// Kinetic, strain and gravitational energy of the interior nodes and the segments
    /// (heights from `z = 0` along `spec.gravity`), J.
    pub fn energy(&self) -> f64 {
        let s = &self.spec;
        let m = s.node_mass();
        let l0 = s.segment();
        let mut e = 0.0;
        for (x, v) in self.x.iter().zip(&self.v) {
            e += 0.5 * m * v.norm_squared() - m * s.gravity.dot(x);
        }
        for j in 0..=s.nodes {
            let d = self.point(&self.x, j + 1, &self.end) - self.point(&self.x, j, &self.end);
            e += strain(s.ea, l0, d.norm()).0;
        }
        e
    }

    /// The force of the last segment on the moving end at the current positions, at rest.
    fn static_end_force(&self) -> Vector3<f64> {
        let s = &self.spec;
        let d = self.end - self.x[s.nodes - 1];
        let l = d.norm();
        -d / l * strain(s.ea, s.segment(), l).1
    }

    /// The force that rounding the positions to the last bit makes in the stiffest
    /// segment (`16 ε (EA/l₀) |x|_max`), N.
    fn rounding_force(&self) -> f64 {
        let reach = self
            .x
            .iter()
            .chain([&self.anchor, &self.end])
            .fold(0.0f64, |a, x| a.max(x.amax()));
        16.0 * f64::EPSILON * self.spec.ea / self.spec.segment() * reach
    }

    /// Tangent stiffness block of a segment with end-to-end vector `d`.
    #[inline]
    fn stiffness(&self, d: &Vector3<f64>) -> Matrix3<f64> {
        let s = &self.spec;
        let l = d.norm();
        let (_, t) = strain(s.ea, s.segment(), l);
        if t <= 0.0 {
            return Matrix3::zeros();
        }
        let u = d / l;
        let uu = u * u.transpose();
        uu * (s.ea / s.segment()) + (Matrix3::identity() - uu) * (t / l)
    }

    /// Solves the symmetric block-tridiagonal system (`diag`; `off[j]` couples nodes
    /// `j − 1` and `j`, `1 ≤ j < N`) for `res` in place by block elimination along the
    /// chain; `diag` is overwritten with the inverses of the pivot blocks. `false` if a
    /// pivot block is singular.
    fn solve_tridiagonal(&mut self) -> bool {
        let n = self.spec.nodes;
        for k in 0..n {
            if k > 0 {
                let l = self.off[k] * self.diag[k - 1];
                self.diag[k] -= l * self.off[k];
                let r = self.res[k - 1];
                self.res[k] -= l * r;
            }
            match self.diag[k].try_inverse() {
                Some(inv) => self.diag[k] = inv,
                None => return false,
            }
        }
        self.res[n - 1] = self.diag[n - 1] * self.res[n - 1];
        for k in (0..n - 1).rev() {
            let r = self.res[k] - self.off[k + 1] * self.res[k + 1];
            self.res[k] = self.diag[k] * r;
        }
        true
    }

    /// Moves the nodes to the chain's static equilibrium under gravity (no wind) with the
    /// ends where they are, by Newton's method from the current positions; the velocities
    /// are zeroed and [`CableChain::end_force`] becomes the static end force.
    pub fn settle(&mut self) -> Result<(), ChainError> {
        self.settle_in(&Vector3::zeros())
    }

    /// As [`CableChain::settle`], in a steady wind `wind` (m/s): the nodes also carry the
    /// drag of the still cable, `½ ρ C_d D ℓ |w_n| w_n` per segment shared by its two ends,
    /// and [`CableChain::end_force`] includes the moving end's share. Newton's method with
    /// the elastic tangent stiffness only (the drag's dependence on the shape is left out
    /// of the Jacobian: linear convergence, at a rate of the drag over the tension).
    pub fn settle_in(&mut self, wind: &Vector3<f64>) -> Result<(), ChainError> {
        let n = self.spec.nodes;
        let drag_k = 0.5 * self.spec.air_density * self.spec.drag_coefficient * self.spec.diameter;
        let windy = drag_k > 0.0 && wind.norm_squared() > 0.0;
        let m = self.spec.node_mass();
        let weight = (m * self.spec.gravity.norm()).max(f64::MIN_POSITIVE);
        let mut last = f64::INFINITY;
        for _ in 0..MAX_ITER {
            for k in 0..n {
                self.res[k] = self.spec.gravity * m;
                self.diag[k] = Matrix3::zeros();
            }
            let mut worst: f64 = 0.0;
            let mut tension: f64 = 0.0;
            for j in 0..=n {
                let p = self.point(&self.x, j, &self.end);
                let q = self.point(&self.x, j + 1, &self.end);
                let d = q - p;
                let l = d.norm();
                let f = -d / l * strain(self.spec.ea, self.spec.segment(), l).1;
                let k = self.stiffness(&d);
                tension = tension.max(f.norm());
                let drag = if windy {
                    still_drag(drag_k, &d, wind)
                } else {
                    Vector3::zeros()
                };
                if j >= 1 {
                    self.res[j - 1] += drag - f;
                    self.diag[j - 1] += k;
                }
                if j < n {
                    self.res[j] += drag + f;
                    self.diag[j] += k;
                }
                self.off[j] = -k;
            }
            for r in &self.res {
                worst = worst.max(r.amax());
            }
            // The force of a position rounded to the last bit, stiffness EA/l₀ times it,
            // bounds what can be reached.
            let tol = (STATIC_TOL * weight.max(tension)).max(self.rounding_force());
            if worst <= tol || (worst <= 1e3 * tol && worst > 0.5 * last) {
                self.v.iter_mut().for_each(|v| *v = Vector3::zeros());
                self.end_force = self.static_end_force();
                if windy {
                    let d = self.end - self.x[n - 1];
                    self.end_force += still_drag(drag_k, &d, wind);
                }
                return Ok(());
            }
            last = worst;
            // K δx = F.
            if !self.solve_tridiagonal() {
                return Err(ChainError::NoConvergence);
            }
            let step = self.res.iter().map(|r| r.amax()).fold(0.0, f64::max);
            // Limit a step to a tenth of a segment so that a slack start cannot overshoot.
            let limit = 0.1 * self.spec.segment();
            let a = if step > limit { limit / step } else { 1.0 };
            for k in 0..n {
                self.x[k] += self.res[k] * a;
            }
            if !self.x.iter().all(|x| x.iter().all(|c| c.is_finite())) {
                return Err(ChainError::NoConvergence);
            }
        }
        Err(ChainError::NoConvergence)
    }

    /// The segments' forces and blocks for the step from the positions `self.x` to `x1`
    /// with the midpoint velocities `self.u`, the end moving from `self.end` to `end1` at
    /// `end_velocity`, in the wind `wind`.
    fn segments(&mut self, end1: &Vector3<f64>, end_velocity: &Vector3<f64>, wind: &Vector3<f64>) {
        let s = self.spec;
        let l0 = s.segment();
        let n = s.nodes;
        let drag_k = 0.5 * s.air_density * s.drag_coefficient * s.diameter;
        for j in 0..=n {
            let (p0, q0) = (
                self.point(&self.x, j, &self.end),
                self.point(&self.x, j + 1, &self.end),
            );
            let (p1, q1) = (
                self.point(&self.x1, j, end1),
                self.point(&self.x1, j + 1, end1),
            );
            let (d0, d1) = (q0 - p0, q1 - p1);
            let (la, lb) = (d0.norm(), d1.norm());
            let dm = 0.5 * (d0 + d1);
            let lbar = 0.5 * (la + lb);
            let t_dg = secant_tension(s.ea, l0, la, lb);
            let elastic = -dm * (t_dg / lbar);
            // The derivative of the discrete-gradient force on the second end with respect
            // to the end-of-step relative position d₁: −∂F/∂d₁ = a d̄ u₁ᵀ + (T/2ℓ̄) I,
            // u₁ = d₁/ℓ₁, a = (∂T/∂ℓ₁ − T/(2ℓ̄))/ℓ̄. The same block couples both ends.
            let dt_dlb = if (lb - la).abs() <= 1e-9 * l0 {
                if lbar > l0 {
                    0.5 * s.ea / l0
                } else {
                    0.0
                }
            } else {
                (strain(s.ea, l0, lb).1 - t_dg) / (lb - la)
            };
            let u1 = d1 / lb;
            let kdg = dm * u1.transpose() * ((dt_dlb - 0.5 * t_dg / lbar) / lbar)
                + Matrix3::identity() * (0.5 * t_dg / lbar);
            let lm = dm.norm();
            let tdir = dm / lm;
            let vel = |k: usize| -> Vector3<f64> {
                if k == 0 {
                    Vector3::zeros()
                } else if k == n + 1 {
                    *end_velocity
                } else {
                    self.u[k - 1]
                }
            };
            let (vp, vq) = (vel(j), vel(j + 1));
            let rel = vq - vp;
            let mut damper = Vector3::zeros();
            let mut c = Matrix3::zeros();
            if s.damping > 0.0 && lm > l0 {
                let cd = s.ea * s.damping / l0;
                let td = (cd * tdir.dot(&rel)).max(-t_dg * lm / lbar);
                damper = -tdir * td;
                c = tdir * tdir.transpose() * cd;
            }
            let mut drag = Vector3::zeros();
            if drag_k > 0.0 {
                let vr = wind - 0.5 * (vp + vq);
                let vn = vr - tdir * tdir.dot(&vr);
                drag = vn * (0.5 * drag_k * lm * vn.norm());
            }
            self.seg[j] = Segment {
                elastic,
                damper,
                drag,
                k: kdg * 2.0,
                c,
            };
        }
    }

    /// Advances the chain by `h` while the moving end goes in a straight line from its
    /// current position to `end1` (velocity `(end1 − end)/h` over the step), in the
    /// uniform wind `wind` (m/s). Allocates nothing.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use stewart_suspension::cable_chain::{CableChain, ChainSpec};
    /// let spec = ChainSpec { unstretched: 100.0, ea: 1e6, mass_per_length: 1.0, damping: 0.0,
    ///     diameter: 0.0, drag_coefficient: 0.0, air_density: 0.0,
    ///     gravity: Vector3::zeros(), nodes: 9 };
    /// // A taut string (1 % strain, T = 1e4 N) plucked in its first mode.
    /// let end = Vector3::new(101.0, 0.0, 0.0);
    /// let mut c = CableChain::straight(spec, Vector3::zeros(), end);
    /// let v: Vec<_> = (1..=9).map(|k| Vector3::new(0.0, 0.0, 0.1 * (k as f64 * 0.1 * std::f64::consts::PI).sin())).collect();
    /// c.set_velocities(&v);
    /// let e0 = c.energy();
    /// for _ in 0..1000 { c.step(0.01, &end, &Vector3::zeros()).unwrap(); }
    /// assert!((c.energy() - e0).abs() < 1e-9 * e0);
    /// ```
    pub fn step(
        &mut self,
        h: f64,
        end1: &Vector3<f64>,
        wind: &Vector3<f64>,
    ) -> Result<(), ChainError> {
        let n = self.spec.nodes;
        let m = self.spec.node_mass();
        let g = self.spec.gravity;
        let end_velocity = (end1 - self.end) / h;
        let mut vscale = end_velocity.amax();
        for k in 0..n {
            self.u[k] = self.v[k];
            vscale = vscale.max(self.v[k].amax());
        }
        // The velocity error of rounded positions (the rounding force over the
        // iteration matrix's mass term) bounds what can be reached.
        let floor = self.rounding_force() * h / (2.0 * m);
        let tol = (STEP_TOL * (vscale + self.spec.segment() / h * 1e-3)).max(floor);
        let mut converged = false;
        let mut last = f64::INFINITY;
        for _ in 0..MAX_ITER {
            for k in 0..n {
                self.x1[k] = self.x[k] + self.u[k] * h;
            }
            self.segments(end1, &end_velocity, wind);
            // Residual R = (2m/h)(u − v) − F and the blocks of its Jacobian.
            for k in 0..n {
                self.res[k] = g * m - (self.u[k] - self.v[k]) * (2.0 * m / h);
                self.diag[k] = Matrix3::identity() * (2.0 * m / h);
            }
            for j in 0..=n {
                let sg = self.seg[j];
                let f = sg.elastic + sg.damper;
                let blk = sg.k * (0.5 * h) + sg.c;
                if j >= 1 {
                    self.res[j - 1] += sg.drag - f;
                    self.diag[j - 1] += blk;
                }
                if j < n {
                    self.res[j] += sg.drag + f;
                    self.diag[j] += blk;
                }
                self.off[j] = -blk;
            }
            if !self.solve_tridiagonal() {
                return Err(ChainError::NoConvergence);
            }
            let mut du: f64 = 0.0;
            for k in 0..n {
                self.u[k] += self.res[k];
                du = du.max(self.res[k].amax());
            }
            if !du.is_finite() {
                return Err(ChainError::NoConvergence);
            }
            // Converged at the tolerance, or at rounding level (no more progress once
            // below a thousand times the tolerance).
            if du <= tol || (du <= 1e3 * tol && du > 0.5 * last) {
                converged = true;
                break;
            }
            last = du;
        }
        if !converged {
            return Err(ChainError::NoConvergence);
        }
        // The forces of the converged midpoint (re-evaluated at the final u).
        for k in 0..n {
            self.x1[k] = self.x[k] + self.u[k] * h;
        }
        self.segments(end1, &end_velocity, wind);
        let last = self.seg[n];
        let on_end = last.elastic + last.damper + last.drag;
        let mut w_nc = (last.damper + last.drag).dot(&(end_velocity * h));
        for j in 0..=n {
            let sg = self.seg[j];
            if j >= 1 {
                w_nc += (sg.drag - sg.damper).dot(&(self.u[j - 1] * h));
            }
            if j < n {
                w_nc += (sg.drag + sg.damper).dot(&(self.u[j] * h));
            }
        }
        for k in 0..n {
            self.v[k] = self.u[k] * 2.0 - self.v[k];
            self.x[k] = self.x1[k];
        }
        self.work_end -= on_end.dot(&(end1 - self.end));
        self.work_nc += w_nc;
        self.end_force = on_end;
        self.end = *end1;
        self.end_velocity = end_velocity;
        Ok(())
    }

    /// The tangent stiffness matrix of the interior nodes (`3N × 3N`, ends held) at the
    /// current positions, N/m: the linearization for modal analysis (not for the steps).
    pub fn stiffness_matrix(&self) -> DMatrix<f64> {
        self.assembled(|c, d| c.stiffness(d))
    }

    /// The Kelvin–Voigt damper's matrix of the interior nodes (`3N × 3N`, ends held) at
    /// the current positions, `EA β / l₀ t tᵀ` per taut segment, N·s/m.
    pub fn damping_matrix(&self) -> DMatrix<f64> {
        self.assembled(|c, d| c.damper(d))
    }

    /// The stiffness and damper blocks of the last segment (the one that meets the moving
    /// end) at the current positions: the end's force changes by `−K (δx_end − δx_N)` and
    /// `−C (δv_end − δv_N)`, N/m and N·s/m.
    pub fn end_blocks(&self) -> (Matrix3<f64>, Matrix3<f64>) {
        let d = self.end - self.x[self.spec.nodes - 1];
        (self.stiffness(&d), self.damper(&d))
    }

    /// The damper block of a segment with end-to-end vector `d`.
    fn damper(&self, d: &Vector3<f64>) -> Matrix3<f64> {
        let s = &self.spec;
        let l = d.norm();
        if s.damping <= 0.0 || l <= s.segment() {
            return Matrix3::zeros();
        }
        let t = d / l;
        t * t.transpose() * (s.ea * s.damping / s.segment())
    }

    fn assembled(&self, block: impl Fn(&Self, &Vector3<f64>) -> Matrix3<f64>) -> DMatrix<f64> {
        let n = self.spec.nodes;
        let mut k = DMatrix::zeros(3 * n, 3 * n);
        for j in 0..=n {
            let d = self.point(&self.x, j + 1, &self.end) - self.point(&self.x, j, &self.end);
            let b = block(self, &d);
            let idx = [j.checked_sub(1), (j < n).then_some(j)];
            for a in idx.iter().flatten() {
                for c in idx.iter().flatten() {
                    let sign = if a == c { 1.0 } else { -1.0 };
                    let mut view = k.fixed_view_mut::<3, 3>(3 * a, 3 * c);
                    view += b * sign;
                }
            }
        }
        k
    }

    /// The natural frequencies (Hz, ascending) and mass-normalized mode shapes (columns,
    /// `3N` rows: node by node) of the chain linearized about its current positions with
    /// the ends held.
    pub fn modes(&self) -> (Vec<f64>, DMatrix<f64>) {
        let m = self.spec.node_mass();
        let k = self.stiffness_matrix() / m;
        let dim = k.nrows();
        let eig = k.symmetric_eigen();
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let freqs = order
            .iter()
            .map(|&i| eig.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        let shapes = DMatrix::from_fn(dim, order.len(), |r, c| {
            eig.eigenvectors[(r, order[c])] / m.sqrt()
        });
        (freqs, shapes)
    }
}
