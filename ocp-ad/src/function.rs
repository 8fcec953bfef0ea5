//! Compilation of expression graphs to flat tapes, and their evaluation.
//!
//! The tape is a list of instructions `dst <- op(a, b, c, d)` over a register file
//! `[inputs | constants | temporaries]`, one per operation node of the DAG, except that a few
//! common patterns are fused into one instruction when the intermediate has no other use:
//! `p q ± c`, `c - p q`, `p q ± r s` and the pair `sin a, cos a`. Fusion changes neither the
//! operations nor their rounding (no FMA): the tape computes exactly what the graph says.
//! Instructions are ordered by level (longest path from the inputs) and opcode, so that the
//! interpreter's dispatch branch is predictable. Temporaries are reused once their value is
//! dead (liveness from the last reader), so the register file stays small. Evaluation is one
//! `match` per instruction over a caller-owned register file, generic over [`Scalar`].

use crate::fx::FxMap as HashMap;
use std::borrow::Borrow;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::expr::{BinOp, Flat, Op, Topo, UnOp};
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
    /// `dst <- r[a] * r[b] + r[c]`.
    MulAdd,
    /// `dst <- r[a] * r[b] - r[c]`.
    MulSub,
    /// `dst <- r[c] - r[a] * r[b]`.
    SubMul,
    /// `dst <- sin(r[a])`, `r[c] <- cos(r[a])`.
    SinCos,
    /// `dst <- r[a] * r[b] + r[c] * r[d]`.
    Dot2,
    /// `dst <- r[a] * r[b] - r[c] * r[d]`.
    Dot2Sub,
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
    d: u32,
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
        // Entries with a column out of range (only in hand-built patterns) are not counted.
        for &c in self.cols.iter().filter(|&&c| c < self.ncols) {
            p[c + 1] += 1;
        }
        for j in 0..self.ncols {
            p[j + 1] += p[j];
        }
        p
    }
    /// Position of entry `(row, col)` in the pattern, if structurally nonzero. Binary search
    /// in the column-major order this crate produces (a linear scan if the pattern was built
    /// unsorted by hand).
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        let n = self.rows.len().min(self.cols.len());
        let key = |k: usize| (self.cols[k], self.rows[k]);
        let (mut lo, mut hi) = (0, n);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if key(mid) < (col, row) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo < n && key(lo) == (col, row) {
            return Some(lo);
        }
        let sorted = (1..n).all(|k| key(k - 1) < key(k));
        if sorted {
            None
        } else {
            (0..n).find(|&k| key(k) == (col, row))
        }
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
        let mut input_index: HashMap<u64, u32> = HashMap::default();
        for (i, x) in inputs.iter().enumerate() {
            if !x.is_symbol() {
                return Err(AdError::NotASymbol {
                    function: name.to_string(),
                    index: i,
                    expr: x.to_string(),
                });
            }
            if let Some(&first) = input_index.get(&x.id()) {
                return Err(AdError::DuplicateInput {
                    function: name.to_string(),
                    name: x.name().unwrap_or_default(),
                    first: first as usize,
                    second: i,
                });
            }
            input_index.insert(x.id(), u32::try_from(i).map_err(|_| too_large(name, i))?);
        }
        let Topo { order, flat, stamp } = Expr::flatten(&outputs);
        if order.len() >= u32::MAX as usize / 2 {
            return Err(too_large(name, order.len()));
        }
        // Every pass below indexes vectors by position in `order` (no hashing of node ids) and
        // reads `flat`, not the nodes.
        const NONE: u32 = u32::MAX;
        let mut reg: Vec<u32> = vec![NONE; order.len()];
        for (i, x) in inputs.iter().enumerate() {
            if let Some(k) = x.pos(stamp) {
                reg[k] = i as u32;
            }
        }
        // Free symbols, constants.
        let mut consts = Vec::new();
        for (k, f) in flat.iter().enumerate() {
            match f.op {
                Op::Symbol if reg[k] == NONE => {
                    let e = order[k];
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
                Op::Const => {
                    reg[k] = (inputs.len() + consts.len()) as u32;
                    // `Op::Const` is exactly a constant node, so the value is there.
                    consts.push(order[k].as_constant().unwrap_or(f64::NAN));
                }
                _ => {}
            }
        }
        let n_fixed = inputs.len() + consts.len();
        let mut ops: Vec<u32> = (0..order.len() as u32)
            .filter(|&k| !matches!(flat[k as usize].op, Op::Const | Op::Symbol))
            .collect();
        schedule(&mut ops, &flat);
        let mut pinned = vec![false; order.len()];
        for o in &outputs {
            pinned[o.ix(stamp)] = true;
        }
        let plan = plan_instructions(&ops, &flat, &pinned);
        // Liveness: index of the last instruction reading each node.
        let mut last_use: Vec<u32> = vec![NONE; order.len()];
        for (t, p) in plan.iter().enumerate() {
            for &c in p.operands.iter().filter(|&&c| c != NONE) {
                last_use[c as usize] = t as u32;
            }
        }
        let mut free: Vec<u32> = Vec::new();
        let mut n_regs = n_fixed as u32;
        let mut instrs = Vec::with_capacity(plan.len());
        for (t, p) in plan.iter().enumerate() {
            let r = |x: u32| if x == NONE { 0 } else { reg[x as usize] };
            let [a, b, c, d] = p.operands;
            let (a, b, c, d) = (r(a), p.imm.unwrap_or_else(|| r(b)), r(c), r(d));
            // Release operands whose last reader is this instruction (dst may reuse one:
            // operands are read before dst is written).
            let mut released = [NONE; 4];
            for (k, &ch) in p.operands.iter().enumerate().filter(|(_, &c)| c != NONE) {
                let reg_c = reg[ch as usize];
                if reg_c as usize >= n_fixed
                    && last_use[ch as usize] == t as u32
                    && !pinned[ch as usize]
                    && !released.contains(&ch)
                {
                    free.push(reg_c);
                    released[k] = ch;
                }
            }
            let mut alloc = || {
                free.pop().unwrap_or_else(|| {
                    n_regs += 1;
                    n_regs - 1
                })
            };
            let dst = alloc();
            let c = if p.node2 != NONE {
                let d2 = alloc();
                reg[p.node2 as usize] = d2;
                d2
            } else {
                c
            };
            reg[p.node as usize] = dst;
            instrs.push(Instr {
                op: p.code,
                dst,
                a,
                b,
                c,
                d,
            });
        }
        let out_regs: Vec<u32> = outputs.iter().map(|o| reg[o.ix(stamp)]).collect();
        // The invariant that lets the interpreter skip bounds checks.
        let in_range = |i: u32| i < n_regs;
        let valid = instrs.iter().all(|ins| {
            let reads_b = ins.op != Code::Powi;
            let reads_c = matches!(
                ins.op,
                Code::Select
                    | Code::MulAdd
                    | Code::MulSub
                    | Code::SubMul
                    | Code::SinCos
                    | Code::Dot2
                    | Code::Dot2Sub
            );
            let reads_d = matches!(ins.op, Code::Dot2 | Code::Dot2Sub);
            in_range(ins.dst)
                && (!reads_d || in_range(ins.d))
                && in_range(ins.a)
                && (!reads_b || in_range(ins.b))
                && (!reads_c || in_range(ins.c))
        }) && out_regs.iter().all(|&o| in_range(o));
        if !valid {
            return Err(too_large(name, order.len()));
        }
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

/// One instruction to emit: the node it computes, its operation and operand nodes, all as
/// positions in the topological order (`u32::MAX` for none).
struct Planned {
    node: u32,
    /// Second result (the cosine of `SinCos`).
    node2: u32,
    code: Code,
    operands: [u32; 4],
    /// Immediate in place of operand b (the exponent of `Powi`).
    imm: Option<u32>,
}

/// Choose instructions for the operation nodes `ops` (all of them, positions in `flat`, in
/// scheduled order), fusing `p * q ± c` and `c - p * q` into one instruction when the product
/// has no other use (fewer dispatches, same rounding: the fused instructions still round the
/// product).
fn plan_instructions(ops: &[u32], flat: &[Flat], pinned: &[bool]) -> Vec<Planned> {
    const NONE: u32 = u32::MAX;
    // `ops` are all the operation nodes; the passes that need no order read `flat` in order.
    let mut uses: Vec<u32> = vec![0; flat.len()];
    for f in flat {
        for c in f.children() {
            uses[c] += 1;
        }
    }
    let single_mul = |k: u32| -> Option<(u32, u32)> {
        let f = &flat[k as usize];
        match f.op {
            Op::Binary(BinOp::Mul) if uses[k as usize] == 1 && !pinned[k as usize] => {
                Some((f.args[0], f.args[1]))
            }
            _ => None,
        }
    };
    let mut absorbed = vec![false; flat.len()];
    let mut plan = Vec::with_capacity(ops.len());
    // sin(a) and cos(a) are computed by one instruction (indexed by the position of a).
    let mut sin_of: Vec<u32> = vec![NONE; flat.len()];
    let mut cos_of: Vec<u32> = vec![NONE; flat.len()];
    for (k, f) in flat.iter().enumerate() {
        match f.op {
            Op::Unary(UnOp::Sin) => sin_of[f.args[0] as usize] = k as u32,
            Op::Unary(UnOp::Cos) => cos_of[f.args[0] as usize] = k as u32,
            _ => {}
        }
    }
    for &k in ops {
        if absorbed[k as usize] {
            continue;
        }
        let f = &flat[k as usize];
        let [a0, a1, a2] = f.args;
        if let Op::Unary(op @ (UnOp::Sin | UnOp::Cos)) = f.op {
            let (s, c) = (sin_of[a0 as usize], cos_of[a0 as usize]);
            if s != NONE && c != NONE {
                absorbed[if op == UnOp::Sin { c } else { s } as usize] = true;
                plan.push(Planned {
                    node: s,
                    node2: c,
                    code: Code::SinCos,
                    operands: [a0, NONE, NONE, NONE],
                    imm: None,
                });
                continue;
            }
        }
        let fused = match f.op {
            Op::Binary(op @ (BinOp::Add | BinOp::Sub)) => {
                let (ia, ib) = (a0, a1);
                if let (Some((p, q)), Some((r, t))) = (single_mul(ia), single_mul(ib)) {
                    absorbed[ia as usize] = true;
                    absorbed[ib as usize] = true;
                    let code = if op == BinOp::Add {
                        Code::Dot2
                    } else {
                        Code::Dot2Sub
                    };
                    plan.push(Planned {
                        node: k,
                        node2: NONE,
                        code,
                        operands: [p, q, r, t],
                        imm: None,
                    });
                    continue;
                }
                if let Some((p, q)) = single_mul(ia) {
                    absorbed[ia as usize] = true;
                    let code = if op == BinOp::Add {
                        Code::MulAdd
                    } else {
                        Code::MulSub
                    };
                    Some((code, p, q, ib))
                } else if let Some((p, q)) = single_mul(ib) {
                    absorbed[ib as usize] = true;
                    let code = if op == BinOp::Add {
                        Code::MulAdd
                    } else {
                        Code::SubMul
                    };
                    Some((code, p, q, ia))
                } else {
                    None
                }
            }
            _ => None,
        };
        let (code, operands, imm) = if let Some((code, p, q, c)) = fused {
            (code, [p, q, c, NONE], None)
        } else {
            match f.op {
                Op::Unary(op) => (code_un(op), [a0, NONE, NONE, NONE], None),
                Op::Binary(op) => (code_bin(op), [a0, a1, NONE, NONE], None),
                Op::Powi(n) => (Code::Powi, [a0, NONE, NONE, NONE], Some(n as u32)),
                Op::Select => (Code::Select, [a0, a1, a2, NONE], None),
                Op::Const | Op::Symbol => continue,
            }
        };
        plan.push(Planned {
            node: k,
            node2: NONE,
            code,
            operands,
            imm,
        });
    }
    // Products are scheduled before their consumer; drop the absorbed ones (the partner of a
    // SinCos comes at the same level, after it, and was skipped above).
    plan.retain(|p| p.code == Code::SinCos || !absorbed[p.node as usize]);
    plan
}

/// Reorder a topological order so that runs of the same operation are consecutive, which
/// makes the interpreter's dispatch branch predictable: sort by (level, operation) where the
/// level of a node is one more than the highest level of its operands (a valid topological
/// order, since operands have strictly lower levels). `ops` are positions in `flat`, sorted.
fn schedule(ops: &mut [u32], flat: &[Flat]) {
    // Level 0 for constants and symbols (never written: they are not in `ops`).
    let mut level: Vec<u32> = vec![0; flat.len()];
    let mut code: Vec<u8> = vec![0; flat.len()];
    let mut is_op = vec![false; flat.len()];
    let mut max_level = 0;
    for &k in ops.iter() {
        let f = &flat[k as usize];
        let l = f
            .children()
            .map(|i| if is_op[i] { level[i] + 1 } else { 0 })
            .max()
            .unwrap_or(0);
        level[k as usize] = l;
        max_level = max_level.max(l);
        is_op[k as usize] = true;
        code[k as usize] = match f.op {
            Op::Unary(op) => code_un(op) as u8,
            Op::Binary(op) => code_bin(op) as u8,
            Op::Powi(_) => Code::Powi as u8,
            _ => Code::Select as u8,
        };
    }
    // Sort by (level, code), ties in topological order (`ops` is sorted): a least-significant
    // digit radix sort, two stable counting sorts, linear in the number of operations.
    let by_code = counting_sort(ops, |k| usize::from(code[k as usize]), 256);
    let by_level = counting_sort(
        &by_code,
        |k| level[k as usize] as usize,
        max_level as usize + 1,
    );
    ops.copy_from_slice(&by_level);
}

/// Stable sort of `items` by `key(item) < n_keys`.
fn counting_sort(items: &[u32], key: impl Fn(u32) -> usize, n_keys: usize) -> Vec<u32> {
    let mut start = vec![0usize; n_keys + 1];
    for &k in items {
        start[key(k) + 1] += 1;
    }
    for b in 0..n_keys {
        start[b + 1] += start[b];
    }
    let mut out = vec![0; items.len()];
    for &k in items {
        let b = key(k);
        out[start[b]] = k;
        start[b] += 1;
    }
    out
}

/// The interpreter loop.
///
/// Registers are read without bounds checks: every register index of a tape is below its
/// `n_regs` by construction (checked once in [`Function::new`]), and [`Function::eval_into`]
/// checks that the register file has exactly `n_regs` entries.
#[inline]
fn run<T: Scalar>(instrs: &[Instr], r: &mut [T]) {
    macro_rules! g {
        ($i:expr) => {
            // SAFETY: see the function documentation.
            unsafe { r.get_unchecked($i as usize) }
        };
    }
    for ins in instrs {
        let (a, b, c, d) = (ins.a, ins.b, ins.c, ins.d);
        let v = match ins.op {
            Code::Add => g!(a).clone() + g!(b).clone(),
            Code::Sub => g!(a).clone() - g!(b).clone(),
            Code::Mul => g!(a).clone() * g!(b).clone(),
            Code::Div => g!(a).clone() / g!(b).clone(),
            Code::Neg => -g!(a).clone(),
            Code::Sin => g!(a).sin(),
            Code::Cos => g!(a).cos(),
            Code::Tan => g!(a).tan(),
            Code::Asin => g!(a).asin(),
            Code::Acos => g!(a).acos(),
            Code::Atan => g!(a).atan(),
            Code::Sinh => g!(a).sinh(),
            Code::Cosh => g!(a).cosh(),
            Code::Tanh => g!(a).tanh(),
            Code::Exp => g!(a).exp(),
            Code::Ln => g!(a).ln(),
            Code::Sqrt => g!(a).sqrt(),
            Code::Abs => g!(a).abs(),
            Code::Sign => g!(a).sign(),
            Code::Pow => g!(a).pow(g!(b)),
            Code::Atan2 => g!(a).atan2(g!(b)),
            Code::Min => g!(a).min(g!(b)),
            Code::Max => g!(a).max(g!(b)),
            Code::Powi => {
                let n = b as i32;
                if n == 2 {
                    g!(a).square()
                } else {
                    g!(a).powi(n)
                }
            }
            Code::Select => T::select(g!(a), g!(b), g!(c)),
            Code::MulAdd => g!(a).clone() * g!(b).clone() + g!(c).clone(),
            Code::MulSub => g!(a).clone() * g!(b).clone() - g!(c).clone(),
            Code::SubMul => g!(c).clone() - g!(a).clone() * g!(b).clone(),
            Code::Dot2 => g!(a).clone() * g!(b).clone() + g!(c).clone() * g!(d).clone(),
            Code::Dot2Sub => g!(a).clone() * g!(b).clone() - g!(c).clone() * g!(d).clone(),
            Code::SinCos => {
                let (s, co) = g!(a).sin_cos();
                // SAFETY: as above.
                unsafe { *r.get_unchecked_mut(c as usize) = co };
                s
            }
        };
        // SAFETY: as above.
        unsafe { *r.get_unchecked_mut(ins.dst as usize) = v };
    }
}
