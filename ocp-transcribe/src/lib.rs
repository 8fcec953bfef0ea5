//! ocp-transcribe: direct transcription of optimal control problems into sparse NLPs.
//!
//! Its place in the layers: a model from ocp-core (the builder [`ocp_core::Ocp`] or a problem
//! file) becomes a sparse [`ocp_nlp::NlpProblem`] here, which ocp-nlp solves; the result comes
//! back as an [`OcpSolution`], interpolated and verified.
//!
//! ```text
//!    robotics/thesis, the `ocp` command
//!         |
//!    ocp-transcribe   model -> NLP on a mesh -> solution, verification, refinement
//!      /        \
//!  ocp-core    ocp-nlp
//!      \        /
//!       ocp-ad
//! ```
//!
//! The pipeline, one module per step: [`options`] (what to solve with, validated), [`nlp`]
//! (the transcribed NLP: knot functions compiled once, their derivatives assembled into the
//! sparse Jacobian and Hessian), the refinement rounds (check points at the worst dense
//! samples, then more knots), extraction of the solution, warm starts, verification (dense
//! samples between the knots, re-simulation of the dynamics) and [`report`].
//!
//! Four transcriptions ([`Method`]): Chebyshev–Gauss–Lobatto pseudospectral collocation
//! exactly as in Section 5.3 of Yu Zhao's thesis, trapezoidal and Hermite–Simpson
//! collocation, and the hp mesh ([`Grid::mesh`]: Legendre–Gauss–Radau intervals of their own
//! degrees, controls free to jump at boundaries) that hp mesh refinement
//! ([`SolverOptions::adaptive_mesh`]) builds from any of them until the solution is
//! verified: its control, re-simulated, reproduces the states within
//! [`SolverOptions::mesh_tolerance`] ([`Verification::verified`]). A constraint at a point of the horizon (`Ocp::point`, `At::Point(s)`) is
//! imposed exactly at `t0 + s (tf - t0)` through the interpolant between the knots, as the
//! check points of the refinement impose path constraints. Fixed parameters
//! (`Ocp::fixed_parameter`) are inputs of the compiled functions whose values the transcribed
//! NLP holds: [`Solve::prepare`] compiles once, [`PreparedSolve::set_parameter`] changes a
//! value and [`PreparedSolve::solve`] re-solves, warm-started, without deriving again.
//!
//! ```
//! use ocp_transcribe::prelude::*;
//! # fn main() -> Result<(), TranscribeError> {
//! let mut ocp = Ocp::new("double_integrator");
//! let [x, v] = ocp.states(["x", "v"]);
//! let u = ocp.control("u");
//! let reach = ocp.fixed_parameter("reach", 1.0);
//! let tf = ocp.free_final_time(0.1..=10.0, 2.0);
//! ocp.ode(&x, v.clone());
//! ocp.ode(&v, u.clone());
//! ocp.bounds(&u, -1..=1);
//! ocp.initial([(&x, 0), (&v, 0)]);
//! ocp.final_([(&v, 0)]);
//! let xf = ocp.final_value(&x);
//! ocp.boundary(&(&xf - &reach), 0.0);
//! ocp.minimize(tf.clone());
//! let mut s = ocp.prepare(&Transcription::chebyshev_lobatto(20), &SolverOptions::default())?;
//! let sol = s.solve()?;
//! assert!(sol.status.is_success(), "{:?}", sol.status);
//! assert!((sol.tf - 2.0).abs() < 0.02); // bang-bang optimum: tf = 2 sqrt(d)
//! let x_mid = sol.value("x", 0.5 * sol.tf).unwrap(); // barycentric interpolation
//! assert!((x_mid - 0.5).abs() < 1e-2); // halfway by symmetry
//! s.set_parameter("reach", 4.0)?; // twice the time, nothing derived again
//! let far = s.solve()?;
//! assert!((far.tf - 4.0).abs() < 0.04);
//! assert!(far.timings.derivatives_s <= sol.timings.derivatives_s);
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
pub mod memory;
mod mesh;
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
pub use solution::{MeshInterval, MeshRound, OcpSolution, SolutionError, Timings, Verification};
pub use solve::{solve, solve_warm, PreparedSolve, Solve};

/// What a model writer needs: `use ocp_transcribe::prelude::*;`.
pub mod prelude {
    pub use crate::{
        Method, OcpSolution, OptionsError, PreparedSolve, SolutionError, Solve, SolverOptions,
        TranscribeError, Transcription,
    };
    pub use ocp_ad::Expr;
    pub use ocp_core::{At, Bounds, Guess, GuessError, Model, ModelError, Ocp};
    pub use ocp_nlp::Status;
}
