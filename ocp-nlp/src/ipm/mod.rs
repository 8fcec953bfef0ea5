//! The primal-dual interior-point method with a filter line search of Wächter & Biegler,
//! *On the implementation of an interior-point filter line-search algorithm for large-scale
//! nonlinear programming*, Math. Prog. 106 (2006). One file per role:
//!
//! - [`nlp`]: the problem in the form `min f(w) s.t. c(w) = 0, w_L <= w <= w_U` (slacks,
//!   fixed variables, scaling, counting);
//! - [`iterate`]: the primal-dual iterate and the bounds; [`residuals`]: barrier function,
//!   residuals, optimality errors; [`kkt`]: the KKT system with inertia correction;
//! - [`line_search`]: the filter, the switching condition, Armijo, second-order correction;
//! - [`barrier`]: monotone and adaptive barrier updates; [`restoration`]: the feasibility
//!   restoration phase; [`convergence`]: termination tests; [`log`]: the iteration log.

mod barrier;
mod convergence;
mod iterate;
mod kkt;
mod line_search;
mod log;
mod nlp;
mod residuals;
mod restoration;
mod scaling;

use std::time::Instant;

use crate::options::{Options, WarmStartMu};
use crate::problem::NlpProblem;
use crate::result::{Solution, Statistics, Status};
use crate::validated::ValidatedNlp;
use crate::WarmStart;

use barrier::MuState;
use iterate::{Bounds, Iterate};
use kkt::Kkt;
use line_search::Filter;
use log::Log;
use nlp::{Inner, Reformulated};

/// Damping of one-sided bounds in the barrier function (Ipopt's kappa_d).
const KAPPA_D: f64 = 1e-5;

/// How a run of the main loop ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    Solved,
    Acceptable,
    MaxIter,
    MaxTime,
    Diverging,
    UserStop,
    Infeasible,
    EvalError,
    Failed,
    /// Restoration: the original filter accepts the point.
    RestoSuccess,
    /// Restoration: the restoration problem itself converged.
    RestoConverged,
}

impl Outcome {
    fn status(self) -> Status {
        match self {
            Outcome::Solved => Status::Solved,
            Outcome::Acceptable => Status::SolvedToAcceptableLevel,
            Outcome::MaxIter => Status::MaxIterations,
            Outcome::MaxTime => Status::MaxTime,
            Outcome::Diverging => Status::Diverging,
            Outcome::UserStop => Status::UserStop,
            Outcome::Infeasible => Status::LocallyInfeasible,
            Outcome::EvalError => Status::EvaluationError,
            Outcome::Failed | Outcome::RestoSuccess | Outcome::RestoConverged => Status::Failed,
        }
    }
}

/// What the last step did, for the log.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StepInfo {
    pub alpha_pr: f64,
    pub alpha_du: f64,
    pub d_norm: f64,
    pub ls: usize,
    pub tag: char,
    pub reg: f64,
}

/// The state of one interior-point run (the original problem or a restoration problem).
pub(crate) struct Ipm<'a> {
    prob: &'a mut dyn Inner,
    opts: &'a Options,
    n: usize,
    m: usize,
    b: Bounds,
    it: Iterate,
    f: f64,
    grad: Vec<f64>,
    c: Vec<f64>,
    jac: Vec<f64>,
    hess: Vec<f64>,
    sl: Vec<f64>,
    su: Vec<f64>,
    mu: f64,
    tau: f64,
    filter: Filter,
    filter_state: line_search::FilterResetState,
    kkt: Kkt,
    theta_max: f64,
    theta_min: f64,
    /// Global iteration counter (restoration iterations included).
    pub iter: usize,
    resto: bool,
    mu_state: MuState,
    start: Instant,
    acceptable_count: usize,
    tiny_step: bool,
    /// Iteration at which the last restoration phase ended (to detect a restoration loop).
    last_resto_end: Option<usize>,
    f_trial: f64,
    /// Consecutive soft restoration steps (0: not in the soft restoration phase).
    soft_resto: usize,
    /// The last step computation failed because no perturbation of the Hessian made it
    /// positive definite on the null space (curvature unbounded below).
    unbounded_curvature: bool,
    last: StepInfo,
    log: Log,
    // work vectors
    rhs: Vec<f64>,
    sol: Vec<f64>,
    dzl: Vec<f64>,
    dzu: Vec<f64>,
    sigma: Vec<f64>,
    w_trial: Vec<f64>,
    c_trial: Vec<f64>,
    grad_trial: Vec<f64>,
    jac_trial: Vec<f64>,
}

impl<'a> Ipm<'a> {
    /// Sets up a run from a primal-dual point; evaluates the functions there. `Err` means the
    /// evaluation failed at the start or the KKT pattern could not be analysed. `reuse`: the
    /// KKT analysis of an earlier run, taken if it fits this problem.
    #[allow(clippy::too_many_arguments)]
    fn new(
        prob: &'a mut dyn Inner,
        opts: &'a Options,
        b: Bounds,
        it: Iterate,
        mu: f64,
        resto: bool,
        iter: usize,
        start: Instant,
        reuse: Option<Kkt>,
    ) -> Result<Ipm<'a>, Outcome> {
        let n = prob.n();
        let m = prob.m();
        let (hp, jp) = (prob.hess_pattern(), prob.jac_pattern());
        let kkt = match reuse.filter(|k| k.fits(n, m, hp, jp, opts)) {
            Some(mut k) => {
                k.reset();
                k
            }
            None => Kkt::new(n, m, hp, jp, opts).map_err(|_| Outcome::Failed)?,
        };
        let nh = prob.hess_pattern().len();
        let nj = prob.jac_pattern().len();
        let mut ipm = Ipm {
            prob,
            opts,
            n,
            m,
            b,
            it,
            f: 0.0,
            grad: vec![0.0; n],
            c: vec![0.0; m],
            jac: vec![0.0; nj],
            hess: vec![0.0; nh],
            sl: vec![0.0; n],
            su: vec![0.0; n],
            mu,
            tau: opts.tau_min.max(1.0 - mu),
            filter: Filter::default(),
            filter_state: Default::default(),
            kkt,
            theta_max: 0.0,
            theta_min: 0.0,
            iter,
            resto,
            mu_state: MuState::new(opts),
            start,
            acceptable_count: 0,
            tiny_step: false,
            last_resto_end: None,
            f_trial: 0.0,
            soft_resto: 0,
            unbounded_curvature: false,
            last: StepInfo {
                tag: ' ',
                ..Default::default()
            },
            log: Log::new(opts),
            rhs: vec![0.0; n + m],
            sol: vec![0.0; n + m],
            dzl: vec![0.0; n],
            dzu: vec![0.0; n],
            sigma: vec![0.0; n],
            w_trial: vec![0.0; n],
            c_trial: vec![0.0; m],
            grad_trial: vec![0.0; n],
            jac_trial: vec![0.0; nj],
        };
        ipm.evaluate_current().map_err(|_| Outcome::EvalError)?;
        let theta0 = ipm.theta();
        ipm.theta_max = opts.theta_max_fact * theta0.max(1.0);
        ipm.theta_min = opts.theta_min_fact * theta0.max(1.0);
        ipm.mu_state.init(&ipm.b, &ipm.sl, &ipm.su, &ipm.it);
        Ok(ipm)
    }

    /// Evaluates f, grad f, c and J at the current w.
    fn evaluate_current(&mut self) -> crate::EvalResult {
        self.b.slacks(&self.it.w, &mut self.sl, &mut self.su);
        self.f = self.prob.f(&self.it.w)?;
        self.prob.c(&self.it.w, &mut self.c)?;
        self.evaluate_derivatives()
    }

    /// Evaluates grad f and J at the current w (f and c known).
    fn evaluate_derivatives(&mut self) -> crate::EvalResult {
        self.b.slacks(&self.it.w, &mut self.sl, &mut self.su);
        self.prob.grad_f(&self.it.w, &mut self.grad)?;
        self.prob.jac_values(&self.it.w, &mut self.jac)?;
        Ok(())
    }

    /// The main loop (Algorithm A of the paper). `exit` is set in a restoration run.
    fn run(&mut self, mut exit: Option<&mut restoration::RestoExit>) -> Outcome {
        loop {
            let e0 = self.errors(0.0);
            self.print_iteration(&e0);
            if !self.call_back(&e0) {
                return Outcome::UserStop;
            }
            if let Some(o) = self.check_termination(&e0) {
                return o;
            }
            self.update_barrier();
            if let Err(o) = self.compute_step() {
                if self.resto {
                    return o;
                }
                match self.restoration() {
                    Ok(()) => continue,
                    Err(o) => return o,
                }
            }
            match self.line_search() {
                Ok(()) => {}
                Err(Outcome::Failed) if !self.resto => match self.restoration() {
                    Ok(()) => continue,
                    Err(o) => return o,
                },
                Err(o) => return o,
            }
            self.iter += 1;
            if let Some(exit) = exit.as_deref_mut() {
                match self.restoration_exit_check(exit) {
                    Ok(true) => {
                        let e = self.errors(0.0);
                        self.print_iteration(&e);
                        return Outcome::RestoSuccess;
                    }
                    Ok(false) => {}
                    Err(_) => {}
                }
            }
        }
    }

    /// Evaluates the Hessian and solves for the Newton direction (with inertia correction);
    /// fills `sol = (dw, dy)`, `dzl`, `dzu`.
    fn compute_step(&mut self) -> Result<(), Outcome> {
        if self
            .prob
            .hess_values(&self.it.w, 1.0, &self.it.y, &mut self.hess)
            .is_err()
        {
            return Err(Outcome::EvalError);
        }
        self.barrier_gradient_into_rhs();
        for i in 0..self.n {
            let mut s = 0.0;
            if self.b.has_l[i] {
                s += self.it.zl[i] / self.sl[i];
            }
            if self.b.has_u[i] {
                s += self.it.zu[i] / self.su[i];
            }
            self.sigma[i] = s;
        }
        let hess = std::mem::take(&mut self.hess);
        let r = self.kkt.factor_and_solve(
            Some(&hess),
            &self.jac,
            &self.sigma,
            self.mu,
            self.opts,
            &self.rhs,
            &mut self.sol,
        );
        self.hess = hess;
        self.unbounded_curvature = matches!(r, Err(kkt::KktFailure::PerturbationTooLarge));
        if let Err(e) = r {
            self.log.message(&format!(
                "  (no search direction: {e:?}, last residual ratio {:e})",
                self.kkt.last_residual
            ));
            return Err(Outcome::Failed);
        }
        self.bound_multiplier_steps();
        Ok(())
    }

    /// `dz_L = mu / s_L - z_L - Sigma_L dw`, `dz_U = mu / s_U - z_U + Sigma_U dw`.
    fn bound_multiplier_steps(&mut self) {
        for i in 0..self.n {
            let dw = self.sol[i];
            self.dzl[i] = if self.b.has_l[i] {
                self.mu / self.sl[i] - self.it.zl[i] - self.it.zl[i] / self.sl[i] * dw
            } else {
                0.0
            };
            self.dzu[i] = if self.b.has_u[i] {
                self.mu / self.su[i] - self.it.zu[i] + self.it.zu[i] / self.su[i] * dw
            } else {
                0.0
            };
        }
    }

    /// Least-squares multipliers: `[I J'; J 0] [d; y] = [-(grad f - z_L + z_U); 0]`;
    /// discarded (set to 0) if larger than `constr_mult_init_max`.
    fn least_squares_multipliers(&mut self) {
        if self.m == 0 {
            return;
        }
        let n = self.n;
        for i in 0..n {
            self.rhs[i] = -(self.grad[i] - self.it.zl[i] + self.it.zu[i]);
        }
        for i in 0..self.m {
            self.rhs[n + i] = 0.0;
        }
        let ones = vec![1.0; n];
        let ok = self
            .kkt
            .factor_and_solve(
                None,
                &self.jac,
                &ones,
                self.mu,
                self.opts,
                &self.rhs,
                &mut self.sol,
            )
            .is_ok();
        self.kkt.delta_w_last = 0.0;
        let y = &self.sol[n..];
        if ok && nlp::max_abs(y) <= self.opts.constr_mult_init_max {
            self.it.y.copy_from_slice(y);
        } else {
            self.it.y.iter_mut().for_each(|v| *v = 0.0);
        }
    }

    fn call_back(&mut self, e: &residuals::Errors) -> bool {
        let info = crate::IterationInfo {
            iter: self.iter,
            restoration: self.resto,
            objective: self.f / self.prob.obj_scale(),
            inf_pr: e.unscaled_pr,
            inf_du: e.dual,
            mu: self.mu,
            d_norm: self.last.d_norm,
            regularization: self.last.reg,
            alpha_du: self.last.alpha_du,
            alpha_pr: self.last.alpha_pr,
            ls_trials: self.last.ls,
        };
        self.prob.intermediate(&info)
    }
}

/// Sets up the problem, runs the algorithm, and assembles the solution.
pub(crate) fn solve<P: NlpProblem + ?Sized>(
    problem: &mut P,
    nlp: ValidatedNlp,
    opts: &Options,
    warm: Option<&WarmStart>,
    cache: &mut KktCache,
) -> Solution {
    let start = Instant::now();
    let x0 = nlp.x0.clone();
    let mut nlp = Reformulated::new(problem, nlp, opts);
    let scaling = nlp.compute_scaling(&x0, opts);
    nlp.set_scaling(scaling, opts);
    let (b, it, mu0) = starting_point(&mut nlp, &x0, warm, opts);
    let run = run_original(&mut nlp, b, it, mu0, opts, warm.is_none(), cache, start);
    assemble_solution(&mut nlp, &run, start)
}

/// The starting iterate and barrier parameter: x pushed inside its bounds, slacks = g(x0)
/// pushed inside theirs, and the bound multipliers (`bound_mult_init_val`, or the warm
/// start's). A warm start with [`WarmStartMu::Complementarity`] starts at the average
/// complementarity of its unpushed point (see [`warm_mu`]) and pushes each distance to a
/// bound only up to `mu / z`, so that the pushes do not undo a previous optimum.
fn starting_point<P: NlpProblem + ?Sized>(
    nlp: &mut Reformulated<'_, P>,
    x0: &[f64],
    warm: Option<&WarmStart>,
    opts: &Options,
) -> (Bounds, Iterate, f64) {
    let m = nlp.data.m;
    let nw = nlp.n();
    let nf = nlp.free.len();
    let mut g0 = vec![0.0; m];
    let g_ok = nlp.eval_g_full(x0, &mut g0).is_ok();
    let mut w = vec![0.0; nw];
    nlp.w_from_x(x0, g_ok.then_some(&g0[..]), &mut w);
    let b = Bounds::new(nlp.lower(), nlp.upper());
    let mut it = Iterate {
        w,
        y: vec![0.0; m],
        zl: vec![0.0; nw],
        zu: vec![0.0; nw],
    };
    for i in 0..nw {
        if b.has_l[i] {
            it.zl[i] = opts.bound_mult_init_val;
        }
        if b.has_u[i] {
            it.zu[i] = opts.bound_mult_init_val;
        }
    }
    let mut mu0 = opts.mu_init;
    let Some(ws) = warm else {
        b.push_inside(&mut it.w, opts.bound_push, opts.bound_frac, 0..nf);
        b.push_inside(
            &mut it.w,
            opts.slack_bound_push,
            opts.slack_bound_frac,
            nf..nw,
        );
        return (b, it, mu0);
    };
    let k = opts.warm_start_bound_push;
    let mut centred = false;
    if opts.warm_start_mu == WarmStartMu::Complementarity {
        warm_multipliers(nlp, &b, ws, 0.0, &mut it);
        if let Some(mu) = warm_mu(&b, &it, opts) {
            mu0 = mu;
            centre_multipliers(&b, &mut it, mu0, opts.warm_start_mult_bound_push);
            let (zl, zu) = (&it.zl, &it.zu);
            let cap = |i: usize| (mu0 / zl[i], mu0 / zu[i]);
            b.push_inside_capped(&mut it.w, k, k, 0..nw, cap);
            centred = true;
        }
    }
    if !centred {
        warm_multipliers(nlp, &b, ws, opts.warm_start_mult_bound_push, &mut it);
        b.push_inside(&mut it.w, k, k, 0..nw);
    }
    (b, it, mu0)
}

/// Raises each bound multiplier of a warm start to at least `min(floor, mu / s)` (`floor`
/// where the distance `s` to the bound is 0): inactive bounds get their central value, not
/// the floor, so that their complementarity matches `mu`.
fn centre_multipliers(b: &Bounds, it: &mut Iterate, mu: f64, floor: f64) {
    let n = it.w.len();
    let (mut sl, mut su) = (vec![0.0; n], vec![0.0; n]);
    b.slacks(&it.w, &mut sl, &mut su);
    let lift = |z: &mut f64, s: f64| {
        let least = if s > 0.0 { floor.min(mu / s) } else { floor };
        *z = z.max(least);
    };
    for i in 0..n {
        if b.has_l[i] {
            lift(&mut it.zl[i], sl[i]);
        }
        if b.has_u[i] {
            lift(&mut it.zu[i], su[i]);
        }
    }
}

/// The warm start's multipliers in the scaled interior-point form, the bound multipliers
/// kept above `floor`.
fn warm_multipliers<P: NlpProblem + ?Sized>(
    nlp: &Reformulated<'_, P>,
    b: &Bounds,
    ws: &WarmStart,
    floor: f64,
    it: &mut Iterate,
) {
    let sf = nlp.scaling.f;
    for (k, &j) in nlp.free.iter().enumerate() {
        it.zl[k] = if b.has_l[k] {
            (ws.z_l[j] * sf).max(floor)
        } else {
            0.0
        };
        it.zu[k] = if b.has_u[k] {
            (ws.z_u[j] * sf).max(floor)
        } else {
            0.0
        };
    }
    for i in 0..nlp.data.m {
        let y = ws.lambda[i] * sf / nlp.scaling.g[i];
        it.y[i] = y;
        if let Some(k) = nlp.slack_of_row[i] {
            // dL/ds = -y - v_L + v_U = 0.
            it.zl[k] = if b.has_l[k] { (-y).max(floor) } else { 0.0 };
            it.zu[k] = if b.has_u[k] { y.max(floor) } else { 0.0 };
        }
    }
}

/// The barrier parameter matching a warm start: the average complementarity of `it` (a
/// distance to a bound counted as 0 where `w` is on it), within [the termination floor of
/// mu, `mu_init`]. `None` where there is nothing to match: no bounds, no bound multipliers
/// in the warm start, or a point outside its bounds (e.g. constraints added since the
/// previous solve, violated there, which need the larger `mu_init`). Measured: averaging
/// over the bounds met instead, and keeping the small mu with the violated ones, took the
/// refinement rounds of `thesis itee` (new check points, violated) from 100 to 135
/// iterations at N+1 = 15 and moved the robust variant to another optimum.
fn warm_mu(b: &Bounds, it: &Iterate, opts: &Options) -> Option<f64> {
    let n = it.w.len();
    let (mut sl, mut su) = (vec![0.0; n], vec![0.0; n]);
    b.slacks(&it.w, &mut sl, &mut su);
    let mut sum = 0.0;
    for i in 0..n {
        if b.has_l[i] {
            if sl[i] < 0.0 {
                return None;
            }
            sum += sl[i] * it.zl[i];
        }
        if b.has_u[i] {
            if su[i] < 0.0 {
                return None;
            }
            sum += su[i] * it.zu[i];
        }
    }
    let nb = b.n_l + b.n_u;
    let floor = barrier::mu_floor(opts);
    if nb == 0 || !sum.is_finite() || sum <= 0.0 {
        return None;
    }
    Some((sum / nb as f64).clamp(floor.min(opts.mu_init), opts.mu_init))
}

/// How the run on the original problem ended.
struct RunResult {
    outcome: Outcome,
    it: Iterate,
    iters: usize,
    kkt_time: f64,
    dual_unscaled: f64,
}

/// Runs the interior-point method on the original problem from `it` at barrier parameter
/// `mu0` (least-squares constraint multipliers first if `ls_multipliers`), with the KKT
/// analysis from `cache` and left there.
#[allow(clippy::too_many_arguments)]
fn run_original<P: NlpProblem + ?Sized>(
    nlp: &mut Reformulated<'_, P>,
    b: Bounds,
    it: Iterate,
    mu0: f64,
    opts: &Options,
    ls_multipliers: bool,
    cache: &mut KktCache,
    start: Instant,
) -> RunResult {
    let inner: &mut dyn Inner = nlp;
    let reuse = cache.0.take();
    match Ipm::new(inner, opts, b, it.clone(), mu0, false, 0, start, reuse) {
        Ok(mut ipm) => {
            if ls_multipliers {
                ipm.least_squares_multipliers();
            }
            ipm.log.header(
                ipm.n,
                ipm.m,
                ipm.prob.jac_pattern().len(),
                ipm.prob.hess_pattern().len(),
            );
            let outcome = ipm.run(None);
            let e = ipm.errors(0.0);
            ipm.log.footer(outcome, ipm.iter);
            let r = RunResult {
                outcome,
                it: ipm.it.clone(),
                iters: ipm.iter,
                kkt_time: ipm.kkt.time,
                dual_unscaled: e.unscaled_du,
            };
            cache.0 = Some(ipm.kkt);
            r
        }
        Err(outcome) => RunResult {
            outcome,
            it,
            iters: 0,
            kkt_time: 0.0,
            dual_unscaled: f64::NAN,
        },
    }
}

/// The KKT analysis (ordering, symbolic factorisation) of the last interior-point solve,
/// for the next solve of an NLP with the same structure: see [`crate::solve_reusing`].
#[derive(Default)]
pub struct KktCache(Option<Kkt>);

/// Unscales the final iterate into a [`Solution`].
fn assemble_solution<P: NlpProblem + ?Sized>(
    nlp: &mut Reformulated<'_, P>,
    run: &RunResult,
    start: Instant,
) -> Solution {
    let (n, m) = (nlp.data.n, nlp.data.m);
    let it = &run.it;
    let mut x = nlp.x_of_w(&it.w);
    // Ipopt's honor_original_bounds: undo the bound relaxation.
    for j in 0..n {
        x[j] = x[j].clamp(nlp.data.x_l[j], nlp.data.x_u[j]);
    }
    let sf = nlp.scaling.f;
    let mut g = vec![f64::NAN; m];
    let g_ok = nlp.eval_g_full(&x, &mut g).is_ok();
    let objective = nlp.eval_f_full(&x).unwrap_or(f64::NAN);
    let lambda: Vec<f64> = (0..m).map(|i| it.y[i] * nlp.scaling.g[i] / sf).collect();
    let mut z_l = vec![0.0; n];
    let mut z_u = vec![0.0; n];
    for (k, &j) in nlp.free.iter().enumerate() {
        z_l[j] = it.zl[k] / sf;
        z_u[j] = it.zu[k] / sf;
    }
    // Fixed variables: multipliers from the gradient of the Lagrangian.
    if nlp.free.len() < n {
        let pattern = nlp.data.jac.clone();
        let mut grad = vec![0.0; n];
        let mut jv = vec![0.0; pattern.len()];
        if nlp.eval_grad_jac_full(&x, &mut grad, &mut jv).is_ok() {
            for (k, &(r, c)) in pattern.iter().enumerate() {
                grad[c] += jv[k] * lambda[r];
            }
            for j in 0..n {
                if nlp.w_of_x[j].is_none() {
                    z_l[j] = grad[j].max(0.0);
                    z_u[j] = (-grad[j]).max(0.0);
                }
            }
        }
    }
    let mut viol = 0.0f64;
    for j in 0..n {
        viol = viol.max(nlp.data.x_l[j] - x[j]).max(x[j] - nlp.data.x_u[j]);
    }
    if g_ok {
        for i in 0..m {
            viol = viol.max(nlp.data.g_l[i] - g[i]).max(g[i] - nlp.data.g_u[i]);
        }
    } else {
        viol = f64::NAN;
    }
    let mut stats: Statistics = nlp.stats.clone();
    stats.iterations = run.iters;
    stats.time_linalg_s = run.kkt_time;
    stats.time_total_s = start.elapsed().as_secs_f64();
    Solution {
        status: run.outcome.status(),
        x,
        g,
        objective,
        lambda,
        z_l,
        z_u,
        constraint_violation: viol.max(0.0),
        dual_infeasibility: run.dual_unscaled,
        stats,
    }
}
