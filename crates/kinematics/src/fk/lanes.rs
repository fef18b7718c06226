//! Four forward-kinematics solves at once: [`newton`]'s iteration, lane by lane.
//!
//! Each lane of [`newton4`] carries one row (six lengths and a guess) through the same
//! operations as [`newton`], in the same order and with the same roundings: the leg
//! equations of seed eqs. (2)–(3), the Newton step by elimination of the translation
//! ([`super::legsolve`]) and the exact update on SO(3). Written on four-wide arrays, the
//! compiler turns them into vector instructions (256-bit ones where the processor has
//! them, detected at run time): four independent rows cost about what two did one at a time
//! (`stewart bench`: `fk_newton4_warm_ns` against `fk_newton_warm_ns`).
//!
//! The lanes run in lockstep on the common path of a warm start: full Newton steps, each
//! accepted by the line search's first test, rotations small enough for the series of the
//! exponential map, the elimination well posed. A lane that leaves that path (a step the
//! line search would shorten, a nearly singular triple of legs, a large rotation, the
//! iteration limit, an invalid input) is handed to [`newton`] itself from its own guess.
//! Either way a lane's result is bit for bit [`newton`]'s (tested).

// Lane loops are indexed: the form the compiler turns into vector instructions.
#![allow(clippy::needless_range_loop)]

use super::legsolve::MIN_VOLUME;
use super::newton::{exp_series, FkError, FkSolution, NewtonOptions};
use super::{check_lengths, effective_tolerance, newton};
use crate::Geometry;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// Rows solved at once by [`newton4`].
pub const LANES: usize = 4;

/// Four `f64`, one per lane. Every operation is the IEEE operation of each lane: no fused
/// multiply–add, no reassociation, so a lane rounds exactly as the scalar code does.
#[derive(Clone, Copy)]
struct F4([f64; LANES]);

impl F4 {
    #[inline(always)]
    fn splat(v: f64) -> F4 {
        F4([v; LANES])
    }
    #[inline(always)]
    fn zip(self, o: F4, f: impl Fn(f64, f64) -> f64) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = f(self.0[k], o.0[k]);
        }
        F4(r)
    }
    #[inline(always)]
    fn sqrt(self) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = self.0[k].sqrt();
        }
        F4(r)
    }
    #[inline(always)]
    fn abs(self) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = self.0[k].abs();
        }
        F4(r)
    }
    /// Lane by lane, `if pick { a } else { b }`.
    #[inline(always)]
    fn select(pick: [bool; LANES], a: F4, b: F4) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = if pick[k] { a.0[k] } else { b.0[k] };
        }
        F4(r)
    }
    #[inline(always)]
    fn test(self, o: F4, f: impl Fn(f64, f64) -> bool) -> [bool; LANES] {
        let mut r = [false; LANES];
        for k in 0..LANES {
            r[k] = f(self.0[k], o.0[k]);
        }
        r
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl std::ops::$tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl std::ops::Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        let mut r = [0.0; LANES];
        for k in 0..LANES {
            r[k] = -self.0[k];
        }
        F4(r)
    }
}

/// A vector of each lane, with nalgebra's formulas for `Vector3` (cross products, and
/// dot products summed `(x + y) + z`).
#[derive(Clone, Copy)]
struct V3 {
    x: F4,
    y: F4,
    z: F4,
}

impl V3 {
    const ZERO: V3 = V3 {
        x: F4([0.0; LANES]),
        y: F4([0.0; LANES]),
        z: F4([0.0; LANES]),
    };
    #[inline(always)]
    fn splat(v: &crate::Vector3<f64>) -> V3 {
        V3 {
            x: F4::splat(v.x),
            y: F4::splat(v.y),
            z: F4::splat(v.z),
        }
    }
    #[inline(always)]
    fn add(&self, o: &V3) -> V3 {
        V3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    fn sub(&self, o: &V3) -> V3 {
        V3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    #[inline(always)]
    fn scale(&self, s: F4) -> V3 {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    #[inline(always)]
    fn dot(&self, o: &V3) -> F4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    fn cross(&self, o: &V3) -> V3 {
        V3 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
}

/// A quaternion of each lane, `w + i + j + k` as nalgebra stores it.
#[derive(Clone, Copy)]
struct Q4 {
    i: F4,
    j: F4,
    k: F4,
    w: F4,
}

impl Q4 {
    /// `UnitQuaternion::new_normalize` of each lane: every coordinate divided by the norm
    /// `√((i² + k²) + (j² + w²))`, summed in nalgebra's order for four coordinates.
    #[inline(always)]
    fn normalized(&self) -> Q4 {
        let n = ((self.i * self.i + self.k * self.k) + (self.j * self.j + self.w * self.w)).sqrt();
        Q4 {
            i: self.i / n,
            j: self.j / n,
            k: self.k / n,
            w: self.w / n,
        }
    }

    /// `self * rhs`, nalgebra's product term by term.
    #[inline(always)]
    fn mul(&self, r: &Q4) -> Q4 {
        let s = self;
        Q4 {
            w: s.w * r.w - s.i * r.i - s.j * r.j - s.k * r.k,
            i: s.w * r.i + s.i * r.w + s.j * r.k - s.k * r.j,
            j: s.w * r.j - s.i * r.k + s.j * r.w + s.k * r.i,
            k: s.w * r.k + s.i * r.j - s.j * r.i + s.k * r.w,
        }
    }

    /// The rotation matrix of `self`, row by row, with nalgebra's entries.
    #[inline(always)]
    fn rotation(&self) -> [[F4; 3]; 3] {
        let (i, j, k, w) = (self.i, self.j, self.k, self.w);
        let two = F4::splat(2.0);
        let (ww, ii, jj, kk) = (w * w, i * i, j * j, k * k);
        let ij = i * j * two;
        let wk = w * k * two;
        let wj = w * j * two;
        let ik = i * k * two;
        let jk = j * k * two;
        let wi = w * i * two;
        [
            [ww + ii - jj - kk, ij - wk, wj + ik],
            [wk + ij, ww - ii + jj - kk, jk - wi],
            [ik - wj, wi + jk, ww - ii - jj + kk],
        ]
    }
}

/// `rot · b` as nalgebra sums it: `(R_i0 b_x + R_i1 b_y) + R_i2 b_z` for each row `i`.
#[inline(always)]
fn rotate(rot: &[[F4; 3]; 3], b: &V3) -> V3 {
    let row = |r: &[F4; 3]| r[0] * b.x + r[1] * b.y + r[2] * b.z;
    V3 {
        x: row(&rot[0]),
        y: row(&rot[1]),
        z: row(&rot[2]),
    }
}

/// The six leg equations of each lane (see `LegEquations` in [`super::newton`]).
#[derive(Clone, Copy)]
struct Legs4 {
    r: [V3; 6],
    m: [V3; 6],
    c: [F4; 6],
    f: [F4; 6],
    y: [F4; 6],
    merit: F4,
}

impl Legs4 {
    const ZERO: Legs4 = Legs4 {
        r: [V3::ZERO; 6],
        m: [V3::ZERO; 6],
        c: [F4([0.0; LANES]); 6],
        f: [F4([0.0; LANES]); 6],
        y: [F4([0.0; LANES]); 6],
        merit: F4([0.0; LANES]),
    };

    #[inline(always)]
    fn evaluate(&mut self, frame: &Frame, lengths: &[F4; 6], t: &V3, q: &Q4) {
        let rot = q.rotation();
        self.merit = F4::splat(0.0);
        for i in 0..6 {
            let p = rotate(&rot, &frame.platform[i]);
            let r = t.add(&p).sub(&frame.base[i]);
            // nalgebra's norm: `0 + ((x² + y²) + z²)`, the zero exact for a sum of squares.
            let c = r.dot(&r).sqrt();
            let f = c - lengths[i];
            self.m[i] = p.cross(&r);
            self.r[i] = r;
            self.c[i] = c;
            self.f[i] = f;
            self.y[i] = -c * f;
            self.merit = self.merit + f * f;
        }
    }

    /// `max_i |f_i|`, NaN when a lane is not finite (the scalar fold).
    #[inline(always)]
    fn residual(&self) -> F4 {
        let mut worst = [0.0; LANES];
        for f in &self.f {
            for k in 0..LANES {
                let e = f.0[k].abs();
                let w = worst[k];
                // `e != e`: NaN, which then stays.
                #[allow(clippy::eq_op)]
                let nan = e != e;
                worst[k] = if e > w || nan { e } else { w };
            }
        }
        F4(worst)
    }

    /// The Newton step of each lane by elimination of the translation, and whether it is
    /// the one [`super::legsolve::solve_legs`] gives (else the lane must leave the kernel).
    #[inline(always)]
    fn step(&self) -> ([F4; 6], [bool; LANES]) {
        let (r, c) = (&self.r, &self.c);
        let even = r[2].cross(&r[4]);
        let odd = r[3].cross(&r[5]);
        let (det_even, det_odd) = (r[0].dot(&even), r[1].dot(&odd));
        let (scale_even, scale_odd) = (c[0] * c[2] * c[4], c[1] * c[3] * c[5]);
        let pick_even =
            (det_even.abs() * scale_odd).test(det_odd.abs() * scale_even, |a, b| a >= b);
        let min = F4::splat(MIN_VOLUME);
        let posed_even = det_even.abs().test(min * scale_even, |a, b| a >= b);
        let posed_odd = det_odd.abs().test(min * scale_odd, |a, b| a >= b);
        let any_even = pick_even.iter().any(|&p| p);
        let any_odd = pick_even.iter().any(|&p| !p);
        let x = match (any_even, any_odd) {
            (true, false) => self.eliminate_through::<0>(&even, det_even),
            (false, true) => self.eliminate_through::<1>(&odd, det_odd),
            _ => {
                let a = self.eliminate_through::<0>(&even, det_even);
                let b = self.eliminate_through::<1>(&odd, det_odd);
                std::array::from_fn(|n| F4::select(pick_even, a[n], b[n]))
            }
        };
        let ok = std::array::from_fn(|k| {
            let posed = if pick_even[k] {
                posed_even[k]
            } else {
                posed_odd[k]
            };
            posed && x.iter().all(|v| v.0[k].is_finite())
        });
        (x, ok)
    }

    /// `eliminate_through` of [`super::legsolve`], lane by lane.
    #[inline(always)]
    fn eliminate_through<const O: usize>(&self, k0: &V3, det: F4) -> [F4; 6] {
        let (r, m, y) = (&self.r, &self.m, &self.y);
        let (a, b, e) = (O, O + 2, O + 4);
        let k1 = r[e].cross(&r[a]);
        let k2 = r[a].cross(&r[b]);
        let inv_det = F4::splat(1.0) / det;
        let k = [*k0, k1, k2];
        let (s0, g0) = self.schur_row::<O>(&k, inv_det, (O + 1) % 6);
        let (s1, g1) = self.schur_row::<O>(&k, inv_det, (O + 3) % 6);
        let (s2, g2) = self.schur_row::<O>(&k, inv_det, (O + 5) % 6);
        let e0 = s1.cross(&s2);
        let dtheta = e0
            .scale(g0)
            .add(&s2.cross(&s0).scale(g1))
            .add(&s0.cross(&s1).scale(g2))
            .scale(F4::splat(1.0) / s0.dot(&e0));
        let v0 = y[a] - m[a].dot(&dtheta);
        let v1 = y[b] - m[b].dot(&dtheta);
        let v2 = y[e] - m[e].dot(&dtheta);
        let dt = k0
            .scale(v0)
            .add(&k1.scale(v1))
            .add(&k2.scale(v2))
            .scale(inv_det);
        [dt.x, dt.y, dt.z, dtheta.x, dtheta.y, dtheta.z]
    }

    /// `schur_row` of [`super::legsolve`], lane by lane.
    #[inline(always)]
    fn schur_row<const O: usize>(&self, k: &[V3; 3], inv_det: F4, t: usize) -> (V3, F4) {
        let (r, m, y) = (&self.r, &self.m, &self.y);
        let (a, b, e) = (O, O + 2, O + 4);
        let l0 = r[t].dot(&k[0]) * inv_det;
        let l1 = r[t].dot(&k[1]) * inv_det;
        let l2 = r[t].dot(&k[2]) * inv_det;
        let row = m[t]
            .sub(&m[a].scale(l0))
            .sub(&m[b].scale(l1))
            .sub(&m[e].scale(l2));
        (row, y[t] - l0 * y[a] - l1 * y[b] - l2 * y[e])
    }
}

/// The robot's joints, the same in every lane.
struct Frame {
    base: [V3; 6],
    platform: [V3; 6],
}

/// What [`newton4`] works in: the geometry it solves, its joints in lanes and the two
/// evaluations of the legs it alternates between. Made once for many calls (a block of a
/// batch), so that a call neither rebuilds the joints nor clears 3.5 KB of buffers that
/// every evaluation overwrites anyway.
pub(crate) struct Workspace4<'g> {
    g: &'g Geometry,
    frame: Frame,
    legs: [Legs4; 2],
}

impl<'g> Workspace4<'g> {
    /// The workspace of `g`'s solves.
    pub(crate) fn new(g: &'g Geometry) -> Self {
        Workspace4 {
            g,
            frame: Frame {
                base: (*g.base()).map(|a| V3::splat(&a)),
                platform: (*g.platform()).map(|b| V3::splat(&b)),
            },
            legs: [Legs4::ZERO, Legs4::ZERO],
        }
    }
}

/// What became of a lane.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Lane {
    /// No row in this lane.
    Empty,
    /// Still iterating in the kernel.
    Running,
    /// Converged in the kernel.
    Done(FkSolution),
    /// Left the kernel: solved by [`newton`] from its guess.
    Scalar,
}

impl Lane {
    /// The result of the lane's row (`lengths` from `guess`): the kernel's, else
    /// [`newton`]'s from the guess.
    #[inline(always)]
    pub(crate) fn result(
        self,
        g: &Geometry,
        lengths: &[f64; 6],
        guess: &Isometry3<f64>,
        opts: &NewtonOptions,
    ) -> Result<FkSolution, FkError> {
        match self {
            Lane::Done(s) => Ok(s),
            _ => newton(g, lengths, guess, opts),
        }
    }
}

/// Solves up to four rows at once: lane `k` holds the lengths and guess of a row, or
/// `None`. Each result is exactly what [`newton`] returns for that row (same pose to the
/// last bit, same iterations, same error), and `None` for an empty lane. Allocation-free.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, fk, leg_lengths, pose::from_xyz_rpy_deg};
/// let g = builtin_cpr();
/// let opts = fk::NewtonOptions::default();
/// let truth = from_xyz_rpy_deg([0.05, 0.02, 0.70, 5.0, -4.0, 10.0]);
/// let l = leg_lengths(&g, &truth);
/// let home = g.home_pose();
/// let four = fk::newton4(&g, [Some((&l, &home)), None, Some((&l, &truth)), None], &opts);
/// assert_eq!(four[0], Some(fk::newton(&g, &l, &home, &opts)));
/// assert_eq!(four[1], None);
/// assert_eq!(four[2], Some(fk::newton(&g, &l, &truth, &opts)));
/// ```
pub fn newton4(
    g: &Geometry,
    rows: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES],
    opts: &NewtonOptions,
) -> [Option<Result<FkSolution, FkError>>; LANES] {
    let lane = newton4_in(&mut Workspace4::new(g), rows, opts);
    std::array::from_fn(|k| rows[k].map(|(l, guess)| lane[k].result(g, l, guess, opts)))
}

/// The lanes of [`newton4`] in a workspace kept from call to call (the geometry is the
/// workspace's): a lane [`Lane::Done`] holds its row's result, [`Lane::Scalar`] a row
/// whose result is [`newton`]'s from its guess, [`Lane::Empty`] no row
/// ([`Lane::result`] gives each row's result).
pub(crate) fn newton4_in(
    w: &mut Workspace4,
    rows: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES],
    opts: &NewtonOptions,
) -> [Lane; LANES] {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the processor has the AVX instructions the function is compiled
            // with (detected just above).
            return unsafe { newton4_avx(w, rows, opts) };
        }
    }
    newton4_lanes(w, rows, opts)
}

/// [`newton4_lanes`] compiled with 256-bit vector instructions. The roundings are those
/// of the portable build: Rust never fuses a product with a sum on its own, and every
/// lane operation is the IEEE one (enabling fused multiply–add here would not change
/// that, but writing `mul_add` would). A safe function: only its callers without AVX
/// enabled must vouch for the processor.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn newton4_avx(
    w: &mut Workspace4,
    rows: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES],
    opts: &NewtonOptions,
) -> [Lane; LANES] {
    newton4_lanes(w, rows, opts)
}

/// The kernel: each lane converged in it, or left it (to be solved by [`newton`]).
#[inline(always)]
fn newton4_lanes(
    w: &mut Workspace4,
    rows: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES],
    opts: &NewtonOptions,
) -> [Lane; LANES] {
    let g = w.g;
    let mut lane = [Lane::Empty; LANES];
    let mut tolerance = [0.0; LANES];
    let mut lengths = [F4::splat(1.0); 6];
    let mut t = V3 {
        x: F4::splat(0.0),
        y: F4::splat(0.0),
        z: F4::splat(1.0),
    };
    let mut q_raw = Q4 {
        i: F4::splat(0.0),
        j: F4::splat(0.0),
        k: F4::splat(0.0),
        w: F4::splat(1.0),
    };
    for (k, row) in rows.iter().enumerate() {
        let Some((l, guess)) = row else { continue };
        let v = guess.translation.vector;
        let finite =
            v.iter().all(|x| x.is_finite()) && guess.rotation.coords.iter().all(|x| x.is_finite());
        if check_lengths(l).is_err() || !finite {
            lane[k] = Lane::Scalar;
            continue;
        }
        lane[k] = Lane::Running;
        tolerance[k] = effective_tolerance(g.size(), opts.tolerance, l);
        for (n, &li) in l.iter().enumerate() {
            lengths[n].0[k] = li;
        }
        (t.x.0[k], t.y.0[k], t.z.0[k]) = (v.x, v.y, v.z);
        let u = guess.rotation;
        (q_raw.i.0[k], q_raw.j.0[k], q_raw.k.0[k], q_raw.w.0[k]) = (u.i, u.j, u.k, u.w);
    }
    // Renormalized on entry, as `newton` does.
    let mut q = q_raw.normalized();
    let frame = &w.frame;
    // Each evaluation overwrites every field before it is read.
    let [here, there] = &mut w.legs;
    let (mut cur, mut next) = (here, there);
    cur.evaluate(frame, &lengths, &t, &q);
    for it in 0..=opts.max_iterations {
        let residual = cur.residual();
        let converged = residual.test(F4(tolerance), |r, tol| r <= tol);
        // Renormalized on return, as `newton` does.
        let unit = if converged.contains(&true) {
            q.normalized()
        } else {
            q
        };
        for k in 0..LANES {
            if lane[k] != Lane::Running {
                continue;
            }
            let r = residual.0[k];
            if converged[k] {
                let u = Quaternion::new(unit.w.0[k], unit.i.0[k], unit.j.0[k], unit.k.0[k]);
                let v = nalgebra::Vector3::new(t.x.0[k], t.y.0[k], t.z.0[k]);
                lane[k] = Lane::Done(FkSolution {
                    pose: Isometry3::from_parts(
                        Translation3::from(v),
                        UnitQuaternion::new_unchecked(u),
                    ),
                    iterations: it,
                    residual: r,
                });
            } else if it == opts.max_iterations || !r.is_finite() {
                lane[k] = Lane::Scalar;
            }
        }
        if !lane.contains(&Lane::Running) {
            break;
        }
        let (delta, posed) = cur.step();
        let dt = V3 {
            x: delta[0],
            y: delta[1],
            z: delta[2],
        };
        let dth = V3 {
            x: delta[3],
            y: delta[4],
            z: delta[5],
        };
        // `exp_rotation` by its series: the step of every lane still running must be
        // below its bound.
        let t2 = dth.dot(&dth);
        let series = t2.0.map(exp_series);
        let (c, s) = (F4(series.map(|p| p.0)), F4(series.map(|p| p.1)));
        let v = dth.scale(s);
        let exp = Q4 {
            i: v.x,
            j: v.y,
            k: v.z,
            w: c,
        };
        let t_n = t.add(&dt);
        let q_n = exp.mul(&q);
        next.evaluate(frame, &lengths, &t_n, &q_n);
        let bound = F4::splat(1.0 - 1e-4) * cur.merit;
        for k in 0..LANES {
            if lane[k] != Lane::Running {
                continue;
            }
            let merit = next.merit.0[k];
            let accepted = merit <= bound.0[k] || merit == 0.0;
            if !(posed[k] && t2.0[k] < 1e-4 && accepted) {
                lane[k] = Lane::Scalar;
            }
        }
        (t, q) = (t_n, q_n);
        std::mem::swap(&mut cur, &mut next);
    }
    lane
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{builtin_cpr, leg_lengths, sample};
    use rand::{Rng, SeedableRng};

    /// Rows of the built-in robot: a pose of its workspace and a guess `near` away.
    fn rows(seed: u64, n: usize, near: f64) -> Vec<([f64; 6], Isometry3<f64>)> {
        let g = builtin_cpr();
        let bx = sample::PoseBox::for_geometry(&g);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let truth = sample::workspace_pose(&g, &bx, &mut rng).unwrap();
                let d = near * rng.random_range(0.01..1.0);
                (leg_lengths(&g, &truth), sample::nudged(&truth, d, d))
            })
            .collect()
    }

    /// Runs `rows` of `g` four at a time through the portable kernel and the vector build
    /// and checks every lane against `newton`, bit for bit, and the kernel's choices: a
    /// lane is solved in the kernel exactly when `newton` stays on the common path.
    /// How many lanes the kernel solved.
    fn check(rows: &[([f64; 6], Isometry3<f64>)], empty_every: usize) -> usize {
        check_on(&builtin_cpr(), rows, empty_every)
    }

    fn check_on(g: &Geometry, rows: &[([f64; 6], Isometry3<f64>)], empty_every: usize) -> usize {
        let opts = NewtonOptions::default();
        let mut in_kernel = 0;
        // The vector build in one workspace for all the rows, the portable one in a new
        // workspace each time: what a call leaves in the workspace does not matter.
        let mut reused = Workspace4::new(g);
        for (n, four) in rows.chunks(LANES).enumerate() {
            let lanes: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES] = std::array::from_fn(|k| {
                let empty = empty_every > 0 && (n * LANES + k).is_multiple_of(empty_every);
                four.get(k).filter(|_| !empty).map(|(l, p)| (l, p))
            });
            let lane = newton4_lanes(&mut Workspace4::new(g), lanes, &opts);
            in_kernel += lane.iter().filter(|l| matches!(l, Lane::Done(_))).count();
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the processor has AVX (detected just above).
                let vector = unsafe { newton4_avx(&mut reused, lanes, &opts) };
                assert!(vector == lane, "the vector build chose otherwise");
            }
            let got = newton4(g, lanes, &opts);
            // Compared by their debug text: every bit of every number, NaN equal to NaN.
            let same = |a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| {
                format!("{a:?}") == format!("{b:?}")
            };
            let portable: [Option<_>; LANES] =
                std::array::from_fn(|k| lanes[k].map(|(l, p)| lane[k].result(g, l, p, &opts)));
            assert!(same(&portable, &got), "the vector build differs");
            for k in 0..LANES {
                let want = lanes[k].map(|(l, p)| newton(g, l, p, &opts));
                let common = super::super::newton::COMMON_PATH.get();
                if lanes[k].is_some() {
                    let done = matches!(lane[k], Lane::Done(_));
                    assert_eq!(done, common, "row {}: in the kernel {done}", n * LANES + k);
                }
                assert!(
                    same(&got[k], &want),
                    "row {}: {:?} against {want:?}",
                    n * LANES + k,
                    got[k]
                );
            }
        }
        in_kernel
    }

    #[test]
    fn warm_rows_are_solved_in_the_kernel_bit_for_bit_as_by_newton() {
        let rows = rows(11, 2000, 1e-4);
        let solved = check(&rows, 0);
        // Every such row converges in full steps from so near a guess.
        assert_eq!(solved, rows.len());
    }

    #[test]
    fn far_guesses_and_empty_lanes_give_newtons_results() {
        // Guesses up to 0.05 m and 0.05 rad away: some lanes need the line search or large
        // rotations and leave the kernel, the others stay; every result is newton's.
        let rows = rows(12, 1200, 0.05);
        let solved = check(&rows, 7);
        assert!(
            solved > 100 && solved < 1200 - 1200 / 7,
            "{solved} lanes in the kernel"
        );
    }

    /// Eight rows of `truth`'s lengths, guesses 0.1 to 0.8 mm and mrad from it.
    fn guesses_around(g: &Geometry, truth: &Isometry3<f64>) -> Vec<([f64; 6], Isometry3<f64>)> {
        let lengths = leg_lengths(g, truth);
        (1..=8)
            .map(|k| {
                (
                    lengths,
                    sample::nudged(truth, 1e-4 * k as f64, 1e-4 * k as f64),
                )
            })
            .collect()
    }

    #[test]
    fn lanes_whose_leg_triples_are_coplanar_leave_the_kernel() {
        let (g, truth) = super::super::newton::tests::coplanar_triples();
        // Every lane needs the pivoted elimination: none is solved in the kernel, and
        // every result is newton's.
        assert_eq!(check_on(&g, &guesses_around(&g, &truth), 0), 0);
    }

    #[test]
    fn lanes_whose_triples_are_below_the_volume_bound_leave_the_kernel() {
        // Volumes about 5e-4, under `MIN_VOLUME`: the elimination would still give a
        // usable step, but `newton` takes the pivoted one, so the kernel must not.
        let (g, truth) = super::super::newton::tests::tilted_triples(3.8e-4);
        assert_eq!(check_on(&g, &guesses_around(&g, &truth), 0), 0);
        // Tilted ten times more, the triples are well posed and the kernel solves them.
        let (g, truth) = super::super::newton::tests::tilted_triples(3.8e-3);
        assert_eq!(check_on(&g, &guesses_around(&g, &truth), 0), 8);
    }

    #[test]
    fn a_full_step_the_line_search_would_shorten_leaves_the_kernel() {
        // A pose of the workspace and guesses 0.4 m and 0.5 m beside it: `newton`'s first
        // full step is mostly a translation (its rotation well under the series' bound)
        // and raises the residual, so `newton` halves it; the kernel, which takes full
        // steps only, must hand the lane over rather than go on from the worse point.
        let g = builtin_cpr();
        let truth = Isometry3::from_parts(
            Translation3::new(-0.04301816788888117, 0.04939449850791086, 0.471962002738802),
            UnitQuaternion::new_normalize(Quaternion::new(
                0.9999164615468504,
                0.006117072699084939,
                0.001584917084842332,
                -0.01127561027414984,
            )),
        );
        let lengths = leg_lengths(&g, &truth);
        let guesses = [
            Isometry3::translation(0.0, 0.4, 0.0) * truth,
            Isometry3::translation(0.5, 0.0, 0.0) * truth,
        ];
        let rows: Vec<_> = guesses.iter().map(|p| (lengths, *p)).collect();
        assert_eq!(check_on(&g, &rows, 0), 0);
    }

    #[test]
    fn invalid_rows_get_newtons_errors_beside_valid_ones() {
        let mut rows = rows(13, 8, 1e-3);
        rows[1].0[3] = -0.1;
        rows[2].0[0] = f64::NAN;
        rows[5].1 = Isometry3::translation(f64::INFINITY, 0.0, 0.0);
        rows[6].0 = [0.01, 3.0, 0.01, 3.0, 0.01, 3.0]; // unreachable
        let g = builtin_cpr();
        let opts = NewtonOptions::default();
        check(&rows, 0);
        fn lanes(
            r: &[([f64; 6], Isometry3<f64>)],
        ) -> [Option<(&[f64; 6], &Isometry3<f64>)>; LANES] {
            std::array::from_fn(|k| Some((&r[k].0, &r[k].1)))
        }
        let first = newton4(&g, lanes(&rows[..4]), &opts);
        assert!(matches!(
            first[1],
            Some(Err(FkError::InvalidLength { index: 3, .. }))
        ));
        assert!(first[0].as_ref().unwrap().is_ok() && first[3].as_ref().unwrap().is_ok());
        let second = newton4(&g, lanes(&rows[4..]), &opts);
        assert_eq!(second[1], Some(Err(FkError::InvalidGuess)));
        assert!(
            matches!(second[2], Some(Err(_))),
            "unreachable lengths: {:?}",
            second[2]
        );
    }

    proptest::proptest! {
        /// Any four rows, each a pose of the workspace and a guess up to 0.1 m and 0.1 rad
        /// from it (or a lane left empty): every lane's result is `newton`'s, bit for bit.
        #[test]
        fn any_four_rows_are_newtons(
            seed in 0u64..1_000_000,
            near in proptest::array::uniform4(0.0f64..0.1),
            empty in proptest::array::uniform4(0u8..8),
        ) {
            let g = builtin_cpr();
            let bx = sample::PoseBox::for_geometry(&g);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let rows: Vec<([f64; 6], Isometry3<f64>)> = near
                .iter()
                .map(|&d| {
                    let truth = sample::workspace_pose(&g, &bx, &mut rng).unwrap();
                    (leg_lengths(&g, &truth), sample::nudged(&truth, d, d))
                })
                .collect();
            let opts = NewtonOptions::default();
            let lanes: [Option<(&[f64; 6], &Isometry3<f64>)>; LANES] =
                std::array::from_fn(|k| (empty[k] != 0).then_some((&rows[k].0, &rows[k].1)));
            let got = newton4(&g, lanes, &opts);
            for k in 0..LANES {
                let want = lanes[k].map(|(l, p)| newton(&g, l, p, &opts));
                proptest::prop_assert_eq!(format!("{:?}", got[k]), format!("{want:?}"));
            }
        }
    }
}
