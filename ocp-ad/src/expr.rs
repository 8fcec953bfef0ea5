//! Hash-consed expression graphs.
//!
//! An [`Expr`] is a cheap handle (`Rc`) to a node of a directed acyclic graph. Nodes are
//! interned in a thread-local table keyed by (operation, operand identities), so structurally
//! equal expressions are the same node and equality is identity. Constructors fold constants and
//! apply the trivial identities (`0 + a = a`, `1 * a = a`, `0 * a = 0`, `a - a = 0`, `a / a = 1`,
//! `--a = a`, ...), which is what makes derivative sparsity exact. As in every symbolic AD tool,
//! `0 * a` folds to `0` even where `a` would evaluate to infinity or NaN.

use crate::fx::{FxHasher, FxMap as HashMap};
use std::cell::{Cell, RefCell};
use std::fmt;
use std::hash::{Hash, Hasher};
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::rc::Rc;

use crate::scalar::Scalar;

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

pub(crate) struct Node {
    pub(crate) id: u64,
    pub(crate) kind: Kind,
    /// Traversal stamp of the last `topo_order` that visited this node (saves a hash set).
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

/// Address of a node: the identity of an operand in the interner's keys (no dereference).
#[inline]
fn addr(e: &Expr) -> usize {
    Rc::as_ptr(&e.0) as usize
}

/// Shallow structural equality, the interner's key: operands compare by node identity,
/// constants by bits (all NaNs are one constant). Symbols are never interned (each is unique).
impl PartialEq for Kind {
    fn eq(&self, other: &Kind) -> bool {
        match (self, other) {
            (Kind::Const(a), Kind::Const(b)) => canonical_bits(*a) == canonical_bits(*b),
            (Kind::Unary(p, a), Kind::Unary(q, b)) => p == q && a == b,
            (Kind::Binary(p, a, b), Kind::Binary(q, c, d)) => p == q && a == c && b == d,
            (Kind::Powi(a, n), Kind::Powi(b, m)) => n == m && a == b,
            (Kind::Select(a, b, c), Kind::Select(d, e, f)) => a == d && b == e && c == f,
            (Kind::Symbol(a), Kind::Symbol(b)) => Rc::ptr_eq(a, b),
            (Kind::Dead, Kind::Dead) => true,
            _ => false,
        }
    }
}
impl Eq for Kind {}

impl Hash for Kind {
    fn hash<H: Hasher>(&self, h: &mut H) {
        match self {
            Kind::Const(v) => {
                h.write_u32(0);
                h.write_u64(canonical_bits(*v));
            }
            Kind::Unary(op, a) => {
                h.write_u32(1 | (*op as u32) << 8);
                h.write_usize(addr(a));
            }
            Kind::Binary(op, a, b) => {
                h.write_u32(2 | (*op as u32) << 8);
                h.write_usize(addr(a));
                h.write_usize(addr(b));
            }
            Kind::Powi(a, n) => {
                h.write_u32(3);
                h.write_usize(addr(a));
                h.write_i32(*n);
            }
            Kind::Select(c, a, b) => {
                h.write_u32(4);
                h.write_usize(addr(c));
                h.write_usize(addr(a));
                h.write_usize(addr(b));
            }
            Kind::Symbol(s) => {
                h.write_u32(5);
                h.write_usize(Rc::as_ptr(s) as *const u8 as usize);
            }
            Kind::Dead => h.write_u32(6),
        }
    }
}

/// Bits of a constant; all NaNs are one constant.
fn canonical_bits(v: f64) -> u64 {
    if v.is_nan() {
        f64::NAN.to_bits()
    } else {
        v.to_bits()
    }
}

/// The interner's table: open addressing with linear probing over `(hash, node)` slots. A
/// slot is empty, a tombstone, or a pointer to a live node: a node removes its entry when it
/// dies (see `Node::drop`), so the table holds no reference count and never a dead node. The
/// hashes are stored, so that probing compares a node only on a hash match and growing the
/// table rehashes nothing; each node knows its slot (`Node::entry`), so that removal is one
/// store (a tombstone, cleared when the table is rebuilt).
struct Table {
    slots: Vec<Slot>,
    /// Slots holding a node.
    live: usize,
    /// Slots holding a node or a tombstone (probes stop only at empty slots).
    used: usize,
}

#[derive(Clone, Copy)]
struct Slot {
    hash: u64,
    node: *const Node,
}

const EMPTY: Slot = Slot {
    hash: 0,
    node: std::ptr::null(),
};

/// The tombstone's pointer (no node lives at the dangling address).
fn tombstone() -> *const Node {
    std::ptr::NonNull::<Node>::dangling().as_ptr()
}

fn hash_of(kind: &Kind) -> u64 {
    let mut h = FxHasher::default();
    kind.hash(&mut h);
    h.finish()
}

impl Table {
    const fn new() -> Table {
        Table {
            slots: Vec::new(),
            live: 0,
            used: 0,
        }
    }

    /// The live node of `kind` (of hash `hash`), or else the slot where it belongs.
    fn find(&self, kind: &Kind, hash: u64) -> Result<*const Node, usize> {
        // There is always an empty slot (`reserve_one`), so the probe ends.
        let mask = self.slots.len() - 1;
        let mut i = hash as usize & mask;
        let mut free = None;
        loop {
            let s = self.slots[i];
            if s.node.is_null() {
                return Err(free.unwrap_or(i));
            }
            if s.node == tombstone() {
                free.get_or_insert(i);
            } else if s.hash == hash {
                // SAFETY: entries point to live nodes of this thread.
                if unsafe { &(*s.node).kind } == kind {
                    return Ok(s.node);
                }
            }
            i = (i + 1) & mask;
        }
    }

    /// Room for one more entry: at most 5/8 of the slots used (nodes and tombstones), after
    /// which the live entries move to a table where they fill a quarter to a half.
    fn reserve_one(&mut self) {
        if (self.used + 1) * 8 <= self.slots.len() * 5 {
            return;
        }
        let n = ((self.live + 1) * 2).next_power_of_two().max(1 << 10);
        // Slot indices are `u32` (`Node::entry`, `NOT_INTERNED` excluded): 2^30 live nodes
        // would be over 80 GB anyway.
        assert!(n <= 1 << 31, "too many live expression nodes");
        let old = std::mem::replace(&mut self.slots, vec![EMPTY; n]);
        let mask = n - 1;
        for s in old {
            if !s.node.is_null() && s.node != tombstone() {
                let mut i = s.hash as usize & mask;
                while !self.slots[i].node.is_null() {
                    i = (i + 1) & mask;
                }
                self.slots[i] = s;
                // SAFETY: entries point to live nodes of this thread.
                unsafe { (*s.node).entry.set(i as u32) };
            }
        }
        self.used = self.live;
    }

    /// Starts loading the first slot that `find(_, hash)` reads.
    #[inline]
    fn prefetch(&self, hash: u64) {
        #[cfg(target_arch = "x86_64")]
        if !self.slots.is_empty() {
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let i = hash as usize & (self.slots.len() - 1);
            // SAFETY: a prefetch never faults; the address is in the table anyway.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(self.slots.as_ptr().add(i).cast()) };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = hash;
    }

    /// Puts `node` in slot `i` (a result of `find`).
    fn insert_at(&mut self, i: usize, hash: u64, node: *const Node) {
        if self.slots[i].node.is_null() {
            self.used += 1;
        }
        self.live += 1;
        self.slots[i] = Slot { hash, node };
        // SAFETY: `node` is the live node being interned.
        unsafe { (*node).entry.set(i as u32) };
    }

    /// Removes the entry of `node` (a store: the node knows its slot).
    fn remove(&mut self, node: &Node) {
        if node.entry.get() == NOT_INTERNED {
            return;
        }
        let i = node.entry.get() as usize;
        debug_assert!(std::ptr::eq(self.slots[i].node, node));
        self.live -= 1;
        self.slots[i].node = tombstone();
    }
}

thread_local! {
    /// The live operation nodes and constants of this thread. Invariant: no `Expr` is dropped
    /// while this is borrowed (a dying node removes its entry here).
    static INTERNER: RefCell<Table> = const { RefCell::new(Table::new()) };
    static NEXT_ID: Cell<u64> = const { Cell::new(1) };
    /// The interned constants 0, 1 and -1.
    static COMMON: [Expr; 3] = [0.0, 1.0, -1.0].map(|v| intern(Kind::Const(v)));
}

fn next_id() -> u64 {
    NEXT_ID.with(|c| {
        let id = c.get();
        c.set(id + 1);
        id
    })
}

/// Removes the interner entry of a node that is dying (its `kind` still intact).
fn forget(node: &Node) {
    // After the thread's interner is destroyed (thread exit) there is nothing to remove.
    let _ = INTERNER.try_with(|t| t.borrow_mut().remove(node));
}

/// Moves the children out of `kind` (leaving `Dead`); those this node owned alone go on
/// `stack` (they die next), the others are released here, so a node whose children outlive
/// it allocates nothing.
fn take_children(kind: &mut Kind, stack: &mut Vec<Expr>) {
    let mut keep = |e: Expr| {
        if Rc::strong_count(&e.0) == 1 {
            stack.push(e);
        }
    };
    match std::mem::replace(kind, Kind::Dead) {
        Kind::Unary(_, a) | Kind::Powi(a, _) => keep(a),
        Kind::Binary(_, a, b) => {
            keep(a);
            keep(b);
        }
        Kind::Select(c, a, b) => {
            keep(c);
            keep(a);
            keep(b);
        }
        Kind::Const(_) | Kind::Symbol(_) | Kind::Dead => {}
    }
}

impl Drop for Node {
    // Iterative, so that dropping a long chain does not overflow the stack. Each dying node
    // leaves the interner first, while its key (`kind`) is intact.
    fn drop(&mut self) {
        match self.kind {
            Kind::Symbol(_) | Kind::Dead => return,
            Kind::Const(_) => return forget(self),
            _ => forget(self),
        }
        let mut stack = Vec::new();
        take_children(&mut self.kind, &mut stack);
        while let Some(mut e) = stack.pop() {
            // Unique (`take_children` pushes only sole owners): dismantle it in place; its own
            // `drop` then sees `Dead`.
            if let Some(node) = Rc::get_mut(&mut e.0) {
                if !matches!(node.kind, Kind::Symbol(_) | Kind::Dead) {
                    forget(node);
                }
                take_children(&mut node.kind, &mut stack);
            }
        }
    }
}

/// `Node::entry` of a node not in the interner (a symbol, or a duplicate being dropped).
const NOT_INTERNED: u32 = u32::MAX;

fn new_node(kind: Kind) -> Rc<Node> {
    Rc::new(Node {
        id: next_id(),
        kind,
        mark: Cell::new(0),
        slot: Cell::new(0),
        entry: Cell::new(NOT_INTERNED),
    })
}

/// The node for `kind`: the live one if it exists, else a new one (symbols are always new).
fn intern(kind: Kind) -> Expr {
    if matches!(kind, Kind::Symbol(_) | Kind::Dead) {
        return Expr(new_node(kind));
    }
    let hash = hash_of(&kind);
    INTERNER.with(|t| {
        let mut t = t.borrow_mut();
        t.reserve_one();
        // Most lookups miss (a new node): build the node while the slot's cache line comes.
        t.prefetch(hash);
        let node = new_node(kind);
        match t.find(&node.kind, hash) {
            Ok(p) => {
                // Nothing may die under the borrow: release it before dropping the new node
                // (never interned, so it leaves the table alone).
                drop(t);
                drop(node);
                // SAFETY: `p` is a live node (an interner entry), obtained from `Rc::as_ptr`.
                unsafe {
                    Rc::increment_strong_count(p);
                    Expr(Rc::from_raw(p))
                }
            }
            Err(i) => {
                t.insert_at(i, hash, Rc::as_ptr(&node));
                Expr(node)
            }
        }
    })
}

/// A new binary node (operands of commutative operations in id order).
fn intern_binary(op: BinOp, a: &Expr, b: &Expr) -> Expr {
    if op.commutative() && a.id() > b.id() {
        intern(Kind::Binary(op, b.clone(), a.clone()))
    } else {
        intern(Kind::Binary(op, a.clone(), b.clone()))
    }
}

/// `±e`: an expression and a pending negation. The constructors of `+ - *` and unary `-`
/// work on these (the `Expr` operators materialise the result), so that derivative sweeps can
/// keep a negation pending where the constructors would build a `Neg` node that the next sum
/// absorbs (`x + -e` is `x - e`, `-a * b` is `-(a b)`): such nodes would die at once. A
/// negation is pending only where `Expr::unary(Neg, e)` would build a new node (`e` is no
/// constant, negation or difference), so every operation sees a pending `-e` exactly as the
/// node `-e`, and the expressions built are the same.
#[derive(Clone)]
pub(crate) struct Signed {
    e: Expr,
    neg: bool,
}

impl From<Expr> for Signed {
    fn from(e: Expr) -> Signed {
        Signed { e, neg: false }
    }
}

impl From<&Expr> for Signed {
    fn from(e: &Expr) -> Signed {
        Signed::from(e.clone())
    }
}

impl Signed {
    /// The value as an expression.
    pub(crate) fn into_expr(self) -> Expr {
        if self.neg {
            intern(Kind::Unary(UnOp::Neg, self.e))
        } else {
            self.e
        }
    }

    /// True for the constant 0.
    pub(crate) fn is_zero(&self) -> bool {
        !self.neg && self.e.is_zero()
    }

    fn as_constant(&self) -> Option<f64> {
        if self.neg {
            None
        } else {
            self.e.as_constant()
        }
    }

    fn is_const(&self, v: f64) -> bool {
        self.as_constant() == Some(v)
    }

    /// `x` if the value is `-x` (pending, or a `Neg` node).
    fn neg_inner(&self) -> Option<Expr> {
        if self.neg {
            return Some(self.e.clone());
        }
        match self.e.kind() {
            Kind::Unary(UnOp::Neg, x) => Some(x.clone()),
            _ => None,
        }
    }

    /// Equality of the values as nodes.
    fn same(&self, other: &Signed) -> bool {
        match (self.neg_inner(), other.neg_inner()) {
            (Some(x), Some(y)) => x == y,
            (None, None) => self.e == other.e,
            _ => false,
        }
    }

    /// `-self`: folds constants, `--x = x` and `-(x - y) = y - x`, else pending.
    pub(crate) fn negate(self) -> Signed {
        if self.neg {
            return Signed::from(self.e);
        }
        match self.e.kind() {
            Kind::Const(c) => Signed::from(Expr::constant(-c)),
            Kind::Unary(UnOp::Neg, x) => Signed::from(x),
            Kind::Binary(BinOp::Sub, x, y) => Signed::from(y).sub(Signed::from(x)),
            _ => Signed {
                e: self.e,
                neg: true,
            },
        }
    }

    /// `self + other`: `0 + a = a`, `a + -b = a - b`, `-a + b = b - a`.
    pub(crate) fn add(self, other: Signed) -> Signed {
        if let (Some(x), Some(y)) = (self.as_constant(), other.as_constant()) {
            return Signed::from(Expr::constant(x + y));
        }
        if self.is_zero() {
            return other;
        }
        if other.is_zero() {
            return self;
        }
        if let Some(y) = other.neg_inner() {
            return self.sub(Signed::from(y));
        }
        if let Some(x) = self.neg_inner() {
            return other.sub(Signed::from(x));
        }
        Signed::from(intern_binary(BinOp::Add, &self.e, &other.e))
    }

    /// `self - other`: `a - 0 = a`, `0 - b = -b`, `a - a = 0`, `a - -b = a + b`,
    /// `-a - b = -(a + b)` (the negation pulled up, where an enclosing sum absorbs it).
    pub(crate) fn sub(self, other: Signed) -> Signed {
        if let (Some(x), Some(y)) = (self.as_constant(), other.as_constant()) {
            return Signed::from(Expr::constant(x - y));
        }
        if other.is_zero() {
            return self;
        }
        if self.is_zero() {
            return other.negate();
        }
        if self.same(&other) {
            return Signed::from(Expr::constant(0.0));
        }
        if let Some(y) = other.neg_inner() {
            return self.add(Signed::from(y));
        }
        if let Some(x) = self.neg_inner() {
            return Signed::from(x).add(other).negate();
        }
        Signed::from(intern_binary(BinOp::Sub, &self.e, &other.e))
    }

    /// `self * other`: `0 a = 0`, `1 a = a`, `-1 a = -a`, `-a -b = a b`, negations pulled up
    /// (where `c + -(p q)` becomes `c - p q`).
    pub(crate) fn mul(self, other: Signed) -> Signed {
        if let (Some(x), Some(y)) = (self.as_constant(), other.as_constant()) {
            return Signed::from(Expr::constant(x * y));
        }
        if self.is_zero() || other.is_zero() {
            return Signed::from(Expr::constant(0.0));
        }
        if self.is_const(1.0) {
            return other;
        }
        if other.is_const(1.0) {
            return self;
        }
        if self.is_const(-1.0) {
            return other.negate();
        }
        if other.is_const(-1.0) {
            return self.negate();
        }
        match (self.neg_inner(), other.neg_inner()) {
            (Some(x), Some(y)) => Signed::from(x).mul(Signed::from(y)),
            (Some(x), None) => Signed::from(x).mul(other).negate(),
            (None, Some(y)) => self.mul(Signed::from(y)).negate(),
            (None, None) => Signed::from(intern_binary(BinOp::Mul, &self.e, &other.e)),
        }
    }
}

impl Expr {
    /// A new independent symbol. Every call gives a distinct symbol, whatever the name.
    pub fn symbol(name: &str) -> Expr {
        intern(Kind::Symbol(Rc::from(name)))
    }

    /// `n` new symbols named `name_0 .. name_{n-1}`.
    pub fn symbols(name: &str, n: usize) -> Vec<Expr> {
        (0..n)
            .map(|i| Expr::symbol(&format!("{name}_{i}")))
            .collect()
    }

    /// A constant.
    pub fn constant(v: f64) -> Expr {
        // 0, 1 and -1 are built by every derivative sweep: skip the interner for them.
        let bits = v.to_bits();
        if bits == 0.0f64.to_bits() {
            COMMON.with(|c| c[0].clone())
        } else if bits == 1.0f64.to_bits() {
            COMMON.with(|c| c[1].clone())
        } else if bits == (-1.0f64).to_bits() {
            COMMON.with(|c| c[2].clone())
        } else {
            intern(Kind::Const(v))
        }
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

    /// The operands of this node (empty for constants and symbols).
    pub(crate) fn children(&self) -> ChildIter<'_> {
        let (a, b, c) = match &self.0.kind {
            Kind::Unary(_, a) | Kind::Powi(a, _) => (Some(a), None, None),
            Kind::Binary(_, a, b) => (Some(a), Some(b), None),
            Kind::Select(c, a, b) => (Some(c), Some(a), Some(b)),
            _ => (None, None, None),
        };
        ChildIter {
            items: [a, b, c],
            pos: 0,
        }
    }

    /// All nodes reachable from `roots`, children before parents (iterative post-order).
    pub(crate) fn topo_order(roots: &[Expr]) -> Vec<Expr> {
        Expr::topo_order_stamped(roots)
            .0
            .into_iter()
            .cloned()
            .collect()
    }

    /// [`Expr::topo_order`] and the stamp of this traversal: until the next traversal that
    /// visits a node, `node.pos(stamp)` is its index in the order, so that passes over the
    /// order can index vectors instead of hashing node ids.
    /// The nodes are borrowed from `roots` (no reference counting per node).
    pub(crate) fn topo_order_stamped(roots: &[Expr]) -> (Vec<&Expr>, u64) {
        let t = Expr::flatten(roots);
        (t.order, t.stamp)
    }

    /// [`Expr::topo_order_stamped`] with each node's operation and operand positions in a
    /// dense array, so that later passes need not chase the nodes' pointers again.
    pub(crate) fn flatten(roots: &[Expr]) -> Topo<'_> {
        // Ids are never reused, so a fresh id is a stamp no node carries yet.
        let stamp = next_id();
        let seen = |e: &Expr| e.0.mark.get() == stamp;
        let mut order = Vec::new();
        let mut flat = Vec::new();
        // References suffice: every node is kept alive by `roots` (no reference-count churn).
        let mut stack: Vec<(&Expr, bool)> = Vec::with_capacity(64);
        for r in roots.iter().rev() {
            stack.push((r, false));
        }
        while let Some((e, expanded)) = stack.pop() {
            if expanded {
                // The operands were emitted before (post-order): their slots are set.
                let at = |c: &Expr| c.0.slot.get();
                let (op, args) = match e.kind() {
                    Kind::Const(_) => (Op::Const, [NO_ARG; 3]),
                    Kind::Symbol(_) | Kind::Dead => (Op::Symbol, [NO_ARG; 3]),
                    Kind::Unary(op, a) => (Op::Unary(*op), [at(a), NO_ARG, NO_ARG]),
                    Kind::Binary(op, a, b) => (Op::Binary(*op), [at(a), at(b), NO_ARG]),
                    Kind::Powi(a, n) => (Op::Powi(*n), [at(a), NO_ARG, NO_ARG]),
                    Kind::Select(c, a, b) => (Op::Select, [at(c), at(a), at(b)]),
                };
                e.0.slot.set(order.len() as u32);
                order.push(e);
                flat.push(Flat { op, args });
                continue;
            }
            if seen(e) {
                continue;
            }
            e.0.mark.set(stamp);
            stack.push((e, true));
            let mut ch = [None; 3];
            for (k, c) in e.children().enumerate() {
                ch[k] = Some(c);
            }
            for c in ch.into_iter().rev().flatten() {
                if !seen(c) {
                    stack.push((c, false));
                }
            }
        }
        Topo { order, flat, stamp }
    }

    /// Index of this node in the order of the traversal `stamp` (see
    /// [`Expr::topo_order_stamped`]), if that traversal visited it and no later one did.
    #[inline]
    pub(crate) fn pos(&self, stamp: u64) -> Option<usize> {
        (self.0.mark.get() == stamp).then(|| self.0.slot.get() as usize)
    }

    /// Index of a node known to be in the order of traversal `stamp` (a child of a node of
    /// that order); see [`Expr::pos`].
    #[inline]
    pub(crate) fn ix(&self, stamp: u64) -> usize {
        debug_assert_eq!(self.0.mark.get(), stamp);
        self.0.slot.get() as usize
    }

    /// Number of distinct nodes in the DAG of `roots`.
    pub fn dag_size(roots: &[Expr]) -> usize {
        Expr::topo_order(roots).len()
    }

    /// The distinct symbols `roots` depend on, in order of first appearance.
    pub fn free_symbols(roots: &[Expr]) -> Vec<Expr> {
        Expr::topo_order(roots)
            .into_iter()
            .filter(Expr::is_symbol)
            .collect()
    }

    /// Tree-walking evaluation (memoised on shared nodes) with the given symbol values.
    /// A reference implementation, independent of the tape; `None` if a symbol has no value.
    pub fn eval_tree(&self, symbols: &[Expr], values: &[f64]) -> Option<f64> {
        let mut memo: HashMap<u64, f64> = symbols
            .iter()
            .zip(values)
            .map(|(s, v)| (s.id(), *v))
            .collect();
        fn go(e: &Expr, memo: &mut HashMap<u64, f64>) -> Option<f64> {
            if let Some(v) = memo.get(&e.id()) {
                return Some(*v);
            }
            let v = match e.kind() {
                Kind::Const(c) => *c,
                Kind::Symbol(_) | Kind::Dead => return None,
                Kind::Unary(op, a) => op.apply(&go(a, memo)?),
                Kind::Binary(op, a, b) => {
                    let (a, b) = (go(a, memo)?, go(b, memo)?);
                    op.apply(&a, &b)
                }
                Kind::Powi(a, n) => go(a, memo)?.powi(*n),
                Kind::Select(c, a, b) => {
                    let (c, a, b) = (go(c, memo)?, go(a, memo)?, go(b, memo)?);
                    <f64 as Scalar>::select(&c, &a, &b)
                }
            };
            memo.insert(e.id(), v);
            Some(v)
        }
        go(self, &mut memo)
    }

    pub(crate) fn unary(op: UnOp, a: &Expr) -> Expr {
        if op == UnOp::Neg {
            return Signed::from(a).negate().into_expr();
        }
        if let Some(c) = a.as_constant() {
            return Expr::constant(op.apply(&c));
        }
        match (op, a.kind()) {
            (UnOp::Abs, Kind::Unary(UnOp::Abs | UnOp::Sign, _)) => return a.clone(),
            (UnOp::Abs, Kind::Unary(UnOp::Neg, x)) => return Expr::unary(UnOp::Abs, x),
            (UnOp::Sign, Kind::Unary(UnOp::Sign, _)) => return a.clone(),
            _ => {}
        }
        intern(Kind::Unary(op, a.clone()))
    }

    pub(crate) fn binary(op: BinOp, a: &Expr, b: &Expr) -> Expr {
        match op {
            BinOp::Add => return Signed::from(a).add(Signed::from(b)).into_expr(),
            BinOp::Sub => return Signed::from(a).sub(Signed::from(b)).into_expr(),
            BinOp::Mul => return Signed::from(a).mul(Signed::from(b)).into_expr(),
            _ => {}
        }
        if let (Some(x), Some(y)) = (a.as_constant(), b.as_constant()) {
            return Expr::constant(op.apply(&x, &y));
        }
        let neg_of = |e: &Expr| match e.kind() {
            Kind::Unary(UnOp::Neg, x) => Some(x.clone()),
            _ => None,
        };
        match op {
            BinOp::Add | BinOp::Sub | BinOp::Mul => {}
            BinOp::Div => {
                if b.is_const(1.0) {
                    return a.clone();
                }
                if b.is_const(-1.0) {
                    return Expr::unary(UnOp::Neg, a);
                }
                if a.is_zero() {
                    return Expr::constant(0.0);
                }
                if a == b {
                    return Expr::constant(1.0);
                }
                match (neg_of(a), neg_of(b)) {
                    (Some(x), Some(y)) => return Expr::binary(BinOp::Div, &x, &y),
                    (Some(x), None) => return -Expr::binary(BinOp::Div, &x, b),
                    (None, Some(y)) => return -Expr::binary(BinOp::Div, a, &y),
                    (None, None) => {}
                }
            }
            BinOp::Pow => {
                if let Some(p) = b.as_constant() {
                    if p == 0.0 {
                        return Expr::constant(1.0);
                    }
                    if p == 1.0 {
                        return a.clone();
                    }
                    if p.fract() == 0.0 && p.abs() <= 1024.0 {
                        return Expr::powi_of(a, p as i32);
                    }
                    if p == 0.5 {
                        return Expr::unary(UnOp::Sqrt, a);
                    }
                }
                if a.is_const(1.0) {
                    return Expr::constant(1.0);
                }
            }
            BinOp::Min | BinOp::Max => {
                if a == b {
                    return a.clone();
                }
            }
            BinOp::Atan2 => {}
        }
        intern_binary(op, a, b)
    }

    pub(crate) fn powi_of(a: &Expr, n: i32) -> Expr {
        if n == 0 {
            return Expr::constant(1.0);
        }
        if n == 1 {
            return a.clone();
        }
        if let Some(c) = a.as_constant() {
            return Expr::constant(c.powi(n));
        }
        if let Kind::Powi(x, m) = a.kind() {
            if let Some(k) = m.checked_mul(n) {
                return Expr::powi_of(x, k);
            }
        }
        intern(Kind::Powi(a.clone(), n))
    }

    /// `a` where `cond > 0`, else `b`. Its derivative is the `select` of the derivatives, so it
    /// suits piecewise definitions that are smooth away from the switch.
    pub fn select(cond: &Expr, a: &Expr, b: &Expr) -> Expr {
        if let Some(c) = cond.as_constant() {
            return if c > 0.0 { a.clone() } else { b.clone() };
        }
        if a == b {
            return a.clone();
        }
        intern(Kind::Select(cond.clone(), a.clone(), b.clone()))
    }

    /// Sine.
    pub fn sin(&self) -> Expr {
        Expr::unary(UnOp::Sin, self)
    }
    /// Cosine.
    pub fn cos(&self) -> Expr {
        Expr::unary(UnOp::Cos, self)
    }
    /// Tangent.
    pub fn tan(&self) -> Expr {
        Expr::unary(UnOp::Tan, self)
    }
    /// Arc sine.
    pub fn asin(&self) -> Expr {
        Expr::unary(UnOp::Asin, self)
    }
    /// Arc cosine.
    pub fn acos(&self) -> Expr {
        Expr::unary(UnOp::Acos, self)
    }
    /// Arc tangent.
    pub fn atan(&self) -> Expr {
        Expr::unary(UnOp::Atan, self)
    }
    /// Hyperbolic sine.
    pub fn sinh(&self) -> Expr {
        Expr::unary(UnOp::Sinh, self)
    }
    /// Hyperbolic cosine.
    pub fn cosh(&self) -> Expr {
        Expr::unary(UnOp::Cosh, self)
    }
    /// Hyperbolic tangent.
    pub fn tanh(&self) -> Expr {
        Expr::unary(UnOp::Tanh, self)
    }
    /// Exponential.
    pub fn exp(&self) -> Expr {
        Expr::unary(UnOp::Exp, self)
    }
    /// Natural logarithm.
    pub fn ln(&self) -> Expr {
        Expr::unary(UnOp::Ln, self)
    }
    /// Square root.
    pub fn sqrt(&self) -> Expr {
        Expr::unary(UnOp::Sqrt, self)
    }
    /// Absolute value (derivative `sign`).
    pub fn abs(&self) -> Expr {
        Expr::unary(UnOp::Abs, self)
    }
    /// Sign (-1, 0, 1; derivative 0).
    pub fn sign(&self) -> Expr {
        Expr::unary(UnOp::Sign, self)
    }
    /// `self^2`.
    pub fn square(&self) -> Expr {
        Expr::powi_of(self, 2)
    }
    /// Integer power.
    pub fn powi(&self, n: i32) -> Expr {
        Expr::powi_of(self, n)
    }
    /// Real power with a constant exponent.
    pub fn powf(&self, p: f64) -> Expr {
        Expr::binary(BinOp::Pow, self, &Expr::constant(p))
    }
    /// Real power `self^p` (for non-constant `p`, defined for `self > 0`).
    pub fn pow(&self, p: &Expr) -> Expr {
        Expr::binary(BinOp::Pow, self, p)
    }
    /// Four-quadrant arc tangent of `self / x` (`self` is y).
    pub fn atan2(&self, x: &Expr) -> Expr {
        Expr::binary(BinOp::Atan2, self, x)
    }
    /// Minimum (`self` if `self < other`).
    pub fn min(&self, other: &Expr) -> Expr {
        Expr::binary(BinOp::Min, self, other)
    }
    /// Maximum (`self` if `self > other`).
    pub fn max(&self, other: &Expr) -> Expr {
        Expr::binary(BinOp::Max, self, other)
    }
}

/// "No operand" in [`Flat::args`].
pub(crate) const NO_ARG: u32 = u32::MAX;

/// The operation of a node, without its operands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Op {
    Const,
    /// A symbol (or a dead node, which no live graph reaches).
    Symbol,
    Unary(UnOp),
    Binary(BinOp),
    Powi(i32),
    Select,
}

/// A node of a traversal order: its operation and its operands as positions in the order
/// ([`NO_ARG`] past the last one).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Flat {
    pub(crate) op: Op,
    pub(crate) args: [u32; 3],
}

impl Flat {
    /// Positions of the operands.
    #[inline]
    pub(crate) fn children(&self) -> impl DoubleEndedIterator<Item = usize> + '_ {
        let n = self.args.iter().position(|&a| a == NO_ARG).unwrap_or(3);
        self.args[..n].iter().map(|&a| a as usize)
    }
}

/// A topological order of a DAG (children before parents) in dense form: `order[k]` is the
/// node at position `k`, `flat[k]` its operation and operand positions, and `stamp` the
/// traversal's stamp (see [`Expr::pos`]).
pub(crate) struct Topo<'a> {
    pub(crate) order: Vec<&'a Expr>,
    pub(crate) flat: Vec<Flat>,
    pub(crate) stamp: u64,
}

pub(crate) struct ChildIter<'a> {
    items: [Option<&'a Expr>; 3],
    pos: usize,
}

impl<'a> Iterator for ChildIter<'a> {
    type Item = &'a Expr;
    fn next(&mut self) -> Option<&'a Expr> {
        while self.pos < 3 {
            let it = self.items[self.pos];
            self.pos += 1;
            if it.is_some() {
                return it;
            }
        }
        None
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

// ---------------------------------------------------------------- printing

const PREC_ADD: u8 = 1;
const PREC_MUL: u8 = 2;
const PREC_NEG: u8 = 3;
const PREC_ATOM: u8 = 4;

fn prec(e: &Expr) -> u8 {
    match e.kind() {
        Kind::Const(v) if *v < 0.0 || (*v == 0.0 && v.is_sign_negative()) => PREC_NEG,
        Kind::Binary(BinOp::Add | BinOp::Sub, _, _) => PREC_ADD,
        Kind::Binary(BinOp::Mul | BinOp::Div, _, _) => PREC_MUL,
        Kind::Unary(UnOp::Neg, _) => PREC_NEG,
        _ => PREC_ATOM,
    }
}

fn write_prec(e: &Expr, min: u8, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if prec(e) < min {
        write!(f, "(")?;
        write_expr(e, f)?;
        write!(f, ")")
    } else {
        write_expr(e, f)
    }
}

fn write_const(v: f64, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    if v.is_nan() {
        write!(f, "nan")
    } else if v.is_infinite() {
        write!(f, "{}inf", if v < 0.0 { "-" } else { "" })
    } else {
        // `{:?}` is the shortest representation that round-trips; drop a trailing ".0".
        let s = format!("{v:?}");
        write!(f, "{}", s.strip_suffix(".0").unwrap_or(&s))
    }
}

fn write_expr(e: &Expr, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match e.kind() {
        Kind::Const(v) => write_const(*v, f),
        Kind::Symbol(n) => write!(f, "{n}"),
        Kind::Dead => write!(f, "<dead>"),
        Kind::Unary(UnOp::Neg, a) => {
            write!(f, "-")?;
            write_prec(a, PREC_NEG + 1, f)
        }
        Kind::Unary(op, a) => {
            write!(f, "{}(", op.name())?;
            write_expr(a, f)?;
            write!(f, ")")
        }
        Kind::Binary(op, a, b) => {
            let infix = match op {
                BinOp::Add => Some((" + ", PREC_ADD, PREC_ADD)),
                BinOp::Sub => Some((" - ", PREC_ADD, PREC_ADD + 1)),
                BinOp::Mul => Some((" * ", PREC_MUL, PREC_MUL)),
                BinOp::Div => Some((" / ", PREC_MUL, PREC_MUL + 1)),
                _ => None,
            };
            if let Some((s, pl, pr)) = infix {
                write_prec(a, pl, f)?;
                write!(f, "{s}")?;
                // A negated right operand needs parentheses: `a - -b` is legal but obscure.
                write_prec(
                    b,
                    pr.max(if prec(b) == PREC_NEG { PREC_ATOM } else { 0 }),
                    f,
                )
            } else {
                let name = match op {
                    BinOp::Pow => "pow",
                    BinOp::Atan2 => "atan2",
                    BinOp::Min => "min",
                    _ => "max",
                };
                write!(f, "{name}(")?;
                write_expr(a, f)?;
                write!(f, ", ")?;
                write_expr(b, f)?;
                write!(f, ")")
            }
        }
        Kind::Powi(a, n) => {
            write!(f, "pow(")?;
            write_expr(a, f)?;
            write!(f, ", {n})")
        }
        Kind::Select(c, a, b) => {
            write!(f, "select(")?;
            write_expr(c, f)?;
            write!(f, ", ")?;
            write_expr(a, f)?;
            write!(f, ", ")?;
            write_expr(b, f)?;
            write!(f, ")")
        }
    }
}

impl fmt::Display for Expr {
    /// Infix text such as `sin(x) * y + 2`; shared sub-expressions are printed in full, so the
    /// text of a DAG with heavy sharing can be exponentially long (`Debug` is truncated).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self, f)
    }
}

/// A writer that accepts at most `room` bytes, then fails (which stops the printing).
struct Limited {
    s: String,
    room: usize,
}

impl fmt::Write for Limited {
    fn write_str(&mut self, x: &str) -> fmt::Result {
        if x.len() > self.room {
            let mut cut = self.room;
            while !x.is_char_boundary(cut) {
                cut -= 1;
            }
            self.s.push_str(&x[..cut]);
            self.room = 0;
            return Err(fmt::Error);
        }
        self.s.push_str(x);
        self.room -= x.len();
        Ok(())
    }
}

impl fmt::Debug for Expr {
    /// The infix text, cut after 400 bytes (printing a DAG with heavy sharing as a tree can be
    /// exponentially long, and `Debug` ends up in assertion messages).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use fmt::Write;
        let mut w = Limited {
            s: String::new(),
            room: 400,
        };
        let complete = write!(w, "{self}").is_ok();
        write!(f, "Expr({}{})", w.s, if complete { "" } else { " ..." })
    }
}

// ---------------------------------------------------------------- operators

macro_rules! expr_binop {
    ($tr:ident, $m:ident, $atr:ident, $am:ident, $op:expr) => {
        impl $tr<&Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                Expr::binary($op, self, rhs)
            }
        }
        impl $tr<Expr> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                Expr::binary($op, self, &rhs)
            }
        }
        impl $tr<&Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                Expr::binary($op, &self, rhs)
            }
        }
        impl $tr<Expr> for Expr {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                Expr::binary($op, &self, &rhs)
            }
        }
        impl $tr<f64> for &Expr {
            type Output = Expr;
            fn $m(self, rhs: f64) -> Expr {
                Expr::binary($op, self, &Expr::constant(rhs))
            }
        }
        impl $tr<f64> for Expr {
            type Output = Expr;
            fn $m(self, rhs: f64) -> Expr {
                Expr::binary($op, &self, &Expr::constant(rhs))
            }
        }
        impl $tr<&Expr> for f64 {
            type Output = Expr;
            fn $m(self, rhs: &Expr) -> Expr {
                Expr::binary($op, &Expr::constant(self), rhs)
            }
        }
        impl $tr<Expr> for f64 {
            type Output = Expr;
            fn $m(self, rhs: Expr) -> Expr {
                Expr::binary($op, &Expr::constant(self), &rhs)
            }
        }
        impl $atr<Expr> for Expr {
            fn $am(&mut self, rhs: Expr) {
                *self = Expr::binary($op, self, &rhs);
            }
        }
        impl $atr<&Expr> for Expr {
            fn $am(&mut self, rhs: &Expr) {
                *self = Expr::binary($op, self, rhs);
            }
        }
        impl $atr<f64> for Expr {
            fn $am(&mut self, rhs: f64) {
                *self = Expr::binary($op, self, &Expr::constant(rhs));
            }
        }
    };
}

expr_binop!(Add, add, AddAssign, add_assign, BinOp::Add);
expr_binop!(Sub, sub, SubAssign, sub_assign, BinOp::Sub);
expr_binop!(Mul, mul, MulAssign, mul_assign, BinOp::Mul);
expr_binop!(Div, div, DivAssign, div_assign, BinOp::Div);

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::unary(UnOp::Neg, &self)
    }
}
impl Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::unary(UnOp::Neg, self)
    }
}

impl std::iter::Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        iter.fold(Expr::constant(0.0), |a, b| a + b)
    }
}
impl<'a> std::iter::Sum<&'a Expr> for Expr {
    fn sum<I: Iterator<Item = &'a Expr>>(iter: I) -> Expr {
        iter.fold(Expr::constant(0.0), |a, b| a + b)
    }
}
impl std::iter::Product for Expr {
    fn product<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        iter.fold(Expr::constant(1.0), |a, b| a * b)
    }
}

impl Scalar for Expr {
    fn zero() -> Self {
        Expr::constant(0.0)
    }
    fn one() -> Self {
        Expr::constant(1.0)
    }
    fn sin(&self) -> Self {
        Expr::sin(self)
    }
    fn cos(&self) -> Self {
        Expr::cos(self)
    }
    fn tan(&self) -> Self {
        Expr::tan(self)
    }
    fn asin(&self) -> Self {
        Expr::asin(self)
    }
    fn acos(&self) -> Self {
        Expr::acos(self)
    }
    fn atan(&self) -> Self {
        Expr::atan(self)
    }
    fn sinh(&self) -> Self {
        Expr::sinh(self)
    }
    fn cosh(&self) -> Self {
        Expr::cosh(self)
    }
    fn tanh(&self) -> Self {
        Expr::tanh(self)
    }
    fn exp(&self) -> Self {
        Expr::exp(self)
    }
    fn ln(&self) -> Self {
        Expr::ln(self)
    }
    fn sqrt(&self) -> Self {
        Expr::sqrt(self)
    }
    fn abs(&self) -> Self {
        Expr::abs(self)
    }
    fn sign(&self) -> Self {
        Expr::sign(self)
    }
    fn square(&self) -> Self {
        Expr::square(self)
    }
    fn powi(&self, n: i32) -> Self {
        Expr::powi(self, n)
    }
    fn powf(&self, p: f64) -> Self {
        Expr::powf(self, p)
    }
    fn pow(&self, p: &Self) -> Self {
        Expr::pow(self, p)
    }
    fn atan2(&self, x: &Self) -> Self {
        Expr::atan2(self, x)
    }
    fn min(&self, other: &Self) -> Self {
        Expr::min(self, other)
    }
    fn max(&self, other: &Self) -> Self {
        Expr::max(self, other)
    }
    fn select(cond: &Self, a: &Self, b: &Self) -> Self {
        Expr::select(cond, a, b)
    }
    fn to_f64(&self) -> Option<f64> {
        self.as_constant()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn live() -> usize {
        INTERNER.with(|t| t.borrow().live)
    }

    /// A pending negation acts as the node `-e` in every operation: same result nodes.
    #[test]
    fn pending_negation_acts_as_the_node() {
        let x = Expr::symbol("x");
        let y = Expr::symbol("y");
        let pool = [
            x.clone(),
            y.clone(),
            -&x,
            &x - &y,
            &y - &x,
            &x * &y,
            -(&x * &y),
            &x + &y,
            x.sin(),
            Expr::constant(0.0),
            Expr::constant(1.0),
            Expr::constant(-1.0),
            Expr::constant(2.5),
        ];
        // `-e` kept pending, or built as a node.
        let pending = |e: &Expr| Signed::from(e).negate();
        let built = |e: &Expr| Signed::from(-e);
        for a in &pool {
            assert!(pending(a).into_expr() == -a);
            for b in &pool {
                for (sa, sb) in [(true, false), (false, true), (true, true)] {
                    let pick = |e: &Expr, neg: bool, f: &dyn Fn(&Expr) -> Signed| {
                        if neg {
                            f(e)
                        } else {
                            Signed::from(e)
                        }
                    };
                    let ops: [fn(Signed, Signed) -> Signed; 3] =
                        [Signed::add, Signed::sub, Signed::mul];
                    for op in ops {
                        let lhs = op(pick(a, sa, &pending), pick(b, sb, &pending)).into_expr();
                        let rhs = op(pick(a, sa, &built), pick(b, sb, &built)).into_expr();
                        assert_eq!(lhs, rhs, "{a} {b} {sa} {sb}");
                    }
                }
            }
        }
    }

    /// Nodes interned, half of them dropped, over several rounds (tombstones, rehashes): the
    /// survivors are still found, the dropped ones leave the table, equal structure is still
    /// one node.
    #[test]
    fn interner_survives_churn() {
        let x = Expr::symbol("x");
        let _ = Expr::constant(0.0); // the common constants, interned once per thread
        let base = live();
        let mut kept = Vec::new();
        for round in 0..6 {
            let terms: Vec<Expr> = (0..5000)
                .map(|k| (&x * f64::from(k + 2 + 7919 * round)).sin())
                .collect();
            for (k, t) in terms.into_iter().enumerate() {
                if k % 2 == 0 {
                    kept.push(t);
                }
            }
        }
        // Each kept term owns a product and a sine, and a constant.
        assert_eq!(live(), base + 3 * kept.len());
        for (n, t) in kept.iter().enumerate() {
            let (round, k) = ((n / 2500) as i32, 2 * (n % 2500) as i32);
            let again = (&x * f64::from(k + 2 + 7919 * round)).sin();
            assert_eq!(&again, t);
        }
        drop(kept);
        assert_eq!(live(), base);
        // Rebuilt after they all died: new nodes, interned again.
        let a = (&x * 3.5).sin();
        let b = (&x * 3.5).sin();
        assert_eq!(a, b);
        assert_eq!(live(), base + 3);
    }
}
