//! The primal-dual KKT system of the barrier problem,
//!
//! ```text
//! [ W + Sigma + delta_w I    J'        ] [dw]   [r_w]
//! [ J                        -delta_c I] [dy] = [r_c]
//! ```
//!
//! assembled sparse on a fixed pattern (symbolic analysis once), factorised per iteration with
//! the inertia correction of Wächter & Biegler (2006, Sec. 3.1): the inertia must be
//! `(n, m, 0)`; otherwise `delta_w` (and for singular Jacobians `delta_c`) grow.

use std::time::Instant;

use thiserror::Error;

use crate::linalg::{
    new_solver_of, FactorError, Inertia, LowerPattern, SolverKind, SymmetricSolver,
};
use crate::options::{LinearSolverChoice, Options};

/// The KKT matrix, its factorisation and the perturbation state.
pub(crate) struct Kkt {
    n: usize,
    m: usize,
    pattern: LowerPattern,
    hess_slot: Vec<usize>,
    jac_slot: Vec<usize>,
    diag_slot: Vec<usize>,
    values: Vec<f64>,
    solver: Box<dyn SymmetricSolver>,
    max_entry: f64,
    /// Scale of the zero-pivot tolerance (see [`Kkt::factor_once`]).
    zero_scale: f64,
    /// Last nonzero delta_w that gave the right inertia.
    pub delta_w_last: f64,
    /// The perturbations of the current factorisation.
    pub delta_w: f64,
    pub delta_c: f64,
    /// Seconds spent in assembly, factorisation and solves.
    pub time: f64,
    /// Number of numeric factorisations.
    pub n_factor: usize,
    /// Residual ratio of the last solve.
    pub last_residual: f64,
    res: Vec<f64>,
    corr: Vec<f64>,
    /// Whether the Jacobian is deemed degenerate (Ipopt's `jac_degenerate`): then every
    /// factorisation starts with `delta_c > 0` instead of failing first at `delta_c = 0`.
    jac_degenerate: Degeneracy,
    /// Consecutive steps that needed `delta_c > 0` while undetermined.
    degen_iters: usize,
    /// Whether the ordering eliminates a constraint row before all of its variables: its
    /// pivot is then `-delta_c`, and a factorisation at `delta_c = 0` fails for certain.
    zero_pivot_without_dc: bool,
    /// What the analysis was made for (see [`Kkt::fits`]).
    hess_pattern: Vec<(usize, usize)>,
    jac_pattern: Vec<(usize, usize)>,
    kind: SolverKind,
}

/// Degeneracy status of the Jacobian, as Ipopt's perturbation handler keeps it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Degeneracy {
    NotYetDetermined,
    NotDegenerate,
    Degenerate,
}

/// Steps that must need `delta_c > 0` in a row before the Jacobian counts as degenerate
/// (Ipopt's `degen_iters_max`).
const DEGEN_ITERS_MAX: usize = 3;

/// What one factorisation of the KKT matrix showed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factored {
    /// The right inertia `(n, m, 0)` and an accurate solve.
    Good,
    /// Too many negative eigenvalues: the Hessian needs a larger `delta_w` (non-convex).
    NonConvex,
    /// Zero eigenvalues, too few negative ones or an inaccurate solve: singular (a
    /// rank-deficient Jacobian needs `delta_c`).
    Singular,
}

/// Why no step could be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub(crate) enum KktFailure {
    /// delta_w exceeded its maximum.
    #[error("no Hessian perturbation up to max_hessian_perturbation gives the KKT matrix the right inertia")]
    PerturbationTooLarge,
    /// The factorisation failed for another reason.
    #[error(transparent)]
    Linalg(FactorError),
}

/// The factorisation of a KKT matrix of dimension `dim`.
fn solver_kind(dim: usize, opts: &Options) -> SolverKind {
    match opts.linear_solver {
        LinearSolverChoice::Auto if dim <= opts.dense_max_dim => SolverKind::DenseBunchKaufman,
        LinearSolverChoice::Auto => SolverKind::SparseLdlt,
        LinearSolverChoice::SparseLdlt => SolverKind::SparseLdlt,
        LinearSolverChoice::SparseLblt => SolverKind::SparseLblt,
        LinearSolverChoice::DenseBunchKaufman => SolverKind::DenseBunchKaufman,
    }
}

impl Kkt {
    /// Analyses the pattern of the KKT matrix of an NLP with `n` variables, `m` constraints.
    pub fn new(
        n: usize,
        m: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        opts: &Options,
    ) -> Result<Kkt, KktFailure> {
        let t = Instant::now();
        let dim = n + m;
        let mut pairs = Vec::with_capacity(dim + hess.len() + jac.len());
        pairs.extend((0..dim).map(|i| (i, i)));
        pairs.extend(hess.iter().copied());
        pairs.extend(jac.iter().map(|&(r, c)| (n + r, c)));
        let (pattern, slot) = LowerPattern::from_pairs(dim, &pairs);
        let diag_slot = slot[..dim].to_vec();
        let hess_slot = slot[dim..dim + hess.len()].to_vec();
        let jac_slot = slot[dim + hess.len()..].to_vec();
        let kind = solver_kind(dim, opts);
        let mut solver = new_solver_of(kind);
        solver.analyze(&pattern).map_err(KktFailure::Linalg)?;
        let signs: Vec<i8> = (0..dim).map(|i| if i < n { 1 } else { -1 }).collect();
        solver.set_pivot_signs(&signs);
        let zero_pivot_without_dc = solver.bare_pivots().iter().any(|&i| i >= n);
        let nnz = pattern.nnz();
        Ok(Kkt {
            n,
            m,
            pattern,
            hess_slot,
            jac_slot,
            diag_slot,
            values: vec![0.0; nnz],
            solver,
            max_entry: 0.0,
            zero_scale: 1.0,
            delta_w_last: 0.0,
            delta_w: 0.0,
            delta_c: 0.0,
            time: t.elapsed().as_secs_f64(),
            n_factor: 0,
            last_residual: 0.0,
            res: vec![0.0; dim],
            corr: vec![0.0; dim],
            jac_degenerate: Degeneracy::NotYetDetermined,
            degen_iters: 0,
            zero_pivot_without_dc,
            hess_pattern: hess.to_vec(),
            jac_pattern: jac.to_vec(),
            kind,
        })
    }

    /// Whether this analysis is the one [`Kkt::new`] would make for these arguments.
    pub fn fits(
        &self,
        n: usize,
        m: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        opts: &Options,
    ) -> bool {
        (self.n, self.m) == (n, m)
            && self.kind == solver_kind(n + m, opts)
            && self.hess_pattern == hess
            && self.jac_pattern == jac
    }

    /// The analysis kept, the state of a previous solve forgotten: as [`Kkt::new`] returns it.
    pub fn reset(&mut self) {
        self.max_entry = 0.0;
        self.zero_scale = 1.0;
        self.delta_w_last = 0.0;
        self.delta_w = 0.0;
        self.delta_c = 0.0;
        self.time = 0.0;
        self.n_factor = 0;
        self.last_residual = 0.0;
        self.jac_degenerate = Degeneracy::NotYetDetermined;
        self.degen_iters = 0;
    }

    fn assemble(&mut self, hess: Option<&[f64]>, jac: &[f64], sigma: &[f64], dw: f64, dc: f64) {
        self.values.iter_mut().for_each(|v| *v = 0.0);
        if let Some(h) = hess {
            for (k, &s) in self.hess_slot.iter().enumerate() {
                self.values[s] += h[k];
            }
        }
        for (k, &s) in self.jac_slot.iter().enumerate() {
            self.values[s] += jac[k];
        }
        for i in 0..self.n {
            self.values[self.diag_slot[i]] += sigma[i] + dw;
        }
        for i in 0..self.m {
            self.values[self.diag_slot[self.n + i]] -= dc;
        }
        self.max_entry = self.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // Scale for zero pivots: the derivatives only (Sigma can be huge near active bounds
        // without making the matrix nearly singular). With constraints, the Jacobian only:
        // the test is for a rank-deficient Jacobian, whose rows' pivots are then at rounding
        // level relative to J, while a large Hessian (large multipliers times curvature)
        // makes the legitimate pivots of the rows smaller, not larger: a row of an inequality
        // whose slack has a huge Sigma gets a pivot of about -1/Sigma, which a tolerance
        // relative to the Hessian counted as zero, so that every step took delta_c > 0
        // (about 1/Sigma or more), a much distorted direction (COPS camshape). Without
        // constraints, the Hessian's scale.
        self.zero_scale = if self.m > 0 {
            jac.iter().fold(1.0f64, |a, v| a.max(v.abs()))
        } else {
            hess.map_or(0.0, |h| h.iter().fold(0.0f64, |a, v| a.max(v.abs())))
                .max(1.0)
        };
    }

    /// Zero pivots: at the level of rounding relative to the Jacobian (or, without
    /// constraints, the Hessian), to detect a rank-deficient Jacobian. With delta_c > 0 the
    /// constraint block cannot be singular and the primal block is judged by the signs alone
    /// (tiny pivots are legitimate there: large slacks make Sigma tiny), so only exact zeros
    /// count; the residual check of the solve guards the accuracy.
    fn factor_once(&mut self, dw: f64, dc: f64) -> Result<Inertia, FactorError> {
        self.n_factor += 1;
        let mut tol = 1e-14 * self.zero_scale;
        if dc > 0.0 {
            tol = 0.0;
        } else if self.m == 0 && dw > 0.0 {
            tol = tol.min(0.01 * dw);
        }
        self.solver.factor(&self.values, tol).map(|i| i.inertia)
    }

    /// Factorises with inertia correction and solves `K d = rhs` (with iterative refinement).
    /// `hess = None` stands for a zero Hessian (used with `sigma = 1` for the least-squares
    /// multiplier estimate, where no correction is attempted).
    #[allow(clippy::too_many_arguments)]
    pub fn factor_and_solve(
        &mut self,
        hess: Option<&[f64]>,
        jac: &[f64],
        sigma: &[f64],
        mu: f64,
        opts: &Options,
        rhs: &[f64],
        sol: &mut [f64],
    ) -> Result<(), KktFailure> {
        let t = Instant::now();
        let r = self.factor_and_solve_inner(hess, jac, sigma, mu, opts, rhs, sol);
        self.time += t.elapsed().as_secs_f64();
        r
    }

    #[allow(clippy::too_many_arguments)]
    fn factor_and_solve_inner(
        &mut self,
        hess: Option<&[f64]>,
        jac: &[f64],
        sigma: &[f64],
        mu: f64,
        opts: &Options,
        rhs: &[f64],
        sol: &mut [f64],
    ) -> Result<(), KktFailure> {
        let mut dw = 0.0;
        let main_step = hess.is_some();
        let mut dc = 0.0;
        // The attempt at delta_c = 0 is skipped where it would fail for certain (the same
        // iterates as trying it: the retry uses this delta_c).
        let degenerate = main_step && self.jac_degenerate == Degeneracy::Degenerate;
        if self.m > 0 && (degenerate || self.zero_pivot_without_dc) {
            dc =
                opts.jacobian_regularization_value * mu.powf(opts.jacobian_regularization_exponent);
        }
        loop {
            self.assemble(hess, jac, sigma, dw, dc);
            let fact = self.factor_once(dw, dc);
            let class = match fact {
                Ok(inertia) => {
                    if inertia.zero > 0 || inertia.negative < self.m {
                        Factored::Singular
                    } else if inertia.negative > self.m {
                        Factored::NonConvex
                    } else {
                        // Right inertia: the solve must also be accurate.
                        let ratio = self.solve_refined_inner(rhs, sol, opts);
                        if ratio.is_finite() && ratio <= 1e-5 {
                            Factored::Good
                        } else {
                            Factored::Singular
                        }
                    }
                }
                Err(FactorError::Singular { .. }) => Factored::Singular,
                Err(e) => return Err(KktFailure::Linalg(e)),
            };
            match class {
                Factored::Good => {
                    if main_step && self.jac_degenerate == Degeneracy::NotYetDetermined {
                        if dc == 0.0 {
                            self.jac_degenerate = Degeneracy::NotDegenerate;
                        } else {
                            self.degen_iters += 1;
                            if self.degen_iters >= DEGEN_ITERS_MAX {
                                self.jac_degenerate = Degeneracy::Degenerate;
                            }
                        }
                    }
                    self.delta_w = dw;
                    self.delta_c = dc;
                    if dw > 0.0 {
                        self.delta_w_last = dw;
                    }
                    return Ok(());
                }
                Factored::Singular if dc == 0.0 && self.m > 0 => {
                    dc = opts.jacobian_regularization_value
                        * mu.powf(opts.jacobian_regularization_exponent);
                    continue;
                }
                _ => {}
            }
            if hess.is_none() && dw == 0.0 && dc > 0.0 {
                // The least-squares system has no Hessian to correct.
                return Err(KktFailure::PerturbationTooLarge);
            }
            dw = if dw == 0.0 {
                if self.delta_w_last == 0.0 {
                    opts.first_hessian_perturbation
                } else {
                    (opts.perturb_dec_fact * self.delta_w_last).max(opts.min_hessian_perturbation)
                }
            } else if self.delta_w_last == 0.0 {
                opts.perturb_inc_fact_first * dw
            } else {
                opts.perturb_inc_fact * dw
            };
            if dw > opts.max_hessian_perturbation {
                return Err(KktFailure::PerturbationTooLarge);
            }
        }
    }

    /// Solves with the current factorisation (e.g. for second-order corrections).
    pub fn solve(&mut self, rhs: &[f64], sol: &mut [f64], opts: &Options) -> f64 {
        let t = Instant::now();
        let r = self.solve_refined_inner(rhs, sol, opts);
        self.time += t.elapsed().as_secs_f64();
        r
    }

    /// Solve plus iterative refinement; returns the final residual ratio
    /// `|rhs - K sol| / (|K| |sol| + |rhs|)` (max norms).
    fn solve_refined_inner(&mut self, rhs: &[f64], sol: &mut [f64], opts: &Options) -> f64 {
        sol.copy_from_slice(rhs);
        if self.solver.solve(sol).is_err() {
            return f64::INFINITY;
        }
        let rhs_norm = rhs.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut best = f64::INFINITY;
        for step in 0..=opts.max_refinement_steps {
            self.pattern.sym_matvec(&self.values, sol, &mut self.res);
            for (r, b) in self.res.iter_mut().zip(rhs) {
                *r = b - *r;
            }
            let res_norm = self.res.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let sol_norm = sol.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let denom = self.max_entry * sol_norm + rhs_norm;
            let ratio = if denom > 0.0 { res_norm / denom } else { 0.0 };
            if !ratio.is_finite() {
                self.last_residual = ratio;
                return f64::INFINITY;
            }
            best = ratio;
            if ratio <= opts.residual_ratio_max || step == opts.max_refinement_steps {
                break;
            }
            self.corr.copy_from_slice(&self.res);
            if self.solver.solve(&mut self.corr).is_err() {
                break;
            }
            for (s, c) in sol.iter_mut().zip(&self.corr) {
                *s += c;
            }
        }
        self.last_residual = best;
        best
    }
}
