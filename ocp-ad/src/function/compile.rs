//! Compilation of an expression DAG to a [`Tape`], in named steps: check the inputs, give the
//! inputs and constants their registers, schedule the operations, choose the instructions
//! (fusing a few patterns), allocate the temporaries by liveness.

use crate::expr::{BinOp, Flat, Op, Topo, UnOp};
use crate::fx::FxMap as HashMap;
use crate::{AdError, Expr};

use super::tape::{code_bin, code_un, Code, Instr, Tape};

/// "No node" and "no register" in the position-indexed vectors below.
const NONE: u32 = u32::MAX;

/// The tape of `outputs` as functions of `inputs` (see [`crate::Function::new`]).
pub(super) fn compile(name: &str, inputs: &[&Expr], outputs: &[Expr]) -> Result<Tape, AdError> {
    check_inputs(name, inputs)?;
    let topo = Expr::flatten(outputs);
    if topo.order.len() >= u32::MAX as usize / 2 {
        return Err(too_large(name, topo.order.len()));
    }
    // Every pass below indexes vectors by position in `topo.order` (no hashing of node ids)
    // and reads `topo.flat`, not the nodes.
    let (mut reg, consts) = fixed_registers(name, inputs, outputs, &topo)?;
    let mut pinned = vec![false; topo.order.len()];
    for o in outputs {
        pinned[o.ix(topo.stamp)] = true;
    }
    let plan = plan_instructions(&scheduled_ops(&topo.flat), &topo.flat, &pinned);
    let n_fixed = inputs.len() + consts.len();
    let (instrs, n_regs) = allocate_registers(&plan, &mut reg, n_fixed, &pinned);
    let tape = Tape {
        instrs,
        consts,
        n_regs,
        out_regs: outputs.iter().map(|o| reg[o.ix(topo.stamp)]).collect(),
    };
    if !tape.registers_in_range() {
        return Err(too_large(name, topo.order.len()));
    }
    Ok(tape)
}

fn too_large(name: &str, nodes: usize) -> AdError {
    AdError::TooLarge {
        function: name.to_string(),
        nodes,
    }
}

/// The inputs are distinct symbols, few enough for `u32` register indices.
fn check_inputs(name: &str, inputs: &[&Expr]) -> Result<(), AdError> {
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
    Ok(())
}

/// The register of each node of `topo` that has a fixed one (`NONE` for the others): input `i`
/// in register `i`, the constants after the inputs; and the values of the constants. Errors on
/// a symbol that is not an input, naming the first output that depends on it.
fn fixed_registers(
    name: &str,
    inputs: &[&Expr],
    outputs: &[Expr],
    topo: &Topo<'_>,
) -> Result<(Vec<u32>, Vec<f64>), AdError> {
    let mut reg: Vec<u32> = vec![NONE; topo.order.len()];
    for (i, x) in inputs.iter().enumerate() {
        if let Some(k) = x.pos(topo.stamp) {
            reg[k] = i as u32;
        }
    }
    let mut consts = Vec::new();
    for (k, f) in topo.flat.iter().enumerate() {
        match f.op {
            Op::Symbol if reg[k] == NONE => {
                let e = topo.order[k];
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
                consts.push(topo.order[k].as_constant().unwrap_or(f64::NAN));
            }
            _ => {}
        }
    }
    Ok((reg, consts))
}

/// The operation nodes of `flat` (positions), in the order the tape computes them.
fn scheduled_ops(flat: &[Flat]) -> Vec<u32> {
    let mut ops: Vec<u32> = (0..flat.len() as u32)
        .filter(|&k| !matches!(flat[k as usize].op, Op::Const | Op::Symbol))
        .collect();
    schedule(&mut ops, flat);
    ops
}

/// The instructions of `plan` with registers: a temporary is released after the last
/// instruction that reads it (outputs, `pinned`, are kept) and reused by the next result.
/// `reg` holds the fixed registers (below `n_fixed`) and receives the others. Returns the
/// instructions and the size of the register file.
fn allocate_registers(
    plan: &[Planned],
    reg: &mut [u32],
    n_fixed: usize,
    pinned: &[bool],
) -> (Vec<Instr>, usize) {
    // Liveness: index of the last instruction reading each node.
    let mut last_use: Vec<u32> = vec![NONE; reg.len()];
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
    (instrs, n_regs as usize)
}

/// One instruction to emit: the node it computes, its operation and operand nodes, all as
/// positions in the topological order (`NONE` for none).
struct Planned {
    node: u32,
    /// Second result (the cosine of `SinCos`).
    node2: u32,
    code: Code,
    operands: [u32; 4],
    /// Immediate in place of operand b (the exponent of `Powi`).
    imm: Option<u32>,
}

impl Planned {
    /// The instruction computing `node` alone.
    fn one(node: u32, code: Code, operands: [u32; 4]) -> Planned {
        Planned {
            node,
            node2: NONE,
            code,
            operands,
            imm: None,
        }
    }
}

/// Choose instructions for the operation nodes `ops` (all of them, positions in `flat`, in
/// scheduled order), fusing `p * q ± c`, `c - p * q` and `p * q ± r * s` into one instruction
/// when the products have no other use, and `sin a`, `cos a` into one (fewer dispatches, same
/// rounding: the fused instructions still round the products).
fn plan_instructions(ops: &[u32], flat: &[Flat], pinned: &[bool]) -> Vec<Planned> {
    let mut fuser = Fuser::new(flat, pinned);
    let mut plan = Vec::with_capacity(ops.len());
    for &k in ops {
        if fuser.absorbed[k as usize] {
            continue;
        }
        let f = &flat[k as usize];
        let planned = fuser
            .sin_cos(f)
            .or_else(|| fuser.fused_sum(k, f))
            .or_else(|| unfused(k, f));
        plan.extend(planned);
    }
    // Products are scheduled before their consumer; drop the absorbed ones (the partner of a
    // SinCos comes at the same level, after it, and was skipped above).
    plan.retain(|p| p.code == Code::SinCos || !fuser.absorbed[p.node as usize]);
    plan
}

/// What the fusion rules need to know of the DAG, and the nodes they absorbed.
struct Fuser<'a> {
    flat: &'a [Flat],
    pinned: &'a [bool],
    /// Number of operand slots reading each node.
    uses: Vec<u32>,
    /// `sin_of[a]`, `cos_of[a]`: the node `sin a`, `cos a` (indexed by the position of `a`).
    sin_of: Vec<u32>,
    cos_of: Vec<u32>,
    /// Nodes computed as part of another node's instruction.
    absorbed: Vec<bool>,
}

impl<'a> Fuser<'a> {
    fn new(flat: &'a [Flat], pinned: &'a [bool]) -> Fuser<'a> {
        let mut uses: Vec<u32> = vec![0; flat.len()];
        let mut sin_of: Vec<u32> = vec![NONE; flat.len()];
        let mut cos_of: Vec<u32> = vec![NONE; flat.len()];
        for (k, f) in flat.iter().enumerate() {
            for c in f.children() {
                uses[c] += 1;
            }
            match f.op {
                Op::Unary(UnOp::Sin) => sin_of[f.args[0] as usize] = k as u32,
                Op::Unary(UnOp::Cos) => cos_of[f.args[0] as usize] = k as u32,
                _ => {}
            }
        }
        Fuser {
            flat,
            pinned,
            uses,
            sin_of,
            cos_of,
            absorbed: vec![false; flat.len()],
        }
    }

    /// `(p, q)` if node `k` is a product `p * q` read once and not an output.
    fn single_mul(&self, k: u32) -> Option<(u32, u32)> {
        let f = &self.flat[k as usize];
        match f.op {
            Op::Binary(BinOp::Mul) if self.uses[k as usize] == 1 && !self.pinned[k as usize] => {
                Some((f.args[0], f.args[1]))
            }
            _ => None,
        }
    }

    /// `SinCos` for `sin a` or `cos a` when both exist; absorbs the partner.
    fn sin_cos(&mut self, f: &Flat) -> Option<Planned> {
        let Op::Unary(op @ (UnOp::Sin | UnOp::Cos)) = f.op else {
            return None;
        };
        let a = f.args[0];
        let (s, c) = (self.sin_of[a as usize], self.cos_of[a as usize]);
        if s == NONE || c == NONE {
            return None;
        }
        self.absorbed[if op == UnOp::Sin { c } else { s } as usize] = true;
        Some(Planned {
            node2: c,
            ..Planned::one(s, Code::SinCos, [a, NONE, NONE, NONE])
        })
    }

    /// `Dot2`, `Dot2Sub`, `MulAdd`, `MulSub` or `SubMul` for a sum or difference `k` of
    /// single-use products; absorbs the products.
    fn fused_sum(&mut self, k: u32, f: &Flat) -> Option<Planned> {
        let Op::Binary(op @ (BinOp::Add | BinOp::Sub)) = f.op else {
            return None;
        };
        let add = op == BinOp::Add;
        let (ia, ib) = (f.args[0], f.args[1]);
        let (code, operands) = match (self.single_mul(ia), self.single_mul(ib)) {
            (Some((p, q)), Some((r, t))) => {
                self.absorbed[ia as usize] = true;
                self.absorbed[ib as usize] = true;
                let code = if add { Code::Dot2 } else { Code::Dot2Sub };
                (code, [p, q, r, t])
            }
            (Some((p, q)), None) => {
                self.absorbed[ia as usize] = true;
                let code = if add { Code::MulAdd } else { Code::MulSub };
                (code, [p, q, ib, NONE])
            }
            (None, Some((p, q))) => {
                self.absorbed[ib as usize] = true;
                let code = if add { Code::MulAdd } else { Code::SubMul };
                (code, [p, q, ia, NONE])
            }
            (None, None) => return None,
        };
        Some(Planned::one(k, code, operands))
    }
}

/// The one instruction of operation node `k`.
fn unfused(k: u32, f: &Flat) -> Option<Planned> {
    let [a0, a1, a2] = f.args;
    Some(match f.op {
        Op::Unary(op) => Planned::one(k, code_un(op), [a0, NONE, NONE, NONE]),
        Op::Binary(op) => Planned::one(k, code_bin(op), [a0, a1, NONE, NONE]),
        Op::Powi(n) => Planned {
            imm: Some(n as u32),
            ..Planned::one(k, Code::Powi, [a0, NONE, NONE, NONE])
        },
        Op::Select => Planned::one(k, Code::Select, [a0, a1, a2, NONE]),
        Op::Const | Op::Symbol => return None,
    })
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
