//! Every assembly mode: forward kinematics that finds all solutions.
//!
//! For given leg lengths a general 6-6 Gough–Stewart platform has up to 40 poses (real or
//! complex); all 40 can be real (Dietmaier 1998). [`solve_all`] finds all of them: each
//! real one is polished by Newton's method to a leg-length residual `≤ 1e-12 m` and comes
//! with its Jacobian condition number; the complex ones are returned on request.
//!
//! ```
//! use nalgebra::{Isometry3, Point3, Vector3};
//! use stewart_kinematics::assembly::{solve_all, AllOptions};
//!
//! let base = [[1.0, 0.0, 0.0], [0.5, 0.8, 0.1], [-0.5, 0.9, 0.0],
//!             [-1.0, 0.1, -0.1], [-0.4, -0.9, 0.0], [0.6, -0.8, 0.1]].map(Vector3::from);
//! let platform = [[0.6, 0.3, 0.0], [0.1, 0.6, 0.1], [-0.5, 0.4, 0.0],
//!                 [-0.6, -0.2, 0.0], [-0.1, -0.6, -0.1], [0.5, -0.4, 0.0]].map(Vector3::from);
//! let pose = Isometry3::new(Vector3::new(0.02, -0.03, 0.8), Vector3::new(0.1, 0.05, -0.2));
//! let lengths: [f64; 6] =
//!     std::array::from_fn(|i| (pose * Point3::from(platform[i]) - Point3::from(base[i])).norm());
//!
//! let all = solve_all(&base, &platform, &lengths, &AllOptions::default()).unwrap();
//! assert_eq!(all.finite_solutions, 40);
//! assert!(all.real.iter().any(|m| (m.pose.translation.vector - pose.translation.vector).norm()
//!     < 1e-9 && m.pose.rotation.angle_to(&pose.rotation) < 1e-9));
//! ```
//!
//! # Method: a parameter homotopy in Study coordinates
//!
//! * **Equations** ([`study`]). The pose is written in Study (soma) coordinates `(e, g)`,
//!   `e` the rotation quaternion and `g = ½ t e`. The leg conditions `C_i = l_i` of seed
//!   eqs. (2)–(3) become six quadrics `|2g + e b_i − a_i e|² = l_i² |e|²`, plus the Study
//!   quadric `e·g = 0` and a random complex linear patch `c·(e, g) = 1`: seven quadrics in
//!   seven unknowns whose generic number of finite solutions is 40 (Husty 1996, "An
//!   algorithm for solving the direct kinematics of general Stewart–Gough platforms",
//!   Mech. Mach. Theory 31(4); Wampler 1996, "Forward displacement analysis of general
//!   six-in-parallel SPS (Stewart) platform manipulators using soma coordinates",
//!   Mech. Mach. Theory 31(3)).
//! * **Start system** ([`start`]). One generic complex instance and its 40 solutions,
//!   computed once by monodromy and stored as constants (see *Regenerating* below).
//! * **Homotopy** ([`path`]). The parameters (joints and squared lengths, on which the
//!   equations depend linearly) move from the start instance to the target along a complex
//!   arc chosen by a random `γ` ("gamma trick"; Morgan & Sommese 1989, "Coefficient-parameter
//!   polynomial continuation", Appl. Math. Comput. 29; Sommese & Wampler 2005, *The
//!   numerical solution of systems of polynomials arising in engineering and science*,
//!   ch. 7). For all but finitely many `γ` every isolated target solution is the end of one
//!   of the 40 paths.
//! * **Tracking** ([`tracker`], [`taylor`]). A fifth-order Taylor predictor whose
//!   coefficients come exactly from the equations' structure, and a Newton corrector that
//!   must contract, with an adaptive step; fixed-size complex arithmetic, no allocation per
//!   step. The 40 paths run four at a time in SIMD lanes ([`bundle`], [`field`]), on the
//!   calling thread and rayon's pool, which share a queue of paths.
//! * **Checks.** The endpoints must be 40 distinct finite points. When a path fails or two
//!   paths end on the same point (a path jumped), the whole homotopy is run again with a new
//!   `γ` and the endpoint sets are merged, up to [`AllOptions::max_attempts`] runs.
//! * **Real modes.** Endpoints with negligible imaginary part become poses, are polished by
//!   real Newton on the six leg equations, and duplicates are removed.
//!
//! The instance is first centred and scaled to unit size (module `scaling`), which
//! leaves the solutions unchanged up to the similarity.
//!
//! # Special geometries
//!
//! Planar base and platform are covered (Study coordinates do not mind). Geometries with
//! fewer than 40 finite solutions (for instance two identical hexagonal rings) are covered
//! too: the paths of the missing solutions go to infinity and are counted in
//! [`AllSolutions::paths_diverged`]. Geometries whose modes form a continuum are refused
//! with a typed error: all joints of a ring on one line ([`AssemblyError::CollinearJoints`]),
//! two legs between the same pair of joints ([`AssemblyError::DuplicateLeg`]).
//!
//! # Singular poses
//!
//! Leg lengths of a pose on the singularity surface (`det J = 0`, a fold: two modes
//! coincide) make a double solution. The leg lengths then fix the pose only to about the
//! square root of their own accuracy, and that is what comes out: the singular pose among
//! the real modes, within about `1e-7` of the size of the robot, met to the residual
//! tolerance and with a condition number of `1e7` or more, sometimes as two modes that
//! close together (test `a_singular_pose_is_found_to_the_accuracy_a_double_root_allows`).
//! When the two paths end on the same point, [`AllSolutions::finite_solutions`] counts it
//! once (39); it never exceeds 40, however differently homotopy runs with other `γ`
//! approximate a double root. Solutions of higher multiplicity, where the tracker's Newton corrector cannot
//! contract, end as [`AllSolutions::paths_failed`].
//!
//! # Regenerating the start system
//!
//! ```text
//! cargo run --release -p stewart-kinematics --example assembly_start_system -- [SEED] \
//!     > crates/kinematics/src/assembly/start_data.rs
//! ```
//!
//! The example draws a random complex instance with one known solution and moves its
//! parameters around random loops (monodromy), tracking every known solution with this
//! module's tracker, until 40 distinct solutions are known.

pub mod bundle;
mod chart;
mod classify;
mod error;
pub mod field;
mod gamma;
pub mod linalg;
mod options;
pub mod path;
mod polish;
pub mod published;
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
pub use scaling::target_params;
pub use solution::{AllSolutions, AssemblyMode, ComplexSolution, NoRealMode};
pub use solve::solve_all;
