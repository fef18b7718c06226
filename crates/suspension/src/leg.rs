//! One U–P–S leg: the cylinder on a universal joint at the car, the rod on a spherical
//! joint at the platform, a prismatic joint between them.
//!
//! The leg's two bodies carry 12 velocity coordinates and 12 joint equations (universal
//! 3 + 1, prismatic 5, spherical 3; seed eq. 4, `φ^K`), so with the car and the platform
//! given they have no freedom of their own. Their positions follow in closed form
//! ([`Leg::place`]); their velocities and accelerations follow from the joint rows
//!
//! ```text
//! C q̇_car + D q̇_leg + P q̇_plat = 0,        C q̈_car + D q̈_leg + P q̈_plat = γ
//! ```
//!
//! as `q̇_leg = T [q̇_car; q̇_plat]`, `q̈_leg = T [q̈_car; q̈_plat] + g` with
//! `T = −D⁻¹[C P]` and `g = D⁻¹γ` ([`Leg::reduce`]). This is the block elimination of the
//! leg's multipliers from the Lagrange-multiplier equations of motion.

use crate::body::{Inertia, Snapshot};
use crate::joint_rows::{dot1, dot2, point, spherical, vector, ScalarRow};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Inertia of a leg's two bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegBodies {
    /// The cylinder (moments about its centre of mass in cylinder axes, `z` along the leg).
    pub cylinder: Inertia,
    /// Distance from the universal-joint centre to the cylinder's centre of mass, m.
    pub cylinder_com: f64,
    /// The rod (moments about its centre of mass, `z` along the leg).
    pub rod: Inertia,
    /// Distance from the spherical-joint centre back to the rod's centre of mass, m.
    pub rod_com: f64,
}

/// Where a leg attaches and how its universal joint is oriented.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Universal-joint centre `a'` in the car's body frame, m.
    pub base: Vector3<f64>,
    /// Spherical-joint centre `b'` in the platform's body frame, m.
    pub platform: Vector3<f64>,
    /// First universal-joint axis `h1'` (unit, car frame), perpendicular to the leg at home.
    pub u_axis: Vector3<f64>,
}

/// A leg's geometry at one instant.
#[derive(Clone, Copy, Debug)]
pub struct LegPlacement {
    /// Universal-joint centre, global, m.
    pub a: Vector3<f64>,
    /// Spherical-joint centre, global, m.
    pub b: Vector3<f64>,
    /// Unit vector from `a` to `b`.
    pub axis: Vector3<f64>,
    /// Joint-to-joint length `C_i`, m (seed eq. 3).
    pub length: f64,
    /// Rate of the length, m/s.
    pub rate: f64,
    /// Cylinder and rod rotation (they are equal across the prismatic joint).
    pub rotation: Matrix3<f64>,
}

/// The leg bodies' velocity map and acceleration offset (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct LegReduction {
    /// `q̇_leg = T [q̇_car; q̇_plat]`, with `q̇_leg = [ṙ_cyl; ω'_cyl; ṙ_rod; ω'_rod]`.
    pub t: SMatrix<f64, 12, 12>,
    /// Acceleration offset `g = D⁻¹γ`.
    pub g: SVector<f64, 12>,
    /// Cylinder snapshot with its velocities.
    pub cylinder: Snapshot,
    /// Rod snapshot with its velocities.
    pub rod: Snapshot,
    /// The leg's placement.
    pub placement: LegPlacement,
}

impl Leg {
    /// Joint centres, axis, length and length rate of the leg (seed eqs. 2–3).
    #[inline]
    pub fn place(&self, car: &Snapshot, plat: &Snapshot) -> Option<LegPlacement> {
        let a = car.point(&self.base);
        let b = plat.point(&self.platform);
        let d = b - a;
        let length = d.norm();
        if !(length > 0.0 && length.is_finite()) {
            return None;
        }
        let axis = d / length;
        let rate =
            axis.dot(&(plat.point_velocity(&self.platform) - car.point_velocity(&self.base)));
        let h1 = car.a * self.u_axis;
        let x = h1.cross(&axis);
        let xn = x.norm();
        if xn < 1e-9 {
            return None;
        }
        let x = x / xn;
        let y = axis.cross(&x);
        let rotation = Matrix3::from_columns(&[x, y, axis]);
        Some(LegPlacement {
            a,
            b,
            axis,
            length,
            rate,
            rotation,
        })
    }

    /// Snapshots (at rest) of the cylinder and the rod at a placement.
    pub fn body_positions(pl: &LegPlacement, m: &LegBodies) -> (Snapshot, Snapshot) {
        let cyl = Snapshot {
            r: pl.a + pl.axis * m.cylinder_com,
            a: pl.rotation,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        let rod = Snapshot {
            r: pl.b - pl.axis * m.rod_com,
            a: pl.rotation,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        };
        (cyl, rod)
    }

    /// The 12 joint equations of the leg in the order universal (4), prismatic (5),
    /// spherical (3), for bodies car–cylinder, cylinder–rod, rod–platform.
    pub fn joint_rows(
        &self,
        m: &LegBodies,
        car: &Snapshot,
        cyl: &Snapshot,
        rod: &Snapshot,
        plat: &Snapshot,
    ) -> [ScalarRow; 12] {
        let ex = Vector3::x();
        let ey = Vector3::y();
        let ez = Vector3::z();
        let pa_car = point(car, &self.base);
        let pa_cyl = point(cyl, &Vector3::new(0.0, 0.0, -m.cylinder_com));
        let h1 = vector(car, &self.u_axis);
        let cx = vector(cyl, &ex);
        let cy = vector(cyl, &ey);
        let rz = vector(rod, &ez);
        let ry = vector(rod, &ey);
        let o_cyl = point(cyl, &Vector3::zeros());
        let o_rod = point(rod, &Vector3::zeros());
        let pb_rod = point(rod, &Vector3::new(0.0, 0.0, m.rod_com));
        let pb_plat = point(plat, &self.platform);
        [
            spherical(&pa_car, &pa_cyl, 0),
            spherical(&pa_car, &pa_cyl, 1),
            spherical(&pa_car, &pa_cyl, 2),
            dot1(&h1, &cx),
            dot1(&cx, &rz),
            dot1(&cy, &rz),
            dot1(&cx, &ry),
            dot2(&cx, &o_cyl, &o_rod),
            dot2(&cy, &o_cyl, &o_rod),
            spherical(&pb_rod, &pb_plat, 0),
            spherical(&pb_rod, &pb_plat, 1),
            spherical(&pb_rod, &pb_plat, 2),
        ]
    }

    /// Eliminates the leg bodies: their snapshots with velocities, and `T`, `g`.
    /// `None` when the leg is degenerate (zero length, or its universal joint at its
    /// singular configuration).
    pub fn reduce(&self, m: &LegBodies, car: &Snapshot, plat: &Snapshot) -> Option<LegReduction> {
        let placement = self.place(car, plat)?;
        let (mut cyl, mut rod) = Self::body_positions(&placement, m);
        let rows = self.joint_rows(m, car, &cyl, &rod, plat);
        let (c, d, p) = split_rows(&rows);
        let lu = d.lu();
        let mut cp = SMatrix::<f64, 12, 12>::zeros();
        cp.fixed_view_mut::<12, 6>(0, 0).copy_from(&c);
        cp.fixed_view_mut::<12, 6>(0, 6).copy_from(&p);
        let t = -lu.solve(&cp)?;
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&car.v);
        x.fixed_rows_mut::<3>(3).copy_from(&car.w);
        x.fixed_rows_mut::<3>(6).copy_from(&plat.v);
        x.fixed_rows_mut::<3>(9).copy_from(&plat.w);
        let vl = t * x;
        cyl.v = vl.fixed_rows::<3>(0).into_owned();
        cyl.w = vl.fixed_rows::<3>(3).into_owned();
        rod.v = vl.fixed_rows::<3>(6).into_owned();
        rod.w = vl.fixed_rows::<3>(9).into_owned();
        let rows = self.joint_rows(m, car, &cyl, &rod, plat);
        let gamma = SVector::<f64, 12>::from_fn(|k, _| rows[k].gamma);
        let g = lu.solve(&gamma)?;
        if !t.iter().chain(g.iter()).all(|v| v.is_finite()) {
            return None;
        }
        Some(LegReduction {
            t,
            g,
            cylinder: cyl,
            rod,
            placement,
        })
    }
}

/// Splits the 12 rows into the blocks on the car (`C`), the leg bodies (`D`) and the
/// platform (`P`).
pub fn split_rows(
    rows: &[ScalarRow; 12],
) -> (
    SMatrix<f64, 12, 6>,
    SMatrix<f64, 12, 12>,
    SMatrix<f64, 12, 6>,
) {
    let mut c = SMatrix::<f64, 12, 6>::zeros();
    let mut d = SMatrix::<f64, 12, 12>::zeros();
    let mut p = SMatrix::<f64, 12, 6>::zeros();
    for (k, r) in rows.iter().enumerate() {
        match k {
            0..=3 => {
                c.row_mut(k).copy_from(&r.row_i);
                d.fixed_view_mut::<1, 6>(k, 0).copy_from(&r.row_j);
            }
            4..=8 => {
                d.fixed_view_mut::<1, 6>(k, 0).copy_from(&r.row_i);
                d.fixed_view_mut::<1, 6>(k, 6).copy_from(&r.row_j);
            }
            _ => {
                d.fixed_view_mut::<1, 6>(k, 6).copy_from(&r.row_i);
                p.row_mut(k).copy_from(&r.row_j);
            }
        }
    }
    (c, d, p)
}
