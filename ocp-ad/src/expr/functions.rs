//! The elementary functions as methods of [`Expr`], and [`Scalar`] for `Expr`.

use super::{BinOp, Expr, UnOp};
use crate::scalar::Scalar;

impl Expr {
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
