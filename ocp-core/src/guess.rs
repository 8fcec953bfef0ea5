//! Initial guesses of trajectories.

use serde::{Deserialize, Serialize};

use crate::error::GuessError;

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
    pub fn validate(&self) -> Result<(), GuessError> {
        match self {
            Guess::Constant(v) if !v.is_finite() => Err(GuessError::NotFinite),
            Guess::Linear(a, b) if !(a.is_finite() && b.is_finite()) => Err(GuessError::NotFinite),
            Guess::Via(p) => {
                let s: Vec<f64> = p.iter().map(|p| p.0).collect();
                let v: Vec<f64> = p.iter().map(|p| p.1).collect();
                check_samples(&s, &v)?;
                match s.iter().find(|s| !(0.0..=1.0).contains(*s)) {
                    Some(&s) => Err(GuessError::FractionOutside { s }),
                    None => Ok(()),
                }
            }
            Guess::Samples { t, v } => check_samples(t, v),
            _ => Ok(()),
        }
    }

    /// Piecewise linear through `values` at the absolute `times` (increasing), e.g. a column of
    /// an array of samples.
    pub fn samples(times: &[f64], values: &[f64]) -> Guess {
        Guess::Samples {
            t: times.to_vec(),
            v: values.to_vec(),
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

fn check_samples(x: &[f64], v: &[f64]) -> Result<(), GuessError> {
    if x.is_empty() || x.len() != v.len() {
        return Err(GuessError::Lengths {
            abscissae: x.len(),
            values: v.len(),
        });
    }
    if !v.iter().chain(x).all(|a| a.is_finite()) {
        return Err(GuessError::NotFinite);
    }
    if let Some(i) = x.windows(2).position(|w| w[1] < w[0]) {
        return Err(GuessError::Decreasing {
            index: i + 1,
            value: x[i + 1],
            previous: x[i],
        });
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
