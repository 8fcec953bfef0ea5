//! `thesis sixaxis` and `thesis poses`: the 6-axis robot of Section 5.4 (5.37)-(5.43) with the
//! solver settings every 6-axis run uses, its dense safety check, the start/target pairs of
//! Fig. 5.20, and the Figs. 5.16-5.19 analogues.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use ocp_core::Model;
use ocp_nlp::WarmStartMu;
use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription, Verification};
use robotics::kinematics::link_poses;
use robotics::models::{m16ib20, m16ib20_drives, m16ib20_spheres};
use robotics::sixaxis::{
    check_dense, deg, sixaxis_middle, sixaxis_ocp, Init, SixAxisCheck, SixAxisClearance,
    SixAxisSettings,
};
use serde::Serialize;

use crate::error::{Result, ThesisError};
use crate::files::{create_dir, write_json, write_text};
use crate::motion::joint_motion;
use crate::svg::{line_plot, svg_open, Series};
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

/// `thesis poses`: every start/target pair (the analogue of Fig. 5.20) solved verified at
/// N + 1 = 12, μ = 0.3, from the raised-midpoint start with the naive line as fallback;
/// prints a line each, optionally writes the JSON results and the plots.
pub fn run_poses(json: Option<&Path>, plot: Option<&Path>) -> Result<()> {
    let chain = m16ib20()?;
    let spheres = m16ib20_spheres();
    let mut results = Vec::new();
    for (name, a, b) in POSES {
        let s = SixAxisSettings {
            q0: deg(a),
            qf: deg(b),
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
        // The intuitive start for a general pair: the midpoint raised (shoulder back, elbow
        // and wrist up), as q_mid is for the scenario; the naive line as fallback.
        let mid: [f64; 6] = std::array::from_fn(|i| 0.5 * (s.q0[i] + s.qf[i]));
        let raised = deg([0.0, 0.0, -20.0, 0.0, -70.0, 0.0]);
        let mut m = mid;
        for i in [1, 2, 4] {
            m[i] = raised[i].min(mid[i]).max(mid[i] - 0.7);
        }
        let mut run = None;
        for init in [Init::Intuitive(m), Init::Naive] {
            let si = SixAxisSettings { init, ..s.clone() };
            let r = solve_sixaxis(&si, 12, true)?;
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
        write_json(p, &results)?;
    }
    Ok(())
}

/// Figs. 5.16-5.19 analogues: the flange path with the sphere model at five instants in the
/// x-y and x-z projections, and joint velocity and motor torque in % of the enforced limits.
pub fn sixaxis_plots(
    s: &SixAxisSettings,
    sol: &OcpSolution,
    dir: &Path,
    tag: &str,
) -> Result<Vec<String>> {
    create_dir(dir)?;
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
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
        let poses = link_poses(&chain, &q)?;
        if let Some(p) = poses.last() {
            flange.push([p.pos.x, p.pos.y, p.pos.z]);
        }
        let tm = drives.scaled_motor_torque(&chain, &q, &qd, &qdd)?;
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
            if let Ok(poses) = link_poses(&chain, q) {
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
    write_text(&dir.join(&name), &svg)?;
    files.push(name);
    for (what, data) in [("joint velocity", &vel), ("motor torque", &tau)] {
        let series: Vec<Series> = (0..6)
            .map(|i| (format!("joint {}", i + 1), ts.clone(), data[i].clone()))
            .collect();
        let name = format!("{tag}_{}.svg", what.replace(' ', "_"));
        write_text(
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
