//! `thesis all`: every example, a progress line each, and `OUT/index.md` with the tables, the
//! JSON results and the SVG plots of Chapters 3-6, and the flexible-joint study of Chapters 2-3.

use std::fmt::Write as _;
use std::path::Path;

use robotics::sixaxis::SixAxisSettings;

use crate::ch6::{itee_plots, run_itee, run_shapers, ROBUST_KNOTS};
use crate::error::Result;
use crate::files::{replace_dir, write_json, write_text};
use crate::sixaxis::{max6, run_sixaxis, six_summary, sixaxis_plots, solve_sixaxis};
use crate::wafer::{run_wafer, summary_line, wafer_plots};

/// Runs every example and writes `out/index.md` beside the JSON results and plots. The report
/// is built in a temporary directory beside `out` and swapped in at the end
/// ([`replace_dir`]), so a failed or killed run leaves the old report whole.
pub fn write_report(out: &Path) -> Result<()> {
    replace_dir(out, build_report)?;
    println!("wrote {}", out.join("index.md").display());
    Ok(())
}

/// Runs every example and writes the report into `out`.
fn build_report(out: &Path) -> Result<()> {
    let mut md = String::from("# Thesis examples (Zhao 2018), solved with ocp\n\n");
    md.push_str(&wafer_section(out)?);
    md.push_str(&sixaxis_section(out)?);
    md.push_str(&chapter6_section(out)?);
    md.push_str(&crate::control_cli::control_section(out)?);
    write_text(&out.join("index.md"), &md)
}

/// `![p](p)` for each plot file.
fn images(files: &[String]) -> String {
    files.iter().map(|p| format!("![{p}]({p})\n\n")).collect()
}

/// The file-name suffix and table label of a verified or raw run.
fn setting(refine: bool) -> (&'static str, &'static str) {
    if refine {
        ("", "verified")
    } else {
        ("_raw", "raw")
    }
}

/// The wafer robot: both test cases, verified and raw, with the plots of the verified runs.
fn wafer_section(out: &Path) -> Result<String> {
    let mut md = String::from("## Wafer-handling robot (Section 5.4)\n\n");
    md.push_str("Our stand-in geometry (our estimates, documented in `robotics/models/`); limits of Table 5.1. Verified: check points until the dense violation is at most 1 % of each rate limit (velocity, acceleration, jerk, wafer acceleration) and 1e-3 on the sphere rows; the report's peaks and clearances come from an independent 4001-sample check (within 2 % of every limit and 1 mm of every sphere). Raw: N + 1 = 20 knots only, as the thesis.\n\n");
    md.push_str("| case | setting | status | t_f (s) | PVD baseline t_f (s) | iterations | check points | total (s) | dense violation | min clearance (m) | peak v | peak a | peak jerk | peak wafer acc |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mut plots = Vec::new();
    for case in [1u8, 2] {
        for refine in [true, false] {
            let run = run_wafer(case, 20, 0.0, refine)?;
            let r = &run.result;
            let (suffix, label) = setting(refine);
            let label = if refine { label } else { "raw (20 knots)" };
            println!("{}{}", summary_line(r), if refine { "" } else { " [raw]" });
            let _ = writeln!(md, "| {} | {} | {} | {:.4} | {:.4} | {} | {} | {:.3} | {:.2e} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} |",
                case, label, r.solve.status, r.solve.tf, r.baseline_tf, r.solve.iterations, r.solve.check_points, r.solve.total_time_s, r.solve.max_violation_dense, r.min_clearance_dense_m,
                r.peak.joint_velocity_ratio, r.peak.joint_acceleration_ratio, r.peak.joint_jerk_ratio, r.peak.wafer_acceleration_ratio);
            write_json(&out.join(format!("wafer{case}{suffix}.json")), r)?;
            if refine {
                plots.extend(wafer_plots(&run, out)?);
            }
        }
    }
    md.push_str("\nThe thesis reports t_f ≈ 2.8 s (case 1) and 2.1 s (case 2) for its own (unpublished) geometry; the numbers above are for our stand-in robot, so compare the shape of the result, not t_f. Peaks are max |value| / limit over 4001 samples; the PVD baseline is the straight joint path bent through one via point, timed optimally within the 7-phase S-curve family.\n\n");
    md.push_str(&images(&plots));
    Ok(md)
}

/// The 6-axis robot: both initialisations, verified and raw, and the default run's plots.
fn sixaxis_section(out: &Path) -> Result<String> {
    let mut md = String::from("## 6-axis industrial robot (Section 5.4)\n\nFANUC M-16iB/20-class model with estimated inertias and drives (our estimates, documented in `robotics/models/`), Table 5.2 limits (torque and torque rate at 80 %), N + 1 = 12, μ = 0.3. Peaks are the largest ratio over all joints.\n\n| init | setting | status | t_f (s) | iterations | check points | total (s) | dense violation | min clearance (m) | peak v | peak torque | peak rate | active |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for init in ["intuitive", "naive"] {
        for refine in [true, false] {
            let r = run_sixaxis(12, 0.3, init, refine)?;
            let (suffix, label) = setting(refine);
            println!("{}{}", six_summary(&r), if refine { "" } else { " [raw]" });
            let _ = writeln!(md, "| {init} | {label} | {} | {:.4} | {} | {} | {:.3} | {:.2e} | {:.4} | {:.3} | {:.3} | {:.3} | {} |",
                r.solve.status, r.solve.tf, r.solve.iterations, r.solve.check_points, r.solve.total_time_s, r.solve.max_violation_dense, r.min_clearance_dense_m,
                max6(&r.peak.joint_velocity_ratio), max6(&r.peak.motor_torque_ratio), max6(&r.peak.torque_rate_ratio), r.active.join(", "));
            write_json(&out.join(format!("sixaxis_{init}{suffix}.json")), &r)?;
        }
    }
    let s6 = SixAxisSettings::default();
    let run6 = solve_sixaxis(&s6, 12, true)?;
    md.push('\n');
    md.push_str(&images(&sixaxis_plots(&s6, &run6.sol, out, "sixaxis")?));
    md.push_str("\nThe thesis reports t_f = 1.266 s at N + 1 = 8 and 1.251 s at N + 1 = 35 with joint 1's speed and joint 2's torque active, for FANUC's real (unpublished) inertias; ours are estimates, so t_f and the active set may differ.\n\n");
    Ok(md)
}

/// The `all` report's Chapters 3, 4 and 6 section: the shaper checks, the ITEE problem at
/// N+1 = 15 beside the shapers and the robust variant, the robustness study, the plots.
fn chapter6_section(out: &Path) -> Result<String> {
    let mut md =
        String::from("## Input shaping and optimal vibration suppression (Chapters 3, 4, 6)\n\n");
    let sh = run_shapers()?;
    let _ = writeln!(
        md,
        "Shaper checks: (a) our SI shaper A = {:.4?}, t = {:.4?} s, dense in-band residual {:.4} (the thesis's printed design: {:.4}); (b) ZVD 2.55 Hz, damping 0.04: delay {:.4} s, motion length {:.4} s, α = {:.4}, α' = {:.4}.\n",
        sh.si.amplitudes, sh.si.times, sh.si.max_residual_in_band, sh.thesis_si.max_residual_in_band,
        sh.ztd.delay_s, sh.ztd.motion_length_s, sh.ztd.alpha, sh.ztd.alpha_prime
    );
    write_json(&out.join("shapers.json"), &sh)?;
    let run = run_itee(15, ROBUST_KNOTS)?;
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
            max6(&l.joint_velocity_ratio),
            max6(&l.motor_torque_ratio),
            max6(&l.torque_rate_ratio),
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
    write_json(&out.join("itee.json"), r)?;
    md.push_str(&images(&itee_plots(&run, out)?));
    Ok(md)
}
