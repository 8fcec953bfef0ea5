//! The feasibility restoration phase: a Newton-type SQP on the l1 violation (the elastic QP
//! with zero objective and the Hessian of `y' g`, `y` the elastic multipliers). It ends when
//! the violation has halved, or reports local infeasibility when the violation is stationary
//! (no first-order decrease left).

use super::merit::violation;
use super::qp::QpOutcome;
use super::step::{sym_mul, Linearization};
use super::{norm_inf, ActiveSet, Flow, Report, Sqp, State};
use crate::problem::NlpProblem;
use crate::result::Status;

/// The state of a restoration phase.
pub(super) struct Restoration {
    /// The multipliers of the violation problem.
    lambda: Vec<f64>,
    /// The weighted l1 violation when the phase began.
    viol_entry: f64,
}

impl Restoration {
    /// A phase entered at the violation `viol_entry`, for `m` rows.
    pub fn new(m: usize, viol_entry: f64) -> Self {
        Restoration {
            lambda: vec![0.0; m],
            viol_entry,
        }
    }
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// One iteration of the restoration phase `resto`: the model of the violation, the
    /// elastic QP, the stationarity test, the line search on the violation; back to the
    /// optimality phase once the violation has halved.
    pub(super) fn restoration_iteration(
        &mut self,
        st: &mut State,
        mut resto: Restoration,
        lin: &Linearization,
        err: &[f64; 4],
        iter: usize,
    ) -> Flow {
        let l1_viol = lin.l1_viol;
        let zero = vec![0.0; self.data.n];
        let model = self.model(
            &st.pt,
            0.0,
            &resto.lambda,
            None,
            &mut st.shift_r,
            lin,
            &st.active,
        );
        let model = match model {
            Ok(model) => model,
            Err(why) => {
                self.log(format_args!("restoration: {why}"));
                return Flow::Stop(Status::Failed, iter);
            }
        };
        let qp = lin.qp(&model.h, &zero, Some(1.0), model.rho, &st.active);
        let (out, _, _) = self.qp_with_retries(&qp);
        self.oracle.stats.time_linalg_s += lin.started.elapsed().as_secs_f64();
        let QpOutcome::Solved(s) = out else {
            self.log(format_args!("restoration QP failed: {out:?}"));
            return Flow::Stop(Status::Failed, iter);
        };
        let pred = l1_viol - s.lin_viol;
        let dnorm = norm_inf(&s.d);
        // The QP's stationarity B d + J'y - z_l + z_u = 0: |B d| is the violation's
        // dual infeasibility at x with the QP's multipliers.
        let stationary = norm_inf(&sym_mul(&model.h, &s.d)) <= 1e-6 && pred <= 1e-4 * l1_viol;
        if stationary
            || pred <= 1e-9 * l1_viol.max(1.0)
            || dnorm <= 1e-12 * (1.0 + norm_inf(&st.pt.x))
        {
            self.log(format_args!(
                "the violation {l1_viol:e} is stationary: locally infeasible"
            ));
            return Flow::Stop(Status::LocallyInfeasible, iter);
        }
        let Some(acc) = self.line_search(&st.pt, &s, None, (0.0, 1.0), l1_viol, -pred) else {
            let status = if pred <= 1e-6 * l1_viol {
                Status::LocallyInfeasible
            } else {
                Status::Failed
            };
            self.log(format_args!("restoration line search failed"));
            return Flow::Stop(status, iter);
        };
        resto.lambda.clone_from(&s.lambda);
        if acc.alpha < 1.0 {
            // A poor model: a larger proximal term next time (trust-region-like).
            st.shift_r.last *= 10.0;
        }
        st.active = ActiveSet {
            rows: s.active_rows,
            bounds: s.active_bounds,
        };
        let viol_new = violation(&acc.pt.g, &self.data, &self.w).0;
        let go_on = self.report(&Report {
            iter,
            restoration: true,
            objective: l1_viol,
            f: st.pt.f,
            err: *err,
            d_norm: dnorm,
            alpha: acc.alpha,
            nu: st.nu,
            regularization: model.delta.max(model.rho),
            trials: acc.trials,
            elastic: false,
        });
        st.pt = acc.pt;
        if !go_on {
            return Flow::Stop(Status::UserStop, iter + 1);
        }
        if viol_new <= 0.5 * resto.viol_entry || viol_new <= self.settings.tol {
            st.leave_restoration(self.settings.penalty_init);
        } else {
            st.resto = Some(resto);
        }
        Flow::Continue
    }
}
