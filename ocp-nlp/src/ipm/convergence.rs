//! Termination tests: the scaled optimality error with the unscaled absolute tolerances, the
//! acceptable level over several consecutive iterations, and the iteration, time and
//! divergence limits.

use super::{residuals::Errors, Ipm, Outcome};

impl Ipm<'_> {
    /// `Some(outcome)` if the run must stop at the current iterate.
    pub(crate) fn check_termination(&mut self, e: &Errors) -> Option<Outcome> {
        let o = self.opts;
        if e.e <= o.tol
            && e.unscaled_du <= o.dual_inf_tol
            && e.unscaled_pr <= o.constr_viol_tol
            && e.unscaled_co <= o.compl_inf_tol
        {
            return Some(if self.resto {
                Outcome::RestoConverged
            } else {
                Outcome::Solved
            });
        }
        if e.e <= o.acceptable_tol
            && e.unscaled_du <= o.acceptable_dual_inf_tol
            && e.unscaled_pr <= o.acceptable_constr_viol_tol
            && e.unscaled_co <= o.acceptable_compl_inf_tol
        {
            self.acceptable_count += 1;
        } else {
            self.acceptable_count = 0;
        }
        if o.acceptable_iter > 0 && self.acceptable_count >= o.acceptable_iter {
            return Some(if self.resto {
                Outcome::RestoConverged
            } else {
                Outcome::Acceptable
            });
        }
        if self.it.w.iter().any(|v| v.abs() > o.diverging_iterates_tol) {
            return Some(Outcome::Diverging);
        }
        if self.iter >= o.max_iter {
            return Some(Outcome::MaxIter);
        }
        if self.start.elapsed().as_secs_f64() >= o.max_wall_time {
            return Some(Outcome::MaxTime);
        }
        None
    }
}
