//! What the all-modes forward kinematics returns.

use nalgebra::Isometry3;
use num_complex::Complex64;

/// One real assembly mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyMode {
    /// The pose of ring 2 in ring 1: `x₁ = pose · x₂`.
    pub pose: Isometry3<f64>,
    /// Largest leg-length error `max |C_i − l_i|` after the polish, m.
    pub residual: f64,
    /// Newton iterations of the real polish (on the six leg equations, from the endpoint
    /// of the homotopy path) that reached this pose.
    pub iterations: usize,
    /// Condition number of the dimensionless 6×6 leg Jacobian at the pose (the measure of
    /// [`crate::conditioning`]).
    pub condition_number: f64,
}

/// A complex solution, in the Study coordinates of the original (unscaled) instance.
///
/// `e` is scaled so that `e·e = Σ e_k² = 1`; then the complexified pose is
/// `R b = e b e*` and `t = 2 g e*` (quaternion products, `e*` the quaternion conjugate,
/// never the complex conjugate). For a real solution `e` is the unit quaternion of the
/// rotation and `g = ½ t e`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComplexSolution {
    /// Rotation part `(e₀, e₁, e₂, e₃)`, `e·e = 1`.
    pub e: [Complex64; 4],
    /// Translation part `(g₀, g₁, g₂, g₃)`, `e·g = 0`.
    pub g: [Complex64; 4],
    /// Largest `|C_i² − l_i²| / (2 l_i)` over the legs, m: the leg-length error to first
    /// order.
    pub residual: f64,
}

impl ComplexSolution {
    /// The complex translation `t = 2 g e*`.
    ///
    /// ```
    /// use num_complex::Complex64;
    /// use stewart_kinematics::assembly::ComplexSolution;
    /// let c = |x: f64| Complex64::new(x, 0.0);
    /// // The identity rotation and t = (0, 0, 1): g = ½ t e = (0, 0, 0, ½).
    /// let s = ComplexSolution { e: [c(1.0), c(0.0), c(0.0), c(0.0)],
    ///                           g: [c(0.0), c(0.0), c(0.0), c(0.5)], residual: 0.0 };
    /// assert_eq!(s.translation(), [c(0.0), c(0.0), c(1.0)]);
    /// ```
    pub fn translation(&self) -> [Complex64; 3] {
        let t = super::quat::mul(&self.g, &super::quat::conj(&self.e));
        [t[1] * 2.0, t[2] * 2.0, t[3] * 2.0]
    }

    /// Largest imaginary part of the coordinates (zero for a real solution).
    pub fn imaginary_part(&self) -> f64 {
        self.e
            .iter()
            .chain(self.g.iter())
            .map(|z| z.im.abs())
            .fold(0.0, f64::max)
    }
}

/// Every solution of one forward-kinematics instance.
#[derive(Clone, Debug, PartialEq)]
pub struct AllSolutions {
    /// The real assembly modes, polished, without duplicates, in no particular order.
    pub real: Vec<AssemblyMode>,
    /// With [`super::AllOptions::include_complex`], the solutions whose imaginary part is
    /// not negligible (they come in conjugate pairs); empty otherwise.
    pub complex: Vec<ComplexSolution>,
    /// Distinct finite solutions found, real and complex: 40 for a generic instance.
    pub finite_solutions: usize,
    /// Paths, over all attempts, that failed numerically (step size collapsed, singular
    /// Jacobian, Newton not converging at the end).
    pub paths_failed: usize,
    /// Paths of the last attempt that went to infinity: the instance has fewer than 40
    /// finite solutions (a special geometry).
    pub paths_diverged: usize,
    /// Homotopy runs made, each with its own `γ`.
    pub attempts: usize,
}

/// An instance whose solutions are all complex: the lengths do not assemble.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("no real assembly mode ({finite_solutions} finite solutions, {paths_failed} paths failed)")]
pub struct NoRealMode {
    /// [`AllSolutions::finite_solutions`].
    pub finite_solutions: usize,
    /// [`AllSolutions::paths_failed`].
    pub paths_failed: usize,
}

impl AllSolutions {
    /// `self` when it has a real assembly mode, else why not: the failure of a row in
    /// the batches (`stewart fk --batch --method all`, Python's `fk_all`).
    ///
    /// ```
    /// use stewart_kinematics::assembly::AllSolutions;
    /// let none = AllSolutions {
    ///     real: Vec::new(),
    ///     complex: Vec::new(),
    ///     finite_solutions: 40,
    ///     paths_failed: 0,
    ///     paths_diverged: 0,
    ///     attempts: 1,
    /// };
    /// let e = none.require_real().unwrap_err();
    /// assert_eq!(e.to_string(), "no real assembly mode (40 finite solutions, 0 paths failed)");
    /// ```
    pub fn require_real(self) -> Result<Self, NoRealMode> {
        if self.real.is_empty() {
            Err(NoRealMode {
                finite_solutions: self.finite_solutions,
                paths_failed: self.paths_failed,
            })
        } else {
            Ok(self)
        }
    }
}
