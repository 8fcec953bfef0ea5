//! What a solve returns: always a status and the best iterate, never a panic.

use serde::{Deserialize, Serialize};

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Converged to the requested tolerance.
    Solved,
    /// Converged to the acceptable tolerance over the required number of iterations.
    SolvedToAcceptableLevel,
    /// Converged to a stationary point of the constraint violation that is not feasible.
    LocallyInfeasible,
    /// Stopped at the iteration limit.
    MaxIterations,
    /// Stopped at the wall-time limit.
    MaxTime,
    /// The iterates diverge (|x| or the objective unbounded).
    Diverging,
    /// An evaluation failed at a point the solver could not avoid (e.g. the start).
    EvaluationError,
    /// Stopped by the user callback.
    UserStop,
    /// Failed in another way (e.g. the restoration phase failed, a numerical breakdown).
    Failed,
}

impl Status {
    /// True for `Solved` and `SolvedToAcceptableLevel`.
    pub fn is_success(self) -> bool {
        matches!(self, Status::Solved | Status::SolvedToAcceptableLevel)
    }

    /// The short name of the status in the command-line tools' JSON and the Python package:
    /// "solved", "acceptable", "infeasible", "max_iterations", "max_time", "diverging",
    /// "evaluation_error", "user_stop" or "failed".
    pub fn name(self) -> &'static str {
        match self {
            Status::Solved => "solved",
            Status::SolvedToAcceptableLevel => "acceptable",
            Status::LocallyInfeasible => "infeasible",
            Status::MaxIterations => "max_iterations",
            Status::MaxTime => "max_time",
            Status::Diverging => "diverging",
            Status::EvaluationError => "evaluation_error",
            Status::UserStop => "user_stop",
            Status::Failed => "failed",
        }
    }
}

/// Counters and timings of a solve.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Statistics {
    /// Iterations of the main algorithm (restoration iterations included).
    pub iterations: usize,
    /// Objective evaluations.
    pub n_obj: usize,
    /// Gradient evaluations.
    pub n_grad: usize,
    /// Constraint evaluations.
    pub n_con: usize,
    /// Jacobian evaluations.
    pub n_jac: usize,
    /// Hessian evaluations.
    pub n_hess: usize,
    /// Wall time in seconds, the whole solve.
    pub time_total_s: f64,
    /// Wall time in seconds spent in the problem's callbacks.
    pub time_eval_s: f64,
    /// Wall time in seconds spent in linear algebra (KKT assembly, factorisation, solves).
    pub time_linalg_s: f64,
}

/// The result of a solve: status, best iterate, multipliers, statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// How the solve ended.
    pub status: Status,
    /// The final (or best) primal iterate, length `n`.
    pub x: Vec<f64>,
    /// The constraint values `g(x)`, length `m`.
    pub g: Vec<f64>,
    /// The objective `f(x)` (unscaled).
    pub objective: f64,
    /// Multipliers of `g`, length `m`, with the sign convention of Ipopt: the Lagrangian is
    /// `f + lambda' g`.
    pub lambda: Vec<f64>,
    /// Multipliers of the lower variable bounds (>= 0), length `n`.
    pub z_l: Vec<f64>,
    /// Multipliers of the upper variable bounds (>= 0), length `n`.
    pub z_u: Vec<f64>,
    /// The final unscaled constraint violation (max norm).
    pub constraint_violation: f64,
    /// The final unscaled dual infeasibility (max norm).
    pub dual_infeasibility: f64,
    /// Counters and timings.
    pub stats: Statistics,
}
