//! The refinement loop: solve, verify on the dense samples, then impose check points at the
//! worst samples of each violated constraint (and, once they stop helping, more knots) and
//! solve again, warm-started, until the solution verifies.

use std::borrow::Cow;
use std::time::Instant;

use ocp_core::{At, Model};

use crate::error::TranscribeError;
use crate::extract::extract;
use crate::nlp::{CheckPoint, KnotFunctions, TranscribedNlp};
use crate::options::{SolverOptions, Transcription};
use crate::sample::{DenseSamples, Item};
use crate::solution::{OcpSolution, Round, Timings};
use crate::verify::{allowance, Verifier};
use crate::warm::{start_from, warm_start};

/// A model compiled for solving: its knot functions (with their derivatives) and the
/// verification's functions, built once and used by every round and every re-solve.
pub(crate) struct Compiled<'m> {
    /// The model as transcribed (see [`SolverOptions::running_cost`]).
    pub model: Cow<'m, Model>,
    /// The knot functions; rounds add those of the path constraints they check.
    pub kf: KnotFunctions,
    /// The verification's functions.
    pub verifier: Verifier,
}

impl<'m> Compiled<'m> {
    /// Compiles `model`, as [`SolverOptions::costed`] gives it.
    pub fn from_costed(model: Cow<'m, Model>) -> Result<Self, TranscribeError> {
        let verifier = Verifier::new(&model)?;
        let kf = KnotFunctions::new(&model)?;
        Ok(Compiled {
            model,
            kf,
            verifier,
        })
    }

    /// Solves with transcription `tr` (warm-started from `previous` if given): the
    /// refinement loop if `opts.refine`, verification always. `timings` holds what was spent
    /// before (the compilation); `started` is when the whole solve started.
    pub fn solve(
        &mut self,
        tr: &Transcription,
        opts: &SolverOptions,
        previous: Option<&OcpSolution>,
        mut timings: Timings,
        started: Instant,
    ) -> Result<OcpSolution, TranscribeError> {
        if opts.refine && opts.adaptive_mesh {
            return crate::mesh::solve_adaptive(self, tr, opts, previous, timings, started);
        }
        let Compiled {
            model,
            kf,
            verifier,
        } = self;
        let model: &Model = model;
        let mut tr = *tr;
        let previous_points = previous.map_or(0, |p| p.check_points.len() as u128);
        let first =
            crate::memory::uniform_check_points(model, opts).saturating_add(previous_points);
        crate::memory::check(model, &tr, first, opts)?;
        let mut check_points = first_check_points(model, &tr, opts, previous)?;
        let mut rounds = Vec::new();
        let mut iterations = 0;
        let mut prev: Option<OcpSolution> = previous.cloned();
        let mut best_violation = f64::INFINITY;
        let mut stalled = 0;
        // Rounds at `round_tol` until one verifies, then a polish at `nlp.tol`.
        let loose = opts.loose_rounds();
        let mut polishing = false;
        // The polish after a loose round solves that round's NLP again (warm-started from its
        // solution), with its KKT analysis: the cache keeps that of the last round.
        let mut polish_nlp: Option<TranscribedNlp> = None;
        let mut kkt_cache = ocp_nlp::KktCache::default();
        loop {
            let mut nlp = match polish_nlp.take() {
                Some(nlp) => nlp,
                None => {
                    crate::memory::check(model, &tr, check_points.len() as u128, opts)?;
                    let grid = tr.grid()?;
                    let start = prev.as_ref().map(|p| start_from(model, &grid, p));
                    let nlp = TranscribedNlp::with_functions(
                        model,
                        kf,
                        grid,
                        &check_points,
                        start.as_deref(),
                    )?;
                    timings.build_s += nlp.times.build_s;
                    timings.derivatives_s += nlp.times.derivatives_s;
                    if rounds.is_empty() {
                        nlp.check_start(model)?;
                    }
                    nlp
                }
            };
            let t_solve = Instant::now();
            let warm = prev.as_ref().and_then(|p| warm_start(&nlp, p));
            let tight = !loose || polishing;
            let nlp_opts = round_options(opts, !rounds.is_empty() && warm.is_some(), tight);
            let res = ocp_nlp::solve_reusing(&mut nlp, &nlp_opts, warm.as_ref(), &mut kkt_cache)?;
            timings.solve_s += t_solve.elapsed().as_secs_f64();
            iterations += res.stats.iterations;
            let mut sol = extract(model, &nlp, &res, tr.method);
            let samples = DenseSamples::new(model, &sol, &verifier.checks, opts.dense_factor);
            sol.verification = verifier.check(model, &sol, &nlp, &res.x, &samples);
            rounds.push(Round {
                knots: tr.knots,
                check_points: check_points.len(),
                status: res.status,
                iterations: res.stats.iterations,
                objective: res.objective,
                max_violation_dense: sol.verification.max_violation_dense,
            });
            // Violation relative to what is accepted: <= 1 means verified.
            let v = verifier.excess(model, &sol.verification, opts);
            if !tight && v <= 1.0 && res.status.is_success() {
                // Verified at the round tolerance: polish at the full one, same grid and points.
                polishing = true;
                prev = Some(sol);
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
                    model, verifier, opts, sol, rounds, iterations, timings, started,
                ));
            }
            // Refine: check points at the worst dense samples of each violated constraint; if
            // the violation stops falling, more knots (keeping the check points' times).
            if v < 0.7 * best_violation {
                best_violation = v;
                stalled = 0;
            } else {
                stalled += 1;
            }
            let before = check_points.len();
            check_points.extend(worst_samples(model, &sol, &samples, verifier, opts));
            dedup_check_points(&mut check_points);
            let added = check_points.len() > before;
            if (!added || stalled >= 2) && opts.mesh_refinement && tr.knots < opts.max_knots {
                tr = tr.refined(opts.max_knots);
                stalled = 0;
                best_violation = v;
            } else if !added {
                return Ok(finish(
                    model, verifier, opts, sol, rounds, iterations, timings, started,
                ));
            }
            prev = Some(sol);
        }
    }
}

/// The NLP options of a round: `refine_mu_init` for a warm-started refinement round,
/// `round_tol` for a loose one.
fn round_options(opts: &SolverOptions, warm_round: bool, tight: bool) -> Cow<'_, ocp_nlp::Options> {
    let mut nlp = Cow::Borrowed(&opts.nlp);
    if warm_round {
        nlp.to_mut().mu_init = opts.refine_mu_init;
    }
    if !tight {
        nlp.to_mut().set_tol(opts.round_tol);
    }
    nlp
}

/// The returned solution: its re-simulation, verdict, rounds, iterations and timings.
#[allow(clippy::too_many_arguments)]
fn finish(
    model: &Model,
    verifier: &Verifier,
    opts: &SolverOptions,
    mut sol: OcpSolution,
    rounds: Vec<Round>,
    iterations: usize,
    mut timings: Timings,
    started: Instant,
) -> OcpSolution {
    crate::verify::conclude(model, verifier, opts, &mut sol);
    sol.mesh_history = vec![crate::solution::MeshRound {
        intervals: sol.mesh_intervals().len(),
        points: sol.s.len(),
        max_error: sol.verification.max_defect_resimulated,
        objective: sol.objective,
        iterations,
        solve_time_s: timings.solve_s,
    }];
    sol.rounds = rounds;
    sol.iterations = iterations;
    timings.total_s = started.elapsed().as_secs_f64();
    sol.timings = timings;
    sol
}

/// The check points of the first round: `opts.check_points` equally spaced ones, and those of
/// a previous solution on the same grid.
fn first_check_points(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: Option<&OcpSolution>,
) -> Result<Vec<CheckPoint>, TranscribeError> {
    let mut check_points = uniform_check_points(model, opts.check_points);
    if let Some(p) = previous {
        if p.method == tr.method && p.s.len() == tr.grid()?.len() {
            check_points.extend(p.check_points.iter().copied());
            dedup_check_points(&mut check_points);
        }
    }
    Ok(check_points)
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

/// Check points at the worst dense samples (local maxima of the violation) of each violated
/// path constraint and variable bound.
pub(crate) fn worst_samples(
    model: &Model,
    sol: &OcpSolution,
    samples: &DenseSamples,
    verifier: &Verifier,
    opts: &SolverOptions,
) -> Vec<CheckPoint> {
    let grid = sol.grid();
    // Grid interval of each sample: the knots split the violation into separate bumps.
    let interval: Vec<usize> = samples
        .s
        .iter()
        .map(|&s| grid.s.partition_point(|&g| g <= s))
        .collect();
    let mut out = Vec::new();
    for (item, v) in verifier.checks.items().zip(&samples.violation) {
        let allowed = allowance(model, opts, item);
        if !v.iter().any(|&x| x > allowed) {
            continue;
        }
        // For a violated bound, its lesser peaks above a fraction of the accepted level too
        // (`bound_peak_fraction`).
        let level = match item {
            Item::Bound(_) => opts.bound_peak_fraction.clamp(0.0, 1.0) * allowed,
            Item::Path(_) => allowed,
        };
        for (_, k) in peaks(v, &interval, level)
            .into_iter()
            .take(opts.points_per_round)
        {
            let s = samples.s[k];
            if grid.s.iter().any(|&g| (g - s).abs() < 1e-12) {
                continue;
            }
            out.push(match item {
                Item::Path(c) => CheckPoint { s, c, bound: false },
                Item::Bound(v) => CheckPoint {
                    s,
                    c: v,
                    bound: true,
                },
            });
        }
    }
    out
}

/// The local maxima of `v` above `level` strictly inside (the ends are knots), the worst of
/// each grid interval (the others of the same bump move once it is imposed), worst first:
/// `(value, sample)`.
fn peaks(v: &[f64], interval: &[usize], level: f64) -> Vec<(f64, usize)> {
    let mut peaks: Vec<(f64, usize)> = Vec::new();
    for k in 1..v.len() - 1 {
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
    peaks
}

/// Drops the check points that repeat an earlier one (same constraint, same time).
pub(crate) fn dedup_check_points(cps: &mut Vec<CheckPoint>) {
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
