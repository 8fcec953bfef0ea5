//! Bounds `lo <= value <= hi` given as Rust ranges.

use std::ops::{RangeFrom, RangeFull, RangeInclusive, RangeToInclusive};

/// A closed interval `[lo, hi]`; infinite ends mean no bound.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bounds {
    /// Lower bound (`-inf` for none).
    pub lo: f64,
    /// Upper bound (`+inf` for none).
    pub hi: f64,
}

impl Bounds {
    /// No bound at all.
    pub const FREE: Bounds = Bounds {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// `[lo, hi]`.
    pub fn new(lo: f64, hi: f64) -> Self {
        Bounds { lo, hi }
    }

    /// The equality `value == v`.
    pub fn fixed(v: f64) -> Self {
        Bounds { lo: v, hi: v }
    }

    /// True when both ends are finite.
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// The intersection with `other`.
    pub fn intersect(&self, other: &Bounds) -> Bounds {
        Bounds {
            lo: self.lo.max(other.lo),
            hi: self.hi.min(other.hi),
        }
    }

    /// How far `v` lies outside the interval (0 inside).
    pub fn violation(&self, v: f64) -> f64 {
        if v.is_nan() {
            return f64::INFINITY;
        }
        (self.lo - v).max(v - self.hi).max(0.0)
    }

    /// `v` moved into the interval.
    pub fn clamp(&self, v: f64) -> f64 {
        if self.lo > self.hi {
            return v;
        }
        v.max(self.lo).min(self.hi)
    }

    /// A representative interior value: 0 if allowed, else the nearest finite end or midpoint.
    pub fn typical(&self) -> f64 {
        if self.is_finite() && (self.lo > 0.0 || self.hi < 0.0) {
            0.5 * (self.lo + self.hi)
        } else {
            self.clamp(0.0)
        }
    }
}

/// Anything that can be read as bounds: `a..=b`, `..=b`, `a..`, `..`, a single value (equality),
/// a pair `(a, b)`, or [`Bounds`]; with `f64` or `i32` ends.
pub trait IntoBounds {
    /// The bounds.
    fn into_bounds(self) -> Bounds;
}

impl IntoBounds for Bounds {
    fn into_bounds(self) -> Bounds {
        self
    }
}
impl IntoBounds for RangeInclusive<f64> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(*self.start(), *self.end())
    }
}
impl IntoBounds for RangeToInclusive<f64> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(f64::NEG_INFINITY, self.end)
    }
}
impl IntoBounds for RangeFrom<f64> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(self.start, f64::INFINITY)
    }
}
impl IntoBounds for RangeFull {
    fn into_bounds(self) -> Bounds {
        Bounds::FREE
    }
}
impl IntoBounds for f64 {
    fn into_bounds(self) -> Bounds {
        Bounds::fixed(self)
    }
}
/// Integer bounds, for readability: `-1..=1`, `..=2`, `0..`, `3`.
impl IntoBounds for RangeInclusive<i32> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(f64::from(*self.start()), f64::from(*self.end()))
    }
}
impl IntoBounds for RangeToInclusive<i32> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(f64::NEG_INFINITY, f64::from(self.end))
    }
}
impl IntoBounds for RangeFrom<i32> {
    fn into_bounds(self) -> Bounds {
        Bounds::new(f64::from(self.start), f64::INFINITY)
    }
}
impl IntoBounds for i32 {
    fn into_bounds(self) -> Bounds {
        Bounds::fixed(f64::from(self))
    }
}
impl IntoBounds for (f64, f64) {
    fn into_bounds(self) -> Bounds {
        Bounds::new(self.0, self.1)
    }
}
