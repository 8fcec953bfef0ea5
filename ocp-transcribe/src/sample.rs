//! The dense sampler: the checked constraints (whole-interval path constraints, then the
//! finite bounds of the grid variables) along the interpolated solution at equally spaced
//! times. The verification reads its worst values, the refinement loop its local maxima.

use ocp_ad::{Expr, Function};
use ocp_core::{At, Model};

use crate::error::TranscribeError;
use crate::grid::Grid;
use crate::nlp::point_symbols;
use crate::solution::OcpSolution;

/// What is checked between the knots: the path constraints on the whole interval (compiled
/// together, values only) and the bounded grid variables.
pub(crate) struct Checks {
    /// The whole-interval path constraints, `None` if there are none.
    path: Option<Function>,
    /// Their indices in `model.path`.
    pub path_index: Vec<usize>,
    /// Grid indices of the variables with a finite bound.
    pub bounded: Vec<usize>,
}

/// One checked item: a path constraint or a variable's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Item {
    /// Path constraint (index into `model.path`).
    Path(usize),
    /// Bounds of a grid variable (index into `model.grid()`).
    Bound(usize),
}

impl Checks {
    /// Compiles the whole-interval path constraints of `model`.
    pub fn new(model: &Model) -> Result<Checks, TranscribeError> {
        let path_index: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == At::Path)
            .collect();
        let outs: Vec<Expr> = path_index
            .iter()
            .map(|&c| model.path[c].expr.clone())
            .collect();
        let path = if outs.is_empty() {
            None
        } else {
            Some(Function::new("path_check", &point_symbols(model), &outs)?)
        };
        let bounded = model
            .grid()
            .enumerate()
            .filter(|(_, v)| v.bounds.lo.is_finite() || v.bounds.hi.is_finite())
            .map(|(i, _)| i)
            .collect();
        Ok(Checks {
            path,
            path_index,
            bounded,
        })
    }

    /// The checked items in sampling order: path constraints, then bounds.
    pub fn items(&self) -> impl Iterator<Item = Item> + '_ {
        let path = self.path_index.iter().map(|&c| Item::Path(c));
        path.chain(self.bounded.iter().map(|&v| Item::Bound(v)))
    }
}

/// The checked items' violations at the dense samples.
pub(crate) struct DenseSamples {
    /// Normalised times of the samples, from 0 to 1.
    pub s: Vec<f64>,
    /// Their times.
    pub t: Vec<f64>,
    /// Per item of [`Checks::items`], its violation at each sample.
    pub violation: Vec<Vec<f64>>,
}

impl DenseSamples {
    /// Samples `sol` at `dense_factor` times per grid point (at least 3 samples).
    pub fn new(model: &Model, sol: &OcpSolution, checks: &Checks, dense_factor: usize) -> Self {
        let grid = sol.grid();
        let n = (dense_factor * sol.s.len()).max(3);
        let inputs = PointInputs::new(model, sol, &grid);
        let vars: Vec<&ocp_core::Variable> = model.grid().collect();
        let nc = checks.path_index.len();
        let mut violation = vec![vec![0.0; n]; nc + checks.bounded.len()];
        let s: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
        let t = uniform_times(sol.t0, sol.tf, n);
        for (k, &tk) in t.iter().enumerate() {
            let input = inputs.at(tk, None);
            if let Some(f) = &checks.path {
                let vals = f.eval(&input).unwrap_or_else(|_| vec![f64::NAN; nc]);
                for (i, &c) in checks.path_index.iter().enumerate() {
                    violation[i][k] = model.path[c].bounds.violation(vals[i]);
                }
            }
            for (b, &v) in checks.bounded.iter().enumerate() {
                violation[nc + b][k] = vars[v].bounds.violation(input[v]);
            }
        }
        DenseSamples { s, t, violation }
    }
}

/// `n >= 2` equally spaced times from `t0` to `tf`.
pub(crate) fn uniform_times(t0: f64, tf: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| t0 + (tf - t0) * k as f64 / (n - 1) as f64)
        .collect()
}

/// The knot-function inputs `[x, u, d, w, p, t, t0, tf, q]` at any time, from the interpolants
/// of a solution.
pub(crate) struct PointInputs<'a> {
    model: &'a Model,
    sol: &'a OcpSolution,
    grid: &'a Grid,
}

impl<'a> PointInputs<'a> {
    /// The inputs of `model` along `sol` (on its `grid`).
    pub fn new(model: &'a Model, sol: &'a OcpSolution, grid: &'a Grid) -> Self {
        PointInputs { model, sol, grid }
    }

    /// The inputs at time `t` (the states replaced by `state` when given, as in a
    /// re-simulation; the pseudo-states `w` are 0).
    pub fn at(&self, t: f64, state: Option<&[f64]>) -> Vec<f64> {
        let (model, sol) = (self.model, self.sol);
        let mut v = Vec::with_capacity(model.grid().count() + model.der_vars.len() + 3);
        for (i, var) in model.grid().enumerate() {
            match state {
                Some(x) if i < x.len() => v.push(x[i]),
                _ => v.push(sol.value_on(self.grid, &var.name, t).unwrap_or(f64::NAN)),
            }
        }
        v.extend(std::iter::repeat_n(0.0, model.der_vars.len()));
        v.extend(sol.parameters.iter().map(|p| p.1));
        v.extend([t, sol.t0, sol.tf]);
        v.extend(model.fixed_parameters.iter().map(|q| q.value));
        v
    }
}
