//! Termination: Ipopt's scaled optimality error, the acceptable level, and the limits
//! (iterations, wall time, divergence).

use super::merit::row_violation;
use super::oracle::Point;
use super::{norm_inf, Multipliers, Sqp, State};
use crate::problem::NlpProblem;
use crate::result::Status;
use crate::validated::{BoundKind, ValidatedNlp};

/// The optimality error, Ipopt style: (scaled total, dual infeasibility, primal, compl).
pub(super) fn kkt_error(d: &ValidatedNlp, pt: &Point, mult: &Multipliers) -> [f64; 4] {
    let Multipliers { lambda, z_l, z_u } = mult;
    let mut r = pt.grad.clone();
    for (k, &(i, j)) in d.jac.iter().enumerate() {
        r[j] += pt.jac[k] * lambda[i];
    }
    for j in 0..d.n {
        r[j] += z_u[j] - z_l[j];
    }
    let dual = norm_inf(&r);
    let primal = (0..d.m).fold(0.0, |a: f64, i| a.max(row_violation(d, &pt.g, i)));
    let mut compl: f64 = 0.0;
    for i in 0..d.m {
        let l = lambda[i];
        let kind = d.g_kind[i];
        if kind == BoundKind::Fixed {
            continue;
        }
        let c = if l > 0.0 {
            if kind.has_upper() {
                l * (d.g_u[i] - pt.g[i]).abs()
            } else {
                l
            }
        } else if l < 0.0 {
            if kind.has_lower() {
                -l * (pt.g[i] - d.g_l[i]).abs()
            } else {
                -l
            }
        } else {
            0.0
        };
        compl = compl.max(c);
    }
    for j in 0..d.n {
        let kind = d.x_kind[j];
        if kind.has_lower() {
            compl = compl.max(z_l[j] * (pt.x[j] - d.x_l[j]));
        } else {
            compl = compl.max(z_l[j].abs());
        }
        if kind.has_upper() {
            compl = compl.max(z_u[j] * (d.x_u[j] - pt.x[j]));
        } else {
            compl = compl.max(z_u[j].abs());
        }
    }
    let s_max = 100.0;
    let sum_mult: f64 = lambda.iter().chain(z_l).chain(z_u).map(|v| v.abs()).sum();
    let count = (d.m + 2 * d.n).max(1) as f64;
    let s_d = (sum_mult / count).max(s_max) / s_max;
    let z_sum: f64 = z_l.iter().chain(z_u).map(|v| v.abs()).sum();
    let s_c = (z_sum / (2 * d.n).max(1) as f64).max(s_max) / s_max;
    [
        (dual / s_d).max(primal).max(compl / s_c),
        dual,
        primal,
        compl,
    ]
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// The status to stop with at the start of iteration `iter`, if any: converged (tested
    /// outside restoration only), acceptable for `acceptable_iter` iterations, or a limit.
    pub(super) fn check_termination(
        &self,
        st: &mut State,
        err: &[f64; 4],
        iter: usize,
    ) -> Option<Status> {
        let s = &self.settings;
        if st.resto.is_none() {
            if err[0] <= s.tol {
                return Some(Status::Solved);
            }
            if err[0] <= s.acceptable_tol && st.growing < 3 {
                st.acceptable_count += 1;
                if st.acceptable_count >= s.acceptable_iter {
                    return Some(Status::SolvedToAcceptableLevel);
                }
            } else {
                st.acceptable_count = 0;
            }
        }
        let (x, f) = (norm_inf(&st.pt.x), st.pt.f);
        if iter == s.max_iter {
            Some(Status::MaxIterations)
        } else if self.started.elapsed().as_secs_f64() > s.max_wall_time {
            Some(Status::MaxTime)
        } else if x > s.diverging_iterates_tol
            || f < -s.diverging_iterates_tol
            || (x > 1e10 && f < st.f_start - 1e10 * st.f_start.abs().max(1.0))
        {
            // Huge iterates along which the objective fell by orders of magnitude: the
            // problem is unbounded below (the shift keeps each step finite, so the
            // iterates may grow only linearly and never reach diverging_iterates_tol).
            Some(Status::Diverging)
        } else {
            None
        }
    }
}
