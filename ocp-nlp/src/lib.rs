//! ocp-nlp: solvers for the smooth nonlinear program
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! with sparse derivatives: an interior-point method with a filter line search in the manner of
//! Wächter & Biegler (2006), and a line-search SQP whose QP subproblems are solved by clarabel.
//!
//! # The interior-point solver (the default)
//!
//! Ipopt's algorithm: inequalities get slacks, fixed variables become parameters, bounds are
//! relaxed by `bound_relax_factor`; a primal-dual barrier method with bound multipliers,
//! fraction-to-the-boundary rule and the kappa_Sigma safeguard; a filter line search with the
//! switching condition, Armijo, second-order corrections, Ipopt's filter reset and soft
//! restoration heuristics, and a feasibility restoration phase (the same interior-point method
//! applied to the l1 violation with a proximity term) that also detects local infeasibility;
//! inertia correction of the KKT matrix (`delta_w`, `delta_c`); monotone or adaptive (LOQO)
//! barrier updates; gradient-based scaling; least-squares multiplier initialisation. KKT
//! systems are factorised by a sparse LDLᵀ on faer's ordering and symbolic analysis (faer's
//! supernodal kernel for dense factors, a precomputed simplicial one otherwise; inertia read
//! from `D`) or, for tiny systems, faer's dense Bunch–Kaufman ([`linalg`]). From the same start points it takes the same
//! iterations as Ipopt 3.14 on the problems of its tests (HS71: 8, Rosenbrock: 21, ...).
//!
//! - Problem: an [`NlpProblem`] (or a [`SymbolicNlp`] from expressions), checked once into a
//!   [`ValidatedNlp`] that both solvers consume (one rule set: bounds of magnitude >= 1e19 are
//!   absent, as in Ipopt; see [`validated`]).
//! - Options: [`Options`] (serde; Ipopt's names and defaults where the meaning is the same).
//! - Log: `print_level = 5` prints Ipopt's iteration table to [`Options::output`].
//! - Callback: [`NlpProblem::intermediate`] sees every iteration and can stop the solve.
//! - Result: [`Solution`] with a [`Status`]; `Err(NlpError)` only for invalid input.
//!
//! # Place in the workspace
//!
//! ocp-nlp depends only on ocp-ad (for [`SymbolicNlp`]) and knows nothing of optimal control:
//! ocp-transcribe builds an [`NlpProblem`] from a transcribed OCP and solves it here, and the
//! Hock–Schittkowski tests (the `tests` crate) exercise it on its own.
//!
//! # Example
//!
//! Hock–Schittkowski 71 by the interior-point method, from its usual start:
//!
//! ```
//! use ocp_ad::Expr;
//! use ocp_nlp::{solve, Options, Status, SymbolicNlp};
//!
//! // min x0 x3 (x0 + x1 + x2) + x2  s.t.  x0 x1 x2 x3 >= 25,  |x|^2 = 40,  1 <= x <= 5
//! let x = Expr::symbols("x", 4);
//! let f = &x[0] * &x[3] * (&x[0] + &x[1] + &x[2]) + &x[2];
//! let g = [
//!     &x[0] * &x[1] * &x[2] * &x[3],
//!     &x[0] * &x[0] + &x[1] * &x[1] + &x[2] * &x[2] + &x[3] * &x[3],
//! ];
//! let mut nlp = SymbolicNlp::new(&x, &f, &g)?
//!     .with_bounds(&[1.0; 4], &[5.0; 4])?
//!     .with_constraint_bounds(&[25.0, 40.0], &[f64::INFINITY, 40.0])?
//!     .with_start(&[1.0, 5.0, 5.0, 1.0])?;
//! let sol = solve(&mut nlp, &Options::default())?;
//! assert_eq!(sol.status, Status::Solved);
//! assert!((sol.objective - 17.0140173).abs() < 1e-6);
//! assert_eq!(sol.stats.iterations, 8); // as Ipopt 3.14
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]
// Numerical loops index several vectors at once; iterator chains would obscure the maths.
#![allow(clippy::needless_range_loop)]

pub mod ampl;
pub mod error;
mod ipm;
pub mod linalg;
pub mod memory;
pub mod options;
pub mod problem;
pub mod result;
pub mod sqp;
pub mod symbolic;
pub mod validated;

pub use error::{BoundError, BoundOn, Matrix, NlpError};
pub use ipm::KktCache;
pub use options::{
    Algorithm, LinearSolverChoice, MuStrategy, Options, Output, ScalingMethod, WarmStartMu,
};
pub use problem::{EvalError, EvalResult, IterationInfo, NlpProblem};
pub use result::{Solution, Statistics, Status};
pub use symbolic::{SymbolicNlp, SymbolicNlpError};
pub use validated::{BoundKind, ValidatedNlp};

/// A primal-dual starting point for [`solve_warm`], in the problem's own (unscaled) terms.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WarmStart {
    /// Primal start, length `n`.
    pub x: Vec<f64>,
    /// Constraint multipliers, length `m` (Lagrangian `f + lambda' g`).
    pub lambda: Vec<f64>,
    /// Lower bound multipliers, length `n`.
    pub z_l: Vec<f64>,
    /// Upper bound multipliers, length `n`.
    pub z_u: Vec<f64>,
}

/// Solves the NLP from the problem's initial point.
///
/// Returns `Err` only for invalid options or inconsistent problem data; every solver outcome
/// (including failures) is a [`Solution`] with a [`Status`].
pub fn solve<P: NlpProblem + ?Sized>(
    problem: &mut P,
    opts: &Options,
) -> Result<Solution, NlpError> {
    solve_reusing(problem, opts, None, &mut KktCache::default())
}

/// Solves the NLP from a given primal-dual point (e.g. the solution of a nearby problem).
///
/// The interior-point solver pushes the start into the interior by `warm_start_bound_push`
/// and the bound multipliers above `warm_start_mult_bound_push`; the constraint multipliers
/// are taken as given (no least-squares estimate). The barrier parameter starts at the warm
/// point's average complementarity (at most `mu_init`; [`WarmStartMu::Complementarity`], the
/// default): HS071 from its solution then takes 1 iteration. With [`WarmStartMu::MuInit`]
/// (Ipopt's rule) a warm start pays off only with a small `mu_init`; with the default 0.1 the
/// barrier first pulls the iterate back towards the centre.
pub fn solve_warm<P: NlpProblem + ?Sized>(
    problem: &mut P,
    opts: &Options,
    warm: &WarmStart,
) -> Result<Solution, NlpError> {
    solve_reusing(problem, opts, Some(warm), &mut KktCache::default())
}

/// [`solve`] (`warm = None`) or [`solve_warm`], with the interior-point solver's KKT analysis
/// (fill-reducing ordering, symbolic factorisation) taken from `cache` when the NLP has the
/// structure of the last one solved with it (the same dimensions and derivative patterns once
/// fixed variables are removed and slacks added), and left there for the next call. The iterates are those of a solve without the
/// cache. For sequences of solves of one NLP structure, e.g. a re-solve at a tighter
/// tolerance; the SQP solver does not use it.
pub fn solve_reusing<P: NlpProblem + ?Sized>(
    problem: &mut P,
    opts: &Options,
    warm: Option<&WarmStart>,
    cache: &mut KktCache,
) -> Result<Solution, NlpError> {
    opts.validate()?;
    let nlp = ValidatedNlp::new(problem, warm)?;
    Ok(match opts.algorithm {
        Algorithm::InteriorPoint => ipm::solve(problem, nlp, opts, warm, cache),
        Algorithm::Sqp => sqp::solve_validated(problem, nlp, opts, warm),
    })
}
