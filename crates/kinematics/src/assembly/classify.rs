//! From homotopy endpoints to poses: normalization, the real test, the complex frame.

use super::quat::{conj, mul};
use super::scaling::Scaled;
use super::solution::ComplexSolution;
use super::study::{dot, Patch, Point, Quat};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use num_complex::Complex64;

/// An endpoint in Study coordinates of the scaled instance, `e·e = 1`, with the sign
/// that makes the largest component of `e` have a non-negative real part.
#[derive(Clone, Copy, Debug)]
pub(super) struct Study {
    pub e: Quat,
    pub g: Quat,
}

impl Study {
    /// `None` when `e·e = 0` (no Euclidean pose; it does not happen for finite solutions of
    /// a real instance, whose `e·e` is that of a rotation).
    pub fn from_point(patch: &Patch, x: &Point) -> Option<Study> {
        let (e, g) = patch.expand(x);
        let ee = dot(&e, &e);
        if !ee.is_finite() || ee.norm() <= 1e-200 {
            return None;
        }
        let mut k = ee.sqrt().inv();
        let big = e.iter().copied().fold(Complex64::new(0.0, 0.0), |m, z| {
            if z.norm() > m.norm() {
                z
            } else {
                m
            }
        });
        if (big * k).re < 0.0 {
            k = -k;
        }
        Some(Study {
            e: e.map(|z| z * k),
            g: g.map(|z| z * k),
        })
    }

    /// Largest imaginary part relative to the largest modulus (at least 1).
    pub fn relative_imaginary(&self) -> f64 {
        let all = self.e.iter().chain(self.g.iter());
        let im = all.clone().map(|z| z.im.abs()).fold(0.0, f64::max);
        let size = all.map(|z| z.norm()).fold(1.0, f64::max);
        im / size
    }

    /// The real parts as a pose of the scaled instance: rotation and translation
    /// `t = 2 g e*`.
    pub fn real_pose(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let e = self.e.map(|z| z.re);
        let g = self.g.map(|z| z.re);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(e[0], e[1], e[2], e[3]));
        let t = Quaternion::new(g[0], g[1], g[2], g[3])
            * Quaternion::new(e[0], e[1], e[2], e[3]).conjugate()
            * 2.0;
        (q, t.imag() / (e.iter().map(|v| v * v).sum::<f64>()))
    }

    /// The solution in the frame of the original instance, with its leg residual.
    pub fn in_original_frame(
        self,
        s: &Scaled,
        base: &[Vector3<f64>; 6],
        platform: &[Vector3<f64>; 6],
        lengths: &[f64; 6],
    ) -> ComplexSolution {
        let e = self.e;
        let ec = conj(&e);
        let rotate = |v: &Vector3<f64>| -> [Complex64; 3] {
            let vq = [0.0, v.x, v.y, v.z].map(|x| Complex64::new(x, 0.0));
            let r = mul(&mul(&e, &vq), &ec);
            [r[1], r[2], r[3]]
        };
        let ts = mul(&self.g, &ec);
        let (ca, cb) = (s.base_centre(), s.platform_centre());
        let rcb = rotate(&cb);
        let t: [Complex64; 3] =
            std::array::from_fn(|k| ts[k + 1] * (2.0 * s.scale) + ca[k] - rcb[k]);
        let tq = [Complex64::new(0.0, 0.0), t[0], t[1], t[2]];
        let g = mul(&tq, &e).map(|z| z * 0.5);
        let mut residual = 0.0f64;
        for i in 0..6 {
            let rb = rotate(&platform[i]);
            let r: [Complex64; 3] = std::array::from_fn(|k| t[k] + rb[k] - base[i][k]);
            let cc = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            let err = (cc - lengths[i] * lengths[i]).norm() / (2.0 * lengths[i]);
            residual = residual.max(err);
        }
        ComplexSolution { e, g, residual }
    }
}
