//! The QP's Hessian `B`: the exact Lagrangian Hessian made positive definite, or damped BFGS.
//!
//! Positive definiteness is tested by a sparse Cholesky factorisation (faer): no eigenvalues,
//! one factorisation per trial. The only module that calls faer.

use faer::sparse::{SparseColMat, Triplet};
use faer::Side as FaerSide;

use super::oracle::Point;

/// True if the symmetric matrix `M` whose lower triangle is `lower` is positive definite with
/// a margin: `M - tau I` with `tau = 1e-10 max(1, max |M_ij|)` has a Cholesky factor (a
/// singular `M` can pass an exact test by rounding, and would make the QP unbounded).
pub(crate) fn is_positive_definite(n: usize, lower: &[(usize, usize, f64)]) -> bool {
    if n == 0 {
        return true;
    }
    if lower.iter().any(|t| !t.2.is_finite()) {
        return false;
    }
    let tau = 1e-10 * lower.iter().fold(1.0f64, |a, t| a.max(t.2.abs()));
    let trip: Vec<Triplet<usize, usize, f64>> = lower
        .iter()
        .map(|&(i, j, v)| Triplet::new(i, j, v))
        .chain((0..n).map(|j| Triplet::new(j, j, -tau)))
        .collect();
    let Ok(mat) = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip) else {
        return false;
    };
    mat.as_ref().sp_cholesky(FaerSide::Lower).is_ok()
}

/// BFGS's `y`: the change of the Lagrangian's gradient `grad f + J' lambda` from `old` to
/// `new` at the same `lambda`.
pub(crate) fn lagrangian_gradient_change(
    jac: &[(usize, usize)],
    old: &Point,
    new: &Point,
    lambda: &[f64],
) -> Vec<f64> {
    let mut y: Vec<f64> = new.grad.iter().zip(&old.grad).map(|(a, b)| a - b).collect();
    for (k, &(i, j)) in jac.iter().enumerate() {
        y[j] += (new.jac[k] - old.jac[k]) * lambda[i];
    }
    y
}

/// The Ipopt-style shift `delta` of the diagonal (Wächter & Biegler 2006, Alg. IC), kept
/// between iterations.
#[derive(Debug, Clone)]
pub(crate) struct Shift {
    /// The last shift that was needed (0 if none).
    pub last: f64,
}

impl Shift {
    const DELTA_MIN: f64 = 1e-20;
    /// The first shift. Ipopt uses 1e-4 in a KKT matrix that also holds the barrier terms;
    /// in an SQP, `B = delta I` on a flat model is a proximal step of length |grad|/delta,
    /// and 1 is its natural scale.
    const DELTA_0: f64 = 1.0;
    const DELTA_MAX: f64 = 1e40;

    /// Finds the smallest shift of the heuristic sequence for which `pd(delta)` holds.
    /// `None` if even `DELTA_MAX` fails (a non-finite Hessian).
    pub fn find(&mut self, mut pd: impl FnMut(f64) -> bool) -> Option<f64> {
        if pd(0.0) {
            return Some(0.0);
        }
        let mut delta = if self.last == 0.0 {
            Self::DELTA_0
        } else {
            (self.last / 3.0).max(Self::DELTA_MIN)
        };
        let grow = if self.last == 0.0 { 100.0 } else { 8.0 };
        while delta <= Self::DELTA_MAX {
            if pd(delta) {
                self.last = delta;
                return Some(delta);
            }
            delta *= grow;
        }
        None
    }
}

/// A dense damped-BFGS approximation of the Lagrangian Hessian (Powell's damping keeps it
/// positive definite; Nocedal & Wright, Procedure 18.2).
#[derive(Debug, Clone)]
pub(crate) struct DampedBfgs {
    n: usize,
    /// Row-major `n x n`.
    b: Vec<f64>,
    initialised: bool,
}

impl DampedBfgs {
    pub fn new(n: usize) -> Self {
        let mut b = vec![0.0; n * n];
        for i in 0..n {
            b[i * n + i] = 1.0;
        }
        Self {
            n,
            b,
            initialised: false,
        }
    }

    /// The lower triangle as triplets.
    pub fn lower(&self) -> Vec<(usize, usize, f64)> {
        let n = self.n;
        let mut out = Vec::with_capacity(n * (n + 1) / 2);
        for i in 0..n {
            for j in 0..=i {
                out.push((i, j, self.b[i * n + j]));
            }
        }
        out
    }

    /// Update with the step `s` and the change `y` of the Lagrangian gradient.
    pub fn update(&mut self, s: &[f64], y: &[f64]) {
        let n = self.n;
        let ss: f64 = s.iter().map(|v| v * v).sum();
        if ss <= f64::EPSILON * f64::EPSILON || y.iter().any(|v| !v.is_finite()) {
            return;
        }
        let sy: f64 = s.iter().zip(y).map(|(a, b)| a * b).sum();
        if !self.initialised {
            // Shanno-Phua scaling of the initial matrix.
            let yy: f64 = y.iter().map(|v| v * v).sum();
            if sy > 0.0 && yy > 0.0 {
                let scale = (yy / sy).clamp(1e-6, 1e6);
                for i in 0..n {
                    self.b[i * n + i] = scale;
                }
            }
            self.initialised = true;
        }
        let bs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| self.b[i * n + j] * s[j]).sum())
            .collect();
        let sbs: f64 = s.iter().zip(&bs).map(|(a, b)| a * b).sum();
        if sbs <= 0.0 || !sbs.is_finite() {
            return;
        }
        let theta = if sy >= 0.2 * sbs {
            1.0
        } else {
            0.8 * sbs / (sbs - sy)
        };
        let r: Vec<f64> = y
            .iter()
            .zip(&bs)
            .map(|(yi, bsi)| theta * yi + (1.0 - theta) * bsi)
            .collect();
        let sr: f64 = s.iter().zip(&r).map(|(a, b)| a * b).sum();
        if sr <= 0.0 || !sr.is_finite() {
            return;
        }
        for i in 0..n {
            for j in 0..n {
                self.b[i * n + j] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_test_separates_definite_from_indefinite() {
        assert!(is_positive_definite(
            2,
            &[(0, 0, 2.0), (1, 0, 1.0), (1, 1, 2.0)]
        ));
        assert!(!is_positive_definite(
            2,
            &[(0, 0, 1.0), (1, 0, 2.0), (1, 1, 1.0)]
        ));
        // semidefinite is not definite
        assert!(!is_positive_definite(
            2,
            &[(0, 0, 1.0), (1, 0, 1.0), (1, 1, 1.0)]
        ));
        // a missing diagonal is zero
        assert!(!is_positive_definite(2, &[(0, 0, 1.0)]));
    }

    #[test]
    fn shift_makes_indefinite_matrix_definite() {
        // eigenvalues -1.5 and 3.5: needs delta > 1.5
        let h = [(0, 0, 1.0), (1, 0, 2.5), (1, 1, 1.0)];
        let mut shift = Shift { last: 0.0 };
        let delta = shift
            .find(|d| is_positive_definite(2, &[h[0], h[1], h[2], (0, 0, d), (1, 1, d)]))
            .unwrap();
        assert!(delta > 1.5 && delta < 1000.0, "{delta}");
    }

    #[test]
    fn damped_bfgs_stays_positive_definite_on_negative_curvature() {
        let mut b = DampedBfgs::new(2);
        b.update(&[1.0, 0.0], &[-1.0, 0.5]);
        b.update(&[0.0, 1.0], &[0.3, 2.0]);
        assert!(is_positive_definite(2, &b.lower()));
    }
}
