//! The NLP as the interior-point iteration sees it:
//!
//! ```text
//! min f(w)   s.t.   c(w) = 0,   w_L <= w <= w_U
//! ```
//!
//! [`Reformulated`] builds this form from an [`NlpProblem`]: fixed variables become
//! parameters, every inequality row `g_L <= g_i(x) <= g_U` gets a slack `s` with
//! `c_i = g_i(x) - s`, equalities give `c_i = g_i(x) - g_L`, and `w = (x_free, s)`. It also
//! applies the NLP scaling, relaxes the bounds, counts evaluations and times them.

use std::time::Instant;

use crate::ipm::scaling::{self, Scaling};
use crate::options::Options;
use crate::problem::{EvalError, EvalResult, NlpProblem};
use crate::result::Statistics;
use crate::validated::{BoundKind, ValidatedNlp};

/// The interior-point view of an NLP (see the module doc).
pub(crate) trait Inner {
    /// Number of primal variables `w`.
    fn n(&self) -> usize;
    /// Number of equality constraints `c`.
    fn m(&self) -> usize;
    /// Lower bounds of `w` (`-inf` if none).
    fn lower(&self) -> &[f64];
    /// Upper bounds of `w` (`+inf` if none).
    fn upper(&self) -> &[f64];
    /// Objective.
    fn f(&mut self, w: &[f64]) -> EvalResult<f64>;
    /// Gradient of the objective.
    fn grad_f(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult;
    /// Constraint residuals.
    fn c(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult;
    /// Jacobian pattern `(row, col)`; duplicates are summed.
    fn jac_pattern(&self) -> &[(usize, usize)];
    /// Jacobian values.
    fn jac_values(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult;
    /// Lower-triangle Hessian pattern; duplicates are summed.
    fn hess_pattern(&self) -> &[(usize, usize)];
    /// Values of the Hessian of `obj_factor f + y' c`.
    fn hess_values(&mut self, w: &[f64], obj_factor: f64, y: &[f64], out: &mut [f64])
        -> EvalResult;
    /// The user's per-iteration callback; `false` stops the solve.
    fn intermediate(&mut self, info: &crate::problem::IterationInfo) -> bool {
        let _ = info;
        true
    }
    /// Objective scaling factor (the log prints `f / obj_scale`).
    fn obj_scale(&self) -> f64 {
        1.0
    }
    /// Unscaled (dual infeasibility, constraint violation, complementarity) at `w` from the
    /// scaled dual residual `r_d`, residuals `c` and the largest complementarity product.
    /// The constraint violation is that of the constraints (for an inequality row, the
    /// distance of `g_i(x)` to its relaxed `[g_L, g_U]`), as Ipopt reports it.
    fn unscaled_errors(&self, w: &[f64], r_d: &[f64], c: &[f64], compl: f64) -> (f64, f64, f64) {
        let _ = w;
        (max_abs(r_d), max_abs(c), compl)
    }
    /// In a restoration problem: the original objective and constraint residuals at the
    /// original variables of `w`. `None` for an original problem.
    fn original_point(&mut self, w: &[f64]) -> Option<EvalResult<(f64, Vec<f64>)>> {
        let _ = w;
        None
    }
}

/// Max norm.
pub(crate) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// A bound relaxed outwards (`sign` -1 for a lower, +1 for an upper bound) by
/// `bound_relax_factor`, relative to its size; an absent (infinite) bound stays absent.
fn relax(v: f64, sign: f64, opts: &Options) -> f64 {
    if v.is_finite() {
        v + sign * opts.bound_relax_factor * v.abs().max(1.0)
    } else {
        v
    }
}

fn finite(v: &[f64], what: &str) -> EvalResult {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(EvalError(format!("non-finite value in {what}")))
    }
}

/// An [`NlpProblem`] in the interior-point form, scaled.
pub(crate) struct Reformulated<'p, P: NlpProblem + ?Sized> {
    pub problem: &'p mut P,
    /// The problem's validated data: original sizes, (unrelaxed) bounds and patterns.
    pub data: ValidatedNlp,
    /// Free variable indices (`x_L < x_U`) and, for each original variable, its index in `w`.
    pub free: Vec<usize>,
    pub w_of_x: Vec<Option<usize>>,
    /// For each row, its slack index in `w` (inequalities) or None (equalities).
    pub slack_of_row: Vec<Option<usize>>,
    /// Full x buffer, fixed entries set.
    x_full: Vec<f64>,
    grad_buf: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Jacobian: our entries and the problem entry each comes from (None: the -1 of a slack).
    jac: Vec<(usize, usize)>,
    jac_src: Vec<Option<usize>>,
    jac_buf: Vec<f64>,
    hess: Vec<(usize, usize)>,
    hess_src: Vec<usize>,
    hess_buf: Vec<f64>,
    lambda_buf: Vec<f64>,
    pub scaling: Scaling,
    pub stats: Statistics,
}

impl<'p, P: NlpProblem + ?Sized> Reformulated<'p, P> {
    /// Builds the reformulation of a validated problem.
    pub fn new(problem: &'p mut P, nlp: ValidatedNlp, opts: &Options) -> Self {
        let (n_x, m_g) = (nlp.n, nlp.m);
        let mut free = Vec::new();
        let mut w_of_x = vec![None; n_x];
        let mut x_full = vec![0.0; n_x];
        for j in 0..n_x {
            if nlp.x_kind[j] == BoundKind::Fixed {
                x_full[j] = nlp.x_l[j];
            } else {
                w_of_x[j] = Some(free.len());
                free.push(j);
            }
        }
        let nf = free.len();
        let mut slack_of_row = vec![None; m_g];
        let mut n_s = 0;
        for i in 0..m_g {
            if nlp.g_kind[i] != BoundKind::Fixed {
                slack_of_row[i] = Some(nf + n_s);
                n_s += 1;
            }
        }
        let mut lower = Vec::with_capacity(nf + n_s);
        let mut upper = Vec::with_capacity(nf + n_s);
        for &j in &free {
            lower.push(relax(nlp.x_l[j], -1.0, opts));
            upper.push(relax(nlp.x_u[j], 1.0, opts));
        }
        // Slack bounds are filled by `set_scaling` (they are scaled).
        lower.resize(nf + n_s, f64::NEG_INFINITY);
        upper.resize(nf + n_s, f64::INFINITY);
        let mut jac = Vec::new();
        let mut jac_src = Vec::new();
        for (k, &(r, c)) in nlp.jac.iter().enumerate() {
            if let Some(wc) = w_of_x[c] {
                jac.push((r, wc));
                jac_src.push(Some(k));
            }
        }
        for (i, s) in slack_of_row.iter().enumerate() {
            if let Some(s) = s {
                jac.push((i, *s));
                jac_src.push(None);
            }
        }
        // The pattern is a lower triangle and `w_of_x` is increasing: so is this one.
        let mut hess = Vec::new();
        let mut hess_src = Vec::new();
        for (k, &(r, c)) in nlp.hess.iter().enumerate() {
            if let (Some(wr), Some(wc)) = (w_of_x[r], w_of_x[c]) {
                hess.push((wr, wc));
                hess_src.push(k);
            }
        }
        let jac_len = nlp.jac.len();
        let hess_len = nlp.hess.len();
        let mut me = Reformulated {
            problem,
            data: nlp,
            free,
            w_of_x,
            slack_of_row,
            x_full,
            grad_buf: vec![0.0; n_x],
            lower,
            upper,
            jac,
            jac_src,
            jac_buf: vec![0.0; jac_len],
            hess,
            hess_src,
            hess_buf: vec![0.0; hess_len],
            lambda_buf: vec![0.0; m_g],
            scaling: Scaling::identity(m_g),
            stats: Statistics::default(),
        };
        me.set_scaling(Scaling::identity(m_g), opts);
        me
    }

    /// Installs scaling factors and the (scaled, relaxed) slack bounds.
    pub fn set_scaling(&mut self, s: Scaling, opts: &Options) {
        for i in 0..self.data.m {
            if let Some(k) = self.slack_of_row[i] {
                self.lower[k] = relax(s.g[i] * self.data.g_l[i], -1.0, opts);
                self.upper[k] = relax(s.g[i] * self.data.g_u[i], 1.0, opts);
            }
        }
        self.scaling = s;
    }

    /// Computes gradient-based scaling at the user point `x` (unscaled problem).
    pub fn compute_scaling(&mut self, x: &[f64], opts: &Options) -> Scaling {
        let t = Instant::now();
        let mut grad = vec![0.0; self.data.n];
        let gok = self.problem.gradient(x, &mut grad).is_ok() && grad.iter().all(|v| v.is_finite());
        let jok = self.problem.jacobian_values(x, &mut self.jac_buf).is_ok()
            && self.jac_buf.iter().all(|v| v.is_finite());
        self.stats.n_grad += 1;
        self.stats.n_jac += 1;
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        // Fixed variables do not count: their columns are not part of the problem solved.
        scaling::gradient_based(
            opts,
            gok.then_some(&grad[..]),
            jok.then_some((&self.data.jac[..], &self.jac_buf[..])),
            &self.w_of_x,
            self.data.m,
        )
    }

    /// w from a full x and the slack values (unscaled g).
    pub fn w_from_x(&self, x: &[f64], g: Option<&[f64]>, w: &mut [f64]) {
        for (k, &j) in self.free.iter().enumerate() {
            w[k] = x[j];
        }
        for i in 0..self.data.m {
            if let Some(k) = self.slack_of_row[i] {
                w[k] = g.map_or(0.0, |g| g[i] * self.scaling.g[i]);
            }
        }
    }

    /// The full x of a w.
    pub fn x_of_w(&self, w: &[f64]) -> Vec<f64> {
        let mut x = self.x_full.clone();
        for (k, &j) in self.free.iter().enumerate() {
            x[j] = w[k];
        }
        x
    }

    fn load(&mut self, w: &[f64]) {
        for (k, &j) in self.free.iter().enumerate() {
            self.x_full[j] = w[k];
        }
    }

    /// Unscaled g(x) at the full x (counted).
    pub fn eval_g_full(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        let t = Instant::now();
        self.stats.n_con += 1;
        let r = self.problem.constraints(x, g);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r?;
        finite(g, "g")
    }

    /// Unscaled f(x), gradient and Jacobian at the full x (counted), for final multipliers.
    pub fn eval_grad_jac_full(
        &mut self,
        x: &[f64],
        grad: &mut [f64],
        jac: &mut [f64],
    ) -> EvalResult {
        let t = Instant::now();
        self.stats.n_grad += 1;
        self.stats.n_jac += 1;
        let r = self
            .problem
            .gradient(x, grad)
            .and_then(|_| self.problem.jacobian_values(x, jac));
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r
    }

    /// Unscaled objective at a full x (counted).
    pub fn eval_f_full(&mut self, x: &[f64]) -> EvalResult<f64> {
        let t = Instant::now();
        self.stats.n_obj += 1;
        let r = self.problem.objective(x);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r
    }
}

impl<P: NlpProblem + ?Sized> Inner for Reformulated<'_, P> {
    fn n(&self) -> usize {
        self.lower.len()
    }
    fn m(&self) -> usize {
        self.data.m
    }
    fn lower(&self) -> &[f64] {
        &self.lower
    }
    fn upper(&self) -> &[f64] {
        &self.upper
    }
    fn f(&mut self, w: &[f64]) -> EvalResult<f64> {
        self.load(w);
        let t = Instant::now();
        self.stats.n_obj += 1;
        let r = self.problem.objective(&self.x_full);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        let f = r?;
        if f.is_finite() {
            Ok(self.scaling.f * f)
        } else {
            Err(EvalError("non-finite objective".into()))
        }
    }
    fn grad_f(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        self.load(w);
        let t = Instant::now();
        self.stats.n_grad += 1;
        let full = std::mem::take(&mut self.grad_buf);
        let mut full = full;
        let r = self.problem.gradient(&self.x_full, &mut full);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        let res = r.and_then(|_| {
            finite(&full[..self.data.n], "gradient")?;
            for (k, &j) in self.free.iter().enumerate() {
                out[k] = self.scaling.f * full[j];
            }
            for v in out[self.free.len()..].iter_mut() {
                *v = 0.0;
            }
            Ok(())
        });
        self.grad_buf = full;
        res
    }
    fn c(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        self.load(w);
        let t = Instant::now();
        self.stats.n_con += 1;
        let r = self.problem.constraints(&self.x_full, out);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r?;
        finite(out, "constraints")?;
        for i in 0..self.data.m {
            let gi = self.scaling.g[i] * out[i];
            out[i] = match self.slack_of_row[i] {
                Some(k) => gi - w[k],
                None => gi - self.scaling.g[i] * self.data.g_l[i],
            };
        }
        Ok(())
    }
    fn jac_pattern(&self) -> &[(usize, usize)] {
        &self.jac
    }
    fn jac_values(&mut self, w: &[f64], out: &mut [f64]) -> EvalResult {
        self.load(w);
        let t = Instant::now();
        self.stats.n_jac += 1;
        let r = self
            .problem
            .jacobian_values(&self.x_full, &mut self.jac_buf);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r?;
        finite(&self.jac_buf, "jacobian")?;
        for (k, src) in self.jac_src.iter().enumerate() {
            out[k] = match src {
                Some(s) => self.scaling.g[self.jac[k].0] * self.jac_buf[*s],
                None => -1.0,
            };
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
        self.load(w);
        for i in 0..self.data.m {
            self.lambda_buf[i] = y[i] * self.scaling.g[i];
        }
        let t = Instant::now();
        self.stats.n_hess += 1;
        let r = self.problem.hessian_values(
            &self.x_full,
            obj_factor * self.scaling.f,
            &self.lambda_buf,
            &mut self.hess_buf,
        );
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r?;
        finite(&self.hess_buf, "hessian")?;
        for (k, &s) in self.hess_src.iter().enumerate() {
            out[k] = self.hess_buf[s];
        }
        Ok(())
    }
    fn obj_scale(&self) -> f64 {
        self.scaling.f
    }
    fn intermediate(&mut self, info: &crate::problem::IterationInfo) -> bool {
        self.problem.intermediate(info)
    }
    fn unscaled_errors(&self, w: &[f64], r_d: &[f64], c: &[f64], compl: f64) -> (f64, f64, f64) {
        let sf = self.scaling.f;
        let nf = self.free.len();
        let mut du = max_abs(&r_d[..nf]) / sf;
        let mut pr = 0.0f64;
        for i in 0..self.data.m {
            let sg = self.scaling.g[i];
            match self.slack_of_row[i] {
                Some(k) => {
                    // Against the relaxed bounds, as Ipopt: with bound_relax_factor the
                    // iterates may legitimately sit 1e-8 |g_L| outside the original ones.
                    let g = c[i] + w[k];
                    pr = pr
                        .max((self.lower[k] - g) / sg)
                        .max((g - self.upper[k]) / sg);
                    du = du.max(r_d[k].abs() * sg / sf);
                }
                None => pr = pr.max(c[i].abs() / sg),
            }
        }
        (du, pr, compl / sf)
    }
}
