//! Line-search SQP with convex QP subproblems solved by clarabel.
//!
//! Each iteration solves
//!
//! ```text
//! min_d  grad f(x)' d + 1/2 d' B d
//! s.t.   g_L - g(x) <= J(x) d <= g_U - g(x),   x_L - x <= d <= x_U - x
//! ```
//!
//! where `B` is either the exact Hessian of the Lagrangian made positive definite or a damped
//! BFGS approximation ([`SqpHessian`]). The exact Hessian is convexified in two stages, both
//! tested by a sparse Cholesky factorisation with a small margin (no eigenvalues):
//! 1. augmented-Lagrangian terms `rho/2 (J_r d - t_r)^2 / |J_r|^2` on the equalities and on
//!    the rows and bounds active in the previous QP - zero on that active face, so the QP's
//!    solution is the exact-Hessian one whenever the active set is stable and the reduced
//!    Hessian is positive definite (this keeps Newton's local convergence on nonconvex
//!    problems, where the full-space Hessian is indefinite even at the solution);
//! 2. if that is not enough (negative curvature in the null space), an Ipopt-style diagonal
//!    shift `delta I` on top of a moderate `rho` (Wächter & Biegler 2006, Algorithm IC: the
//!    shift is remembered between iterations, decreased by 3 and increased by 8 or 100).
//!
//! The step is globalised by a backtracking line search on the weighted l1 merit function
//! `phi(x) = f(x) + nu * sum_i w_i viol_i(x)` (the weights `w_i` shrink the rows much larger
//! than the smallest, so one penalty fits badly scaled rows; see `row_weights`) with a
//! second-order correction against the Maratos
//! effect (Nocedal & Wright 2006, Algorithm 18.3 and Section 15.6); `nu` is raised at once to
//! the requirement of (18.36) and lowered towards it gradually (Powell's rule), so an early
//! large penalty does not throttle later steps. An infeasible linearisation switches to
//! elastic mode (Sl1QP: every row gets elastic variables with cost `nu w_i`). When that cannot
//! reduce the linearised violation, or the line search fails or takes tiny steps while the
//! iterate is infeasible, a feasibility restoration phase runs an SQP on the l1 violation
//! (the elastic QP with zero objective and the Hessian of `y' g`, `y` the elastic
//! multipliers); it ends when the violation has halved, or reports local infeasibility when
//! the violation is stationary (no first-order decrease left).
//!
//! Bounds on `x` hold at every iterate, so the model is never evaluated outside them; the
//! start is pushed inside its bounds like Ipopt's (`bound_push`), except for a warm start,
//! which is kept as given. The multipliers use Ipopt's signs (`f + lambda' g`, `z >= 0`), and
//! termination uses Ipopt's scaled optimality error with `tol` and the acceptable level
//! (which does not count on a plateau, where the steps keep growing).

// Index loops read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod hessian;
mod qp;

use std::time::Instant;

pub use crate::options::{SqpHessian, SqpOptions};

use crate::options::{Options, Output};
use crate::problem::{IterationInfo, NlpProblem};
use crate::result::{Solution, Statistics, Status};
use crate::{NlpError, WarmStart};
use hessian::{is_positive_definite, DampedBfgs, Shift};
use qp::{Qp, QpOutcome, QpSolution, Side, INF_BOUND};

/// The settings the SQP reads, gathered from [`Options`].
struct Settings {
    tol: f64,
    acceptable_tol: f64,
    acceptable_iter: usize,
    max_iter: usize,
    max_wall_time: f64,
    print_level: u8,
    output: Output,
    hessian: SqpHessian,
    qp_tol: f64,
    armijo: f64,
    penalty_init: f64,
    penalty_max: f64,
    second_order_correction: bool,
    bound_push: f64,
    diverging_iterates_tol: f64,
}

impl Settings {
    fn new(o: &Options) -> Self {
        Self {
            tol: o.tol,
            acceptable_tol: o.acceptable_tol,
            acceptable_iter: if o.acceptable_iter == 0 {
                usize::MAX
            } else {
                o.acceptable_iter
            },
            max_iter: o.max_iter,
            max_wall_time: o.max_wall_time,
            print_level: o.print_level,
            output: o.output.clone(),
            hessian: o.sqp.hessian,
            qp_tol: o.sqp.qp_tol,
            armijo: o.sqp.armijo,
            penalty_init: o.sqp.penalty_init,
            penalty_max: o.sqp.penalty_max,
            second_order_correction: o.sqp.second_order_correction,
            bound_push: o.bound_push.min(0.49),
            diverging_iterates_tol: o.diverging_iterates_tol,
        }
    }
}

/// The problem's fixed data, validated.
struct Data {
    n: usize,
    m: usize,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    jac: Vec<(usize, usize)>,
    hess: Vec<(usize, usize)>,
    /// The weight of each row's violation in the merit function (see [`row_weights`]).
    w: Vec<f64>,
}

fn read_data<P: NlpProblem + ?Sized>(p: &P) -> Result<Data, NlpError> {
    let (n, m) = (p.n(), p.m());
    let mut d = Data {
        n,
        m,
        x_l: vec![f64::NEG_INFINITY; n],
        x_u: vec![f64::INFINITY; n],
        g_l: vec![f64::NEG_INFINITY; m],
        g_u: vec![f64::INFINITY; m],
        jac: p.jacobian_structure(),
        hess: p.hessian_structure(),
        w: vec![1.0; m],
    };
    p.bounds(&mut d.x_l, &mut d.x_u, &mut d.g_l, &mut d.g_u);
    let check = |kind: &'static str, lo: &[f64], hi: &[f64]| {
        for (index, (&l, &h)) in lo.iter().zip(hi).enumerate() {
            if l.is_nan() || h.is_nan() || l > h || l >= INF_BOUND || h <= -INF_BOUND {
                return Err(NlpError::InconsistentBounds {
                    kind,
                    index,
                    lower: l,
                    upper: h,
                });
            }
        }
        Ok(())
    };
    check("variable", &d.x_l, &d.x_u)?;
    check("constraint", &d.g_l, &d.g_u)?;
    if let Some((index, &(row, col))) = d
        .jac
        .iter()
        .enumerate()
        .find(|(_, &(r, c))| r >= m || c >= n)
    {
        return Err(NlpError::BadPattern {
            what: "jacobian",
            index,
            row,
            col,
        });
    }
    if let Some((index, &(row, col))) = d
        .hess
        .iter()
        .enumerate()
        .find(|(_, &(r, c))| r >= n || c > r)
    {
        return Err(NlpError::BadPattern {
            what: "hessian",
            index,
            row,
            col,
        });
    }
    Ok(d)
}

/// Counting, timing, finiteness-checking wrapper of the callbacks.
struct Oracle<'p, P: ?Sized> {
    p: &'p mut P,
    stats: Statistics,
}

impl<P: NlpProblem + ?Sized> Oracle<'_, P> {
    fn timed<T>(&mut self, f: impl FnOnce(&mut P) -> Option<T>) -> Option<T> {
        let t = Instant::now();
        let r = f(self.p);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r
    }
    fn objective(&mut self, x: &[f64]) -> Option<f64> {
        self.stats.n_obj += 1;
        self.timed(|p| p.objective(x).ok().filter(|v| v.is_finite()))
    }
    fn gradient(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_grad += 1;
        self.timed(|p| p.gradient(x, out).ok())
            .filter(|_| all_finite(out))
    }
    fn constraints(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_con += 1;
        self.timed(|p| p.constraints(x, out).ok())
            .filter(|_| all_finite(out))
    }
    fn jacobian(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_jac += 1;
        self.timed(|p| p.jacobian_values(x, out).ok())
            .filter(|_| all_finite(out))
    }
    fn hessian(&mut self, x: &[f64], sigma: f64, lambda: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_hess += 1;
        self.timed(|p| p.hessian_values(x, sigma, lambda, out).ok())
            .filter(|_| all_finite(out))
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The weighted l1 violation `sum w_i v_i` and the max-norm violation `max v_i` of
/// `g_L <= g <= g_U`.
fn violation(g: &[f64], d: &Data) -> (f64, f64) {
    let mut l1 = 0.0;
    let mut inf: f64 = 0.0;
    for i in 0..g.len() {
        let v = (d.g_l[i] - g[i]).max(g[i] - d.g_u[i]).max(0.0);
        l1 += d.w[i] * v;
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
fn row_weights(m: usize, jac: &[(usize, usize)], values: &[f64]) -> Vec<f64> {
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
fn row_max_abs(m: usize, entries: impl Iterator<Item = (usize, f64)>) -> Vec<f64> {
    let mut norm = vec![0.0f64; m];
    for (i, v) in entries {
        norm[i] = norm[i].max(v.abs());
    }
    norm
}

/// `max_i |lambda_i| / w_i`: the penalty that makes the weighted l1 merit exact.
fn weighted_norm_inf(lambda: &[f64], w: &[f64]) -> f64 {
    lambda
        .iter()
        .zip(w)
        .fold(0.0, |a, (l, w)| a.max(l.abs() / w))
}

/// A sparse matrix as `(row, col, value)` triplets.
type Triplets = Vec<(usize, usize, f64)>;

/// `B d` for `B` given by its lower triangle.
fn sym_mul(lower: &[(usize, usize, f64)], d: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; d.len()];
    for &(i, j, v) in lower {
        out[i] += v * d[j];
        if i != j {
            out[j] += v * d[i];
        }
    }
    out
}

/// One primal point with everything evaluated there.
#[derive(Clone)]
struct Point {
    x: Vec<f64>,
    f: f64,
    g: Vec<f64>,
    grad: Vec<f64>,
    jac: Vec<f64>,
}

/// The optimality error, Ipopt style: (scaled total, dual infeasibility, primal, compl).
fn kkt_error(d: &Data, pt: &Point, lambda: &[f64], z_l: &[f64], z_u: &[f64]) -> [f64; 4] {
    let mut r = pt.grad.clone();
    for (k, &(i, j)) in d.jac.iter().enumerate() {
        r[j] += pt.jac[k] * lambda[i];
    }
    for j in 0..d.n {
        r[j] += z_u[j] - z_l[j];
    }
    let dual = norm_inf(&r);
    let primal = violation(&pt.g, d).1;
    let mut compl: f64 = 0.0;
    for i in 0..d.m {
        let l = lambda[i];
        if d.g_l[i] == d.g_u[i] {
            continue;
        }
        let c = if l > 0.0 {
            if d.g_u[i] < INF_BOUND {
                l * (d.g_u[i] - pt.g[i]).abs()
            } else {
                l
            }
        } else if l < 0.0 {
            if d.g_l[i] > -INF_BOUND {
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
        if d.x_l[j] > -INF_BOUND {
            compl = compl.max(z_l[j] * (pt.x[j] - d.x_l[j]));
        } else {
            compl = compl.max(z_l[j].abs());
        }
        if d.x_u[j] < INF_BOUND {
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

/// Solves the NLP with the SQP method (the `Algorithm::Sqp` arm of [`crate::solve`]).
///
/// Returns `Err` only for invalid options, problem data or start values; every solve that
/// runs returns a [`Solution`] whose [`Status`] says how it ended.
pub fn solve<P: NlpProblem + ?Sized>(
    problem: &mut P,
    opts: &Options,
    warm: Option<&WarmStart>,
) -> Result<Solution, NlpError> {
    opts.validate()?;
    opts.sqp.validate()?;
    let data = read_data(problem)?;
    let (n, m) = (data.n, data.m);
    let mut x0 = vec![0.0; n];
    match warm {
        Some(ws) => {
            for (what, v, len) in [
                ("x", &ws.x, n),
                ("lambda", &ws.lambda, m),
                ("z_l", &ws.z_l, n),
                ("z_u", &ws.z_u, n),
            ] {
                if v.len() != len {
                    return Err(NlpError::DimensionMismatch {
                        what,
                        expected: len,
                        got: v.len(),
                    });
                }
                if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                    return Err(NlpError::NonFiniteStart { what, index });
                }
            }
            x0.copy_from_slice(&ws.x);
        }
        None => problem.initial_point(&mut x0),
    }
    if let Some(index) = x0.iter().position(|x| !x.is_finite()) {
        return Err(NlpError::NonFiniteStart { what: "x", index });
    }
    let mut sqp = Sqp {
        settings: Settings::new(opts),
        started: Instant::now(),
        oracle: Oracle {
            p: problem,
            stats: Statistics::default(),
        },
        data,
    };
    Ok(sqp.run(x0, warm))
}

struct Sqp<'p, P: ?Sized> {
    settings: Settings,
    started: Instant,
    oracle: Oracle<'p, P>,
    data: Data,
}

/// What a line search found.
struct Accepted {
    pt: Point,
    alpha: f64,
    trials: usize,
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// Evaluates f, g (and, if `derivs`, grad and J) at `x`.
    fn eval(&mut self, x: Vec<f64>, derivs: bool) -> Option<Point> {
        let d = &self.data;
        let mut pt = Point {
            f: 0.0,
            g: vec![0.0; d.m],
            grad: vec![0.0; d.n],
            jac: vec![0.0; d.jac.len()],
            x,
        };
        pt.f = self.oracle.objective(&pt.x)?;
        self.oracle.constraints(&pt.x, &mut pt.g)?;
        if derivs {
            self.derivs(&mut pt)?;
        }
        Some(pt)
    }

    fn derivs(&mut self, pt: &mut Point) -> Option<()> {
        self.oracle.gradient(&pt.x, &mut pt.grad)?;
        self.oracle.jacobian(&pt.x, &mut pt.jac)
    }

    fn jac_rows(&self, pt: &Point) -> Vec<Vec<(usize, f64)>> {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); self.data.m];
        for (k, &(i, j)) in self.data.jac.iter().enumerate() {
            rows[i].push((j, pt.jac[k]));
        }
        for row in &mut rows {
            row.sort_unstable_by_key(|e| e.0);
            row.dedup_by(|b, a| {
                if a.0 == b.0 {
                    a.1 += b.1;
                    true
                } else {
                    false
                }
            });
        }
        rows
    }

    fn finish(
        &mut self,
        status: Status,
        pt: &Point,
        lambda: Vec<f64>,
        z_l: Vec<f64>,
        z_u: Vec<f64>,
        iterations: usize,
    ) -> Solution {
        let err = kkt_error(&self.data, pt, &lambda, &z_l, &z_u);
        let mut stats = self.oracle.stats.clone();
        stats.iterations = iterations;
        stats.time_total_s = self.started.elapsed().as_secs_f64();
        Solution {
            status,
            x: pt.x.clone(),
            g: pt.g.clone(),
            objective: pt.f,
            lambda,
            z_l,
            z_u,
            constraint_violation: err[2],
            dual_infeasibility: err[1],
            stats,
        }
    }

    fn log(&self, line: std::fmt::Arguments<'_>) {
        if self.settings.print_level >= 5 {
            match &self.settings.output {
                Output::Stderr => eprintln!("{line}"),
                Output::Buffer(buf) => {
                    if let Ok(mut b) = buf.lock() {
                        b.push_str(&line.to_string());
                        b.push('\n');
                    }
                }
            }
        }
    }

    /// The QP Hessian at `pt`: the Hessian of `sigma f + lambda' g` (or the BFGS matrix),
    /// convexified. Returns the lower triangle with the shift included, and `rho`.
    /// `Err(())` when the Hessian cannot be evaluated or made definite.
    #[allow(clippy::too_many_arguments)]
    fn model(
        &mut self,
        pt: &Point,
        sigma: f64,
        lambda: &[f64],
        bfgs: Option<&DampedBfgs>,
        shift: &mut Shift,
        jac_rows: &[Vec<(usize, f64)>],
        bounds: [&[f64]; 4],
        active_rows: &[(usize, Side)],
        active_bounds: &[(usize, Side)],
    ) -> Result<(Triplets, f64, f64), String> {
        let n = self.data.n;
        let h: Vec<(usize, usize, f64)> = match bfgs {
            Some(b) => return Ok((b.lower(), 0.0, 0.0)),
            None if sigma == 0.0 && self.settings.hessian == SqpHessian::DampedBfgs => Vec::new(),
            None => {
                let mut vals = vec![0.0; self.data.hess.len()];
                if self
                    .oracle
                    .hessian(&pt.x, sigma, lambda, &mut vals)
                    .is_none()
                {
                    return Err("the Hessian evaluation failed at an accepted point".into());
                }
                self.data
                    .hess
                    .iter()
                    .zip(vals)
                    .map(|(&(i, j), v)| (i, j, v))
                    .collect()
            }
        };
        if is_positive_definite(n, &h) {
            return Ok((h, 0.0, 0.0));
        }
        // Without second derivatives (BFGS restoration) B is a pure proximal term.
        let no_curvature = h.is_empty();
        let [c_lo, c_hi, d_lo, d_hi] = bounds;
        let with_rho = |rho: f64| {
            let probe = Qp {
                hess: &h,
                grad: &pt.grad,
                jac_rows,
                c_lo,
                c_hi,
                d_lo,
                d_hi,
                elastic: None,
                row_weights: &self.data.w,
                rho,
                active_rows,
                active_bounds,
            };
            let mut hh = h.clone();
            let mut gg = pt.grad.clone();
            qp::convexify_terms(&probe, &mut hh, &mut gg);
            hh
        };
        // The shift is applied on top of a moderate rho, so that it only has to fix the
        // curvature the active constraints cannot (negative curvature in their null space).
        let mut rho_shift = 0.0;
        if !no_curvature && (!active_rows.is_empty() || !active_bounds.is_empty()) {
            let hmax = h.iter().fold(1.0f64, |a, t| a.max(t.2.abs()));
            for k in 0..5 {
                let rho = hmax * 10f64.powi(k);
                if is_positive_definite(n, &with_rho(rho)) {
                    return Ok((h, rho, 0.0));
                }
            }
            rho_shift = hmax * 10.0;
        }
        let base = with_rho(rho_shift);
        let delta = shift
            .find(|dl| {
                let mut t = base.clone();
                t.extend((0..n).map(|j| (j, j, dl)));
                is_positive_definite(n, &t)
            })
            .ok_or_else(|| "no shift makes the Hessian definite".to_string())?;
        let mut h = h;
        h.extend((0..n).map(|j| (j, j, delta)));
        Ok((h, rho_shift, delta))
    }

    /// Solves the QP; an unbounded answer (numerical, from a tiny shift) is retried with a
    /// larger shift. Returns the outcome, the Hessian used, and whether the first attempt
    /// was unbounded.
    fn qp_with_retries(&self, qp: &Qp<'_>) -> (QpOutcome, Vec<(usize, usize, f64)>, bool) {
        let n = self.data.n;
        let mut h = qp.hess.to_vec();
        let mut extra = 0.0;
        let mut first_unbounded = false;
        for attempt in 0..4 {
            let out = qp::solve(&Qp { hess: &h, ..*qp }, self.settings.qp_tol);
            match out {
                QpOutcome::Unbounded => {
                    first_unbounded |= attempt == 0;
                    extra = (extra * 100.0f64).max(1e-4);
                    h = qp.hess.to_vec();
                    h.extend((0..n).map(|j| (j, j, extra)));
                }
                other => return (other, h, first_unbounded),
            }
        }
        (QpOutcome::Unbounded, h, first_unbounded)
    }

    fn run(&mut self, mut x0: Vec<f64>, warm: Option<&WarmStart>) -> Solution {
        let (n, m) = (self.data.n, self.data.m);
        // Ipopt's start: inside the bounds by bound_push (breaks the symmetry of starts
        // on a bound, and follows Ipopt into the same basin).
        // A warm start is kept as given (projected): an active-set method re-solves best
        // from the previous active face.
        let kappa = if warm.is_some() {
            0.0
        } else {
            self.settings.bound_push
        };
        for j in 0..n {
            let (lo, hi) = (self.data.x_l[j], self.data.x_u[j]);
            let mut x = x0[j].clamp(lo, hi);
            if kappa > 0.0 && lo > -INF_BOUND && hi < INF_BOUND {
                let p_l = (kappa * lo.abs().max(1.0)).min(kappa * (hi - lo));
                let p_u = (kappa * hi.abs().max(1.0)).min(kappa * (hi - lo));
                x = x.clamp(lo + p_l, hi - p_u);
            } else if kappa > 0.0 && lo > -INF_BOUND {
                x = x.max(lo + kappa * lo.abs().max(1.0));
            } else if kappa > 0.0 && hi < INF_BOUND {
                x = x.min(hi - kappa * hi.abs().max(1.0));
            }
            x0[j] = x;
        }
        let mut lambda = warm.map_or(vec![0.0; m], |w| w.lambda.clone());
        let mut z_l = warm.map_or(vec![0.0; n], |w| w.z_l.clone());
        let mut z_u = warm.map_or(vec![0.0; n], |w| w.z_u.clone());
        let Some(mut pt) = self.eval(x0.clone(), true) else {
            let pt = Point {
                f: f64::NAN,
                g: vec![f64::NAN; m],
                grad: vec![f64::NAN; n],
                jac: vec![f64::NAN; self.data.jac.len()],
                x: x0,
            };
            return self.finish(Status::EvaluationError, &pt, lambda, z_l, z_u, 0);
        };
        let f_start = pt.f;
        self.data.w = row_weights(m, &self.data.jac, &pt.jac);
        let mut nu = self
            .settings
            .penalty_init
            .max(weighted_norm_inf(&lambda, &self.data.w) * 1.1);
        let mut shift = Shift { last: 0.0 };
        let mut bfgs = match self.settings.hessian {
            SqpHessian::DampedBfgs => Some(DampedBfgs::new(n)),
            SqpHessian::Exact => None,
        };
        // Feasibility restoration: the multipliers of the violation problem and the
        // violation at entry.
        let mut resto: Option<(Vec<f64>, f64)> = None;
        let mut shift_r = Shift { last: 0.0 };
        // Equalities are always active: they seed the convexification before any QP ran.
        let equalities: Vec<(usize, Side)> = (0..m)
            .filter(|&i| self.data.g_l[i] == self.data.g_u[i])
            .map(|i| (i, Side::Both))
            .collect();
        let mut active_rows = equalities.clone();
        let mut active_bounds: Vec<(usize, Side)> = Vec::new();
        let mut acceptable_count = 0usize;
        // Consecutive iterations whose step grew: the acceptable level does not count on
        // a flat plateau, where the steps grow geometrically as the shift decreases.
        let mut growing = 0usize;
        let mut last_dnorm = f64::INFINITY;
        // Consecutive iterations without a step (the QP returns d = 0 to its accuracy).
        let mut stalled = 0usize;
        let mut unbounded_streak = 0usize;
        self.log(format_args!(
            "iter    objective    inf_pr   inf_du   ||d||    alpha    nu       shift    ls"
        ));

        for iter in 0..=self.settings.max_iter {
            let err = kkt_error(&self.data, &pt, &lambda, &z_l, &z_u);
            if resto.is_none() {
                if err[0] <= self.settings.tol {
                    return self.finish(Status::Solved, &pt, lambda, z_l, z_u, iter);
                }
                if err[0] <= self.settings.acceptable_tol && growing < 3 {
                    acceptable_count += 1;
                    if acceptable_count >= self.settings.acceptable_iter {
                        let s = Status::SolvedToAcceptableLevel;
                        return self.finish(s, &pt, lambda, z_l, z_u, iter);
                    }
                } else {
                    acceptable_count = 0;
                }
            }
            let stop = if iter == self.settings.max_iter {
                Some(Status::MaxIterations)
            } else if self.started.elapsed().as_secs_f64() > self.settings.max_wall_time {
                Some(Status::MaxTime)
            } else if norm_inf(&pt.x) > self.settings.diverging_iterates_tol
                || pt.f < -self.settings.diverging_iterates_tol
                || (norm_inf(&pt.x) > 1e10 && pt.f < f_start - 1e10 * f_start.abs().max(1.0))
            {
                // Huge iterates along which the objective fell by orders of magnitude: the
                // problem is unbounded below (the shift keeps each step finite, so the
                // iterates may grow only linearly and never reach diverging_iterates_tol).
                Some(Status::Diverging)
            } else {
                None
            };
            if let Some(status) = stop {
                return self.finish(status, &pt, lambda, z_l, z_u, iter);
            }

            let t_la = Instant::now();
            let jac_rows = self.jac_rows(&pt);
            let row_w = self.data.w.clone();
            let c_lo: Vec<f64> = (0..m).map(|i| self.data.g_l[i] - pt.g[i]).collect();
            let c_hi: Vec<f64> = (0..m).map(|i| self.data.g_u[i] - pt.g[i]).collect();
            let d_lo: Vec<f64> = (0..n).map(|j| self.data.x_l[j] - pt.x[j]).collect();
            let d_hi: Vec<f64> = (0..n).map(|j| self.data.x_u[j] - pt.x[j]).collect();
            let bounds = [&c_lo[..], &c_hi[..], &d_lo[..], &d_hi[..]];
            let (l1_viol, _) = violation(&pt.g, &self.data);
            let infeasible = l1_viol > self.settings.tol;

            if let Some((lambda_r, viol_entry)) = resto.as_mut() {
                // Restoration: a Newton-type SQP on the l1 violation (elastic QP with zero
                // objective gradient, Hessian of lambda_r' g).
                let zero = vec![0.0; n];
                let model = self.model(
                    &pt,
                    0.0,
                    lambda_r,
                    None,
                    &mut shift_r,
                    &jac_rows,
                    bounds,
                    &active_rows,
                    &active_bounds,
                );
                let (h, rho, delta) = match model {
                    Ok(v) => v,
                    Err(why) => {
                        self.log(format_args!("restoration: {why}"));
                        return self.finish(Status::Failed, &pt, lambda, z_l, z_u, iter);
                    }
                };
                let qp = Qp {
                    hess: &h,
                    grad: &zero,
                    jac_rows: &jac_rows,
                    c_lo: &c_lo,
                    c_hi: &c_hi,
                    d_lo: &d_lo,
                    d_hi: &d_hi,
                    elastic: Some(1.0),
                    row_weights: &row_w,
                    rho,
                    active_rows: &active_rows,
                    active_bounds: &active_bounds,
                };
                let (out, _, _) = self.qp_with_retries(&qp);
                self.oracle.stats.time_linalg_s += t_la.elapsed().as_secs_f64();
                let QpOutcome::Solved(s) = out else {
                    self.log(format_args!("restoration QP failed: {out:?}"));
                    return self.finish(Status::Failed, &pt, lambda, z_l, z_u, iter);
                };
                let pred = l1_viol - s.lin_viol;
                let dnorm = norm_inf(&s.d);
                // The QP's stationarity B d + J'y - z_l + z_u = 0: |B d| is the violation's
                // dual infeasibility at x with the QP's multipliers.
                let stationary = norm_inf(&sym_mul(&h, &s.d)) <= 1e-6 && pred <= 1e-4 * l1_viol;
                if stationary
                    || pred <= 1e-9 * l1_viol.max(1.0)
                    || dnorm <= 1e-12 * (1.0 + norm_inf(&pt.x))
                {
                    self.log(format_args!(
                        "the violation {l1_viol:e} is stationary: locally infeasible"
                    ));
                    return self.finish(Status::LocallyInfeasible, &pt, lambda, z_l, z_u, iter);
                }
                let Some(acc) = self.line_search(&pt, &s, None, (0.0, 1.0), l1_viol, -pred) else {
                    let status = if pred <= 1e-6 * l1_viol {
                        Status::LocallyInfeasible
                    } else {
                        Status::Failed
                    };
                    self.log(format_args!("restoration line search failed"));
                    return self.finish(status, &pt, lambda, z_l, z_u, iter);
                };
                lambda_r.clone_from(&s.lambda);
                if acc.alpha < 1.0 {
                    // A poor model: a larger proximal term next time (trust-region-like).
                    shift_r.last *= 10.0;
                }
                active_rows = s.active_rows;
                active_bounds = s.active_bounds;
                let viol_new = violation(&acc.pt.g, &self.data).0;
                self.log(format_args!(
                    "{iter:4}r{:14.7e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:3}",
                    pt.f,
                    err[2],
                    err[1],
                    dnorm,
                    acc.alpha,
                    nu,
                    delta.max(rho),
                    acc.trials,
                ));
                let info = IterationInfo {
                    iter,
                    restoration: true,
                    objective: l1_viol,
                    inf_pr: err[2],
                    inf_du: err[1],
                    mu: 0.0,
                    d_norm: dnorm,
                    regularization: delta.max(rho),
                    alpha_du: acc.alpha,
                    alpha_pr: acc.alpha,
                    ls_trials: acc.trials,
                };
                if !self.oracle.p.intermediate(&info) {
                    return self.finish(Status::UserStop, &acc.pt, lambda, z_l, z_u, iter + 1);
                }
                if viol_new <= 0.5 * *viol_entry || viol_new <= self.settings.tol {
                    // Back to the optimality phase with fresh multipliers and penalty.
                    resto = None;
                    lambda.fill(0.0);
                    z_l.fill(0.0);
                    z_u.fill(0.0);
                    nu = self.settings.penalty_init;
                    active_rows.clone_from(&equalities);
                    active_bounds.clear();
                }
                pt = acc.pt;
                continue;
            }

            // The optimality phase.
            let model = self.model(
                &pt,
                1.0,
                &lambda,
                bfgs.as_ref(),
                &mut shift,
                &jac_rows,
                bounds,
                &active_rows,
                &active_bounds,
            );
            let (h, rho, delta) = match model {
                Ok(v) => v,
                Err(why) => {
                    self.log(format_args!("{why}"));
                    return self.finish(Status::EvaluationError, &pt, lambda, z_l, z_u, iter);
                }
            };
            let mut qp = Qp {
                hess: &h,
                grad: &pt.grad,
                jac_rows: &jac_rows,
                c_lo: &c_lo,
                c_hi: &c_hi,
                d_lo: &d_lo,
                d_hi: &d_hi,
                elastic: None,
                row_weights: &row_w,
                rho,
                active_rows: &active_rows,
                active_bounds: &active_bounds,
            };
            let (out, h, first_unbounded) = self.qp_with_retries(&qp);
            if first_unbounded && norm_inf(&pt.x) > 1e10 {
                unbounded_streak += 1;
                if unbounded_streak >= 5 {
                    self.log(format_args!("huge iterates, unbounded linearisations"));
                    return self.finish(Status::Diverging, &pt, lambda, z_l, z_u, iter);
                }
            } else {
                unbounded_streak = 0;
            }
            qp.hess = &h;
            let mut elastic = false;
            let sol = match out {
                QpOutcome::Solved(s) => Some(s),
                other => {
                    // Sl1QP: elastic variables with the penalty as their cost.
                    self.log(format_args!("QP: {other:?}; elastic mode"));
                    elastic = true;
                    qp.elastic = Some(
                        nu.max(10.0 * weighted_norm_inf(&lambda, &self.data.w))
                            .max(1.0),
                    );
                    match self.qp_with_retries(&qp).0 {
                        QpOutcome::Solved(s)
                            if !infeasible || l1_viol - s.lin_viol > 1e-3 * l1_viol.max(1e-6) =>
                        {
                            nu = nu.max(qp.elastic.unwrap_or(nu));
                            Some(s)
                        }
                        _ => None,
                    }
                }
            };
            self.oracle.stats.time_linalg_s += t_la.elapsed().as_secs_f64();
            let Some(s) = sol else {
                if infeasible {
                    self.log(format_args!("no progress on the violation: restoration"));
                    resto = Some((vec![0.0; m], l1_viol));
                    active_rows.clear();
                    active_bounds.clear();
                    continue;
                }
                return self.finish(Status::Failed, &pt, lambda, z_l, z_u, iter);
            };

            // Penalty update (Nocedal & Wright (18.36)) and the merit's directional derivative.
            let gd = dot(&pt.grad, &s.d);
            // The curvature term counts only when positive (sigma of (18.36)): `h` lacks the
            // convexification terms, so `d' h d` may be negative, and the merit's
            // derivative `gd - nu * reduction` is negative only if `nu >= gd / reduction`.
            let dbd = dot(&sym_mul(&h, &s.d), &s.d).max(0.0);
            let reduction = l1_viol - s.lin_viol;
            let mut nu_req = weighted_norm_inf(&s.lambda, &self.data.w);
            if reduction > 0.0 && gd + 0.5 * dbd > 0.0 {
                nu_req = nu_req.max((gd + 0.5 * dbd) / (0.9 * reduction));
            }
            // Raised to the requirement at once, lowered towards it gradually (Powell's
            // rule): a penalty inflated early on would otherwise throttle every later step.
            let target = (1.1 * nu_req).max(self.settings.penalty_init);
            nu = if nu < target {
                target.min(self.settings.penalty_max.max(nu))
            } else {
                0.5 * (nu + target)
            };
            let dphi = gd - nu * reduction;
            let phi0 = pt.f + nu * l1_viol;

            let dnorm = norm_inf(&s.d);
            let no_step = dnorm <= 1e-14 * (1.0 + norm_inf(&pt.x)) || dphi >= 0.0;
            stalled = if no_step { stalled + 1 } else { 0 };
            if stalled >= 3 {
                // The QP keeps answering d = 0: x is as stationary as the QP can tell.
                let status = if err[0] <= self.settings.acceptable_tol {
                    Status::SolvedToAcceptableLevel
                } else {
                    Status::Failed
                };
                self.log(format_args!("no progress: the QP step is zero"));
                return self.finish(status, &pt, s.lambda, s.z_l, s.z_u, iter);
            }
            let accepted = if no_step {
                // No descent left: x is stationary for the QP (to rounding); take the
                // multipliers and let the convergence test decide.
                Some(Accepted {
                    pt: pt.clone(),
                    alpha: 1.0,
                    trials: 0,
                })
            } else {
                self.line_search(&pt, &s, Some(&qp), (1.0, nu), phi0, dphi)
            };
            let Some(accepted) = accepted else {
                if err[0] <= self.settings.acceptable_tol {
                    self.log(format_args!("line search failed at an acceptable point"));
                    let status = Status::SolvedToAcceptableLevel;
                    return self.finish(status, &pt, lambda, z_l, z_u, iter);
                }
                if infeasible {
                    self.log(format_args!("line search failed: restoration"));
                    resto = Some((vec![0.0; m], l1_viol));
                    active_rows.clear();
                    active_bounds.clear();
                    continue;
                }
                self.log(format_args!("line search failed"));
                return self.finish(Status::Failed, &pt, lambda, z_l, z_u, iter);
            };
            let alpha = accepted.alpha;
            let step: Vec<f64> = (0..n).map(|j| accepted.pt.x[j] - pt.x[j]).collect();
            for i in 0..m {
                lambda[i] += alpha * (s.lambda[i] - lambda[i]);
            }
            for j in 0..n {
                z_l[j] += alpha * (s.z_l[j] - z_l[j]);
                z_u[j] += alpha * (s.z_u[j] - z_u[j]);
            }
            let new_pt = accepted.pt;
            if let Some(b) = bfgs.as_mut() {
                let mut y = vec![0.0; n];
                for j in 0..n {
                    y[j] = new_pt.grad[j] - pt.grad[j];
                }
                for (k, &(i, j)) in self.data.jac.iter().enumerate() {
                    y[j] += (new_pt.jac[k] - pt.jac[k]) * lambda[i];
                }
                b.update(&step, &y);
            }
            active_rows = s.active_rows;
            active_bounds = s.active_bounds;
            growing = if dnorm > last_dnorm { growing + 1 } else { 0 };
            last_dnorm = dnorm;
            self.log(format_args!(
                "{iter:4} {:14.7e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:3}{}",
                pt.f,
                err[2],
                err[1],
                dnorm,
                alpha,
                nu,
                delta.max(rho),
                accepted.trials,
                if elastic { " elastic" } else { "" }
            ));
            let info = IterationInfo {
                iter,
                restoration: false,
                objective: pt.f,
                inf_pr: err[2],
                inf_du: err[1],
                mu: 0.0,
                d_norm: dnorm,
                regularization: delta.max(rho),
                alpha_du: alpha,
                alpha_pr: alpha,
                ls_trials: accepted.trials,
            };
            if !self.oracle.p.intermediate(&info) {
                return self.finish(Status::UserStop, &new_pt, lambda, z_l, z_u, iter + 1);
            }
            // Tiny steps while infeasible: the linearisation misleads; restore feasibility.
            if alpha < 1e-6 && infeasible {
                resto = Some((vec![0.0; m], l1_viol));
                active_rows.clear();
                active_bounds.clear();
            }
            pt = new_pt;
        }
        let iters = self.settings.max_iter;
        self.finish(Status::MaxIterations, &pt, lambda, z_l, z_u, iters)
    }

    /// Backtracking Armijo search on the merit `w_f f + nu ||viol||_1` (weights
    /// `(w_f, nu)`), with one second-order correction when the full step is rejected (if a
    /// QP is given). Returns the accepted point with its derivatives, or `None` when the
    /// step shrinks to nothing.
    fn line_search(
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
        let merit = |p: &Point, d: &Data| w_f * p.f + nu * violation(&p.g, d).0;
        let trial_x = |alpha: f64, d: &[f64], data: &Data| -> Vec<f64> {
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
                .map_or(f64::INFINITY, |c| merit(c, &self.data));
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
                            if merit(&cs, &self.data) <= phi0 + eta * dphi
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
