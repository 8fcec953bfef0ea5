//! The transcribed NLP as one symbolic expression DAG, for solving it with another solver
//! (e.g. CasADi + Ipopt, `scripts/ipopt_nlp.py`) on exactly the problem ocp-nlp sees.
//!
//! [`TranscribedNlp::symbolic_nlp`] runs every knot function's compiled tape on a recording
//! scalar (`Rec`) whose inputs are the instance's affine inputs in the NLP variables, and
//! sums the outputs into the objective and the constraint rows with the same coefficients, in
//! the same order, as the numeric evaluation. Every tape instruction becomes one node, so the
//! DAG is as large as the tapes times the instances (no tree blow-up), and evaluating it in
//! `f64` performs the same floating-point operations as [`TranscribedNlp`]'s own evaluation
//! (up to the identities `x + 0 = x`, `x * 1 = x` folded here). The numeric paths are not
//! touched.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::rc::Rc;

use ocp_ad::{Expr, Scalar};
use ocp_core::Model;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::assemble::Target;
use super::layout::Affine;
use super::TranscribedNlp;
use crate::error::TranscribeError;
use crate::options::{SolverOptions, Transcription};
use crate::refine::uniform_check_points;
use crate::CheckPoint;

/// One node of an [`NlpDag`]; operands are indices of earlier nodes.
///
/// In JSON (serde's external tagging): `{"const": 2.5}`, `{"var": 3}` (NLP variable 3),
/// `{"sin": 7}`, `{"add": [4, 5]}`, `{"powi": [4, 3]}` (node 4 to the integer power 3),
/// `{"select": [c, a, b]}` (`c > 0 ? a : b`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DagNode {
    /// A constant.
    Const(f64),
    /// NLP variable `k` (scaled, as the solver sees it).
    Var(usize),
    /// `-a`.
    Neg(usize),
    /// `sin a`.
    Sin(usize),
    /// `cos a`.
    Cos(usize),
    /// `tan a`.
    Tan(usize),
    /// `asin a`.
    Asin(usize),
    /// `acos a`.
    Acos(usize),
    /// `atan a`.
    Atan(usize),
    /// `sinh a`.
    Sinh(usize),
    /// `cosh a`.
    Cosh(usize),
    /// `tanh a`.
    Tanh(usize),
    /// `exp a`.
    Exp(usize),
    /// Natural logarithm.
    Ln(usize),
    /// `sqrt a`.
    Sqrt(usize),
    /// `|a|`.
    Abs(usize),
    /// `1` for positive, `-1` for negative, `0` at `0`.
    Sign(usize),
    /// `a + b`.
    Add(usize, usize),
    /// `a - b`.
    Sub(usize, usize),
    /// `a * b`.
    Mul(usize, usize),
    /// `a / b`.
    Div(usize, usize),
    /// `a^b` (real powers).
    Pow(usize, usize),
    /// `atan2(y, x)`, `y` first.
    Atan2(usize, usize),
    /// `min(a, b)` (`a < b ? a : b`).
    Min(usize, usize),
    /// `max(a, b)` (`a > b ? a : b`).
    Max(usize, usize),
    /// `a^k`, `k` an integer.
    Powi(usize, i32),
    /// `c > 0 ? a : b`.
    Select(usize, usize, usize),
}

/// An NLP `min f(x) s.t. g_L <= g(x) <= g_U, x_L <= x <= x_U` as an expression DAG.
///
/// Infinite bounds are written to JSON as `null` (serde_json's encoding of infinities): a
/// `null` lower bound is `-inf`, a `null` upper bound `+inf`. Read the JSON back with
/// [`NlpDag::from_json`], which restores them (plain deserialisation leaves them NaN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NlpDag {
    /// A name for reports.
    pub name: String,
    /// Number of variables.
    pub n: usize,
    /// Number of constraint rows.
    pub m: usize,
    /// The nodes, operands before the nodes that use them.
    pub nodes: Vec<DagNode>,
    /// Node of the objective.
    pub f: usize,
    /// Node of each constraint row.
    pub g: Vec<usize>,
    /// Variable lower bounds.
    #[serde(with = "inf_vec")]
    pub x_l: Vec<f64>,
    /// Variable upper bounds.
    #[serde(with = "inf_vec")]
    pub x_u: Vec<f64>,
    /// Constraint lower bounds.
    #[serde(with = "inf_vec")]
    pub g_l: Vec<f64>,
    /// Constraint upper bounds.
    #[serde(with = "inf_vec")]
    pub g_u: Vec<f64>,
    /// The starting point.
    pub x0: Vec<f64>,
    /// Factor on the objective of the solve (`obj_scaling_factor`, 1 if none).
    pub obj_scaling_factor: f64,
    /// The NLP tolerance of the solve.
    pub tol: f64,
}

/// Infinite bounds as `null` and back (serde_json writes infinities as `null` but cannot read
/// them back into `f64`).
mod inf_vec {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| x.is_finite().then_some(*x)))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        // Which infinity a `null` is depends on the side; the caller fixes the sign.
        let v: Vec<Option<f64>> = Vec::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
    }
}

impl NlpDag {
    /// Reads the JSON written by `serde_json::to_string` of an [`NlpDag`], restoring the
    /// infinite bounds, and checks the node references.
    pub fn from_json(text: &str) -> Result<NlpDag, DagError> {
        let mut d: NlpDag = serde_json::from_str(text)?;
        for v in d.x_l.iter_mut().chain(d.g_l.iter_mut()) {
            if v.is_nan() {
                *v = f64::NEG_INFINITY;
            }
        }
        for v in d.x_u.iter_mut().chain(d.g_u.iter_mut()) {
            if v.is_nan() {
                *v = f64::INFINITY;
            }
        }
        d.check()?;
        Ok(d)
    }

    /// Checks lengths and that every operand is an earlier node.
    pub fn check(&self) -> Result<(), DagError> {
        for (field, len, expected) in [
            ("x_l", self.x_l.len(), self.n),
            ("x_u", self.x_u.len(), self.n),
            ("x0", self.x0.len(), self.n),
            ("g_l", self.g_l.len(), self.m),
            ("g_u", self.g_u.len(), self.m),
            ("g", self.g.len(), self.m),
        ] {
            if len != expected {
                return Err(DagError::Length {
                    field,
                    len,
                    expected,
                });
            }
        }
        for (index, node) in self.nodes.iter().enumerate() {
            let ok = match *node {
                DagNode::Const(_) => true,
                DagNode::Var(k) => k < self.n,
                _ => operands(node).iter().all(|&a| a < index),
            };
            if !ok {
                return Err(DagError::Reference { index, node: *node });
            }
        }
        let nodes = self.nodes.len();
        if self.f >= nodes || self.g.iter().any(|&r| r >= nodes) {
            return Err(DagError::Output { nodes });
        }
        Ok(())
    }

    /// The NLP as ocp-ad expressions: `(x, f, g)` with `x` new symbols `x_0 .. x_{n-1}`.
    pub fn to_exprs(&self) -> Result<(Vec<Expr>, Expr, Vec<Expr>), DagError> {
        self.check()?;
        let x = Expr::symbols("x", self.n);
        let mut e: Vec<Expr> = Vec::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let v = match *node {
                DagNode::Const(c) => Expr::constant(c),
                DagNode::Var(k) => x[k].clone(),
                DagNode::Neg(a) => -&e[a],
                DagNode::Sin(a) => e[a].sin(),
                DagNode::Cos(a) => e[a].cos(),
                DagNode::Tan(a) => e[a].tan(),
                DagNode::Asin(a) => e[a].asin(),
                DagNode::Acos(a) => e[a].acos(),
                DagNode::Atan(a) => e[a].atan(),
                DagNode::Sinh(a) => e[a].sinh(),
                DagNode::Cosh(a) => e[a].cosh(),
                DagNode::Tanh(a) => e[a].tanh(),
                DagNode::Exp(a) => e[a].exp(),
                DagNode::Ln(a) => e[a].ln(),
                DagNode::Sqrt(a) => e[a].sqrt(),
                DagNode::Abs(a) => e[a].abs(),
                DagNode::Sign(a) => e[a].sign(),
                DagNode::Add(a, b) => &e[a] + &e[b],
                DagNode::Sub(a, b) => &e[a] - &e[b],
                DagNode::Mul(a, b) => &e[a] * &e[b],
                DagNode::Div(a, b) => &e[a] / &e[b],
                DagNode::Pow(a, b) => e[a].pow(&e[b]),
                DagNode::Atan2(a, b) => e[a].atan2(&e[b]),
                DagNode::Min(a, b) => e[a].min(&e[b]),
                DagNode::Max(a, b) => e[a].max(&e[b]),
                DagNode::Powi(a, k) => e[a].powi(k),
                DagNode::Select(c, a, b) => Expr::select(&e[c], &e[a], &e[b]),
            };
            e.push(v);
        }
        let f = e[self.f].clone();
        let g = self.g.iter().map(|&r| e[r].clone()).collect();
        Ok((x, f, g))
    }
}

/// Why a text or value is not a valid [`NlpDag`].
#[derive(Debug, Error)]
pub enum DagError {
    /// The text is not an NLP DAG's JSON.
    #[error("reading the NLP DAG: {0}")]
    Json(#[from] serde_json::Error),
    /// A vector of the wrong length.
    #[error("invalid NLP DAG: {field} has {len} entries, expected {expected}")]
    Length {
        /// The field.
        field: &'static str,
        /// Its length.
        len: usize,
        /// `n` or `m`.
        expected: usize,
    },
    /// A node whose operand is not an earlier node, or a variable out of range.
    #[error("invalid NLP DAG: node {index} ({node:?}) refers to no earlier node or variable")]
    Reference {
        /// The node's index.
        index: usize,
        /// The node.
        node: DagNode,
    },
    /// The objective or a constraint row refers to no node.
    #[error("invalid NLP DAG: an output refers to no node (there are {nodes})")]
    Output {
        /// Number of nodes.
        nodes: usize,
    },
}

/// The operands of a node.
fn operands(node: &DagNode) -> Vec<usize> {
    use DagNode::*;
    match *node {
        Const(_) | Var(_) => vec![],
        Neg(a)
        | Sin(a)
        | Cos(a)
        | Tan(a)
        | Asin(a)
        | Acos(a)
        | Atan(a)
        | Sinh(a)
        | Cosh(a)
        | Tanh(a)
        | Exp(a)
        | Ln(a)
        | Sqrt(a)
        | Abs(a)
        | Sign(a)
        | Powi(a, _) => vec![a],
        Add(a, b)
        | Sub(a, b)
        | Mul(a, b)
        | Div(a, b)
        | Pow(a, b)
        | Atan2(a, b)
        | Min(a, b)
        | Max(a, b) => vec![a, b],
        Select(c, a, b) => vec![c, a, b],
    }
}

/// A hash key of a node: its variant and payload (constants by their bits).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Key(std::mem::Discriminant<DagNode>, u64, usize, usize);

fn key(node: &DagNode) -> Key {
    let d = std::mem::discriminant(node);
    match *node {
        DagNode::Const(c) => Key(d, c.to_bits(), 0, 0),
        DagNode::Var(k) => Key(d, k as u64, 0, 0),
        // The exponent's bits (a negative one too).
        DagNode::Powi(a, k) => Key(d, a as u64, k as u32 as usize, 0),
        _ => {
            let o = operands(node);
            let at = |i: usize| o.get(i).copied().unwrap_or(0);
            Key(d, at(0) as u64, at(1), at(2))
        }
    }
}

/// The node list being recorded, hash-consed.
#[derive(Default)]
struct Recorder {
    nodes: Vec<DagNode>,
    index: HashMap<Key, usize>,
}

impl Recorder {
    fn push(&mut self, node: DagNode) -> usize {
        let k = key(&node);
        if let Some(&i) = self.index.get(&k) {
            return i;
        }
        self.nodes.push(node);
        self.index.insert(k, self.nodes.len() - 1);
        self.nodes.len() - 1
    }
}

/// A recording scalar: a number (folded exactly as `f64` would compute it) or a node of a
/// shared [`Recorder`]. Running a compiled tape on it records the tape's instructions.
#[derive(Clone)]
struct Rec(RecValue);

#[derive(Clone)]
enum RecValue {
    Num(f64),
    Node(usize, Rc<RefCell<Recorder>>),
}

impl std::fmt::Debug for Rec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            RecValue::Num(v) => write!(f, "Rec({v})"),
            RecValue::Node(i, _) => write!(f, "Rec(node {i})"),
        }
    }
}

impl From<f64> for Rec {
    fn from(v: f64) -> Self {
        Rec(RecValue::Num(v))
    }
}

impl Rec {
    fn num(&self) -> Option<f64> {
        match self.0 {
            RecValue::Num(v) => Some(v),
            RecValue::Node(..) => None,
        }
    }

    fn recorder(&self) -> Option<&Rc<RefCell<Recorder>>> {
        match &self.0 {
            RecValue::Node(_, r) => Some(r),
            RecValue::Num(_) => None,
        }
    }

    /// This value's node in `r` (a number becomes a constant node).
    fn node_in(&self, r: &Rc<RefCell<Recorder>>) -> usize {
        match self.0 {
            RecValue::Node(i, _) => i,
            RecValue::Num(v) => r.borrow_mut().push(DagNode::Const(v)),
        }
    }

    fn unary(&self, num: fn(f64) -> f64, node: fn(usize) -> DagNode) -> Rec {
        match &self.0 {
            RecValue::Num(v) => Rec(RecValue::Num(num(*v))),
            RecValue::Node(i, r) => {
                let k = r.borrow_mut().push(node(*i));
                Rec(RecValue::Node(k, r.clone()))
            }
        }
    }

    fn binary(&self, o: &Rec, num: fn(f64, f64) -> f64, node: fn(usize, usize) -> DagNode) -> Rec {
        let Some(r) = self.recorder().or_else(|| o.recorder()).cloned() else {
            let (a, b) = (self.num().unwrap_or(0.0), o.num().unwrap_or(0.0));
            return Rec(RecValue::Num(num(a, b)));
        };
        let (a, b) = (self.node_in(&r), o.node_in(&r));
        let k = r.borrow_mut().push(node(a, b));
        Rec(RecValue::Node(k, r))
    }

    fn add_rec(&self, o: &Rec) -> Rec {
        // x + 0 = x exactly (up to the sign of zero).
        match (self.num(), o.num()) {
            (Some(0.0), None) => o.clone(),
            (None, Some(0.0)) => self.clone(),
            _ => self.binary(o, |a, b| a + b, DagNode::Add),
        }
    }

    fn sub_rec(&self, o: &Rec) -> Rec {
        self.binary(o, |a, b| a - b, DagNode::Sub)
    }

    fn mul_rec(&self, o: &Rec) -> Rec {
        match (self.num(), o.num()) {
            (Some(1.0), _) => o.clone(),
            (_, Some(1.0)) => self.clone(),
            _ => self.binary(o, |a, b| a * b, DagNode::Mul),
        }
    }

    fn div_rec(&self, o: &Rec) -> Rec {
        self.binary(o, |a, b| a / b, DagNode::Div)
    }
}

macro_rules! rec_ops {
    ($tr:ident, $m:ident, $tra:ident, $ma:ident, $rec:ident) => {
        impl $tr for Rec {
            type Output = Rec;
            fn $m(self, o: Rec) -> Rec {
                self.$rec(&o)
            }
        }
        impl $tr<f64> for Rec {
            type Output = Rec;
            fn $m(self, o: f64) -> Rec {
                self.$rec(&Rec::from(o))
            }
        }
        impl $tra for Rec {
            fn $ma(&mut self, o: Rec) {
                *self = self.$rec(&o);
            }
        }
    };
}

rec_ops!(Add, add, AddAssign, add_assign, add_rec);
rec_ops!(Sub, sub, SubAssign, sub_assign, sub_rec);
rec_ops!(Mul, mul, MulAssign, mul_assign, mul_rec);
rec_ops!(Div, div, DivAssign, div_assign, div_rec);

impl Neg for Rec {
    type Output = Rec;
    fn neg(self) -> Rec {
        self.unary(|x| -x, DagNode::Neg)
    }
}

impl Scalar for Rec {
    fn sin(&self) -> Self {
        self.unary(f64::sin, DagNode::Sin)
    }
    fn cos(&self) -> Self {
        self.unary(f64::cos, DagNode::Cos)
    }
    fn tan(&self) -> Self {
        self.unary(f64::tan, DagNode::Tan)
    }
    fn asin(&self) -> Self {
        self.unary(f64::asin, DagNode::Asin)
    }
    fn acos(&self) -> Self {
        self.unary(f64::acos, DagNode::Acos)
    }
    fn atan(&self) -> Self {
        self.unary(f64::atan, DagNode::Atan)
    }
    fn sinh(&self) -> Self {
        self.unary(f64::sinh, DagNode::Sinh)
    }
    fn cosh(&self) -> Self {
        self.unary(f64::cosh, DagNode::Cosh)
    }
    fn tanh(&self) -> Self {
        self.unary(f64::tanh, DagNode::Tanh)
    }
    fn exp(&self) -> Self {
        self.unary(f64::exp, DagNode::Exp)
    }
    fn ln(&self) -> Self {
        self.unary(f64::ln, DagNode::Ln)
    }
    fn sqrt(&self) -> Self {
        self.unary(f64::sqrt, DagNode::Sqrt)
    }
    fn abs(&self) -> Self {
        self.unary(f64::abs, DagNode::Abs)
    }
    fn sign(&self) -> Self {
        self.unary(|x| Scalar::sign(&x), DagNode::Sign)
    }
    fn square(&self) -> Self {
        // As f64's `square` (a product), not a power.
        self.binary(self, |a, b| a * b, DagNode::Mul)
    }
    fn powi(&self, n: i32) -> Self {
        match &self.0 {
            RecValue::Num(v) => Rec(RecValue::Num(v.powi(n))),
            RecValue::Node(i, r) => {
                let k = r.borrow_mut().push(DagNode::Powi(*i, n));
                Rec(RecValue::Node(k, r.clone()))
            }
        }
    }
    fn powf(&self, p: f64) -> Self {
        self.pow(&Rec::from(p))
    }
    fn pow(&self, p: &Self) -> Self {
        self.binary(p, f64::powf, DagNode::Pow)
    }
    fn atan2(&self, x: &Self) -> Self {
        self.binary(x, f64::atan2, DagNode::Atan2)
    }
    fn min(&self, o: &Self) -> Self {
        self.binary(o, |a, b| if a < b { a } else { b }, DagNode::Min)
    }
    fn max(&self, o: &Self) -> Self {
        self.binary(o, |a, b| if a > b { a } else { b }, DagNode::Max)
    }
    fn select(cond: &Self, a: &Self, b: &Self) -> Self {
        let r = [cond, a, b].into_iter().find_map(|v| v.recorder()).cloned();
        match r {
            None => {
                let c = cond.num().unwrap_or(0.0);
                if c > 0.0 {
                    a.clone()
                } else {
                    b.clone()
                }
            }
            Some(r) => {
                let (c, x, y) = (cond.node_in(&r), a.node_in(&r), b.node_in(&r));
                let k = r.borrow_mut().push(DagNode::Select(c, x, y));
                Rec(RecValue::Node(k, r))
            }
        }
    }
    fn to_f64(&self) -> Option<f64> {
        self.num()
    }
}

impl TranscribedNlp {
    /// The NLP as an expression DAG (see the [module documentation](self)): the same
    /// variables, bounds, start point, objective and constraint rows as this problem's
    /// [`ocp_nlp::NlpProblem`] implementation. `obj_scaling_factor` is 1 and `tol` 1e-8
    /// (Ipopt's default); set them from the solve's options.
    pub fn symbolic_nlp(&self, name: &str) -> Result<NlpDag, TranscribeError> {
        let rec = Rc::new(RefCell::new(Recorder::default()));
        let n = self.layout.n();
        let x: Vec<Rec> = (0..n)
            .map(|k| {
                let i = rec.borrow_mut().push(DagNode::Var(k));
                Rec(RecValue::Node(i, rec.clone()))
            })
            .collect();
        // As `Affine::eval`: offset, then `+ a x_c` term by term.
        let affine = |a: &Affine| -> Rec {
            a.terms.iter().fold(Rec::from(a.offset), |acc, &(c, w)| {
                acc + Rec::from(w) * x[c].clone()
            })
        };
        let mut f = Rec::from(0.0);
        let mut g: Vec<Rec> = vec![Rec::from(0.0); self.rows.len()];
        // As `constraints`: the linear part first, then the instances in order.
        for &(r, c, a) in &self.linear {
            g[r] += Rec::from(a) * x[c].clone();
        }
        let mut vals = Vec::with_capacity(self.instances.len());
        for inst in &self.instances {
            let kf = &self.funcs[inst.func];
            let ins: Vec<Rec> = inst.inputs.iter().map(affine).collect();
            let out = kf.f.eval(&ins)?;
            vals.push(out);
        }
        // Objective terms in the order of `objective`, rows in the order of `constraints`.
        for (inst, out) in self.instances.iter().zip(&vals) {
            for (k, targets) in inst.outputs.iter().enumerate() {
                for &(t, c) in targets {
                    match t {
                        Target::Objective => f += Rec::from(c) * out[k].clone(),
                        Target::Row(r) => g[r] += Rec::from(c) * out[k].clone(),
                    }
                }
            }
        }
        let f = f.node_in(&rec);
        let g: Vec<usize> = g.iter().map(|v| v.node_in(&rec)).collect();
        drop(x);
        drop(vals);
        let nodes = std::mem::take(&mut rec.borrow_mut().nodes);
        Ok(NlpDag {
            name: name.to_string(),
            n,
            m: self.rows.len(),
            nodes,
            f,
            g,
            x_l: self.x_l.clone(),
            x_u: self.x_u.clone(),
            g_l: self.g_l.clone(),
            g_u: self.g_u.clone(),
            x0: self.x0.clone(),
            obj_scaling_factor: 1.0,
            tol: 1e-8,
        })
    }
}

/// The NLP of the first solve of [`crate::solve()`] (no warm start, the uniform check points
/// of `opts.check_points`, the running cost as `opts.running_cost` says) and the NLP options
/// that solve uses: with `opts.refine` and a looser `opts.round_tol`, the first round's
/// tolerance is `round_tol`.
pub fn first_round(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
) -> Result<(TranscribedNlp, ocp_nlp::Options), TranscribeError> {
    let mut nlp_opts = opts.nlp.clone();
    if opts.loose_rounds() {
        nlp_opts.set_tol(opts.round_tol);
    }
    let nlp = transcribe(model, tr, opts, None)?;
    Ok((nlp, nlp_opts))
}

/// The NLP of a round of [`crate::solve()`] with the given check points (e.g. the final
/// round's, [`crate::OcpSolution::check_points`]) started from the model's guesses, not warm,
/// and the NLP options at the full tolerance `opts.nlp.tol` (that of the final round).
pub fn cold_round(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    check_points: &[CheckPoint],
) -> Result<(TranscribedNlp, ocp_nlp::Options), TranscribeError> {
    Ok((
        transcribe(model, tr, opts, Some(check_points))?,
        opts.nlp.clone(),
    ))
}

/// The transcription of `model` as [`crate::solve()`] builds it, with `check_points` or the
/// uniform ones of `opts`, from the model's guesses.
fn transcribe(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    check_points: Option<&[CheckPoint]>,
) -> Result<TranscribedNlp, TranscribeError> {
    let costed = opts.costed(model);
    let model: &Model = &costed;
    let grid = tr.grid()?;
    let cps: Vec<CheckPoint> = match check_points {
        Some(c) => c.to_vec(),
        None => uniform_check_points(model, opts.check_points),
    };
    TranscribedNlp::new(model, grid, &cps, None)
}

/// [`TranscribedNlp::symbolic_nlp`] with the solve's objective scaling and tolerance.
pub fn symbolic_nlp_for(
    nlp: &TranscribedNlp,
    opts: &ocp_nlp::Options,
    name: &str,
) -> Result<NlpDag, TranscribeError> {
    let mut d = nlp.symbolic_nlp(name)?;
    d.obj_scaling_factor = opts.obj_scaling_factor;
    d.tol = opts.tol;
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ocp_ad::Function;

    /// A DAG with `outs` of `f` recorded on the NLP variables, as `symbolic_nlp` records.
    fn record(f: &Function, n: usize) -> NlpDag {
        let rec = Rc::new(RefCell::new(Recorder::default()));
        let x: Vec<Rec> = (0..n)
            .map(|k| {
                let i = rec.borrow_mut().push(DagNode::Var(k));
                Rec(RecValue::Node(i, rec.clone()))
            })
            .collect();
        let out = f.eval(&x).expect("recording");
        let ids: Vec<usize> = out.iter().map(|v| v.node_in(&rec)).collect();
        drop(out);
        drop(x);
        let nodes = std::mem::take(&mut rec.borrow_mut().nodes);
        NlpDag {
            name: "ops".into(),
            n,
            m: ids.len() - 1,
            nodes,
            f: ids[0],
            g: ids[1..].to_vec(),
            x_l: vec![f64::NEG_INFINITY; n],
            x_u: vec![f64::INFINITY; n],
            g_l: vec![0.0; ids.len() - 1],
            g_u: vec![f64::INFINITY; ids.len() - 1],
            x0: vec![0.0; n],
            obj_scaling_factor: 1.0,
            tol: 1e-8,
        }
    }

    #[test]
    fn every_operation_is_recorded_as_the_tape_evaluates_it() {
        let x = Expr::symbols("x", 3);
        let (a, b, c) = (&x[0], &x[1], &x[2]);
        let outs = vec![
            a.sin() + b.cos() * c.tan(),
            (a * 0.5).asin() + (b * 0.3).acos() + c.atan(),
            a.sinh() - b.cosh() / c.tanh(),
            a.exp() + b.ln() * c.sqrt(),
            (a - b).abs() + (a - 0.2).sign() + (b - b).sign(),
            a.powi(3) + b.powi(-2) + c.square(),
            b.powf(1.5) + b.pow(c),
            a.atan2(b) + a.min(c) + a.max(c),
            Expr::select(&(a - 0.1), b, c) + Expr::select(&(0.1 - a), b, c),
            -(a / b) - (b - 2.0 * c),
        ];
        let f = Function::new("ops", &x, &outs).expect("function");
        let dag = record(&f, 3);
        let text = serde_json::to_string(&dag).expect("JSON");
        let back = NlpDag::from_json(&text).expect("read");
        assert_eq!(back, dag);
        let (xs, fe, ge) = back.to_exprs().expect("expressions");
        let mut all = vec![fe];
        all.extend(ge);
        let rebuilt = Function::new("rebuilt", &xs, &all).expect("rebuilt");
        for p in [[0.3, 1.7, 0.8], [-0.4, 0.6, 2.1], [0.1, 1.0, 0.5]] {
            let want = f.eval(&p).expect("eval");
            let got = rebuilt.eval(&p).expect("eval rebuilt");
            for (k, (w, g)) in want.iter().zip(&got).enumerate() {
                assert!(
                    (w - g).abs() <= 1e-14 * w.abs().max(1.0),
                    "output {k} at {p:?}: {g} vs {w}"
                );
            }
        }
    }

    #[test]
    fn invalid_dags_are_errors_that_say_why() {
        let x = Expr::symbols("x", 2);
        let f = Function::new("f", &x, &[&x[0] * &x[1], x[0].sin()]).expect("function");
        let good = record(&f, 2);
        let mut forward = good.clone();
        forward.nodes[0] = DagNode::Add(0, 1);
        let e = forward.check().expect_err("forward reference");
        assert!(e.to_string().contains("node 0"), "{e}");
        let mut short = good.clone();
        short.x0.pop();
        let e = short.check().expect_err("short x0");
        assert!(
            e.to_string().contains("x0 has 1 entries, expected 2"),
            "{e}"
        );
        let mut bad_var = good.clone();
        bad_var.nodes[0] = DagNode::Var(5);
        assert!(bad_var.to_exprs().is_err());
        let e = NlpDag::from_json("{\"name\": 1}").expect_err("not a DAG");
        assert!(e.to_string().contains("reading the NLP DAG"), "{e}");
    }
}
