//! ocp-transcribe: direct transcription of optimal control problems into sparse NLPs.
//!
//! A [`ocp_core::Model`] becomes a sparse [`ocp_nlp::NlpProblem`] ([`TranscribedNlp`]) by one of
//! three transcriptions ([`Method`]): Chebyshev–Gauss–Lobatto pseudospectral collocation exactly
//! as in Section 5.3 of Yu Zhao's thesis, trapezoidal and Hermite–Simpson collocation. The
//! solution ([`OcpSolution`]) is interpolated between knots, verified densely and by
//! re-simulation, and can be refined with check points and more knots ([`solve()`]).
//!
//! ```
//! use ocp_core::Ocp;
//! use ocp_transcribe::{Solve, SolverOptions, Transcription};
//! # fn main() -> Result<(), ocp_transcribe::TranscribeError> {
//! let mut ocp = Ocp::new("double_integrator");
//! let [x, v] = ocp.states(["x", "v"]);
//! let u = ocp.control("u");
//! let tf = ocp.free_final_time(0.1..=10.0, 2.0);
//! ocp.dynamics([&v, &u]);
//! ocp.bounds(&u, -1.0..=1.0);
//! ocp.initial([(&x, 0.0), (&v, 0.0)]);
//! ocp.final_([(&x, 1.0), (&v, 0.0)]);
//! ocp.minimize(tf.clone());
//! let sol = ocp.solve(&Transcription::chebyshev_lobatto(20), &SolverOptions::default())?;
//! assert!(sol.status.is_success());
//! assert!((sol.tf - 2.0).abs() < 0.02); // bang-bang optimum: tf = 2 sqrt(d)
//! let x_mid = sol.value("x", 0.5 * sol.tf).unwrap(); // barycentric interpolation
//! assert!((x_mid - 0.5).abs() < 1e-2); // halfway by symmetry
//! println!("{}", sol.verification.max_violation_dense); // between the knots
//! # Ok(())
//! # }
//! ```
//!
//! The time split of every solve is in [`OcpSolution::timings`] (model build, derivative
//! generation and compilation, NLP solve).
#![warn(missing_docs)]
// Index loops over grid points and states mirror the equations (5.28)-(5.32).
#![allow(clippy::needless_range_loop)]

pub mod chebyshev;
pub mod error;
mod extract;
pub mod grid;
pub mod nlp;
pub mod options;
mod refine;
pub mod report;
mod sample;
pub mod solution;
pub mod solve;
mod verify;
mod warm;

pub use error::TranscribeError;
pub use grid::{Grid, Method};
pub use nlp::export::{cold_round, first_round, symbolic_nlp_for, DagError, DagNode, NlpDag};
pub use nlp::{CheckPoint, TranscribedNlp};
pub use options::{OptionsError, RunningCost, SolverOptions, Transcription};
pub use solution::{OcpSolution, SolutionError, Timings, Verification};
pub use solve::{solve, solve_warm, Solve};
