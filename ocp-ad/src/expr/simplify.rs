//! Construction-time simplification: constant folding and the trivial identities, applied by
//! every constructor so that structurally zero derivatives vanish.

use super::intern::{intern, intern_binary};
use super::{BinOp, Expr, Kind, UnOp};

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
    /// `op(a)`, folded: constants, `--a = a`, `-(x - y) = y - x`, `abs(-a) = abs(a)`,
    /// `abs(abs(a)) = abs(a)`, `sign(sign(a)) = sign(a)`.
    pub(crate) fn unary(op: UnOp, a: &Expr) -> Expr {
        if op == UnOp::Neg {
            return Signed::from(a).negate().into_expr();
        }
        if let Some(c) = a.as_constant() {
            return Expr::constant(op.apply(&c));
        }
        match (op, a.kind()) {
            (UnOp::Abs, Kind::Unary(UnOp::Abs, _)) => return a.clone(),
            (UnOp::Abs, Kind::Unary(UnOp::Neg, x)) => return Expr::unary(UnOp::Abs, x),
            (UnOp::Sign, Kind::Unary(UnOp::Sign, _)) => return a.clone(),
            _ => {}
        }
        intern(Kind::Unary(op, a.clone()))
    }

    /// `a op b`, folded: constants and the identities of each operation (see [`Signed`] for
    /// `+ - *`; `a / 1`, `0 / b`, `a / a`, `a^0`, `a^1`, integer and half powers, `min(a, a)`).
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

    /// `a^n`, folded: `a^0 = 1`, `a^1 = a`, constants, `(x^m)^n = x^(m n)`.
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
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
