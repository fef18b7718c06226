//! Newton–Raphson on the 49 equations of seed eq. (4), each step solved by block
//! elimination of the arrowhead `φ_q` onto ring 2's seven coordinates.
//!
//! Per leg `k`, the seven equations that place the leg body once ring 2 is known
//! (`own_k`: joint, normalization, point on axis) have the 7×7 block `D_k` on the leg's
//! coordinates and a 2-row block `F_k` on ring 2's; the driver row has `c_k` (leg) and
//! `e_k` (ring). With `z_k = D_k⁻¹ own_k` and `Y_k` the columns of `D_k⁻¹` that `F_k`
//! feeds, the Newton step `φ_q Δq = −φ` becomes
//!
//! ```text
//! (e_k − c_k Y_k F_k) Δy = −driver_k + c_k z_k      (k = 0..5)
//! 2 pᵀ Δp = −(pᵀp − 1)                               (ring 2 normalization)
//! Δx_k = −z_k − Y_k F_k Δy
//! ```
//!
//! a 7×7 Schur system. `D_k = [[I, 0], [P_k, Q_k]]` (the joint rows fix the leg origin),
//! so each leg costs one 4×4 inverse; with one 7×7 LU per step, all on the stack.

use nalgebra::{Isometry3, Matrix3, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3};

use crate::error::{check_all_finite, MultibodyError};
use crate::euler::{from_unit_quaternion, to_unit_quaternion};

use super::equations::{leg_equations, ring_normalization, LegEquations, Ring, N, RING};
use super::model::CprModel;
use super::schur::eliminate_leg;

/// Options of [`CprModel::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CprOptions {
    /// Largest number of Newton steps.
    pub max_iterations: usize,
    /// Convergence when `max |φ| <= tolerance` (metres for the joint and driver rows).
    pub tolerance: f64,
}

impl Default for CprOptions {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            tolerance: 1e-13,
        }
    }
}

/// A solution of the CPR forward kinematics.
#[derive(Debug, Clone, PartialEq)]
pub struct CprSolution {
    /// Position of ring 2's origin in the ring-1 frame.
    pub position: Vector3<f64>,
    /// Orientation of ring 2 (`w >= 0`).
    pub rotation: UnitQuaternion<f64>,
    /// All 49 generalized coordinates.
    pub q: SVector<f64, N>,
    /// Newton steps taken.
    pub iterations: usize,
    /// `max |φ(q)|` over the 49 equations.
    pub residual: f64,
    /// `max_i | |r_ABi| − C_i |` with `r_ABi` from seed eqs. (2)–(3) at the returned pose.
    pub length_residual: f64,
}

impl CprSolution {
    /// The pose of ring 2 as an isometry.
    pub fn pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(self.position.into(), self.rotation)
    }
}

impl CprModel {
    /// Forward kinematics: the ring-2 pose whose leg lengths are `lengths`, by
    /// Newton–Raphson on seed eq. (4) from the guessed ring-2 pose `guess` (each leg
    /// body starts pointing from `A_i` to the guessed `B_i`).
    ///
    /// Fails on non-finite or non-positive lengths, a non-finite guess, a guess at a
    /// universal-joint lock, a singular step ([`MultibodyError::Singular`]) or when the
    /// tolerance is not reached ([`MultibodyError::NotConverged`], e.g. for unreachable
    /// lengths).
    ///
    /// ```
    /// use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    /// use stewart_multibody::cpr::{hexagonal_layout, CprModel, CprOptions};
    ///
    /// let (base, platform) = hexagonal_layout(0.3, 0.25, 0.2, 0.2);
    /// let model = CprModel::new(&base, &platform).unwrap();
    /// let pose = Isometry3::from_parts(
    ///     Translation3::new(0.01, -0.02, 0.5),
    ///     UnitQuaternion::from_euler_angles(0.05, -0.03, 0.1),
    /// );
    /// let lengths: [f64; 6] = std::array::from_fn(|i| (pose * nalgebra::Point3::from(platform[i])
    ///     - nalgebra::Point3::from(base[i])).norm());
    /// let guess = Isometry3::translation(0.0, 0.0, 0.5);
    /// let sol = model.solve(&lengths, &guess, &CprOptions::default()).unwrap();
    /// assert!((sol.position - pose.translation.vector).norm() < 1e-12);
    /// assert!(sol.length_residual <= 1e-12);
    /// ```
    pub fn solve(
        &self,
        lengths: &[f64; 6],
        guess: &Isometry3<f64>,
        options: &CprOptions,
    ) -> Result<CprSolution, MultibodyError> {
        check_lengths(lengths)?;
        let q0 = self.initial_q(guess)?;
        self.newton(lengths, q0, options)
    }

    /// Forward kinematics from all 49 coordinates `q0` (for instance the previous
    /// solution when the lengths change a little). Errors as [`CprModel::solve`].
    pub fn solve_from(
        &self,
        lengths: &[f64; 6],
        q0: &SVector<f64, N>,
        options: &CprOptions,
    ) -> Result<CprSolution, MultibodyError> {
        check_lengths(lengths)?;
        check_all_finite("q0", q0.as_slice())?;
        self.newton(lengths, *q0, options)
    }

    /// The 49 coordinates of a ring-2 pose with every leg body pointing from `A_i` to
    /// `B_i` (origin at `A_i`, `z'` along the leg, `x'` perpendicular to the first
    /// universal-joint axis). Fails on a non-finite pose, a zero leg, or a leg along its
    /// first universal-joint axis (gimbal lock).
    pub fn initial_q(&self, pose: &Isometry3<f64>) -> Result<SVector<f64, N>, MultibodyError> {
        check_all_finite("guess.translation", pose.translation.vector.as_slice())?;
        check_all_finite("guess.rotation", pose.rotation.coords.as_slice())?;
        let rotation = pose.rotation.to_rotation_matrix();
        let mut q = SVector::<f64, N>::zeros();
        for k in 0..6 {
            let a = self.base[k];
            let u = pose.translation.vector + rotation * self.platform[k] - a;
            let length = u.norm();
            if length < 1e-9 {
                return Err(MultibodyError::Degenerate {
                    field: format!("guess (leg {k})"),
                    reason: "puts the spherical joint on the universal joint",
                });
            }
            let z = u / length;
            let x = self.axes[k].cross(&z);
            if x.norm() < 1e-6 {
                return Err(MultibodyError::Singular {
                    matrix: "universal joint (leg along its first axis)",
                    iteration: 0,
                });
            }
            let x = x.normalize();
            let frame = Matrix3::from_columns(&[x, z.cross(&x), z]);
            let p = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(frame));
            q.fixed_rows_mut::<3>(7 * k).copy_from(&a);
            q.fixed_rows_mut::<4>(7 * k + 3)
                .copy_from(&from_unit_quaternion(&p));
        }
        q.fixed_rows_mut::<3>(RING)
            .copy_from(&pose.translation.vector);
        q.fixed_rows_mut::<4>(RING + 3)
            .copy_from(&from_unit_quaternion(&pose.rotation));
        Ok(q)
    }

    fn newton(
        &self,
        lengths: &[f64; 6],
        mut q: SVector<f64, N>,
        options: &CprOptions,
    ) -> Result<CprSolution, MultibodyError> {
        if options.tolerance.is_nan() || options.tolerance <= 0.0 {
            return Err(MultibodyError::OutOfRange {
                field: "tolerance".to_string(),
                value: options.tolerance,
                reason: "must be > 0",
            });
        }
        let mut iteration = 0;
        loop {
            let ring = Ring::read(&q);
            let legs: [LegEquations; 6] =
                std::array::from_fn(|k| leg_equations(self, k, &q, &ring, lengths[k]));
            let (ring_norm, ring_row) = ring_normalization(&ring);
            let residual = legs
                .iter()
                .map(|l| l.own.amax().max(l.driver.abs()))
                .fold(ring_norm.abs(), f64::max);
            // Converged when φ holds and so do the leg lengths themselves (the driver rows
            // hold them only through the leg bodies' coordinates).
            if residual <= options.tolerance {
                let s = self.finish(q, lengths, iteration, residual)?;
                if s.length_residual <= options.tolerance || iteration >= options.max_iterations {
                    return if s.length_residual <= options.tolerance {
                        Ok(s)
                    } else {
                        Err(MultibodyError::NotConverged {
                            iterations: iteration,
                            residual: s.length_residual,
                        })
                    };
                }
            }
            if iteration >= options.max_iterations || !residual.is_finite() || residual > 1e6 {
                return Err(MultibodyError::NotConverged {
                    iterations: iteration,
                    residual,
                });
            }
            step(&legs, ring_norm, &ring_row, &mut q, iteration)?;
            iteration += 1;
        }
    }

    fn finish(
        &self,
        q: SVector<f64, N>,
        lengths: &[f64; 6],
        iterations: usize,
        residual: f64,
    ) -> Result<CprSolution, MultibodyError> {
        let position = q.fixed_rows::<3>(RING).into_owned();
        let rotation = to_unit_quaternion(&q.fixed_rows::<4>(RING + 3).into_owned())?;
        let length_residual = (0..6)
            .map(|k| {
                let leg = position + rotation * self.platform[k] - self.base[k];
                (leg.norm() - lengths[k]).abs()
            })
            .fold(0.0, f64::max);
        Ok(CprSolution {
            position,
            rotation,
            q,
            iterations,
            residual,
            length_residual,
        })
    }
}

/// One Newton step by block elimination (module docs), applied to `q` in place.
fn step(
    legs: &[LegEquations; 6],
    ring_norm: f64,
    ring_row: &SMatrix<f64, 1, 7>,
    q: &mut SVector<f64, N>,
    iteration: usize,
) -> Result<(), MultibodyError> {
    let singular = |matrix| MultibodyError::Singular { matrix, iteration };
    let mut z = [SVector::<f64, 7>::zeros(); 6];
    let mut y = [SMatrix::<f64, 7, 2>::zeros(); 6];
    let mut schur = SMatrix::<f64, 7, 7>::zeros();
    let mut rhs = SVector::<f64, 7>::zeros();
    for (k, leg) in legs.iter().enumerate() {
        let elim = eliminate_leg(leg).ok_or_else(|| singular("leg block of phi_q"))?;
        let own_r = leg.own.fixed_rows::<3>(0);
        let p_block = leg.d_leg.fixed_view::<4, 3>(3, 0);
        let own_p = elim.q_inv * (leg.own.fixed_rows::<4>(3) - p_block * own_r);
        z[k].fixed_rows_mut::<3>(0).copy_from(&own_r);
        z[k].fixed_rows_mut::<4>(3).copy_from(&own_p);
        y[k] = elim.y;
        schur.set_row(k, &elim.schur_row);
        rhs[k] = -leg.driver + (leg.c_leg * z[k])[0];
    }
    schur.set_row(6, ring_row);
    rhs[6] = -ring_norm;
    let dy = schur
        .lu()
        .solve(&rhs)
        .filter(|v| v.iter().all(|x| x.is_finite()))
        .ok_or_else(|| singular("Schur complement of phi_q"))?;
    for (k, leg) in legs.iter().enumerate() {
        let dx = -z[k] - y[k] * (leg.d_ring * dy);
        let mut block = q.fixed_rows_mut::<7>(7 * k);
        block += dx;
    }
    let mut ring = q.fixed_rows_mut::<7>(RING);
    ring += dy;
    Ok(())
}

fn check_lengths(lengths: &[f64; 6]) -> Result<(), MultibodyError> {
    check_all_finite("lengths", lengths)?;
    for (i, &l) in lengths.iter().enumerate() {
        if l <= 0.0 {
            return Err(MultibodyError::OutOfRange {
                field: format!("lengths[{i}]"),
                value: l,
                reason: "must be > 0",
            });
        }
    }
    Ok(())
}
