//! The 6-axis robot's figures (Section 5.4): the initial and optimal payload paths in top and
//! side projections with the obstacle, its ε margin, the floor and numbered robot poses
//! (Figs. 5.15, 5.16), the joint speed, motor torque and torque-rate profiles against
//! Table 5.2 (Figs. 5.17, 5.18), the Table 5.3 grid as a heatmap of t_f (Fig. 5.19) and
//! several start/target pairs (Fig. 5.20).

use std::path::Path;

use ocp_transcribe::OcpSolution;
use robotics::collision::SphereModel;
use robotics::kinematics::link_poses;
use robotics::model::Chain;
use robotics::models::{m16ib20, m16ib20_drives, m16ib20_spheres};
use robotics::sixaxis::{intuitive_guess, Init, SixAxisSettings};

use super::{instants, write_figure, Drawn, POSE_GREY};
use crate::error::Result;
use crate::motion::joint_motion;
use crate::plot::{Figure, Heatmap, Mark, Panel, Series, Shape, PALETTE};
use crate::table53::Table53Cell;

/// Robot poses drawn on a path figure.
const POSES: usize = 5;

/// Index of the payload sphere in [`m16ib20_spheres`]'s robot spheres.
fn payload_index() -> usize {
    static INDEX: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *INDEX.get_or_init(|| {
        let m = m16ib20_spheres();
        m.robot
            .iter()
            .position(|s| s.name == "payload")
            .unwrap_or(m.robot.len() - 1)
    })
}

/// Payload-sphere centre and flange position at joint positions `q` (the robot and its
/// sphere model built once by the caller).
fn tcp(chain: &Chain, m: &SphereModel, q: &[f64]) -> Option<([f64; 3], [f64; 3])> {
    let poses = link_poses(chain, q).ok()?;
    let c = m.centres(&poses)[payload_index()];
    let f = poses.last()?.pos;
    Some(([c.x, c.y, c.z], [f.x, f.y, f.z]))
}

/// The two projections: (axis a, axis b, labels).
const VIEWS: [(usize, usize, &str, &str, &str); 2] = [
    (0, 1, "x [m]", "y [m]", "top view (x-y)"),
    (0, 2, "x [m]", "z [m]", "side view (x-z)"),
];

/// A projection panel with the obstacle, its ε margin, the workspace box (the floor
/// forbidden), the robot at `poses` (numbered) and the `paths`.
fn view(
    (a, b, xl, yl, title): (usize, usize, &str, &str, &str),
    poses: &[Vec<f64>],
    pose_label: &str,
    paths: &[(String, Vec<[f64; 3]>, Mark)],
) -> Panel {
    let m = m16ib20_spheres();
    let chain = m16ib20().ok();
    let mut p = Panel::new(xl, yl).title(title).equal_aspect();
    if let Some(w) = &m.workspace {
        if b == 2 {
            p = p.forbidden(
                &format!("floor (z < {:.2} m)", w.lower[2]),
                Shape::Rect {
                    lower: (-0.6, w.lower[2] - 0.25),
                    upper: (1.8, w.lower[2]),
                },
            );
        }
    }
    for (k, o) in m.obstacles.iter().enumerate() {
        let c = (o.center[a], o.center[b]);
        p = p
            .forbidden(
                if k == 0 { "obstacle sphere" } else { "" },
                Shape::Circle {
                    center: c,
                    radius: o.radius,
                },
            )
            .margin(
                if k == 0 { "obstacle + ε (10 mm)" } else { "" },
                Shape::Circle {
                    center: c,
                    radius: o.radius + m.epsilon,
                },
            );
    }
    for (k, q) in poses.iter().enumerate() {
        let Some(Ok(lp)) = chain.as_ref().map(|c| link_poses(c, q)) else {
            continue;
        };
        let (mut xs, mut ys) = (vec![0.0], vec![0.0]);
        for t in &lp {
            let v = [t.pos.x, t.pos.y, t.pos.z];
            xs.push(v[a]);
            ys.push(v[b]);
        }
        let name = if k == 0 { pose_label } else { "" };
        p = p.series(Series::new(name, &xs, &ys, Mark::Line).color(POSE_GREY));
        let centres = m.centres(&lp);
        for (c, s) in centres.iter().zip(&m.robot) {
            let v = [c.x, c.y, c.z];
            let (cx, cy): (Vec<f64>, Vec<f64>) = (0..=40)
                .map(|j| {
                    let t = std::f64::consts::TAU * j as f64 / 40.0;
                    (v[a] + s.radius * t.cos(), v[b] + s.radius * t.sin())
                })
                .unzip();
            p = p.series(
                Series::new("", &cx, &cy, Mark::Line)
                    .color((175, 175, 175))
                    .width(1),
            );
        }
        let c = centres[payload_index()];
        let v = [c.x, c.y, c.z];
        p = p.note(v[a], v[b] + 0.16, &(k + 1).to_string());
    }
    for (k, (name, path, mark)) in paths.iter().enumerate() {
        let xs: Vec<f64> = path.iter().map(|v| v[a]).collect();
        let ys: Vec<f64> = path.iter().map(|v| v[b]).collect();
        p = p.series(Series::new(name, &xs, &ys, *mark).color(PALETTE[k % PALETTE.len()]));
    }
    p
}

/// A two-panel path figure.
fn path_figure(
    title: &str,
    caption: &str,
    poses: &[Vec<f64>],
    paths: &[(String, Vec<[f64; 3]>, Mark)],
) -> Figure {
    let mut fig = Figure::new(title)
        .caption(caption)
        .columns(2)
        .panel_size(880, 560);
    for v in VIEWS {
        fig = fig.panel(view(
            v,
            poses,
            "robot (poses numbered in time order)",
            paths,
        ));
    }
    fig
}

/// Payload-centre and flange paths.
type TcpPaths = (Vec<[f64; 3]>, Vec<[f64; 3]>);

/// Payload and flange paths of a joint motion `q(t)` at `n + 1` instants over `[0, tf]`.
fn tcp_paths(q: &dyn Fn(f64) -> Vec<f64>, tf: f64, n: usize) -> Result<TcpPaths> {
    let chain = m16ib20()?;
    let m = m16ib20_spheres();
    Ok(instants(tf, n + 1)
        .into_iter()
        .filter_map(|t| tcp(&chain, &m, &q(t)))
        .unzip())
}

/// Fig. 5.15 analogue: the intuitive initial guess of `s` (or the naive line).
pub fn initial_figure(s: &SixAxisSettings, dir: &Path) -> Result<Drawn> {
    let drives = m16ib20_drives()?;
    let vmax = drives.velocity_limits();
    let mid = match s.init {
        Init::Intuitive(m) => m,
        Init::Naive => std::array::from_fn(|i| 0.5 * (s.q0[i] + s.qf[i])),
    };
    let (tf, joints) = intuitive_guess(&s.q0, &s.qf, &mid, &vmax, 200);
    let q_at = |k: usize| -> Vec<f64> { (0..6).map(|i| joints[i][k].1[0]).collect() };
    let n = joints[0].len() - 1;
    let poses: Vec<Vec<f64>> = (0..POSES).map(|k| q_at(n * k / (POSES - 1))).collect();
    let (chain, m) = (m16ib20()?, m16ib20_spheres());
    let (payload, flange): (Vec<_>, Vec<_>) =
        (0..=n).filter_map(|k| tcp(&chain, &m, &q_at(k))).unzip();
    let fig = path_figure(
        "Fig. 5.15 analogue: initial trajectory, 6-axis robot",
        &format!("The intuitive initial guess (the thesis's): a smooth rest-to-rest motion from the start through the raised middle pose (0, 0, -20, 0, -70, 0)° to the target, {tf:.2} s long (its peak joint speed at the limit). Top and side views of the payload-sphere centre and the flange, with the robot's spheres at five instants (numbered), the obstacle sphere (red) with its ε = 10 mm margin (dashed) and the floor. The thesis draws the robot in 3D."),
        &poses,
        &[
            ("payload centre".into(), payload, Mark::Line),
            ("flange".into(), flange, Mark::Dashed),
        ],
    );
    write_figure(dir, "fig5_15_sixaxis_initial.svg", &fig)
}

/// Joint speed, motor torque and torque rate of `sol` in % of the enforced limits, sampled
/// at `n + 1` instants: `(t, [speed, torque, rate][joint])`.
type Profiles = (Vec<f64>, [Vec<Vec<f64>>; 3]);

fn profiles(s: &SixAxisSettings, sol: &OcpSolution, n: usize) -> Result<Profiles> {
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
    let motion = joint_motion::<6>(sol, None)?;
    let scale = 1.0 - s.margin;
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let ts = instants(sol.tf, n + 1);
    let mut out: [Vec<Vec<f64>>; 3] = std::array::from_fn(|_| vec![Vec::new(); 6]);
    for &t in &ts {
        let [q, qd, qdd, j] = motion(t);
        let tm = drives.scaled_motor_torque(&chain, &q, &qd, &qdd)?;
        let tr = drives.scaled_torque_rate(&chain, &q, &qd, &qdd, &j)?;
        for i in 0..6 {
            out[0][i].push(100.0 * qd[i] / (vmax[i] * scale));
            out[1][i].push(100.0 * tm[i] / (tmax[i] * s.torque_fraction * scale));
            out[2][i].push(100.0 * tr[i] / (rmax[i] * s.torque_fraction * scale));
        }
    }
    Ok((ts, out))
}

/// The optimal path and the profiles of one 6-axis solve; `numbers` are the thesis's path
/// and profile figures (`None` for no path figure), `tag` the file-name stem.
pub fn solution_figures(
    s: &SixAxisSettings,
    sol: &OcpSolution,
    numbers: (Option<&str>, &str),
    tag: &str,
    dir: &Path,
) -> Result<Vec<Drawn>> {
    let motion = joint_motion::<6>(sol, None)?;
    let q = |t: f64| motion(t)[0].to_vec();
    let kn = sol.times.len();
    let cp = sol.check_points.len();
    let mut out = Vec::new();
    if let Some(no) = numbers.0 {
        let poses: Vec<Vec<f64>> = instants(sol.tf, POSES).into_iter().map(q).collect();
        let (payload, flange) = tcp_paths(&q, sol.tf, 300)?;
        let fig = path_figure(
            &format!("Fig. {no} analogue: planned optimal trajectory, 6-axis robot, N+1 = {kn}, μ = {}", s.mu),
            &format!("The verified time-optimal motion at N+1 = {kn} knots ({cp} check points), t_f = {:.3} s: top and side views of the payload-sphere centre (the sphere that passes the obstacle) and the flange, with the robot's spheres at t = 0, t_f/4, ..., t_f (numbered), the obstacle sphere with its ε = 10 mm margin and the floor. As the thesis's Fig. {no}, in projections instead of 3D, for our estimated model.", sol.tf),
            &poses,
            &[
                ("payload centre".into(), payload, Mark::Line),
                ("flange".into(), flange, Mark::Dashed),
            ],
        );
        out.push(write_figure(
            dir,
            &format!("fig{}_{tag}_path.svg", no.replace('.', "_")),
            &fig,
        )?);
    }
    let no = numbers.1;
    let (ts, pr) = profiles(s, sol, 400)?;
    let mut fig = Figure::new(&format!(
        "Fig. {no} analogue: optimal motion profiles, 6-axis robot, N+1 = {kn}, μ = {}",
        s.mu
    ))
    .caption(&format!("Joint speed, motor torque and motor torque rate of the six joints at N+1 = {kn} ({cp} check points), t_f = {:.3} s, each in % of its own Table 5.2 limit (torque and torque rate at {:.0} %, as in the thesis), so one ±100 % line stands for every joint's limit. The thesis's Fig. {no} plots the same three quantities; it has no torque-rate panel of its own measured drives.", sol.tf, 100.0 * s.torque_fraction))
    .columns(1)
    .panel_size(1000, 300);
    for (k, (what, label)) in [
        ("joint speed", "q̇ / q̇_max [%]"),
        ("motor torque", "τ / τ_max [%]"),
        ("motor torque rate", "τ̇ / τ̇_max [%]"),
    ]
    .iter()
    .enumerate()
    {
        let mut p = Panel::new("t [s]", label).title(what);
        for (i, v) in pr[k].iter().enumerate() {
            p = p.line(&format!("joint {}", i + 1), &ts, v);
        }
        let limit = if k == 0 {
            "Table 5.2 limit ±100 %"
        } else {
            "80 % of Table 5.2 = ±100 %"
        };
        p = p.limit_pm(limit, 100.0);
        fig = fig.panel(p);
    }
    out.push(write_figure(
        dir,
        &format!("fig{}_{tag}_profiles.svg", no.replace('.', "_")),
        &fig,
    )?);
    Ok(out)
}

/// Fig. 5.19 analogue: t_f over the Table 5.3 grid (raw and verified, one init) as
/// heatmaps; a failed or unverified cell is grey.
pub fn table53_figure(
    cells: &[Table53Cell],
    init: &str,
    source: &str,
    dir: &Path,
) -> Result<Drawn> {
    let mut knots: Vec<usize> = cells.iter().map(|c| c.knots).collect();
    knots.sort_unstable();
    knots.dedup();
    let mut mus: Vec<f64> = cells.iter().map(|c| c.mu).collect();
    mus.sort_by(f64::total_cmp);
    mus.dedup();
    let grid = |f: &dyn Fn(&Table53Cell) -> f64| -> Vec<Vec<f64>> {
        mus.iter()
            .map(|mu| {
                knots
                    .iter()
                    .map(|k| {
                        cells
                            .iter()
                            .find(|c| c.knots == *k && c.mu == *mu && c.init == init)
                            .map_or(f64::NAN, f)
                    })
                    .collect()
            })
            .collect()
    };
    let solved = |s: &str| s == "Solved" || s == "SolvedToAcceptableLevel";
    let raw = grid(&|c| if solved(&c.status) { c.tf } else { f64::NAN });
    let ver = grid(&|c| {
        if solved(&c.verified_status) && c.verified_passes_dense {
            c.verified_tf
        } else {
            f64::NAN
        }
    });
    let xn: Vec<String> = knots.iter().map(|k| k.to_string()).collect();
    let yn: Vec<String> = mus.iter().map(|m| format!("{m}")).collect();
    let xs: Vec<f64> = (0..knots.len()).map(|i| i as f64).collect();
    let ys: Vec<f64> = (0..mus.len()).map(|i| i as f64).collect();
    let mut fig = Figure::new(&format!("Fig. 5.19 analogue: t_f over the Table 5.3 grid, {init} initialisation"))
        .caption(&format!("The 6-axis robot's optimal t_f for each N+1 (columns) and jerk weight μ (rows), {init} initialisation: left the raw solves (knots only), right the verified ones (check points until the dense check passes; grey: not solved or not passing). From {source}. The thesis's Fig. 5.19 draws the trajectories of a few of these settings and Table 5.3 lists the times; the heatmap shows the whole grid: t_f grows with μ, and the verified t_f of μ = 0 settles only from N+1 ≈ 14 on."))
        .columns(1)
        .panel_size(900, 300);
    for (title, z) in [("raw (knots only)", raw), ("verified", ver)] {
        fig = fig.panel(
            Panel::new("N + 1 [knots]", "μ [-]")
                .title(title)
                .x_categories(&xn)
                .y_categories(&yn)
                .heatmap(Heatmap {
                    xs: xs.clone(),
                    ys: ys.clone(),
                    z,
                    label: "t_f [s]".into(),
                    annotate: true,
                }),
        );
    }
    write_figure(dir, "fig5_19_table53_tf.svg", &fig)
}

/// Fig. 5.20 analogue: the payload paths of several start/target pairs, each with its start
/// and end pose.
pub fn poses_figure(runs: &[(String, OcpSolution)], dir: &Path) -> Result<Drawn> {
    let mut paths = Vec::new();
    let mut poses = Vec::new();
    let mut summary = Vec::new();
    for (name, sol) in runs {
        let motion = joint_motion::<6>(sol, None)?;
        let q = |t: f64| motion(t)[0].to_vec();
        let (payload, _) = tcp_paths(&q, sol.tf, 200)?;
        paths.push((format!("{name} ({:.3} s)", sol.tf), payload, Mark::Line));
        poses.push(q(0.0));
        summary.push(format!("{name}: t_f = {:.3} s", sol.tf));
    }
    let mut fig = Figure::new("Fig. 5.20 analogue: optimal trajectories for several start and target poses, N+1 = 12, μ = 0.3")
        .caption(&format!("Payload-sphere paths of {} start/target pairs solved verified at N+1 = 12, μ = 0.3 ({}), in top and side views with the obstacle, its ε margin and the floor; the robot is drawn at each pair's start (numbered in the legend's order). The thesis's Fig. 5.20 shows its own pairs in 3D; ours are chosen clear of the obstacle and inside Table 5.2's limits.", runs.len(), summary.join("; ")))
        .columns(2)
        .panel_size(880, 560);
    for v in VIEWS {
        fig = fig.panel(view(
            v,
            &poses,
            "robot at each start (numbered as the legend)",
            &paths,
        ));
    }
    write_figure(dir, "fig5_20_sixaxis_poses.svg", &fig)
}
