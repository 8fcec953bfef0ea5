//! Barrier parameter updates.
//!
//! - Monotone (Fiacco–McCormick, paper Sec. 2.1): once `E_mu <= kappa_eps mu`,
//!   `mu <- max(mu_lb, min(kappa_mu mu, mu^theta_mu))` and `tau = max(tau_min, 1 - mu)`.
//! - Adaptive (Nocedal, Wächter & Waltz 2009): in the free mode mu follows the LOQO rule
//!   `mu = sigma avg(s z)` with `sigma = 0.1 min(0.05 (1 - xi) / xi, 2)^3`,
//!   `xi = min(s z) / avg(s z)`, as long as the KKT error decreases by the factor
//!   `adaptive_mu_kkterror_red_fact` against the last few free iterations; otherwise the
//!   monotone mode takes over from `mu = 0.8 avg(s z)` until its barrier problem is solved.

use std::collections::VecDeque;

use super::iterate::{Bounds, Iterate};
use super::Ipm;
use crate::options::{MuStrategy, Options};

/// State of the adaptive strategy.
#[derive(Debug, Clone)]
pub(crate) struct MuState {
    free_mode: bool,
    refs: VecDeque<f64>,
    mu_max: f64,
    mu_max_fact: f64,
}

impl MuState {
    pub fn new(opts: &Options) -> MuState {
        MuState {
            free_mode: opts.mu_strategy == MuStrategy::Adaptive,
            refs: VecDeque::new(),
            mu_max: opts.mu_max,
            mu_max_fact: opts.mu_max_fact,
        }
    }

    /// mu_max = mu_max_fact * the initial average complementarity.
    pub fn init(&mut self, b: &Bounds, sl: &[f64], su: &[f64], it: &Iterate) {
        let mut sum = 0.0;
        for i in 0..sl.len() {
            if b.has_l[i] {
                sum += sl[i] * it.zl[i];
            }
            if b.has_u[i] {
                sum += su[i] * it.zu[i];
            }
        }
        let nb = (b.n_l + b.n_u).max(1) as f64;
        self.mu_max = self.mu_max.min(self.mu_max_fact * (sum / nb).max(1e-8));
    }
}

/// Lower bound of mu: below it, the termination test cannot tell the difference.
pub(crate) fn mu_floor(o: &Options) -> f64 {
    (o.tol.min(o.compl_inf_tol) / (o.barrier_tol_factor + 1.0)).max(o.mu_min)
}

impl Ipm<'_> {
    /// Lower bound of mu: below it, the termination test cannot tell the difference.
    fn mu_floor(&self) -> f64 {
        mu_floor(self.opts)
    }

    fn set_mu(&mut self, mu: f64) {
        if mu != self.mu {
            self.mu = mu;
            self.filter.reset();
        }
        self.tau = self.opts.tau_min.max(1.0 - self.mu);
    }

    /// Monotone update; returns true if the barrier subproblem was solved (mu decreased).
    fn monotone_update(&mut self) -> bool {
        let o = self.opts;
        let mut decreased = false;
        loop {
            let e_mu = self.errors(self.mu).e;
            if e_mu > o.barrier_tol_factor * self.mu && !self.tiny_step {
                break;
            }
            self.tiny_step = false;
            let new_mu = (o.mu_linear_decrease_factor * self.mu)
                .min(self.mu.powf(o.mu_superlinear_decrease_power))
                .max(self.mu_floor());
            if new_mu >= self.mu {
                break;
            }
            self.set_mu(new_mu);
            decreased = true;
        }
        decreased
    }

    /// The barrier update at the start of an iteration.
    pub(crate) fn update_barrier(&mut self) {
        if self.opts.mu_strategy == MuStrategy::Monotone || self.resto {
            self.monotone_update();
            return;
        }
        let o = self.opts;
        let e0 = self.errors(0.0).e;
        if self.mu_state.free_mode {
            let max_ref = self
                .mu_state
                .refs
                .iter()
                .fold(f64::NEG_INFINITY, |a, v| a.max(*v));
            let progress =
                self.mu_state.refs.is_empty() || e0 <= o.adaptive_mu_kkterror_red_fact * max_ref;
            if progress {
                self.mu_state.refs.push_back(e0);
                while self.mu_state.refs.len() > o.adaptive_mu_kkterror_red_iters {
                    self.mu_state.refs.pop_front();
                }
                let (avg, min) = self.complementarity_stats();
                if avg > 0.0 {
                    let xi = (min / avg).max(1e-300);
                    let sigma = 0.1 * (0.05 * (1.0 - xi) / xi).min(2.0).powi(3);
                    let mu = (sigma * avg).clamp(self.mu_floor(), self.mu_state.mu_max);
                    self.set_mu(mu);
                } else {
                    self.monotone_update();
                }
                return;
            }
            // Not enough progress: switch to the monotone mode.
            self.mu_state.free_mode = false;
            let (avg, _) = self.complementarity_stats();
            let mu = (o.adaptive_mu_monotone_init_factor * avg)
                .clamp(self.mu_floor(), self.mu_state.mu_max);
            self.set_mu(mu);
            self.filter.reset();
            return;
        }
        if self.monotone_update() {
            // The barrier problem was solved: back to the free mode.
            self.mu_state.free_mode = true;
            self.mu_state.refs.clear();
            self.mu_state.refs.push_back(e0);
        }
    }
}
