//! The seed's forward kinematics of the climbing parallel robot (CPR): Newton–Raphson on
//! the 49 constraint equations of seed eq. (4) over 7 bodies.
//!
//! Ring 1 is the ground. Bodies 0–5 are the six legs, each the cylinder and rod merged
//! into one body whose origin sits at the universal joint `A_i` and whose local `z'` axis
//! runs along the leg; body 6 is ring 2. The 49 coordinates are
//! `q = [q_0, …, q_5, q_ring]`, `q_k = [x, y, z, e0, e1, e2, e3]`, and the 49 equations
//! `φ = [φ^K (36); φ^D (6); φ^P (7)]` are, per leg: the universal joint with ring 1 (4),
//! `B_i` of ring 2 on the leg axis (2), the actuator length `C_i` as the axial position
//! of `B_i` (1), and one Euler normalization per body (see [`CprModel::phi`] for the
//! exact rows).
//!
//! [`CprModel::solve`] exploits the arrowhead sparsity of `φ_q`: each Newton step is
//! solved by eliminating the legs onto ring 2's 7×7 Schur complement, without heap
//! allocation. [`CprModel::singularity`] gives the determinant and condition number of
//! `φ_q`; [`CprModel::system`] builds the same equations from the general joint library.

mod equations;
mod model;
mod schur;
mod singularity;
mod solve;
mod system;

pub use equations::{DRIVER_ROWS, N, NORM_ROWS, RING};
pub use model::{hexagonal_layout, CprModel};
pub use singularity::{SingularityMeasure, SINGULAR_CONDITION};
pub use solve::{CprOptions, CprSolution};
