//! Traversals of the DAG: operands, topological orders in dense form, sizes, free symbols and a
//! reference tree-walking evaluation.

use super::intern::next_id;
use super::{BinOp, Expr, Kind, UnOp};
use crate::fx::FxMap as HashMap;
use crate::scalar::Scalar;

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

impl Expr {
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
        Expr::flatten(roots).order.into_iter().cloned().collect()
    }

    /// [`Expr::topo_order`] in dense form, with the stamp of this traversal: until the next
    /// traversal that visits a node, `node.pos(stamp)` is its index in the order, so that
    /// passes over the order can index vectors instead of hashing node ids. The nodes are
    /// borrowed from `roots` (no reference counting per node), and each node's operation and
    /// operand positions are in a dense array, so that later passes need not chase the nodes'
    /// pointers again.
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
    /// [`Expr::flatten`]), if that traversal visited it and no later one did.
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
}
