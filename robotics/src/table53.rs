//! The study of Table 5.3: the 6-axis problem (5.37)-(5.43) over a grid of knot counts,
//! jerk weights μ and initialisations, each cell solved raw (the thesis's knot setting) and
//! verified (check points and refinement), in parallel with rayon.
//!
//! Models hold `Expr` graphs that are not `Send`, so every cell builds its own model on the
//! worker thread that solves it; only plain numbers cross threads.

use std::time::Instant;

use ocp_core::Model;
use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription, Verification};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::RoboticsError;
use crate::sixaxis::{
    check_solution, sixaxis_middle, sixaxis_ocp, Init, SixAxisCheck, SixAxisSettings,
};

/// Knot counts N + 1 of Table 5.3.
pub const TABLE53_KNOTS: [usize; 9] = [8, 10, 11, 12, 14, 15, 16, 18, 19];
/// Jerk weights μ of Table 5.3.
pub const TABLE53_MU: [f64; 3] = [0.0, 0.3, 10.0];
/// Dense samples of the safety check.
pub const DENSE_SAMPLES: usize = 2000;

/// A dense check passes when every enforced limit is met within 2 % and no sphere is entered
/// by more than 1 mm (surface distance ≥ -1 mm), position limits within 1e-3 rad.
pub fn passes(c: &SixAxisCheck) -> bool {
    let ok = |a: &[f64; 6]| a.iter().all(|r| *r <= 1.02);
    ok(&c.joint_velocity_ratio)
        && ok(&c.motor_torque_ratio)
        && ok(&c.torque_rate_ratio)
        && c.position_violation <= 1e-3
        && c.min_clearance_m >= -1e-3
}

/// The initialisation by name: `naive` or `intuitive`.
pub fn init_by_name(name: &str) -> Result<Init, RoboticsError> {
    match name {
        "naive" => Ok(Init::Naive),
        "intuitive" => Ok(Init::Intuitive(sixaxis_middle())),
        other => Err(RoboticsError::InvalidModel(format!(
            "init must be naive or intuitive, got `{other}`"
        ))),
    }
}

/// One solve: the solution, its dense check and the wall time (model build + transcription +
/// solve + refinement).
pub struct SixAxisRun {
    /// The solution.
    pub sol: OcpSolution,
    /// Its dense check.
    pub check: SixAxisCheck,
    /// Wall time (s), without the dense check.
    pub time_s: f64,
}

/// The solver settings of every 6-axis solve. Verification: 1e-3 in each row's units, i.e.
/// 0.1 % of a limit on the normalised torque rows and 1 mm on the sphere rows (which keep
/// ε = 10 mm), and on the variable bounds 0.2 % of the variable's scale (the speed limit for
/// q̇): inside the margins (2 % of a limit, 1 mm into a sphere) with room to spare. An
/// absolute 1e-3 rad/s on the speeds would cost N + 1 = 12 a third round that only moves a
/// 0.12 % speed excess. NLP tolerance 1e-6 (acceptable level 1e-4 over 5 iterations); barrier
/// parameter starting at 1e-4 (the problem is well scaled; the refinement rounds' warm starts
/// use the transcription's `refine_mu_init`).
pub fn sixaxis_options(refine: bool) -> SolverOptions {
    let mut opts = SolverOptions {
        refine,
        tolerance: 1e-3,
        bound_tolerance: 2e-3,
        ..Default::default()
    };
    opts.nlp.tol = 1e-6;
    opts.nlp.mu_init = 1e-4;
    // μ = 0 leaves the jerk free off the active arcs: the IPM then creeps along a flat valley
    // (N + 1 = 18: t_f falls by 7e-5 s over 300 iterations at a dual infeasibility of 3e-6).
    // Ipopt's acceptable-point rule stops there (368 -> 63 iterations, t_f 1e-4 s higher),
    // reported as SolvedToAcceptableLevel.
    opts.nlp.acceptable_tol = 1e-4;
    opts.nlp.acceptable_iter = 5;
    // Failing naive starts would otherwise run to 3000 iterations; the thesis's table marks
    // them as failures too.
    opts.nlp.max_iter = 1000;
    opts
}

/// Solves the problem of `s` at `knots` CGL knots, raw (`refine = false`) or verified.
pub fn solve_sixaxis(
    s: &SixAxisSettings,
    knots: usize,
    refine: bool,
) -> Result<SixAxisRun, RoboticsError> {
    let t = Instant::now();
    let w = sixaxis_ocp(s)?;
    let opts = sixaxis_options(refine);
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(knots), &opts)
        .map_err(|e| RoboticsError::InvalidModel(e.to_string()))?;
    let time_s = t.elapsed().as_secs_f64();
    let check = check_solution(s, &sol, DENSE_SAMPLES)?;
    Ok(SixAxisRun { sol, check, time_s })
}

/// Verifies a raw run: `None` if its own dense verification already meets the tolerance (it is
/// then the verified result); otherwise the refinement loop (check points at the worst
/// samples, then more knots) starts warm from it, with at most `max_rounds` rounds of at most
/// `round_iter` NLP iterations each. The time is the whole computation, the raw solve's
/// included.
pub fn verify_sixaxis(
    s: &SixAxisSettings,
    knots: usize,
    raw: &SixAxisRun,
    max_rounds: usize,
    round_iter: usize,
) -> Result<Option<SixAxisRun>, RoboticsError> {
    let t = Instant::now();
    let mut opts = sixaxis_options(true);
    let model = sixaxis_ocp(s)?
        .ocp
        .build()
        .map_err(|e| RoboticsError::InvalidModel(e.to_string()))?;
    if is_solved(&raw.sol.status) && meets_tolerance(&model, &raw.sol.verification, &opts) {
        return Ok(None);
    }
    opts.max_rounds = max_rounds;
    opts.nlp.max_iter = round_iter;
    let sol = ocp_transcribe::solve_warm(
        &model,
        &Transcription::chebyshev_lobatto(knots),
        &opts,
        &raw.sol,
    )
    .map_err(|e| RoboticsError::InvalidModel(e.to_string()))?;
    let time_s = raw.time_s + t.elapsed().as_secs_f64();
    let check = check_solution(s, &sol, DENSE_SAMPLES)?;
    Ok(Some(SixAxisRun { sol, check, time_s }))
}

/// The refinement loop's acceptance rule applied to a verification: every constraint's worst
/// dense violation within `tolerance`, a variable bound's within `max(tolerance,
/// bound_tolerance * scale)`.
pub fn meets_tolerance(model: &Model, v: &Verification, opts: &SolverOptions) -> bool {
    !v.max_violation_dense.is_nan()
        && v.worst.iter().all(|w| {
            let scale = model
                .grid()
                .find(|x| x.name == w.name)
                .map_or(0.0, |x| x.scale.abs());
            w.violation <= opts.tolerance.max(opts.bound_tolerance * scale)
        })
}

/// Whether a status counts as solved.
pub fn is_solved(s: &ocp_nlp::Status) -> bool {
    matches!(
        s,
        ocp_nlp::Status::Solved | ocp_nlp::Status::SolvedToAcceptableLevel
    )
}

/// One cell of Table 5.3.
#[derive(Clone, Debug, Serialize)]
pub struct Table53Cell {
    /// N + 1.
    pub knots: usize,
    /// Jerk weight.
    pub mu: f64,
    /// `naive` or `intuitive`.
    pub init: String,
    /// Raw solve (the thesis's setting): status.
    pub status: String,
    /// Raw: computation time (s), model build included.
    pub time_s: f64,
    /// Raw: final time (s).
    pub tf: f64,
    /// Raw: NLP iterations.
    pub iterations: usize,
    /// Raw: passes the dense check (2 % of every limit, 1 mm into a sphere).
    pub raw_passes_dense: bool,
    /// Raw: smallest dense clearance (m).
    pub raw_min_clearance_m: f64,
    /// Verified solve: status.
    pub verified_status: String,
    /// Verified: final time (s).
    pub verified_tf: f64,
    /// Verified: NLP iterations after the raw solve.
    pub verified_iterations: usize,
    /// Verified: computation time (s), the raw solve it starts from included.
    pub verified_time_s: f64,
    /// Verified: check points added.
    pub verified_check_points: usize,
    /// Verified: passes the dense check.
    pub verified_passes_dense: bool,
    /// An error message if a solve returned one.
    pub error: Option<String>,
}

/// Limits of a cell's verification. μ = 0 has no jerk penalty, so wherever no limit is active
/// the jerk is free and the raw interpolant swings between the knots (to several times a limit
/// at N + 1 = 14): each round's check points fix a peak and the next one appears, and every
/// check point on a torque row couples all knots densely in the KKT matrix. Those cells get a
/// budget in iterations (reproducible, unlike seconds on a shared machine); the others the
/// solver's default rounds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CellBudget {
    /// Most refinement rounds for μ = 0.
    pub mu0_rounds: usize,
    /// Most NLP iterations per refinement round for μ = 0.
    pub mu0_round_iter: usize,
}

impl Default for CellBudget {
    fn default() -> Self {
        CellBudget {
            mu0_rounds: 2,
            mu0_round_iter: 30,
        }
    }
}

/// Solves one cell (raw, then verified from it).
pub fn table53_cell(knots: usize, mu: f64, init: &str, budget: &CellBudget) -> Table53Cell {
    let mut cell = Table53Cell {
        knots,
        mu,
        init: init.to_string(),
        status: "Error".into(),
        time_s: f64::NAN,
        tf: f64::NAN,
        iterations: 0,
        raw_passes_dense: false,
        raw_min_clearance_m: f64::NAN,
        verified_status: "Error".into(),
        verified_tf: f64::NAN,
        verified_iterations: 0,
        verified_time_s: f64::NAN,
        verified_check_points: 0,
        verified_passes_dense: false,
        error: None,
    };
    let s = match init_by_name(init) {
        Ok(i) => SixAxisSettings {
            mu,
            init: i,
            ..Default::default()
        },
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let raw = match solve_sixaxis(&s, knots, false) {
        Ok(r) => {
            cell.status = format!("{:?}", r.sol.status);
            cell.time_s = r.time_s;
            cell.tf = r.sol.tf;
            cell.iterations = r.sol.iterations;
            cell.raw_passes_dense = is_solved(&r.sol.status) && passes(&r.check);
            cell.raw_min_clearance_m = r.check.min_clearance_m;
            r
        }
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let (rounds, round_iter) = if mu == 0.0 {
        (budget.mu0_rounds, budget.mu0_round_iter)
    } else {
        let d = sixaxis_options(true);
        (d.max_rounds, d.nlp.max_iter)
    };
    match verify_sixaxis(&s, knots, &raw, rounds, round_iter) {
        Ok(v) => {
            let extra = v.as_ref().map_or(0, |r| r.sol.iterations);
            let r = v.as_ref().unwrap_or(&raw);
            cell.verified_status = format!("{:?}", r.sol.status);
            cell.verified_iterations = extra;
            cell.verified_tf = r.sol.tf;
            cell.verified_time_s = r.time_s;
            cell.verified_check_points = r.sol.check_points.len();
            cell.verified_passes_dense = is_solved(&r.sol.status) && passes(&r.check);
        }
        Err(e) => cell.error = Some(e.to_string()),
    }
    cell
}

/// The whole grid, in parallel; `progress` is called once per finished cell (from the worker
/// threads). Cells come back in table order (knots, then μ, then naive before intuitive).
pub fn table53(
    knots: &[usize],
    mus: &[f64],
    budget: &CellBudget,
    progress: &(dyn Fn(&Table53Cell) + Sync),
) -> Vec<Table53Cell> {
    let mut jobs = Vec::new();
    for &n in knots {
        for &mu in mus {
            for init in ["naive", "intuitive"] {
                jobs.push((n, mu, init));
            }
        }
    }
    jobs.par_iter()
        .map(|&(n, mu, init)| {
            let c = table53_cell(n, mu, init, budget);
            progress(&c);
            c
        })
        .collect()
}

/// Table 5.3 as the thesis prints it: one row per N + 1, a column per (μ, init), each cell
/// `computation time / t_f` (raw), `failed` for an unsolved cell, `*` when the raw result
/// fails the dense check.
pub fn format_table53(cells: &[Table53Cell], knots: &[usize], mus: &[f64]) -> String {
    let mut out = String::from("| N+1 |");
    for mu in mus {
        for init in ["naive", "intuitive"] {
            out.push_str(&format!(" μ={mu} {init} |"));
        }
    }
    out.push('\n');
    out.push_str(&"|---".repeat(1 + 2 * mus.len()));
    out.push_str("|\n");
    for &n in knots {
        out.push_str(&format!("| {n} |"));
        for &mu in mus {
            for init in ["naive", "intuitive"] {
                let c = cells
                    .iter()
                    .find(|c| c.knots == n && c.mu == mu && c.init == init);
                let text = match c {
                    Some(c) if c.status == "Solved" || c.status == "SolvedToAcceptableLevel" => {
                        format!(
                            "{:.2} / {:.4}{}",
                            c.time_s,
                            c.tf,
                            if c.raw_passes_dense { "" } else { "*" }
                        )
                    }
                    Some(c) => format!("failed ({})", c.status),
                    None => "-".into(),
                };
                out.push_str(&format!(" {text} |"));
            }
        }
        out.push('\n');
    }
    out
}
