//! Hash-consed expression graphs.
//!
//! An [`Expr`] is a cheap handle (`Rc`) to a node of a directed acyclic graph. Nodes are
//! interned in a thread-local table keyed by (operation, operand identities), so structurally
//! equal expressions are the same node and equality is identity. Constructors fold constants and
//! apply the trivial identities (`0 + a = a`, `1 * a = a`, `0 * a = 0`, `a - a = 0`, `a / a = 1`,
//! `--a = a`, ...), which is what makes derivative sparsity exact. As in every symbolic AD tool,
//! `0 * a` folds to `0` even where `a` would evaluate to infinity or NaN.
//!
//! The module is split by role: `intern` keeps the table that makes equal nodes one node,
//! `simplify` the folding constructors, `graph` the traversals (topological orders, free
//! symbols, tree evaluation), `functions` the elementary functions, `ops` the operators
//! and `display` the printing.

use std::cell::Cell;
use std::hash::{Hash, Hasher};
use std::rc::Rc;

use crate::scalar::Scalar;

mod display;
mod functions;
mod graph;
mod intern;
mod ops;
mod simplify;

pub(crate) use graph::{Flat, Op, Topo};
pub(crate) use simplify::Signed;

/// Unary operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum UnOp {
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
}

impl UnOp {
    pub(crate) fn name(self) -> &'static str {
        match self {
            UnOp::Neg => "-",
            UnOp::Sin => "sin",
            UnOp::Cos => "cos",
            UnOp::Tan => "tan",
            UnOp::Asin => "asin",
            UnOp::Acos => "acos",
            UnOp::Atan => "atan",
            UnOp::Sinh => "sinh",
            UnOp::Cosh => "cosh",
            UnOp::Tanh => "tanh",
            UnOp::Exp => "exp",
            UnOp::Ln => "ln",
            UnOp::Sqrt => "sqrt",
            UnOp::Abs => "abs",
            UnOp::Sign => "sign",
        }
    }

    /// Apply to any scalar.
    #[inline(always)]
    pub(crate) fn apply<T: Scalar>(self, a: &T) -> T {
        match self {
            UnOp::Neg => -a.clone(),
            UnOp::Sin => a.sin(),
            UnOp::Cos => a.cos(),
            UnOp::Tan => a.tan(),
            UnOp::Asin => a.asin(),
            UnOp::Acos => a.acos(),
            UnOp::Atan => a.atan(),
            UnOp::Sinh => a.sinh(),
            UnOp::Cosh => a.cosh(),
            UnOp::Tanh => a.tanh(),
            UnOp::Exp => a.exp(),
            UnOp::Ln => a.ln(),
            UnOp::Sqrt => a.sqrt(),
            UnOp::Abs => a.abs(),
            UnOp::Sign => a.sign(),
        }
    }
}

/// Binary operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
}

impl BinOp {
    fn commutative(self) -> bool {
        matches!(self, BinOp::Add | BinOp::Mul | BinOp::Min | BinOp::Max)
    }

    /// Apply to any scalar.
    #[inline(always)]
    pub(crate) fn apply<T: Scalar>(self, a: &T, b: &T) -> T {
        match self {
            BinOp::Add => a.clone() + b.clone(),
            BinOp::Sub => a.clone() - b.clone(),
            BinOp::Mul => a.clone() * b.clone(),
            BinOp::Div => a.clone() / b.clone(),
            BinOp::Pow => a.pow(b),
            BinOp::Atan2 => a.atan2(b),
            BinOp::Min => a.min(b),
            BinOp::Max => a.max(b),
        }
    }
}

/// What a node computes.
pub(crate) enum Kind {
    Const(f64),
    Symbol(Rc<str>),
    Unary(UnOp, Expr),
    Binary(BinOp, Expr, Expr),
    Powi(Expr, i32),
    Select(Expr, Expr, Expr),
    /// Placeholder left behind by the iterative destructor.
    Dead,
}

/// A node of the DAG: its identity, what it computes, and bookkeeping of the interner and of
/// the traversals.
pub(crate) struct Node {
    pub(crate) id: u64,
    pub(crate) kind: Kind,
    /// Traversal stamp of the last `Expr::flatten` that visited this node (saves a hash set).
    mark: Cell<u64>,
    /// Index of this node in the order of that traversal.
    slot: Cell<u32>,
    /// Index of this node's slot in the interner's table (`NOT_INTERNED` for symbols and
    /// for a duplicate that `intern` built and drops).
    entry: Cell<u32>,
}

/// A handle to a node of a hash-consed expression DAG. Cloning is cheap (reference count).
///
/// Equality and hashing are by node identity, which, thanks to hash-consing, coincides with
/// structural equality of the simplified expressions. `Expr` is not `Send`: build a model on the
/// thread that uses it, and compile it to a [`crate::Function`] (which is `Send + Sync`) to share.
#[derive(Clone)]
pub struct Expr(pub(crate) Rc<Node>);

impl Expr {
    /// A new independent symbol. Every call gives a distinct symbol, whatever the name.
    pub fn symbol(name: &str) -> Expr {
        intern::intern(Kind::Symbol(Rc::from(name)))
    }

    /// `n` new symbols named `name_0 .. name_{n-1}`.
    pub fn symbols(name: &str, n: usize) -> Vec<Expr> {
        (0..n)
            .map(|i| Expr::symbol(&format!("{name}_{i}")))
            .collect()
    }

    /// A constant.
    pub fn constant(v: f64) -> Expr {
        intern::constant(v)
    }

    /// The unique id of the node (identity; stable while the node lives).
    pub fn id(&self) -> u64 {
        self.0.id
    }

    pub(crate) fn kind(&self) -> &Kind {
        &self.0.kind
    }

    /// `Some(v)` for a constant node.
    pub fn as_constant(&self) -> Option<f64> {
        match self.0.kind {
            Kind::Const(v) => Some(v),
            _ => None,
        }
    }

    fn is_const(&self, v: f64) -> bool {
        self.as_constant() == Some(v)
    }

    /// True for the constant 0.
    pub fn is_zero(&self) -> bool {
        self.is_const(0.0)
    }

    /// True for a symbol.
    pub fn is_symbol(&self) -> bool {
        matches!(self.0.kind, Kind::Symbol(_))
    }

    /// The name of a symbol.
    pub fn name(&self) -> Option<String> {
        match &self.0.kind {
            Kind::Symbol(n) => Some(n.to_string()),
            _ => None,
        }
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        Rc::ptr_eq(&self.0, &other.0)
    }
}
impl Eq for Expr {}
impl Hash for Expr {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.0.id.hash(state)
    }
}

impl From<f64> for Expr {
    fn from(v: f64) -> Expr {
        Expr::constant(v)
    }
}

impl Default for Expr {
    fn default() -> Expr {
        Expr::constant(0.0)
    }
}
