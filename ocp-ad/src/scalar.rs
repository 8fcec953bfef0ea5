//! The [`Scalar`] trait: numbers that models are written over.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A scalar field element with the elementary functions.
///
/// Implemented by `f64` (numbers), [`crate::Dual`] and [`crate::HyperDual`] (first and second
/// derivatives by forward mode) and [`crate::Expr`] (expression graphs), so a model written once
/// over `T: Scalar` yields values, derivatives or graphs.
///
/// Conventions shared by all implementations: `sign(0) = 0`; `min(a, b) = a` if `a < b` else `b`;
/// `max(a, b) = a` if `a > b` else `b`; `select(c, a, b) = a` if `c > 0` else `b`.
pub trait Scalar:
    Clone
    + Debug
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// The additive identity.
    fn zero() -> Self {
        Self::from(0.0)
    }
    /// The multiplicative identity.
    fn one() -> Self {
        Self::from(1.0)
    }
    /// Sine.
    fn sin(&self) -> Self;
    /// Cosine.
    fn cos(&self) -> Self;
    /// `(sin, cos)` together (one call where the implementation can share the work).
    fn sin_cos(&self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// Tangent.
    fn tan(&self) -> Self;
    /// Arc sine.
    fn asin(&self) -> Self;
    /// Arc cosine.
    fn acos(&self) -> Self;
    /// Arc tangent.
    fn atan(&self) -> Self;
    /// Hyperbolic sine.
    fn sinh(&self) -> Self;
    /// Hyperbolic cosine.
    fn cosh(&self) -> Self;
    /// Hyperbolic tangent.
    fn tanh(&self) -> Self;
    /// Exponential.
    fn exp(&self) -> Self;
    /// Natural logarithm.
    fn ln(&self) -> Self;
    /// Square root.
    fn sqrt(&self) -> Self;
    /// Absolute value.
    fn abs(&self) -> Self;
    /// Sign: -1, 0 or 1.
    fn sign(&self) -> Self;
    /// `self * self`.
    fn square(&self) -> Self {
        self.powi(2)
    }
    /// Integer power.
    fn powi(&self, n: i32) -> Self;
    /// Real power with a constant exponent.
    fn powf(&self, p: f64) -> Self;
    /// Real power `self^p`.
    fn pow(&self, p: &Self) -> Self;
    /// Four-quadrant arc tangent of `self / x` (`self` is y).
    fn atan2(&self, x: &Self) -> Self;
    /// Minimum.
    fn min(&self, other: &Self) -> Self;
    /// Maximum.
    fn max(&self, other: &Self) -> Self;
    /// `a` if `cond > 0`, else `b`.
    fn select(cond: &Self, a: &Self, b: &Self) -> Self;
    /// The value, if it is a number (f64, real part of duals, constant expressions).
    fn to_f64(&self) -> Option<f64>;
}

/// `sign` with `sign(0) = 0` and `sign(NaN) = NaN`.
pub(crate) fn sign_f64(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

pub(crate) fn min_f64(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

pub(crate) fn max_f64(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
    fn sin_cos(&self) -> (Self, Self) {
        f64::sin_cos(*self)
    }
    fn tan(&self) -> Self {
        f64::tan(*self)
    }
    fn asin(&self) -> Self {
        f64::asin(*self)
    }
    fn acos(&self) -> Self {
        f64::acos(*self)
    }
    fn atan(&self) -> Self {
        f64::atan(*self)
    }
    fn sinh(&self) -> Self {
        f64::sinh(*self)
    }
    fn cosh(&self) -> Self {
        f64::cosh(*self)
    }
    fn tanh(&self) -> Self {
        f64::tanh(*self)
    }
    fn exp(&self) -> Self {
        f64::exp(*self)
    }
    fn ln(&self) -> Self {
        f64::ln(*self)
    }
    fn sqrt(&self) -> Self {
        f64::sqrt(*self)
    }
    fn abs(&self) -> Self {
        f64::abs(*self)
    }
    fn sign(&self) -> Self {
        sign_f64(*self)
    }
    fn square(&self) -> Self {
        self * self
    }
    fn powi(&self, n: i32) -> Self {
        f64::powi(*self, n)
    }
    fn powf(&self, p: f64) -> Self {
        f64::powf(*self, p)
    }
    fn pow(&self, p: &Self) -> Self {
        f64::powf(*self, *p)
    }
    fn atan2(&self, x: &Self) -> Self {
        f64::atan2(*self, *x)
    }
    fn min(&self, other: &Self) -> Self {
        min_f64(*self, *other)
    }
    fn max(&self, other: &Self) -> Self {
        max_f64(*self, *other)
    }
    fn select(cond: &Self, a: &Self, b: &Self) -> Self {
        if *cond > 0.0 {
            *a
        } else {
            *b
        }
    }
    fn to_f64(&self) -> Option<f64> {
        Some(*self)
    }
}
