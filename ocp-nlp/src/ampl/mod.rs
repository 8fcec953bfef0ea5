//! The AMPL solver interface: `.nl` files in, `.sol` files out.
//!
//! An `.nl` file (D. M. Gay, *Writing .nl Files*, 2005) describes
//!
//! ```text
//! min/max f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! as header counts, expression segments (`C` constraints, `O` objectives, `V` defined
//! variables, in AMPL's prefix opcodes), linear parts (`J`, `G`), bounds (`b`, `r`), starting
//! values (`x`, `d`) and Jacobian column counts (`k`). [`read_nl`] reads both the text (`g`) and
//! the binary (`b`) encoding into an [`NlModel`] whose functions are ocp-ad expressions, so
//! derivatives and their sparsity come from ocp-ad. [`NlModel::to_nlp`] turns the model into an
//! [`crate::SymbolicNlp`] (a maximisation becomes the minimisation of `-f`), and
//! [`NlModel::ampl_objective`] / [`NlModel::ampl_duals`] map a [`crate::Solution`] back to the
//! model's sense and AMPL's dual signs. [`write_sol`] writes the `.sol` file AMPL and Pyomo read
//! back. The `ocp-nlp` executable (`src/bin/ocp-nlp.rs`) puts these together as AMPL and Pyomo
//! call solvers: `ocp-nlp STUB -AMPL key=value ...`.
//!
//! ```no_run
//! use ocp_nlp::ampl::{read_nl_file, ReadOptions};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let model = read_nl_file("hs071.nl".as_ref(), &ReadOptions::default())?;
//! let mut nlp = model.to_nlp(model.default_objno())?;
//! let sol = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default())?;
//! println!("f = {}", model.ampl_objective(1, &sol));
//! # Ok(()) }
//! ```
//!
//! Supported: all arithmetic (`+ - * /`, unary minus, `^` including the `x^c`, `x^2` and `c^x`
//! forms), `abs`, `min`/`max` lists, `less`, every elementary function AMPL has (exp, log,
//! log10, sqrt, the trigonometric and hyperbolic functions and their inverses, atan2),
//! `sumlist`, defined variables, and if-then-else whose condition uses comparisons, `and`,
//! `or`, `not` (compiled to `select`). Refused with [`NlError::Unsupported`] naming the
//! construct and offset: complementarity, logical constraints, imported functions, string
//! expressions, rounding operators (floor, ceil, mod, round, trunc, ...), counting operators,
//! piecewise-linear terms, and integer variables unless [`ReadOptions::relax_integrality`].

mod error;
mod header;
mod lexer;
mod model;
mod nlp;
mod reader;
mod sol;

pub use error::NlError;
pub use header::NlHeader;
pub use lexer::Encoding;
pub use model::{NlModel, NlObjective, ObjectiveSense};
pub use reader::{estimate_read_bytes, read_nl, ReadOptions};
pub use sol::{solve_result_num, write_sol, SolFile};

/// Reads an `.nl` file from disk.
pub fn read_nl_file(path: &std::path::Path, opts: &ReadOptions) -> Result<NlModel, NlError> {
    let data = std::fs::read(path).map_err(|e| NlError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    read_nl(&data, opts)
}
