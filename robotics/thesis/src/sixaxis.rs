//! `thesis sixaxis` and `thesis poses`: the 6-axis robot of Section 5.4 (5.37)-(5.43) with the
//! solver settings every 6-axis run uses, its dense safety check, the start/target pairs of
//! Fig. 5.20, and the Figs. 5.16-5.19 analogues.

use std::path::Path;
use std::time::Instant;

use ocp_core::Model;
use ocp_nlp::WarmStartMu;
use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription, Verification};
use robotics::models::{m16ib20, m16ib20_spheres};
use robotics::sixaxis::{
    check_dense, deg, sixaxis_middle, sixaxis_ocp, Init, SixAxisCheck, SixAxisClearance,
    SixAxisSettings,
};
use serde::Serialize;

use crate::error::{Result, ThesisError};
use crate::files::write_json;
use crate::motion::joint_motion;
use crate::SolveReport;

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
pub fn init_by_name(name: &str) -> Result<Init> {
    match name {
        "naive" => Ok(Init::Naive),
        "intuitive" => Ok(Init::Intuitive(sixaxis_middle())),
        other => Err(ThesisError::InvalidArgument {
            what: "init",
            expected: "naive or intuitive",
            got: other.to_string(),
        }),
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
/// q̇): inside the dense check's margins ([`passes`]: 2 % of a limit, 1 mm into a sphere) with room to spare. An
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
pub fn solve_sixaxis(s: &SixAxisSettings, knots: usize, refine: bool) -> Result<SixAxisRun> {
    let t = Instant::now();
    let w = sixaxis_ocp(s)?;
    let opts = sixaxis_options(refine);
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(knots), &opts)?;
    let time_s = t.elapsed().as_secs_f64();
    let check = check_solution(s, &sol, DENSE_SAMPLES)?;
    Ok(SixAxisRun { sol, check, time_s })
}

/// Verifies a raw run: `None` if its own dense verification already meets the tolerance (it is
/// then the verified result); otherwise the refinement loop (check points at the worst
/// samples, then more knots) starts warm from it, with at most `max_rounds` rounds of at most
/// `round_iter` NLP iterations each (warm-started at the barrier parameter of
/// `ocp_nlp::WarmStartMu::MuInit` for μ = 0, of the default rule otherwise). The time is the
/// whole computation, the raw solve's included.
pub fn verify_sixaxis(
    s: &SixAxisSettings,
    knots: usize,
    raw: &SixAxisRun,
    max_rounds: usize,
    round_iter: usize,
) -> Result<Option<SixAxisRun>> {
    let t = Instant::now();
    let mut opts = sixaxis_options(true);
    let model = sixaxis_ocp(s)?.ocp.build()?;
    if is_solved(&raw.sol.status) && meets_tolerance(&model, &raw.sol.verification, &opts) {
        return Ok(None);
    }
    opts.max_rounds = max_rounds;
    opts.nlp.max_iter = round_iter;
    // μ = 0 leaves the jerk free off the active arcs (a flat valley): there the first warm
    // round's re-solve from mu_init moves the raw optimum along the valley, which the next
    // rounds' check points then solve from better. Measured over Table 5.3's verifications
    // (`cargo run --release -p thesis --example warm_mu`): at μ = 0, 5 of 18 pass with
    // `MuInit` (1013 iterations), 4 with `Complementarity` (598); at μ > 0 all 24 pass with
    // either, in 581 and 466 iterations.
    if s.mu == 0.0 {
        opts.nlp.warm_start_mu = WarmStartMu::MuInit;
    }
    let sol = ocp_transcribe::solve_warm(
        &model,
        &Transcription::chebyshev_lobatto(knots),
        &opts,
        &raw.sol,
    )?;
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

/// [`check_dense`] of a solution of [`sixaxis_ocp`] (its interpolants) at `n + 1` samples.
pub fn check_solution(s: &SixAxisSettings, sol: &OcpSolution, n: usize) -> Result<SixAxisCheck> {
    // The grid (with its differentiation matrix) once, not per sample and variable.
    let grid = sol.grid();
    let motion = joint_motion::<6>(sol, Some(&grid))?;
    Ok(check_dense(s, sol.tf, n, &motion)?)
}

/// What `thesis sixaxis --json` writes.
#[derive(Serialize)]
pub struct SixAxisResult {
    /// The solve.
    #[serde(flatten)]
    pub solve: SolveReport,
    /// Smallest clearance of the dense check (m).
    pub min_clearance_dense_m: f64,
    /// Smallest clearances by kind (m).
    pub clearance_dense_m: SixAxisClearance,
    /// Peak ratios against the enforced limits.
    pub peak: SixAxisPeaks,
    /// The limits and sphere rows at (or within 1 % of) their bounds.
    pub active: Vec<String>,
    /// Jerk weight μ.
    pub mu: f64,
    /// Initialisation name.
    pub init: String,
}

/// Per-joint peak ratios of a 6-axis motion.
#[derive(Serialize)]
pub struct SixAxisPeaks {
    /// max |q̇_i| / limit.
    pub joint_velocity_ratio: [f64; 6],
    /// max |R τ_m,i| / limit.
    pub motor_torque_ratio: [f64; 6],
    /// max |R τ̇_m,i| / limit.
    pub torque_rate_ratio: [f64; 6],
}

/// The largest entry of a per-joint ratio.
pub fn max6(a: &[f64; 6]) -> f64 {
    a.iter().cloned().fold(0.0, f64::max)
}

/// The limits at 99 % or more of their bound and the sphere rows within 1 mm of the clearance
/// ε (or penetrated), as readable names.
fn active_set(c: &SixAxisCheck) -> Vec<String> {
    let mut active = Vec::new();
    for i in 0..6 {
        for (what, r) in [
            ("joint velocity", c.joint_velocity_ratio[i]),
            ("motor torque", c.motor_torque_ratio[i]),
            ("motor torque rate", c.torque_rate_ratio[i]),
        ] {
            if r >= 0.99 {
                active.push(format!("{what} {}", i + 1));
            }
        }
    }
    for (what, v) in [
        ("obstacle", c.clearance.obstacle),
        ("self collision", c.clearance.self_collision),
        ("workspace", c.clearance.workspace),
    ] {
        if v < 0.0 {
            active.push(format!("{what} (penetrated by {:.3} m between knots)", -v));
        } else if v <= m16ib20_spheres().epsilon + 1e-3 {
            active.push(what.to_string());
        }
    }
    active
}

/// Solves the scenario at `knots` CGL knots with jerk weight `mu` from the named
/// initialisation, raw or verified.
pub fn run_sixaxis(knots: usize, mu: f64, init: &str, refine: bool) -> Result<SixAxisResult> {
    let settings = SixAxisSettings {
        mu,
        init: init_by_name(init)?,
        ..Default::default()
    };
    // Total: model, transcription, solves and refinement (the thesis's set-up + solve); the
    // dense check of the report is not part of it.
    let run = solve_sixaxis(&settings, knots, refine)?;
    let (sol, c) = (run.sol, run.check);
    Ok(SixAxisResult {
        solve: SolveReport::of(&sol, 6, run.time_s),
        min_clearance_dense_m: c.min_clearance_m,
        active: active_set(&c),
        clearance_dense_m: c.clearance,
        peak: SixAxisPeaks {
            joint_velocity_ratio: c.joint_velocity_ratio,
            motor_torque_ratio: c.motor_torque_ratio,
            torque_rate_ratio: c.torque_rate_ratio,
        },
        mu,
        init: init.to_string(),
    })
}

/// The one-line summary `thesis sixaxis` and `thesis all` print.
pub fn six_summary(r: &SixAxisResult) -> String {
    format!(
        "sixaxis N+1 = {} mu = {} {}: {} t_f = {:.4} s, {} iterations, {} check points, total {:.3} s, dense violation {:.2e}, clearance {:.4} m, peak v {:.3} torque {:.3} rate {:.3}, active {:?}",
        r.solve.knots, r.mu, r.init, r.solve.status, r.solve.tf, r.solve.iterations, r.solve.check_points, r.solve.total_time_s, r.solve.max_violation_dense,
        r.min_clearance_dense_m, max6(&r.peak.joint_velocity_ratio), max6(&r.peak.motor_torque_ratio), max6(&r.peak.torque_rate_ratio), r.active
    )
}

/// Start/target pairs for `thesis poses` (deg, URDF convention): inside Table 5.2's limits,
/// flange above the floor margin, robot spheres clear of the obstacle at (1.15, 0, 0.35) m
/// (checked at run time before solving).
const POSES: [(&str, [f64; 6], [f64; 6]); 4] = [
    (
        "scenario",
        [-59.04, 41.64, -13.55, 0.0, -34.81, 59.04],
        [59.04, 41.64, -13.55, 0.0, -34.81, -59.04],
    ),
    (
        "short swing",
        [-30.0, 30.0, -10.0, 0.0, -50.0, 30.0],
        [45.0, 45.0, -5.0, 0.0, -40.0, -45.0],
    ),
    (
        "behind",
        [120.0, 20.0, -20.0, 0.0, -50.0, 0.0],
        [-120.0, 20.0, -20.0, 0.0, -50.0, 0.0],
    ),
    (
        "reach and wrist",
        [-45.0, 50.0, 0.0, 30.0, -60.0, 0.0],
        [45.0, 10.0, -40.0, -30.0, -30.0, 90.0],
    ),
];

/// One pose pair's outcome in `thesis poses --json`.
#[derive(Serialize)]
struct PoseResult {
    name: String,
    q0_deg: [f64; 6],
    qf_deg: [f64; 6],
    status: String,
    tf: f64,
    iterations: usize,
    time_s: f64,
    passes_dense: bool,
    check: SixAxisCheck,
}

/// One start/target pair of [`solve_poses`]: its name, the settings it was solved with (the
/// initialisation that succeeded) and the run.
pub struct PoseRun {
    /// The pair's name.
    pub name: String,
    /// Start and target (deg).
    pub q0_deg: [f64; 6],
    /// Target (deg).
    pub qf_deg: [f64; 6],
    /// The settings of the solve kept.
    pub settings: SixAxisSettings,
    /// The solve and its dense check.
    pub run: SixAxisRun,
}

/// Every start/target pair (the analogue of Fig. 5.20) solved verified at N + 1 = 12,
/// μ = 0.3, from the raised-midpoint start with the naive line as fallback; prints a line
/// each.
pub fn solve_poses() -> Result<Vec<PoseRun>> {
    use rayon::prelude::*;
    let chain = m16ib20()?;
    let spheres = m16ib20_spheres();
    // The pairs are independent: solved in parallel, printed in order.
    let runs = POSES
        .par_iter()
        .map(|(name, a, b)| -> Result<PoseRun> {
            let s = SixAxisSettings {
                q0: deg(*a),
                qf: deg(*b),
                mu: 0.3,
                init: Init::Naive,
                ..Default::default()
            };
            for q in [s.q0, s.qf] {
                let c = spheres.clearances(&chain, &q)?;
                if c.min() < spheres.epsilon {
                    return Err(ThesisError::PoseNotClear {
                        name: name.to_string(),
                        clearance: c.min(),
                    });
                }
            }
            // The intuitive start for a general pair: the midpoint raised (shoulder back,
            // elbow and wrist up), as q_mid is for the scenario; the naive line as fallback.
            let mid: [f64; 6] = std::array::from_fn(|i| 0.5 * (s.q0[i] + s.qf[i]));
            let raised = deg([0.0, 0.0, -20.0, 0.0, -70.0, 0.0]);
            let mut m = mid;
            for i in [1, 2, 4] {
                m[i] = raised[i].min(mid[i]).max(mid[i] - 0.7);
            }
            let first = SixAxisSettings {
                init: Init::Intuitive(m),
                ..s.clone()
            };
            let mut r = solve_sixaxis(&first, 12, true)?;
            let mut si = first;
            if !is_solved(&r.sol.status) {
                si = SixAxisSettings {
                    init: Init::Naive,
                    ..s.clone()
                };
                r = solve_sixaxis(&si, 12, true)?;
            }
            Ok(PoseRun {
                name: name.to_string(),
                q0_deg: *a,
                qf_deg: *b,
                settings: si,
                run: r,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    for p in &runs {
        let r = &p.run;
        println!(
            "pose {}: {:?} t_f = {:.4} s, {} iterations, {:.3} s, dense {}",
            p.name,
            r.sol.status,
            r.sol.tf,
            r.sol.iterations,
            r.time_s,
            if passes(&r.check) { "pass" } else { "FAIL" }
        );
    }
    Ok(runs)
}

/// `thesis poses`: [`solve_poses`], optionally the JSON results and the plots (the pairs'
/// paths together, Fig. 5.20, and each pair's path and profiles).
pub fn run_poses(json: Option<&Path>, plot: Option<&Path>) -> Result<()> {
    let runs = solve_poses()?;
    if let Some(dir) = plot {
        let pairs: Vec<(String, OcpSolution)> = runs
            .iter()
            .map(|p| (p.name.clone(), p.run.sol.clone()))
            .collect();
        crate::figures::sixaxis::poses_figure(&pairs, dir)?;
        for p in &runs {
            let tag = format!("pose_{}", p.name.replace(' ', "_"));
            crate::figures::sixaxis::solution_figures(
                &p.settings,
                &p.run.sol,
                (Some("5.20"), "5.20"),
                &tag,
                dir,
            )?;
        }
    }
    if let Some(p) = json {
        let results: Vec<PoseResult> = runs
            .into_iter()
            .map(|p| PoseResult {
                status: format!("{:?}", p.run.sol.status),
                tf: p.run.sol.tf,
                iterations: p.run.sol.iterations,
                time_s: p.run.time_s,
                passes_dense: passes(&p.run.check),
                name: p.name,
                q0_deg: p.q0_deg,
                qf_deg: p.qf_deg,
                check: p.run.check,
            })
            .collect();
        write_json(p, &results)?;
    }
    Ok(())
}

/// The Figs. 5.16-5.18 analogues of one solve (see
/// [`crate::figures::sixaxis::solution_figures`]): the payload path in top and side views and
/// the joint speed, motor torque and torque-rate profiles; returns the file names.
pub fn sixaxis_plots(
    s: &SixAxisSettings,
    sol: &OcpSolution,
    dir: &Path,
    tag: &str,
) -> Result<Vec<String>> {
    let profiles = if sol.times.len() >= 30 {
        "5.18"
    } else {
        "5.17"
    };
    Ok(crate::figures::names(
        &crate::figures::sixaxis::solution_figures(s, sol, (Some("5.16"), profiles), tag, dir)?,
    ))
}
