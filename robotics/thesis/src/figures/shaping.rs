//! Input shaping and optimal vibration suppression: the impulse cancellation of Fig. 3.2, the
//! zero-time-delay arc velocity (Fig. 3.5), sensitivity curves and surface (Fig. 3.11), the
//! ZTD and modified ZTD signals (Figs. 4.3-4.5), the Chapter 6 line's reference (Figs. 4.9,
//! 6.4), the velocity references of Fig. 4.12 and the ITEE comparison (Figs. 6.5-6.10).

use std::path::Path;

use robotics::flexible::{LineMotion, Payload, SCurve, SimResult};
use robotics::kinematics::link_poses;
use robotics::models::m16ib20;
use robotics::shaping::{compensate, impulse_response, ztd_scales, Shaper};

use super::{instants, write_figure, Drawn, POSE_GREY};
use crate::ch6::{IteeRun, MethodRun, ShapersReport};
use crate::error::Result;
use crate::plot::{Figure, Heatmap, Mark, Panel, Series};

/// The Chapter 6 line's S-curve (v_max 1 m/s, a_max 10 m/s², jerk 100 m/s³).
fn chapter6_scurve() -> Result<SCurve> {
    let line = LineMotion::chapter6(m16ib20()?);
    Ok(SCurve::new(line.length(), 1.0, 10.0, 100.0)?)
}

/// Fig. 3.2: the responses to the two impulses of a ZV shaper cancel after the second.
fn fig_3_2(dir: &Path) -> Result<Drawn> {
    let p = Payload::default();
    let zv = Shaper::zv(p.f_hz, p.zeta)?;
    let t = instants(1.2, 601);
    let (a, d) = (zv.amplitudes.clone(), zv.times.clone());
    let h1: Vec<f64> = t
        .iter()
        .map(|t| a[0] * impulse_response(t - d[0], p.f_hz, p.zeta))
        .collect();
    let h2: Vec<f64> = t
        .iter()
        .map(|t| a[1] * impulse_response(t - d[1], p.f_hz, p.zeta))
        .collect();
    let sum: Vec<f64> = h1.iter().zip(&h2).map(|(x, y)| x + y).collect();
    let fig = Figure::new("Fig. 3.2 analogue: vibration from two impulses cancels")
        .caption(&format!("The impulse responses (3.2) of the Chapter 6 payload mode ({} Hz, damping {}) to the two impulses of a ZV shaper, A₁ = {:.3} at 0 and A₂ = {:.3} at {:.3} s, and their sum: after the second impulse the two cancel exactly. The thesis's Fig. 3.2 sketches the same for an unnamed mode.", p.f_hz, p.zeta, a[0], a[1], d[1]))
        .panel(
            Panel::new("t [s]", "h(t) [1/s]")
                .dashed("A₁ h(t)", &t, &h1)
                .dashed("A₂ h(t - t₂)", &t, &h2)
                .line("sum", &t, &sum)
                .vline(&format!("second impulse t₂ = {:.3} s", d[1]), d[1]),
        );
    write_figure(dir, "fig3_2_two_impulses.svg", &fig)
}

/// Fig. 3.5 and Fig. 4.12's signals: the S-curve's speed, accelerated by α and shaped.
fn fig_3_5(sc: &SCurve, dir: &Path) -> Result<Drawn> {
    let p = Payload::default();
    let zvd = Shaper::zvd(p.f_hz, p.zeta)?;
    let tf = sc.duration();
    let (alpha, _) = ztd_scales(tf, zvd.delay());
    let t = instants(1.3 * tf, 651);
    let v: Vec<f64> = t.iter().map(|&t| sc.eval(t)[1]).collect();
    let acc: Vec<f64> = t.iter().map(|&t| sc.eval(t / alpha)[1] / alpha).collect();
    let shaped: Vec<f64> = t
        .iter()
        .map(|&t| zvd.apply(|x| sc.eval(x / alpha)[1] / alpha, t))
        .collect();
    let conv: Vec<f64> = t.iter().map(|&t| zvd.apply(|x| sc.eval(x)[1], t)).collect();
    let fig = Figure::new("Fig. 3.5 analogue: shape of arc velocity, zero time delay input shaping")
        .caption(&format!("The Chapter 6 line's arc speed ṡ: unshaped ({tf:.3} s), accelerated by α = {alpha:.3}, the accelerated one shaped by a ZVD shaper ({} Hz, delay {:.3} s), which ends with the unshaped command, and, for contrast, the conventionally shaped one, which ends {:.3} s later. As the thesis's Fig. 3.5 (its SI shaper on its measured robot).", p.f_hz, zvd.delay(), zvd.delay()))
        .panel(
            Panel::new("t [s]", "ṡ [m/s]")
                .line("unshaped", &t, &v)
                .dashed(&format!("accelerated (α = {alpha:.3})"), &t, &acc)
                .line("accelerated + shaped (ZTD)", &t, &shaped)
                .dashed("conventional shaping", &t, &conv)
                .vline(&format!("end of the motion T = {tf:.3} s"), tf),
        );
    write_figure(dir, "fig3_5_arc_velocity.svg", &fig)
}

/// Fig. 3.11: the sensitivity curves, and the SI shaper's residual over frequency and damping.
fn fig_3_11(sh: &ShapersReport, dir: &Path) -> Result<Drawn> {
    let si = Shaper::new(sh.si.amplitudes.clone(), sh.si.times.clone())?;
    let (f0, zeta0) = (4.5, 0.05);
    let mut curves = Panel::new("f / f_design [-]", "V [%]")
        .title("residual vibration against frequency (damping 0.05)")
        .limit("SI level 15 %", 15.0);
    for c in &sh.sensitivity {
        let v: Vec<f64> = c.residual.iter().map(|r| 100.0 * r).collect();
        curves = curves.line(&c.shaper, &c.frequency_ratio, &v);
    }
    let fs: Vec<f64> = (0..=40).map(|k| 3.0 + 3.0 * k as f64 / 40.0).collect();
    let zs: Vec<f64> = (0..=20).map(|k| 0.01 * k as f64 / 2.0).collect();
    let z: Vec<Vec<f64>> = zs
        .iter()
        .map(|zeta| fs.iter().map(|f| 100.0 * si.residual(*f, *zeta)).collect())
        .collect();
    let surface = Panel::new("f [Hz]", "damping D [-]")
        .title("SI shaper: residual V over frequency and damping")
        .heatmap(Heatmap {
            xs: fs,
            ys: zs,
            z,
            label: "V [%]".into(),
            annotate: false,
        });
    let fig = Figure::new("Fig. 3.11 analogue: sensitivity curves and sensitivity surface")
        .caption(&format!("Left: residual vibration V (3.7) of ZV, ZVD, EI and our SI shaper (designed for {f0} Hz, damping {zeta0}, V ≤ 15 % over 3.6-5.4 Hz; in-band maximum {:.1} %) against the true frequency. Right: the SI shaper's V over frequency and damping, the surface of the thesis's Fig. 3.11 as a heatmap.", 100.0 * sh.si.max_residual_in_band))
        .columns(2)
        .panel_size(760, 420)
        .panel(curves)
        .panel(surface);
    write_figure(dir, "fig3_11_sensitivity.svg", &fig)
}

/// A smooth pulse of length `len` (sin², unit area) and its rate.
fn pulse(t: f64, len: f64) -> f64 {
    if !(0.0..=len).contains(&t) {
        return 0.0;
    }
    let s = (std::f64::consts::PI * t / len).sin();
    2.0 / len * s * s
}

/// The largest value of `v`.
fn peak(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
}

/// Figs. 4.3-4.5: ZTD on a long input, its drawback on a short one, and the modified ZTD.
fn fig_4_3_to_4_5(dir: &Path) -> Result<Vec<Drawn>> {
    let p = Payload::default();
    let zvd = Shaper::zvd(p.f_hz, p.zeta)?;
    let delay = zvd.delay();
    let mut out = Vec::new();
    for (no, len, what) in [
        ("4.3", 3.0 * delay, "zero time delay input shaping"),
        (
            "4.4",
            1.15 * delay,
            "drawback of ZTD: input length close to the delay",
        ),
    ] {
        let (alpha, _) = ztd_scales(len, delay);
        let t = instants(1.25 * len, 801);
        let u: Vec<f64> = t.iter().map(|&t| pulse(t, len)).collect();
        let ua: Vec<f64> = t.iter().map(|&t| pulse(t / alpha, len) / alpha).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| zvd.apply(|x| pulse(x / alpha, len) / alpha, t))
            .collect();
        let fig = Figure::new(&format!("Fig. {no} analogue: {what}"))
            .caption(&format!("A smooth pulse u(t) of length T = {len:.3} s, accelerated to αT with α = (T - Δ)/T = {alpha:.3}, then shaped by a ZVD shaper (Δ = {delay:.3} s, {} Hz): the shaped input ends at T, with no delay. {}", p.f_hz, if no == "4.4" { "With T close to Δ, α is small: the accelerated pulse is narrow and the shaped input falls apart into three separate peaks, as in the thesis's Fig. 4.4." } else { "The thesis's Fig. 4.3 draws this as a block diagram; here are the signals." }))
            .panel(
                Panel::new("t [s]", "u [1/s]")
                    .line("input u(t)", &t, &u)
                    .dashed("accelerated u(t/α)/α", &t, &ua)
                    .line("shaped (ZTD)", &t, &y)
                    .vline(&format!("T = {len:.3} s"), len),
            );
        out.push(write_figure(
            dir,
            &format!("fig{}_ztd.svg", no.replace('.', "_")),
            &fig,
        )?);
    }
    // Fig. 4.5: the modified ZTD on the short pulse.
    let len = 1.15 * delay;
    let (alpha, ap) = ztd_scales(len, delay);
    let dt = 1e-3;
    let n = (1.25 * len / dt).ceil() as usize + 1;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let ztd: Vec<f64> = t
        .iter()
        .map(|&t| zvd.apply(|x| pulse(x / alpha, len) / alpha, t))
        .collect();
    let scaled = zvd.time_scaled(ap);
    let m: Vec<f64> = t
        .iter()
        .map(|&t| scaled.apply(|x| pulse(x / ap, len) / ap, t))
        .collect();
    let comp = compensate(&m, dt, ap, p.f_hz, p.zeta);
    let u: Vec<f64> = t.iter().map(|&t| pulse(t, len)).collect();
    let fig = Figure::new("Fig. 4.5 analogue: modified zero time delay input shaping")
        .caption(&format!("The short pulse of Fig. 4.4 (T = {len:.3} s): ZTD (α = {alpha:.3}) against the modified ZTD, which accelerates only to α' = {ap:.3}, shapes with the time-scaled shaper and compensates the remaining delay (4.14): smooth humps peaking at {:.1} instead of sharp peaks up to {:.1}. The thesis's Fig. 4.5 is the block diagram of this method.", peak(&comp), peak(&ztd)))
        .panel(
            Panel::new("t [s]", "u [1/s]")
                .dashed("input u(t)", &t, &u)
                .line(&format!("ZTD (α = {alpha:.3})"), &t, &ztd)
                .line(&format!("modified ZTD (α' = {ap:.3})"), &t, &comp),
        );
    out.push(write_figure(dir, "fig4_5_modified_ztd.svg", &fig)?);
    Ok(out)
}

/// Fig. 4.9: position, speed and acceleration of the reference along the line (tool X).
fn fig_4_9(sc: &SCurve, dir: &Path) -> Result<Drawn> {
    let tf = sc.duration();
    let t = instants(tf, 401);
    let col = |i: usize| -> Vec<f64> { t.iter().map(|&t| sc.eval(t)[i]).collect() };
    let mut fig = Figure::new("Fig. 4.9 analogue: position, velocity and acceleration reference along X")
        .caption(&format!("The S-curve along the Chapter 6 line (0.70 m in tool X, v_max 1 m/s, a_max 10 m/s², jerk 100 m/s³, {tf:.3} s): the reference every method here starts from. The thesis's Fig. 4.9 is its own experiment's reference."))
        .columns(3)
        .panel_size(460, 340);
    for (i, (what, label)) in [
        ("position", "x [m]"),
        ("velocity", "ẋ [m/s]"),
        ("acceleration", "ẍ [m/s²]"),
    ]
    .iter()
    .enumerate()
    {
        fig = fig.panel(Panel::new("t [s]", label).title(what).line("", &t, &col(i)));
    }
    write_figure(dir, "fig4_9_reference.svg", &fig)
}

/// Fig. 4.12: the speed along X of ZTD and modified ZTD, from their joint commands.
fn fig_4_12(run: &IteeRun, dir: &Path) -> Result<Option<Drawn>> {
    let chain = m16ib20()?;
    let mut p = Panel::new("t [s]", "ẋ [m/s]");
    let mut drawn = 0;
    for name in ["reference", "ZTD-IS (ZVD)", "modified ZTD-IS (ZVD)"] {
        let Some(r) = run.runs.iter().find(|r| r.name == name) else {
            continue;
        };
        let t = instants(r.motion_time, 401);
        let v: Vec<f64> = t
            .iter()
            .map(|&t| tcp_speed_x(&chain, r, t))
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default();
        if v.len() == t.len() {
            drawn += 1;
            p = if name == "reference" {
                p.dashed(name, &t, &v)
            } else {
                p.line(name, &t, &v)
            };
        }
    }
    if drawn == 0 {
        return Ok(None);
    }
    let fig = Figure::new("Fig. 4.12 analogue: comparison of velocity reference in X direction")
        .caption("TCP speed along tool X of the ZTD and the modified ZTD commands (both ZVD, 2.55 Hz) beside the reference, from their joint commands (forward kinematics, finite differences over 1 ms): the modified ZTD accelerates less (α' > α) and is the smoother, as in the thesis's Fig. 4.12.")
        .panel(p);
    Ok(Some(write_figure(dir, "fig4_12_velocity_x.svg", &fig)?))
}

/// The TCP's x speed of a method's joint command at `t` (central difference over 1 ms).
fn tcp_speed_x(chain: &robotics::model::Chain, r: &MethodRun, t: f64) -> Option<f64> {
    let h = 5e-4;
    let x = |t: f64| -> Option<f64> {
        let q = r.table.at(t.max(0.0)).0;
        link_poses(chain, &q).ok()?.last().map(|p| p.pos.x)
    };
    Some((x(t + h)? - x(t - h)?) / (2.0 * h))
}

/// Fig. 6.4: the reference in the side view with the robot at five instants, and s(t).
fn fig_6_4(run: &IteeRun, dir: &Path) -> Result<Option<Drawn>> {
    let Some(r) = run.runs.iter().find(|r| r.name == "reference") else {
        return Ok(None);
    };
    let chain = m16ib20()?;
    let mut side = Panel::new("x [m]", "z [m]")
        .title("side view (x-z), robot at five instants")
        .equal_aspect();
    let (mut tx, mut tz) = (Vec::new(), Vec::new());
    for t in instants(r.motion_time, 201) {
        if let Some(p) = link_poses(&chain, &r.table.at(t).0)
            .ok()
            .and_then(|p| p.last().map(|l| l.pos))
        {
            tx.push(p.x);
            tz.push(p.z);
        }
    }
    for (k, t) in instants(r.motion_time, 5).into_iter().enumerate() {
        if let Ok(lp) = link_poses(&chain, &r.table.at(t).0) {
            let (mut xs, mut zs) = (vec![0.0], vec![0.0]);
            for l in &lp {
                xs.push(l.pos.x);
                zs.push(l.pos.z);
            }
            let name = if k == 0 {
                "robot (numbered in time order)"
            } else {
                ""
            };
            side = side.series(Series::new(name, &xs, &zs, Mark::Line).color(POSE_GREY));
            if let (Some(x), Some(z)) = (xs.last(), zs.last()) {
                side = side.note(*x, *z + 0.12, &(k + 1).to_string());
            }
        }
    }
    side = side.line("flange path", &tx, &tz);
    let t = &r.sim.t;
    let dist: Vec<f64> = t
        .iter()
        .map(|&t| {
            link_poses(&chain, &r.table.at(t).0)
                .ok()
                .and_then(|p| p.last().map(|l| l.pos.x))
                .unwrap_or(f64::NAN)
        })
        .collect();
    let tmax = 1.5 * r.motion_time;
    let fig = Figure::new("Fig. 6.4 analogue: reference trajectory of the robot with the flexible end-effector")
        .caption(&format!("The Chapter 6 reference: a straight TCP line from (0.75, 0, 0.60) to (1.45, 0, 0.60) m in {:.3} s (S-curve), drawn with the robot at five instants (the path and x drawn are the flange's, the last link's origin, which moves parallel to the TCP), and x against time. The thesis's Fig. 6.4 shows its experiment's robot; ours is the FANUC-class model with estimated inertias.", r.motion_time))
        .columns(2)
        .panel_size(760, 440)
        .panel(side)
        .panel(Panel::new("t [s]", "x_flange [m]").title("flange x against time").x_range(0.0, tmax).line("reference", t, &dist));
    Ok(Some(write_figure(dir, "fig6_4_reference.svg", &fig)?))
}

/// A panel of one simulated signal of the named methods against time, up to `tmax`.
fn sim_panel(
    run: &IteeRun,
    names: &[&str],
    y_label: &str,
    f: &dyn Fn(&SimResult) -> Vec<f64>,
    tmax: f64,
) -> Panel {
    let mut p = Panel::new("t [s]", y_label).x_range(0.0, tmax);
    for name in names {
        if let Some(r) = run.runs.iter().find(|r| r.name == *name) {
            let v = f(&r.sim);
            p = if *name == "reference" {
                p.dashed(name, &r.sim.t, &v)
            } else {
                p.line(name, &r.sim.t, &v)
            };
        }
    }
    p
}

/// Figs. 6.5-6.10 and the robustness study of the ITEE comparison.
fn chapter6(run: &IteeRun, dir: &Path) -> Result<Vec<Drawn>> {
    let tf = run.report.tf;
    let tmax = 1.5 * tf;
    let all: Vec<&str> = run.runs.iter().map(|r| r.name.as_str()).collect();
    let end = format!("end of the reference motion {tf:.3} s");
    let x1 = |s: &SimResult| s.x1dd.clone();
    let mut out = Vec::new();
    let fig = Figure::new("Fig. 6.5 analogue: Cartesian space acceleration profile of the reference trajectory")
        .caption(&format!("Tool-X acceleration of the TCP along the reference S-curve ({tf:.3} s), time axis to 1.5 x the motion. As the thesis's Fig. 6.5 (which also shows the other two axes; ours moves along X only)."))
        .panel(sim_panel(run, &["reference"], "ẍ₁ [m/s²]", &x1, tmax).vline(&end, tf));
    out.push(write_figure(
        dir,
        "fig6_5_reference_acceleration.svg",
        &fig,
    )?);
    let fig = Figure::new("Fig. 6.6 analogue: optimized Cartesian space acceleration profile")
        .caption(&format!("Tool-X TCP acceleration of the ITEE-optimal motion (N+1 = 15, J = {:.4e}) and of the robust variant (five payload models, N+1 = {}) beside the reference (dashed). The thesis's Fig. 6.6 shows its nominal optimum only.", run.report.objective, run.report.robust_knots))
        .panel(sim_panel(run, &["reference", "ITEE-optimal", "robust ITEE"], "ẍ₁ [m/s²]", &x1, tmax).vline(&end, tf));
    out.push(write_figure(
        dir,
        "fig6_6_optimized_acceleration.svg",
        &fig,
    )?);
    let fig = Figure::new("Fig. 6.7 analogue: comparison of X direction acceleration from different motion references")
        .caption("Tool-X TCP acceleration of every method: reference, conventional ZVD shaping (longer by the shaper's delay), ZTD and modified ZTD (ZVD), ITEE-optimal and robust ITEE. As the thesis's Fig. 6.7.")
        .panel_size(1000, 420)
        .panel(sim_panel(run, &all, "ẍ₁ [m/s²]", &x1, tmax).vline(&end, tf));
    out.push(write_figure(dir, "fig6_7_acceleration_all.svg", &fig)?);
    // Fig. 6.8: joint speeds of the in-plane joints.
    let mut p = Panel::new("t [s]", "q̇ [rad/s]").x_range(0.0, tmax);
    for name in ["reference", "ITEE-optimal", "robust ITEE"] {
        if let Some(r) = run.runs.iter().find(|r| r.name == name) {
            let t = instants(r.motion_time, 301);
            for j in [1usize, 2, 4] {
                let v: Vec<f64> = t.iter().map(|&tk| r.table.at(tk).1[j]).collect();
                let label = format!("{name} q̇{}", j + 1);
                p = if name == "reference" {
                    p.dashed(&label, &t, &v)
                } else {
                    p.line(&label, &t, &v)
                };
            }
        }
    }
    let fig = Figure::new("Fig. 6.8 analogue: joint velocity profile of reference and optimized trajectory")
        .caption("Speeds of joints 2, 3 and 5 (the joints that move the TCP in the vertical plane; joints 1, 4 and 6 stay at rest on this line) of the reference (dashed), the ITEE-optimal and the robust ITEE motions. As the thesis's Fig. 6.8.")
        .panel_size(1000, 420)
        .panel(p);
    out.push(write_figure(dir, "fig6_8_joint_velocity.svg", &fig)?);
    let fig = Figure::new("Fig. 6.9 analogue: simulated elastic deformation using different motion references")
        .caption("Payload deformation r₁ (tool X) of the mass-spring-damper payload (2.55 Hz, damping 0.04) under every method's command. As the thesis's Fig. 6.9; the time axis runs to 1.5 x the motion.")
        .panel_size(1000, 420)
        .panel(sim_panel(run, &all, "r₁ [m]", &|s| s.r.clone(), tmax).vline(&end, tf));
    out.push(write_figure(dir, "fig6_9_deformation.svg", &fig)?);
    let abs = |s: &SimResult| s.tip_accel.iter().map(|a| a.abs()).collect::<Vec<_>>();
    let fig = Figure::new("Fig. 6.10 analogue: simulated tip acceleration using different motion references")
        .caption("The payload tip's tool-X acceleration (6.12) of every method, linear (left) and |a| on a log scale (right): the log scale shows the residual vibration after the motion, thousands of times smaller for the ITEE-optimal motion than for the reference. As the thesis's Fig. 6.10, which is linear only.")
        .columns(2)
        .panel_size(900, 440)
        .panel(sim_panel(run, &all, "a_tip [m/s²]", &|s| s.tip_accel.clone(), tmax).vline(&end, tf))
        .panel(sim_panel(run, &all, "|a_tip| [m/s²]", &abs, 2.0 * tf).log_y().y_range(1e-6, 50.0).vline(&end, tf));
    out.push(write_figure(dir, "fig6_10_tip_acceleration.svg", &fig)?);
    let mut p = Panel::new("f_true / f_model [-]", "residual |a_tip| [m/s²]").log_y();
    for rb in &run.report.robustness {
        p = p.series(Series::new(
            &rb.name,
            &rb.frequency_ratio,
            &rb.residual_tip_accel_mps2,
            Mark::Line,
        ));
    }
    let fig = Figure::new("Fig. 6.10 analogue: residual tip acceleration against the payload's true frequency")
        .caption(&format!("Largest tip acceleration after the motion when the payload's true frequency is a ratio x the 2.55 Hz every method was designed for (log scale). The robust ITEE variant (payload models {:?} x 2.55 Hz) trades a little of the nominal residual for a flat curve; the thesis states robustness in words, this is our study.", run.report.robust_models))
        .panel(p);
    out.push(write_figure(dir, "fig6_10_robustness.svg", &fig)?);
    Ok(out)
}

/// Every figure of Chapters 3, 4 and 6 into `dir`: the shaper figures from `sh`, the ITEE
/// comparison from `run`.
pub fn shaping_figures(sh: &ShapersReport, run: &IteeRun, dir: &Path) -> Result<Vec<Drawn>> {
    let sc = chapter6_scurve()?;
    let mut out = vec![fig_3_2(dir)?, fig_3_5(&sc, dir)?, fig_3_11(sh, dir)?];
    out.extend(fig_4_3_to_4_5(dir)?);
    out.push(fig_4_9(&sc, dir)?);
    out.extend(fig_4_12(run, dir)?);
    out.extend(fig_6_4(run, dir)?);
    out.extend(chapter6(run, dir)?);
    Ok(out)
}

/// The Chapter 6 figures only (Figs. 6.4-6.10), for `thesis itee --plot`.
pub fn itee_figures(run: &IteeRun, dir: &Path) -> Result<Vec<Drawn>> {
    let mut out = Vec::new();
    out.extend(fig_6_4(run, dir)?);
    out.extend(chapter6(run, dir)?);
    Ok(out)
}
