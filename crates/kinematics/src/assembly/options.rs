//! Options of the all-modes forward kinematics.

use super::error::AssemblyError;
use super::tracker::TrackSettings;

/// Options of [`super::solve_all`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AllOptions {
    /// Also return the solutions with non-negligible imaginary part.
    pub include_complex: bool,
    /// Seed of the random complex constants `γ` of the homotopy (one per attempt).
    pub gamma_seed: u64,
    /// Most homotopy runs, each with a new `γ`, while fewer than 40 distinct finite
    /// solutions have been found and some path failed or two paths met (1 to 100).
    pub max_attempts: usize,
    /// Track the 40 paths on rayon's thread pool instead of the calling thread.
    pub parallel: bool,
    /// A solution is real when its imaginary part, relative to its size in the scaled
    /// Study coordinates, is below this.
    pub imaginary_tolerance: f64,
    /// Leg-length residual, m, that the real Newton polish must reach for a mode to be
    /// returned.
    pub residual_tolerance: f64,
    /// Two polished real modes closer than this (relative to the size of the robot, in
    /// position and in rotation angle) are the same mode.
    pub duplicate_tolerance: f64,
    /// Settings of the path tracker.
    pub tracking: TrackSettings,
}

impl Default for AllOptions {
    fn default() -> Self {
        AllOptions {
            include_complex: false,
            gamma_seed: 0x5EED_6A33_A5E0,
            max_attempts: 3,
            parallel: true,
            imaginary_tolerance: 1e-7,
            residual_tolerance: 1e-12,
            duplicate_tolerance: 1e-8,
            tracking: TrackSettings::default(),
        }
    }
}

impl AllOptions {
    /// Checks every option is in range.
    pub fn validate(&self) -> Result<(), AssemblyError> {
        if !(1..=100).contains(&self.max_attempts) {
            return Err(AssemblyError::InvalidOption {
                field: "max_attempts",
                value: self.max_attempts as f64,
                why: "must lie between 1 and 100",
            });
        }
        for (field, value) in [
            ("imaginary_tolerance", self.imaginary_tolerance),
            ("residual_tolerance", self.residual_tolerance),
            ("duplicate_tolerance", self.duplicate_tolerance),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(AssemblyError::InvalidOption {
                    field,
                    value,
                    why: "must be a finite number > 0",
                });
            }
        }
        self.tracking.validate()
    }
}
