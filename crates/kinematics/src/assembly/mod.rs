//! Every assembly mode (work in progress).

mod classify;
mod error;
mod gamma;
pub mod linalg;
mod options;
pub mod path;
mod polish;
mod quat;
mod scaling;
mod solution;
mod solve;
pub mod start;
mod start_data;
pub mod study;
pub mod taylor;
pub mod tracker;

pub use error::AssemblyError;
pub use gamma::gamma;
pub use options::AllOptions;
pub use solution::{AllSolutions, AssemblyMode, ComplexSolution};
pub use solve::solve_all;
