//! hp mesh refinement (in the spirit of the ph method of Patterson, Hager & Rao 2014): solve
//! on a mesh, estimate each interval's error by re-simulating the interpolated control from
//! the interval's first state, then raise the degree of the intervals whose error is smooth
//! and decays, split the others, and place a boundary where a control switches (a control
//! may jump at a boundary, see [`crate::Grid::mesh`]). Each mesh is warm-started from the
//! previous solution: its trajectories and its multipliers, carried as densities over the
//! quadrature weights. The loop ends when the solution is verified, or at
//! [`SolverOptions::max_meshes`] with the last solution and its honest verdict.

use std::time::Instant;

use ocp_core::Model;
use ocp_nlp::{NlpProblem, WarmStart};

use crate::error::TranscribeError;
use crate::extract::extract;
use crate::grid::{Grid, Method};
use crate::nlp::{RowKind, TranscribedNlp};
use crate::options::{SolverOptions, Transcription};
use crate::refine::Compiled;
use crate::sample::DenseSamples;
use crate::solution::{MeshRound, OcpSolution, Round, Timings};
use crate::verify::{allowance, conclude, resimulation_tolerance};
use crate::warm::start_from;

/// Lowest degree of an interval made by a split.
pub(crate) const MIN_DEGREE: usize = 4;
/// Highest degree an interval is raised to before it is split instead.
pub(crate) const MAX_DEGREE: usize = 12;

/// Solves `model` with hp mesh refinement from the grid of `tr`.
pub(crate) fn solve_adaptive(
    compiled: &mut Compiled<'_>,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: Option<&OcpSolution>,
    mut timings: Timings,
    started: Instant,
) -> Result<OcpSolution, TranscribeError> {
    let Compiled {
        model,
        kf,
        verifier,
    } = compiled;
    let model: &Model = model;
    crate::memory::check(
        model,
        tr,
        crate::memory::uniform_check_points(model, opts),
        opts,
    )?;
    let mut check_points = crate::refine::uniform_check_points(model, opts.check_points);
    let mut grid = match previous {
        Some(p) if p.method == Method::Mesh => p.grid(),
        _ => tr.grid()?,
    };
    let mut prev: Option<OcpSolution> = previous.cloned();
    let mut history = Vec::new();
    let mut rounds = Vec::new();
    let mut iterations = 0;
    loop {
        let start = prev.as_ref().map(|p| start_from(model, &grid, p));
        let mut nlp = TranscribedNlp::with_functions(
            model,
            kf,
            grid.clone(),
            &check_points,
            start.as_deref(),
        )?;
        timings.build_s += nlp.times.build_s;
        timings.derivatives_s += nlp.times.derivatives_s;
        if history.is_empty() {
            nlp.check_start(model)?;
        }
        let t_solve = Instant::now();
        let warm = prev
            .as_ref()
            .and_then(|p| crate::warm::warm_start(&nlp, p).or_else(|| carried(model, &nlp, p)));
        let mut nlp_opts = opts.nlp.clone();
        if warm.is_some() {
            nlp_opts.mu_init = opts.refine_mu_init;
        }
        let mut cache = ocp_nlp::KktCache::default();
        let mut res = ocp_nlp::solve_reusing(&mut nlp, &nlp_opts, warm.as_ref(), &mut cache)?;
        let mut its = res.stats.iterations;
        if !res.status.is_success() && prev.is_some() {
            // The carried start did not serve: from the model's guess on this mesh.
            nlp = TranscribedNlp::with_functions(model, kf, grid.clone(), &check_points, None)?;
            res = ocp_nlp::solve(&mut nlp, &opts.nlp)?;
            its += res.stats.iterations;
        }
        let solve_s = t_solve.elapsed().as_secs_f64();
        timings.solve_s += solve_s;
        iterations += its;
        let mut sol = extract(model, &nlp, &res, grid.method);
        let samples = DenseSamples::new(model, &sol, &verifier.checks, opts.dense_factor);
        sol.verification = verifier.check(model, &sol, &nlp, &res.x, &samples);
        conclude(model, verifier, opts, &mut sol);
        let intervals = intervals_of(&sol);
        let restarts: Vec<usize> = intervals.iter().map(|iv| iv.start).collect();
        let local = verifier.resimulate_from(model, &sol, resimulation_tolerance(opts), &restarts);
        let errors: Vec<f64> = intervals
            .iter()
            .map(|iv| {
                local.point_error[iv.start + 1..=iv.end]
                    .iter()
                    .copied()
                    .fold(0.0, f64::max)
            })
            .collect();
        let dense = dense_excess(model, opts, verifier, &samples, &intervals);
        history.push(MeshRound {
            intervals: intervals.len(),
            points: sol.s.len(),
            max_error: errors.iter().copied().fold(0.0, f64::max),
            objective: sol.objective,
            iterations: its,
            solve_time_s: solve_s,
        });
        rounds.push(Round {
            knots: sol.s.len(),
            check_points: check_points.len(),
            status: res.status,
            iterations: its,
            objective: res.objective,
            max_violation_dense: sol.verification.max_violation_dense,
        });
        let solved = res.status.is_success();
        let budget = history.len() > opts.max_meshes;
        let next = if solved && !budget {
            next_mesh(
                model,
                opts,
                &sol,
                &intervals,
                &errors,
                &dense,
                &samples,
                verifier,
                &mut check_points,
            )
        } else {
            None
        };
        match next {
            Some(g) => {
                if let Some(g) = g {
                    grid = g;
                }
                prev = Some(sol);
            }
            None => {
                if budget && !sol.verification.verified {
                    let v = &mut sol.verification;
                    v.reason = format!(
                        "mesh budget of {} refinements spent; {}",
                        opts.max_meshes, v.reason
                    );
                }
                sol.rounds = rounds;
                sol.mesh_history = history;
                sol.iterations = iterations;
                timings.total_s = started.elapsed().as_secs_f64();
                sol.timings = timings;
                return Ok(sol);
            }
        }
    }
}

/// A mesh interval of a solution: its ends in normalised time, its grid points
/// `start..=end` and degree.
#[derive(Debug, Clone, Copy)]
struct Interval {
    a: f64,
    b: f64,
    start: usize,
    end: usize,
    degree: usize,
}

/// The mesh intervals of `sol` (one for Chebyshev–Lobatto).
fn intervals_of(sol: &OcpSolution) -> Vec<Interval> {
    let n = sol.s.len();
    if sol.method != Method::Mesh {
        return vec![Interval {
            a: 0.0,
            b: 1.0,
            start: 0,
            end: n - 1,
            degree: n - 1,
        }];
    }
    let mut start = 0;
    sol.mesh
        .windows(2)
        .zip(&sol.mesh_degrees)
        .map(|(w, &d)| {
            let iv = Interval {
                a: w[0],
                b: w[1],
                start,
                end: start + d,
                degree: d,
            };
            start += d;
            iv
        })
        .collect()
}

/// Per interval, the worst dense violation relative to its accepted level.
fn dense_excess(
    model: &Model,
    opts: &SolverOptions,
    verifier: &crate::verify::Verifier,
    samples: &DenseSamples,
    intervals: &[Interval],
) -> Vec<f64> {
    let mut out = vec![0.0f64; intervals.len()];
    for (item, v) in verifier.checks.items().zip(&samples.violation) {
        let level = allowance(model, opts, item);
        for (&s, &vk) in samples.s.iter().zip(v) {
            let k = intervals
                .partition_point(|iv| iv.b < s)
                .min(intervals.len() - 1);
            let r = if vk.is_nan() {
                f64::INFINITY
            } else {
                vk / level
            };
            out[k] = out[k].max(r);
        }
    }
    out
}

/// What to solve next, in this order: a mesh with a boundary on every control switch that
/// is not on one yet; if the solution is verified, nothing (`None`); on a multi-interval
/// mesh whose dynamics meet the tolerance, the same mesh (`Some(None)`) with check points
/// at the worst dense samples of the violated constraints; else the ph refinement.
#[allow(clippy::too_many_arguments)]
fn next_mesh(
    model: &Model,
    opts: &SolverOptions,
    sol: &OcpSolution,
    intervals: &[Interval],
    errors: &[f64],
    dense: &[f64],
    samples: &DenseSamples,
    verifier: &crate::verify::Verifier,
    check_points: &mut Vec<crate::nlp::CheckPoint>,
) -> Option<Option<Grid>> {
    let mut bounds: Vec<f64> = intervals.iter().map(|iv| iv.a).chain([1.0]).collect();
    let mut degrees: Vec<usize> = intervals.iter().map(|iv| iv.degree).collect();
    let switches = switch_times(model, sol, intervals);
    if place_switches(&mut bounds, &mut degrees, &switches, opts.mesh_tolerance) {
        return Grid::mesh(&bounds, &degrees).map(Some);
    }
    if sol.verification.verified {
        return None;
    }
    let dynamics_met = errors.iter().all(|&e| e <= opts.mesh_tolerance);
    if dynamics_met && sol.method == Method::Mesh {
        let before = check_points.len();
        check_points.extend(crate::refine::worst_samples(
            model, sol, samples, verifier, opts,
        ));
        crate::refine::dedup_check_points(check_points);
        if check_points.len() > before {
            return Some(None);
        }
    }
    refined(opts, intervals, errors, dense).map(Some)
}

/// The next mesh: every interval whose error or dense violation exceeds its tolerance has
/// its degree raised by the ph rule
/// (`P = ceil(log(e / tol) / log(N))`), or is split into equal intervals of
/// [`MIN_DEGREE`] once the degree would pass [`MAX_DEGREE`]. `None` when nothing changes.
fn refined(
    opts: &SolverOptions,
    intervals: &[Interval],
    errors: &[f64],
    dense: &[f64],
) -> Option<Grid> {
    let tol = opts.mesh_tolerance;
    let mut bounds = vec![0.0];
    let mut degrees = Vec::new();
    let mut changed = false;
    for (k, iv) in intervals.iter().enumerate() {
        let e = errors[k];
        let excess = (e / tol).max(dense[k]);
        let mut push = |b: f64, d: usize| {
            bounds.push(b);
            degrees.push(d);
        };
        if excess <= 1.0 || excess.is_nan() {
            push(iv.b, iv.degree);
            continue;
        }
        changed = true;
        let n = iv.degree.max(2) as f64;
        let p = ((excess.max(10.0)).ln() / n.ln()).ceil().max(1.0) as usize;
        if iv.degree + p <= MAX_DEGREE {
            push(iv.b, iv.degree + p);
        } else {
            let parts = (iv.degree + p).div_ceil(MIN_DEGREE).max(2);
            for i in 1..=parts {
                push(iv.a + (iv.b - iv.a) * i as f64 / parts as f64, MIN_DEGREE);
            }
        }
    }
    let m = degrees.len();
    bounds[m] = 1.0;
    if !changed {
        return None;
    }
    Grid::mesh(&bounds, &degrees)
}

/// A switch of a bounded control estimated inside a mesh interval (normalised time), and
/// whether it belongs to the interval's start boundary (`Some(true)`), its end boundary
/// (`Some(false)`) or neither (`None`: split there).
#[derive(Debug, Clone, Copy)]
struct Switch {
    s: f64,
    moves_start: Option<bool>,
}

/// Distance in normalised time below which a boundary counts as on its switch, for a mesh
/// tolerance `tol`: `1e-3 sqrt(tol)`. The objective's error from a misplaced switch is
/// quadratic in the distance, so far below `tol` at this one.
fn switch_tolerance(tol: f64) -> f64 {
    1e-3 * tol.sqrt()
}

/// Puts a mesh boundary on every switch: moves the interval's start or end boundary onto it,
/// or splits the interval there. Whether anything changed.
fn place_switches(
    bounds: &mut Vec<f64>,
    degrees: &mut Vec<usize>,
    switches: &[Switch],
    tol: f64,
) -> bool {
    let switch_tol = switch_tolerance(tol);
    let mut changed = false;
    // From the last interval back, so that splits do not shift the indices still to come.
    let mut sorted = switches.to_vec();
    sorted.sort_by(|a, b| b.s.total_cmp(&a.s));
    let mut done = vec![false; bounds.len()];
    for sw in sorted {
        let k = bounds
            .partition_point(|&b| b <= sw.s)
            .clamp(1, degrees.len())
            - 1;
        let (a, b) = (bounds[k], bounds[k + 1]);
        if sw.s - a <= switch_tol || b - sw.s <= switch_tol {
            continue;
        }
        let boundary = match sw.moves_start {
            Some(true) if k > 0 => Some(k),
            Some(false) if k + 2 < bounds.len() => Some(k + 1),
            _ => None,
        };
        match boundary {
            Some(i) if i < done.len() && !done[i] => {
                bounds[i] = sw.s;
                done[i] = true;
            }
            _ => {
                bounds.insert(k + 1, sw.s);
                let d = degrees[k];
                degrees.insert(k + 1, d);
                done.insert(k + 1, true);
            }
        }
        changed = true;
    }
    changed
}

/// The switches of the bounded controls: in an interval where a control's level before it
/// (the previous interval's control at its start, else its first value) and after it (the
/// next interval's first value, else its last) differ by over a third of its range, the
/// control is taken as a step between the two levels with the same integral: the step's
/// time is `a + h int_0^1 (u - after) / (before - after)`, by the interval's quadrature
/// (exact for its control polynomial). It moves the nearer boundary when within a quarter
/// of the interval from it, else splits the interval.
fn switch_times(model: &Model, sol: &OcpSolution, intervals: &[Interval]) -> Vec<Switch> {
    let grid = sol.grid();
    let m = intervals.len();
    let mut out = Vec::new();
    for (ci, c) in model.controls.iter().enumerate() {
        let (lo, hi) = (c.bounds.lo, c.bounds.hi);
        if !(lo.is_finite() && hi.is_finite() && hi > lo) {
            continue;
        }
        let u = &sol.controls[ci].values;
        let range = hi - lo;
        let at_bound = |v: f64| v > hi - 1e-3 * range || v < lo + 1e-3 * range;
        for (k, iv) in intervals.iter().enumerate() {
            let h = iv.b - iv.a;
            let last = if k + 1 == m { iv.end } else { iv.end - 1 };
            let before = if k > 0 {
                let p = intervals[k - 1];
                let row = grid.interpolation_row_of(iv.a - 1e-12 * (p.b - p.a), false);
                row.iter().map(|&(j, l)| l * u[j]).sum()
            } else {
                u[iv.start]
            };
            let after = if k + 1 < m { u[iv.end] } else { u[last] };
            let jump = (before - after).abs() > range / 3.0;
            if !jump || !(at_bound(before) || at_bound(after)) {
                continue;
            }
            let area: f64 = (iv.start..=last)
                .map(|j| grid.quad[j] * (u[j] - after) / (before - after))
                .sum::<f64>()
                / h;
            if !area.is_finite() {
                continue;
            }
            let s = iv.a + h * area.clamp(0.0, 1.0);
            let moves_start = if area < 0.25 && k > 0 {
                Some(true)
            } else if area > 0.75 && k + 1 < m {
                Some(false)
            } else {
                None
            };
            out.push(Switch { s, moves_start });
        }
    }
    out
}

/// The previous solution's iterate and multipliers carried to `nlp` on a new grid: the
/// primal start is the interpolated one the NLP was built with; each multiplier of a defect,
/// path constraint or bound at a grid point is interpolated as a density over the
/// quadrature weights (the costate estimate), the boundary multipliers are copied. `None`
/// unless both grids are collocated at every point (Chebyshev–Lobatto or the mesh method).
fn carried(model: &Model, nlp: &TranscribedNlp, p: &OcpSolution) -> Option<WarmStart> {
    let collocated = |m: Method| matches!(m, Method::ChebyshevLobatto | Method::Mesh);
    if !collocated(p.method) || !collocated(nlp.grid.method) || p.nlp.lambda.is_empty() {
        return None;
    }
    let old = p.grid();
    let (n_old, n_new) = (old.len(), nlp.grid.len());
    let l = nlp.layout;
    // Collocation point of each defect row (its single `b` entry).
    let point_of = |g: &Grid, r: usize| g.defects.get(r).and_then(|d| d.b.first()).map(|b| b.0);
    let density = |values: &[f64], g: &Grid| -> Vec<f64> {
        values
            .iter()
            .zip(&g.quad)
            .map(|(v, q)| if *q > 0.0 { v / q } else { 0.0 })
            .collect()
    };
    let at_new = |dens: &[f64], j: usize| old.interpolate(dens, nlp.grid.s[j]) * nlp.grid.quad[j];
    // Old multipliers by kind and point.
    let mut defect = vec![vec![0.0; n_old]; l.ns];
    let mut path: std::collections::HashMap<usize, Vec<f64>> = Default::default();
    let mut boundary = std::collections::HashMap::new();
    for (r, kind) in p.nlp.rows.iter().enumerate() {
        let lam = p.nlp.lambda.get(r).copied().unwrap_or(0.0);
        match *kind {
            RowKind::Defect { state, r } => {
                if let Some(j) = point_of(&old, r) {
                    defect[state][j] = lam;
                }
            }
            RowKind::Path { c, j } => path.entry(c).or_insert_with(|| vec![0.0; n_old])[j] = lam,
            RowKind::Boundary { c } => {
                boundary.insert(c, lam);
            }
            _ => {}
        }
    }
    let defect: Vec<Vec<f64>> = defect.iter().map(|d| density(d, &old)).collect();
    let path: std::collections::HashMap<usize, Vec<f64>> = path
        .into_iter()
        .map(|(c, v)| (c, density(&v, &old)))
        .collect();
    let lambda: Vec<f64> = nlp
        .rows
        .iter()
        .map(|kind| match *kind {
            RowKind::Defect { state, r } => {
                point_of(&nlp.grid, r).map_or(0.0, |j| at_new(&defect[state], j))
            }
            RowKind::Path { c, j } => path.get(&c).map_or(0.0, |d| at_new(d, j)),
            RowKind::Boundary { c } => boundary.get(&c).copied().unwrap_or(0.0),
            _ => 0.0,
        })
        .collect();
    // Bound multipliers of the grid variables as densities; the others copied.
    let old_layout = crate::nlp::Layout::new(model, n_old);
    let carry_bounds = |z: &[f64]| -> Vec<f64> {
        let mut out = vec![0.0; nlp.n()];
        if z.len() != old_layout.n() {
            return out;
        }
        for v in 0..l.nz() {
            let vals: Vec<f64> = (0..n_old).map(|j| z[old_layout.col(j, v)]).collect();
            let dens = density(&vals, &old);
            for j in 0..n_new {
                out[l.col(j, v)] = at_new(&dens, j).max(0.0);
            }
        }
        for c in l.n_points * l.nz()..nlp.n() {
            let oc = c - l.n_points * l.nz() + old_layout.n_points * old_layout.nz();
            out[c] = z.get(oc).copied().unwrap_or(0.0);
        }
        out
    };
    let mut x = vec![0.0; nlp.n()];
    nlp.initial_point(&mut x);
    Some(WarmStart {
        x,
        lambda,
        z_l: carry_bounds(&p.nlp.z_l),
        z_u: carry_bounds(&p.nlp.z_u),
    })
}
