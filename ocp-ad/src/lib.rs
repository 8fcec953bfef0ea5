//! # ocp-ad: symbolic expression graphs, compiled tapes, exact sparse derivatives, duals
//!
//! A model is a set of scalar functions `y = F(x)`, `F: R^n -> R^m`, written with [`Expr`]
//! (or generically over any [`Scalar`]). Expressions are hash-consed DAG nodes: structurally
//! equal sub-expressions are one node, constants are folded and trivial identities applied at
//! construction, so common sub-expressions are shared for free.
//!
//! * **Compilation.** [`Function::new`] turns outputs into a flat tape of scalar instructions
//!   over a register file (registers reused by liveness). Evaluation is generic over
//!   `T: Scalar`, allocation-free with a caller-owned [`Workspace`], and `Function` is
//!   `Send + Sync`.
//! * **Derivatives by source transformation.** [`gradient`], [`jacobian`], [`hessian`],
//!   [`jvp`], [`vjp`] build new expression graphs. Reverse mode on the DAG: for an output `y`
//!   the adjoints `ȳ_v = ∂y/∂v` satisfy `ȳ_y = 1`, `ȳ_c = Σ_{p parent of c} ȳ_p ∂p/∂c`, one
//!   sweep in reverse topological order, linear in the DAG size (forward mode, for [`jvp`],
//!   propagates tangents `ẋ_v = Σ_c ∂v/∂c ẋ_c` the other way). A Jacobian takes one reverse
//!   sweep per output row over that row's sub-DAG, or one forward sweep per column over that
//!   variable's forward cone when there are fewer columns than rows. The Hessian of `f` is the
//!   Jacobian of the gradient graph `∇f` (reverse over reverse), lower triangle only: the
//!   sweep of row `i` visits only the nodes that depend on some of `x_0..x_i`. Only
//!   paths that exist create entries and zeros are folded away, so the sparsity pattern is
//!   exactly the structural one.
//!   [`Function::jacobian`] and [`Function::hessian_of_weighted_sum`] give compiled
//!   [`SparseFunction`]s whose [`Sparsity`] is known without evaluation; the latter is
//!   `∇²_x Σ_k w_k F_k(x)` with the weights `w` as extra inputs (an NLP passes multipliers).
//!   [`substitute`] replaces symbols by expressions; [`Function::call`] applies a compiled
//!   function to expressions.
//! * **Dual numbers.** [`Dual`] (`a + b ε`, `ε² = 0`) gives directional derivatives, and
//!   [`HyperDual`] (`a + b ε₁ + c ε₂ + d ε₁ε₂`, `ε₁² = ε₂² = 0`) gives exact second derivatives
//!   `∂²f/∂x_i∂x_j` in the `ε₁ε₂` part.
//! * **Linear algebra.** [`linalg`] has `Vec3`, `Mat3` with rotations, and dynamic
//!   `Vector`/`Matrix`, all generic over `Scalar`.
//!
//! ## Place in the workspace
//!
//! ```text
//!    robotics     ocp-transcribe
//!       |    \       |       \
//!       |    ocp-core       ocp-nlp
//!        \      |          /
//!         '---- ocp-ad ---'        <- this crate
//! ```
//!
//! The bottom layer: it depends on no other crate of the workspace, and all of them build on
//! it. ocp-core writes models as [`Expr`]; ocp-nlp's symbolic front end takes [`gradient`],
//! [`jacobian`] and [`hessian`]; ocp-transcribe compiles knot functions once as [`Function`]s
//! with their sparse Jacobians and Lagrangian Hessians; robotics writes kinematics and dynamics
//! once over [`Scalar`] (values, duals or graphs).
//!
//! Inside: `expr` (the hash-consed [`Expr`]: interning, construction-time folding, traversals,
//! elementary functions, operators, printing), `derivative` (symbolic sweeps), `function`
//! (compilation to a tape and its interpreter), [`Sparsity`], [`Dual`] / [`HyperDual`],
//! [`Scalar`] and [`linalg`].
//!
//! Evaluation cost: the tape interpreter runs a 6-joint forward kinematics in less than twice
//! the time of the same code compiled natively (`cargo bench -p ocp-ad --bench kinematics`
//! prints the ratio).
//!
//! ## Example
//!
//! Build `F(x, y) = (exp(sin(x) y + 2x) / (1 + y²), x y)`, compile it, evaluate it, and get its
//! sparse Jacobian and the Hessian of `w₀ F₀ + w₁ F₁`:
//!
//! ```
//! use ocp_ad::{Expr, Function};
//! # fn main() -> Result<(), ocp_ad::AdError> {
//! let x = Expr::symbol("x");
//! let y = Expr::symbol("y");
//! let f = (x.sin() * &y + 2.0 * &x).exp() / (1.0 + &y * &y);
//! let fun = Function::new("f", &[&x, &y], &[&f, &(&x * &y)])?;
//! let out = fun.eval(&[0.3, 1.2])?;
//! assert!((out[1] - 0.36).abs() < 1e-15);
//!
//! // 2 x 2, all four entries structurally nonzero; values in pattern (column-major) order.
//! let jac = fun.jacobian()?;
//! assert_eq!(jac.pattern.nnz(), 4);
//! let d = jac.eval_dense(&[0.3, 1.2])?;
//! assert_eq!(d[1], vec![1.2, 0.3]); // ∂(x y)/∂x = y, ∂(x y)/∂y = x
//!
//! // Inputs x, y, w0, w1; the lower triangle of ∇²(w0 F0 + w1 F1).
//! let hess = fun.hessian_of_weighted_sum()?;
//! assert_eq!(hess.function.n_in(), 4);
//! let h = hess.eval_dense(&[0.3, 1.2, 0.0, 1.0])?; // w = (0, 1): the Hessian of x y
//! assert_eq!(h, vec![vec![0.0, 0.0], vec![1.0, 0.0]]);
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]

mod derivative;
mod dual;
mod error;
mod expr;
mod function;
mod fx;
pub mod linalg;
mod scalar;
mod sparsity;

pub use derivative::{gradient, hessian, jacobian, jvp, substitute, vjp, SparseExpr};
pub use dual::{Dual, HyperDual};
pub use error::AdError;
pub use expr::Expr;
pub use function::{Function, SparseFunction, Workspace};
pub use scalar::Scalar;
pub use sparsity::Sparsity;
