//! ocp-nlp: solvers for the smooth nonlinear program
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! with sparse derivatives: an interior-point method with a filter line search in the manner of
//! Wächter & Biegler (2006), and a line-search SQP whose QP subproblems are solved by clarabel.
#![warn(missing_docs)]

pub mod problem;
pub mod result;
pub mod sqp;
pub mod symbolic;

pub use problem::{EvalError, EvalResult, NlpProblem};
pub use result::{Solution, Statistics, Status};
pub use symbolic::{SymbolicNlp, SymbolicNlpError};
