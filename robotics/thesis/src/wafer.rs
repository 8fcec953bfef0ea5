//! `thesis wafer`: the wafer-handling robot of Section 5.4 (5.33)-(5.36), solved raw or
//! verified, checked densely beside the path-velocity-decomposition baseline, and plotted
//! (Figs. 5.8-5.12 analogues).

use std::path::Path;
use std::time::Instant;

use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription};
use robotics::models::{wafer_centre, wafer_robot, wafer_spheres, WAFER_LIMITS, WAFER_LINKS};
use robotics::pvd::wafer_baseline;
use robotics::spatial::Vec3;
use robotics::wafer::{check_dense, wafer_case, wafer_ocp, DenseCheck, Peaks};
use serde::Serialize;

use crate::error::Result;
use crate::files::{create_dir, write_text};
use crate::motion::joint_motion;
use crate::svg::{line_plot, svg_open, Series, COLORS};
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

/// The workspace (box, corner spheres) with wafer-centre paths and the robot's spheres at a few
/// instants of the optimal motion.
fn workspace_plot(title: &str, paths: &[(&str, &[[f64; 2]])], snapshots: &[[f64; 3]]) -> String {
    use std::fmt::Write as _;
    let (w, h) = (700.0, 460.0);
    let scale = 420.0; // px per m
    let px = |x: f64| w / 2.0 + scale * x;
    let py = |y: f64| h / 2.0 + 10.0 - scale * y;
    let mut s = svg_open(w, h, title, 18.0);
    let model = wafer_spheres();
    if let Some(b) = &model.workspace {
        let _ = writeln!(
            s,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            px(b.lower[0]),
            py(b.upper[1]),
            scale * (b.upper[0] - b.lower[0]),
            scale * (b.upper[1] - b.lower[1])
        );
    }
    for o in &model.obstacles {
        let _ = writeln!(
            s,
            r##"<circle cx="{}" cy="{}" r="{}" fill="#ddd" stroke="gray"/>"##,
            px(o.center[0]),
            py(o.center[1]),
            scale * o.radius
        );
    }
    let chain = wafer_robot();
    for q in snapshots {
        if let Ok(poses) = robotics::kinematics::link_poses(&chain, q) {
            for (c, sp) in model.centres(&poses).iter().zip(&model.robot) {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="none" stroke="#999" stroke-width="0.8"/>"##,
                    px(c.x),
                    py(c.y),
                    scale * sp.radius
                );
            }
            let mut pts = vec![format!("{:.1},{:.1}", px(0.0), py(0.0))];
            for (i, p) in poses.iter().enumerate() {
                let tip = if i == 2 {
                    p.apply(&Vec3::new(WAFER_LINKS[2], 0.0, 0.0))
                } else {
                    poses[i + 1].pos
                };
                pts.push(format!("{:.1},{:.1}", px(tip.x), py(tip.y)));
            }
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="black" stroke-width="2" points="{}"/>"#,
                pts.join(" ")
            );
        }
    }
    for (k, (name, path)) in paths.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let pts: Vec<String> = path
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p[0]), py(p[1])))
            .collect();
        let dash = if k == 0 {
            r#" stroke-dasharray="6,4""#
        } else {
            ""
        };
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="2"{dash} points="{}"/>"#,
            pts.join(" ")
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="40" text-anchor="middle" fill="{c}">{name}</text>"#,
            w / 2.0 - 220.0 + 220.0 * k as f64
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Writes the Fig. 5.8-5.12 analogues into `dir`; returns the file names.
pub fn wafer_plots(run: &WaferRun, dir: &Path) -> Result<Vec<String>> {
    create_dir(dir)?;
    let case = run.result.case;
    let d = &run.dense;
    let lim = WAFER_LIMITS;
    let knots = &run.sol.times;
    let mut files = Vec::new();
    let snaps: Vec<[f64; 3]> = (0..=4).map(|k| d.q[(d.q.len() - 1) * k / 4]).collect();
    let name = format!("wafer{case}_path.svg");
    write_text(
        &dir.join(&name),
        &workspace_plot(
            &format!("Wafer robot, test case {case}: wafer-centre paths"),
            &[
                ("initial guess (straight joint line)", &run.guess),
                ("optimal", &d.wafer),
                ("PVD baseline", &run.baseline.wafer),
            ],
            &snaps,
        ),
    )?;
    files.push(name);
    for (key, label, unit, rows, limit) in [
        ("velocity", "joint velocity", "rad/s", &d.qd, lim.velocity),
        (
            "acceleration",
            "joint acceleration",
            "rad/s²",
            &d.qdd,
            lim.acceleration,
        ),
        ("jerk", "joint jerk", "rad/s³", &d.jerk, lim.jerk),
    ] {
        let series: Vec<Series> = (0..3)
            .map(|i| {
                (
                    format!("joint {} (limit ±{})", i + 1, limit[i]),
                    d.t.clone(),
                    rows.iter().map(|r| r[i]).collect(),
                )
            })
            .collect();
        let mut ls: Vec<f64> = limit.to_vec();
        ls.dedup();
        let name = format!("wafer{case}_{key}.svg");
        write_text(
            &dir.join(&name),
            &line_plot(
                &format!("Test case {case}: {label}"),
                unit,
                &series,
                &ls,
                knots,
            ),
        )?;
        files.push(name);
    }
    let series: Vec<Series> = ["x", "y"]
        .iter()
        .enumerate()
        .map(|(k, a)| {
            (
                format!("wafer {a}''"),
                d.t.clone(),
                d.wafer_acceleration.iter().map(|r| r[k]).collect(),
            )
        })
        .collect();
    let name = format!("wafer{case}_wafer_acceleration.svg");
    write_text(
        &dir.join(&name),
        &line_plot(
            &format!("Test case {case}: wafer-centre acceleration"),
            "m/s²",
            &series,
            &[lim.wafer_acceleration],
            knots,
        ),
    )?;
    files.push(name);
    Ok(files)
}
