//! Initial guesses of trajectories.

use serde::{Deserialize, Serialize};

/// The initial guess of one variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Guess {
    /// The same value everywhere.
    Constant(f64),
    /// Linear from the first value at `t0` to the second at `tf`.
    Linear(f64, f64),
    /// Piecewise linear through via points `(s, value)` with `s` the fraction of the horizon
    /// in `[0, 1]` (so that the guess follows a free final time), held constant outside.
    Via(Vec<(f64, f64)>),
    /// Piecewise linear through samples at absolute times, e.g. a previous solution.
    Samples {
        /// Increasing times.
        t: Vec<f64>,
        /// Values at those times.
        v: Vec<f64>,
    },
}

impl Guess {
    /// Checks the data: finite numbers, increasing abscissae, matching lengths.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        match self {
            Guess::Constant(v) if !v.is_finite() => Err("not a finite number".into()),
            Guess::Linear(a, b) if !(a.is_finite() && b.is_finite()) => {
                Err("not a finite number".into())
            }
            Guess::Via(p) => {
                let s: Vec<f64> = p.iter().map(|p| p.0).collect();
                let v: Vec<f64> = p.iter().map(|p| p.1).collect();
                check_samples(&s, &v)
            }
            Guess::Samples { t, v } => {
                if !finite(t) {
                    return Err("not a finite number".into());
                }
                check_samples(t, v)
            }
            _ => Ok(()),
        }
    }

    /// The value at normalised time `s` in `[0, 1]` and absolute time `t`.
    pub fn value(&self, s: f64, t: f64) -> f64 {
        match self {
            Guess::Constant(v) => *v,
            Guess::Linear(a, b) => a + (b - a) * s,
            Guess::Via(p) => {
                let xs: Vec<f64> = p.iter().map(|p| p.0).collect();
                let vs: Vec<f64> = p.iter().map(|p| p.1).collect();
                linear_interp(&xs, &vs, s)
            }
            Guess::Samples { t: ts, v } => linear_interp(ts, v, t),
        }
    }
}

fn check_samples(x: &[f64], v: &[f64]) -> Result<(), String> {
    if x.is_empty() || x.len() != v.len() {
        return Err("needs as many values as abscissae, at least one".into());
    }
    if !v.iter().chain(x).all(|a| a.is_finite()) {
        return Err("not a finite number".into());
    }
    if x.windows(2).any(|w| w[1] < w[0]) {
        return Err("abscissae must be non-decreasing".into());
    }
    Ok(())
}

/// Piecewise linear interpolation, constant outside `[x_0, x_last]`.
pub fn linear_interp(x: &[f64], v: &[f64], at: f64) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    if at <= x[0] {
        return v[0];
    }
    let n = x.len();
    if at >= x[n - 1] {
        return v[n - 1];
    }
    let k = x.partition_point(|&xi| xi <= at).clamp(1, n - 1);
    let (x0, x1) = (x[k - 1], x[k]);
    if x1 == x0 {
        return v[k];
    }
    v[k - 1] + (v[k] - v[k - 1]) * (at - x0) / (x1 - x0)
}
