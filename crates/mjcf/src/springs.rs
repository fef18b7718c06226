//! A base held by springs: ring 1 free, hung from nine linear springs.

use nalgebra::{Isometry3, Vector3};
use serde::Serialize;
use stewart_kinematics::Geometry;

use crate::error::{finite, positive, MjcfError};

/// A linear spring between a fixed anchor and a point of ring 1: tension
/// `T = k (ℓ − ℓ₀)` along the line between them (it pushes when `ℓ < ℓ₀`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spring {
    /// Fixed end, in the model frame (ring 1's frame at its design position), m.
    pub anchor: Vector3<f64>,
    /// Moving end, in the ring-1 frame, m.
    pub attachment: Vector3<f64>,
    /// Stiffness `k`, N/m.
    pub stiffness: f64,
    /// Rest length `ℓ₀`, m.
    pub rest_length: f64,
}

impl Spring {
    /// The force of the spring on ring 1 at `base` (the ring-1 pose), with the world
    /// point where it acts: `F = k (ℓ − ℓ₀) d / ℓ`, `d` from the attachment to the anchor.
    pub fn force_on_base(&self, base: &Isometry3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let p = (base * nalgebra::Point3::from(self.attachment)).coords;
        (p, self.force_at(&p))
    }

    /// The force of the spring on ring 1 when its moving end is at the world point `p`
    /// (zero when both ends coincide and the direction is undefined).
    pub fn force_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let d = self.anchor - p;
        let len = d.norm();
        if len > 0.0 {
            d * (self.stiffness * (len - self.rest_length) / len)
        } else {
            Vector3::zeros()
        }
    }
}

/// Frequency of the default springs' vertical mode of the whole mechanism, Hz.
pub const DEFAULT_SPRING_FREQUENCY_HZ: f64 = 2.0;

/// Nine springs holding ring 1: at three points of the ring (on the circle through its
/// joints, 120° apart), one spring against gravity and two across it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BaseSprings {
    /// The springs.
    pub springs: [Spring; 9],
}

impl BaseSprings {
    /// The documented default: with `r` the mean distance of ring 1's joints from their
    /// centroid `c`, `M` the total mass and `g` gravity, the attachments are
    /// `c + r (cos θ, sin θ, 0)` for θ = 0°, 120°, 240°. At each, one spring hangs the
    /// ring from an anchor `r + s` away against gravity, preloaded with `M |g| / 3`, and two
    /// unloaded springs of length `r + s` pull across gravity (radially and tangentially),
    /// where `s = |g| / (2π f)²` is the static stretch. All nine have the stiffness
    /// `k = (2π f)² M / 3`, so that the whole mechanism bounces on them at
    /// `f = 2 Hz` ([`DEFAULT_SPRING_FREQUENCY_HZ`]). Without gravity "up" is ring 1's z.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use stewart_mjcf::BaseSprings;
    /// let g = stewart_kinematics::builtin_cpr();
    /// let s = BaseSprings::default_for(&g, 40.0, &Vector3::new(0.0, 0.0, -9.81)).unwrap();
    /// // At the design position the springs carry the weight.
    /// let lift: f64 = s.springs.iter().map(|k| k.force_on_base(&Isometry3::identity()).1.z).sum();
    /// assert!((lift - 40.0 * 9.81).abs() < 1e-9);
    /// ```
    pub fn default_for(
        g: &Geometry,
        total_mass: f64,
        gravity: &Vector3<f64>,
    ) -> Result<BaseSprings, MjcfError> {
        positive("total mass", total_mass)?;
        finite("gravity", gravity.as_slice())?;
        let a = g.base();
        let centroid = a.iter().sum::<Vector3<f64>>() / 6.0;
        let r = a.iter().map(|p| (p - centroid).norm()).sum::<f64>() / 6.0;
        let omega = 2.0 * std::f64::consts::PI * DEFAULT_SPRING_FREQUENCY_HZ;
        let k = omega * omega * total_mass / 3.0;
        let g_norm = gravity.norm();
        let up = if g_norm > 0.0 {
            -gravity / g_norm
        } else {
            Vector3::z()
        };
        let stretch = g_norm / (omega * omega);
        let length = r + stretch;
        // Two directions across "up".
        let seed = if up.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u1 = (seed - up * up.dot(&seed)).normalize();
        let u2 = up.cross(&u1);
        let mut springs = [Spring {
            anchor: Vector3::zeros(),
            attachment: Vector3::zeros(),
            stiffness: k,
            rest_length: length,
        }; 9];
        for j in 0..3 {
            let theta = (120.0 * j as f64).to_radians();
            let (s, c) = theta.sin_cos();
            let p = centroid + Vector3::new(c, s, 0.0) * r;
            let radial = u1 * c + u2 * s;
            let tangential = u2 * c - u1 * s;
            springs[3 * j] = Spring {
                anchor: p + up * length,
                attachment: p,
                stiffness: k,
                rest_length: r,
            };
            springs[3 * j + 1] = Spring {
                anchor: p + radial * length,
                attachment: p,
                stiffness: k,
                rest_length: length,
            };
            springs[3 * j + 2] = Spring {
                anchor: p + tangential * length,
                attachment: p,
                stiffness: k,
                rest_length: length,
            };
        }
        Ok(BaseSprings { springs })
    }

    /// Checks every spring, naming the offending field (`springs[3].stiffness`).
    pub fn validate(&self) -> Result<(), MjcfError> {
        for (i, s) in self.springs.iter().enumerate() {
            finite(&format!("springs[{i}].anchor"), s.anchor.as_slice())?;
            finite(&format!("springs[{i}].attachment"), s.attachment.as_slice())?;
            positive(&format!("springs[{i}].stiffness"), s.stiffness)?;
            positive(&format!("springs[{i}].rest_length"), s.rest_length)?;
        }
        Ok(())
    }
}
