//! Solving a model: transcription, NLP solve, extraction, verification, and the refinement loop.

use std::borrow::Cow;
use std::time::Instant;

use ocp_ad::{Expr, Function};
use ocp_core::ode::rk45;
use ocp_core::{At, Model, Ocp};
use ocp_nlp::{NlpProblem, WarmStart};
use serde::{Deserialize, Serialize};

use crate::error::TranscribeError;
use crate::grid::{Grid, Method};
use crate::nlp::{point_symbols, CheckPoint, KnotFunctions, RowKind, TranscribedNlp};
use crate::solution::{
    Multipliers, NlpData, OcpSolution, Round, Timings, Trajectory, Verification, Worst,
};

/// A transcription: method and number of knots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Transcription {
    /// The method.
    pub method: Method,
    /// Pseudospectral: `N + 1` points; local methods: mesh points (segments + 1).
    pub knots: usize,
}

impl Transcription {
    /// Chebyshev–Gauss–Lobatto pseudospectral with `N + 1 = n_points`.
    pub fn chebyshev_lobatto(n_points: usize) -> Self {
        Transcription {
            method: Method::ChebyshevLobatto,
            knots: n_points,
        }
    }

    /// Trapezoidal collocation with `knots` mesh points.
    pub fn trapezoidal(knots: usize) -> Self {
        Transcription {
            method: Method::Trapezoidal,
            knots,
        }
    }

    /// Hermite–Simpson collocation with `knots` mesh points (`2 knots - 1` grid points).
    pub fn hermite_simpson(knots: usize) -> Self {
        Transcription {
            method: Method::HermiteSimpson,
            knots,
        }
    }

    /// The grid of this transcription (an error for too few knots).
    pub(crate) fn grid(&self) -> Result<Grid, TranscribeError> {
        Grid::new(self.method, self.knots).ok_or(TranscribeError::TooFewKnots {
            method: self.method.name(),
            min: 2,
            got: self.knots,
        })
    }
}

/// Options of [`solve`].
#[derive(Debug, Clone)]
pub struct SolverOptions {
    /// Options of the NLP solver.
    pub nlp: ocp_nlp::Options,
    /// Check points imposed from the start on every path constraint, equally spaced.
    pub check_points: usize,
    /// Run the refinement loop (check points at the worst dense samples, then more knots).
    pub refine: bool,
    /// Tolerance of the dense verification (absolute, in the constraint's units).
    pub tolerance: f64,
    /// Tolerance of the dense verification for variable bounds, relative to the variable's
    /// scale (`Variable::scale`, e.g. the limit itself): a bound counts as met when its
    /// violation is at most `max(tolerance, bound_tolerance * scale)`. 0 (the default): the
    /// absolute `tolerance` alone. The reported violations are the raw ones either way.
    pub bound_tolerance: f64,
    /// Accepted dense violation of particular path constraints, instead of `tolerance`: each
    /// `(prefix, tol)` applies `tol` (absolute, in the constraint's units) to the path
    /// constraints whose name starts with `prefix` (the first match wins), e.g. 1 % of a limit
    /// for a constraint that is a scaled rate. Empty (the default): `tolerance` for all.
    pub path_tolerances: Vec<(String, f64)>,
    /// Barrier parameter at the start of the warm-started re-solves of the refinement loop
    /// (the previous iterate is nearly optimal: a large `mu` would only push it away).
    pub refine_mu_init: f64,
    /// NLP tolerance of the refinement rounds (0, the default: `nlp.tol`). A looser one
    /// spends no iterations on digits the next round's check points would move anyway: a
    /// round that passes the dense check at this tolerance is then polished by one more
    /// warm-started solve at `nlp.tol`, which is verified again (and refined further if it
    /// fails), so the returned optimum always meets `nlp.tol`.
    pub round_tol: f64,
    /// Most refinement rounds (solves after the first).
    pub max_rounds: usize,
    /// Most check points added per violated constraint per round (one per grid interval: the
    /// worst local maximum of the violation in it).
    pub points_per_round: usize,
    /// Once a variable bound is violated beyond its accepted level, check points go also to
    /// its lesser local maxima whose violation exceeds this fraction of that level. A bound's
    /// check row is linear (cheap), and a control at its bound overshoots between the knots in
    /// every interval of the arc: imposing the lesser peaks at once saves the rounds that
    /// would find them one by one. 1 (the default): only the peaks above the accepted level.
    /// Measured with 0.25: wafer robot case 2 50 -> 38 iterations (5 -> 4 solves), case 1
    /// 41 -> 40; `triple_integrator_jerk.toml` refined 45 -> 37 (52 with `round_tol` 1e-4 as
    /// well: which of the two helps depends on the problem).
    pub bound_peak_fraction: f64,
    /// Raise the number of knots when check points stop helping.
    pub mesh_refinement: bool,
    /// Upper limit of knots for mesh refinement.
    pub max_knots: usize,
    /// Dense samples per grid point in the verification.
    pub dense_factor: usize,
    /// How the running cost `int L dt` is discretised.
    pub running_cost: RunningCost,
}

/// Discretisation of the running (Lagrange) cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunningCost {
    /// The method's quadrature, e.g. Clenshaw–Curtis (5.22) for pseudospectral (the default).
    #[default]
    Quadrature,
    /// An extra state `c' = L`, `c(t0) = 0`, with `c(tf)` added to the Mayer cost. With
    /// pseudospectral collocation this keeps spectral accuracy where Clenshaw–Curtis (exact to
    /// degree N only) limits it; the state appears in the solution as `running_cost`.
    State,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            nlp: ocp_nlp::Options::default(),
            check_points: 0,
            refine: false,
            tolerance: 1e-6,
            bound_tolerance: 0.0,
            path_tolerances: Vec::new(),
            refine_mu_init: 1e-5,
            round_tol: 0.0,
            max_rounds: 8,
            points_per_round: 64,
            bound_peak_fraction: 1.0,
            mesh_refinement: true,
            max_knots: 200,
            dense_factor: 20,
            running_cost: RunningCost::Quadrature,
        }
    }
}

/// `ocp.solve(&Transcription::chebyshev_lobatto(20), &SolverOptions::default())`.
pub trait Solve {
    /// Validates, transcribes, solves and verifies.
    fn solve(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<OcpSolution, TranscribeError>;
}

impl Solve for Ocp {
    fn solve(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<OcpSolution, TranscribeError> {
        let t = Instant::now();
        let model = self.build()?;
        let build = t.elapsed().as_secs_f64();
        let mut sol = solve(&model, tr, opts)?;
        sol.timings.build_s += build;
        sol.timings.total_s += build;
        Ok(sol)
    }
}

/// Equally spaced check points on every whole-interval path constraint.
pub(crate) fn uniform_check_points(model: &Model, k: usize) -> Vec<CheckPoint> {
    let mut out = Vec::new();
    for (c, pc) in model.path.iter().enumerate() {
        if pc.at != At::Path {
            continue;
        }
        for i in 0..k {
            out.push(CheckPoint {
                s: (i as f64 + 0.5) / k as f64,
                c,
                bound: false,
            });
        }
    }
    out
}

/// Solves `model` with transcription `tr`: the refinement loop if asked, verification always.
pub fn solve(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
) -> Result<OcpSolution, TranscribeError> {
    solve_from(model, tr, opts, None)
}

/// The model with its running cost moved into an extra state (see [`RunningCost::State`]).
pub fn running_cost_as_state(model: &Model) -> Model {
    if model.lagrange.as_constant() == Some(0.0) {
        return model.clone();
    }
    let mut m = model.clone();
    let mut name = "running_cost".to_string();
    while m.variable(&name).is_some() {
        name.push('_');
    }
    let ns = m.states.len();
    m.states.push(ocp_core::Variable {
        name: name.clone(),
        symbol: Expr::symbol(&name),
        kind: ocp_core::Kind::State,
        bounds: ocp_core::Bounds::FREE,
        initial: ocp_core::Bounds::fixed(0.0),
        final_: ocp_core::Bounds::FREE,
        scale: 1.0,
        guess: None,
    });
    m.dynamics.push(m.lagrange.clone());
    for e in &mut m.endpoints {
        if e.grid_index >= ns {
            e.grid_index += 1;
        }
    }
    let end = Expr::symbol(&format!("final({name})"));
    m.endpoints.push(ocp_core::model::Endpoint {
        symbol: end.clone(),
        grid_index: ns,
        at_final: true,
    });
    m.mayer = &m.mayer + &end;
    m.lagrange = Expr::constant(0.0);
    m
}

/// Whether the refinement rounds are solved at the looser `round_tol` (then polished).
pub(crate) fn loose_rounds(opts: &SolverOptions) -> bool {
    opts.refine && opts.round_tol > opts.nlp.tol
}

/// The model as the transcription sees it: the running cost moved into a state if `opts` ask.
pub(crate) fn costed_model<'a>(model: &'a Model, opts: &SolverOptions) -> Cow<'a, Model> {
    match opts.running_cost {
        RunningCost::Quadrature => Cow::Borrowed(model),
        RunningCost::State => Cow::Owned(running_cost_as_state(model)),
    }
}

/// [`solve`] warm-started from a previous solution (same transcription: its NLP iterate and
/// multipliers; otherwise its interpolated trajectories).
pub fn solve_warm(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: &OcpSolution,
) -> Result<OcpSolution, TranscribeError> {
    previous
        .check()
        .map_err(TranscribeError::InvalidWarmStart)?;
    solve_from(model, tr, opts, Some(previous))
}

fn solve_from(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: Option<&OcpSolution>,
) -> Result<OcpSolution, TranscribeError> {
    let t_total = Instant::now();
    let costed = costed_model(model, opts);
    let model: &Model = &costed;
    let mut timings = Timings::default();
    let mut tr = *tr;
    let mut check_points = uniform_check_points(model, opts.check_points);
    if let Some(p) = previous {
        if p.method == tr.method && p.s.len() == tr.grid()?.len() {
            check_points.extend(p.check_points.iter().copied());
            dedup_check_points(&mut check_points);
        }
    }
    let mut rounds = Vec::new();
    let mut iterations = 0;
    let mut prev_owned: Option<OcpSolution> = previous.cloned();
    let mut best_violation = f64::INFINITY;
    let mut stalled = 0;
    // Rounds at `round_tol` until one verifies, then a polish at `nlp.tol`.
    let loose = loose_rounds(opts);
    let mut polishing = false;
    let sim = Simulator::new(model)?;
    // Knot functions and their derivatives are compiled once for all rounds (those of the
    // checked path constraints when a round first checks them).
    let mut kf = KnotFunctions::new(model)?;
    timings.build_s += kf.build_s;
    timings.derivatives_s += kf.derivatives_s;
    // The polish after a loose round solves that round's NLP again (warm-started from its
    // solution), with its KKT analysis: the cache keeps that of the last round.
    let mut polish_nlp: Option<TranscribedNlp> = None;
    let mut kkt_cache = ocp_nlp::KktCache::default();
    loop {
        let mut nlp = match polish_nlp.take() {
            Some(nlp) => nlp,
            None => {
                let grid = tr.grid()?;
                let start = prev_owned.as_ref().map(|p| start_from(model, &grid, p));
                let nlp = TranscribedNlp::with_functions(
                    model,
                    &mut kf,
                    grid,
                    &check_points,
                    start.as_deref(),
                )?;
                timings.build_s += nlp.times.build_s;
                timings.derivatives_s += nlp.times.derivatives_s;
                nlp
            }
        };
        let t_solve = Instant::now();
        let warm = prev_owned.as_ref().and_then(|p| warm_start(&nlp, p));
        let mut nlp_opts = std::borrow::Cow::Borrowed(&opts.nlp);
        if !rounds.is_empty() && warm.is_some() {
            nlp_opts.to_mut().mu_init = opts.refine_mu_init;
        }
        let tight = !loose || polishing;
        if !tight {
            nlp_opts.to_mut().set_tol(opts.round_tol);
        }
        let res = ocp_nlp::solve_reusing(&mut nlp, &nlp_opts, warm.as_ref(), &mut kkt_cache)
            .map_err(|e| TranscribeError::Nlp(e.to_string()))?;
        timings.solve_s += t_solve.elapsed().as_secs_f64();
        iterations += res.stats.iterations;
        let mut sol = extract(model, &mut nlp, &res, tr.method)?;
        sol.verification = check_samples(model, &sol, &nlp, &res.x, &sim, opts.dense_factor);
        rounds.push(Round {
            knots: tr.knots,
            check_points: check_points.len(),
            status: res.status,
            iterations: res.stats.iterations,
            objective: res.objective,
            max_violation_dense: sol.verification.max_violation_dense,
        });
        // Violation relative to what is accepted: <= 1 means verified.
        let v = excess(model, &sol.verification, &sim, opts);
        if !tight && v <= 1.0 && res.status.is_success() {
            // Verified at the round tolerance: polish at the full one, same grid and points.
            polishing = true;
            prev_owned = Some(sol);
            polish_nlp = Some(nlp);
            continue;
        }
        polishing = false;
        let done = !opts.refine
            || v <= 1.0
            || rounds.len() > opts.max_rounds
            || !res.status.is_success() && rounds.len() > 1;
        if done {
            return Ok(finish(
                model, sol, &sim, rounds, iterations, timings, t_total,
            ));
        }
        // Refine: check points at the worst dense samples of each violated constraint; if the
        // violation stops falling, more knots (keeping the check points' times).
        if v < 0.7 * best_violation {
            best_violation = v;
            stalled = 0;
        } else {
            stalled += 1;
        }
        let new = worst_samples(model, &sol, &sim, opts);
        let before = check_points.len();
        check_points.extend(new);
        dedup_check_points(&mut check_points);
        let added = check_points.len() > before;
        if (!added || stalled >= 2) && opts.mesh_refinement && tr.knots < opts.max_knots {
            tr.knots = match tr.method {
                Method::ChebyshevLobatto => {
                    ((tr.knots as f64 * 1.5).round() as usize).min(opts.max_knots)
                }
                _ => (2 * tr.knots - 1).min(opts.max_knots),
            };
            stalled = 0;
            best_violation = v;
        } else if !added {
            return Ok(finish(
                model, sol, &sim, rounds, iterations, timings, t_total,
            ));
        }
        prev_owned = Some(sol);
    }
}

/// The returned solution: its re-simulation, rounds, iterations and timings.
fn finish(
    model: &Model,
    mut sol: OcpSolution,
    sim: &Simulator,
    rounds: Vec<Round>,
    iterations: usize,
    mut timings: Timings,
    t_total: Instant,
) -> OcpSolution {
    let (defect, per_state) = resimulate(model, &sol, sim);
    sol.verification.defect_resimulated = defect;
    sol.verification.defect_per_state = per_state;
    sol.rounds = rounds;
    sol.iterations = iterations;
    timings.total_s = t_total.elapsed().as_secs_f64();
    sol.timings = timings;
    sol
}

/// The worst ratio of a dense violation to its accepted level (see
/// [`SolverOptions::bound_tolerance`]): at most 1 when everything is verified.
fn excess(model: &Model, ver: &Verification, sim: &Simulator, opts: &SolverOptions) -> f64 {
    let bounded = bounded_variables(model);
    let mut worst = 0.0f64;
    for (i, w) in ver.worst.iter().enumerate() {
        let allowed = match i.checked_sub(sim.path_index.len()) {
            Some(b) => bound_allowance(opts, bounded.get(b).map(|v| v.1)),
            None => path_allowance(model, opts, sim.path_index.get(i).copied()),
        };
        worst = worst.max(w.violation / allowed);
    }
    // Anything not in the per-constraint list (e.g. NaN samples) counts at the absolute level.
    if ver.max_violation_dense.is_nan() {
        return f64::INFINITY;
    }
    worst
}

/// Accepted dense violation of a variable's bounds.
fn bound_allowance(opts: &SolverOptions, var: Option<&ocp_core::Variable>) -> f64 {
    let rel = var.map_or(0.0, |v| opts.bound_tolerance * v.scale.abs());
    opts.tolerance.max(rel)
}

/// Accepted dense violation of path constraint `c` (see [`SolverOptions::path_tolerances`]).
fn path_allowance(model: &Model, opts: &SolverOptions, c: Option<usize>) -> f64 {
    c.and_then(|c| model.path.get(c))
        .and_then(|p| {
            opts.path_tolerances
                .iter()
                .find(|(prefix, _)| p.name.starts_with(prefix.as_str()))
        })
        .map_or(opts.tolerance, |&(_, tol)| tol)
}

/// Grid variables with a finite bound, with their index in the grid layout.
fn bounded_variables(model: &Model) -> Vec<(usize, &ocp_core::Variable)> {
    model
        .grid()
        .enumerate()
        .filter(|(_, v)| v.bounds.lo.is_finite() || v.bounds.hi.is_finite())
        .collect()
}

fn dedup_check_points(cps: &mut Vec<CheckPoint>) {
    let mut out: Vec<CheckPoint> = Vec::new();
    for cp in cps.iter() {
        if !out
            .iter()
            .any(|o| o.c == cp.c && o.bound == cp.bound && (o.s - cp.s).abs() < 1e-9)
        {
            out.push(*cp);
        }
    }
    *cps = out;
}

/// Physical start values on `grid` from a previous solution (interpolated).
fn start_from(model: &Model, grid: &Grid, p: &OcpSolution) -> Vec<f64> {
    let old = p.grid();
    let ns = model.states.len();
    let nc = model.controls.len();
    let nd = model.der_vars.len();
    let nz = ns + nc + 2 * nd;
    let np = model.parameters.len();
    let n = grid.len() * nz
        + np
        + usize::from(model.t0_kind.is_free())
        + usize::from(model.tf_kind.is_free());
    let mut x = vec![0.0; n];
    let names: Vec<&str> = model.grid().map(|v| v.name.as_str()).collect();
    for (j, &s) in grid.s.iter().enumerate() {
        let t = p.t0 + (p.tf - p.t0) * s;
        for (v, name) in names.iter().enumerate() {
            x[j * nz + v] = p.value_on(&old, name, t).unwrap_or(0.0);
        }
        // The pseudo-states w (and d) are made consistent by the transcription.
    }
    for (i, (_, v)) in p.parameters.iter().enumerate().take(np) {
        x[grid.len() * nz + i] = *v;
    }
    let mut c = grid.len() * nz + np;
    if model.t0_kind.is_free() {
        x[c] = p.t0;
        c += 1;
    }
    if model.tf_kind.is_free() {
        x[c] = p.tf;
    }
    // Exact NLP iterate when the layout is the same (keeps the pseudo-states too).
    if p.nlp.x.len() == n && p.s.len() == grid.len() && p.method == grid.method {
        return p.nlp.x.clone();
    }
    x
}

/// Multipliers carried over row by row (new rows start at 0) when the grid is unchanged.
fn warm_start(nlp: &TranscribedNlp, p: &OcpSolution) -> Option<WarmStart> {
    if p.nlp.x.len() != nlp.n() || p.s.len() != nlp.grid.len() || p.method != nlp.grid.method {
        return None;
    }
    // Scaled x: the solution stores physical values in `x`; convert.
    let x: Vec<f64> = p.nlp.x.iter().zip(&nlp.scale).map(|(v, s)| v / s).collect();
    let mut lambda = vec![0.0; nlp.m()];
    let old_rows = &p.nlp.rows;
    for (i, kind) in nlp.rows.iter().enumerate() {
        if let Some(k) = old_rows.iter().position(|r| r == kind) {
            if let Some(&l) = p.nlp.lambda.get(k) {
                lambda[i] = l;
            }
        }
    }
    Some(WarmStart {
        x,
        lambda,
        z_l: p.nlp.z_l.clone(),
        z_u: p.nlp.z_u.clone(),
    })
}

/// Builds the solution from the NLP result.
fn extract(
    model: &Model,
    nlp: &mut TranscribedNlp,
    res: &ocp_nlp::Solution,
    method: Method,
) -> Result<OcpSolution, TranscribeError> {
    let l = nlp.layout;
    let x = &res.x;
    let t0 = match (l.t0_col, model.t0_kind) {
        (Some(c), _) => x[c],
        (None, k) => k.guess(),
    };
    let tf = match (l.tf_col, model.tf_kind) {
        (Some(c), _) => x[c],
        (None, k) => k.guess(),
    };
    let g = nlp.scaled_dynamics(x).unwrap_or_default();
    let col = |j: usize, v: usize| nlp.physical(x, l.col(j, v));
    let traj = |v: usize, name: &str, rates: bool| Trajectory {
        name: name.to_string(),
        values: (0..l.n_points).map(|j| col(j, v)).collect(),
        rates: if rates && g.len() == l.n_points {
            (0..l.n_points).map(|j| g[j][v] / (tf - t0)).collect()
        } else {
            Vec::new()
        },
    };
    let states = model
        .states
        .iter()
        .enumerate()
        .map(|(i, v)| traj(i, &v.name, true))
        .collect();
    let controls = model
        .controls
        .iter()
        .enumerate()
        .map(|(i, v)| traj(l.ns + i, &v.name, false))
        .collect();
    let derivatives = model
        .der_vars
        .iter()
        .enumerate()
        .map(|(i, v)| traj(l.ns + l.nc + i, &v.name, false))
        .collect();
    let parameters = model
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.clone(), nlp.physical(x, l.p_col(i))))
        .collect();
    let mut mult = Multipliers {
        defects: vec![Vec::new(); l.ns],
        path: vec![Vec::new(); model.path.len()],
        boundary: vec![0.0; model.boundary.len()],
    };
    for (r, kind) in nlp.rows.iter().enumerate() {
        let lam = res.lambda.get(r).copied().unwrap_or(0.0);
        match *kind {
            RowKind::Defect { state, .. } => mult.defects[state].push(lam),
            RowKind::Path { c, .. } => mult.path[c].push(lam),
            RowKind::Boundary { c } => mult.boundary[c] = lam,
            _ => {}
        }
    }
    let nnz_jacobian = nlp.jacobian_structure().len();
    let nnz_hessian = nlp.hessian_structure().len();
    // Physical iterate for warm starts (independent of the scaling of the next NLP).
    let xp: Vec<f64> = (0..x.len()).map(|c| nlp.physical(x, c)).collect();
    Ok(OcpSolution {
        problem: model.name.clone(),
        status: res.status,
        objective: res.objective,
        method,
        mesh: nlp.grid.mesh.clone(),
        s: nlp.grid.s.clone(),
        t0,
        tf,
        times: nlp.grid.s.iter().map(|s| t0 + (tf - t0) * s).collect(),
        states,
        controls,
        derivatives,
        parameters,
        multipliers: mult,
        check_points: nlp.check_points.clone(),
        stats: res.stats.clone(),
        iterations: res.stats.iterations,
        timings: Timings::default(),
        verification: Verification::default(),
        rounds: Vec::new(),
        nlp: NlpData {
            x: xp,
            lambda: res.lambda.clone(),
            z_l: res.z_l.clone(),
            z_u: res.z_u.clone(),
            n: nlp.n(),
            m: nlp.m(),
            nnz_jacobian,
            nnz_hessian,
            rows: nlp.rows.clone(),
            g: res.g.clone(),
        },
    })
}

/// Compiled plain functions for verification: path constraints and dynamics.
pub struct Simulator {
    path: Option<Function>,
    dynamics: Option<Function>,
    path_index: Vec<usize>,
    n_sym: usize,
}

impl Simulator {
    /// Compiles the model's path constraints and dynamics (values only).
    pub fn new(model: &Model) -> Result<Simulator, TranscribeError> {
        let syms = point_symbols(model);
        let path_index: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == At::Path)
            .collect();
        let outs: Vec<Expr> = path_index
            .iter()
            .map(|&c| model.path[c].expr.clone())
            .collect();
        let err = |e: ocp_ad::AdError| TranscribeError::Ad(e.to_string());
        let path = if outs.is_empty() {
            None
        } else {
            Some(Function::new("path_check", &syms, &outs).map_err(err)?)
        };
        let dynamics = if model.dynamics.is_empty() {
            None
        } else {
            Some(Function::new("dynamics_sim", &syms, &model.dynamics).map_err(err)?)
        };
        Ok(Simulator {
            path,
            dynamics,
            path_index,
            n_sym: syms.len(),
        })
    }
}

/// The point-symbol inputs `[x, u, d, w, p, t, t0, tf]` at time `t` from the interpolants
/// (`x` replaced by `state` when given).
fn point_input(
    model: &Model,
    sol: &OcpSolution,
    grid: &Grid,
    t: f64,
    state: Option<&[f64]>,
    n_sym: usize,
) -> Vec<f64> {
    let mut v = Vec::with_capacity(n_sym);
    for (i, var) in model.grid().enumerate() {
        match state {
            Some(x) if i < x.len() => v.push(x[i]),
            _ => v.push(sol.value_on(grid, &var.name, t).unwrap_or(f64::NAN)),
        }
    }
    v.extend(std::iter::repeat_n(0.0, model.der_vars.len()));
    v.extend(sol.parameters.iter().map(|p| p.1));
    v.extend([t, sol.t0, sol.tf]);
    v
}

/// Dense verification and re-simulation.
pub fn verify(
    model: &Model,
    sol: &OcpSolution,
    nlp: &TranscribedNlp,
    x: &[f64],
    sim: &Simulator,
    dense_factor: usize,
) -> Verification {
    let mut v = check_samples(model, sol, nlp, x, sim, dense_factor);
    (v.defect_resimulated, v.defect_per_state) = resimulate(model, sol, sim);
    v
}

/// The verification at the knots and on the dense samples (no re-simulation: the rounds of
/// the refinement loop need only this).
fn check_samples(
    model: &Model,
    sol: &OcpSolution,
    nlp: &TranscribedNlp,
    x: &[f64],
    sim: &Simulator,
    dense_factor: usize,
) -> Verification {
    let grid = sol.grid();
    // At the knots: bounds of the NLP rows that are constraints in the user's sense, and
    // variable bounds.
    let mut knots = 0.0f64;
    let mut g = vec![0.0; nlp.m()];
    let (mut xl, mut xu, mut gl, mut gu) = (
        vec![0.0; nlp.n()],
        vec![0.0; nlp.n()],
        vec![0.0; nlp.m()],
        vec![0.0; nlp.m()],
    );
    nlp.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    if sol.nlp.g.len() == nlp.m() {
        // g at the solution as returned by the solver.
        g.clone_from(&sol.nlp.g);
    }
    for (r, kind) in nlp.rows.iter().enumerate() {
        if matches!(
            kind,
            RowKind::Path { .. }
                | RowKind::Boundary { .. }
                | RowKind::Check { .. }
                | RowKind::CheckBound { .. }
        ) {
            knots = knots.max((gl[r] - g[r]).max(g[r] - gu[r]).max(0.0));
        }
    }
    for c in 0..nlp.n() {
        let v = x[c];
        knots = knots.max(((xl[c] - v).max(v - xu[c]).max(0.0)) * nlp.scale[c]);
    }

    // Dense samples.
    let n_samples = (dense_factor.max(1) * sol.s.len()).max(2);
    let mut worst: Vec<Worst> = Vec::new();
    let path_names: Vec<String> = sim
        .path_index
        .iter()
        .map(|&c| model.path[c].name.clone())
        .collect();
    let bounded = bounded_variables(model);
    for n in path_names
        .iter()
        .chain(bounded.iter().map(|(_, v)| &v.name))
    {
        worst.push(Worst {
            name: n.clone(),
            violation: 0.0,
            t: sol.t0,
        });
    }
    let mut dense = 0.0f64;
    let mut out = vec![0.0; sim.path_index.len()];
    for k in 0..n_samples {
        let t = sol.t0 + (sol.tf - sol.t0) * k as f64 / (n_samples - 1) as f64;
        let input = point_input(model, sol, &grid, t, None, sim.n_sym);
        if let Some(f) = &sim.path {
            if let Ok(vals) = f.eval(&input) {
                out.copy_from_slice(&vals);
            } else {
                out.fill(f64::NAN);
            }
            for (i, &c) in sim.path_index.iter().enumerate() {
                let v = model.path[c].bounds.violation(out[i]);
                if v > worst[i].violation {
                    worst[i].violation = v;
                    worst[i].t = t;
                }
                dense = dense.max(v);
            }
        }
        for (b, (vi, var)) in bounded.iter().enumerate() {
            let v = var.bounds.violation(input[*vi]);
            let w = &mut worst[sim.path_index.len() + b];
            if v > w.violation {
                w.violation = v;
                w.t = t;
            }
            dense = dense.max(v);
        }
    }
    Verification {
        max_violation_knots: knots,
        max_violation_dense: dense,
        samples: n_samples,
        worst,
        ..Default::default()
    }
}

/// Max-norm and per-state defect at `tf` of an adaptive RK45 re-simulation under the
/// interpolated controls.
fn resimulate(model: &Model, sol: &OcpSolution, sim: &Simulator) -> (f64, Vec<f64>) {
    let grid = sol.grid();
    let ns = model.states.len();
    let x0: Vec<f64> = sol.states.iter().map(|s| s.values[0]).collect();
    let xf: Vec<f64> = sol
        .states
        .iter()
        .map(|s| *s.values.last().unwrap_or(&0.0))
        .collect();
    match &sim.dynamics {
        Some(f) if ns > 0 => {
            let sim_res = rk45(
                |t, x, dx| {
                    let input = point_input(model, sol, &grid, t, Some(x), sim.n_sym);
                    match f.eval(&input) {
                        Ok(v) => dx.copy_from_slice(&v),
                        Err(_) => dx.fill(f64::NAN),
                    }
                },
                sol.t0,
                sol.tf,
                &x0,
                1e-10,
                1e-10,
            );
            match sim_res {
                Some((x_end, _)) => {
                    let d: Vec<f64> = x_end.iter().zip(&xf).map(|(a, b)| a - b).collect();
                    (d.iter().fold(0.0f64, |m, v| m.max(v.abs())), d)
                }
                None => (f64::INFINITY, vec![f64::NAN; ns]),
            }
        }
        _ => (0.0, Vec::new()),
    }
}

/// Check points at the worst dense samples (local maxima of the violation) of each violated
/// path constraint and variable bound.
fn worst_samples(
    model: &Model,
    sol: &OcpSolution,
    sim: &Simulator,
    opts: &SolverOptions,
) -> Vec<CheckPoint> {
    let grid = sol.grid();
    let n_samples = (opts.dense_factor.max(1) * sol.s.len()).max(3);
    let bounded = bounded_variables(model);
    let nc = sim.path_index.len();
    let mut viol = vec![vec![0.0; n_samples]; nc + bounded.len()];
    let mut ss = vec![0.0; n_samples];
    for k in 0..n_samples {
        let s = k as f64 / (n_samples - 1) as f64;
        ss[k] = s;
        let t = sol.t0 + (sol.tf - sol.t0) * s;
        let input = point_input(model, sol, &grid, t, None, sim.n_sym);
        if let Some(f) = &sim.path {
            let vals = f.eval(&input).unwrap_or_else(|_| vec![f64::NAN; nc]);
            for (i, &c) in sim.path_index.iter().enumerate() {
                viol[i][k] = model.path[c].bounds.violation(vals[i]);
            }
        }
        for (b, (vi, var)) in bounded.iter().enumerate() {
            viol[nc + b][k] = var.bounds.violation(input[*vi]);
        }
    }
    // Grid interval of each sample: the knots split the violation into separate bumps.
    let interval: Vec<usize> = ss
        .iter()
        .map(|&s| grid.s.partition_point(|&g| g <= s))
        .collect();
    let mut out = Vec::new();
    for (i, v) in viol.iter().enumerate() {
        let allowed = match i.checked_sub(nc) {
            Some(b) => bound_allowance(opts, Some(bounded[b].1)),
            None => path_allowance(model, opts, Some(sim.path_index[i])),
        };
        // Local maxima above the accepted level (for a violated bound, above a fraction of it:
        // `bound_peak_fraction`), strictly inside (the ends are knots): the worst of each grid
        // interval (the others of the same bump move once it is imposed), worst first.
        if !v.iter().any(|&x| x > allowed) {
            continue;
        }
        let level = if i >= nc {
            opts.bound_peak_fraction.clamp(0.0, 1.0) * allowed
        } else {
            allowed
        };
        let mut peaks: Vec<(f64, usize)> = Vec::new();
        for k in 1..n_samples - 1 {
            if !(v[k] > level && v[k] >= v[k - 1] && v[k] >= v[k + 1]) {
                continue;
            }
            match peaks.last_mut() {
                Some(last) if interval[last.1] == interval[k] => {
                    if v[k] > last.0 {
                        *last = (v[k], k);
                    }
                }
                _ => peaks.push((v[k], k)),
            }
        }
        peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, k) in peaks.iter().take(opts.points_per_round) {
            let s = ss[k];
            if grid.s.iter().any(|&g| (g - s).abs() < 1e-12) {
                continue;
            }
            out.push(if i < nc {
                CheckPoint {
                    s,
                    c: sim.path_index[i],
                    bound: false,
                }
            } else {
                CheckPoint {
                    s,
                    c: bounded[i - nc].0,
                    bound: true,
                }
            });
        }
    }
    out
}

impl OcpSolution {
    /// Values of a state, control or derivative at the knots.
    pub fn values(&self, name: &str) -> Option<&[f64]> {
        self.states
            .iter()
            .chain(&self.controls)
            .chain(&self.derivatives)
            .find(|t| t.name == name)
            .map(|t| t.values.as_slice())
    }

    /// Evaluates path expressions of `model` (e.g. torques, sphere distances) along the solution
    /// at the given times, through the interpolants: `out[k][i]` is `exprs[i]` at `times[k]`.
    pub fn evaluate(
        &self,
        model: &Model,
        exprs: &[Expr],
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, TranscribeError> {
        let syms = point_symbols(model);
        let f = Function::new("evaluate", &syms, exprs)
            .map_err(|e| TranscribeError::Ad(e.to_string()))?;
        let grid = self.grid();
        times
            .iter()
            .map(|&t| {
                let input = point_input(model, self, &grid, t, None, syms.len());
                f.eval(&input)
                    .map_err(|e| TranscribeError::Ad(e.to_string()))
            })
            .collect()
    }
}
