//! The step of one SQP iteration: the linearisation at the iterate, the convexified model
//! Hessian `B` (see the module documentation of `sqp`), and the QP solve with its
//! retries and the elastic mode.

use std::time::Instant;

use thiserror::Error;

use super::hessian::{is_positive_definite, DampedBfgs, Shift};
use super::merit::{violation, weighted_norm_inf};
use super::oracle::Point;
use super::qp::{self, Qp, QpOutcome, QpSolution};
use super::{norm_inf, ActiveSet, Sqp, SqpHessian, State};
use crate::problem::NlpProblem;
use crate::result::Status;

/// A sparse matrix as `(row, col, value)` triplets.
pub(super) type Triplets = Vec<(usize, usize, f64)>;

/// `B d` for `B` given by its lower triangle.
pub(super) fn sym_mul(lower: &[(usize, usize, f64)], d: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; d.len()];
    for &(i, j, v) in lower {
        out[i] += v * d[j];
        if i != j {
            out[j] += v * d[i];
        }
    }
    out
}

/// The constraints linearised at the iterate, in the QP's terms.
pub(super) struct Linearization {
    /// When the linear algebra of this iteration started (for the statistics).
    pub started: Instant,
    /// The rows of `J`, sorted, duplicates summed.
    pub jac_rows: Vec<Vec<(usize, f64)>>,
    /// The row weights of the merit.
    pub w: Vec<f64>,
    /// `g_L - g(x)`, `g_U - g(x)`, `x_L - x`, `x_U - x`.
    pub c_lo: Vec<f64>,
    pub c_hi: Vec<f64>,
    pub d_lo: Vec<f64>,
    pub d_hi: Vec<f64>,
    /// The weighted l1 violation at the iterate.
    pub l1_viol: f64,
}

impl Linearization {
    /// The QP with Hessian `hess`, objective gradient `grad`, elastic cost `elastic`, and
    /// the convexification `rho` on the `active` set.
    pub fn qp<'a>(
        &'a self,
        hess: &'a [(usize, usize, f64)],
        grad: &'a [f64],
        elastic: Option<f64>,
        rho: f64,
        active: &'a ActiveSet,
    ) -> Qp<'a> {
        Qp {
            hess,
            grad,
            jac_rows: &self.jac_rows,
            c_lo: &self.c_lo,
            c_hi: &self.c_hi,
            d_lo: &self.d_lo,
            d_hi: &self.d_hi,
            elastic,
            row_weights: &self.w,
            rho,
            active_rows: &active.rows,
            active_bounds: &active.bounds,
        }
    }
}

/// The QP Hessian: `h` (lower triangle, shift included), the augmented-Lagrangian weight
/// `rho` and the shift `delta`.
pub(super) struct Model {
    pub h: Triplets,
    pub rho: f64,
    pub delta: f64,
}

/// Why no model could be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub(super) enum ModelError {
    /// The Hessian callback failed.
    #[error("the Hessian evaluation failed at an accepted point")]
    HessianEvaluation,
    /// Even the largest diagonal shift leaves the Hessian indefinite (non-finite entries).
    #[error("no shift makes the Hessian definite")]
    NoDefiniteShift,
}

/// The solved QP of the optimality phase.
pub(super) struct QpStep {
    pub s: QpSolution,
    /// The Hessian the QP was solved with (the model's, plus any retry shift).
    pub h: Triplets,
    /// True if the QP was solved in elastic mode.
    pub elastic: bool,
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// The linearisation at `pt`.
    pub(super) fn linearize(&self, pt: &Point) -> Linearization {
        let started = Instant::now();
        let d = &self.data;
        Linearization {
            started,
            jac_rows: self.jac_rows(pt),
            w: self.w.clone(),
            c_lo: (0..d.m).map(|i| d.g_l[i] - pt.g[i]).collect(),
            c_hi: (0..d.m).map(|i| d.g_u[i] - pt.g[i]).collect(),
            d_lo: (0..d.n).map(|j| d.x_l[j] - pt.x[j]).collect(),
            d_hi: (0..d.n).map(|j| d.x_u[j] - pt.x[j]).collect(),
            l1_viol: violation(&pt.g, d, &self.w).0,
        }
    }

    fn jac_rows(&self, pt: &Point) -> Vec<Vec<(usize, f64)>> {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); self.data.m];
        for (k, &(i, j)) in self.data.jac.iter().enumerate() {
            rows[i].push((j, pt.jac[k]));
        }
        for row in &mut rows {
            row.sort_unstable_by_key(|e| e.0);
            row.dedup_by(|b, a| {
                if a.0 == b.0 {
                    a.1 += b.1;
                    true
                } else {
                    false
                }
            });
        }
        rows
    }

    /// The QP Hessian at `pt`: the Hessian of `sigma f + lambda' g` (or the BFGS matrix),
    /// convexified.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn model(
        &mut self,
        pt: &Point,
        sigma: f64,
        lambda: &[f64],
        bfgs: Option<&DampedBfgs>,
        shift: &mut Shift,
        lin: &Linearization,
        active: &ActiveSet,
    ) -> Result<Model, ModelError> {
        let n = self.data.n;
        let h: Triplets = match bfgs {
            Some(b) => {
                return Ok(Model {
                    h: b.lower(),
                    rho: 0.0,
                    delta: 0.0,
                })
            }
            None if sigma == 0.0 && self.settings.hessian == SqpHessian::DampedBfgs => Vec::new(),
            None => {
                let mut vals = vec![0.0; self.data.hess.len()];
                self.oracle
                    .hessian(&pt.x, sigma, lambda, &mut vals)
                    .ok_or(ModelError::HessianEvaluation)?;
                self.data
                    .hess
                    .iter()
                    .zip(vals)
                    .map(|(&(i, j), v)| (i, j, v))
                    .collect()
            }
        };
        if is_positive_definite(n, &h) {
            return Ok(Model {
                h,
                rho: 0.0,
                delta: 0.0,
            });
        }
        // Without second derivatives (BFGS restoration) B is a pure proximal term.
        let no_curvature = h.is_empty();
        let with_rho = |rho: f64| {
            let probe = lin.qp(&h, &pt.grad, None, rho, active);
            let mut hh = h.clone();
            let mut gg = pt.grad.clone();
            qp::convexify_terms(&probe, &mut hh, &mut gg);
            hh
        };
        // The shift is applied on top of a moderate rho, so that it only has to fix the
        // curvature the active constraints cannot (negative curvature in their null space).
        let mut rho_shift = 0.0;
        if !no_curvature && (!active.rows.is_empty() || !active.bounds.is_empty()) {
            let hmax = h.iter().fold(1.0f64, |a, t| a.max(t.2.abs()));
            for k in 0..5 {
                let rho = hmax * 10f64.powi(k);
                if is_positive_definite(n, &with_rho(rho)) {
                    return Ok(Model { h, rho, delta: 0.0 });
                }
            }
            rho_shift = hmax * 10.0;
        }
        let base = with_rho(rho_shift);
        let delta = shift
            .find(|dl| {
                let mut t = base.clone();
                t.extend((0..n).map(|j| (j, j, dl)));
                is_positive_definite(n, &t)
            })
            .ok_or(ModelError::NoDefiniteShift)?;
        let mut h = h;
        h.extend((0..n).map(|j| (j, j, delta)));
        Ok(Model {
            h,
            rho: rho_shift,
            delta,
        })
    }

    /// Solves the QP; an unbounded answer (numerical, from a tiny shift) is retried with a
    /// larger shift. Returns the outcome, the Hessian used, and whether the first attempt
    /// was unbounded.
    pub(super) fn qp_with_retries(&self, qp: &Qp<'_>) -> (QpOutcome, Triplets, bool) {
        let n = self.data.n;
        let mut h = qp.hess.to_vec();
        let mut extra = 0.0;
        let mut first_unbounded = false;
        for attempt in 0..4 {
            let out = qp::solve(&Qp { hess: &h, ..*qp }, self.settings.qp_tol);
            match out {
                QpOutcome::Unbounded => {
                    first_unbounded |= attempt == 0;
                    extra = (extra * 100.0f64).max(1e-4);
                    h = qp.hess.to_vec();
                    h.extend((0..n).map(|j| (j, j, extra)));
                }
                other => return (other, h, first_unbounded),
            }
        }
        (QpOutcome::Unbounded, h, first_unbounded)
    }

    /// The QP step of the optimality phase at `model`; an infeasible QP is re-solved in
    /// elastic mode (Sl1QP: elastic variables with the penalty as their cost), accepted
    /// when feasible or, at an infeasible iterate, when it reduces the linearised violation.
    /// `Ok(None)`: no step. `Err`: the solve ends (unbounded linearisations at huge
    /// iterates).
    pub(super) fn qp_step(
        &self,
        st: &mut State,
        lin: &Linearization,
        model: &Model,
        infeasible: bool,
    ) -> Result<Option<QpStep>, Status> {
        let mut qp = lin.qp(&model.h, &st.pt.grad, None, model.rho, &st.active);
        let (out, h, first_unbounded) = self.qp_with_retries(&qp);
        if first_unbounded && norm_inf(&st.pt.x) > 1e10 {
            st.unbounded_streak += 1;
            if st.unbounded_streak >= 5 {
                self.log(format_args!("huge iterates, unbounded linearisations"));
                return Err(Status::Diverging);
            }
        } else {
            st.unbounded_streak = 0;
        }
        qp.hess = &h;
        let (s, elastic) = match out {
            QpOutcome::Solved(s) => (Some(s), false),
            other => {
                self.log(format_args!("QP: {other:?}; elastic mode"));
                let cost = st
                    .nu
                    .max(10.0 * weighted_norm_inf(&st.mult.lambda, &self.w))
                    .max(1.0);
                qp.elastic = Some(cost);
                match self.qp_with_retries(&qp).0 {
                    QpOutcome::Solved(s)
                        if !infeasible
                            || lin.l1_viol - s.lin_viol > 1e-3 * lin.l1_viol.max(1e-6) =>
                    {
                        st.nu = st.nu.max(cost);
                        (Some(s), true)
                    }
                    _ => (None, true),
                }
            }
        };
        Ok(s.map(|s| QpStep { s, h, elastic }))
    }
}
