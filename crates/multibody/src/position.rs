//! Newton–Raphson position analysis of a [`System`]: find `q` with `φ(q) = 0` near a
//! starting guess. Dense and general (square or with free degrees of freedom, where
//! each step is the least-norm correction `Δq = −φ_q⁺ φ`); the reference that the
//! specialized solvers are checked against.

use nalgebra::{DMatrix, DVector};

use crate::error::MultibodyError;
use crate::system::System;

/// Options of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionOptions {
    /// Largest number of Newton steps.
    pub max_iterations: usize,
    /// Convergence when `max |φ| <= tolerance`.
    pub tolerance: f64,
}

impl Default for PositionOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-13,
        }
    }
}

/// The result of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct PositionSolution {
    /// Coordinates satisfying the constraints.
    pub q: DVector<f64>,
    /// Newton steps taken.
    pub iterations: usize,
    /// `max |φ(q)|` at the solution.
    pub residual: f64,
}

/// Ratio `σ_min / σ_max` of `φ_q` below which it counts as rank-deficient.
pub const RANK_TOLERANCE: f64 = 1e-12;

/// Newton–Raphson on `φ(q) = 0` from `q0`. Fails with [`MultibodyError::Singular`] when
/// `φ_q` loses row rank (a singular configuration or redundant constraints) and with
/// [`MultibodyError::NotConverged`] when the tolerance is not reached.
///
/// ```
/// use nalgebra::{DVector, Vector3};
/// use stewart_multibody::{position, Body, BodyRef, Joint, Marker, System};
///
/// let mut sys = System::new(Vector3::zeros());
/// let b = sys.add_body(Body::unit());
/// sys.add_joint(Joint::Spherical {
///     i: Marker::at(BodyRef::Ground, Vector3::zeros()),
///     j: Marker::at(b, Vector3::new(0.0, 0.0, 1.0)),
/// }).unwrap();
/// let q0 = DVector::from_vec(vec![0.1, 0.0, -0.9, 1.0, 0.05, 0.0, 0.0]);
/// let sol = position::solve(&sys, &q0, &Default::default()).unwrap();
/// assert!(sol.residual <= 1e-13);
/// ```
pub fn solve(
    system: &System,
    q0: &DVector<f64>,
    options: &PositionOptions,
) -> Result<PositionSolution, MultibodyError> {
    check_options(options)?;
    let mut q = q0.clone();
    let mut phi = system.phi(&q)?;
    let mut iteration = 0;
    loop {
        let residual = phi.amax();
        if residual <= options.tolerance {
            return Ok(PositionSolution {
                q,
                iterations: iteration,
                residual,
            });
        }
        if iteration == options.max_iterations || !residual.is_finite() {
            return Err(MultibodyError::NotConverged {
                iterations: iteration,
                residual,
            });
        }
        let jac = system.jacobian(&q)?;
        let step = least_norm_solve(&jac, &phi).ok_or(MultibodyError::Singular {
            matrix: "phi_q",
            iteration,
        })?;
        q -= step;
        phi = system.phi(&q)?;
        iteration += 1;
    }
}

/// The least-norm solution `x = A⁺ b` of `A x = b` for a full-row-rank `A`, or `None`
/// when `A` loses row rank.
pub(crate) fn least_norm_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    if a.nrows() > a.ncols() {
        return None;
    }
    let svd = a.clone().svd(true, true);
    let s = &svd.singular_values;
    let (smax, smin) = (s.max(), s.min());
    if smin.is_nan() || smin <= RANK_TOLERANCE * smax {
        return None;
    }
    svd.solve(b, 0.0).ok()
}

fn check_options(options: &PositionOptions) -> Result<(), MultibodyError> {
    if options.tolerance.is_nan() || options.tolerance <= 0.0 {
        return Err(MultibodyError::OutOfRange {
            field: "tolerance".to_string(),
            value: options.tolerance,
            reason: "must be > 0",
        });
    }
    Ok(())
}
