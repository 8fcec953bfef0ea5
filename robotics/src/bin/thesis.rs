//! `thesis`: runs the thesis examples of the robotics crate and writes a report.
//!
//! - `thesis wafer --case 1|2 [--knots 20] [--margin M] [--no-refine] [--json OUT] [--plot DIR]`
//! - `thesis sixaxis [--knots 12] [--mu 0.3] [--init naive|intuitive] [--no-refine] [--json OUT]
//!   [--plot DIR]`, `thesis table53 [--json OUT] [--mu0-rounds 2] [--mu0-round-iter 30]`,
//!   `thesis poses [--json OUT] [--plot DIR]`: the 6-axis robot of Section 5.4 (the grid of
//!   Table 5.3 runs in parallel with rayon; the μ = 0 verifications get a budget of refinement
//!   rounds and iterations per round, see `robotics::table53::CellBudget`);
//! - `thesis shapers [--json OUT]`: the shaper checks of Sections 3.4 and 4.4 and the
//!   sensitivity curves; `thesis itee [--knots 15] [--nlp-tol 1e-4] [--robust-knots 20]
//!   [--json OUT] [--plot DIR]`: the ITEE problem of Section 6.3, its robust variant, the
//!   shapers, the robustness study and the Figs. 6.5-6.10 analogues;
//! - `thesis all --out DIR`: every example, a progress line each, a summary table, and
//!   `DIR/index.md` with the tables and the SVG plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use ocp_transcribe::{OcpSolution, Solve, Transcription};
use robotics::models::m16ib20_spheres;
use robotics::models::{wafer_robot, wafer_spheres, WAFER_LIMITS, WAFER_LINKS};
use robotics::pvd::wafer_baseline;
use robotics::sixaxis::{SixAxisClearance, SixAxisSettings};
use robotics::table53::{
    format_table53, init_by_name, is_solved, passes, solve_sixaxis, table53, CellBudget,
    TABLE53_KNOTS, TABLE53_MU,
};
use robotics::wafer::{check_dense, check_solution, wafer_case, wafer_ocp, DenseCheck, Peaks};
use serde::Serialize;

#[derive(Parser)]
#[command(
    name = "thesis",
    about = "The examples of Zhao (2018), solved with ocp"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The wafer-handling robot of Section 5.4 (5.33)-(5.36).
    Wafer {
        /// Test case: 1 (to the right port) or 2 (to the left port).
        #[arg(long, default_value_t = 1)]
        case: u8,
        /// Chebyshev–Gauss–Lobatto knots N + 1.
        #[arg(long, default_value_t = 20)]
        knots: usize,
        /// Tighten every limit to (1 - margin) of Table 5.1.
        #[arg(long, default_value_t = 0.0)]
        margin: f64,
        /// The raw knot setting of the thesis: no check points, no refinement.
        #[arg(long)]
        no_refine: bool,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// The 6-axis robot of Section 5.4 (5.37)-(5.43).
    Sixaxis {
        /// Chebyshev–Gauss–Lobatto knots N + 1.
        #[arg(long, default_value_t = 12)]
        knots: usize,
        /// Jerk weight μ of (5.39).
        #[arg(long, default_value_t = 0.3)]
        mu: f64,
        /// Initialisation: naive (straight joint line) or intuitive (through q_mid).
        #[arg(long, default_value = "intuitive")]
        init: String,
        /// The raw knot setting: no check points, no refinement.
        #[arg(long)]
        no_refine: bool,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Table 5.3: N + 1 x μ x init for the 6-axis robot, raw and verified, in parallel.
    Table53 {
        /// Write the JSON cells here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Most refinement rounds of a μ = 0 cell's verification.
        #[arg(long, default_value_t = CellBudget::default().mu0_rounds)]
        mu0_rounds: usize,
        /// Most NLP iterations per refinement round of a μ = 0 cell's verification.
        #[arg(long, default_value_t = CellBudget::default().mu0_round_iter)]
        mu0_round_iter: usize,
        /// Only these N + 1 (repeat the flag; default: Table 5.3's).
        #[arg(long = "knots")]
        knots: Vec<usize>,
        /// Only these μ (repeat the flag; default: 0, 0.3, 10).
        #[arg(long = "mu")]
        mus: Vec<f64>,
    },
    /// Several start/target pairs of the 6-axis robot (Fig. 5.20), N + 1 = 12, μ = 0.3.
    Poses {
        /// Write the JSON results here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// The input-shaping checks of Sections 3.4 and 4.4 and the sensitivity curves.
    Shapers {
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// The ITEE problem of Section 6.3 and its simulation beside the shapers.
    Itee {
        /// Pseudospectral points N + 1.
        #[arg(long, default_value_t = 15)]
        knots: usize,
        /// NLP tolerance of the nominal problem (on the cost scaled by 1000).
        #[arg(long, default_value_t = robotics::thesis_ch6::ITEE_NLP_TOL)]
        nlp_tol: f64,
        /// Pseudospectral points of the robust variant (five payload models).
        #[arg(long, default_value_t = robotics::thesis_ch6::ROBUST_KNOTS)]
        robust_knots: usize,
        /// Write the JSON result here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the SVG plots (Figs. 6.5-6.10 analogues) into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Every example; writes OUT/index.md with tables and plots.
    All {
        /// Output directory.
        #[arg(long, default_value = "report")]
        out: PathBuf,
    },
}

#[derive(Serialize)]
struct WaferResult {
    case: u8,
    status: String,
    objective: f64,
    tf: f64,
    iterations: usize,
    solve_time_s: f64,
    total_time_s: f64,
    max_violation_knots: f64,
    max_violation_dense: f64,
    min_clearance_dense_m: f64,
    peak: Peaks,
    baseline_tf: f64,
    baseline_peak: Peaks,
    knots: usize,
    check_points: usize,
    times: Vec<f64>,
    q: Vec<Vec<f64>>,
}

struct WaferRun {
    result: WaferResult,
    sol: OcpSolution,
    dense: DenseCheck,
    guess: Vec<[f64; 2]>,
    baseline: DenseCheck,
}

fn run_wafer(case: u8, knots: usize, margin: f64, refine: bool) -> Result<WaferRun, String> {
    let t = Instant::now();
    let (q0, qf) = wafer_case(case).map_err(|e| e.to_string())?;
    let w = wafer_ocp(q0, qf, margin).map_err(|e| e.to_string())?;
    let opts = robotics::wafer::wafer_options(refine);
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(knots), &opts)
        .map_err(|e| e.to_string())?;
    let total = t.elapsed().as_secs_f64();
    let dense = check_solution(&sol, 4000).map_err(|e| e.to_string())?;
    let base = wafer_baseline(&q0, &qf).map_err(|e| e.to_string())?;
    let baseline = check_dense(base.tf, 4000, &|t| {
        let s = base.sample(t);
        let a = |v: &Vec<f64>| [v[0], v[1], v[2]];
        [a(&s[0]), a(&s[1]), a(&s[2]), a(&s[3])]
    })
    .map_err(|e| e.to_string())?;
    let guess = (0..=200)
        .map(|k| {
            let s = k as f64 / 200.0;
            let q: Vec<f64> = (0..3).map(|i| q0[i] + s * (qf[i] - q0[i])).collect();
            let c = robotics::models::wafer_centre(&q).map(|c| [c.x, c.y]);
            c.unwrap_or([f64::NAN; 2])
        })
        .collect();
    let q = (0..sol.times.len())
        .map(|j| (0..3).map(|i| sol.states[i].values[j]).collect())
        .collect();
    let result = WaferResult {
        case,
        status: format!("{:?}", sol.status),
        objective: sol.objective,
        tf: sol.tf,
        iterations: sol.iterations,
        solve_time_s: sol.timings.solve_s,
        total_time_s: total,
        max_violation_knots: sol.verification.max_violation_knots,
        max_violation_dense: sol.verification.max_violation_dense,
        min_clearance_dense_m: dense.min_clearance_m,
        peak: dense.peak,
        baseline_tf: base.tf,
        baseline_peak: baseline.peak,
        knots: sol.times.len(),
        check_points: sol.check_points.len(),
        times: sol.times.clone(),
        q,
    };
    Ok(WaferRun {
        result,
        sol,
        dense,
        guess,
        baseline,
    })
}

#[derive(Serialize)]
struct SixAxisResult {
    status: String,
    objective: f64,
    tf: f64,
    iterations: usize,
    solve_time_s: f64,
    total_time_s: f64,
    max_violation_knots: f64,
    max_violation_dense: f64,
    min_clearance_dense_m: f64,
    clearance_dense_m: SixAxisClearance,
    peak: SixAxisPeaks,
    active: Vec<String>,
    knots: usize,
    check_points: usize,
    mu: f64,
    init: String,
    times: Vec<f64>,
    q: Vec<Vec<f64>>,
}

#[derive(Serialize)]
struct SixAxisPeaks {
    joint_velocity_ratio: [f64; 6],
    motor_torque_ratio: [f64; 6],
    torque_rate_ratio: [f64; 6],
}

fn run_sixaxis(knots: usize, mu: f64, init: &str, refine: bool) -> Result<SixAxisResult, String> {
    let init_kind = init_by_name(init).map_err(|e| format!("--init: {e}"))?;
    let settings = SixAxisSettings {
        mu,
        init: init_kind,
        ..Default::default()
    };
    // Total: model, transcription, solves and refinement (the thesis's set-up + solve); the
    // dense check of the report is not part of it.
    let run = solve_sixaxis(&settings, knots, refine).map_err(|e| e.to_string())?;
    let total = run.time_s;
    let (sol, c) = (run.sol, run.check);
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
    let q = (0..sol.times.len())
        .map(|j| (0..6).map(|i| sol.states[i].values[j]).collect())
        .collect();
    Ok(SixAxisResult {
        status: format!("{:?}", sol.status),
        objective: sol.objective,
        tf: sol.tf,
        iterations: sol.iterations,
        solve_time_s: sol.timings.solve_s,
        total_time_s: total,
        max_violation_knots: sol.verification.max_violation_knots,
        max_violation_dense: sol.verification.max_violation_dense,
        min_clearance_dense_m: c.min_clearance_m,
        clearance_dense_m: c.clearance,
        peak: SixAxisPeaks {
            joint_velocity_ratio: c.joint_velocity_ratio,
            motor_torque_ratio: c.motor_torque_ratio,
            torque_rate_ratio: c.torque_rate_ratio,
        },
        active,
        knots: sol.times.len(),
        check_points: sol.check_points.len(),
        mu,
        init: init.to_string(),
        times: sol.times.clone(),
        q,
    })
}

fn six_summary(r: &SixAxisResult) -> String {
    let mx = |a: &[f64; 6]| a.iter().cloned().fold(0.0, f64::max);
    format!(
        "sixaxis N+1 = {} mu = {} {}: {} t_f = {:.4} s, {} iterations, {} check points, total {:.3} s, dense violation {:.2e}, clearance {:.4} m, peak v {:.3} torque {:.3} rate {:.3}, active {:?}",
        r.knots, r.mu, r.init, r.status, r.tf, r.iterations, r.check_points, r.total_time_s, r.max_violation_dense,
        r.min_clearance_dense_m, mx(&r.peak.joint_velocity_ratio), mx(&r.peak.motor_torque_ratio), mx(&r.peak.torque_rate_ratio), r.active
    )
}

// ---------------------------------------------------------------------------------------------
// SVG plots

const COLORS: [&str; 7] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf",
];

/// A line plot of several series with optional ± limits and knot markers.
fn line_plot(
    title: &str,
    ylabel: &str,
    series: &[(String, Vec<f64>, Vec<f64>)],
    limits: &[f64],
    knots: &[f64],
) -> String {
    let (w, h, m) = (720.0, 360.0, 60.0);
    let t_max = series
        .iter()
        .flat_map(|s| s.1.iter())
        .fold(0.0f64, |a, &b| a.max(b))
        .max(1e-9);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in series {
        for &v in &s.2 {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    for &l in limits {
        lo = lo.min(-l);
        hi = hi.max(l);
    }
    if hi.is_nan() || lo.is_nan() || hi <= lo {
        lo -= 1.0;
        hi += 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let px = |t: f64| m + (w - 1.4 * m) * t / t_max;
    let py = |v: f64| h - m - (h - 1.7 * m) * (v - lo) / (hi - lo);
    let mut s = svg_open(w, h, title, 20.0);
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{}" x2="{}" y2="{}" stroke="black"/>"#,
        h - m,
        w - 0.4 * m,
        h - m
    );
    let _ = writeln!(
        s,
        r#"<line x1="{m}" y1="{}" x2="{m}" y2="{}" stroke="black"/>"#,
        h - m,
        0.7 * m
    );
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{v:.3}</text>"#,
            m - 4.0,
            py(v) + 4.0
        );
        let t = t_max * k as f64 / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{t:.2}</text>"#,
            px(t),
            h - m + 16.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">t (s)</text>"#,
        w / 2.0,
        h - 18.0
    );
    let _ = writeln!(
        s,
        r#"<text x="14" y="{}" transform="rotate(-90 14 {})" text-anchor="middle">{ylabel}</text>"#,
        h / 2.0,
        h / 2.0
    );
    for &l in limits {
        for v in [l, -l] {
            let _ = writeln!(
                s,
                r#"<line x1="{m}" y1="{y}" x2="{}" y2="{y}" stroke="gray" stroke-dasharray="5,4"/>"#,
                w - 0.4 * m,
                y = py(v)
            );
        }
    }
    for (k, (name, ts, vs)) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        let pts: Vec<String> = ts
            .iter()
            .zip(vs)
            .map(|(t, v)| format!("{:.2},{:.2}", px(*t), py(*v)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="1.5" points="{}"/>"#,
            pts.join(" ")
        );
        // Legend: three entries a row.
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" fill="{c}">{name}</text>"#,
            m + 10.0 + 200.0 * (k % 3) as f64,
            0.7 * m - 6.0 + 14.0 * (k / 3) as f64
        );
        // Knot markers on the interpolant.
        for &tk in knots {
            let j = ts
                .partition_point(|&t| t < tk)
                .min(ts.len().saturating_sub(1));
            if let Some(v) = vs.get(j) {
                let _ = writeln!(
                    s,
                    r#"<circle cx="{:.2}" cy="{:.2}" r="2.5" fill="{c}"/>"#,
                    px(tk),
                    py(*v)
                );
            }
        }
    }
    s.push_str("</svg>\n");
    s
}

/// The opening of an SVG document: the root element, a white background and a centred title
/// at height `title_y`.
fn svg_open(w: f64, h: f64, title: &str, title_y: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{title_y}" text-anchor="middle" font-size="14">{title}</text>"#,
        w / 2.0
    );
    s
}

/// The workspace (box, corner spheres) with wafer-centre paths and the robot's spheres at a few
/// instants of the optimal motion.
fn workspace_plot(title: &str, paths: &[(&str, &[[f64; 2]])], snapshots: &[[f64; 3]]) -> String {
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
                    p.apply(&robotics::spatial::Vec3::new(WAFER_LINKS[2], 0.0, 0.0))
                } else {
                    poses[i + 1].pos.clone()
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

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("writing {}: {e}", path.display()))
}

/// Writes the Fig. 5.8-5.12 analogues; returns the file names.
fn wafer_plots(run: &WaferRun, dir: &Path) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let case = run.result.case;
    let d = &run.dense;
    let lim = WAFER_LIMITS;
    let knots = &run.sol.times;
    let mut files = Vec::new();
    let snaps: Vec<[f64; 3]> = (0..=4).map(|k| d.q[(d.q.len() - 1) * k / 4]).collect();
    let name = format!("wafer{case}_path.svg");
    let base_path = &run.baseline.wafer;
    write(
        &dir.join(&name),
        &workspace_plot(
            &format!("Wafer robot, test case {case}: wafer-centre paths"),
            &[
                ("initial guess (straight joint line)", &run.guess),
                ("optimal", &d.wafer),
                ("PVD baseline", base_path),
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
        let series: Vec<(String, Vec<f64>, Vec<f64>)> = (0..3)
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
        write(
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
    let series: Vec<(String, Vec<f64>, Vec<f64>)> = ["x", "y"]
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
    write(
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

/// One line per method: motion time, peaks, residual, Table 5.2 ratios.
fn itee_methods_text(r: &robotics::thesis_ch6::IteeReport) -> String {
    let mut s = String::new();
    let mx = |a: &[f64; 6]| a.iter().cloned().fold(0.0, f64::max);
    for m in &r.methods {
        let l = &m.limits;
        let _ = writeln!(
            s,
            "  {:<24} motion {:.3} s, peak accel {:.3} m/s², residual tip accel {:.5} m/s², settling {:.3} s; Table 5.2 peaks: speed {:.3}, torque {:.3}, torque rate {:.3}{}",
            m.name, m.motion_time_s, m.peak_accel_mps2, m.residual_tip_accel_mps2, m.settling_time_s,
            mx(&l.joint_velocity_ratio), mx(&l.motor_torque_ratio), mx(&l.torque_rate_ratio),
            if l.within_limits { "" } else { "  BREAKS THE LIMITS" }
        );
    }
    let _ = write!(
        s,
        "  robustness: residual tip accel (m/s²) at true/model frequency"
    );
    if let Some(first) = r.robustness.first() {
        for f in &first.frequency_ratio {
            let _ = write!(s, " {f:>8.2}");
        }
    }
    s.push('\n');
    for rb in &r.robustness {
        let _ = write!(s, "  {:<24}", rb.name);
        for x in &rb.residual_tip_accel_mps2 {
            let _ = write!(s, " {x:>8.4}");
        }
        let _ = writeln!(
            s,
            "   worst ±10% {:.4}, ±20% {:.4}",
            rb.worst(0.9, 1.1),
            rb.worst(0.8, 1.2)
        );
    }
    s
}

/// The `all` report's Chapters 3, 4 and 6 section: the shaper checks, the ITEE problem at
/// N+1 = 15 beside the shapers and the robust variant, the robustness study, the plots.
fn chapter6_section(out: &Path) -> Result<String, String> {
    let mut md =
        String::from("## Input shaping and optimal vibration suppression (Chapters 3, 4, 6)\n\n");
    let sh = robotics::thesis_ch6::run_shapers().map_err(|e| e.to_string())?;
    let _ = writeln!(
        md,
        "Shaper checks: (a) our SI shaper A = {:.4?}, t = {:.4?} s, dense in-band residual {:.4} (the thesis's printed design: {:.4}); (b) ZVD 2.55 Hz, damping 0.04: delay {:.4} s, motion length {:.4} s, α = {:.4}, α' = {:.4}.\n",
        sh.si.amplitudes, sh.si.times, sh.si.max_residual_in_band, sh.thesis_si.max_residual_in_band,
        sh.ztd.delay_s, sh.ztd.motion_length_s, sh.ztd.alpha, sh.ztd.alpha_prime
    );
    write(
        &out.join("shapers.json"),
        &serde_json::to_string_pretty(&sh).map_err(|e| e.to_string())?,
    )?;
    let run = robotics::thesis_ch6::run_itee(15, robotics::thesis_ch6::ROBUST_KNOTS)
        .map_err(|e| e.to_string())?;
    let r = &run.report;
    println!(
        "ITEE N+1 = 15: {} J {:.4e}, {} iterations, total {:.3} s",
        r.status, r.objective, r.iterations, r.total_time_s
    );
    let _ = writeln!(
        md,
        "ITEE at N+1 = 15: {} J = {:.4e}, {} iterations, solve {:.3} s, dense violation {:.2e}. Robust ITEE (payload models {:?} × 2.55 Hz, N+1 = {}): {} J = {:.4e}, {} iterations, solve {:.3} s, dense violation {:.2e}. Ideal tracking; residuals are the largest |tip acceleration| in the 2 s after the motion. Table 5.2 ratios are peaks over 1 ms samples (shaped references as they come, no limit imposed).\n",
        r.status, r.objective, r.iterations, r.solve_time_s, r.max_violation_dense,
        r.robust_models, r.robust_knots, r.robust.status, r.robust.objective, r.robust.iterations,
        r.robust.solve_time_s, r.robust.max_violation_dense
    );
    md.push_str("| method | motion (s) | peak accel (m/s²) | residual tip accel (m/s²) | settling (s) | speed | torque | torque rate | within limits |\n|---|---|---|---|---|---|---|---|---|\n");
    let mx = |a: &[f64; 6]| a.iter().cloned().fold(0.0, f64::max);
    for m in &r.methods {
        let l = &m.limits;
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.3} | {:.5} | {:.3} | {:.3} | {:.3} | {:.3} | {} |",
            m.name,
            m.motion_time_s,
            m.peak_accel_mps2,
            m.residual_tip_accel_mps2,
            m.settling_time_s,
            mx(&l.joint_velocity_ratio),
            mx(&l.motor_torque_ratio),
            mx(&l.torque_rate_ratio),
            if l.within_limits { "yes" } else { "no" }
        );
    }
    md.push_str("\nRobustness: residual tip acceleration (m/s²) with the payload's true frequency at ratio × the model's.\n\n| method |");
    let ratios = r
        .robustness
        .first()
        .map(|x| x.frequency_ratio.clone())
        .unwrap_or_default();
    for f in &ratios {
        let _ = write!(md, " {f:.2} |");
    }
    md.push_str(" worst ±20% |\n|---|");
    for _ in 0..=ratios.len() {
        md.push_str("---|");
    }
    md.push('\n');
    for rb in &r.robustness {
        let _ = write!(md, "| {} |", rb.name);
        for x in &rb.residual_tip_accel_mps2 {
            let _ = write!(md, " {x:.4} |");
        }
        let _ = writeln!(md, " {:.4} |", rb.worst(0.8, 1.2));
    }
    md.push('\n');
    write(
        &out.join("itee.json"),
        &serde_json::to_string_pretty(r).map_err(|e| e.to_string())?,
    )?;
    for p in itee_plots(&run, out)? {
        let _ = writeln!(md, "![{p}]({p})\n");
    }
    Ok(md)
}

/// A plotted series: name, times, values.
type Series = (String, Vec<f64>, Vec<f64>);
/// A figure: file name, title, unit, series, knot times to mark.
type Figure<'a> = (&'a str, &'a str, &'a str, Vec<Series>, &'a [f64]);

/// The analogues of Figs. 6.5-6.10; returns the file names.
fn itee_plots(run: &robotics::thesis_ch6::IteeRun, dir: &Path) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let mut files = Vec::new();
    let by = |name: &str| run.runs.iter().find(|r| r.name == name);
    let sim_series = |names: &[&str], f: &dyn Fn(&robotics::flexible::SimResult) -> &Vec<f64>| {
        names
            .iter()
            .filter_map(|n| by(n))
            .map(|r| (r.name.clone(), r.sim.t.clone(), f(&r.sim).clone()))
            .collect::<Vec<_>>()
    };
    let all: Vec<&str> = run.runs.iter().map(|r| r.name.as_str()).collect();
    let knots = &run.sol.times;
    let figs: [Figure; 4] = [
        (
            "itee_tcp_acceleration.svg",
            "Fig. 6.5: TCP acceleration along the motion (tool X), reference and optimised",
            "m/s²",
            sim_series(&["reference", "ITEE-optimal", "robust ITEE"], &|s| &s.x1dd),
            knots,
        ),
        (
            "itee_x_acceleration_all.svg",
            "Fig. 6.6: TCP acceleration (tool X) of all methods",
            "m/s²",
            sim_series(&all, &|s| &s.x1dd),
            &[],
        ),
        (
            "itee_deformation.svg",
            "Fig. 6.8: simulated payload deformation r1 (2.55 Hz)",
            "m",
            sim_series(&all, &|s| &s.r),
            &[],
        ),
        (
            "itee_tip_acceleration.svg",
            "Figs. 6.9-6.10: simulated tip acceleration (tool X)",
            "m/s²",
            sim_series(&all, &|s| &s.tip_accel),
            &[],
        ),
    ];
    for (name, title, unit, series, kn) in figs {
        write(&dir.join(name), &line_plot(title, unit, &series, &[], kn))?;
        files.push(name.to_string());
    }
    // Fig. 6.7: joint velocities of the in-plane joints, reference and ITEE-optimal.
    let mut series = Vec::new();
    for name in ["reference", "ITEE-optimal"] {
        if let Some(r) = by(name) {
            let n = (r.motion_time / 0.002).ceil() as usize;
            let t: Vec<f64> = (0..=n)
                .map(|k| k as f64 * r.motion_time / n as f64)
                .collect();
            for j in [1usize, 2, 4] {
                let v = t.iter().map(|&tk| r.table.at(tk).1[j]).collect();
                series.push((format!("{name} q{}'", j + 1), t.clone(), v));
            }
        }
    }
    let name = "itee_joint_velocity.svg";
    write(
        &dir.join(name),
        &line_plot(
            "Fig. 6.7: joint velocities (q1, q4, q6 stay near 0)",
            "rad/s",
            &series,
            &[],
            knots,
        ),
    )?;
    files.push(name.to_string());
    Ok(files)
}

fn summary_line(r: &WaferResult) -> String {
    format!(
        "wafer case {}: {} t_f = {:.4} s (baseline {:.4} s), {} iterations, {} check points, total {:.3} s, dense violation {:.2e}, clearance {:.4} m, peaks v {:.3} a {:.3} j {:.3} wafer {:.3}",
        r.case, r.status, r.tf, r.baseline_tf, r.iterations, r.check_points, r.total_time_s, r.max_violation_dense,
        r.min_clearance_dense_m, r.peak.joint_velocity_ratio, r.peak.joint_acceleration_ratio, r.peak.joint_jerk_ratio, r.peak.wafer_acceleration_ratio
    )
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res: Result<(), String> = match cli.command {
        Command::Wafer {
            case,
            knots,
            margin,
            no_refine,
            json,
            plot,
        } => (|| -> Result<(), String> {
            let run = run_wafer(case, knots, margin, !no_refine)?;
            println!("{}", summary_line(&run.result));
            if let Some(p) = json {
                let text = serde_json::to_string_pretty(&run.result).map_err(|e| e.to_string())?;
                write(&p, &text)?;
            }
            if let Some(dir) = plot {
                wafer_plots(&run, &dir)?;
            }
            Ok(())
        })(),
        Command::Sixaxis {
            knots,
            mu,
            init,
            no_refine,
            json,
            plot,
        } => (|| -> Result<(), String> {
            let r = run_sixaxis(knots, mu, &init, !no_refine)?;
            println!("{}", six_summary(&r));
            if let Some(p) = json {
                let text = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
                write(&p, &text)?;
            }
            if let Some(dir) = plot {
                let s = SixAxisSettings {
                    mu,
                    init: init_by_name(&init).map_err(|e| e.to_string())?,
                    ..Default::default()
                };
                let run = solve_sixaxis(&s, knots, !no_refine).map_err(|e| e.to_string())?;
                for f in sixaxis_plots(&s, &run.sol, &dir, "sixaxis")? {
                    println!("wrote {}", dir.join(f).display());
                }
            }
            Ok(())
        })(),
        Command::Shapers { json } => (|| -> Result<(), String> {
            let r = robotics::thesis_ch6::run_shapers().map_err(|e| e.to_string())?;
            println!(
                "SI: A {:?} t {:?} max residual {:.5}; thesis SI: max residual {:.5}; ZVD delay {:.4} s, T {:.4} s, alpha {:.4}, alpha' {:.4}",
                r.si.amplitudes, r.si.times, r.si.max_residual_in_band, r.thesis_si.max_residual_in_band,
                r.ztd.delay_s, r.ztd.motion_length_s, r.ztd.alpha, r.ztd.alpha_prime
            );
            if let Some(p) = json {
                let text = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
                write(&p, &text)?;
            }
            Ok(())
        })(),
        Command::Table53 {
            json,
            mu0_rounds,
            mu0_round_iter,
            knots,
            mus,
        } => run_table53(
            json.as_deref(),
            &CellBudget {
                mu0_rounds,
                mu0_round_iter,
            },
            if knots.is_empty() {
                &TABLE53_KNOTS
            } else {
                &knots
            },
            if mus.is_empty() { &TABLE53_MU } else { &mus },
        ),
        Command::Poses { json, plot } => run_poses(json.as_deref(), plot.as_deref()),
        Command::Itee {
            knots,
            nlp_tol,
            robust_knots,
            json,
            plot,
        } => (|| -> Result<(), String> {
            let run = robotics::thesis_ch6::run_itee_with(
                knots,
                robust_knots,
                &robotics::thesis_ch6::itee_options_tol(nlp_tol),
            )
            .map_err(|e| e.to_string())?;
            let r = &run.report;
            println!(
                "ITEE N+1 = {knots}: {} J {:.4e}, {} iterations, solve {:.3} s, total {:.3} s, dense violation {:.2e}",
                r.status, r.objective, r.iterations, r.solve_time_s, r.total_time_s, r.max_violation_dense
            );
            let b = &r.robust;
            println!(
                "robust ITEE N+1 = {} (payloads {:?} x 2.55 Hz): {} J {:.4e}, {} iterations, solve {:.3} s, total {:.3} s, dense violation {:.2e}",
                r.robust_knots, r.robust_models, b.status, b.objective, b.iterations, b.solve_time_s, b.total_time_s, b.max_violation_dense
            );
            print!("{}", itee_methods_text(r));
            if let Some(p) = json {
                let text = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
                write(&p, &text)?;
            }
            if let Some(dir) = plot {
                for f in itee_plots(&run, &dir)? {
                    println!("wrote {}", dir.join(f).display());
                }
            }
            Ok(())
        })(),
        Command::All { out } => (|| -> Result<(), String> {
            std::fs::create_dir_all(&out)
                .map_err(|e| format!("creating {}: {e}", out.display()))?;
            let mut md = String::from("# Thesis examples (Zhao 2018), solved with ocp\n\n");
            md.push_str("## Wafer-handling robot (Section 5.4)\n\n");
            md.push_str("Our stand-in geometry (robot-models.md); limits of Table 5.1. Verified: check points until the dense violation is at most 1 % of each rate limit (velocity, acceleration, jerk, wafer acceleration) and 1e-3 on the sphere rows; the report's peaks and clearances come from an independent 4001-sample check (within 2 % of every limit and 1 mm of every sphere). Raw: N + 1 = 20 knots only, as the thesis.\n\n");
            md.push_str("| case | setting | status | t_f (s) | PVD baseline t_f (s) | iterations | check points | total (s) | dense violation | min clearance (m) | peak v | peak a | peak jerk | peak wafer acc |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
            let mut plots = Vec::new();
            for case in [1u8, 2] {
                for refine in [true, false] {
                    let run = run_wafer(case, 20, 0.0, refine)?;
                    let r = &run.result;
                    println!("{}{}", summary_line(r), if refine { "" } else { " [raw]" });
                    let _ = writeln!(md, "| {} | {} | {} | {:.4} | {:.4} | {} | {} | {:.3} | {:.2e} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} |",
                        case, if refine { "verified" } else { "raw (20 knots)" }, r.status, r.tf, r.baseline_tf, r.iterations, r.check_points, r.total_time_s, r.max_violation_dense, r.min_clearance_dense_m,
                        r.peak.joint_velocity_ratio, r.peak.joint_acceleration_ratio, r.peak.joint_jerk_ratio, r.peak.wafer_acceleration_ratio);
                    let text = serde_json::to_string_pretty(r).map_err(|e| e.to_string())?;
                    write(
                        &out.join(format!(
                            "wafer{case}{}.json",
                            if refine { "" } else { "_raw" }
                        )),
                        &text,
                    )?;
                    if refine {
                        plots.extend(wafer_plots(&run, &out)?);
                    }
                }
            }
            md.push_str("\nThe thesis reports t_f ≈ 2.8 s (case 1) and 2.1 s (case 2) for its own (unpublished) geometry; the numbers above are for our stand-in robot, so compare the shape of the result, not t_f. Peaks are max |value| / limit over 4001 samples; the PVD baseline is the straight joint path bent through one via point, timed optimally within the 7-phase S-curve family.\n\n");
            for p in &plots {
                let _ = writeln!(md, "![{p}]({p})\n");
            }
            md.push_str("## 6-axis industrial robot (Section 5.4)\n\nFANUC M-16iB/20-class model with estimated inertias and drives (robot-models.md), Table 5.2 limits (torque and torque rate at 80 %), N + 1 = 12, μ = 0.3. Peaks are the largest ratio over all joints.\n\n| init | setting | status | t_f (s) | iterations | check points | total (s) | dense violation | min clearance (m) | peak v | peak torque | peak rate | active |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
            for init in ["intuitive", "naive"] {
                for refine in [true, false] {
                    let r = run_sixaxis(12, 0.3, init, refine)?;
                    println!("{}{}", six_summary(&r), if refine { "" } else { " [raw]" });
                    let mx = |a: &[f64; 6]| a.iter().cloned().fold(0.0, f64::max);
                    let _ = writeln!(md, "| {init} | {} | {} | {:.4} | {} | {} | {:.3} | {:.2e} | {:.4} | {:.3} | {:.3} | {:.3} | {} |",
                        if refine { "verified" } else { "raw" }, r.status, r.tf, r.iterations, r.check_points, r.total_time_s, r.max_violation_dense, r.min_clearance_dense_m,
                        mx(&r.peak.joint_velocity_ratio), mx(&r.peak.motor_torque_ratio), mx(&r.peak.torque_rate_ratio), r.active.join(", "));
                    let text = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
                    write(
                        &out.join(format!(
                            "sixaxis_{init}{}.json",
                            if refine { "" } else { "_raw" }
                        )),
                        &text,
                    )?;
                }
            }
            let s6 = SixAxisSettings::default();
            let run6 = solve_sixaxis(&s6, 12, true).map_err(|e| e.to_string())?;
            md.push('\n');
            for p in sixaxis_plots(&s6, &run6.sol, &out, "sixaxis")? {
                let _ = writeln!(md, "![{p}]({p})\n");
            }
            md.push_str("\nThe thesis reports t_f = 1.266 s at N + 1 = 8 and 1.251 s at N + 1 = 35 with joint 1's speed and joint 2's torque active, for FANUC's real (unpublished) inertias; ours are estimates, so t_f and the active set may differ.\n\n");
            md.push_str(&chapter6_section(&out)?);
            write(&out.join("index.md"), &md)?;
            println!("wrote {}", out.join("index.md").display());
            Ok(())
        })(),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 6-axis robot: Table 5.3, poses (Fig. 5.20), plots (Figs. 5.16-5.19)

fn run_table53(
    json: Option<&Path>,
    budget: &CellBudget,
    knots: &[usize],
    mus: &[f64],
) -> Result<(), String> {
    let t = Instant::now();
    let total = knots.len() * mus.len() * 2;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let progress = |c: &robotics::table53::Table53Cell| {
        let k = done.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1;
        println!(
            "[{k}/{total}] N+1 = {} mu = {} {}: raw {} {:.3} s t_f = {:.4} s, {} it, dense {}; verified {} t_f = {:.4} s ({} check points, +{} it, {:.3} s in all), dense {}{}",
            c.knots, c.mu, c.init, c.status, c.time_s, c.tf, c.iterations,
            if c.raw_passes_dense { "pass" } else { "FAIL" },
            c.verified_status, c.verified_tf, c.verified_check_points, c.verified_iterations, c.verified_time_s,
            if c.verified_passes_dense { "pass" } else { "FAIL" },
            c.error.as_deref().map(|e| format!(" error: {e}")).unwrap_or_default()
        );
    };
    let cells = table53(knots, mus, budget, &progress);
    let wall = t.elapsed().as_secs_f64();
    println!("\nTable 5.3 (raw knot setting): computation time (s) / t_f (s); * = fails the dense check (2 % of a limit or 1 mm into a sphere between knots)\n");
    print!("{}", format_table53(&cells, knots, mus));
    println!(
        "\nVerified t_f (s) and check points added (refinement until the dense check passes):\n"
    );
    let mut v = String::from("| N+1 |");
    for mu in mus {
        for init in ["naive", "intuitive"] {
            let _ = write!(v, " μ={mu} {init} |");
        }
    }
    v.push('\n');
    v.push_str(&"|---".repeat(1 + 2 * mus.len()));
    v.push_str("|\n");
    for &n in knots {
        let _ = write!(v, "| {n} |");
        for &mu in mus {
            for init in ["naive", "intuitive"] {
                let c = cells
                    .iter()
                    .find(|c| c.knots == n && c.mu == mu && c.init == init);
                match c {
                    Some(c) if c.verified_passes_dense => {
                        let _ = write!(
                            v,
                            " {:.4} ({} cp) |",
                            c.verified_tf, c.verified_check_points
                        );
                    }
                    Some(c) => {
                        let _ = write!(
                            v,
                            " not verified ({}, {:.4}, {} cp) |",
                            c.verified_status, c.verified_tf, c.verified_check_points
                        );
                    }
                    None => v.push_str(" - |"),
                }
            }
        }
        v.push('\n');
    }
    print!("{v}");
    let cpu: f64 = cells.iter().map(|c| c.time_s + c.verified_time_s).sum();
    println!(
        "\ngrid wall time {wall:.2} s on {} threads (sum of raw solve times {:.2} s, raw + verified {cpu:.2} s)",
        rayon::current_num_threads(),
        cells.iter().map(|c| c.time_s).sum::<f64>()
    );
    if let Some(p) = json {
        let text = serde_json::to_string_pretty(&serde_json::json!({
            "wall_time_s": wall,
            "threads": rayon::current_num_threads(),
            "cells": cells,
        }))
        .map_err(|e| e.to_string())?;
        write(p, &text)?;
    }
    Ok(())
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
    check: robotics::sixaxis::SixAxisCheck,
}

fn run_poses(json: Option<&Path>, plot: Option<&Path>) -> Result<(), String> {
    let chain = robotics::models::m16ib20().map_err(|e| e.to_string())?;
    let spheres = m16ib20_spheres();
    let mut results = Vec::new();
    for (name, a, b) in POSES {
        let s = SixAxisSettings {
            q0: robotics::sixaxis::deg(a),
            qf: robotics::sixaxis::deg(b),
            mu: 0.3,
            init: robotics::sixaxis::Init::Naive,
            ..Default::default()
        };
        for q in [s.q0, s.qf] {
            let c = spheres.clearances(&chain, &q).map_err(|e| e.to_string())?;
            if c.min() < spheres.epsilon {
                return Err(format!(
                    "pose `{name}`: an end point is not clear ({:.3} m)",
                    c.min()
                ));
            }
        }
        // The intuitive start for a general pair: the midpoint raised (shoulder back, elbow
        // and wrist up), as q_mid is for the scenario; the naive line as fallback.
        let mid: [f64; 6] = std::array::from_fn(|i| 0.5 * (s.q0[i] + s.qf[i]));
        let raised = robotics::sixaxis::deg([0.0, 0.0, -20.0, 0.0, -70.0, 0.0]);
        let mut m = mid;
        for i in [1, 2, 4] {
            m[i] = raised[i].min(mid[i]).max(mid[i] - 0.7);
        }
        let mut run = None;
        for init in [
            robotics::sixaxis::Init::Intuitive(m),
            robotics::sixaxis::Init::Naive,
        ] {
            let si = SixAxisSettings { init, ..s.clone() };
            let r = solve_sixaxis(&si, 12, true).map_err(|e| e.to_string())?;
            let ok = is_solved(&r.sol.status);
            run = Some((si, r));
            if ok {
                break;
            }
        }
        let Some((si, r)) = run else { continue };
        println!(
            "pose {name}: {:?} t_f = {:.4} s, {} iterations, {:.3} s, dense {}",
            r.sol.status,
            r.sol.tf,
            r.sol.iterations,
            r.time_s,
            if passes(&r.check) { "pass" } else { "FAIL" }
        );
        if let Some(dir) = plot {
            let tag = format!("pose_{}", name.replace(' ', "_"));
            sixaxis_plots(&si, &r.sol, dir, &tag)?;
        }
        results.push(PoseResult {
            name: name.to_string(),
            q0_deg: a,
            qf_deg: b,
            status: format!("{:?}", r.sol.status),
            tf: r.sol.tf,
            iterations: r.sol.iterations,
            time_s: r.time_s,
            passes_dense: passes(&r.check),
            check: r.check,
        });
    }
    if let Some(p) = json {
        let text = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())?;
        write(p, &text)?;
    }
    Ok(())
}

/// Figs. 5.16-5.19 analogues: the flange path with the sphere model at five instants in the
/// x-y and x-z projections, and joint velocity and motor torque in % of the enforced limits.
fn sixaxis_plots(
    s: &SixAxisSettings,
    sol: &OcpSolution,
    dir: &Path,
    tag: &str,
) -> Result<Vec<String>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let chain = robotics::models::m16ib20().map_err(|e| e.to_string())?;
    let drives = robotics::models::m16ib20_drives().map_err(|e| e.to_string())?;
    let spheres = m16ib20_spheres();
    let n = 400;
    let ts: Vec<f64> = (0..=n).map(|k| sol.tf * k as f64 / n as f64).collect();
    let val =
        |v: &str, i: usize, t: f64| sol.value(&format!("{v}{}", i + 1), t).unwrap_or(f64::NAN);
    let mut flange = Vec::new();
    let mut vel = vec![Vec::new(); 6];
    let mut tau = vec![Vec::new(); 6];
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let scale = 1.0 - s.margin;
    for &t in &ts {
        let q: Vec<f64> = (0..6).map(|i| val("q", i, t)).collect();
        let qd: Vec<f64> = (0..6).map(|i| val("qd", i, t)).collect();
        let qdd: Vec<f64> = (0..6).map(|i| val("qdd", i, t)).collect();
        let poses = robotics::kinematics::link_poses(&chain, &q).map_err(|e| e.to_string())?;
        if let Some(p) = poses.last() {
            flange.push([p.pos.x, p.pos.y, p.pos.z]);
        }
        let tm = drives
            .scaled_motor_torque(&chain, &q, &qd, &qdd)
            .map_err(|e| e.to_string())?;
        for i in 0..6 {
            vel[i].push(100.0 * qd[i] / (vmax[i] * scale));
            tau[i].push(100.0 * tm[i] / (tmax[i] * s.torque_fraction * scale));
        }
    }
    let mut files = Vec::new();
    // Projections: (x, y) top view and (x, z) side view, one SVG with two panels.
    let (w, h, px_m) = (980.0, 460.0, 130.0);
    let title = format!(
        "{tag}: flange path (blue) and spheres at 5 instants; left x-y (top), right x-z (side); t_f = {:.3} s",
        sol.tf
    );
    let mut svg = svg_open(w, h, &title, 18.0);
    let snaps: Vec<Vec<f64>> = (0..=4)
        .map(|k| {
            (0..6)
                .map(|i| val("q", i, sol.tf * k as f64 / 4.0))
                .collect()
        })
        .collect();
    for (panel, (a, b)) in [(0usize, 1usize), (0, 2)].into_iter().enumerate() {
        let x0 = 30.0 + panel as f64 * 490.0;
        let (ox, oy) = (x0 + 1.0 * px_m, if b == 1 { 235.0 } else { 420.0 });
        let px = |p: f64| ox + px_m * p;
        let py = |p: f64| oy - px_m * p;
        if let Some(bx) = &spheres.workspace {
            let _ = writeln!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="black"/>"#,
                px(bx.lower[a]),
                py(bx.upper[b]),
                px_m * (bx.upper[a] - bx.lower[a]),
                px_m * (bx.upper[b] - bx.lower[b])
            );
        }
        for o in &spheres.obstacles {
            let _ = writeln!(
                svg,
                r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="#ddd" stroke="gray"/>"##,
                px(o.center[a]),
                py(o.center[b]),
                px_m * o.radius
            );
        }
        for q in &snaps {
            if let Ok(poses) = robotics::kinematics::link_poses(&chain, q) {
                for (c, sp) in spheres.centres(&poses).iter().zip(&spheres.robot) {
                    let cc = [c.x, c.y, c.z];
                    let _ = writeln!(
                        svg,
                        r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="none" stroke="#999" stroke-width="0.7"/>"##,
                        px(cc[a]),
                        py(cc[b]),
                        px_m * sp.radius
                    );
                }
            }
        }
        let pts: Vec<String> = flange
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p[a]), py(p[b])))
            .collect();
        let _ = writeln!(
            svg,
            r##"<polyline fill="none" stroke="#1f77b4" stroke-width="2" points="{}"/>"##,
            pts.join(" ")
        );
    }
    svg.push_str("</svg>\n");
    let name = format!("{tag}_path.svg");
    write(&dir.join(&name), &svg)?;
    files.push(name);
    for (what, data) in [("joint velocity", &vel), ("motor torque", &tau)] {
        let series: Vec<(String, Vec<f64>, Vec<f64>)> = (0..6)
            .map(|i| (format!("joint {}", i + 1), ts.clone(), data[i].clone()))
            .collect();
        let name = format!("{tag}_{}.svg", what.replace(' ', "_"));
        write(
            &dir.join(&name),
            &line_plot(
                &format!("{tag}: {what} in % of the enforced limit"),
                "%",
                &series,
                &[100.0],
                &sol.times,
            ),
        )?;
        files.push(name);
    }
    Ok(files)
}
