//! The car hung from cables with mass that move: one [`CableChain`] per cable, coupled to
//! the car step by step (`[cable_dynamics] model = "chain"`).
//!
//! **The car's model.** The catenaries leave the car's model; each chain's moving end is
//! the cable's attachment on the car and its end force a [`PointLoad`] there. The half
//! segment at the moving end (`μ l₀/2`, which the chain leaves to the body) is added to
//! the car's mass and, as a point mass at its attachment, to the car's principal moments
//! (`m (|a|² − a_k²)`); its first moment about the centre of mass is left out (for
//! `fast-feed` at 20 nodes, 2.0 t, 6.7 % of the suspended mass, 0.5 m above the centre of
//! mass: the pendulum moment this drops when the car tilts is about 1 % of its tilt
//! stiffness, and the layout's symmetry cancels the rest).
//!
//! **Coupling: staggered, with a predictor.** Over each control period `h`:
//!
//! 1. the car and platform take a Runge–Kutta step with the chains' end forces of the
//!    last period held constant: the predicted attachment points at `t + h`;
//! 2. every chain takes one implicit-midpoint step ([`CableChain::step`]) with its end
//!    moving in a straight line to its predicted attachment point, in the wind of the
//!    period's midpoint; its end force is its impulse over the period divided by `h`;
//! 3. the car and platform retake the step from `t` with these forces held constant.
//!
//! The car then feels, over the period, exactly the average force the chain exerted on
//! its end; the only energy the scheme does not account for is that force times the gap
//! between the predicted and the corrected attachment points at `t + h` (second order in
//! the change of the force over a period), which the energy balance monitors: the
//! balance is `E_car + Σ E_chain − E₀ = W_nc,car + Σ (W_end + W_nc,chain)`, where
//! `W_nc,car` includes the work of the end forces on the car and `W_end` the work of
//! the car on the chains.
//!
//! **Static state.** The chains start on their catenaries at the car's attachment points
//! and settle ([`CableChain::settle_in`], with the drag of the steady wind); the coupled
//! equilibrium is a fixed point: the car's statics (the catenaries plus, as point loads,
//! the difference between each chain's end force and its catenary's) is solved, the
//! chains are re-settled at the new attachment points, until the car stops moving. The
//! catenaries only precondition the iteration: at the fixed point the car is in
//! equilibrium under the chains' end forces alone.
//!
//! **Modes.** The car (six coordinates, the legs locked, [`crate::modal::rigid_matrices`]
//! with the chains' end forces as constant point loads: gravity, the legs and the
//! geometric stiffness of the end forces as the attachments turn) and the chains' nodes
//! (their tangent stiffness, ends held) are assembled into one linear system, the last
//! segment of every chain coupling its last node to its attachment point
//! (`δx_end = J δ`, `J = [I, −A ã]`); `K φ = ω² M φ` is solved densely.

use crate::body::BodyState;
use crate::cable_chain::{CableChain, ChainSpec};
use crate::config::Scenario;
use crate::error::SuspensionError;
use crate::modal::rigid_matrices;
use crate::model::{Model, PointLoad};
use crate::statics::{equilibrium, Equilibrium, Hold};
use nalgebra::{DMatrix, Isometry3, Matrix3, SMatrix, SVector, Vector3};
use stewart_multibody::euler::skew;

/// How many of the coupled modes a system keeps.
pub const KEPT_MODES: usize = 60;

/// The lowest modes of the car coupled to its moving cables (legs locked).
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledModes {
    /// Natural frequencies, Hz, lowest first.
    pub frequencies: Vec<f64>,
    /// Modal damping ratios (`φᵀCφ/2ω`: the chains' dampers and the calm-air drag of
    /// the car and the platform).
    pub damping: Vec<f64>,
    /// The car's share of each mode's kinetic energy (car, legs and platform riding
    /// rigidly with it, and the end half segments), 0–1.
    pub cabin_share: Vec<f64>,
    /// The car's part of each mode shape `[δr; δθ']` (the whole shape mass-normalized).
    pub cabin_shapes: Vec<SVector<f64, 6>>,
}

impl CoupledModes {
    /// The lowest mode in which the car holds at least `share` of the kinetic energy.
    pub fn lowest_cabin_mode(&self, share: f64) -> Option<(f64, f64)> {
        self.frequencies
            .iter()
            .zip(&self.cabin_share)
            .find(|(_, s)| **s >= share)
            .map(|(f, s)| (*f, *s))
    }
}

/// The moving cables of a built scenario.
#[derive(Clone, Debug)]
pub struct ChainSystem {
    /// The car's model for the runs: no catenaries, the end half segments' mass on the
    /// car, one point load per cable (its chain's end force).
    pub model: Model,
    /// The statics' model: the catenaries, the end masses, and point loads that turn the
    /// catenaries' end forces into the chains'.
    pub statics: Model,
    /// The chains at the still-air equilibrium with the legs locked.
    pub chains: Vec<CableChain>,
    /// Still-air equilibrium of the car on its chains, legs locked.
    pub design: Equilibrium,
    /// Modes about it.
    pub modes: CoupledModes,
}

fn fail(why: impl Into<String>) -> SuspensionError {
    SuspensionError::Statics(why.into())
}

/// The chain constants of every cable of `model` (built from `scn`; `β` the cables'
/// damping factor).
pub fn chain_specs(scn: &Scenario, model: &Model) -> Vec<ChainSpec> {
    let d = &scn.cable_dynamics;
    model
        .cables
        .iter()
        .zip(&scn.cables)
        .map(|(c, s)| ChainSpec {
            unstretched: c.unstretched,
            ea: c.ea,
            mass_per_length: s.mass_per_length,
            damping: c.damping,
            diameter: s.diameter,
            drag_coefficient: d.drag_coefficient,
            air_density: scn.environment.air_density,
            gravity: model.gravity,
            nodes: d.nodes,
        })
        .collect()
}

/// Moves every chain's end to its attachment on the car at `car` (attachments of
/// `model`'s cables) and settles it in the steady `wind`.
pub fn settle_at(
    model: &Model,
    chains: &mut [CableChain],
    car: &Isometry3<f64>,
    wind: &Vector3<f64>,
) -> Result<(), SuspensionError> {
    let snap = BodyState::at_rest(car).snapshot();
    for (ch, c) in chains.iter_mut().zip(&model.cables) {
        ch.set_end(&snap.point(&c.attachment));
        ch.settle_in(wind)
            .map_err(|e| fail(format!("a cable chain does not settle: {e}")))?;
    }
    Ok(())
}

/// The coupled static equilibrium of the car on `chains` (which it settles) nearest the
/// guess, in a steady `wind`; `statics` is [`ChainSystem::statics`] (its point loads are
/// overwritten).
pub fn coupled_equilibrium(
    statics: &mut Model,
    chains: &mut [CableChain],
    car_guess: &Isometry3<f64>,
    platform_guess: &Isometry3<f64>,
    hold: &Hold,
    wind: &Vector3<f64>,
) -> Result<Equilibrium, SuspensionError> {
    let mut car = *car_guess;
    let mut plat = *platform_guess;
    let mut last = f64::INFINITY;
    for _ in 0..60 {
        settle_at(statics, chains, &car, wind)?;
        let snap = BodyState::at_rest(&car).snapshot();
        for ((pl, ch), c) in statics
            .point_loads
            .iter_mut()
            .zip(chains.iter())
            .zip(&statics.cables)
        {
            let cat = c
                .state(&snap)
                .ok_or_else(|| fail("a cable has no catenary at the car's position"))?;
            pl.force = ch.end_force() - cat.elastic;
        }
        let eq = equilibrium(statics, &car, &plat, hold, wind)?;
        let moved = (eq.car.translation.vector - car.translation.vector).norm()
            + 10.0 * eq.car.rotation.angle_to(&car.rotation)
            + (eq.platform.translation.vector - plat.translation.vector).norm();
        car = eq.car;
        plat = eq.platform;
        if moved < 1e-11 || (moved < 1e-8 && moved > 0.5 * last) {
            return Ok(eq);
        }
        last = moved;
    }
    Err(fail(format!(
        "the car on its cable chains finds no equilibrium (last move {last:.3e} m)"
    )))
}

/// The car's model with the chains' end half segments on the car (mass and moments).
fn with_end_masses(model: &Model, specs: &[ChainSpec]) -> Model {
    let mut m = model.clone();
    for (c, s) in model.cables.iter().zip(specs) {
        let half = 0.5 * s.node_mass();
        m.car.mass += half;
        let a = c.attachment;
        let r2 = a.norm_squared();
        for k in 0..3 {
            m.car.moments[k] += half * (r2 - a[k] * a[k]);
        }
    }
    m
}

/// Builds the chains of a scenario on its built quasi-static model: the chains from the
/// catenaries at the design pose, the coupled still-air equilibrium with the legs locked
/// at `nominal` and the coupled modes there.
pub fn build_chains(
    scn: &Scenario,
    model: &Model,
    design: &Equilibrium,
    nominal: &[f64; 6],
) -> Result<ChainSystem, SuspensionError> {
    let specs = chain_specs(scn, model);
    let snap = BodyState::at_rest(&design.car).snapshot();
    let mut chains = Vec::with_capacity(specs.len());
    for (s, c) in specs.iter().zip(&model.cables) {
        let ch = CableChain::from_catenary(*s, c.anchor, snap.point(&c.attachment))
            .map_err(|e| fail(format!("a cable chain cannot start: {e}")))?;
        chains.push(ch);
    }
    let mut statics = with_end_masses(model, &specs);
    statics.point_loads = model
        .cables
        .iter()
        .map(|c| PointLoad {
            attachment: c.attachment,
            force: Vector3::zeros(),
        })
        .collect();
    let mut dynamic = statics.clone();
    dynamic.cables.clear();
    let eq = coupled_equilibrium(
        &mut statics,
        &mut chains,
        &design.car,
        &design.platform,
        &Hold::Locked(*nominal),
        &Vector3::zeros(),
    )?;
    for (pl, ch) in dynamic.point_loads.iter_mut().zip(&chains) {
        pl.force = ch.end_force();
    }
    let modes = coupled_modes(&dynamic, &chains, &eq, &Vector3::zeros())?;
    Ok(ChainSystem {
        model: dynamic,
        statics,
        chains,
        design: eq,
        modes,
    })
}

/// The lowest [`KEPT_MODES`] modes of the car (legs locked, `model` the car's model of
/// the chain runs with its point loads set to the chains' end forces) coupled to
/// `chains` about the equilibrium `eq`.
pub fn coupled_modes(
    model: &Model,
    chains: &[CableChain],
    eq: &Equilibrium,
    wind: &Vector3<f64>,
) -> Result<CoupledModes, SuspensionError> {
    let lin = |w: &str| SuspensionError::Linearization(w.to_string());
    let (m6, k6, c6) = rigid_matrices(model, &eq.car, &eq.platform, wind)?;
    let dim = 6 + chains.iter().map(|c| 3 * c.spec().nodes).sum::<usize>();
    let mut k = DMatrix::<f64>::zeros(dim, dim);
    let mut c = DMatrix::<f64>::zeros(dim, dim);
    k.view_mut((0, 0), (6, 6)).copy_from(&k6);
    c.view_mut((0, 0), (6, 6)).copy_from(&c6);
    let mut scale = vec![0.0; dim];
    let a: Matrix3<f64> = eq.car.rotation.to_rotation_matrix().into_inner();
    let mut off = 6;
    for (ch, pl) in chains.iter().zip(&model.point_loads) {
        let n3 = 3 * ch.spec().nodes;
        {
            let mut v = k.view_mut((off, off), (n3, n3));
            v += &ch.stiffness_matrix();
            let mut v = c.view_mut((off, off), (n3, n3));
            v += &ch.damping_matrix();
        }
        let mut j = SMatrix::<f64, 3, 6>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0).fill_with_identity();
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(-a * skew(&pl.attachment)));
        let last = off + n3 - 3;
        let (kb, cb) = ch.end_blocks();
        for (mat, b) in [(&mut k, kb), (&mut c, cb)] {
            let jb = j.transpose() * b;
            let mut car = mat.fixed_view_mut::<6, 6>(0, 0);
            car += jb * j;
            let mut cn = mat.fixed_view_mut::<6, 3>(0, last);
            cn -= jb;
            let mut nc = mat.fixed_view_mut::<3, 6>(last, 0);
            nc -= jb.transpose();
        }
        let w = 1.0 / ch.spec().node_mass().sqrt();
        scale[off..off + n3].iter_mut().for_each(|s| *s = w);
        off += n3;
    }
    let l6 = m6
        .cholesky()
        .ok_or_else(|| lin("mass matrix not positive definite"))?
        .l();
    let l6inv = l6
        .try_inverse()
        .ok_or_else(|| lin("mass matrix singular"))?;
    // T = blockdiag(L⁻¹, diag(1/√m)): S = T K Tᵀ, φ = Tᵀ y.
    let mut t = DMatrix::<f64>::zeros(dim, dim);
    t.view_mut((0, 0), (6, 6)).copy_from(&l6inv);
    for (i, s) in scale.iter().enumerate().skip(6) {
        t[(i, i)] = *s;
    }
    let s = &t * &k * t.transpose();
    let s = (&s + s.transpose()) * 0.5;
    let eig = s.symmetric_eigen();
    let mut order: Vec<usize> = (0..dim).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let kept = KEPT_MODES.min(dim);
    let mut out = CoupledModes {
        frequencies: Vec::with_capacity(kept),
        damping: Vec::with_capacity(kept),
        cabin_share: Vec::with_capacity(kept),
        cabin_shapes: Vec::with_capacity(kept),
    };
    for (n, &i) in order.iter().take(kept).enumerate() {
        let lam = eig.eigenvalues[i];
        if lam.is_nan() || lam <= 0.0 {
            return Err(lin(&format!(
                "coupled mode {} is not stable (ω² = {lam:.3e})",
                n + 1
            )));
        }
        let w = lam.sqrt();
        let y = eig.eigenvectors.column(i);
        let phi = t.transpose() * y;
        out.frequencies.push(w / (2.0 * std::f64::consts::PI));
        out.damping.push(phi.dot(&(&c * &phi)) / (2.0 * w));
        out.cabin_share.push(y.rows(0, 6).norm_squared());
        out.cabin_shapes.push(phi.fixed_rows::<6>(0).into_owned());
    }
    Ok(out)
}
