//! Linearization of the suspended system with locked actuators: natural frequencies,
//! mode shapes and modal damping.
//!
//! With the actuators locked the car, legs and platform move as one rigid assembly, so
//! six coordinates remain: the car's displacement `δ = [δr; δθ']`. Its reduced velocity
//! maps to all bodies by `ẋ = H δ̇` (the platform rides rigidly on the car), so that
//! `M₆ = Hᵀ M H`, and the stiffness and damping are the central-difference derivatives
//! of `−Hᵀ Q` with respect to `δ` and `δ̇` at an equilibrium (the damping's Richardson-
//! extrapolated). The modes solve
//! `K φ = ω² M₆ φ` (through the Cholesky factor of `M₆`); the modal damping ratio is
//! `ζ = φᵀ C φ / (2 ω)` for mass-normalized `φ`.

use crate::body::BodyState;
use crate::dynamics::assemble;
use crate::error::SuspensionError;
use crate::model::Model;
use nalgebra::{Isometry3, Matrix3, SMatrix, SVector, Vector3};
use stewart_multibody::euler::skew;

/// The six vibration modes of the locked system, lowest first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Modes {
    /// Natural frequencies, Hz.
    pub frequencies: [f64; 6],
    /// Modal damping ratios (proportional-damping estimate).
    pub damping: [f64; 6],
    /// Mode shapes `[δr; δθ']` of the car, mass-normalized.
    pub shapes: [SVector<f64, 6>; 6],
}

/// 6×6 matrix in the car's coordinates.
pub type M6 = SMatrix<f64, 6, 6>;
type V6 = SVector<f64, 6>;

/// `H`: reduced velocities of car and platform from the car's `[ṙ; ω']`.
fn rigid_map(car: &Isometry3<f64>, plat: &Isometry3<f64>) -> SMatrix<f64, 12, 6> {
    let ac: Matrix3<f64> = car.rotation.to_rotation_matrix().into_inner();
    let ap: Matrix3<f64> = plat.rotation.to_rotation_matrix().into_inner();
    let s = ac.transpose() * (plat.translation.vector - car.translation.vector);
    let mut h = SMatrix::<f64, 12, 6>::zeros();
    h.fixed_view_mut::<6, 6>(0, 0).fill_with_identity();
    h.fixed_view_mut::<3, 3>(6, 0).fill_with_identity();
    h.fixed_view_mut::<3, 3>(6, 3).copy_from(&(-ac * skew(&s)));
    h.fixed_view_mut::<3, 3>(9, 3)
        .copy_from(&(ap.transpose() * ac));
    h
}

/// The car and platform states for a car displacement `d` and velocity `v`.
fn displaced(
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
    d: &V6,
    v: &V6,
) -> (BodyState, BodyState) {
    let rel = car.inverse() * plat;
    let c = BodyState::at_rest(car).displaced(
        &d.fixed_rows::<3>(0).into_owned(),
        &d.fixed_rows::<3>(3).into_owned(),
    );
    let cp = c.pose();
    let mut p = BodyState::at_rest(&(cp * rel));
    let x = rigid_map(&cp, &(cp * rel)) * v;
    let mut c = c;
    c.velocity = Vector3::new(x[0], x[1], x[2]);
    c.omega = Vector3::new(x[3], x[4], x[5]);
    p.velocity = Vector3::new(x[6], x[7], x[8]);
    p.omega = Vector3::new(x[9], x[10], x[11]);
    (c, p)
}

fn generalized_force(
    model: &Model,
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
    d: &V6,
    v: &V6,
    wind: &Vector3<f64>,
) -> Option<V6> {
    let (c, p) = displaced(car, plat, d, v);
    let (cs, ps) = (c.snapshot(), p.snapshot());
    let a = assemble(model, &cs, &ps, &[0.0; 6], wind)?;
    Some(rigid_map(&c.pose(), &p.pose()).transpose() * a.f)
}

/// The locked system's mass, stiffness and damping matrices in the car's six
/// coordinates `[δr; δθ']` about `(car, platform)` in a steady `wind` (the stiffness
/// symmetrized), for [`crate::chain_coupling`]'s coupled modes.
pub fn rigid_matrices(
    model: &Model,
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
    wind: &Vector3<f64>,
) -> Result<(M6, M6, M6), SuspensionError> {
    let fail = |w: &str| SuspensionError::Linearization(w.to_string());
    let (c0, p0) = displaced(car, plat, &V6::zeros(), &V6::zeros());
    let a = assemble(model, &c0.snapshot(), &p0.snapshot(), &[0.0; 6], wind)
        .ok_or_else(|| fail("degenerate leg"))?;
    let h = rigid_map(car, plat);
    let m6: M6 = h.transpose() * a.m * h;
    let mut k6 = M6::zeros();
    let mut c6 = M6::zeros();
    for j in 0..6 {
        let e = V6::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
        let dx = 1e-5;
        let gp = generalized_force(model, car, plat, &(e * dx), &V6::zeros(), wind)
            .ok_or_else(|| fail("degenerate leg"))?;
        let gm = generalized_force(model, car, plat, &(-e * dx), &V6::zeros(), wind)
            .ok_or_else(|| fail("degenerate leg"))?;
        k6.set_column(j, &(-(gp - gm) / (2.0 * dx)));
        // Central differences in the velocity, Richardson-extrapolated: the quadratic
        // drag in calm air (|v|v) biases one difference by O(dv), the pair cancels it.
        let difference = |dv: f64| -> Result<V6, SuspensionError> {
            let vp = generalized_force(model, car, plat, &V6::zeros(), &(e * dv), wind)
                .ok_or_else(|| fail("degenerate leg"))?;
            let vm = generalized_force(model, car, plat, &V6::zeros(), &(-e * dv), wind)
                .ok_or_else(|| fail("degenerate leg"))?;
            Ok(-(vp - vm) / (2.0 * dv))
        };
        let dv = 1e-3;
        c6.set_column(j, &(difference(dv)? * 2.0 - difference(2.0 * dv)?));
    }
    let k6 = (k6 + k6.transpose()) * 0.5;
    Ok((m6, k6, c6))
}

/// Modes of the locked system about the equilibrium `(car, platform)` in a steady `wind`.
pub fn modes(
    model: &Model,
    car: &Isometry3<f64>,
    plat: &Isometry3<f64>,
    wind: &Vector3<f64>,
) -> Result<Modes, SuspensionError> {
    let fail = |w: &str| SuspensionError::Linearization(w.to_string());
    let (m6, k6, c6) = rigid_matrices(model, car, plat, wind)?;
    let l = m6
        .cholesky()
        .ok_or_else(|| fail("mass matrix not positive definite"))?
        .l();
    let linv = l
        .try_inverse()
        .ok_or_else(|| fail("mass matrix singular"))?;
    let s = linv * k6 * linv.transpose();
    let s = (s + s.transpose()) * 0.5;
    let eig = s.symmetric_eigen();
    let mut order: [usize; 6] = [0, 1, 2, 3, 4, 5];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut frequencies = [0.0; 6];
    let mut damping = [0.0; 6];
    let mut shapes = [V6::zeros(); 6];
    for (n, &i) in order.iter().enumerate() {
        let lam = eig.eigenvalues[i];
        if lam.is_nan() || lam <= 0.0 {
            return Err(fail(&format!(
                "mode {} is not stable (ω² = {lam:.3e})",
                n + 1
            )));
        }
        let w = lam.sqrt();
        let phi = linv.transpose() * eig.eigenvectors.column(i);
        frequencies[n] = w / (2.0 * std::f64::consts::PI);
        damping[n] = phi.dot(&(c6 * phi)) / (2.0 * w);
        shapes[n] = phi;
    }
    Ok(Modes {
        frequencies,
        damping,
        shapes,
    })
}
