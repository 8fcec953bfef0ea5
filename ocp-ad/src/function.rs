//! Compilation of expression graphs to flat tapes, and their evaluation.
//!
//! The tape is a list of instructions `dst <- op(a, b, c)` over a register file
//! `[inputs | constants | temporaries]`. Temporaries are reused once their value is dead
//! (liveness from the last use of each node), so the register file stays small. Evaluation is
//! one `match` per instruction over a caller-owned `Vec<T>`, generic over [`Scalar`].

use std::borrow::Borrow;
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::expr::{BinOp, Kind, UnOp};
use crate::{AdError, Expr, Scalar};

/// Operation codes of the tape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Code {
    Neg,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Sign,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
    /// `dst <- r[a]^b` with `b` the integer exponent (as `i32` bits).
    Powi,
    /// `dst <- r[a] > 0 ? r[b] : r[c]`.
    Select,
}

fn code_un(op: UnOp) -> Code {
    match op {
        UnOp::Neg => Code::Neg,
        UnOp::Sin => Code::Sin,
        UnOp::Cos => Code::Cos,
        UnOp::Tan => Code::Tan,
        UnOp::Asin => Code::Asin,
        UnOp::Acos => Code::Acos,
        UnOp::Atan => Code::Atan,
        UnOp::Sinh => Code::Sinh,
        UnOp::Cosh => Code::Cosh,
        UnOp::Tanh => Code::Tanh,
        UnOp::Exp => Code::Exp,
        UnOp::Ln => Code::Ln,
        UnOp::Sqrt => Code::Sqrt,
        UnOp::Abs => Code::Abs,
        UnOp::Sign => Code::Sign,
    }
}

fn code_bin(op: BinOp) -> Code {
    match op {
        BinOp::Add => Code::Add,
        BinOp::Sub => Code::Sub,
        BinOp::Mul => Code::Mul,
        BinOp::Div => Code::Div,
        BinOp::Pow => Code::Pow,
        BinOp::Atan2 => Code::Atan2,
        BinOp::Min => Code::Min,
        BinOp::Max => Code::Max,
    }
}

#[derive(Clone, Copy, Debug)]
struct Instr {
    op: Code,
    dst: u32,
    a: u32,
    b: u32,
    c: u32,
}

#[derive(Debug)]
struct Tape {
    instrs: Vec<Instr>,
    consts: Vec<f64>,
    n_regs: usize,
    out_regs: Vec<u32>,
}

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

/// A sparsity pattern as triplets in column-major order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sparsity {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Row index of each structural nonzero.
    pub rows: Vec<usize>,
    /// Column index of each structural nonzero.
    pub cols: Vec<usize>,
}

impl Sparsity {
    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.rows.len()
    }
    /// Compressed-column pointers (`ncols + 1` entries; entries are sorted by column).
    pub fn col_ptrs(&self) -> Vec<usize> {
        let mut p = vec![0; self.ncols + 1];
        for &c in &self.cols {
            p[c + 1] += 1;
        }
        for j in 0..self.ncols {
            p[j + 1] += p[j];
        }
        p
    }
    /// Position of entry `(row, col)` in the pattern, if structurally nonzero.
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        self.rows
            .iter()
            .zip(&self.cols)
            .position(|(&r, &c)| r == row && c == col)
    }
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
        for (k, x) in v.into_iter().enumerate() {
            d[self.pattern.rows[k]][self.pattern.cols[k]] = x;
        }
        Ok(d)
    }
}

fn too_large(name: &str, nodes: usize) -> AdError {
    AdError::TooLarge {
        function: name.to_string(),
        nodes,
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
        let mut reg: HashMap<u64, u32> = HashMap::new();
        for (i, x) in inputs.iter().enumerate() {
            if !x.is_symbol() {
                return Err(AdError::NotASymbol {
                    function: name.to_string(),
                    index: i,
                    expr: x.to_string(),
                });
            }
            if let Some(&first) = reg.get(&x.id()) {
                return Err(AdError::DuplicateInput {
                    function: name.to_string(),
                    name: x.name().unwrap_or_default(),
                    first: first as usize,
                    second: i,
                });
            }
            reg.insert(x.id(), u32::try_from(i).map_err(|_| too_large(name, i))?);
        }
        let order = Expr::topo_order(&outputs);
        if order.len() >= u32::MAX as usize / 2 {
            return Err(too_large(name, order.len()));
        }
        // Free symbols, constants.
        let mut consts = Vec::new();
        for e in &order {
            match e.kind() {
                Kind::Symbol(_) if !reg.contains_key(&e.id()) => {
                    let output = outputs
                        .iter()
                        .position(|o| Expr::topo_order(std::slice::from_ref(o)).contains(e))
                        .unwrap_or(0);
                    return Err(AdError::UnknownSymbol {
                        function: name.to_string(),
                        name: e.name().unwrap_or_default(),
                        output,
                    });
                }
                Kind::Const(v) => {
                    reg.insert(e.id(), (inputs.len() + consts.len()) as u32);
                    consts.push(*v);
                }
                _ => {}
            }
        }
        let n_fixed = inputs.len() + consts.len();
        // Liveness: index of the last instruction reading each node.
        let ops: Vec<&Expr> = order
            .iter()
            .filter(|e| !matches!(e.kind(), Kind::Const(_) | Kind::Symbol(_)))
            .collect();
        let mut last_use: HashMap<u64, usize> = HashMap::new();
        for (t, e) in ops.iter().enumerate() {
            for c in e.children() {
                last_use.insert(c.id(), t);
            }
        }
        let pinned: HashSet<u64> = outputs.iter().map(Expr::id).collect();
        let mut free: Vec<u32> = Vec::new();
        let mut n_regs = n_fixed as u32;
        let mut instrs = Vec::with_capacity(ops.len());
        for (t, e) in ops.iter().enumerate() {
            let r = |x: &Expr| reg[&x.id()];
            let (op, a, b, c) = match e.kind() {
                Kind::Unary(op, a) => (code_un(*op), r(a), 0, 0),
                Kind::Binary(op, a, b) => (code_bin(*op), r(a), r(b), 0),
                Kind::Powi(a, n) => (Code::Powi, r(a), *n as u32, 0),
                Kind::Select(c, a, b) => (Code::Select, r(c), r(a), r(b)),
                Kind::Const(_) | Kind::Symbol(_) | Kind::Dead => continue,
            };
            // Release operands whose last reader is this instruction (dst may reuse one:
            // operands are read before dst is written).
            let mut released: [u64; 3] = [0; 3];
            for (k, ch) in e.children().enumerate() {
                let id = ch.id();
                let reg_c = reg[&id];
                if reg_c as usize >= n_fixed
                    && last_use.get(&id) == Some(&t)
                    && !pinned.contains(&id)
                    && !released.contains(&id)
                {
                    free.push(reg_c);
                    released[k] = id;
                }
            }
            let dst = free.pop().unwrap_or_else(|| {
                n_regs += 1;
                n_regs - 1
            });
            reg.insert(e.id(), dst);
            instrs.push(Instr { op, dst, a, b, c });
        }
        let out_regs = outputs.iter().map(|o| reg[&o.id()]).collect();
        Ok(Function {
            name: name.to_string(),
            input_names: inputs
                .iter()
                .map(|x| x.name().unwrap_or_default())
                .collect(),
            tape: Arc::new(Tape {
                instrs,
                consts,
                n_regs: n_regs as usize,
                out_regs,
            }),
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

/// The interpreter loop.
#[inline]
fn run<T: Scalar>(instrs: &[Instr], r: &mut [T]) {
    for ins in instrs {
        let a = ins.a as usize;
        let b = ins.b as usize;
        let v = match ins.op {
            Code::Add => r[a].clone() + r[b].clone(),
            Code::Sub => r[a].clone() - r[b].clone(),
            Code::Mul => r[a].clone() * r[b].clone(),
            Code::Div => r[a].clone() / r[b].clone(),
            Code::Neg => -r[a].clone(),
            Code::Sin => r[a].sin(),
            Code::Cos => r[a].cos(),
            Code::Tan => r[a].tan(),
            Code::Asin => r[a].asin(),
            Code::Acos => r[a].acos(),
            Code::Atan => r[a].atan(),
            Code::Sinh => r[a].sinh(),
            Code::Cosh => r[a].cosh(),
            Code::Tanh => r[a].tanh(),
            Code::Exp => r[a].exp(),
            Code::Ln => r[a].ln(),
            Code::Sqrt => r[a].sqrt(),
            Code::Abs => r[a].abs(),
            Code::Sign => r[a].sign(),
            Code::Pow => r[a].pow(&r[b]),
            Code::Atan2 => r[a].atan2(&r[b]),
            Code::Min => r[a].min(&r[b]),
            Code::Max => r[a].max(&r[b]),
            Code::Powi => {
                let n = ins.b as i32;
                if n == 2 {
                    r[a].square()
                } else {
                    r[a].powi(n)
                }
            }
            Code::Select => T::select(&r[a], &r[b], &r[ins.c as usize]),
        };
        r[ins.dst as usize] = v;
    }
}
