//! The tape: instructions `dst <- op(a, b, c, d)` over a register file
//! `[inputs | constants | temporaries]`, and the interpreter that runs them.

use crate::expr::{BinOp, UnOp};
use crate::Scalar;

/// Operation codes of the tape: the node operations (`UnOp`, `BinOp`, powi, select) and the
/// fused ones, in one flat enum, so that the interpreter dispatches once per instruction
/// (wrapping `UnOp` and `BinOp` would make it dispatch twice).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(super) enum Code {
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

pub(super) fn code_un(op: UnOp) -> Code {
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

pub(super) fn code_bin(op: BinOp) -> Code {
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

/// One instruction: `dst <- op(r[a], r[b], r[c], r[d])` (the operands an opcode does not read
/// are 0; `Powi` holds its exponent in `b`).
#[derive(Clone, Copy, Debug)]
pub(super) struct Instr {
    pub(super) op: Code,
    pub(super) dst: u32,
    pub(super) a: u32,
    pub(super) b: u32,
    pub(super) c: u32,
    pub(super) d: u32,
}

/// A compiled function: its instructions, the values of its constant registers (after the
/// inputs), the size of its register file and the registers of its outputs.
#[derive(Debug)]
pub(super) struct Tape {
    pub(super) instrs: Vec<Instr>,
    pub(super) consts: Vec<f64>,
    pub(super) n_regs: usize,
    pub(super) out_regs: Vec<u32>,
}

impl Tape {
    /// Every register an instruction reads or writes, and every output register, is below
    /// `n_regs`: the invariant that lets [`run`] skip bounds checks.
    pub(super) fn registers_in_range(&self) -> bool {
        let in_range = |i: u32| (i as usize) < self.n_regs;
        self.instrs.iter().all(|ins| {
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
        }) && self.out_regs.iter().all(|&o| in_range(o))
    }
}

/// The interpreter loop.
///
/// Registers are read without bounds checks: every register index of a tape is below its
/// `n_regs` by construction (checked once by [`Tape::registers_in_range`] when compiled), and `Function::eval_into`
/// checks that the register file has exactly `n_regs` entries.
#[inline]
pub(super) fn run<T: Scalar>(instrs: &[Instr], r: &mut [T]) {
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
