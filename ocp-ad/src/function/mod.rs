//! Compiled functions: an expression DAG compiled to a flat tape, and its evaluation.
//!
//! The tape (`tape`) is a list of instructions `dst <- op(a, b, c, d)` over a register file
//! `[inputs | constants | temporaries]`, one per operation node of the DAG, except that a few
//! common patterns are fused into one instruction when the intermediate has no other use:
//! `p q ± c`, `c - p q`, `p q ± r s` and the pair `sin a, cos a`. Fusion changes neither the
//! operations nor their rounding (no FMA): the tape computes exactly what the graph says.
//! The compiler (`compile`) orders instructions by level (longest path from the inputs) and
//! opcode, so that the interpreter's dispatch branch is predictable, and reuses temporaries
//! once their value is dead (liveness from the last reader), so the register file stays small.
//! Evaluation is one `match` per instruction over a caller-owned register file, generic over
//! [`Scalar`].

use std::borrow::Borrow;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::{AdError, Expr, Scalar, Sparsity};

mod compile;
mod tape;

use tape::{run, Tape};

static NEXT_FUNCTION_ID: AtomicU64 = AtomicU64::new(1);

/// A compiled function `R^n -> R^m` (scalar inputs and outputs). `Send + Sync`, cheap to clone.
#[derive(Clone, Debug)]
pub struct Function {
    name: String,
    input_names: Vec<String>,
    tape: Arc<Tape>,
    id: u64,
}

/// Registers of one evaluation of one [`Function`], reusable across calls (no allocation).
#[derive(Clone, Debug)]
pub struct Workspace<T> {
    regs: Vec<T>,
    function_id: u64,
}

/// A compiled sparse matrix-valued function: `function` outputs the structural nonzeros in the
/// order of `pattern`.
#[derive(Clone, Debug)]
pub struct SparseFunction {
    /// Where the values go.
    pub pattern: Sparsity,
    /// Computes the values.
    pub function: Function,
}

impl SparseFunction {
    /// Evaluate and scatter into a dense row-major `nrows x ncols` matrix (for tests and
    /// small problems).
    pub fn eval_dense(&self, inputs: &[f64]) -> Result<Vec<Vec<f64>>, AdError> {
        let v = self.function.eval(inputs)?;
        let mut d = vec![vec![0.0; self.pattern.ncols]; self.pattern.nrows];
        let p = &self.pattern;
        for (k, x) in v.into_iter().enumerate() {
            let (r, c) = (p.rows.get(k), p.cols.get(k));
            match (r, c) {
                (Some(&r), Some(&c)) if r < p.nrows && c < p.ncols => d[r][c] = x,
                _ => {
                    return Err(AdError::DimensionMismatch {
                        op: "SparseFunction::eval_dense (pattern does not fit the values)",
                        lhs: (p.nrows, p.ncols),
                        rhs: (p.rows.len(), p.cols.len()),
                    })
                }
            }
        }
        Ok(d)
    }
}

impl Function {
    /// Compile `outputs` as functions of the symbols `inputs`.
    ///
    /// Errors: an input that is not a symbol, a symbol given twice, or an output that depends on
    /// a symbol that is not an input.
    pub fn new<I: Borrow<Expr>, O: Borrow<Expr>>(
        name: &str,
        inputs: &[I],
        outputs: &[O],
    ) -> Result<Function, AdError> {
        let inputs: Vec<&Expr> = inputs.iter().map(Borrow::borrow).collect();
        let outputs: Vec<Expr> = outputs.iter().map(|o| o.borrow().clone()).collect();
        let tape = compile::compile(name, &inputs, &outputs)?;
        Ok(Function {
            name: name.to_string(),
            input_names: inputs
                .iter()
                .map(|x| x.name().unwrap_or_default())
                .collect(),
            tape: Arc::new(tape),
            id: NEXT_FUNCTION_ID.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// The name given at construction.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of inputs.
    pub fn n_in(&self) -> usize {
        self.input_names.len()
    }
    /// Number of outputs.
    pub fn n_out(&self) -> usize {
        self.tape.out_regs.len()
    }
    /// Names of the input symbols.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }
    /// Number of tape instructions (one per operation node of the DAG).
    pub fn n_instructions(&self) -> usize {
        self.tape.instrs.len()
    }
    /// Size of the register file (inputs, constants and reused temporaries).
    pub fn n_registers(&self) -> usize {
        self.tape.n_regs
    }

    /// A workspace for evaluations over `T`.
    pub fn workspace<T: Scalar>(&self) -> Workspace<T> {
        let n_in = self.n_in();
        let mut regs = vec![T::zero(); self.tape.n_regs];
        for (k, c) in self.tape.consts.iter().enumerate() {
            regs[n_in + k] = T::from(*c);
        }
        Workspace {
            regs,
            function_id: self.id,
        }
    }

    /// Evaluate (allocates the workspace and the result; use [`Function::eval_into`] in loops).
    pub fn eval<T: Scalar>(&self, inputs: &[T]) -> Result<Vec<T>, AdError> {
        let mut ws = self.workspace();
        let mut out = vec![T::zero(); self.n_out()];
        self.eval_into(inputs, &mut out, &mut ws)?;
        Ok(out)
    }

    /// Evaluate into `outputs` using `ws`; allocates nothing.
    pub fn eval_into<T: Scalar>(
        &self,
        inputs: &[T],
        outputs: &mut [T],
        ws: &mut Workspace<T>,
    ) -> Result<(), AdError> {
        if inputs.len() != self.n_in() {
            return Err(AdError::InputLength {
                function: self.name.clone(),
                expected: self.n_in(),
                got: inputs.len(),
            });
        }
        if outputs.len() != self.n_out() {
            return Err(AdError::OutputLength {
                function: self.name.clone(),
                expected: self.n_out(),
                got: outputs.len(),
            });
        }
        if ws.function_id != self.id || ws.regs.len() != self.tape.n_regs {
            return Err(AdError::WorkspaceMismatch {
                function: self.name.clone(),
            });
        }
        let r = &mut ws.regs[..];
        r[..inputs.len()].clone_from_slice(inputs);
        run(&self.tape.instrs, r);
        for (o, &k) in outputs.iter_mut().zip(&self.tape.out_regs) {
            *o = r[k as usize].clone();
        }
        Ok(())
    }

    /// Call the function symbolically: its outputs as expressions of `args` (the tape run on
    /// `Expr`), e.g. to use a compiled model inside a larger expression.
    pub fn call(&self, args: &[Expr]) -> Result<Vec<Expr>, AdError> {
        self.eval(args)
    }

    /// The symbolic image of the tape on fresh symbols named like the inputs.
    fn rebuild(&self) -> Result<(Vec<Expr>, Vec<Expr>), AdError> {
        let x: Vec<Expr> = self.input_names.iter().map(|n| Expr::symbol(n)).collect();
        let y = self.eval(&x)?;
        Ok((x, y))
    }

    /// The Jacobian `∂F/∂x` (`n_out x n_in`) with its exact structural pattern; the function
    /// has the same inputs and outputs the nonzeros in pattern order (column-major).
    pub fn jacobian(&self) -> Result<SparseFunction, AdError> {
        let (x, y) = self.rebuild()?;
        let j = crate::jacobian(&y, &x);
        let pattern = j.pattern();
        let function = Function::new(&format!("{}_jac", self.name), &x, &j.values())?;
        Ok(SparseFunction { pattern, function })
    }

    /// The lower triangle of `∇²_x Σ_k w_k F_k(x)`: inputs are `x` then the `n_out` weights
    /// `w` (e.g. Lagrange multipliers), outputs the nonzeros in pattern order.
    pub fn hessian_of_weighted_sum(&self) -> Result<SparseFunction, AdError> {
        let (x, y) = self.rebuild()?;
        let w = Expr::symbols("w", y.len());
        let l: Expr = y.iter().zip(&w).map(|(yk, wk)| yk * wk).sum();
        let h = crate::hessian(&l, &x);
        let pattern = h.pattern();
        let inputs: Vec<Expr> = x.iter().chain(&w).cloned().collect();
        let function = Function::new(&format!("{}_hess", self.name), &inputs, &h.values())?;
        Ok(SparseFunction { pattern, function })
    }
}
