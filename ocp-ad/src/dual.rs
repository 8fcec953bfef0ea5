//! Dual numbers for forward-mode derivatives.
//!
//! [`Dual`] is `a + b ε` with `ε² = 0`: `f(a + b ε) = f(a) + f'(a) b ε`, so seeding `b = v`
//! gives the directional derivative `∇f · v`. [`HyperDual`] is `a + b ε₁ + c ε₂ + d ε₁ε₂` with
//! `ε₁² = ε₂² = 0`: `f(x + ε₁ u + ε₂ v)` has `ε₁ε₂` part `uᵀ ∇²f v`, exact (no truncation).

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::scalar::{sign_f64, Scalar};

/// A first-order dual number `re + du ε`, `ε² = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Dual {
    /// Value.
    pub re: f64,
    /// Derivative part.
    pub du: f64,
}

/// A hyper-dual number `re + e1 ε₁ + e2 ε₂ + e12 ε₁ε₂`, `ε₁² = ε₂² = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct HyperDual {
    /// Value.
    pub re: f64,
    /// First derivative along the first direction.
    pub e1: f64,
    /// First derivative along the second direction.
    pub e2: f64,
    /// Mixed second derivative.
    pub e12: f64,
}

impl Dual {
    /// `re + du ε`.
    pub fn new(re: f64, du: f64) -> Dual {
        Dual { re, du }
    }
    /// A variable: `re + ε`.
    pub fn var(re: f64) -> Dual {
        Dual { re, du: 1.0 }
    }
    /// `f(self)` given `f(re)` and `f'(re)`; the second derivative is unused.
    #[inline]
    fn chain(self, f: f64, df: f64, _d2f: f64) -> Dual {
        Dual {
            re: f,
            du: df * self.du,
        }
    }
    #[inline]
    fn mul_(self, o: Dual) -> Dual {
        Dual {
            re: self.re * o.re,
            du: self.du * o.re + self.re * o.du,
        }
    }
    #[inline]
    fn div_(self, o: Dual) -> Dual {
        let inv = 1.0 / o.re;
        let q = self.re * inv;
        Dual {
            re: q,
            du: (self.du - q * o.du) * inv,
        }
    }
    #[inline]
    fn add_(self, o: Dual) -> Dual {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
    #[inline]
    fn neg_(self) -> Dual {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
    fn is_real(&self) -> bool {
        self.du == 0.0
    }
}

impl HyperDual {
    /// `re + e1 ε₁ + e2 ε₂ + e12 ε₁ε₂`.
    pub fn new(re: f64, e1: f64, e2: f64, e12: f64) -> HyperDual {
        HyperDual { re, e1, e2, e12 }
    }
    /// A constant.
    pub fn constant(re: f64) -> HyperDual {
        HyperDual::new(re, 0.0, 0.0, 0.0)
    }
    #[inline]
    fn chain(self, f: f64, df: f64, d2f: f64) -> HyperDual {
        HyperDual {
            re: f,
            e1: df * self.e1,
            e2: df * self.e2,
            e12: df * self.e12 + d2f * self.e1 * self.e2,
        }
    }
    #[inline]
    fn mul_(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re * o.re,
            e1: self.e1 * o.re + self.re * o.e1,
            e2: self.e2 * o.re + self.re * o.e2,
            e12: self.e12 * o.re + self.e1 * o.e2 + self.e2 * o.e1 + self.re * o.e12,
        }
    }
    #[inline]
    fn div_(self, o: HyperDual) -> HyperDual {
        let x = o.re;
        self.mul_(o.chain(1.0 / x, -1.0 / (x * x), 2.0 / (x * x * x)))
    }
    #[inline]
    fn add_(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
    #[inline]
    fn neg_(self) -> HyperDual {
        HyperDual {
            re: -self.re,
            e1: -self.e1,
            e2: -self.e2,
            e12: -self.e12,
        }
    }
    fn is_real(&self) -> bool {
        self.e1 == 0.0 && self.e2 == 0.0 && self.e12 == 0.0
    }
}

macro_rules! dual_impl {
    ($T:ident) => {
        impl From<f64> for $T {
            fn from(v: f64) -> $T {
                $T {
                    re: v,
                    ..Default::default()
                }
            }
        }
        impl Add for $T {
            type Output = $T;
            fn add(self, o: $T) -> $T {
                self.add_(o)
            }
        }
        impl Sub for $T {
            type Output = $T;
            fn sub(self, o: $T) -> $T {
                self.add_(o.neg_())
            }
        }
        impl Mul for $T {
            type Output = $T;
            fn mul(self, o: $T) -> $T {
                self.mul_(o)
            }
        }
        impl Div for $T {
            type Output = $T;
            fn div(self, o: $T) -> $T {
                self.div_(o)
            }
        }
        impl Neg for $T {
            type Output = $T;
            fn neg(self) -> $T {
                self.neg_()
            }
        }
        impl Add<f64> for $T {
            type Output = $T;
            fn add(mut self, o: f64) -> $T {
                self.re += o;
                self
            }
        }
        impl Sub<f64> for $T {
            type Output = $T;
            fn sub(mut self, o: f64) -> $T {
                self.re -= o;
                self
            }
        }
        impl Mul<f64> for $T {
            type Output = $T;
            fn mul(self, o: f64) -> $T {
                self.chain(self.re * o, o, 0.0)
            }
        }
        impl Div<f64> for $T {
            type Output = $T;
            fn div(self, o: f64) -> $T {
                self.chain(self.re / o, 1.0 / o, 0.0)
            }
        }
        impl Add<$T> for f64 {
            type Output = $T;
            fn add(self, o: $T) -> $T {
                o + self
            }
        }
        impl Sub<$T> for f64 {
            type Output = $T;
            fn sub(self, o: $T) -> $T {
                (-o) + self
            }
        }
        impl Mul<$T> for f64 {
            type Output = $T;
            fn mul(self, o: $T) -> $T {
                o * self
            }
        }
        impl Div<$T> for f64 {
            type Output = $T;
            fn div(self, o: $T) -> $T {
                $T::from(self) / o
            }
        }
        impl AddAssign for $T {
            fn add_assign(&mut self, o: $T) {
                *self = *self + o;
            }
        }
        impl SubAssign for $T {
            fn sub_assign(&mut self, o: $T) {
                *self = *self - o;
            }
        }
        impl MulAssign for $T {
            fn mul_assign(&mut self, o: $T) {
                *self = *self * o;
            }
        }
        impl DivAssign for $T {
            fn div_assign(&mut self, o: $T) {
                *self = *self / o;
            }
        }
        impl AddAssign<f64> for $T {
            fn add_assign(&mut self, o: f64) {
                *self = *self + o;
            }
        }
        impl SubAssign<f64> for $T {
            fn sub_assign(&mut self, o: f64) {
                *self = *self - o;
            }
        }
        impl MulAssign<f64> for $T {
            fn mul_assign(&mut self, o: f64) {
                *self = *self * o;
            }
        }
        impl DivAssign<f64> for $T {
            fn div_assign(&mut self, o: f64) {
                *self = *self / o;
            }
        }

        impl Scalar for $T {
            fn sin(&self) -> Self {
                let (s, c) = self.re.sin_cos();
                self.chain(s, c, -s)
            }
            fn cos(&self) -> Self {
                let (s, c) = self.re.sin_cos();
                self.chain(c, -s, -c)
            }
            fn sin_cos(&self) -> (Self, Self) {
                let (s, c) = self.re.sin_cos();
                (self.chain(s, c, -s), self.chain(c, -s, -c))
            }
            fn tan(&self) -> Self {
                let t = self.re.tan();
                let d = 1.0 + t * t;
                self.chain(t, d, 2.0 * t * d)
            }
            fn asin(&self) -> Self {
                let x = self.re;
                let q = 1.0 - x * x;
                let d = 1.0 / q.sqrt();
                self.chain(x.asin(), d, x * d / q)
            }
            fn acos(&self) -> Self {
                let x = self.re;
                let q = 1.0 - x * x;
                let d = 1.0 / q.sqrt();
                self.chain(x.acos(), -d, -x * d / q)
            }
            fn atan(&self) -> Self {
                let x = self.re;
                let d = 1.0 / (1.0 + x * x);
                self.chain(x.atan(), d, -2.0 * x * d * d)
            }
            fn sinh(&self) -> Self {
                let (s, c) = (self.re.sinh(), self.re.cosh());
                self.chain(s, c, s)
            }
            fn cosh(&self) -> Self {
                let (s, c) = (self.re.sinh(), self.re.cosh());
                self.chain(c, s, c)
            }
            fn tanh(&self) -> Self {
                let t = self.re.tanh();
                let d = 1.0 - t * t;
                self.chain(t, d, -2.0 * t * d)
            }
            fn exp(&self) -> Self {
                let e = self.re.exp();
                self.chain(e, e, e)
            }
            fn ln(&self) -> Self {
                let x = self.re;
                self.chain(x.ln(), 1.0 / x, -1.0 / (x * x))
            }
            fn sqrt(&self) -> Self {
                let s = self.re.sqrt();
                self.chain(s, 0.5 / s, -0.25 / (s * self.re))
            }
            fn abs(&self) -> Self {
                self.chain(self.re.abs(), sign_f64(self.re), 0.0)
            }
            fn sign(&self) -> Self {
                self.chain(sign_f64(self.re), 0.0, 0.0)
            }
            fn square(&self) -> Self {
                *self * *self
            }
            fn powi(&self, n: i32) -> Self {
                let x = self.re;
                let nf = f64::from(n);
                match n {
                    0 => $T::from(1.0),
                    1 => *self,
                    _ => {
                        // x^(n-1), x^(n-2) in f64 arithmetic if n - 2 would overflow.
                        let (p1, p2) = match n.checked_sub(2) {
                            Some(m) => (x.powi(m + 1), x.powi(m)),
                            None => (x.powf(nf - 1.0), x.powf(nf - 2.0)),
                        };
                        self.chain(x.powi(n), nf * p1, nf * (nf - 1.0) * p2)
                    }
                }
            }
            fn powf(&self, p: f64) -> Self {
                let x = self.re;
                if p == 0.0 {
                    return $T::from(1.0);
                }
                if p == 1.0 {
                    return *self;
                }
                self.chain(
                    x.powf(p),
                    p * x.powf(p - 1.0),
                    p * (p - 1.0) * x.powf(p - 2.0),
                )
            }
            fn pow(&self, p: &Self) -> Self {
                if p.is_real() {
                    self.powf(p.re)
                } else {
                    (*p * self.ln()).exp()
                }
            }
            fn atan2(&self, x: &Self) -> Self {
                // Locally atan2(y, x) = atan2(y0, x0) + atan((y x0 - x y0) / (x x0 + y y0)):
                // same value and exact derivatives of every order, without quadrant logic.
                let (y0, x0) = (self.re, x.re);
                let t = (*self * x0 - *x * y0) / (*x * x0 + *self * y0);
                let mut r = t.atan();
                r.re = y0.atan2(x0);
                r
            }
            fn min(&self, o: &Self) -> Self {
                if self.re < o.re {
                    *self
                } else {
                    *o
                }
            }
            fn max(&self, o: &Self) -> Self {
                if self.re > o.re {
                    *self
                } else {
                    *o
                }
            }
            fn select(cond: &Self, a: &Self, b: &Self) -> Self {
                if cond.re > 0.0 {
                    *a
                } else {
                    *b
                }
            }
            fn to_f64(&self) -> Option<f64> {
                Some(self.re)
            }
        }
    };
}

dual_impl!(Dual);
dual_impl!(HyperDual);
