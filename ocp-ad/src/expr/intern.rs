//! Hash-consing: the thread-local table that makes structurally equal nodes one node, and the
//! destructor that takes a dying node out of it.

use std::cell::{Cell, RefCell};
use std::hash::{Hash, Hasher};
use std::rc::Rc;

use super::{BinOp, Expr, Kind, Node};
use crate::fx::FxHasher;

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

/// A fresh number: node ids and traversal stamps (never reused).
pub(super) fn next_id() -> u64 {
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

/// The constant `v`.
pub(super) fn constant(v: f64) -> Expr {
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

/// The node for `kind`: the live one if it exists, else a new one (symbols are always new).
pub(super) fn intern(kind: Kind) -> Expr {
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
pub(super) fn intern_binary(op: BinOp, a: &Expr, b: &Expr) -> Expr {
    if op.commutative() && a.id() > b.id() {
        intern(Kind::Binary(op, b.clone(), a.clone()))
    } else {
        intern(Kind::Binary(op, a.clone(), b.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn live() -> usize {
        INTERNER.with(|t| t.borrow().live)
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
