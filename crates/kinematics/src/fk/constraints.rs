//! The seed's forward kinematics: Newton–Raphson on the 49 constraint equations of
//! seed eq. (4), through [`stewart_multibody::cpr`].

use super::{FkError, FkSolution, NewtonOptions};
use crate::Geometry;
use nalgebra::{Isometry3, SVector};
use stewart_multibody::cpr::{CprModel, CprOptions, CprSolution, SingularityMeasure, N};
use stewart_multibody::MultibodyError;

/// The seed's 7-body model of a geometry, ready for repeated solves.
///
/// Ring 1 is the ground; the six merged leg bodies (origin at the universal joint `A_i`,
/// axis along the leg) and ring 2 carry 7 generalized coordinates each in Euler parameters,
/// 49 in all; φ(q) stacks 36 joint constraints, 6 actuator-length drivers and 7
/// normalizations (seed eq. 4). Each Newton step exploits the arrowhead sparsity of φ_q.
///
/// ```
/// use stewart_kinematics::{builtin_cpr, fk, leg_lengths, pose::from_xyz_rpy_deg};
/// let g = builtin_cpr();
/// let truth = from_xyz_rpy_deg([0.02, -0.01, 0.66, 3.0, 1.0, -6.0]);
/// let l = leg_lengths(&g, &truth);
/// let model = fk::ConstraintFk::new(&g).unwrap();
/// let s = model.solve(&l, &g.home_pose(), &fk::NewtonOptions::default()).unwrap();
/// let n = fk::newton(&g, &l, &g.home_pose(), &fk::NewtonOptions::default()).unwrap();
/// assert!((s.pose.translation.vector - n.pose.translation.vector).norm() < 1e-10);
/// ```
#[derive(Clone, Debug)]
pub struct ConstraintFk {
    model: CprModel,
    /// The largest joint coordinate, m (for the residual's rounding floor).
    joint_scale: f64,
}

impl ConstraintFk {
    /// The 7-body model of `g`.
    pub fn new(g: &Geometry) -> Result<Self, FkError> {
        let model = CprModel::new(g.base(), g.platform()).map_err(FkError::from_multibody)?;
        Ok(ConstraintFk {
            model,
            joint_scale: g.size(),
        })
    }

    /// The underlying multibody model (φ, φ_q, singularity measures).
    pub fn model(&self) -> &CprModel {
        &self.model
    }

    /// Forward kinematics from a guessed ring-2 pose; the leg bodies start pointing from
    /// `A_i` to the guessed `B_i`. `residual` is the leg-length residual `max |C_i − l_i|`.
    pub fn solve(
        &self,
        lengths: &[f64; 6],
        guess: &Isometry3<f64>,
        opts: &NewtonOptions,
    ) -> Result<FkSolution, FkError> {
        self.solve_detailed(lengths, guess, opts)
            .map(|s| FkSolution {
                pose: s.pose(),
                iterations: s.iterations,
                residual: s.length_residual,
            })
    }

    /// As [`ConstraintFk::solve`], with all 49 coordinates and `max |φ|`.
    pub fn solve_detailed(
        &self,
        lengths: &[f64; 6],
        guess: &Isometry3<f64>,
        opts: &NewtonOptions,
    ) -> Result<CprSolution, FkError> {
        super::check_lengths(lengths)?;
        let o = CprOptions {
            max_iterations: opts.max_iterations,
            tolerance: super::effective_tolerance(self.joint_scale, opts.tolerance, lengths),
        };
        self.model
            .solve(lengths, guess, &o)
            .map_err(FkError::from_multibody)
    }

    /// Singularity measures of φ_q at coordinates `q` (seed step 5: a singular
    /// configuration is detected by the Jacobian φ_q).
    pub fn singularity(&self, q: &SVector<f64, N>) -> SingularityMeasure {
        self.model.singularity(q)
    }
}

/// One-shot [`ConstraintFk`] solve (builds the model each call; keep a [`ConstraintFk`]
/// for repeated solves).
pub fn constraints(
    g: &Geometry,
    lengths: &[f64; 6],
    guess: &Isometry3<f64>,
    opts: &NewtonOptions,
) -> Result<FkSolution, FkError> {
    ConstraintFk::new(g)?.solve(lengths, guess, opts)
}

impl FkError {
    fn from_multibody(e: MultibodyError) -> FkError {
        match e {
            MultibodyError::NotConverged {
                iterations,
                residual,
            } => FkError::NotConverged {
                iterations,
                residual,
            },
            other => FkError::Constraints(other.to_string()),
        }
    }
}
