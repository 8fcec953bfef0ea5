//! The wafer robot's figures (Section 5.4): the initial and optimal paths with numbered robot
//! poses, corner spheres and their ε margin (Figs. 5.8, 5.9, 5.11), the joint and wafer
//! profiles against Table 5.1, verified and raw (Figs. 5.10, 5.12), and the clearance against
//! time.

use std::path::Path;

use robotics::kinematics::link_poses;
use robotics::models::{wafer_robot, wafer_spheres, WAFER_LIMITS, WAFER_LINKS};
use robotics::spatial::Vec3;

use super::{column, write_figure, Drawn, POSE_GREY};
use crate::error::Result;
use crate::plot::{Figure, Panel, Region, Series, Shape};
use crate::wafer::WaferRun;

/// Robot poses drawn on a path figure.
const POSES: usize = 5;

/// The thesis's figure numbers of test case `case`: (initial path, optimal path, profiles).
fn numbers(case: u8) -> (Option<&'static str>, &'static str, &'static str) {
    if case == 1 {
        (Some("5.8"), "5.9", "5.10")
    } else {
        (None, "5.11", "5.12")
    }
}

/// The workspace: walls, corner spheres (forbidden), both with their ε margin.
fn workspace(p: Panel) -> Panel {
    let m = wafer_spheres();
    let eps = m.epsilon;
    let mut p = p;
    if let Some(b) = &m.workspace {
        p = p
            .region(Region {
                name: "workspace wall".into(),
                shape: Shape::Rect {
                    lower: (b.lower[0], b.lower[1]),
                    upper: (b.upper[0], b.upper[1]),
                },
                color: (0, 0, 0),
                opacity: 0.0,
            })
            .margin(
                &format!("wall and spheres + ε = {:.0} mm", eps * 1e3),
                Shape::Rect {
                    lower: (b.lower[0] + eps, b.lower[1] + eps),
                    upper: (b.upper[0] - eps, b.upper[1] - eps),
                },
            );
    }
    for (k, o) in m.obstacles.iter().enumerate() {
        let c = (o.center[0], o.center[1]);
        let name = if k == 0 { "corner sphere" } else { "" };
        p = p
            .forbidden(
                name,
                Shape::Circle {
                    center: c,
                    radius: o.radius,
                },
            )
            .margin(
                "",
                Shape::Circle {
                    center: c,
                    radius: o.radius + eps,
                },
            );
    }
    p
}

/// The robot at joint positions `q`: links as a polyline, its spheres outlined, its number at
/// the wafer centre.
fn pose(p: Panel, q: &[f64; 3], number: usize, first: bool) -> Panel {
    let chain = wafer_robot();
    let model = wafer_spheres();
    let Ok(poses) = link_poses(&chain, q) else {
        return p;
    };
    let mut xs = vec![0.0];
    let mut ys = vec![0.0];
    for (i, t) in poses.iter().enumerate() {
        let tip = if i + 1 == poses.len() {
            t.apply(&Vec3::new(WAFER_LINKS[2], 0.0, 0.0))
        } else {
            poses[i + 1].pos
        };
        xs.push(tip.x);
        ys.push(tip.y);
    }
    let name = if first {
        "robot (poses numbered in time order)"
    } else {
        ""
    };
    let mut p = p.series(Series::new(name, &xs, &ys, crate::plot::Mark::Line).color(POSE_GREY));
    for (c, s) in model.centres(&poses).iter().zip(&model.robot) {
        let circle: Vec<(f64, f64)> = (0..=48)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 48.0;
                (c.x + s.radius * a.cos(), c.y + s.radius * a.sin())
            })
            .collect();
        let (cx, cy): (Vec<f64>, Vec<f64>) = circle.into_iter().unzip();
        p = p.series(
            Series::new("", &cx, &cy, crate::plot::Mark::Line)
                .color((170, 170, 170))
                .width(1),
        );
    }
    let (wx, wy) = (xs[xs.len() - 1], ys[ys.len() - 1]);
    p.note(wx, wy, &number.to_string())
}

/// The x-y path panel: workspace, poses, paths.
fn path_panel(poses: &[[f64; 3]], paths: &[(&str, &[[f64; 2]], bool)]) -> Panel {
    let mut p = workspace(Panel::new("x [m]", "y [m]").equal_aspect());
    for (k, q) in poses.iter().enumerate() {
        p = pose(p, q, k + 1, k == 0);
    }
    for (name, path, dashed) in paths {
        let xs = column(path, 0);
        let ys = column(path, 1);
        p = if *dashed {
            p.dashed(name, &xs, &ys)
        } else {
            p.line(name, &xs, &ys)
        };
    }
    p
}

/// The dense samples' indices at `POSES` evenly spaced instants.
fn pose_rows(n: usize) -> Vec<usize> {
    (0..POSES).map(|k| (n - 1) * k / (POSES - 1)).collect()
}

/// Joint and wafer profiles of a run against Table 5.1: four panels.
fn profiles(run: &WaferRun, title: &str, caption: &str, knots: bool) -> Figure {
    let d = &run.dense;
    let lim = WAFER_LIMITS;
    let mut fig = Figure::new(title)
        .caption(caption)
        .columns(2)
        .panel_size(860, 380);
    let knot_rows: Vec<usize> = run
        .sol
        .times
        .iter()
        .map(|tk| d.t.partition_point(|t| t < tk).min(d.t.len() - 1))
        .collect();
    for (what, sym, unit, rows, limit) in [
        ("joint velocity", "q̇", "rad/s", &d.qd, lim.velocity),
        (
            "joint acceleration",
            "q̈",
            "rad/s²",
            &d.qdd,
            lim.acceleration,
        ),
        ("joint jerk", "q⃛", "rad/s³", &d.jerk, lim.jerk),
    ] {
        let mut p = Panel::new("t [s]", &format!("{sym} [{unit}]")).title(what);
        for i in 0..3 {
            let v = column(rows, i);
            p = p.line(&format!("joint {}", i + 1), &d.t, &v);
        }
        if knots {
            let kt: Vec<f64> = knot_rows.iter().map(|&r| d.t[r]).collect();
            let kr: Vec<[f64; 3]> = knot_rows.iter().map(|&r| rows[r]).collect();
            for i in 0..3 {
                let kv = column(&kr, i);
                let name = if i == 0 { "values at the knots" } else { "" };
                p = p.series(
                    Series::new(name, &kt, &kv, crate::plot::Mark::Scatter)
                        .color((0, 0, 0))
                        .width(2),
                );
            }
        }
        if limit.iter().all(|l| *l == limit[0]) {
            p = p.limit_pm(
                &format!("limit ±{} {unit} (all joints)", limit[0]),
                limit[0],
            );
        } else {
            for (i, l) in limit.iter().enumerate() {
                p = p.limit_pm(&format!("joint {} limit ±{l} {unit}", i + 1), *l);
            }
        }
        fig = fig.panel(p);
    }
    let mut p = Panel::new("t [s]", "a [m/s²]").title("wafer-centre acceleration");
    for (k, a) in ["a_x", "a_y"].iter().enumerate() {
        p = p.line(a, &d.t, &column(&d.wafer_acceleration, k));
    }
    fig.panel(p.limit_pm(
        &format!("limit ±{} m/s² (100 mg)", lim.wafer_acceleration),
        lim.wafer_acceleration,
    ))
}

/// Smallest clearance of the robot's spheres to the corner spheres and walls at every tenth
/// dense sample (mm).
fn clearance_mm(run: &WaferRun) -> (Vec<f64>, Vec<f64>) {
    let chain = wafer_robot();
    let model = wafer_spheres();
    let d = &run.dense;
    let step = (d.t.len() / 400).max(1);
    (0..d.t.len())
        .step_by(step)
        .filter_map(|k| {
            let c = model.clearances(&chain, &d.q[k]).ok()?;
            Some((d.t[k], 1e3 * c.obstacle.min(c.workspace)))
        })
        .unzip()
}

/// The wafer figures of test case `run.result.case`: paths, profiles (and the raw run's when
/// given), clearance; written into `dir`.
pub fn wafer_figures(run: &WaferRun, raw: Option<&WaferRun>, dir: &Path) -> Result<Vec<Drawn>> {
    let case = run.result.case;
    let (initial, path_no, prof_no) = numbers(case);
    let d = &run.dense;
    let mut out = Vec::new();
    let first = d.q[0];
    let last = d.q[d.q.len() - 1];
    if let Some(n) = initial {
        let guess_poses: Vec<[f64; 3]> = (0..POSES)
            .map(|k| {
                let s = k as f64 / (POSES - 1) as f64;
                std::array::from_fn(|i| first[i] + s * (last[i] - first[i]))
            })
            .collect();
        let fig = Figure::new(&format!(
            "Fig. {n} analogue: initial trajectory, wafer robot test case {case}"
        ))
        .caption(&format!(
            "The initial guess of test case {case}: the straight line in joint space from the start to the target pose, with the robot at {POSES} evenly spaced points of it (numbered in order) and the wafer-centre path (dashed). It cuts through the corner spheres (red, with their ε = 5 mm margin dashed): the solver starts infeasible, as in the thesis's Fig. {n}. Our geometry is a stand-in for the thesis's unpublished one."
        ))
        .panel_size(1000, 600)
        .panel(path_panel(&guess_poses, &[("initial guess (wafer centre)", &run.guess, true)]));
        out.push(write_figure(
            dir,
            &format!("fig{}_wafer{case}_initial.svg", n.replace('.', "_")),
            &fig,
        )?);
    }
    let poses: Vec<[f64; 3]> = pose_rows(d.q.len()).iter().map(|&k| d.q[k]).collect();
    let fig = Figure::new(&format!(
        "Fig. {path_no} analogue: optimal trajectory, wafer robot test case {case} (t_f = {:.3} s)",
        run.result.solve.tf
    ))
    .caption(&format!(
        "The verified time-optimal motion of test case {case}: the robot at t = 0, t_f/4, t_f/2, 3t_f/4 and t_f (numbered 1-5), the wafer-centre path beside the initial guess (dashed) and the PVD baseline (straight joint path bent through a via point, S-curve timed). Corner spheres are red, their ε = 5 mm margin and the walls' dashed. As the thesis's Fig. {path_no}, for our stand-in geometry: t_f = {:.3} s against the baseline's {:.3} s.",
        run.result.solve.tf, run.result.baseline_tf
    ))
    .panel_size(1000, 600)
    .panel(path_panel(
        &poses,
        &[
            ("initial guess", &run.guess, true),
            ("PVD baseline", &run.baseline.wafer, false),
            ("optimal (wafer centre)", &d.wafer, false),
        ],
    ));
    out.push(write_figure(
        dir,
        &format!("fig{}_wafer{case}_path.svg", path_no.replace('.', "_")),
        &fig,
    )?);
    let (kn, cp) = (run.sol.times.len(), run.sol.check_points.len());
    let how = if cp > 0 {
        format!("verified between the knots ({cp} check points; 4001 samples shown), so the jerk rides on its limit without crossing it")
    } else {
        "not verified between the knots (no check points): see the raw figure for what overshoots"
            .to_string()
    };
    let fig = profiles(
        run,
        &format!("Fig. {prof_no} analogue: optimized motion profiles, test case {case} ({kn} knots, {cp} check points)"),
        &format!("Joint velocity, acceleration and jerk of the three joints and the wafer-centre acceleration of test case {case}, against the Table 5.1 limits (each limit its own line style). As the thesis's Fig. {prof_no}; ours is {how}."),
        cp == 0,
    );
    out.push(write_figure(
        dir,
        &format!("fig{}_wafer{case}_profiles.svg", prof_no.replace('.', "_")),
        &fig,
    )?);
    if let Some(r) = raw {
        let fig = profiles(
            r,
            &format!("Fig. {prof_no} analogue: raw motion profiles, test case {case}, N+1 = {} knots", r.sol.times.len()),
            &format!("The same profiles for the raw solve (the thesis's setting: {} knots, no check points), with the values at the knots marked: the limits hold at the knots, and the jerk (peak {:.2} x its limit) and wafer acceleration ({:.2} x) overshoot between them. The thesis's Fig. {prof_no} shows its raw profiles only at plotting resolution.", r.sol.times.len(), r.result.peak.joint_jerk_ratio, r.result.peak.wafer_acceleration_ratio),
            true,
        );
        out.push(write_figure(
            dir,
            &format!(
                "fig{}_wafer{case}_profiles_raw.svg",
                prof_no.replace('.', "_")
            ),
            &fig,
        )?);
    }
    let (t, c) = clearance_mm(run);
    let eps_mm = wafer_spheres().epsilon * 1e3;
    let mut p = Panel::new("t [s]", "clearance [mm]")
        .line("verified", &t, &c)
        .limit(&format!("ε = {eps_mm:.0} mm"), eps_mm);
    let mut lo = c.iter().cloned().fold(0.0, f64::min);
    if let Some(r) = raw {
        let (tr, cr) = clearance_mm(r);
        lo = cr.iter().cloned().fold(lo, f64::min);
        p = p.dashed("raw (knots only)", &tr, &cr);
    }
    let tf = run
        .result
        .solve
        .tf
        .max(raw.map_or(0.0, |r| r.result.solve.tf));
    p = p.forbidden(
        "closer than ε",
        Shape::Rect {
            lower: (0.0, lo.min(0.0) - 2.0),
            upper: (tf, eps_mm),
        },
    );
    let fig = Figure::new(&format!(
        "Fig. {path_no} analogue: clearance against time, test case {case}"
    ))
    .caption(&format!("The smallest surface distance of the robot's spheres to the corner spheres and the walls along the motion of test case {case} (400 samples). The constraint keeps it at least ε = 5 mm; the raw solve enforces this at its knots only. The thesis shows no clearance plot: this one supports its Fig. {path_no}."))
    .panel(p);
    out.push(write_figure(
        dir,
        &format!("fig{}_wafer{case}_clearance.svg", path_no.replace('.', "_")),
        &fig,
    )?);
    Ok(out)
}
