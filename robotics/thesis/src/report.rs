//! `thesis all`: every example, a progress line each, and the report: `OUT/index.md` and a
//! self-contained `OUT/index.html` with the tables, the JSON results and every thesis figure
//! of Chapters 2-6 the runs reproduce, by chapter, each with a caption.

use std::path::Path;

use rayon::prelude::*;

use ocp_transcribe::{Solve, Transcription};
use robotics::flexible::SimSettings;
use robotics::sixaxis::{sixaxis_ocp, SixAxisSettings};

use crate::ch6::{run_itee, run_shapers, IteeRun, MethodResult, ShapersReport, ROBUST_KNOTS};
use crate::doc::{Block, Doc};
use crate::error::{Result, ThesisError};
use crate::figures::shaping::shaping_figures;
use crate::figures::sixaxis::{initial_figure, poses_figure, solution_figures, table53_figure};
use crate::figures::wafer::wafer_figures;
use crate::figures::Drawn;
use crate::files::{replace_dir, write_json, write_text};
use crate::sixaxis::{max6, run_sixaxis, six_summary, sixaxis_options, solve_poses};
use crate::table53::Table53Cell;
use crate::wafer::{run_wafer, summary_line};

/// The measured Table 5.3 grid the Fig. 5.19 analogue draws (`thesis table53 --json`; the
/// grid takes minutes, so `thesis all` does not re-run it).
const TABLE53_JSON: &str = include_str!("../results/table53.json");

/// Runs every example and writes `out/index.md` and `out/index.html` beside the JSON results
/// and figures. The report is built in a temporary directory beside `out` and swapped in at
/// the end ([`replace_dir`]), so a failed or killed run leaves the old report whole.
pub fn write_report(out: &Path) -> Result<()> {
    replace_dir(out, build_report)?;
    println!(
        "wrote {} and {}",
        out.join("index.md").display(),
        out.join("index.html").display()
    );
    Ok(())
}

/// Runs every example and writes the report into `out`: the robot examples of Chapter 5, the
/// vibration studies of Chapters 3, 4 and 6 and the flexible-joint study of Chapters 2-3 run
/// side by side (independent computations).
fn build_report(out: &Path) -> Result<()> {
    let ((ch5, ch346), ch2) = rayon::join(
        || rayon::join(|| chapter5(out), || chapters346(out)),
        || crate::control_cli::control_blocks(out),
    );
    let ch5 = ch5?;
    let (ch3, ch4, ch6) = ch346?;
    let ch2 = ch2?;
    let doc = Doc {
        title: "Thesis examples (Zhao 2018), solved with ocp".into(),
        intro: "Every figure of Chapters 2-6 that the computations here reproduce, numbered as the thesis numbers it (\"Fig. 5.10 analogue\"), with the tables of the runs behind them. Written by `thesis all`; the JSON results sit beside this file. Each caption says what the figure shows, which thesis figure it mirrors and how ours differs.".into(),
        blocks: [ch2, ch3, ch4, ch5, ch6].concat(),
    };
    write_text(&out.join("index.md"), &doc.markdown())?;
    write_text(&out.join("index.html"), &doc.html(out)?)
}

fn heading(level: u8, text: &str, id: &str) -> Block {
    Block::Heading {
        level,
        text: text.into(),
        id: id.into(),
    }
}

fn figures(drawn: Vec<Drawn>) -> Vec<Block> {
    drawn.into_iter().map(Block::Figure).collect()
}

fn row(cells: Vec<String>) -> Vec<String> {
    cells
}

fn head(cells: &[&str]) -> Vec<String> {
    cells.iter().map(|c| c.to_string()).collect()
}

/// Chapter 5: the wafer robot and the 6-axis robot.
fn chapter5(out: &Path) -> Result<Vec<Block>> {
    let mut b = vec![heading(
        2,
        "Chapter 5: time-optimal motion planning with collision avoidance",
        "chapter-5",
    )];
    b.extend(wafer_section(out)?);
    b.extend(sixaxis_section(out)?);
    Ok(b)
}

/// The wafer robot: both test cases, verified and raw, with their figures.
fn wafer_section(out: &Path) -> Result<Vec<Block>> {
    let mut b = vec![
        heading(3, "Wafer-handling robot (Section 5.4)", "wafer"),
        Block::Para("Our stand-in geometry (our estimates, documented in `robotics/models/`); limits of Table 5.1. Verified: check points until the dense violation is at most 1 % of each rate limit (velocity, acceleration, jerk, wafer acceleration) and 1e-3 on the sphere rows; the report's peaks and clearances come from an independent 4001-sample check (within 2 % of every limit and 1 mm of every sphere). Raw: N + 1 = 20 knots only, as the thesis.".into()),
    ];
    let mut rows = Vec::new();
    let mut files = Vec::new();
    let mut figs = Vec::new();
    // The four solves are independent: run in parallel, reported in order.
    let runs: Vec<_> = [(1u8, true), (1, false), (2, true), (2, false)]
        .par_iter()
        .map(|&(case, refine)| run_wafer(case, 20, 0.0, refine))
        .collect::<Result<_>>()?;
    for (case, pair) in [1u8, 2].into_iter().zip(runs.chunks(2)) {
        let (verified, raw) = (&pair[0], &pair[1]);
        for (run, label, suffix) in [
            (&verified, "verified", ""),
            (&raw, "raw (20 knots)", "_raw"),
        ] {
            let r = &run.result;
            println!(
                "{}{}",
                summary_line(r),
                if suffix.is_empty() { "" } else { " [raw]" }
            );
            rows.push(row(vec![
                case.to_string(),
                label.into(),
                r.solve.status.clone(),
                format!("{:.4}", r.solve.tf),
                format!("{:.4}", r.baseline_tf),
                r.solve.iterations.to_string(),
                r.solve.check_points.to_string(),
                format!("{:.3}", r.solve.total_time_s),
                format!("{:.2e}", r.solve.max_violation_dense),
                format!("{:.4}", r.min_clearance_dense_m),
                format!("{:.3}", r.peak.joint_velocity_ratio),
                format!("{:.3}", r.peak.joint_acceleration_ratio),
                format!("{:.3}", r.peak.joint_jerk_ratio),
                format!("{:.3}", r.peak.wafer_acceleration_ratio),
            ]));
            let f = format!("wafer{case}{suffix}.json");
            write_json(&out.join(&f), r)?;
            files.push((f, format!("test case {case}, {label}")));
        }
        figs.extend(wafer_figures(verified, Some(raw), out)?);
    }
    b.push(Block::Table {
        head: head(&[
            "case",
            "setting",
            "status",
            "t_f (s)",
            "PVD baseline t_f (s)",
            "iterations",
            "check points",
            "total (s)",
            "dense violation",
            "min clearance (m)",
            "peak v",
            "peak a",
            "peak jerk",
            "peak wafer acc",
        ]),
        rows,
    });
    b.push(Block::Para("The thesis reports t_f ≈ 2.8 s (case 1) and 2.1 s (case 2) for its own (unpublished) geometry; the numbers above are for our stand-in robot, so compare the shape of the result, not t_f. Peaks are max |value| / limit over 4001 samples; the PVD baseline is the straight joint path bent through one via point, timed optimally within the 7-phase S-curve family.".into()));
    b.push(Block::Files(files));
    b.extend(figures(figs));
    Ok(b)
}

/// The 6-axis robot: both initialisations at N + 1 = 12, verified and raw; the verified
/// solves at N + 1 = 8 and 35; the initial guess; the Table 5.3 grid; several pose pairs.
fn sixaxis_section(out: &Path) -> Result<Vec<Block>> {
    let mut b = vec![
        heading(3, "6-axis industrial robot (Section 5.4)", "sixaxis"),
        Block::Para("FANUC M-16iB/20-class model with estimated inertias and drives (our estimates, documented in `robotics/models/`), Table 5.2 limits (torque and torque rate at 80 %), N + 1 = 12, μ = 0.3. Peaks are the largest ratio over all joints.".into()),
    ];
    let mut rows = Vec::new();
    let mut files = Vec::new();
    let settings = [
        ("intuitive", true, "verified", ""),
        ("intuitive", false, "raw", "_raw"),
        ("naive", true, "verified", ""),
        ("naive", false, "raw", "_raw"),
    ];
    // Every solve of this section is independent: the table's, N + 1 = 8 and 35 for
    // Figs. 5.16-5.18 and the pose pairs of Fig. 5.20 run in parallel, reported in order.
    let s6 = SixAxisSettings::default();
    let ((table, knot_runs), poses) = rayon::join(
        || {
            rayon::join(
                || {
                    settings
                        .par_iter()
                        .map(|(init, refine, _, _)| run_sixaxis(12, 0.3, init, *refine))
                        .collect::<Vec<_>>()
                },
                || {
                    [8usize, 35]
                        .par_iter()
                        .map(|&k| figure_solve(&s6, k))
                        .collect::<Vec<_>>()
                },
            )
        },
        solve_poses,
    );
    for (&(init, refine, label, suffix), r) in settings.iter().zip(table) {
        let r = r?;
        {
            println!("{}{}", six_summary(&r), if refine { "" } else { " [raw]" });
            rows.push(row(vec![
                init.into(),
                label.into(),
                r.solve.status.clone(),
                format!("{:.4}", r.solve.tf),
                r.solve.iterations.to_string(),
                r.solve.check_points.to_string(),
                format!("{:.3}", r.solve.total_time_s),
                format!("{:.2e}", r.solve.max_violation_dense),
                format!("{:.4}", r.min_clearance_dense_m),
                format!("{:.3}", max6(&r.peak.joint_velocity_ratio)),
                format!("{:.3}", max6(&r.peak.motor_torque_ratio)),
                format!("{:.3}", max6(&r.peak.torque_rate_ratio)),
                r.active.join(", "),
            ]));
            let f = format!("sixaxis_{init}{suffix}.json");
            write_json(&out.join(&f), &r)?;
            files.push((f, format!("{init} initialisation, {label}")));
        }
    }
    b.push(Block::Table {
        head: head(&[
            "init",
            "setting",
            "status",
            "t_f (s)",
            "iterations",
            "check points",
            "total (s)",
            "dense violation",
            "min clearance (m)",
            "peak v",
            "peak torque",
            "peak rate",
            "active",
        ]),
        rows,
    });
    b.push(Block::Files(files));
    let mut figs = vec![initial_figure(&s6, out)?];
    let mut knot_rows = Vec::new();
    for ((knots, thesis_tf, numbers), run) in [
        (8usize, 1.266, (Some("5.16"), "5.17")),
        (35, 1.251, (None, "5.18")),
    ]
    .into_iter()
    .zip(knot_runs)
    {
        let run = run?;
        println!(
            "sixaxis N+1 = {knots} mu = 0.3 intuitive: {:?} t_f = {:.4} s, {} iterations, {:.3} s",
            run.sol.status, run.sol.tf, run.sol.iterations, run.time_s
        );
        knot_rows.push(row(vec![
            knots.to_string(),
            format!("{:?}", run.sol.status),
            format!("{:.4}", run.sol.tf),
            format!("{thesis_tf:.3}"),
            run.sol.check_points.len().to_string(),
            format!("{:.3}", run.time_s),
        ]));
        figs.extend(solution_figures(
            &s6,
            &run.sol,
            numbers,
            &format!("sixaxis_n{knots}"),
            out,
        )?);
    }
    b.push(Block::Para("The verified solves behind Figs. 5.16-5.18, against the thesis's t_f (for FANUC's real, unpublished inertias, with joint 1's speed and joint 2's torque active; ours are estimates, so t_f and the active set may differ):".into()));
    b.push(Block::Table {
        head: head(&[
            "N + 1",
            "status",
            "t_f (s)",
            "thesis t_f (s)",
            "check points",
            "total (s)",
        ]),
        rows: knot_rows,
    });
    let cells = table53_cells()?;
    figs.push(table53_figure(
        &cells,
        "intuitive",
        "the measured run in `robotics/thesis/results/table53.json`",
        out,
    )?);
    let poses = poses?;
    let pairs: Vec<_> = poses
        .iter()
        .map(|p| (p.name.clone(), p.run.sol.clone()))
        .collect();
    figs.push(poses_figure(&pairs, out)?);
    b.extend(figures(figs));
    Ok(b)
}

/// The verified solve at `knots` behind a figure, without the dense check of the table's
/// runs (the solve's own verification is on): the solution and its wall time (s).
fn figure_solve(s: &SixAxisSettings, knots: usize) -> Result<FigureSolve> {
    let t = std::time::Instant::now();
    let sol = sixaxis_ocp(s)?.ocp.solve(
        &Transcription::chebyshev_lobatto(knots),
        &sixaxis_options(true),
    )?;
    Ok(FigureSolve {
        sol,
        time_s: t.elapsed().as_secs_f64(),
    })
}

/// A solve behind a figure and its wall time.
struct FigureSolve {
    sol: ocp_transcribe::OcpSolution,
    time_s: f64,
}

/// The cells of the measured Table 5.3 run.
fn table53_cells() -> Result<Vec<Table53Cell>> {
    let v: serde_json::Value = serde_json::from_str(TABLE53_JSON)?;
    match v.get("cells") {
        Some(c) => Ok(serde_json::from_value(c.clone())?),
        None => Err(ThesisError::MissingTrajectory(
            "cells (of results/table53.json)".into(),
        )),
    }
}

/// A settling time as a reader should read it: the value, "not settled in T s" when the tip
/// was still above the threshold at the end of the simulated window, or 0 with the reason.
pub fn settling_text(m: &MethodResult) -> String {
    let s = SimSettings::default();
    if m.settling_time_s >= s.after - 2.0 * s.sample {
        format!("not settled in {:.0} s", s.after)
    } else if m.settling_time_s <= 0.0 {
        format!("0 (below {} m/s² from the end)", s.settle_threshold)
    } else {
        format!("{:.3}", m.settling_time_s)
    }
}

/// Chapters 3 and 4 (the shapers and their figures) and Chapter 6 (the ITEE problem).
fn chapters346(out: &Path) -> Result<(Vec<Block>, Vec<Block>, Vec<Block>)> {
    let sh = run_shapers()?;
    write_json(&out.join("shapers.json"), &sh)?;
    let run = run_itee(15, ROBUST_KNOTS)?;
    let r = &run.report;
    println!(
        "ITEE N+1 = 15: {} J {:.4e}, {} iterations, total {:.3} s",
        r.status, r.objective, r.iterations, r.total_time_s
    );
    write_json(&out.join("itee.json"), r)?;
    let drawn = shaping_figures(&sh, &run, out)?;
    let chapter = |c: &str| -> Vec<Block> {
        figures(
            drawn
                .iter()
                .filter(|d| d.thesis_number().is_some_and(|n| n.starts_with(c)))
                .cloned()
                .collect(),
        )
    };
    let mut ch3 = vec![
        heading(2, "Chapter 3: zero time delay input shaping", "chapter-3"),
        shaper_checks(&sh),
    ];
    ch3.extend(chapter("3."));
    let mut ch4 = vec![heading(
        2,
        "Chapter 4: modified zero time delay input shaping",
        "chapter-4",
    )];
    ch4.extend(chapter("4."));
    let mut ch6 = vec![heading(
        2,
        "Chapter 6: optimal vibration suppression (ITEE)",
        "chapter-6",
    )];
    ch6.extend(itee_tables(&run));
    ch6.push(Block::Files(vec![
        (
            "itee.json".into(),
            "the ITEE solves and the comparison".into(),
        ),
        (
            "shapers.json".into(),
            "the shaper checks and sensitivity curves".into(),
        ),
    ]));
    ch6.extend(chapter("6."));
    Ok((ch3, ch4, ch6))
}

fn shaper_checks(sh: &ShapersReport) -> Block {
    Block::Para(format!(
        "Shaper checks: (a) our SI shaper A = {:.4?}, t = {:.4?} s, dense in-band residual {:.4} (the thesis's printed design: {:.4}); (b) ZVD 2.55 Hz, damping 0.04: delay {:.4} s, motion length {:.4} s, α = {:.4}, α' = {:.4}.",
        sh.si.amplitudes, sh.si.times, sh.si.max_residual_in_band, sh.thesis_si.max_residual_in_band,
        sh.ztd.delay_s, sh.ztd.motion_length_s, sh.ztd.alpha, sh.ztd.alpha_prime
    ))
}

/// The ITEE solves, the methods' table and the robustness table.
fn itee_tables(run: &IteeRun) -> Vec<Block> {
    let r = &run.report;
    let mut b = vec![Block::Para(format!(
        "ITEE at N+1 = 15: {} J = {:.4e}, {} iterations, solve {:.3} s, dense violation {:.2e}. Robust ITEE (payload models {:?} × 2.55 Hz, N+1 = {}): {} J = {:.4e}, {} iterations, solve {:.3} s, dense violation {:.2e}. Ideal tracking; residuals are the largest |tip acceleration| in the {} s after the motion, settling is the time after the motion until it stays below {} m/s². Table 5.2 ratios are peaks over 1 ms samples (shaped references as they come, no limit imposed).",
        r.status, r.objective, r.iterations, r.solve_time_s, r.max_violation_dense,
        r.robust_models, r.robust_knots, r.robust.status, r.robust.objective, r.robust.iterations,
        r.robust.solve_time_s, r.robust.max_violation_dense, SimSettings::default().after,
        SimSettings::default().settle_threshold
    ))];
    let rows = r
        .methods
        .iter()
        .map(|m| {
            let l = &m.limits;
            row(vec![
                m.name.clone(),
                format!("{:.3}", m.motion_time_s),
                format!("{:.3}", m.peak_accel_mps2),
                format!("{:.2e}", m.residual_tip_accel_mps2),
                settling_text(m),
                format!("{:.3}", max6(&l.joint_velocity_ratio)),
                format!("{:.3}", max6(&l.motor_torque_ratio)),
                format!("{:.3}", max6(&l.torque_rate_ratio)),
                if l.within_limits { "yes" } else { "no" }.into(),
            ])
        })
        .collect();
    b.push(Block::Table {
        head: head(&[
            "method",
            "motion (s)",
            "peak accel (m/s²)",
            "residual tip accel (m/s²)",
            "settling (s)",
            "speed",
            "torque",
            "torque rate",
            "within limits",
        ]),
        rows,
    });
    b.push(Block::Para("Robustness: residual tip acceleration (m/s²) with the payload's true frequency at ratio × the model's.".into()));
    let ratios = r
        .robustness
        .first()
        .map(|x| x.frequency_ratio.clone())
        .unwrap_or_default();
    let mut h = vec!["method".to_string()];
    h.extend(ratios.iter().map(|f| format!("{f:.2}")));
    h.push("worst ±20%".into());
    let rows = r
        .robustness
        .iter()
        .map(|rb| {
            let mut c = vec![rb.name.clone()];
            c.extend(rb.residual_tip_accel_mps2.iter().map(|x| format!("{x:.4}")));
            c.push(format!("{:.4}", rb.worst(0.8, 1.2)));
            c
        })
        .collect();
    b.push(Block::Table { head: h, rows });
    b
}
