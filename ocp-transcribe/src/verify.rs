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

/// What a re-simulation found ([`Verifier::resimulate`]).
#[derive(Debug, Clone, Default)]
pub(crate) struct Resimulation {
    /// Max-norm state defect at `tf` (absolute).
    pub defect_tf: f64,
    /// Per state, `x_sim(tf) - x(tf)`.
    pub per_state: Vec<f64>,
    /// Largest relative defect over the grid points.
    pub max_relative: f64,
    /// Largest relative violation of the states' final bounds by `x_sim(tf)`.
    pub final_violation: f64,
    /// Per grid point, the largest relative defect of its states.
    pub point_error: Vec<f64>,
}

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

    /// An adaptive RK45 re-simulation of the dynamics under the interpolated controls from
    /// the initial state, restarted at every grid point (so a control that jumps at a mesh
    /// boundary is integrated piece by piece) with relative and absolute tolerance `tol`.
    pub fn resimulate(&self, model: &Model, sol: &OcpSolution, tol: f64) -> Resimulation {
        self.resimulate_from(model, sol, tol, &[0])
    }

    /// [`Verifier::resimulate`] restarted from the solution's states at the grid points
    /// `restarts` (ascending, starting with 0): with the starts of the mesh intervals, each
    /// interval's own (local) error.
    pub fn resimulate_from(
        &self,
        model: &Model,
        sol: &OcpSolution,
        tol: f64,
        restarts: &[usize],
    ) -> Resimulation {
        let ns = model.states.len();
        let n = sol.s.len();
        let Some(f) = self.dynamics.as_ref().filter(|_| ns > 0 && n >= 2) else {
            return Resimulation::default();
        };
        let grid = sol.grid();
        let inputs = PointInputs::new(model, sol, &grid);
        let knot = |j: usize| -> Vec<f64> { sol.states.iter().map(|s| s.values[j]).collect() };
        let mut x = knot(0);
        let mut point_error = vec![0.0; n];
        for j in 1..n {
            if restarts.contains(&(j - 1)) {
                x = knot(j - 1);
            }
            let (ta, tb) = (sol.times[j - 1], sol.times[j]);
            // The controls of the interval [ta, tb): sampled just inside it, so that a jump at
            // tb belongs to the next interval.
            let inside = |t: f64| t.min(tb - 1e-12 * (tb - ta)).max(ta);
            let rhs = |t: f64, xs: &[f64], dx: &mut [f64]| {
                let i = inputs.at(inside(t), Some(xs));
                match f.eval(&i) {
                    Ok(v) => dx.copy_from_slice(&v),
                    Err(_) => dx.fill(f64::NAN),
                }
            };
            match rk45(rhs, ta, tb, &x, tol, tol) {
                Some((xe, _)) if xe.iter().all(|v| v.is_finite()) => x = xe,
                _ => {
                    return Resimulation {
                        defect_tf: f64::INFINITY,
                        per_state: vec![f64::NAN; ns],
                        max_relative: f64::INFINITY,
                        final_violation: f64::INFINITY,
                        point_error: vec![f64::INFINITY; n],
                    }
                }
            }
            let xj = knot(j);
            point_error[j] = x
                .iter()
                .zip(&xj)
                .map(|(a, b)| (a - b).abs() / (1.0 + b.abs()))
                .fold(0.0, f64::max);
        }
        let xf = knot(n - 1);
        let per_state: Vec<f64> = x.iter().zip(&xf).map(|(a, b)| a - b).collect();
        let final_violation = model
            .states
            .iter()
            .zip(&x)
            .map(|(var, &v)| var.final_.violation(v) / (1.0 + v.abs()))
            .fold(0.0, f64::max);
        Resimulation {
            defect_tf: per_state.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            per_state,
            max_relative: point_error.iter().copied().fold(0.0, f64::max),
            final_violation,
            point_error,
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

/// The re-simulation tolerance for a mesh tolerance: 1e-3 of it, at most 1e-10.
pub(crate) fn resimulation_tolerance(opts: &SolverOptions) -> f64 {
    (1e-3 * opts.mesh_tolerance).min(1e-10)
}

/// Re-simulates `sol` and decides whether it is verified (see [`Verification::verified`]).
pub(crate) fn conclude(
    model: &Model,
    verifier: &Verifier,
    opts: &SolverOptions,
    sol: &mut OcpSolution,
) {
    let r = verifier.resimulate(model, sol, resimulation_tolerance(opts));
    let excess = verifier.excess(model, &sol.verification, opts);
    let v = &mut sol.verification;
    v.defect_resimulated = r.defect_tf;
    v.defect_per_state = r.per_state;
    v.max_defect_resimulated = r.max_relative;
    v.final_violation_resimulated = r.final_violation;
    let mut reasons = Vec::new();
    if !sol.status.is_success() {
        reasons.push(format!("the NLP did not solve ({:?})", sol.status));
    }
    if !within(r.max_relative, opts.mesh_tolerance) {
        reasons.push(format!(
            "the re-simulated states miss the grid points by {:.3e} relative to 1 + |x| (mesh tolerance {:.1e})",
            r.max_relative, opts.mesh_tolerance
        ));
    }
    if !within(r.final_violation, opts.mesh_tolerance) {
        reasons.push(format!(
            "the re-simulated final state misses the final conditions by {:.3e} relative to 1 + |x|",
            r.final_violation
        ));
    }
    if !within(excess, 1.0) {
        let worst = v
            .worst
            .iter()
            .zip(verifier.checks.items())
            .max_by(|a, b| {
                let ra = a.0.violation / allowance(model, opts, a.1);
                let rb = b.0.violation / allowance(model, opts, b.1);
                ra.total_cmp(&rb)
            })
            .map(|(w, _)| format!("{} by {:.3e} at t = {:.6}", w.name, w.violation, w.t))
            .unwrap_or_else(|| "a constraint could not be evaluated".into());
        reasons.push(format!("dense samples violate {worst}"));
    }
    v.verified = reasons.is_empty();
    v.reason = reasons.join("; ");
}

/// `value <= limit`, false for NaN.
fn within(value: f64, limit: f64) -> bool {
    value <= limit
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
