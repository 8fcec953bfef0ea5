//! The scalar the robot code is generic over.
//!
//! This is `ocp_ad::Scalar` as fixed by the shared API contract. Until `ocp-ad` provides it, the
//! crate carries a local copy of exactly the contract's trait (implemented for `f64`), so the
//! kinematics and dynamics compile and are tested now; when `ocp-ad` lands, this module becomes
//! `pub use ocp_ad::Scalar;` with no change to the code that uses it.

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A number type: `f64`, dual numbers, or symbolic expressions (see the `ocp-ad` contract).
pub trait Scalar:
    Clone
    + std::fmt::Debug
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
    /// 0.
    fn zero() -> Self;
    /// 1.
    fn one() -> Self;
    /// sin.
    fn sin(&self) -> Self;
    /// cos.
    fn cos(&self) -> Self;
    /// tan.
    fn tan(&self) -> Self;
    /// asin.
    fn asin(&self) -> Self;
    /// acos.
    fn acos(&self) -> Self;
    /// atan.
    fn atan(&self) -> Self;
    /// sinh.
    fn sinh(&self) -> Self;
    /// cosh.
    fn cosh(&self) -> Self;
    /// tanh.
    fn tanh(&self) -> Self;
    /// exp.
    fn exp(&self) -> Self;
    /// Natural logarithm.
    fn ln(&self) -> Self;
    /// Square root.
    fn sqrt(&self) -> Self;
    /// Absolute value.
    fn abs(&self) -> Self;
    /// Sign (-1, 0, 1).
    fn sign(&self) -> Self;
    /// Square.
    fn square(&self) -> Self;
    /// Integer power.
    fn powi(&self, n: i32) -> Self;
    /// Real power.
    fn powf(&self, p: f64) -> Self;
    /// Power with a scalar exponent.
    fn pow(&self, p: &Self) -> Self;
    /// atan2(self, x).
    fn atan2(&self, x: &Self) -> Self;
    /// Minimum.
    fn min(&self, o: &Self) -> Self;
    /// Maximum.
    fn max(&self, o: &Self) -> Self;
    /// `cond > 0 ? a : b`.
    fn select(cond: &Self, a: &Self, b: &Self) -> Self;
    /// The value, if numeric.
    fn to_f64(&self) -> Option<f64>;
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
        if *self > 0.0 {
            1.0
        } else if *self < 0.0 {
            -1.0
        } else {
            0.0
        }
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
    fn min(&self, o: &Self) -> Self {
        f64::min(*self, *o)
    }
    fn max(&self, o: &Self) -> Self {
        f64::max(*self, *o)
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
