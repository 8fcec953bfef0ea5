//! The problem interface: what a solver needs to know of an NLP.
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! Bounds may be infinite (`f64::INFINITY` / `f64::NEG_INFINITY`, or any magnitude >= 1e19: see
//! [`crate::validated`] for the rules every solver applies); a row with `g_L == g_U` is an
//! equality. Derivatives are sparse with fixed patterns: the Jacobian of `g` as `(row, col)` pairs
//! and the Hessian of the Lagrangian `sigma f(x) + lambda' g(x)` as its lower triangle
//! (`row >= col`). Values are written in the order of the pattern. Patterns may repeat an
//! entry; repeated entries are summed.

use thiserror::Error;

/// A failed evaluation (a NaN, a domain error, anything the model cannot compute at `x`).
///
/// The solver treats it as a rejected trial point, never as a crash.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("evaluation failed: {0}")]
pub struct EvalError(pub String);

/// Result of one callback.
pub type EvalResult<T = ()> = Result<T, EvalError>;

/// A smooth nonlinear program with sparse first and second derivatives.
///
/// Evaluation methods take `&mut self` so that an implementation can keep its own
/// workspace without interior mutability.
pub trait NlpProblem {
    /// Number of variables `n`.
    fn n(&self) -> usize;
    /// Number of constraints `m` (rows of `g`).
    fn m(&self) -> usize;
    /// Writes the variable bounds (length `n`) and the constraint bounds (length `m`).
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]);
    /// Writes the starting point (length `n`).
    fn initial_point(&self, x: &mut [f64]);
    /// The objective `f(x)`.
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64>;
    /// The gradient of `f` (dense, length `n`).
    fn gradient(&mut self, x: &[f64], grad: &mut [f64]) -> EvalResult;
    /// The constraint values `g(x)` (length `m`).
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult;
    /// The Jacobian pattern of `g` as `(row, col)` pairs; fixed for the life of the problem.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// The Jacobian values in the order of [`NlpProblem::jacobian_structure`].
    fn jacobian_values(&mut self, x: &[f64], vals: &mut [f64]) -> EvalResult;
    /// The lower-triangular (`row >= col`) pattern of the Hessian of the Lagrangian.
    fn hessian_structure(&self) -> Vec<(usize, usize)>;
    /// Values of the Hessian of `sigma f(x) + sum_i lambda_i g_i(x)` in the order of
    /// [`NlpProblem::hessian_structure`].
    fn hessian_values(
        &mut self,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> EvalResult;
    /// Called after every iteration with its summary; return `false` to stop the solve
    /// (status `UserStop`). The default continues.
    fn intermediate(&mut self, info: &IterationInfo) -> bool {
        let _ = info;
        true
    }
}

/// What the solver reports to [`NlpProblem::intermediate`] after each iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationInfo {
    /// Iteration number (restoration iterations included).
    pub iter: usize,
    /// True during the feasibility restoration phase.
    pub restoration: bool,
    /// Objective at the current iterate (unscaled; in restoration, the restoration objective).
    pub objective: f64,
    /// Constraint violation (max norm, unscaled).
    pub inf_pr: f64,
    /// Dual infeasibility (max norm, scaled).
    pub inf_du: f64,
    /// Barrier parameter.
    pub mu: f64,
    /// Max norm of the primal step.
    pub d_norm: f64,
    /// Hessian regularisation delta_w used for the step (0 if none).
    pub regularization: f64,
    /// Step size for the bound multipliers.
    pub alpha_du: f64,
    /// Primal step size.
    pub alpha_pr: f64,
    /// Number of line-search trial points.
    pub ls_trials: usize,
}
