//! Operator overloading: `+ - * /` (and their assignments) with `Expr`, `&Expr` and `f64` on
//! either side, unary `-`, and `Sum` / `Product` over iterators.

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::{BinOp, Expr, UnOp};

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
