//! Barrier function, residuals and the optimality error of the paper's eq. (5).

use super::iterate::Bounds;
use super::{nlp::max_abs, Ipm, KAPPA_D};

/// `phi_mu(w) = f - mu sum ln(s_L) - mu sum ln(s_U) + kappa_d mu (one-sided slacks)`;
/// `None` if `w` is not strictly inside the bounds.
pub(crate) fn barrier(b: &Bounds, mu: f64, f: f64, w: &[f64]) -> Option<f64> {
    let mut phi = f;
    for i in 0..w.len() {
        let (hl, hu) = (b.has_l[i], b.has_u[i]);
        if hl {
            let s = w[i] - b.lower[i];
            if s <= 0.0 {
                return None;
            }
            phi -= mu * s.ln();
            if !hu {
                phi += KAPPA_D * mu * s;
            }
        }
        if hu {
            let s = b.upper[i] - w[i];
            if s <= 0.0 {
                return None;
            }
            phi -= mu * s.ln();
            if !hl {
                phi += KAPPA_D * mu * s;
            }
        }
    }
    Some(phi)
}

/// Optimality measures at the current iterate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Errors {
    /// Scaled dual infeasibility `|grad f + J'y - z_L + z_U|_inf`.
    pub dual: f64,
    /// The optimality error `E_mu` (eq. 5) with the scalings s_d, s_c.
    pub e: f64,
    /// Unscaled dual infeasibility, constraint violation and complementarity (mu = 0).
    pub unscaled_du: f64,
    pub unscaled_pr: f64,
    pub unscaled_co: f64,
}

impl Ipm<'_> {
    /// `theta = |c|_1`, the filter's constraint violation.
    pub(crate) fn theta(&self) -> f64 {
        self.c.iter().map(|v| v.abs()).sum()
    }

    /// `out += J' y`.
    pub(crate) fn add_jt_times(&self, y: &[f64], out: &mut [f64]) {
        for (k, &(r, c)) in self.prob.jac_pattern().iter().enumerate() {
            out[c] += self.jac[k] * y[r];
        }
    }

    /// The barrier function `phi_mu` at `w` with objective value `f`; `None` if `w` is not
    /// strictly inside the bounds.
    pub(crate) fn barrier_value(&self, f: f64, w: &[f64]) -> Option<f64> {
        barrier(&self.b, self.mu, f, w)
    }

    /// Gradient of the barrier function at the current point into `out` (length n).
    pub(crate) fn barrier_gradient(&self, out: &mut [f64]) {
        let mu = self.mu;
        for i in 0..self.n {
            let mut g = self.grad[i];
            let (hl, hu) = (self.b.has_l[i], self.b.has_u[i]);
            if hl {
                g -= mu / self.sl[i];
                if !hu {
                    g += KAPPA_D * mu;
                }
            }
            if hu {
                g += mu / self.su[i];
                if !hl {
                    g -= KAPPA_D * mu;
                }
            }
            out[i] = g;
        }
    }

    /// Sets `rhs = -(grad phi + J'y, c)`, the right-hand side of the Newton system.
    pub(crate) fn barrier_gradient_into_rhs(&mut self) {
        let n = self.n;
        let mut r = std::mem::take(&mut self.rhs);
        self.barrier_gradient(&mut r[..n]);
        self.add_jt_times(&self.it.y, &mut r[..n]);
        for v in r[..n].iter_mut() {
            *v = -*v;
        }
        for i in 0..self.m {
            r[n + i] = -self.c[i];
        }
        self.rhs = r;
    }

    /// The dual residual `grad f + J'y - z_L + z_U`.
    pub(crate) fn dual_residual(&self) -> Vec<f64> {
        let mut r = self.grad.clone();
        self.add_jt_times(&self.it.y, &mut r);
        for i in 0..self.n {
            r[i] += self.it.zu[i] - self.it.zl[i];
        }
        r
    }

    /// The optimality error `E_mu` and its parts (paper eq. 5, s_max = 100).
    pub(crate) fn errors(&self, mu: f64) -> Errors {
        let rd = self.dual_residual();
        let dual = max_abs(&rd);
        let primal = max_abs(&self.c);
        let mut compl = 0.0f64;
        let mut compl0 = 0.0f64;
        let mut z1 = 0.0;
        for i in 0..self.n {
            if self.b.has_l[i] {
                let p = self.sl[i] * self.it.zl[i];
                compl = compl.max((p - mu).abs());
                compl0 = compl0.max(p.abs());
                z1 += self.it.zl[i].abs();
            }
            if self.b.has_u[i] {
                let p = self.su[i] * self.it.zu[i];
                compl = compl.max((p - mu).abs());
                compl0 = compl0.max(p.abs());
                z1 += self.it.zu[i].abs();
            }
        }
        let s_max: f64 = 100.0;
        let nb = self.b.n_l + self.b.n_u;
        let y1: f64 = self.it.y.iter().map(|v| v.abs()).sum();
        let s_d = if self.m + nb > 0 {
            (s_max.max((y1 + z1) / (self.m + nb) as f64)) / s_max
        } else {
            1.0
        };
        let s_c = if nb > 0 {
            (s_max.max(z1 / nb as f64)) / s_max
        } else {
            1.0
        };
        let e = (dual / s_d).max(primal).max(compl / s_c);
        let (unscaled_du, unscaled_pr, unscaled_co) =
            self.prob.unscaled_errors(&self.it.w, &rd, &self.c, compl0);
        Errors {
            dual,
            e,
            unscaled_du,
            unscaled_pr,
            unscaled_co,
        }
    }

    /// The primal-dual error of the barrier problem used by the soft restoration phase: the
    /// mean absolute entry of (dual residual, c, S z - mu).
    pub(crate) fn primal_dual_error(&self) -> f64 {
        let rd = self.dual_residual();
        let mut sum: f64 = rd.iter().map(|v| v.abs()).sum::<f64>();
        sum += self.c.iter().map(|v| v.abs()).sum::<f64>();
        for i in 0..self.n {
            if self.b.has_l[i] {
                sum += (self.sl[i] * self.it.zl[i] - self.mu).abs();
            }
            if self.b.has_u[i] {
                sum += (self.su[i] * self.it.zu[i] - self.mu).abs();
            }
        }
        sum / (self.n + self.m + self.b.n_l + self.b.n_u).max(1) as f64
    }

    /// Average complementarity `(s_L'z_L + s_U'z_U) / (n_L + n_U)` and its smallest product.
    pub(crate) fn complementarity_stats(&self) -> (f64, f64) {
        let mut sum = 0.0;
        let mut min = f64::INFINITY;
        for i in 0..self.n {
            if self.b.has_l[i] {
                let p = self.sl[i] * self.it.zl[i];
                sum += p;
                min = min.min(p);
            }
            if self.b.has_u[i] {
                let p = self.su[i] * self.it.zu[i];
                sum += p;
                min = min.min(p);
            }
        }
        let nb = self.b.n_l + self.b.n_u;
        if nb == 0 {
            (0.0, 0.0)
        } else {
            (sum / nb as f64, min)
        }
    }
}
