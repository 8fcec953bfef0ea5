//! `thesis wafer`: the wafer-handling robot of Section 5.4 (5.33)-(5.36), solved raw or
//! verified, checked densely beside the path-velocity-decomposition baseline, and plotted
//! (Figs. 5.8-5.12 analogues).

use std::path::Path;
use std::time::Instant;

use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription};
use robotics::models::{wafer_centre, WAFER_LIMITS};
use robotics::pvd::wafer_baseline;
use robotics::wafer::{check_dense, wafer_case, wafer_ocp, DenseCheck, Peaks};
use serde::Serialize;

use crate::error::Result;
use crate::motion::joint_motion;
use crate::SolveReport;

/// Dense samples of the report's independent check.
pub const DENSE_SAMPLES: usize = 4000;

/// Options of the verified solve (the `thesis` command's default): check points until, on the
/// dense samples, the joint rates and the wafer acceleration exceed their Table 5.1 limits by
/// at most 1 % (the report's check allows 2 %: the margin covers the coarser sampling here),
/// and the sphere constraints are violated by at most 1e-3 of squared distance (about 1 mm,
/// inside the clearance ε = 5 mm). `refine = false`: the raw transcription.
pub fn wafer_options(refine: bool) -> SolverOptions {
    SolverOptions {
        refine,
        tolerance: 1e-3,
        // The rates are scaled by their limits.
        bound_tolerance: 0.01,
        path_tolerances: vec![(
            "wafer acceleration".to_string(),
            0.01 * WAFER_LIMITS.wafer_acceleration,
        )],
        // Rounds at NLP tolerance 1e-4, the verified one polished at 1e-8 (measured, best of
        // 5: case 1 63 -> 53 ms, 52 -> 41 iterations; case 2 121 -> 81 ms, 80 -> 50).
        round_tol: 1e-4,
        // The jerk is bang-bang: once its bound is violated between knots, check it at the
        // lesser overshoots too (measured, instructions of the verified solve: case 2 -27 %,
        // 50 -> 38 iterations; case 1 -2 %).
        bound_peak_fraction: 0.25,
        ..Default::default()
    }
}

/// [`check_dense`] of a solution of [`wafer_ocp`] (its interpolants) at `n + 1` samples.
pub fn check_solution(sol: &OcpSolution, n: usize) -> Result<DenseCheck> {
    let motion = joint_motion::<3>(sol, None)?;
    Ok(check_dense(sol.tf, n, &motion)?)
}

/// What `thesis wafer --json` writes.
#[derive(Serialize)]
pub struct WaferResult {
    /// Test case (1 or 2).
    pub case: u8,
    /// The solve.
    #[serde(flatten)]
    pub solve: SolveReport,
    /// Smallest sphere clearance of the independent dense check (m).
    pub min_clearance_dense_m: f64,
    /// Peak ratios of the independent dense check.
    pub peak: Peaks,
    /// Final time of the PVD baseline (s).
    pub baseline_tf: f64,
    /// Peak ratios of the PVD baseline.
    pub baseline_peak: Peaks,
}

/// A solved case with what its plots need.
pub struct WaferRun {
    /// The JSON result.
    pub result: WaferResult,
    /// The solution.
    pub sol: OcpSolution,
    /// Its independent dense check.
    pub dense: DenseCheck,
    /// The initial guess's wafer-centre path (a straight joint line).
    pub guess: Vec<[f64; 2]>,
    /// The PVD baseline's dense check.
    pub baseline: DenseCheck,
}

/// Solves test case `case` at `knots` CGL knots with every limit tightened by `margin`, raw or
/// verified, and checks it and the PVD baseline densely.
pub fn run_wafer(case: u8, knots: usize, margin: f64, refine: bool) -> Result<WaferRun> {
    let t = Instant::now();
    let (q0, qf) = wafer_case(case)?;
    let w = wafer_ocp(q0, qf, margin)?;
    let sol = w.ocp.solve(
        &Transcription::chebyshev_lobatto(knots),
        &wafer_options(refine),
    )?;
    let total = t.elapsed().as_secs_f64();
    let dense = check_solution(&sol, DENSE_SAMPLES)?;
    let base = wafer_baseline(&q0, &qf)?;
    let baseline = check_dense(base.tf, DENSE_SAMPLES, &|t| {
        let s = base.sample(t);
        let a = |v: &Vec<f64>| [v[0], v[1], v[2]];
        [a(&s[0]), a(&s[1]), a(&s[2]), a(&s[3])]
    })?;
    let guess = (0..=200)
        .map(|k| {
            let s = k as f64 / 200.0;
            let q: Vec<f64> = (0..3).map(|i| q0[i] + s * (qf[i] - q0[i])).collect();
            let c = wafer_centre(&q).map(|c| [c.x, c.y]);
            c.unwrap_or([f64::NAN; 2])
        })
        .collect();
    let result = WaferResult {
        case,
        solve: SolveReport::of(&sol, 3, total),
        min_clearance_dense_m: dense.min_clearance_m,
        peak: dense.peak,
        baseline_tf: base.tf,
        baseline_peak: baseline.peak,
    };
    Ok(WaferRun {
        result,
        sol,
        dense,
        guess,
        baseline,
    })
}

/// The one-line summary `thesis wafer` and `thesis all` print.
pub fn summary_line(r: &WaferResult) -> String {
    format!(
        "wafer case {}: {} t_f = {:.4} s (baseline {:.4} s), {} iterations, {} check points, total {:.3} s, dense violation {:.2e}, clearance {:.4} m, peaks v {:.3} a {:.3} j {:.3} wafer {:.3}",
        r.case, r.solve.status, r.solve.tf, r.baseline_tf, r.solve.iterations, r.solve.check_points, r.solve.total_time_s, r.solve.max_violation_dense,
        r.min_clearance_dense_m, r.peak.joint_velocity_ratio, r.peak.joint_acceleration_ratio, r.peak.joint_jerk_ratio, r.peak.wafer_acceleration_ratio
    )
}

/// Writes the wafer figures (Figs. 5.8-5.12 analogues) of a verified run into `dir`; returns
/// the file names. See [`crate::figures::wafer::wafer_figures`] for the raw run's profiles.
pub fn wafer_plots(run: &WaferRun, dir: &Path) -> Result<Vec<String>> {
    Ok(crate::figures::names(
        &crate::figures::wafer::wafer_figures(run, None, dir)?,
    ))
}
