//! The climber's statics: the leg forces that hold the free ring against gravity, the
//! clamp normal force that keeps the robot on the structure, and the internal forces
//! locked into the legs while both rings are clamped.
//!
//! Conventions (as in [`stewart_kinematics::statics`]): leg forces are axial, positive in
//! tension (a leg that pulls its two joints together); gravity is the world's `−z` at
//! [`STANDARD_GRAVITY`]. Every figure is
//! quasi-static: the climb's accelerations (≤ 0.1 m/s², 1 % of g) are left out.
//!
//! * **Holding** ([`hold`]). The free ring `F` is in equilibrium under its weight, the
//!   payload if it rides on `F`, its share of each leg's weight and the six axial leg
//!   forces. A leg with spherical or universal joints at both ends and its centre of mass at
//!   the fraction `c` of its length from ring 1 puts the weight `c m g` on its ring-2 joint
//!   and `(1 − c) m g` on its ring-1 joint, plus an axial force (moments about one joint).
//!   With `u_i` the unit vector from the clamped ring's joint to the free ring's joint `p_i`
//!   and `o` the free ring's centre, the equilibrium is
//!
//!   ```text
//!   Σ t_i u_i = F_ext,    Σ (p_i − o) × t_i u_i = M_ext      (A t = w)
//!   ```
//!
//!   the transpose of the leg Jacobian when ring 2 is free (`Jᵀ f = w`).
//! * **Clamping** ([`clamp_load`]). The clamped ring carries the whole robot. Of the
//!   reaction, the force along the structure's axis `F_a` and the torque about it `M_a`
//!   must be carried by friction at the pads (the radial force and the bending moment by the
//!   pads' normal pressure), so with a friction coefficient `μ` and the structure's radius
//!   `r` at the ring the pads must press with a total normal force
//!   `N ≥ √(F_a² + (M_a / r)²) / μ`: `W / μ` for a robot of weight `W` on a vertical trunk.
//! * **Both clamped** ([`fit_up`]). The legs are locked while both rings are clamped, so
//!   the structure is statically indeterminate. The legs still carry the load they held
//!   just before (the ring that has just clamped was hanging on them), and closing the clamp
//!   on a ring that is off the axis by `d` pulls it towards the axis against the legs and
//!   the other clamp. Each clamp is a spring to the structure (translational stiffness `k_c`
//!   in every direction, rotational `k_c r²/2` about the diameters and `k_c r²` about the
//!   axis: pads spread around a circle of radius `r`), each leg an axial spring `k_l`; the
//!   twelve small displacements of the two rings minimize the elastic energy
//!
//!   ```text
//!   ½ x₁ᵀ K_c1 x₁ + ½ (x₂ − e)ᵀ K_c2 (x₂ − e) + ½ Σ k_l (g_iᵀ x)²,
//!   ```
//!
//!   with `e = (−d, 0)` for the ring that clamps, and the legs' force changes are
//!   `k_l g_iᵀ x`, `g_i` the leg-length change per ring twist.

use crate::error::ClimbError;
use crate::rings::Ring;
use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Vector3, Vector6};
use stewart_kinematics::statics::STANDARD_GRAVITY;
use stewart_kinematics::Geometry;

/// The masses, the clamps' friction and the stiffnesses of the climbing robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanics {
    /// Mass of ring 1 and of ring 2 with their clamps, rangers and electronics, kg (centre
    /// of mass at the ring's centre).
    pub ring_kg: [f64; 2],
    /// Mass of one actuator, kg.
    pub leg_kg: f64,
    /// Position of an actuator's centre of mass along it, as a fraction of its length from
    /// its ring-1 (universal) joint.
    pub leg_com_fraction: f64,
    /// Mass of a payload (a tool, a harvester), kg.
    pub payload_kg: f64,
    /// The ring the payload is fixed to.
    pub payload_ring: Ring,
    /// The payload's centre of mass in that ring's frame, m.
    pub payload_offset: [f64; 3],
    /// Coefficient of static friction between the clamp pads and the structure.
    pub clamp_friction: f64,
    /// Translational stiffness of a closed clamp on the structure (pads and bark), N/m.
    pub clamp_stiffness: f64,
    /// Axial stiffness of one actuator, N/m.
    pub leg_stiffness: f64,
}

impl Mechanics {
    /// The built-in robot's mechanics: design estimates, reasoned in `docs/climb.md`
    /// ("Forces and sizing").
    ///
    /// ```
    /// let m = stewart_climb::statics::Mechanics::builtin();
    /// m.validate().unwrap();
    /// assert!((m.total_kg() - 38.0).abs() < 1e-12); // two 10 kg rings, six 3 kg actuators
    /// ```
    pub fn builtin() -> Mechanics {
        Mechanics {
            // A hexagonal frame of 40×40×3 mm aluminium box tube (1.2 kg/m: outer and inner
            // hexagons and six spokes, about 6.2 m), 7.4 kg; three clamp pads with their
            // gear motors, 2.4 kg; rangers and electronics, 0.2 kg.
            ring_kg: [10.0, 10.0],
            // Ball-screw electric actuators of 0.40 m stroke in the 1 kN class weigh 2.5–3.5 kg.
            leg_kg: 3.0,
            // Motor and gearbox at the universal-joint end.
            leg_com_fraction: 0.4,
            payload_kg: 0.0,
            payload_ring: Ring::Two,
            payload_offset: [0.0; 3],
            // Rubber on dry wood: 0.5–0.8 in friction tables; the low end, for wet bark.
            clamp_friction: 0.5,
            // Three 40×40×10 mm pads of 60 Shore A rubber (E ≈ 3.5 MPa): E A / t = 0.56 MN/m
            // each, 1.5 × that across the three pads 120° apart in any radial direction
            // (Σ cos²), 0.84 MN/m; the bark's own compliance in series halves it.
            clamp_stiffness: 4.2e5,
            // A 16 mm ball screw, its nut and bearings: about 20 N/µm.
            leg_stiffness: 2.0e7,
        }
    }

    /// Checks every field; names the first offending one.
    pub fn validate(&self) -> Result<(), ClimbError> {
        use crate::params::*;
        for (k, m) in self.ring_kg.iter().enumerate() {
            MECH_RING_KG.check_as(&format!("mechanics.ring_kg[{k}]"), *m)?;
        }
        MECH_LEG_KG.check(self.leg_kg)?;
        MECH_LEG_COM_FRACTION.check(self.leg_com_fraction)?;
        MECH_PAYLOAD_KG.check(self.payload_kg)?;
        for (k, v) in self.payload_offset.iter().enumerate() {
            MECH_PAYLOAD_OFFSET.check_as(&format!("mechanics.payload_offset[{k}]"), *v)?;
        }
        MECH_CLAMP_FRICTION.check(self.clamp_friction)?;
        MECH_CLAMP_STIFFNESS.check(self.clamp_stiffness)?;
        MECH_LEG_STIFFNESS.check(self.leg_stiffness)?;
        if self.total_kg() > 1e5 {
            return Err(ClimbError::param(
                "mechanics.payload_kg",
                self.payload_kg,
                "makes the robot heavier than 100 t",
            ));
        }
        Ok(())
    }

    /// The whole robot's mass, kg.
    pub fn total_kg(&self) -> f64 {
        self.ring_kg[0] + self.ring_kg[1] + 6.0 * self.leg_kg + self.payload_kg
    }

    /// Mass fixed to `ring` (the ring and the payload if it rides there), kg.
    fn fixed_kg(&self, ring: Ring) -> f64 {
        let own = self.ring_kg[ring.index()];
        if self.payload_ring == ring {
            own + self.payload_kg
        } else {
            own
        }
    }
}

/// The two rings' world poses and the structure where the clamped ring holds it.
#[derive(Debug, Clone, Copy)]
pub struct Stance<'a> {
    /// The robot's joint layout.
    pub geometry: &'a Geometry,
    /// World poses of ring 1 and ring 2.
    pub world: [Isometry3<f64>; 2],
}

impl Stance<'_> {
    fn joints(&self) -> ([Vector3<f64>; 6], [Vector3<f64>; 6]) {
        let (r1, r2) = (&self.world[0], &self.world[1]);
        let (base, platform) = (self.geometry.base(), self.geometry.platform());
        (
            std::array::from_fn(|i| r1.rotation * base[i] + r1.translation.vector),
            std::array::from_fn(|i| r2.rotation * platform[i] + r2.translation.vector),
        )
    }

    fn centre(&self, r: Ring) -> Vector3<f64> {
        self.world[r.index()].translation.vector
    }

    /// The wrench of gravity on the parts fixed to `free` (its ring, the payload if there,
    /// its share of the legs), about its centre, in the world frame.
    fn free_load(&self, m: &Mechanics, free: Ring) -> Vector6<f64> {
        let g = STANDARD_GRAVITY;
        let o = self.centre(free);
        let (a, b) = self.joints();
        let mut f = g * m.fixed_kg(free);
        let mut mo = Vector3::zeros();
        if m.payload_ring == free && m.payload_kg > 0.0 {
            let p =
                self.world[free.index()] * nalgebra::Point3::from(Vector3::from(m.payload_offset));
            mo += (p.coords - o).cross(&(g * m.payload_kg));
        }
        let (joints, share) = match free {
            Ring::One => (a, 1.0 - m.leg_com_fraction),
            Ring::Two => (b, m.leg_com_fraction),
        };
        for p in joints {
            let w = g * (m.leg_kg * share);
            f += w;
            mo += (p - o).cross(&w);
        }
        Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
    }

    /// The wrench of gravity on the whole robot about the centre of `about`, world frame.
    fn total_load(&self, m: &Mechanics, about: Ring) -> Vector6<f64> {
        let g = STANDARD_GRAVITY;
        let o = self.centre(about);
        let (a, b) = self.joints();
        let mut f = Vector3::zeros();
        let mut mo = Vector3::zeros();
        let mut add = |p: Vector3<f64>, kg: f64| {
            let w = g * kg;
            f += w;
            mo += (p - o).cross(&w);
        };
        add(self.centre(Ring::One), m.ring_kg[0]);
        add(self.centre(Ring::Two), m.ring_kg[1]);
        let pr = self.world[m.payload_ring.index()]
            * nalgebra::Point3::from(Vector3::from(m.payload_offset));
        add(pr.coords, m.payload_kg);
        for i in 0..6 {
            add(a[i] + (b[i] - a[i]) * m.leg_com_fraction, m.leg_kg);
        }
        Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)
    }

    /// The 6×6 matrix whose column `i` is leg `i`'s unit wrench on `free` about its centre
    /// (`[u_i; (p_i − o) × u_i]`, `u_i` from the other ring's joint to `free`'s), and the
    /// unit vectors `u_i` from ring 1's joints to ring 2's.
    fn leg_wrenches(&self, free: Ring) -> Matrix6<f64> {
        let (a, b) = self.joints();
        let o = self.centre(free);
        let mut m = Matrix6::zeros();
        for i in 0..6 {
            let (p, q) = match free {
                Ring::One => (a[i], b[i]),
                Ring::Two => (b[i], a[i]),
            };
            let u = (p - q).normalize();
            let mo = (p - o).cross(&u);
            m.fixed_view_mut::<3, 1>(0, i).copy_from(&u);
            m.fixed_view_mut::<3, 1>(3, i).copy_from(&mo);
        }
        m
    }
}

/// The leg forces that hold the free ring (`clamped.other()`) against gravity, N, tension
/// positive; `None` at a pose where the legs cannot balance every wrench.
///
/// ```
/// use stewart_climb::{rings::Ring, statics::{hold, Mechanics, Stance}};
/// use stewart_kinematics::builtin_cpr;
/// use nalgebra::Isometry3;
/// let g = builtin_cpr();
/// let st = Stance { geometry: &g, world: [Isometry3::identity(), g.home_pose()] };
/// let m = Mechanics { leg_kg: 0.0, ..Mechanics::builtin() };
/// let f = hold(&st, &m, Ring::One).unwrap();
/// // Symmetric: the six legs share the 10 kg ring's weight, in compression.
/// let uz = g.home_pose().translation.z / stewart_kinematics::leg_lengths(&g, &g.home_pose())[0];
/// for fi in f {
///     assert!((fi + 10.0 * 9.81 / (6.0 * uz)).abs() < 1e-9);
/// }
/// ```
pub fn hold(stance: &Stance<'_>, m: &Mechanics, clamped: Ring) -> Option<[f64; 6]> {
    let free = clamped.other();
    let a = stance.leg_wrenches(free);
    // Σ t_i (−u_i) + F_ext = 0 on the free ring: A t = w_ext.
    let w = stance.free_load(m, free);
    let t = a.lu().solve(&w)?;
    t.iter()
        .all(|v| v.is_finite())
        .then(|| std::array::from_fn(|i| t[i]))
}

/// What the clamped ring's pads must carry ([`clamp_load`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClampLoad {
    /// The weight's component along the structure's axis, N.
    pub axial_force_n: f64,
    /// The weight's torque about the structure's axis, N·m.
    pub axial_torque_nm: f64,
    /// The total normal force the pads must press with so that friction holds, N.
    pub normal_force_n: f64,
}

/// The load on the `clamped` ring's pads when it alone holds the robot on a structure of
/// radius `radius` whose axis there is the unit vector `axis`.
///
/// ```
/// use stewart_climb::{rings::Ring, statics::{clamp_load, Mechanics, Stance}};
/// use stewart_kinematics::builtin_cpr;
/// use nalgebra::{Isometry3, Vector3};
/// let g = builtin_cpr();
/// let st = Stance { geometry: &g, world: [Isometry3::identity(), g.home_pose()] };
/// let m = Mechanics::builtin();
/// let c = clamp_load(&st, &m, Ring::One, &Vector3::z(), 0.2);
/// // Vertical trunk, robot on its axis: N = W / μ.
/// assert!((c.normal_force_n - 38.0 * 9.81 / 0.5).abs() < 1e-9);
/// ```
pub fn clamp_load(
    stance: &Stance<'_>,
    m: &Mechanics,
    clamped: Ring,
    axis: &Vector3<f64>,
    radius: f64,
) -> ClampLoad {
    let w = stance.total_load(m, clamped);
    let fa = w.fixed_rows::<3>(0).dot(axis);
    let ma = w.fixed_rows::<3>(3).dot(axis);
    let tangential = (fa * fa + (ma / radius).powi(2)).sqrt();
    ClampLoad {
        axial_force_n: fa.abs(),
        axial_torque_nm: ma.abs(),
        normal_force_n: tangential / m.clamp_friction,
    }
}

/// The stiffness of a closed clamp about its ring's centre, world frame (see the module
/// documentation).
fn clamp_matrix(k: f64, radius: f64, ring: &Isometry3<f64>) -> Matrix6<f64> {
    let r = ring.rotation.to_rotation_matrix().into_inner();
    let local = Matrix3::from_diagonal(&Vector3::new(
        0.5 * radius * radius,
        0.5 * radius * radius,
        radius * radius,
    )) * k;
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * k));
    c.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(r * local * r.transpose()));
    c
}

/// The change of the six leg forces (N, tension positive) when the ring `clamping` closes
/// its clamp while its centre is off the structure's axis by `offset` (world vector from the
/// axis to the centre) and the other ring is clamped; `radius` is the structure's radius at
/// each ring. `None` when the stiffness system is singular.
///
/// The forces the legs carry while both rings are clamped are this plus the holding forces
/// of the moment before ([`hold`] with the other ring clamped).
///
/// ```
/// use stewart_climb::{rings::Ring, statics::{fit_up, Mechanics, Stance}};
/// use stewart_kinematics::builtin_cpr;
/// use nalgebra::{Isometry3, Vector3};
/// let g = builtin_cpr();
/// let st = Stance { geometry: &g, world: [Isometry3::identity(), g.home_pose()] };
/// let m = Mechanics::builtin();
/// let none = fit_up(&st, &m, Ring::Two, &Vector3::zeros(), [0.2, 0.2]).unwrap();
/// assert!(none.iter().all(|f| f.abs() < 1e-9)); // centred: nothing to pull
/// let off = fit_up(&st, &m, Ring::Two, &Vector3::new(0.002, 0.0, 0.0), [0.2, 0.2]).unwrap();
/// // 2 mm off: the clamp pulls with at most k_c × 2 mm = 840 N, shared by the legs.
/// assert!(off.iter().any(|f| f.abs() > 10.0) && off.iter().all(|f| f.abs() < 840.0));
/// ```
pub fn fit_up(
    stance: &Stance<'_>,
    m: &Mechanics,
    clamping: Ring,
    offset: &Vector3<f64>,
    radius: [f64; 2],
) -> Option<[f64; 6]> {
    let (a, b) = stance.joints();
    let (c1, c2) = (stance.centre(Ring::One), stance.centre(Ring::Two));
    // g_i: the length change of leg i per twist (v₁, ω₁, v₂, ω₂) of the rings.
    let rows: [[f64; 12]; 6] = std::array::from_fn(|i| {
        let u = (b[i] - a[i]).normalize();
        let m1 = (a[i] - c1).cross(&u);
        let m2 = (b[i] - c2).cross(&u);
        [
            -u.x, -u.y, -u.z, -m1.x, -m1.y, -m1.z, u.x, u.y, u.z, m2.x, m2.y, m2.z,
        ]
    });
    let mut k = DMatrix::<f64>::zeros(12, 12);
    for g in &rows {
        for r in 0..12 {
            for c in 0..12 {
                k[(r, c)] += m.leg_stiffness * g[r] * g[c];
            }
        }
    }
    let kc = [
        clamp_matrix(m.clamp_stiffness, radius[0], &stance.world[0]),
        clamp_matrix(m.clamp_stiffness, radius[1], &stance.world[1]),
    ];
    for (n, c) in kc.iter().enumerate() {
        let mut v = k.view_mut((6 * n, 6 * n), (6, 6));
        v += c;
    }
    let ci = clamping.index();
    let e = Vector6::new(-offset.x, -offset.y, -offset.z, 0.0, 0.0, 0.0);
    let load = kc[ci] * e;
    let mut rhs = DVector::<f64>::zeros(12);
    rhs.rows_mut(6 * ci, 6).copy_from(&load);
    let x = k.lu().solve(&rhs)?;
    let df: [f64; 6] = std::array::from_fn(|i| {
        m.leg_stiffness
            * rows[i]
                .iter()
                .zip(x.iter())
                .map(|(g, x)| g * x)
                .sum::<f64>()
    });
    df.iter().all(|v| v.is_finite()).then_some(df)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};
    use stewart_kinematics::{builtin_cpr, statics::gravity_wrench, statics::leg_forces};

    fn tilted_stance(g: &Geometry) -> Stance<'_> {
        let w1 = Isometry3::from_parts(
            Translation3::new(0.2, -0.1, 1.0),
            UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
        );
        let p = Isometry3::from_parts(
            Translation3::new(0.03, -0.02, 0.62),
            UnitQuaternion::from_euler_angles(0.05, 0.04, -0.1),
        );
        Stance {
            geometry: g,
            world: [w1, w1 * p],
        }
    }

    #[test]
    fn ring_two_free_agrees_with_the_jacobian_transpose() {
        // Second formulation: the kinematics crate's Jᵀ f = w in ring 1's frame.
        let g = builtin_cpr();
        let st = tilted_stance(&g);
        let m = Mechanics {
            leg_kg: 0.0,
            payload_kg: 4.0,
            payload_offset: [0.3, 0.1, 0.05],
            ..Mechanics::builtin()
        };
        let f = hold(&st, &m, Ring::One).unwrap();
        let kin = st.world[0].inverse() * st.world[1];
        let g1 = st.world[0].rotation.inverse() * STANDARD_GRAVITY;
        let w = gravity_wrench(&kin, 10.0, &Vector3::zeros(), &g1)
            + gravity_wrench(&kin, 4.0, &Vector3::new(0.3, 0.1, 0.05), &g1);
        let reference = leg_forces(&g, &kin, &w).unwrap();
        for i in 0..6 {
            assert!((f[i] - reference[i]).abs() < 1e-9 * reference[i].abs().max(1.0));
        }
    }

    #[test]
    fn holding_forces_do_no_work_in_any_small_motion() {
        // Virtual work: for a small twist δ of the free ring (lengths change δl by finite
        // differences of the inverse kinematics), Σ t_i δl_i = w · δ.
        let g = builtin_cpr();
        let st = tilted_stance(&g);
        let m = Mechanics {
            payload_kg: 2.0,
            payload_ring: Ring::One,
            payload_offset: [0.0, 0.4, -0.1],
            ..Mechanics::builtin()
        };
        for clamped in [Ring::One, Ring::Two] {
            let free = clamped.other();
            let t = hold(&st, &m, clamped).unwrap();
            let w = st.free_load(&m, free);
            let fi = free.index();
            for k in 0..6 {
                let h = 1e-7;
                let mut d = Vector6::zeros();
                d[k] = h;
                let rot = UnitQuaternion::from_scaled_axis(Vector3::new(d[3], d[4], d[5]));
                let o = st.world[fi].translation.vector;
                // Rotate about the ring's centre, then translate.
                let moved = Isometry3::from_parts(
                    Translation3::from(o + Vector3::new(d[0], d[1], d[2])),
                    rot * st.world[fi].rotation,
                );
                let mut w2 = st.world;
                w2[fi] = moved;
                let s2 = Stance {
                    geometry: &g,
                    world: w2,
                };
                let (a0, b0) = st.joints();
                let (a1, b1) = s2.joints();
                // δl_i = [u_i; (p_i − o) × u_i] · δ, so Σ t_i δl_i = (A t) · δ = w · δ.
                let work_legs: f64 = (0..6)
                    .map(|i| t[i] * ((b1[i] - a1[i]).norm() - (b0[i] - a0[i]).norm()))
                    .sum();
                let work_load = w.dot(&d);
                assert!(
                    (work_legs - work_load).abs() < 1e-6 * h * w.norm(),
                    "{clamped:?} {k}: {work_legs} vs {work_load}"
                );
            }
        }
    }

    #[test]
    fn the_clamp_carries_the_whole_weight() {
        // Horizontal structure along x (an elbow's far end): the weight is radial, nothing
        // along the axis; a payload 0.5 m off to the side twists the ring about the axis.
        let g = builtin_cpr();
        let st = Stance {
            geometry: &g,
            world: [Isometry3::identity(), g.home_pose()],
        };
        let m = Mechanics::builtin();
        let c = clamp_load(&st, &m, Ring::One, &Vector3::x(), 0.2);
        assert!(c.axial_force_n < 1e-9);
        // The rings' centres are on the z axis and the legs' centres of mass symmetric
        // about it (Σ y = 0): no torque about x. A payload 0.5 m along y adds m g × 0.5 m.
        assert!(c.axial_torque_nm < 1e-9);
        let tool = Mechanics {
            payload_kg: 5.0,
            payload_ring: Ring::Two,
            payload_offset: [0.0, 0.5, 0.0],
            ..m
        };
        let c2 = clamp_load(&st, &tool, Ring::One, &Vector3::x(), 0.2);
        // Torque about the x axis through ring 1's centre: the payload 0.5 m along y.
        assert!((c2.axial_torque_nm - 5.0 * 9.81 * 0.5).abs() < 1e-9);
        let expected = (c2.axial_torque_nm / 0.2) / 0.5;
        assert!((c2.normal_force_n - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn fit_up_with_rigid_legs_is_the_rigid_pair_on_two_clamps() {
        // Independent formulation: with rigid legs the two rings move as one body; its
        // twist x about ring 1's centre balances ring 1's clamp and ring 2's clamp (its
        // stiffness carried to ring 1's centre by the rigid-body transform).
        let g = builtin_cpr();
        let st = tilted_stance(&g);
        let m = Mechanics {
            leg_stiffness: 1e14,
            ..Mechanics::builtin()
        };
        let radius = [0.2, 0.18];
        let d = Vector3::new(0.003, -0.001, 0.0005);
        let df = fit_up(&st, &m, Ring::Two, &d, radius).unwrap();
        // Rigid pair: twist (v, ω) at c1 moves c2 by v + ω × (c2 − c1) = T (v, ω).
        let r = st.world[1].translation.vector - st.world[0].translation.vector;
        let mut t = Matrix6::<f64>::identity();
        let skew = r.cross_matrix();
        t.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew));
        let k1 = clamp_matrix(m.clamp_stiffness, radius[0], &st.world[0]);
        let k2 = clamp_matrix(m.clamp_stiffness, radius[1], &st.world[1]);
        let e = Vector6::new(-d.x, -d.y, -d.z, 0.0, 0.0, 0.0);
        let x = (k1 + t.transpose() * k2 * t)
            .lu()
            .solve(&(t.transpose() * k2 * e))
            .unwrap();
        // Ring 1's clamp reaction −K1 x is what the legs pass from ring 2 to ring 1: the
        // legs' wrench on ring 1 about c1 equals K1 x.
        let reaction = k1 * x;
        let a = st.leg_wrenches(Ring::One);
        // leg_wrenches(One) has u from ring 2's joints to ring 1's; a leg in tension pulls
        // ring 1 towards ring 2, so the legs' wrench on ring 1 is −A t.
        let legs = -(a * Vector6::from_column_slice(&df));
        assert!(
            (legs - reaction).norm() < 1e-6 * reaction.norm(),
            "{legs} vs {reaction}"
        );
        assert!(reaction.norm() > 10.0);
    }

    #[test]
    fn fit_up_forces_are_internal_and_linear() {
        let g = builtin_cpr();
        let st = tilted_stance(&g);
        let m = Mechanics::builtin();
        let d = Vector3::new(0.002, 0.001, 0.0);
        let f1 = fit_up(&st, &m, Ring::One, &d, [0.2, 0.2]).unwrap();
        let f2 = fit_up(&st, &m, Ring::One, &(d * 2.0), [0.2, 0.2]).unwrap();
        for i in 0..6 {
            assert!((f2[i] - 2.0 * f1[i]).abs() < 1e-9 * f1[i].abs().max(1.0));
        }
        // Softer legs take less of the offset.
        let soft = Mechanics {
            leg_stiffness: 1e3,
            ..m
        };
        let fs = fit_up(&st, &soft, Ring::One, &d, [0.2, 0.2]).unwrap();
        let max = |f: [f64; 6]| f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(max(fs) < 0.1 * max(f1), "{} vs {}", max(fs), max(f1));
    }

    #[test]
    fn bad_mechanics_are_named() {
        let m = Mechanics {
            clamp_friction: 0.0,
            ..Mechanics::builtin()
        };
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("mechanics.clamp_friction"), "{e}");
        let m = Mechanics {
            leg_com_fraction: 1.5,
            ..Mechanics::builtin()
        };
        assert!(m
            .validate()
            .unwrap_err()
            .to_string()
            .contains("mechanics.leg_com_fraction"));
    }
}
