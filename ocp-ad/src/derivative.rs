//! Symbolic derivatives by source transformation on the DAG.
//!
//! Reverse mode: seed the adjoint of each output, visit nodes in reverse topological order and
//! push `adj(parent) * ∂parent/∂child` to each child that depends on a differentiation variable.
//! Each node is visited once per sweep, so a sweep is linear in the size of the DAG whatever
//! the sharing. Forward mode ([`jvp`]) is the mirror image. The local partials are themselves
//! expressions built with the folding constructors, so derivatives of any order follow and
//! structural zeros vanish.

use crate::fx::FxMap as HashMap;

use crate::expr::{BinOp, Kind, Signed, Topo, UnOp};
use crate::Expr;
use crate::Sparsity;

/// A sparse matrix of expressions as triplets `(row, col, value)` in column-major order; only
/// structural nonzeros are stored.
#[derive(Clone, Debug)]
pub struct SparseExpr {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// `(row, col, value)`, sorted by column then row.
    pub entries: Vec<(usize, usize, Expr)>,
}

impl SparseExpr {
    /// The pattern (row and column of each entry).
    pub fn pattern(&self) -> Sparsity {
        Sparsity {
            nrows: self.nrows,
            ncols: self.ncols,
            rows: self.entries.iter().map(|e| e.0).collect(),
            cols: self.entries.iter().map(|e| e.1).collect(),
        }
    }
    /// The values in pattern order.
    pub fn values(&self) -> Vec<Expr> {
        self.entries.iter().map(|e| e.2.clone()).collect()
    }
    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.entries.len()
    }
    /// Entry `(row, col)`: the stored value, or the constant 0.
    pub fn get(&self, row: usize, col: usize) -> Expr {
        self.entries
            .iter()
            .find(|e| e.0 == row && e.1 == col)
            .map(|e| e.2.clone())
            .unwrap_or_else(|| Expr::constant(0.0))
    }
    /// Dense row-major copy.
    pub fn to_dense(&self) -> Vec<Vec<Expr>> {
        let mut d = vec![vec![Expr::constant(0.0); self.ncols]; self.nrows];
        for (r, c, v) in &self.entries {
            d[*r][*c] = v.clone();
        }
        d
    }
}

/// The local partials of one node, `(position of the operand, ∂e/∂operand)`: at most two (no
/// operation has more differentiable operands), kept inline, since a sweep computes them for
/// every node it visits.
#[derive(Default)]
struct Partials {
    items: [Option<(usize, Signed)>; 2],
}

impl Partials {
    fn of(child: usize, d: impl Into<Signed>) -> Partials {
        Partials {
            items: [Some((child, d.into())), None],
        }
    }
    fn push(&mut self, (child, d): (usize, impl Into<Signed>)) {
        let slot = if self.items[0].is_none() { 0 } else { 1 };
        self.items[slot] = Some((child, d.into()));
    }
}

impl IntoIterator for Partials {
    type Item = (usize, Signed);
    type IntoIter = std::iter::Flatten<std::array::IntoIter<Option<(usize, Signed)>, 2>>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.into_iter().flatten()
    }
}

/// Local partial derivatives `∂e/∂child` of one node, for the children where `need` holds
/// (children may repeat, e.g. `a * a`). Skipping the others avoids building expressions that
/// would be thrown away. `args` are the positions of the operands in the traversal (the
/// node's [`Flat::args`](crate::expr::Flat::args)); `need` and the result speak of positions. Negated partials are
/// left pending ([`Signed`]), for the sweep's products and sums to absorb.
fn partials(e: &Expr, args: [u32; 3], need: impl Fn(usize) -> bool) -> Partials {
    let [pa, pb, pc] = args.map(|a| a as usize);
    let one = || Expr::constant(1.0);
    let zero = || Expr::constant(0.0);
    match e.kind() {
        Kind::Unary(op, a) if need(pa) => match unary_partial(*op, a, e) {
            Some(d) => Partials::of(pa, d),
            None => Partials::default(),
        },
        // Constants and symbols have no operands; a unary node's operand may be unneeded.
        Kind::Const(_) | Kind::Symbol(_) | Kind::Dead | Kind::Unary(..) => Partials::default(),
        Kind::Powi(a, n) => {
            if !need(pa) {
                return Partials::default();
            }
            let nf = f64::from(*n);
            let d = match n.checked_sub(1) {
                Some(m) => nf * a.powi(m),
                None => nf * a.powf(nf - 1.0), // n = i32::MIN
            };
            Partials::of(pa, d)
        }
        Kind::Binary(op, a, b) => {
            let (na, nb) = (need(pa), need(pb));
            let mut v = Partials::default();
            match op {
                BinOp::Add | BinOp::Sub => {
                    if na {
                        v.push((pa, one()));
                    }
                    if nb {
                        let s = if *op == BinOp::Add { 1.0 } else { -1.0 };
                        v.push((pb, Expr::constant(s)));
                    }
                }
                BinOp::Mul => {
                    if na {
                        v.push((pa, b.clone()));
                    }
                    if nb {
                        v.push((pb, a.clone()));
                    }
                }
                BinOp::Div => {
                    if na {
                        v.push((pa, 1.0 / b));
                    }
                    if nb {
                        v.push((pb, Signed::from(e / b).negate()));
                    }
                }
                BinOp::Pow => {
                    if na {
                        v.push((pa, b * a.pow(&(b - 1.0))));
                    }
                    if nb && b.as_constant().is_none() {
                        v.push((pb, e * a.ln()));
                    }
                }
                BinOp::Atan2 => {
                    // e = atan2(a = y, b = x)
                    if na || nb {
                        let r2 = a.square() + b.square();
                        if na {
                            v.push((pa, b / &r2));
                        }
                        if nb {
                            v.push((pb, Signed::from(a / &r2).negate()));
                        }
                    }
                }
                BinOp::Min | BinOp::Max => {
                    // min: a if a < b, i.e. b - a > 0; max: a if a - b > 0.
                    if na || nb {
                        let c = if *op == BinOp::Min { b - a } else { a - b };
                        if na {
                            v.push((pa, Expr::select(&c, &one(), &zero())));
                        }
                        if nb {
                            v.push((pb, Expr::select(&c, &zero(), &one())));
                        }
                    }
                }
            }
            v
        }
        Kind::Select(c, _, _) => {
            // Operands (c, a, b) at (pa, pb, pc); the condition is not differentiated.
            let mut v = Partials::default();
            if need(pb) {
                v.push((pb, Expr::select(c, &one(), &zero())));
            }
            if need(pc) {
                v.push((pc, Expr::select(c, &zero(), &one())));
            }
            v
        }
    }
}

/// `d op(a) / da` for `e = op(a)` (`None` where it is zero: `sign`), written with `e` where
/// that shares work (`tan`, `tanh`, `exp`, `sqrt`).
fn unary_partial(op: UnOp, a: &Expr, e: &Expr) -> Option<Signed> {
    let d = match op {
        UnOp::Neg => Expr::constant(-1.0),
        UnOp::Sin => a.cos(),
        UnOp::Cos => return Some(Signed::from(a.sin()).negate()),
        UnOp::Tan => 1.0 + e.square(),
        UnOp::Asin => 1.0 / (1.0 - a.square()).sqrt(),
        UnOp::Acos => -1.0 / (1.0 - a.square()).sqrt(),
        UnOp::Atan => 1.0 / (1.0 + a.square()),
        UnOp::Sinh => a.cosh(),
        UnOp::Cosh => a.sinh(),
        UnOp::Tanh => 1.0 - e.square(),
        UnOp::Exp => e.clone(),
        UnOp::Ln => 1.0 / a,
        UnOp::Sqrt => 0.5 / e,
        UnOp::Abs => a.sign(),
        UnOp::Sign => return None,
    };
    Some(Signed::from(d))
}

/// Which nodes of the traversal `t` depend on some node of `wrt`, indexed by position.
fn active_set(t: &Topo<'_>, wrt: &[Expr]) -> Vec<bool> {
    let mut active = vec![false; t.order.len()];
    for x in wrt {
        if let Some(k) = x.pos(t.stamp) {
            active[k] = true;
        }
    }
    for (k, f) in t.flat.iter().enumerate() {
        if !active[k] && f.children().any(|c| active[c]) {
            active[k] = true;
        }
    }
    active
}

/// One reverse sweep over the traversal `t`, seeded with `(node, adjoint)` pairs; returns
/// the adjoints by position.
fn reverse_sweep(t: &Topo<'_>, seeds: &[(Expr, Expr)], active: &[bool]) -> Vec<Option<Signed>> {
    let mut adj: Vec<Option<Signed>> = vec![None; t.order.len()];
    for (node, s) in seeds {
        if let Some(k) = node.pos(t.stamp) {
            if active[k] {
                accumulate(&mut adj[k], Signed::from(s));
            }
        }
    }
    for k in (0..t.order.len()).rev() {
        propagate_adjoint(t, k, &mut adj, |c| active[c]);
    }
    adj
}

/// `adj[c] += adj[k] ∂k/∂c` for the operands `c` of node `k` where `active(c)`.
fn propagate_adjoint(
    t: &Topo<'_>,
    k: usize,
    adj: &mut [Option<Signed>],
    active: impl Fn(usize) -> bool,
) {
    let Some(a) = adj[k].take() else {
        return;
    };
    if !a.is_zero() {
        for (c, p) in partials(t.order[k], t.flat[k].args, active) {
            accumulate(&mut adj[c], a.clone().mul(p));
        }
    }
    adj[k] = Some(a);
}

/// `Σ_c ∂k/∂c tan[c]` over the operands `c` of node `k` that have a tangent.
fn tangent(t: &Topo<'_>, k: usize, tan: &[Option<Signed>]) -> Signed {
    let mut d = Signed::from(Expr::constant(0.0));
    for (c, p) in partials(t.order[k], t.flat[k].args, |c| tan[c].is_some()) {
        if let Some(tc) = &tan[c] {
            d = d.add(p.mul(tc.clone()));
        }
    }
    d
}

/// `slot += v` (an absent slot is zero).
fn accumulate(slot: &mut Option<Signed>, v: Signed) {
    if v.is_zero() {
        return;
    }
    *slot = Some(match slot.take() {
        Some(x) => x.add(v),
        None => v,
    });
}

/// `wᵀ ∂y/∂x`: the vector-Jacobian product (one reverse sweep). Missing weights count as zero.
pub fn vjp(outputs: &[Expr], wrt: &[Expr], w: &[Expr]) -> Vec<Expr> {
    let t = Expr::flatten(outputs);
    let active = active_set(&t, wrt);
    let seeds: Vec<(Expr, Expr)> = outputs.iter().cloned().zip(w.iter().cloned()).collect();
    let adj = reverse_sweep(&t, &seeds, &active);
    wrt.iter()
        .map(|x| {
            x.pos(t.stamp)
                .and_then(|k| adj[k].clone())
                .map_or_else(|| Expr::constant(0.0), Signed::into_expr)
        })
        .collect()
}

/// `∂y/∂x v`: the Jacobian-vector product (one forward sweep). Missing tangents count as zero.
pub fn jvp(outputs: &[Expr], wrt: &[Expr], v: &[Expr]) -> Vec<Expr> {
    let t = Expr::flatten(outputs);
    let active = active_set(&t, wrt);
    let mut tan: Vec<Option<Signed>> = vec![None; t.order.len()];
    for (x, vx) in wrt.iter().zip(v) {
        if let Some(k) = x.pos(t.stamp) {
            tan[k] = Some(match tan[k].take() {
                Some(t) => t.add(Signed::from(vx)),
                None => Signed::from(vx),
            });
        }
    }
    for k in 0..t.order.len() {
        if active[k] && tan[k].is_none() {
            tan[k] = Some(tangent(&t, k, &tan));
        }
    }
    outputs
        .iter()
        .map(|y| {
            tan[y.ix(t.stamp)]
                .clone()
                .map_or_else(|| Expr::constant(0.0), Signed::into_expr)
        })
        .collect()
}

/// `∇f` with respect to `wrt` (one reverse sweep, linear in the size of the DAG of `f`).
pub fn gradient(f: &Expr, wrt: &[Expr]) -> Vec<Expr> {
    vjp(std::slice::from_ref(f), wrt, &[Expr::constant(1.0)])
}

/// Rows of `∂y/∂x`, one reverse sweep per output; with `lower`, only the entries `col <= row`
/// (the lower triangle of a Hessian when `outputs` is a gradient).
///
/// One topological order of all outputs; `first[k]`, the smallest column node `k` depends on,
/// restricts the sweep of row `i` to the nodes that depend on some wanted column (`first <=
/// i` for `lower`), with the other subgraphs pruned. Every parent of such a node is such a
/// node, and pruning keeps the relative order of the others, so the adjoints are the same
/// expressions as in a full sweep; only work that cannot reach a wanted column is skipped.
fn jacobian_rows(outputs: &[Expr], wrt: &[Expr], lower: bool) -> SparseExpr {
    let mut entries = Vec::new();
    let t = Expr::flatten(outputs);
    let n = t.order.len();
    let cols = Columns::of(&t, wrt);
    // Buffers reused across rows (positions in `order`).
    let mut adj: Vec<Option<Signed>> = vec![None; n];
    let mut sub_dag = PostOrder::new(n);
    let mut row_order: Vec<usize> = Vec::new();
    for (i, y) in outputs.iter().enumerate() {
        let limit = if lower { i } else { usize::MAX - 1 };
        let active = |k: usize| cols.first[k] <= limit;
        let ky = y.ix(t.stamp);
        if !active(ky) {
            continue;
        }
        // The row's sub-DAG in post-order (as `Expr::topo_order` of `y`), inactive parts pruned.
        sub_dag.below(&t, ky, active, &mut row_order);
        adj[ky] = Some(Signed::from(Expr::constant(1.0)));
        for &k in row_order.iter().rev() {
            propagate_adjoint(&t, k, &mut adj, active);
        }
        for &k in &row_order {
            let Some(d) = adj[k].take() else {
                continue;
            };
            if d.is_zero() || !cols.is_col[k] {
                continue;
            }
            if let Some(js) = cols.of_node.get(&k) {
                let d = d.into_expr();
                for &j in js.iter().filter(|&&j| j <= limit) {
                    entries.push((i, j, d.clone()));
                }
            }
        }
    }
    entries.sort_by_key(|e| (e.1, e.0));
    SparseExpr {
        nrows: outputs.len(),
        ncols: wrt.len(),
        entries,
    }
}

/// Where the differentiation variables are in a traversal.
struct Columns {
    /// The smallest column each node depends on (`usize::MAX` for none), by position.
    first: Vec<usize>,
    /// The columns of each variable's position (a variable may be given twice).
    of_node: HashMap<usize, Vec<usize>>,
    /// Whether the node at a position is a variable.
    is_col: Vec<bool>,
}

impl Columns {
    fn of(t: &Topo<'_>, wrt: &[Expr]) -> Columns {
        let n = t.order.len();
        let mut first = vec![usize::MAX; n];
        let mut of_node: HashMap<usize, Vec<usize>> = HashMap::default();
        let mut is_col = vec![false; n];
        for (j, x) in wrt.iter().enumerate() {
            if let Some(k) = x.pos(t.stamp) {
                first[k] = first[k].min(j);
                of_node.entry(k).or_default().push(j);
                is_col[k] = true;
            }
        }
        for (k, f) in t.flat.iter().enumerate() {
            for c in f.children() {
                first[k] = first[k].min(first[c]);
            }
        }
        Columns {
            first,
            of_node,
            is_col,
        }
    }
}

/// Depth-first post-orders of sub-DAGs of one traversal, with buffers reused across calls.
struct PostOrder {
    /// The call that last visited each position.
    seen: Vec<usize>,
    stack: Vec<(usize, bool)>,
    calls: usize,
}

impl PostOrder {
    fn new(n: usize) -> PostOrder {
        PostOrder {
            seen: vec![usize::MAX; n],
            stack: Vec::new(),
            calls: 0,
        }
    }

    /// Fills `out` with `root` and the nodes below it along paths where `keep` holds,
    /// children before parents.
    fn below(
        &mut self,
        t: &Topo<'_>,
        root: usize,
        keep: impl Fn(usize) -> bool,
        out: &mut Vec<usize>,
    ) {
        let call = self.calls;
        self.calls += 1;
        out.clear();
        self.stack.push((root, false));
        while let Some((k, expanded)) = self.stack.pop() {
            if expanded {
                out.push(k);
                continue;
            }
            if self.seen[k] == call {
                continue;
            }
            self.seen[k] = call;
            self.stack.push((k, true));
            for c in t.flat[k].children().rev() {
                if keep(c) && self.seen[c] != call {
                    self.stack.push((c, false));
                }
            }
        }
    }
}

/// The Jacobian `∂y/∂x` with exact structural sparsity (column-major triplets).
///
/// Reverse mode (one sweep per row) when there are at least as many columns as rows, forward
/// mode (one sweep per column) otherwise; both give the same structural pattern.
pub fn jacobian(outputs: &[Expr], wrt: &[Expr]) -> SparseExpr {
    if wrt.len() < outputs.len() {
        jacobian_forward(outputs, wrt)
    } else {
        jacobian_rows(outputs, wrt, false)
    }
}

/// Columns of `∂y/∂x`, one forward sweep per variable over the nodes that depend on it (its
/// forward cone, found through parent links, so the cost is the size of the cone).
fn jacobian_forward(outputs: &[Expr], wrt: &[Expr]) -> SparseExpr {
    let t = Expr::flatten(outputs);
    let order = &t.order;
    let mut parents: Vec<Vec<usize>> = vec![Vec::new(); order.len()];
    for (k, f) in t.flat.iter().enumerate() {
        for pc in f.children() {
            if parents[pc].last() != Some(&k) {
                parents[pc].push(k);
            }
        }
    }
    let mut rows_of: Vec<Vec<usize>> = vec![Vec::new(); order.len()];
    for (i, y) in outputs.iter().enumerate() {
        rows_of[y.ix(t.stamp)].push(i);
    }
    let mut entries = Vec::new();
    let mut in_cone = vec![false; order.len()];
    let mut tan: Vec<Option<Signed>> = vec![None; order.len()];
    for (j, x) in wrt.iter().enumerate() {
        let Some(start) = x.pos(t.stamp) else {
            continue;
        };
        let mut cone = vec![start];
        in_cone[start] = true;
        let mut k = 0;
        while k < cone.len() {
            for &p in &parents[cone[k]] {
                if !in_cone[p] {
                    in_cone[p] = true;
                    cone.push(p);
                }
            }
            k += 1;
        }
        cone.sort_unstable();
        tan[start] = Some(Signed::from(Expr::constant(1.0)));
        for &k in &cone {
            in_cone[k] = false;
            if k != start {
                let d = tangent(&t, k, &tan);
                if !d.is_zero() {
                    tan[k] = Some(d);
                }
            }
            if let (Some(t), false) = (&tan[k], rows_of[k].is_empty()) {
                let t = t.clone().into_expr();
                for &i in &rows_of[k] {
                    entries.push((i, j, t.clone()));
                }
            }
        }
        // Reset this column's tangents (only the cone was touched).
        for &k in &cone {
            tan[k] = None;
        }
    }
    entries.sort_by_key(|e| (e.1, e.0));
    SparseExpr {
        nrows: outputs.len(),
        ncols: wrt.len(),
        entries,
    }
}

/// The lower triangle (`row >= col`) of the Hessian `∇²f`: the Jacobian of the gradient graph.
pub fn hessian(f: &Expr, wrt: &[Expr]) -> SparseExpr {
    let g = gradient(f, wrt);
    jacobian_rows(&g, wrt, true)
}

/// Replace the nodes `from[i]` (usually symbols) by `to[i]` in `exprs`, rebuilding the graph
/// with the folding constructors (so `x * y` with `y -> 0` becomes `0`). Sharing is kept: each
/// node is rebuilt once. Errors if `from` and `to` differ in length.
pub fn substitute(exprs: &[Expr], from: &[Expr], to: &[Expr]) -> Result<Vec<Expr>, crate::AdError> {
    if from.len() != to.len() {
        return Err(crate::AdError::DimensionMismatch {
            op: "substitute",
            lhs: (from.len(), 1),
            rhs: (to.len(), 1),
        });
    }
    let mut new: HashMap<u64, Expr> = HashMap::default();
    for (f, t) in from.iter().zip(to) {
        new.insert(f.id(), t.clone());
    }
    for e in Expr::topo_order(exprs) {
        if new.contains_key(&e.id()) {
            continue;
        }
        let m = |c: &Expr| new.get(&c.id()).cloned().unwrap_or_else(|| c.clone());
        let changed = e.children().any(|c| new.contains_key(&c.id()));
        if !changed {
            continue;
        }
        let r = match e.kind() {
            Kind::Unary(op, a) => Expr::unary(*op, &m(a)),
            Kind::Binary(op, a, b) => Expr::binary(*op, &m(a), &m(b)),
            Kind::Powi(a, n) => m(a).powi(*n),
            Kind::Select(c, a, b) => Expr::select(&m(c), &m(a), &m(b)),
            Kind::Const(_) | Kind::Symbol(_) | Kind::Dead => continue,
        };
        new.insert(e.id(), r);
    }
    Ok(exprs
        .iter()
        .map(|e| new.get(&e.id()).cloned().unwrap_or_else(|| e.clone()))
        .collect())
}
