//! ocp-transcribe: direct transcription of optimal control problems into sparse NLPs.
//!
//! A [`ocp_core::Model`] becomes a sparse [`ocp_nlp::NlpProblem`] ([`TranscribedNlp`]) by one of
//! three transcriptions ([`Method`]): Chebyshev–Gauss–Lobatto pseudospectral collocation exactly
//! as in Section 5.3 of Yu Zhao's thesis, trapezoidal and Hermite–Simpson collocation. The
//! solution ([`OcpSolution`]) is interpolated between knots, verified densely and by
//! re-simulation, and can be refined with check points and more knots ([`solve`]).
#![warn(missing_docs)]
// Index loops over grid points and states mirror the equations (5.28)-(5.32).
#![allow(clippy::needless_range_loop)]

pub mod chebyshev;
pub mod error;
pub mod grid;
pub mod nlp;
pub mod report;
pub mod solution;
pub mod solve;

pub use error::TranscribeError;
pub use grid::{Grid, Method};
pub use nlp::{CheckPoint, TranscribedNlp};
pub use solution::{OcpSolution, Timings, Verification};
pub use solve::{solve, solve_warm, Solve, SolverOptions, Transcription};
