//! The globalisation: the weighted l1 merit function `phi(x) = f(x) + nu * sum_i w_i viol_i(x)`,
//! its row weights and penalty update, and the backtracking line search on it with a
//! second-order correction (Nocedal & Wright 2006, Algorithm 18.3 and Section 15.6).

use super::oracle::Point;
use super::qp::{self, Qp, QpOutcome, QpSolution};
use super::step::sym_mul;
use super::{dot, Accepted, Sqp};
use crate::problem::NlpProblem;
use crate::validated::ValidatedNlp;

/// The violation `max(g_L - g, g - g_U, 0)` of row `i`.
pub(super) fn row_violation(d: &ValidatedNlp, g: &[f64], i: usize) -> f64 {
    (d.g_l[i] - g[i]).max(g[i] - d.g_u[i]).max(0.0)
}

/// The weighted l1 violation `sum w_i v_i` and the max-norm violation `max v_i` of
/// `g_L <= g <= g_U`.
pub(super) fn violation(g: &[f64], d: &ValidatedNlp, w: &[f64]) -> (f64, f64) {
    let mut l1 = 0.0;
    let mut inf: f64 = 0.0;
    for i in 0..g.len() {
        let v = row_violation(d, g, i);
        l1 += w[i] * v;
        inf = inf.max(v);
    }
    (l1, inf)
}

/// The weights of the rows in the l1 merit: `min(1, 10 s / max_j |J_ij|)` at the start, `s`
/// the smallest row size (so rows within a factor 10 of the smallest keep weight 1; at
/// least 1e-12; 1 for an empty row). With a single penalty on unweighted rows, HS106's rows
/// of size 2.5e-3 (multipliers ~5e3) force `nu ~ 5e3` onto its rows of size 5e3
/// (multipliers ~1e-2), whose violation then costs 5e5 times its price: every step was cut
/// short (94 iterations; 16 with the weights).
pub(super) fn row_weights(m: usize, jac: &[(usize, usize)], values: &[f64]) -> Vec<f64> {
    let norm = row_max_abs(m, jac.iter().zip(values).map(|(&(i, _), &v)| (i, v)));
    let smallest = norm
        .iter()
        .filter(|&&v| v > 0.0)
        .fold(f64::INFINITY, |a, &v| a.min(v));
    norm.iter()
        .map(|&v| {
            if v > 0.0 {
                (10.0 * smallest / v).clamp(1e-12, 1.0)
            } else {
                1.0
            }
        })
        .collect()
}

/// The largest `|value|` of each of `m` rows, from `(row, value)` entries (0 for an empty row).
pub(super) fn row_max_abs(m: usize, entries: impl Iterator<Item = (usize, f64)>) -> Vec<f64> {
    let mut norm = vec![0.0f64; m];
    for (i, v) in entries {
        norm[i] = norm[i].max(v.abs());
    }
    norm
}

/// `max_i |lambda_i| / w_i`: the penalty that makes the weighted l1 merit exact.
pub(super) fn weighted_norm_inf(lambda: &[f64], w: &[f64]) -> f64 {
    lambda
        .iter()
        .zip(w)
        .fold(0.0, |a, (l, w)| a.max(l.abs() / w))
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// Updates the penalty `nu` for the QP step `s` (Nocedal & Wright (18.36)) and returns
    /// the merit at `pt` and its directional derivative along `s.d`, `(phi0, dphi)`.
    pub(super) fn update_penalty(
        &self,
        nu: &mut f64,
        pt: &Point,
        s: &QpSolution,
        h: &[(usize, usize, f64)],
        l1_viol: f64,
    ) -> (f64, f64) {
        let gd = dot(&pt.grad, &s.d);
        // The curvature term counts only when positive (sigma of (18.36)): `h` lacks the
        // convexification terms, so `d' h d` may be negative, and the merit's
        // derivative `gd - nu * reduction` is negative only if `nu >= gd / reduction`.
        let dbd = dot(&sym_mul(h, &s.d), &s.d).max(0.0);
        let reduction = l1_viol - s.lin_viol;
        let mut nu_req = weighted_norm_inf(&s.lambda, &self.w);
        if reduction > 0.0 && gd + 0.5 * dbd > 0.0 {
            nu_req = nu_req.max((gd + 0.5 * dbd) / (0.9 * reduction));
        }
        // Raised to the requirement at once, lowered towards it gradually (Powell's
        // rule): a penalty inflated early on would otherwise throttle every later step.
        let target = (1.1 * nu_req).max(self.settings.penalty_init);
        *nu = if *nu < target {
            target.min(self.settings.penalty_max.max(*nu))
        } else {
            0.5 * (*nu + target)
        };
        let dphi = gd - *nu * reduction;
        let phi0 = pt.f + *nu * l1_viol;
        (phi0, dphi)
    }

    /// Backtracking Armijo search on the merit `w_f f + nu ||viol||_1` (weights
    /// `(w_f, nu)`), with one second-order correction when the full step is rejected (if a
    /// QP is given). Returns the accepted point with its derivatives, or `None` when the
    /// step shrinks to nothing.
    pub(super) fn line_search(
        &mut self,
        pt: &Point,
        s: &QpSolution,
        qp: Option<&Qp<'_>>,
        (w_f, nu): (f64, f64),
        phi0: f64,
        dphi: f64,
    ) -> Option<Accepted> {
        let n = self.data.n;
        let eta = self.settings.armijo;
        let merit =
            |p: &Point, d: &ValidatedNlp, w: &[f64]| w_f * p.f + nu * violation(&p.g, d, w).0;
        let trial_x = |alpha: f64, d: &[f64], data: &ValidatedNlp| -> Vec<f64> {
            (0..n)
                .map(|j| (pt.x[j] + alpha * d[j]).clamp(data.x_l[j], data.x_u[j]))
                .collect()
        };
        let mut alpha = 1.0;
        let mut trials = 0usize;
        while alpha > 1e-14 {
            trials += 1;
            let xt = trial_x(alpha, &s.d, &self.data);
            let cand = self.eval(xt, false);
            let phi = cand
                .as_ref()
                .map_or(f64::INFINITY, |c| merit(c, &self.data, &self.w));
            if phi <= phi0 + eta * alpha * dphi {
                if let Some(mut c) = cand.clone() {
                    if self.derivs(&mut c).is_some() {
                        return Some(Accepted {
                            pt: c,
                            alpha,
                            trials,
                        });
                    }
                }
            }
            let soc_qp = qp.filter(|_| trials == 1 && self.settings.second_order_correction);
            if let (Some(qp), Some(c)) = (soc_qp, &cand) {
                if self.data.m > 0 {
                    // Second-order correction: shift the linearised constraints by the
                    // curvature seen at x + d, keep J(x) and B.
                    let m = self.data.m;
                    let corr: Vec<f64> = (0..m)
                        .map(|i| {
                            let jd: f64 = qp.jac_rows[i].iter().map(|&(j, v)| v * s.d[j]).sum();
                            c.g[i] - pt.g[i] - jd
                        })
                        .collect();
                    let c_lo: Vec<f64> = (0..m).map(|i| qp.c_lo[i] - corr[i]).collect();
                    let c_hi: Vec<f64> = (0..m).map(|i| qp.c_hi[i] - corr[i]).collect();
                    let soc = Qp {
                        c_lo: &c_lo,
                        c_hi: &c_hi,
                        elastic: None,
                        ..*qp
                    };
                    if let QpOutcome::Solved(ss) = qp::solve(&soc, self.settings.qp_tol) {
                        let xs = trial_x(1.0, &ss.d, &self.data);
                        if let Some(mut cs) = self.eval(xs, false) {
                            if merit(&cs, &self.data, &self.w) <= phi0 + eta * dphi
                                && self.derivs(&mut cs).is_some()
                            {
                                return Some(Accepted {
                                    pt: cs,
                                    alpha: 1.0,
                                    trials: trials + 1,
                                });
                            }
                        }
                    }
                }
            }
            // Quadratic interpolation, safeguarded to [0.1, 0.5] of the current step.
            let next = if phi.is_finite() {
                let denom = 2.0 * (phi - phi0 - dphi * alpha);
                if denom > 0.0 {
                    -dphi * alpha * alpha / denom
                } else {
                    0.5 * alpha
                }
            } else {
                0.5 * alpha
            };
            alpha = next.clamp(0.1 * alpha, 0.5 * alpha);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_weights_shrink_only_rows_much_larger_than_the_smallest() {
        // Row sizes 2.5e-3, 1e-2 (within 10x: weight 1), 5e3 (weight 10 * 2.5e-3 / 5e3),
        // and an empty row (weight 1); the sign and the column do not matter.
        let jac = [(0, 0), (0, 1), (1, 1), (2, 0), (2, 1)];
        let values = [-0.0025, 0.001, 0.01, 833.0, -5000.0];
        let w = row_weights(4, &jac, &values);
        let want = [1.0, 1.0, 5e-6, 1.0];
        for (a, b) in w.iter().zip(want) {
            assert!((a - b).abs() <= 1e-15, "{w:?}");
        }
        // Multiplying one row by a constant leaves the weighted violation unchanged.
        let scaled = [-0.0025, 0.001, 0.01, 8330.0, -50000.0];
        let w2 = row_weights(4, &jac, &scaled);
        assert!((w2[2] * 10.0 - w[2]).abs() <= 1e-18, "{w2:?}");
        assert_eq!(weighted_norm_inf(&[2.0, -3.0, 1e-5, 0.0], &w), 3.0);
    }
}
