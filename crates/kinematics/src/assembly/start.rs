//! The generic start instance of the parameter homotopy and its 40 solutions.
//!
//! The numbers live in `start_data.rs`, written once by the example program
//! `assembly_start_system` (a monodromy run from one random complex instance, see the
//! module documentation of [`crate::assembly`]) and committed with the source.

use super::start_data;
use super::study::{Params, Patch, Point};
use std::sync::OnceLock;

/// Number of finite solutions of a generic instance (Husty 1996; Wampler 1996).
pub const GENERIC_SOLUTION_COUNT: usize = 40;

/// A complex instance with all of its solutions.
#[derive(Clone, Debug, PartialEq)]
pub struct StartSystem {
    /// The instance's parameters.
    pub params: Params,
    /// The patch `c·(e, g) = 1` the solutions are written in.
    pub patch: Patch,
    /// Its solutions, in patch coordinates.
    pub solutions: Vec<Point>,
    /// Seed of the generator run that produced the instance.
    pub seed: u64,
}

impl StartSystem {
    /// The start system shipped with the crate.
    ///
    /// ```
    /// use stewart_kinematics::assembly::start::{StartSystem, GENERIC_SOLUTION_COUNT};
    /// let s = StartSystem::builtin();
    /// assert_eq!(s.solutions.len(), GENERIC_SOLUTION_COUNT);
    /// ```
    pub fn builtin() -> &'static StartSystem {
        static START: OnceLock<StartSystem> = OnceLock::new();
        START.get_or_init(|| {
            let patch = Patch {
                c: start_data::PATCH,
            };
            let solutions = start_data::SOLUTIONS
                .iter()
                .filter_map(|s| {
                    let e = [s[0], s[1], s[2], s[3]];
                    let g = [s[4], s[5], s[6], s[7]];
                    patch.reduce(&e, &g)
                })
                .collect();
            StartSystem {
                params: Params::from_joints(
                    &start_data::BASE,
                    &start_data::PLATFORM,
                    &start_data::LAMBDA,
                ),
                patch,
                solutions,
                seed: start_data::SEED,
            }
        })
    }
}
