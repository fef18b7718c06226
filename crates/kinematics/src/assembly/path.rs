//! The parameter path of the homotopy, with the "gamma trick".
//!
//! The path runs from the start parameters `p_S` (at `t = 1`) to the target `p_T`
//! (at `t = 0`) along the complex line through them,
//!
//! ```text
//! p(t) = p_T + τ(t) (p_S − p_T),      τ(t) = γ t / (1 + (γ − 1) t),
//! ```
//!
//! with a random complex `γ`. For all but finitely many `γ` on the unit circle the path
//! avoids the parameters where two solutions meet, so each of the start solutions is
//! continued to a solution of the target, and every isolated target solution is reached
//! (Morgan & Sommese 1989, "Coefficient-parameter polynomial continuation";
//! Sommese & Wampler 2005, *The numerical solution of systems of polynomials*, ch. 7).

use super::study::Params;
use num_complex::Complex64;

/// A parameter path `p(t)`, `t ∈ [0, 1]`, from `start` (`t = 1`) to `target` (`t = 0`).
#[derive(Clone, Copy, Debug)]
pub struct ParameterPath {
    target: Params,
    delta: Params,
    gamma: Complex64,
}

impl ParameterPath {
    /// The path from `start` to `target` with the constant `gamma` (`γ = 1` is the straight
    /// segment; `γ` must not be `0`, and `γ = −1` would send the path through infinity).
    ///
    /// ```
    /// use num_complex::Complex64;
    /// use stewart_kinematics::assembly::path::ParameterPath;
    /// use stewart_kinematics::assembly::study::Params;
    /// let one = Complex64::new(1.0, 0.0);
    /// let s = Params::from_joints(&[[one; 3]; 6], &[[one; 3]; 6], &[one; 6]);
    /// let t = Params::from_joints(&[[one * 2.0; 3]; 6], &[[one; 3]; 6], &[one; 6]);
    /// let path = ParameterPath::new(&s, &t, Complex64::new(0.6, 0.8));
    /// assert_eq!(path.params_at(1.0).d, s.d);
    /// assert_eq!(path.params_at(0.0).d, t.d);
    /// ```
    pub fn new(start: &Params, target: &Params, gamma: Complex64) -> Self {
        ParameterPath {
            target: *target,
            delta: start.minus(target),
            gamma,
        }
    }

    /// `τ(t)` and its derivative `dτ/dt`.
    pub fn tau(&self, t: f64) -> (Complex64, Complex64) {
        let den = Complex64::new(1.0, 0.0) + (self.gamma - 1.0) * t;
        (self.gamma * t / den, self.gamma / (den * den))
    }

    /// The parameters at `t`.
    pub fn params_at(&self, t: f64) -> Params {
        if t == 0.0 {
            return self.target;
        }
        let (tau, _) = self.tau(t);
        let mut p = self.target;
        for i in 0..6 {
            for k in 0..3 {
                p.d[i][k] += tau * self.delta.d[i][k];
                p.s[i][k] += tau * self.delta.s[i][k];
            }
            p.lambda[i] += tau * self.delta.lambda[i];
        }
        p
    }

    /// The direction `p_S − p_T` along which `τ` moves the parameters.
    pub fn direction(&self) -> &Params {
        &self.delta
    }

    /// The target parameters (`t = 0`).
    pub fn target(&self) -> &Params {
        &self.target
    }
}
