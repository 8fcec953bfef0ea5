//! Verification of a solution: its constraints at the knots (the NLP's own rows and bounds),
//! on the dense samples between them, and a re-simulation of the dynamics under the
//! interpolated controls with [`ocp_core::ode::rk45`].

use ocp_ad::Function;
use ocp_core::ode::rk45;
use ocp_core::Model;
use ocp_nlp::NlpProblem;

use crate::error::TranscribeError;
use crate::nlp::{point_symbols, RowKind, TranscribedNlp};
use crate::options::SolverOptions;
use crate::sample::{Checks, DenseSamples, Item, PointInputs};
use crate::solution::{OcpSolution, Verification, Worst};

/// The compiled functions of the verification: the checked constraints and the dynamics.
pub(crate) struct Verifier {
    /// What the dense samples check.
    pub checks: Checks,
    dynamics: Option<Function>,
}

impl Verifier {
    /// Compiles the model's checked constraints and dynamics (values only).
    pub fn new(model: &Model) -> Result<Verifier, TranscribeError> {
        let dynamics = if model.dynamics.is_empty() {
            None
        } else {
            Some(Function::new(
                "dynamics_sim",
                &point_symbols(model),
                &model.dynamics,
            )?)
        };
        Ok(Verifier {
            checks: Checks::new(model)?,
            dynamics,
        })
    }

    /// The verification at the knots and on `samples` (no re-simulation: the rounds of the
    /// refinement loop need only this).
    pub fn check(
        &self,
        model: &Model,
        sol: &OcpSolution,
        nlp: &TranscribedNlp,
        x: &[f64],
        samples: &DenseSamples,
    ) -> Verification {
        let mut worst = Vec::new();
        let mut dense = 0.0f64;
        for (item, v) in self.checks.items().zip(&samples.violation) {
            let mut w = Worst {
                name: item_name(model, item).to_string(),
                violation: 0.0,
                t: sol.t0,
            };
            for (&vk, &t) in v.iter().zip(&samples.t) {
                if vk > w.violation {
                    w.violation = vk;
                    w.t = t;
                }
                dense = dense.max(vk);
            }
            worst.push(w);
        }
        Verification {
            max_violation_knots: knot_violation(sol, nlp, x),
            max_violation_dense: dense,
            samples: samples.t.len(),
            worst,
            ..Default::default()
        }
    }

    /// Max-norm and per-state defect at `tf` of an adaptive RK45 re-simulation under the
    /// interpolated controls.
    pub fn resimulate(&self, model: &Model, sol: &OcpSolution) -> (f64, Vec<f64>) {
        let ns = model.states.len();
        let Some(f) = self.dynamics.as_ref().filter(|_| ns > 0) else {
            return (0.0, Vec::new());
        };
        let grid = sol.grid();
        let inputs = PointInputs::new(model, sol, &grid);
        let x0: Vec<f64> = sol.states.iter().map(|s| s.values[0]).collect();
        let xf: Vec<f64> = sol
            .states
            .iter()
            .map(|s| *s.values.last().unwrap_or(&0.0))
            .collect();
        let rhs = |t: f64, x: &[f64], dx: &mut [f64]| match f.eval(&inputs.at(t, Some(x))) {
            Ok(v) => dx.copy_from_slice(&v),
            Err(_) => dx.fill(f64::NAN),
        };
        match rk45(rhs, sol.t0, sol.tf, &x0, 1e-10, 1e-10) {
            Some((x_end, _)) => {
                let d: Vec<f64> = x_end.iter().zip(&xf).map(|(a, b)| a - b).collect();
                (d.iter().fold(0.0f64, |m, v| m.max(v.abs())), d)
            }
            None => (f64::INFINITY, vec![f64::NAN; ns]),
        }
    }

    /// The worst ratio of a dense violation to its accepted level (see
    /// [`SolverOptions::bound_tolerance`]): at most 1 when everything is verified.
    pub fn excess(&self, model: &Model, ver: &Verification, opts: &SolverOptions) -> f64 {
        let mut worst = 0.0f64;
        for (item, w) in self.checks.items().zip(&ver.worst) {
            worst = worst.max(w.violation / allowance(model, opts, item));
        }
        // Anything not in the per-constraint list (e.g. NaN samples) counts at the absolute
        // level.
        if ver.max_violation_dense.is_nan() {
            return f64::INFINITY;
        }
        worst
    }
}

/// The name of a checked item.
fn item_name(model: &Model, item: Item) -> &str {
    match item {
        Item::Path(c) => &model.path[c].name,
        Item::Bound(v) => model.grid().nth(v).map_or("", |var| &var.name),
    }
}

/// Accepted dense violation of a checked item: a path constraint's entry of
/// [`SolverOptions::path_tolerances`], a bound's [`SolverOptions::bound_tolerance`] relative
/// to its scale, at least [`SolverOptions::tolerance`].
pub(crate) fn allowance(model: &Model, opts: &SolverOptions, item: Item) -> f64 {
    match item {
        Item::Path(c) => {
            let name = &model.path[c].name;
            opts.path_tolerances
                .iter()
                .find(|(prefix, _)| name.starts_with(prefix.as_str()))
                .map_or(opts.tolerance, |&(_, tol)| tol)
        }
        Item::Bound(v) => {
            let scale = model.grid().nth(v).map_or(0.0, |var| var.scale.abs());
            opts.tolerance.max(opts.bound_tolerance * scale)
        }
    }
}

/// The largest violation at the knots: the bounds of the NLP rows that are constraints in the
/// user's sense (at the solver's `g`), and the variable bounds (in physical units).
fn knot_violation(sol: &OcpSolution, nlp: &TranscribedNlp, x: &[f64]) -> f64 {
    let (n, m) = (nlp.n(), nlp.m());
    let mut g = vec![0.0; m];
    let (mut xl, mut xu, mut gl, mut gu) = (vec![0.0; n], vec![0.0; n], vec![0.0; m], vec![0.0; m]);
    nlp.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    if sol.nlp.g.len() == m {
        g.clone_from(&sol.nlp.g);
    }
    let mut knots = 0.0f64;
    for (r, kind) in nlp.rows.iter().enumerate() {
        if matches!(
            kind,
            RowKind::Path { .. }
                | RowKind::Boundary { .. }
                | RowKind::Point { .. }
                | RowKind::Check { .. }
                | RowKind::CheckBound { .. }
        ) {
            knots = knots.max((gl[r] - g[r]).max(g[r] - gu[r]).max(0.0));
        }
    }
    for c in 0..n {
        let v = x[c];
        knots = knots.max(((xl[c] - v).max(v - xu[c]).max(0.0)) * nlp.scale[c]);
    }
    knots
}
