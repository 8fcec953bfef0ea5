//! The filter line search (paper Sec. 2.3–2.4 and 3.2): backtracking from the
//! fraction-to-the-boundary step, acceptance by the filter with the switching condition and
//! Armijo (f-type) or sufficient decrease (h-type), second-order corrections, rejection of
//! points where the evaluation fails, and the minimal step below which restoration starts.

use super::iterate::fraction_to_boundary;
use super::{Ipm, Outcome};

/// Counters of Ipopt's filter reset heuristic.
#[derive(Debug, Clone, Default)]
pub(crate) struct FilterResetState {
    pub last_rejection_by_filter: bool,
    pub successive: usize,
    pub resets: usize,
}

/// The filter: pairs `(theta, phi)` (margins already applied) that block trial points.
#[derive(Debug, Clone, Default)]
pub(crate) struct Filter {
    entries: Vec<(f64, f64)>,
}

impl Filter {
    /// True if `(theta, phi)` is not dominated by an entry.
    pub fn acceptable(&self, theta: f64, phi: f64) -> bool {
        self.entries.iter().all(|&(t, p)| theta < t || phi < p)
    }
    /// Adds an entry and drops those it dominates.
    pub fn add(&mut self, theta: f64, phi: f64) {
        self.entries.retain(|&(t, p)| !(t >= theta && p >= phi));
        self.entries.push((theta, phi));
    }
    /// Empties the filter (when mu changes).
    pub fn reset(&mut self) {
        self.entries.clear();
    }
}

/// The current point's quantities a line search judges its trial points against.
struct Reference {
    /// Constraint violation.
    theta: f64,
    /// Barrier function.
    phi: f64,
    /// Directional derivative of the barrier function along the step.
    gphi_d: f64,
    /// The fraction-to-the-boundary step for the primal variables.
    alpha_max: f64,
    /// The fraction-to-the-boundary step for the bound multipliers.
    alpha_z: f64,
    /// Below this step size the search gives up (paper (23)).
    alpha_min: f64,
    /// Max norm of the primal step.
    d_norm: f64,
}

/// How a trial point fared.
enum Trial {
    Accepted { h_type: bool },
    Rejected { by_filter: bool },
}

impl Ipm<'_> {
    /// Decides on a trial point `(theta_t, phi_t)` reached with step `alpha`.
    #[allow(clippy::too_many_arguments)]
    fn check_trial(
        &self,
        theta: f64,
        phi: f64,
        gphi_d: f64,
        theta_t: f64,
        phi_t: f64,
        alpha: f64,
    ) -> Trial {
        let o = self.opts;
        let rejected = Trial::Rejected { by_filter: false };
        if !phi_t.is_finite() || theta_t > self.theta_max {
            return rejected;
        }
        if phi_t > phi {
            let base = if phi.abs() > 10.0 {
                phi.abs().log10()
            } else {
                1.0
            };
            if (phi_t - phi).log10() > o.obj_max_inc + base {
                return rejected;
            }
        }
        if !self.filter.acceptable(theta_t, phi_t) {
            return Trial::Rejected { by_filter: true };
        }
        let switching =
            gphi_d < 0.0 && alpha * (-gphi_d).powf(o.s_phi) > o.delta * theta.powf(o.s_theta);
        if theta <= self.theta_min && switching {
            // f-type iterate: Armijo on the barrier function.
            if phi_t <= phi + o.eta_phi * alpha * gphi_d {
                return Trial::Accepted { h_type: false };
            }
            return rejected;
        }
        if theta_t <= (1.0 - o.gamma_theta) * theta || phi_t <= phi - o.gamma_phi * theta {
            // As Ipopt (`FilterLSAcceptor::UpdateForNextIteration`): the filter grows unless
            // the switching condition and Armijo both hold, whether or not theta <= theta_min.
            let armijo = phi_t <= phi + o.eta_phi * alpha * gphi_d;
            return Trial::Accepted {
                h_type: !(switching && armijo),
            };
        }
        rejected
    }

    /// Evaluates f and c at `w_trial`; returns `(theta, phi)` or None on failure.
    fn eval_trial(&mut self) -> Option<(f64, f64)> {
        let f = self.prob.f(&self.w_trial).ok()?;
        let phi = self.barrier_value(f, &self.w_trial)?;
        self.prob.c(&self.w_trial, &mut self.c_trial).ok()?;
        self.f_trial = f;
        Some((self.c_trial.iter().map(|v| v.abs()).sum(), phi))
    }

    /// The backtracking filter line search; on success the iterate is updated.
    /// `Err(Outcome::Failed)` asks for the restoration phase.
    pub(crate) fn line_search(&mut self) -> Result<(), Outcome> {
        let r = self.reference();
        if self.tiny_step(&r) {
            return Ok(());
        }
        self.filter_reset_heuristic();
        if self.soft_resto > 0 {
            return self.continue_soft_restoration(&r);
        }
        self.backtrack(&r)
    }

    /// The current point's quantities every trial point is judged against.
    fn reference(&self) -> Reference {
        let n = self.n;
        let tau = self.tau;
        let neg_dw: Vec<f64> = self.sol[..n].iter().map(|v| -v).collect();
        let alpha_max = fraction_to_boundary(&self.sl, &self.sol[..n], &self.b.has_l, tau)
            .min(fraction_to_boundary(&self.su, &neg_dw, &self.b.has_u, tau));
        let alpha_z = fraction_to_boundary(&self.it.zl, &self.dzl, &self.b.has_l, tau).min(
            fraction_to_boundary(&self.it.zu, &self.dzu, &self.b.has_u, tau),
        );
        let theta = self.theta();
        let phi = self
            .barrier_value(self.f, &self.it.w)
            .unwrap_or(f64::INFINITY);
        let mut gphi = vec![0.0; n];
        self.barrier_gradient(&mut gphi);
        let gphi_d: f64 = gphi.iter().zip(&self.sol[..n]).map(|(a, b)| a * b).sum();
        let d_norm = super::nlp::max_abs(&self.sol[..n]);
        let o = self.opts;
        let alpha_min = o.alpha_min_frac
            * if gphi_d < 0.0 {
                let a = o.gamma_theta.min(o.gamma_phi * theta / (-gphi_d));
                if theta <= self.theta_min {
                    a.min(o.delta * theta.powf(o.s_theta) / (-gphi_d).powf(o.s_phi))
                } else {
                    a
                }
            } else {
                o.gamma_theta
            };
        Reference {
            theta,
            phi,
            gphi_d,
            alpha_max,
            alpha_z,
            alpha_min,
            d_norm,
        }
    }

    /// Records an accepted step for the log; an h-type iterate augments the filter.
    fn record(&mut self, r: &Reference, h_type: bool, alpha_pr: f64, ls: usize, tag: char) {
        if h_type {
            let o = self.opts;
            self.filter.add(
                (1.0 - o.gamma_theta) * r.theta,
                r.phi - o.gamma_phi * r.theta,
            );
        }
        self.last = super::StepInfo {
            alpha_pr,
            alpha_du: r.alpha_z,
            d_norm: r.d_norm,
            ls,
            tag,
            reg: self.kkt.delta_w,
        };
    }

    /// A direction at the level of rounding is taken without a search (near a solution).
    fn tiny_step(&mut self, r: &Reference) -> bool {
        let n = self.n;
        let tiny =
            (0..n).all(|i| self.sol[i].abs() / (1.0 + self.it.w[i].abs()) < 10.0 * f64::EPSILON);
        if !(tiny && self.errors(0.0).dual < 1e-2) {
            return false;
        }
        self.w_trial.copy_from_slice(&self.it.w);
        for i in 0..n {
            self.w_trial[i] += r.alpha_max * self.sol[i];
        }
        if self.eval_trial().is_some() && self.accept(r.alpha_max, r.alpha_z).is_ok() {
            self.tiny_step = true;
            self.record(r, false, r.alpha_max, 1, 't');
            return true;
        }
        false
    }

    /// Ipopt's filter reset heuristic: if the last rejected trial point of several
    /// consecutive line searches was blocked by the filter, the filter is outdated.
    fn filter_reset_heuristic(&mut self) {
        let o = self.opts;
        if self.filter_state.last_rejection_by_filter {
            self.filter_state.successive += 1;
            if self.filter_state.successive >= o.filter_reset_trigger
                && self.filter_state.resets < o.max_filter_resets
            {
                self.filter.reset();
                self.filter_state.resets += 1;
                self.filter_state.successive = 0;
                self.log.message("  (filter reset)");
            }
        } else {
            self.filter_state.successive = 0;
        }
        self.filter_state.last_rejection_by_filter = false;
    }

    /// In the soft restoration phase: leave it if the filter accepts the damped step, else
    /// continue it if the primal-dual error decreases, else go to the restoration phase.
    fn continue_soft_restoration(&mut self, r: &Reference) -> Result<(), Outcome> {
        let a = r.alpha_max.min(r.alpha_z);
        for i in 0..self.n {
            self.w_trial[i] = self.it.w[i] + a * self.sol[i];
        }
        if let Some((theta_t, phi_t)) = self.eval_trial() {
            if let Trial::Accepted { h_type } =
                self.check_trial(r.theta, r.phi, r.gphi_d, theta_t, phi_t, a)
            {
                if self.accept(a, r.alpha_z).is_ok() {
                    self.soft_resto = 0;
                    self.record(r, h_type, a, 1, if h_type { 'h' } else { 'f' });
                    return Ok(());
                }
            }
        }
        self.soft_restoration_step(r.alpha_max, r.alpha_z, r.d_norm)
    }

    /// Backtracking from the fraction-to-the-boundary step, halving until a trial point is
    /// accepted (with second-order corrections after a first rejection that did not reduce
    /// theta); below `alpha_min`, soft restoration.
    fn backtrack(&mut self, r: &Reference) -> Result<(), Outcome> {
        let o = self.opts;
        let n = self.n;
        let mut alpha = r.alpha_max;
        let mut trials = 0;
        loop {
            trials += 1;
            for i in 0..n {
                self.w_trial[i] = self.it.w[i] + alpha * self.sol[i];
            }
            // A failed evaluation (or a point outside the domain) just cuts the step.
            if let Some((theta_t, phi_t)) = self.eval_trial() {
                let verdict = self.check_trial(r.theta, r.phi, r.gphi_d, theta_t, phi_t, alpha);
                match verdict {
                    Trial::Accepted { h_type } => {
                        if self.accept(alpha, r.alpha_z).is_ok() {
                            self.record(r, h_type, alpha, trials, if h_type { 'h' } else { 'f' });
                            return Ok(());
                        }
                    }
                    Trial::Rejected { by_filter } => {
                        self.filter_state.last_rejection_by_filter = by_filter;
                        if trials == 1 && theta_t >= r.theta && o.max_soc > 0 {
                            if let Some((a_soc, h_type)) = self
                                .second_order_correction(r.theta, r.phi, r.gphi_d, alpha, theta_t)
                            {
                                self.record(
                                    r,
                                    h_type,
                                    a_soc,
                                    trials,
                                    if h_type { 'H' } else { 'F' },
                                );
                                return Ok(());
                            }
                        }
                    }
                }
            }
            alpha *= 0.5;
            if alpha < r.alpha_min {
                return self.soft_restoration_step(r.alpha_max, r.alpha_z, r.d_norm);
            }
        }
    }

    /// Soft restoration (Ipopt's implementation): take the primal-dual step damped only by
    /// the fraction-to-the-boundary rule if it reduces the primal-dual error by the factor
    /// `soft_resto_pderror_reduction_factor`; otherwise ask for the restoration phase.
    fn soft_restoration_step(
        &mut self,
        alpha_max: f64,
        alpha_z: f64,
        d_norm: f64,
    ) -> Result<(), Outcome> {
        let o = self.opts;
        let factor = o.soft_resto_pderror_reduction_factor;
        if self.resto || factor == 0.0 || self.soft_resto >= o.max_soft_resto_iters {
            self.soft_resto = 0;
            return Err(Outcome::Failed);
        }
        let a = alpha_max.min(alpha_z);
        let e_old = self.primal_dual_error();
        for i in 0..self.n {
            self.w_trial[i] = self.it.w[i] + a * self.sol[i];
        }
        if self.eval_trial().is_none() {
            self.soft_resto = 0;
            return Err(Outcome::Failed);
        }
        let saved = (
            self.it.clone(),
            self.f,
            self.grad.clone(),
            self.c.clone(),
            self.jac.clone(),
            self.b.clone(),
        );
        if self.accept(a, a).is_ok() && self.primal_dual_error() <= factor * e_old {
            self.soft_resto += 1;
            self.last = super::StepInfo {
                alpha_pr: a,
                alpha_du: a,
                d_norm,
                ls: 1,
                tag: 's',
                reg: self.kkt.delta_w,
            };
            return Ok(());
        }
        (self.it, self.f, self.grad, self.c, self.jac, self.b) = saved;
        self.b.slacks(&self.it.w, &mut self.sl, &mut self.su);
        self.soft_resto = 0;
        Err(Outcome::Failed)
    }

    /// Second-order corrections (paper Sec. 2.4): solve with the constraint right-hand side
    /// `c_soc = alpha c(w) + c(w + alpha d)`, repeatedly while theta decreases by kappa_soc.
    fn second_order_correction(
        &mut self,
        theta: f64,
        phi: f64,
        gphi_d: f64,
        alpha: f64,
        theta_trial: f64,
    ) -> Option<(f64, bool)> {
        let o = self.opts;
        let n = self.n;
        let mut c_soc: Vec<f64> = (0..self.m)
            .map(|i| alpha * self.c[i] + self.c_trial[i])
            .collect();
        let mut theta_old = theta_trial;
        let mut rhs = self.rhs.clone();
        let mut sol = vec![0.0; n + self.m];
        for _ in 0..o.max_soc {
            for i in 0..self.m {
                rhs[n + i] = -c_soc[i];
            }
            let ratio = self.kkt.solve(&rhs, &mut sol, o);
            if ratio.is_nan() || ratio > 1e-5 {
                return None;
            }
            let neg: Vec<f64> = sol[..n].iter().map(|v| -v).collect();
            let a = fraction_to_boundary(&self.sl, &sol[..n], &self.b.has_l, self.tau).min(
                fraction_to_boundary(&self.su, &neg, &self.b.has_u, self.tau),
            );
            for i in 0..n {
                self.w_trial[i] = self.it.w[i] + a * sol[i];
            }
            let (theta_t, phi_t) = self.eval_trial()?;
            // Acceptance is judged with the original step size alpha (Ipopt's convention).
            if let Trial::Accepted { h_type } =
                self.check_trial(theta, phi, gphi_d, theta_t, phi_t, alpha)
            {
                let saved = std::mem::replace(&mut self.sol, sol);
                self.bound_multiplier_steps();
                let neg: Vec<f64> = self.dzl.clone();
                let alpha_z = fraction_to_boundary(&self.it.zl, &neg, &self.b.has_l, self.tau).min(
                    fraction_to_boundary(&self.it.zu, &self.dzu, &self.b.has_u, self.tau),
                );
                let ok = self.accept(a, alpha_z).is_ok();
                if !ok {
                    self.sol = saved;
                    self.bound_multiplier_steps();
                    return None;
                }
                return Some((a, h_type));
            }
            if theta_t > o.kappa_soc * theta_old {
                return None;
            }
            theta_old = theta_t;
            for i in 0..self.m {
                c_soc[i] = a * c_soc[i] + self.c_trial[i];
            }
        }
        None
    }

    /// Moves to `w_trial` with primal step `alpha` (for y) and `alpha_z` for the bound
    /// multipliers, applies the kappa_Sigma safeguard and evaluates the derivatives there.
    /// On failure (derivatives cannot be evaluated) the iterate is left unchanged.
    pub(crate) fn accept(&mut self, alpha: f64, alpha_z: f64) -> crate::EvalResult {
        // Derivatives at the trial point first: a failure leaves the iterate untouched.
        self.prob.grad_f(&self.w_trial, &mut self.grad_trial)?;
        self.prob.jac_values(&self.w_trial, &mut self.jac_trial)?;
        std::mem::swap(&mut self.grad, &mut self.grad_trial);
        std::mem::swap(&mut self.jac, &mut self.jac_trial);
        let n = self.n;
        self.it.w.copy_from_slice(&self.w_trial);
        for i in 0..self.m {
            self.it.y[i] += alpha * self.sol[n + i];
        }
        for i in 0..n {
            self.it.zl[i] += alpha_z * self.dzl[i];
            self.it.zu[i] += alpha_z * self.dzu[i];
        }
        self.f = self.f_trial;
        self.c.copy_from_slice(&self.c_trial);
        self.b.move_if_too_close(&self.it.w);
        self.b.slacks(&self.it.w, &mut self.sl, &mut self.su);
        // kappa_Sigma: keep z within [mu / (kappa s), kappa mu / s].
        let k = self.opts.kappa_sigma;
        let mu = self.mu;
        for i in 0..n {
            if self.b.has_l[i] {
                let s = self.sl[i];
                self.it.zl[i] = self.it.zl[i].min(k * mu / s).max(mu / (k * s));
            }
            if self.b.has_u[i] {
                let s = self.su[i];
                self.it.zu[i] = self.it.zu[i].min(k * mu / s).max(mu / (k * s));
            }
        }
        Ok(())
    }
}
