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

//!
//! One file per role: `oracle` (counted, checked evaluations), `step` (the linearisation,
//! the convexified model and the QP solve), `hessian` (positive-definiteness test, shift,
//! BFGS), `qp` (clarabel), `merit` (row weights, penalty, line search with second-order
//! correction), `restoration` (the feasibility restoration iteration) and `convergence`
//! (optimality error and termination tests). This file holds the main loop.

// Index loops read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

mod convergence;
mod hessian;
mod merit;
mod oracle;
mod qp;
mod restoration;
mod step;

use std::time::Instant;

pub use crate::options::{SqpHessian, SqpOptions};

use crate::options::{Algorithm, Options, Output};
use crate::problem::{IterationInfo, NlpProblem};
use crate::result::{Solution, Statistics, Status};
use crate::validated::{BoundKind, ValidatedNlp};
use crate::{KktCache, NlpError, WarmStart};
use convergence::kkt_error;
use hessian::{lagrangian_gradient_change, DampedBfgs, Shift};
use merit::{row_weights, weighted_norm_inf};
use oracle::{Oracle, Point};
use qp::{QpSolution, Side};
use restoration::Restoration;
use step::{Linearization, QpStep};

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

/// Solves the NLP with the SQP method: [`crate::solve_reusing`] with `opts.algorithm` set to
/// [`Algorithm::Sqp`].
///
/// Returns `Err` only for invalid options, problem data or start values; every solve that
/// runs returns a [`Solution`] whose [`Status`] says how it ended.
pub fn solve<P: NlpProblem + ?Sized>(
    problem: &mut P,
    opts: &Options,
    warm: Option<&WarmStart>,
) -> Result<Solution, NlpError> {
    let opts = Options {
        algorithm: Algorithm::Sqp,
        ..opts.clone()
    };
    crate::solve_reusing(problem, &opts, warm, &mut KktCache::default())
}

/// Runs the SQP on a validated problem (with validated options and warm start).
pub(crate) fn solve_validated<P: NlpProblem + ?Sized>(
    problem: &mut P,
    nlp: ValidatedNlp,
    opts: &Options,
    warm: Option<&WarmStart>,
) -> Solution {
    let x0 = nlp.x0.clone();
    let mut sqp = Sqp {
        settings: Settings::new(opts),
        started: Instant::now(),
        oracle: Oracle {
            p: problem,
            stats: Statistics::default(),
        },
        w: vec![1.0; nlp.m],
        data: nlp,
    };
    sqp.run(x0, warm)
}

struct Sqp<'p, P: ?Sized> {
    settings: Settings,
    started: Instant,
    oracle: Oracle<'p, P>,
    data: ValidatedNlp,
    /// The weight of each row's violation in the merit function (see [`row_weights`]).
    w: Vec<f64>,
}

/// Multiplier estimates with Ipopt's signs: `grad f + J' lambda - z_l + z_u = 0`.
#[derive(Clone)]
struct Multipliers {
    lambda: Vec<f64>,
    z_l: Vec<f64>,
    z_u: Vec<f64>,
}

impl Multipliers {
    /// A step of length `alpha` towards the QP's multipliers.
    fn step_towards(&mut self, s: &QpSolution, alpha: f64) {
        for (l, t) in self.lambda.iter_mut().zip(&s.lambda) {
            *l += alpha * (t - *l);
        }
        for (z, t) in self.z_l.iter_mut().zip(&s.z_l) {
            *z += alpha * (t - *z);
        }
        for (z, t) in self.z_u.iter_mut().zip(&s.z_u) {
            *z += alpha * (t - *z);
        }
    }
}

/// The rows and bounds predicted active (by the last QP), on which the convexification acts.
#[derive(Clone, Default)]
struct ActiveSet {
    rows: Vec<(usize, Side)>,
    bounds: Vec<(usize, Side)>,
}

/// The iterate and the state of the globalisation between iterations.
struct State {
    pt: Point,
    mult: Multipliers,
    /// The l1 penalty parameter `nu` of the merit function.
    nu: f64,
    /// The diagonal shift of the optimality phase's model.
    shift: Shift,
    /// The diagonal shift of the restoration phase's model.
    shift_r: Shift,
    bfgs: Option<DampedBfgs>,
    /// `Some` during the feasibility restoration phase.
    resto: Option<Restoration>,
    /// Equalities are always active: they seed the convexification before any QP ran.
    equalities: Vec<(usize, Side)>,
    active: ActiveSet,
    acceptable_count: usize,
    /// Consecutive iterations whose step grew: the acceptable level does not count on a flat
    /// plateau, where the steps grow geometrically as the shift decreases.
    growing: usize,
    last_dnorm: f64,
    /// Consecutive iterations without a step (the QP returns d = 0 to its accuracy).
    stalled: usize,
    /// Consecutive iterations whose first QP was unbounded at huge iterates.
    unbounded_streak: usize,
    /// The objective at the start, to tell an unbounded problem.
    f_start: f64,
}

impl State {
    /// Enters the restoration phase at the violation `l1_viol`.
    fn enter_restoration(&mut self, m: usize, l1_viol: f64) {
        self.resto = Some(Restoration::new(m, l1_viol));
        self.active = ActiveSet::default();
    }

    /// Back to the optimality phase with fresh multipliers and penalty.
    fn leave_restoration(&mut self, penalty_init: f64) {
        self.resto = None;
        self.mult.lambda.fill(0.0);
        self.mult.z_l.fill(0.0);
        self.mult.z_u.fill(0.0);
        self.nu = penalty_init;
        self.active = ActiveSet {
            rows: self.equalities.clone(),
            bounds: Vec::new(),
        };
    }
}

/// What an iteration decided.
enum Flow {
    /// On to the next iteration.
    Continue,
    /// The solve ends with this status after this many iterations.
    Stop(Status, usize),
}

/// One iteration's summary, for the log and the callback.
struct Report {
    iter: usize,
    restoration: bool,
    /// The objective the callback sees (the l1 violation in restoration).
    objective: f64,
    /// The objective at the iteration's start point, for the log.
    f: f64,
    err: [f64; 4],
    d_norm: f64,
    alpha: f64,
    nu: f64,
    regularization: f64,
    trials: usize,
    elastic: bool,
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// The main loop: test convergence, linearise, then one iteration of the restoration or
    /// the optimality phase.
    fn run(&mut self, x0: Vec<f64>, warm: Option<&WarmStart>) -> Solution {
        let mut st = match self.initialize(x0, warm) {
            Ok(st) => st,
            Err(sol) => return *sol,
        };
        self.log(format_args!(
            "iter    objective    inf_pr   inf_du   ||d||    alpha    nu       shift    ls"
        ));
        for iter in 0..=self.settings.max_iter {
            let err = kkt_error(&self.data, &st.pt, &st.mult);
            if let Some(status) = self.check_termination(&mut st, &err, iter) {
                return self.finish(status, &st.pt, &st.mult, iter);
            }
            let lin = self.linearize(&st.pt);
            let flow = match st.resto.take() {
                Some(resto) => self.restoration_iteration(&mut st, resto, &lin, &err, iter),
                None => self.optimality_iteration(&mut st, &lin, &err, iter),
            };
            if let Flow::Stop(status, iterations) = flow {
                return self.finish(status, &st.pt, &st.mult, iterations);
            }
        }
        let iters = self.settings.max_iter;
        self.finish(Status::MaxIterations, &st.pt, &st.mult, iters)
    }

    /// The start: `x0` inside its bounds, the functions and derivatives there, the row
    /// weights and the penalty. `Err` (a solution) when the start cannot be evaluated.
    fn initialize(
        &mut self,
        x0: Vec<f64>,
        warm: Option<&WarmStart>,
    ) -> Result<State, Box<Solution>> {
        let (n, m) = (self.data.n, self.data.m);
        let x0 = self.push_inside_bounds(x0, warm.is_some());
        let mult = match warm {
            Some(w) => Multipliers {
                lambda: w.lambda.clone(),
                z_l: w.z_l.clone(),
                z_u: w.z_u.clone(),
            },
            None => Multipliers {
                lambda: vec![0.0; m],
                z_l: vec![0.0; n],
                z_u: vec![0.0; n],
            },
        };
        let Some(pt) = self.eval(x0.clone(), true) else {
            let pt = Point {
                f: f64::NAN,
                g: vec![f64::NAN; m],
                grad: vec![f64::NAN; n],
                jac: vec![f64::NAN; self.data.jac.len()],
                x: x0,
            };
            return Err(Box::new(self.finish(
                Status::EvaluationError,
                &pt,
                &mult,
                0,
            )));
        };
        self.w = row_weights(m, &self.data.jac, &pt.jac);
        let nu = self
            .settings
            .penalty_init
            .max(weighted_norm_inf(&mult.lambda, &self.w) * 1.1);
        let equalities: Vec<(usize, Side)> = (0..m)
            .filter(|&i| self.data.g_kind[i] == BoundKind::Fixed)
            .map(|i| (i, Side::Both))
            .collect();
        Ok(State {
            f_start: pt.f,
            pt,
            mult,
            nu,
            shift: Shift { last: 0.0 },
            shift_r: Shift { last: 0.0 },
            bfgs: match self.settings.hessian {
                SqpHessian::DampedBfgs => Some(DampedBfgs::new(n)),
                SqpHessian::Exact => None,
            },
            resto: None,
            active: ActiveSet {
                rows: equalities.clone(),
                bounds: Vec::new(),
            },
            equalities,
            acceptable_count: 0,
            growing: 0,
            last_dnorm: f64::INFINITY,
            stalled: 0,
            unbounded_streak: 0,
        })
    }

    /// Ipopt's start: inside the bounds by bound_push (breaks the symmetry of starts on a
    /// bound, and follows Ipopt into the same basin). A warm start is kept as given
    /// (projected): an active-set method re-solves best from the previous active face.
    fn push_inside_bounds(&self, mut x0: Vec<f64>, warm: bool) -> Vec<f64> {
        let kappa = if warm { 0.0 } else { self.settings.bound_push };
        for j in 0..self.data.n {
            let (lo, hi) = (self.data.x_l[j], self.data.x_u[j]);
            let kind = self.data.x_kind[j];
            let mut x = x0[j].clamp(lo, hi);
            if kappa > 0.0 && kind.has_lower() && kind.has_upper() {
                let p_l = (kappa * lo.abs().max(1.0)).min(kappa * (hi - lo));
                let p_u = (kappa * hi.abs().max(1.0)).min(kappa * (hi - lo));
                x = x.clamp(lo + p_l, hi - p_u);
            } else if kappa > 0.0 && kind.has_lower() {
                x = x.max(lo + kappa * lo.abs().max(1.0));
            } else if kappa > 0.0 && kind.has_upper() {
                x = x.min(hi - kappa * hi.abs().max(1.0));
            }
            x0[j] = x;
        }
        x0
    }

    /// One iteration of the optimality phase: the model, the QP step (elastic if the
    /// linearisation is infeasible), the penalty, the line search on the merit, and the
    /// multiplier and Hessian updates.
    fn optimality_iteration(
        &mut self,
        st: &mut State,
        lin: &Linearization,
        err: &[f64; 4],
        iter: usize,
    ) -> Flow {
        let infeasible = lin.l1_viol > self.settings.tol;
        let model = self.model(
            &st.pt,
            1.0,
            &st.mult.lambda,
            st.bfgs.as_ref(),
            &mut st.shift,
            lin,
            &st.active,
        );
        let model = match model {
            Ok(model) => model,
            Err(why) => {
                self.log(format_args!("{why}"));
                return Flow::Stop(Status::EvaluationError, iter);
            }
        };
        let step = match self.qp_step(st, lin, &model, infeasible) {
            Ok(step) => step,
            Err(status) => return Flow::Stop(status, iter),
        };
        self.oracle.stats.time_linalg_s += lin.started.elapsed().as_secs_f64();
        let Some(QpStep { s, h, elastic }) = step else {
            if infeasible {
                self.log(format_args!("no progress on the violation: restoration"));
                st.enter_restoration(self.data.m, lin.l1_viol);
                return Flow::Continue;
            }
            return Flow::Stop(Status::Failed, iter);
        };
        let (phi0, dphi) = self.update_penalty(&mut st.nu, &st.pt, &s, &h, lin.l1_viol);

        let dnorm = norm_inf(&s.d);
        let no_step = dnorm <= 1e-14 * (1.0 + norm_inf(&st.pt.x)) || dphi >= 0.0;
        st.stalled = if no_step { st.stalled + 1 } else { 0 };
        if st.stalled >= 3 {
            // The QP keeps answering d = 0: x is as stationary as the QP can tell.
            let status = if err[0] <= self.settings.acceptable_tol {
                Status::SolvedToAcceptableLevel
            } else {
                Status::Failed
            };
            self.log(format_args!("no progress: the QP step is zero"));
            st.mult = Multipliers {
                lambda: s.lambda,
                z_l: s.z_l,
                z_u: s.z_u,
            };
            return Flow::Stop(status, iter);
        }
        let accepted = if no_step {
            // No descent left: x is stationary for the QP (to rounding); take the
            // multipliers and let the convergence test decide.
            Some(Accepted {
                pt: st.pt.clone(),
                alpha: 1.0,
                trials: 0,
            })
        } else {
            let qp = lin.qp(&h, &st.pt.grad, None, model.rho, &st.active);
            self.line_search(&st.pt, &s, Some(&qp), (1.0, st.nu), phi0, dphi)
        };
        let Some(accepted) = accepted else {
            if err[0] <= self.settings.acceptable_tol {
                self.log(format_args!("line search failed at an acceptable point"));
                return Flow::Stop(Status::SolvedToAcceptableLevel, iter);
            }
            if infeasible {
                self.log(format_args!("line search failed: restoration"));
                st.enter_restoration(self.data.m, lin.l1_viol);
                return Flow::Continue;
            }
            self.log(format_args!("line search failed"));
            return Flow::Stop(Status::Failed, iter);
        };

        // Accept the step: multipliers, Hessian approximation, active set.
        let alpha = accepted.alpha;
        let step: Vec<f64> = (0..self.data.n)
            .map(|j| accepted.pt.x[j] - st.pt.x[j])
            .collect();
        st.mult.step_towards(&s, alpha);
        let new_pt = accepted.pt;
        if let Some(b) = st.bfgs.as_mut() {
            let y = lagrangian_gradient_change(&self.data.jac, &st.pt, &new_pt, &st.mult.lambda);
            b.update(&step, &y);
        }
        st.active = ActiveSet {
            rows: s.active_rows,
            bounds: s.active_bounds,
        };
        st.growing = if dnorm > st.last_dnorm {
            st.growing + 1
        } else {
            0
        };
        st.last_dnorm = dnorm;
        let go_on = self.report(&Report {
            iter,
            restoration: false,
            objective: st.pt.f,
            f: st.pt.f,
            err: *err,
            d_norm: dnorm,
            alpha,
            nu: st.nu,
            regularization: model.delta.max(model.rho),
            trials: accepted.trials,
            elastic,
        });
        if !go_on {
            st.pt = new_pt;
            return Flow::Stop(Status::UserStop, iter + 1);
        }
        // Tiny steps while infeasible: the linearisation misleads; restore feasibility.
        if alpha < 1e-6 && infeasible {
            st.enter_restoration(self.data.m, lin.l1_viol);
        }
        st.pt = new_pt;
        Flow::Continue
    }

    /// Logs the iteration and calls the user's callback; `false` stops the solve.
    fn report(&mut self, r: &Report) -> bool {
        self.log(format_args!(
            "{:4}{}{:14.7e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:8.2e} {:3}{}",
            r.iter,
            if r.restoration { 'r' } else { ' ' },
            r.f,
            r.err[2],
            r.err[1],
            r.d_norm,
            r.alpha,
            r.nu,
            r.regularization,
            r.trials,
            if r.elastic { " elastic" } else { "" }
        ));
        let info = IterationInfo {
            iter: r.iter,
            restoration: r.restoration,
            objective: r.objective,
            inf_pr: r.err[2],
            inf_du: r.err[1],
            mu: 0.0,
            d_norm: r.d_norm,
            regularization: r.regularization,
            alpha_du: r.alpha,
            alpha_pr: r.alpha,
            ls_trials: r.trials,
        };
        self.oracle.p.intermediate(&info)
    }

    fn finish(
        &mut self,
        status: Status,
        pt: &Point,
        mult: &Multipliers,
        iterations: usize,
    ) -> Solution {
        let err = kkt_error(&self.data, pt, mult);
        let mut stats = self.oracle.stats.clone();
        stats.iterations = iterations;
        stats.time_total_s = self.started.elapsed().as_secs_f64();
        Solution {
            status,
            x: pt.x.clone(),
            g: pt.g.clone(),
            objective: pt.f,
            lambda: mult.lambda.clone(),
            z_l: mult.z_l.clone(),
            z_u: mult.z_u.clone(),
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
}

/// What a line search found.
struct Accepted {
    pt: Point,
    alpha: f64,
    trials: usize,
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
