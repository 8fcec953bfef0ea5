//! The primal-dual iterate `(w, y, z_L, z_U)` and the bound bookkeeping around it.

/// Bounds of `w` with the masks of which are finite.
#[derive(Debug, Clone)]
pub(crate) struct Bounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    pub has_l: Vec<bool>,
    pub has_u: Vec<bool>,
    /// Number of finite lower and upper bounds.
    pub n_l: usize,
    pub n_u: usize,
}

impl Bounds {
    pub fn new(lower: &[f64], upper: &[f64]) -> Bounds {
        let has_l: Vec<bool> = lower.iter().map(|v| v.is_finite()).collect();
        let has_u: Vec<bool> = upper.iter().map(|v| v.is_finite()).collect();
        Bounds {
            n_l: has_l.iter().filter(|b| **b).count(),
            n_u: has_u.iter().filter(|b| **b).count(),
            lower: lower.to_vec(),
            upper: upper.to_vec(),
            has_l,
            has_u,
        }
    }

    /// Slacks to the bounds (0 where there is no bound).
    pub fn slacks(&self, w: &[f64], sl: &mut [f64], su: &mut [f64]) {
        for i in 0..w.len() {
            sl[i] = if self.has_l[i] {
                w[i] - self.lower[i]
            } else {
                0.0
            };
            su[i] = if self.has_u[i] {
                self.upper[i] - w[i]
            } else {
                0.0
            };
        }
    }

    /// Pushes `w` strictly inside: Ipopt's bound_push / bound_frac rule (kappa_1, kappa_2).
    pub fn push_inside(&self, w: &mut [f64], k1: f64, k2: f64, range: std::ops::Range<usize>) {
        self.push_inside_capped(w, k1, k2, range, |_| (f64::INFINITY, f64::INFINITY));
    }

    /// [`Bounds::push_inside`] with the distances to the lower and upper bound each pushed to
    /// at most `cap(i)` (for a centred warm start: `mu / z`), but never less than
    /// [`Bounds::move_if_too_close`]'s `eps^(3/4) max(1, |bound|)`, so that `w` stays strictly
    /// inside in floating point.
    pub fn push_inside_capped(
        &self,
        w: &mut [f64],
        k1: f64,
        k2: f64,
        range: std::ops::Range<usize>,
        cap: impl Fn(usize) -> (f64, f64),
    ) {
        let eps = f64::EPSILON.powf(0.75);
        for i in range {
            let (cap_l, cap_u) = cap(i);
            let (l, u) = (self.lower[i], self.upper[i]);
            let (hl, hu) = (self.has_l[i], self.has_u[i]);
            let pl = if hl {
                let p = k1 * l.abs().max(1.0);
                let p = if hu { p.min(k2 * (u - l)) } else { p };
                p.min(cap_l.max(eps * l.abs().max(1.0)))
            } else {
                0.0
            };
            let pu = if hu {
                let p = k1 * u.abs().max(1.0);
                let p = if hl { p.min(k2 * (u - l)) } else { p };
                p.min(cap_u.max(eps * u.abs().max(1.0)))
            } else {
                0.0
            };
            if hl && hu && l + pl > u - pu {
                w[i] = 0.5 * (l + u);
                continue;
            }
            if hl {
                w[i] = w[i].max(l + pl);
            }
            if hu {
                w[i] = w[i].min(u - pu);
            }
        }
    }

    /// Ipopt's slack move: a bound that the iterate has numerically reached is moved away by
    /// `eps^(3/4) max(1, |bound|)`, so that the barrier terms stay finite.
    pub fn move_if_too_close(&mut self, w: &[f64]) {
        let eps = f64::EPSILON.powf(0.75);
        for i in 0..w.len() {
            if self.has_l[i] {
                let tiny = eps * self.lower[i].abs().max(1.0);
                if w[i] - self.lower[i] < tiny {
                    self.lower[i] = w[i] - tiny;
                }
            }
            if self.has_u[i] {
                let tiny = eps * self.upper[i].abs().max(1.0);
                if self.upper[i] - w[i] < tiny {
                    self.upper[i] = w[i] + tiny;
                }
            }
        }
    }
}

/// Largest `alpha` in (0, 1] with `v + alpha dv >= (1 - tau) v` for the masked components.
pub(crate) fn fraction_to_boundary(v: &[f64], dv: &[f64], mask: &[bool], tau: f64) -> f64 {
    let mut alpha = 1.0f64;
    for i in 0..v.len() {
        if mask[i] && dv[i] < 0.0 {
            alpha = alpha.min(-tau * v[i] / dv[i]);
        }
    }
    alpha
}

/// `(w, y, z_L, z_U)`, full-length bound multipliers (zero where there is no bound).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Iterate {
    pub w: Vec<f64>,
    pub y: Vec<f64>,
    pub zl: Vec<f64>,
    pub zu: Vec<f64>,
}
