//! The feasibility restoration phase (paper Sec. 3.3). When the filter line search cannot
//! find an acceptable step, the interior-point method is applied to
//!
//! ```text
//! min  rho sum(p + n) + zeta/2 |D_R (w - w_R)|^2   s.t.  c(w) - p + n = 0,
//!      w_L <= w <= w_U,  p, n >= 0,
//! ```
//!
//! (`zeta = sqrt(mu)`, `D_R = diag(min(1, 1/|w_R|))`), started at `w_R` with `p, n` from the
//! closed form of eq. (33), until the original filter accepts a point whose infeasibility
//! is below `kappa_resto theta_R`. If instead the restoration problem converges at an
//! infeasible point, that point is a stationary point of the l1 infeasibility: the problem is
//! reported locally infeasible.

use super::iterate::{Bounds, Iterate};
use super::line_search::Filter;
use super::nlp::{max_abs, Inner};
use super::residuals::barrier;
use super::{Ipm, Outcome};
use crate::problem::{EvalResult, IterationInfo};

/// The restoration problem around an original [`Inner`].
pub(crate) struct RestoInner<'b> {
    orig: &'b mut dyn Inner,
    n0: usize,
    m0: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    w_r: Vec<f64>,
    dr2: Vec<f64>,
    rho: f64,
    zeta: f64,
    jac: Vec<(usize, usize)>,
    hess: Vec<(usize, usize)>,
    nj0: usize,
    nh0: usize,
}

impl<'b> RestoInner<'b> {
    fn new(orig: &'b mut dyn Inner, b: &Bounds, w_r: &[f64], rho: f64, zeta: f64) -> Self {
        let (n0, m0) = (orig.n(), orig.m());
        let mut lower = b.lower.clone();
        let mut upper = b.upper.clone();
        lower.resize(n0 + 2 * m0, 0.0);
        upper.resize(n0 + 2 * m0, f64::INFINITY);
        let mut jac = orig.jac_pattern().to_vec();
        let nj0 = jac.len();
        for i in 0..m0 {
            jac.push((i, n0 + i));
            jac.push((i, n0 + m0 + i));
        }
        let mut hess = orig.hess_pattern().to_vec();
        let nh0 = hess.len();
        hess.extend((0..n0).map(|i| (i, i)));
        let dr2 = w_r
            .iter()
            .map(|v| (1.0f64).min(1.0 / v.abs()).powi(2))
            .collect();
        RestoInner {
            orig,
            n0,
            m0,
            lower,
            upper,
            w_r: w_r.to_vec(),
            dr2,
            rho,
            zeta,
            jac,
            hess,
            nj0,
            nh0,
        }
    }
}

impl Inner for RestoInner<'_> {
    fn n(&self) -> usize {
        self.n0 + 2 * self.m0
    }
    fn m(&self) -> usize {
        self.m0
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn f(&mut self, w: &[f64]) -> EvalResult<f64> {
        let pn: f64 = w[self.n0..].iter().sum();
        let prox: f64 = (0..self.n0)
            .map(|i| self.dr2[i] * (w[i] - self.w_r[i]).powi(2))
            .sum();
        Ok(self.rho * pn + 0.5 * self.zeta * prox)
    }
    fn grad_f(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        for i in 0..self.n0 {
            out[i] = self.zeta * self.dr2[i] * (w[i] - self.w_r[i]);
        }
        for v in out[self.n0..].iter_mut() {
            *v = self.rho;
        }
        Ok(())
    }
    fn c(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        self.orig.c(&w[..self.n0], out)?;
        for i in 0..self.m0 {
            out[i] += -w[self.n0 + i] + w[self.n0 + self.m0 + i];
        }
        Ok(())
    }
    fn jac_pattern(&self) -> &[(usize, usize)] {
        &self.jac
    }
    fn jac_values(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        self.orig.jac_values(&w[..self.n0], &mut out[..self.nj0])?;
        for i in 0..self.m0 {
            out[self.nj0 + 2 * i] = -1.0;
            out[self.nj0 + 2 * i + 1] = 1.0;
        }
        Ok(())
    }
    fn hess_pattern(&self) -> &[(usize, usize)] {
        &self.hess
    }
    fn hess_values(
        &mut self,
        w: &[f64],
        obj_factor: f64,
        y: &[f64],
        out: &mut [f64],
    ) -> EvalResult {
        self.orig
            .hess_values(&w[..self.n0], 0.0, y, &mut out[..self.nh0])?;
        for i in 0..self.n0 {
            out[self.nh0 + i] = obj_factor * self.zeta * self.dr2[i];
        }
        Ok(())
    }
    fn intermediate(&mut self, info: &IterationInfo) -> bool {
        self.orig.intermediate(info)
    }
    fn original_point(&mut self, w: &[f64]) -> Option<EvalResult<(f64, Vec<f64>)>> {
        let w0 = &w[..self.n0];
        let mut c = vec![0.0; self.m0];
        Some(
            self.orig
                .f(w0)
                .and_then(|f| self.orig.c(w0, &mut c).map(|_| (f, c))),
        )
    }
}

/// What the restoration run needs to know of the original problem to decide it is done.
pub(crate) struct RestoExit {
    filter: Filter,
    theta_r: f64,
    mu: f64,
    b: Bounds,
    theta_max: f64,
    kappa: f64,
    /// Set when restoration is needed again right after the last one: then only a feasible
    /// point (|c|_inf <= feas_tol) ends it early, otherwise it runs to convergence (and a
    /// converged infeasible point means local infeasibility).
    strict: bool,
    feas_tol: f64,
}

impl Ipm<'_> {
    /// In a restoration run: is the current point acceptable to the original problem?
    pub(crate) fn restoration_exit_check(&mut self, exit: &RestoExit) -> EvalResult<bool> {
        let Some(r) = self.prob.original_point(&self.it.w) else {
            return Ok(false);
        };
        let (f, c) = r?;
        let theta: f64 = c.iter().map(|v| v.abs()).sum();
        if exit.strict {
            return Ok(max_abs(&c) <= exit.feas_tol);
        }
        let n0 = exit.b.lower.len();
        let Some(phi) = barrier(&exit.b, exit.mu, f, &self.it.w[..n0]) else {
            return Ok(false);
        };
        Ok(theta <= exit.kappa * exit.theta_r
            && theta <= exit.theta_max
            && exit.filter.acceptable(theta, phi))
    }

    /// The outcome when the method cannot move from a feasible point: `Diverging` if the
    /// curvature of the Lagrangian is unbounded below there (the objective falls without
    /// bound, e.g. `ln(x)` as `x -> 0`), `Failed` otherwise.
    fn stuck_outcome(&mut self) -> Outcome {
        if self.unbounded_curvature {
            self.log
                .message("  (negative curvature beyond any perturbation: objective unbounded)");
            Outcome::Diverging
        } else {
            self.log
                .message("  (no progress from a feasible point after restoration)");
            Outcome::Failed
        }
    }

    /// Runs the restoration phase from the current iterate. `Ok` means the main loop can go on
    /// from the restored point; `Err` carries the final outcome.
    pub(crate) fn restoration(&mut self) -> Result<(), Outcome> {
        if self.resto {
            return Err(Outcome::Failed);
        }
        let strict = self.last_resto_end == Some(self.iter);
        let entry_iter = self.iter;
        let o = self.opts;
        let theta_r = self.theta();
        if let Some(phi) = self.barrier_value(self.f, &self.it.w) {
            self.filter
                .add((1.0 - o.gamma_theta) * theta_r, phi - o.gamma_phi * theta_r);
        }
        self.log.message("  (entering restoration phase)");
        let (n0, m0) = (self.n, self.m);
        let rho = o.resto_penalty_parameter;
        let mu_r = self.mu.max(max_abs(&self.c));
        let zeta = o.resto_proximity_weight * self.mu.sqrt();
        let mut w = self.it.w.clone();
        w.resize(n0 + 2 * m0, 0.0);
        for i in 0..m0 {
            let ci = self.c[i];
            let a = (mu_r - rho * ci) / (2.0 * rho);
            let nn = a + (a * a + mu_r * ci / (2.0 * rho)).sqrt();
            w[n0 + i] = ci + nn;
            w[n0 + m0 + i] = nn;
        }
        let mut zl: Vec<f64> = self.it.zl.iter().map(|z| z.min(rho)).collect();
        let mut zu: Vec<f64> = self.it.zu.iter().map(|z| z.min(rho)).collect();
        zl.extend(w[n0..].iter().map(|v| mu_r / v));
        zu.resize(n0 + 2 * m0, 0.0);
        let it = Iterate {
            w,
            y: vec![0.0; m0],
            zl,
            zu,
        };
        let exit = RestoExit {
            filter: self.filter.clone(),
            theta_r,
            mu: self.mu,
            b: self.b.clone(),
            theta_max: self.theta_max,
            kappa: o.required_infeasibility_reduction,
            strict,
            feas_tol: o.constr_viol_tol,
        };
        let b_orig = self.b.clone();
        let opts = self.opts;
        let (outcome, it_r, iters, time) = {
            let mut rp = RestoInner::new(&mut *self.prob, &b_orig, &self.it.w, rho, zeta);
            let b_r = Bounds::new(rp.lower(), rp.upper());
            let mut exit = exit;
            match Ipm::new(
                &mut rp, opts, b_r, it, mu_r, true, self.iter, self.start, None,
            ) {
                Ok(mut sub) => {
                    let out = sub.run(Some(&mut exit));
                    (out, Some(sub.it.clone()), sub.iter, sub.kkt.time)
                }
                Err(out) => (out, None, self.iter, 0.0),
            }
        };
        self.iter = iters;
        self.kkt.time += time;
        self.last_resto_end = Some(self.iter);
        let Some(it_r) = it_r else {
            return Err(Outcome::Failed);
        };
        // Back to the original variables.
        let restore = |me: &mut Self| -> Result<(), Outcome> {
            me.it.w.copy_from_slice(&it_r.w[..n0]);
            me.it.zl.copy_from_slice(&it_r.zl[..n0]);
            me.it.zu.copy_from_slice(&it_r.zu[..n0]);
            if max_abs(&me.it.zl).max(max_abs(&me.it.zu)) > 1e3 {
                for i in 0..n0 {
                    me.it.zl[i] = if me.b.has_l[i] {
                        o.bound_mult_init_val
                    } else {
                        0.0
                    };
                    me.it.zu[i] = if me.b.has_u[i] {
                        o.bound_mult_init_val
                    } else {
                        0.0
                    };
                }
            }
            me.evaluate_current().map_err(|_| Outcome::EvalError)?;
            me.least_squares_multipliers();
            Ok(())
        };
        self.log.message("  (leaving restoration phase)");
        match outcome {
            Outcome::RestoSuccess => restore(self),
            Outcome::RestoConverged => {
                restore(self)?;
                let (_, pr, _) =
                    self.prob
                        .unscaled_errors(&self.it.w, &vec![0.0; n0], &self.c, 0.0);
                if pr > o.constr_viol_tol {
                    Err(Outcome::Infeasible)
                } else if strict && self.iter == entry_iter {
                    // Twice at the same point without one restoration iteration: the main
                    // loop would repeat itself forever.
                    Err(self.stuck_outcome())
                } else {
                    // Feasible but blocked by the filter: start afresh from here.
                    self.filter.reset();
                    Ok(())
                }
            }
            other => {
                let _ = restore(self);
                Err(other)
            }
        }
    }
}
