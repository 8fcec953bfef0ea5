//! The figures of `thesis control` (Figs. 2.3-2.8, 3.8-3.10, 3.12-3.14 analogues), drawn with
//! [`crate::plot`] from a [`ControlRun`].

use std::path::Path;

use robotics::flexjoint::{FlexPlant, JOINTS};

use crate::control::tcp_motion;
use crate::control_cli::ControlRun;
use crate::error::Result;
use crate::figures::{write_figure, Drawn};
use crate::plot::{Figure, Panel};

/// Draws every figure into `dir`.
pub fn control_figures(run: &ControlRun, dir: &Path) -> Result<Vec<Drawn>> {
    let c2 = &run.chapter2;
    let truth = FlexPlant::reference()?;
    let t = &c2.runs[0].t;
    let mut out = Vec::new();
    // Fig. 2.3: the reference in joint space.
    let qs: Vec<[Vec<f64>; 5]> = t.iter().map(|&t| c2.reference.at(t)).collect();
    let mut p = Panel::new("t [s]", "q_d [rad]");
    for i in 0..JOINTS {
        let y: Vec<f64> = qs.iter().map(|d| d[0][i]).collect();
        p = p.line(&format!("joint {}", i + 1), t, &y);
    }
    out.push(write_figure(dir, "fig2_3_reference.svg", &Figure::new("Fig. 2.3 analogue: reference trajectory of the flexible-joint 6-axis robot")
        .caption(&format!("The joint-space reference of Chapter 2: out and back by 9th-order rest-to-rest polynomials (0.8 s each), peak TCP speed {:.2} m/s. The thesis's reference is a different (unpublished) high-speed motion.", run.report.reference.peak_tcp_speed_mps))
        .panel(p))?);
    // Fig. 2.4: the TCP acceleration.
    let acc: Vec<[f64; 3]> = qs
        .iter()
        .map(|d| tcp_motion(&truth, d).map(|m| m[2]))
        .collect::<Result<_>>()?;
    let mut p = Panel::new("t [s]", "TCP acceleration [m/s²]");
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        let y: Vec<f64> = acc.iter().map(|v| v[a]).collect();
        p = p.line(name, t, &y);
    }
    out.push(write_figure(
        dir,
        "fig2_4_tcp_acceleration.svg",
        &Figure::new(
            "Fig. 2.4 analogue: acceleration of the reference trajectory in Cartesian space",
        )
        .caption(&format!(
            "The TCP acceleration along the reference (peak {:.1} m/s²).",
            run.report.reference.peak_tcp_accel_mps2
        ))
        .panel(p),
    )?);
    // Fig. 2.5: the manifold with centres.
    let z1: Vec<f64> = c2.rbf.projected.iter().map(|z| z[0]).collect();
    let z2: Vec<f64> = c2
        .rbf
        .projected
        .iter()
        .map(|z| z.get(1).copied().unwrap_or(0.0))
        .collect();
    let c1: Vec<f64> = c2.rbf.centres.iter().map(|c| c[0]).collect();
    let cc2: Vec<f64> = c2
        .rbf
        .centres
        .iter()
        .map(|c| c.get(1).copied().unwrap_or(0.0))
        .collect();
    out.push(write_figure(dir, "fig2_5_manifold.svg", &Figure::new("Fig. 2.5 analogue: low-dimensional manifold of the first iteration with the RBF centres")
        .caption(&format!("Iteration 1's augmented states X ∈ R^42 (standardised) projected on their first two principal components ({:.1} % of the variance), and the {} centres placed uniformly by arc length along the projected curve; every width is {:.3} (the largest distance between adjacent centres).", 100.0 * c2.rbf.explained_variance, c2.rbf.centres.len(), c2.rbf.width))
        .panel(Panel::new("principal component 1", "principal component 2").line("iteration 1 data", &z1, &z2).scatter("centres", &c1, &cc2)))?);
    // Figs. 2.6-2.8: the tracking errors.
    for (axis, name) in ["X", "Y", "Z"].iter().enumerate() {
        let e = |r: usize| -> Vec<f64> { c2.runs[r].error_mm.iter().map(|e| e[axis]).collect() };
        let fig = Figure::new(&format!("Fig. 2.{} analogue: Cartesian tracking error in {name} direction", 6 + axis))
            .caption("TCP error of the benchmark (nominal torque feedforward + PID), the neuroadaptive controller's first iteration (nominal backstepping) and its second iteration (online-trained RBF network), all on the true plant.")
            .panel(Panel::new("t [s]", &format!("{name} error [mm]")).line("feedforward + PID", t, &e(0)).line("iteration 1", t, &e(2)).line("iteration 2", t, &e(3)));
        out.push(write_figure(
            dir,
            &format!("fig2_{}_error_{}.svg", 6 + axis, name.to_lowercase()),
            &fig,
        )?);
    }
    // Figs. 3.8-3.9: the identification.
    let id = &run.report.identification;
    let mut p = Panel::new("t after the move [s]", "estimated velocity [rad/s]");
    for f in &id.fits {
        p = p.line(&format!("joint {}", f.joint + 1), &f.t, &f.velocity);
    }
    out.push(write_figure(dir, "fig3_8_joint_velocities.svg", &Figure::new("Fig. 3.8 analogue: estimated joint velocity during the residual vibrations")
        .caption("Velocity by (3.13) from the laser tracker after each joint's identification move (along its coupled mode's shape), at the reference pose.")
        .panel(p))?);
    if let Some(f) = id.fits.first() {
        out.push(write_figure(
            dir,
            "fig3_9_fit.svg",
            &Figure::new("Fig. 3.9 analogue: estimated joint velocity and fitted free vibration")
                .caption(&format!(
                    "Joint {}: the estimated velocity and the fit (3.16), {:.3} Hz, damping {:.3}.",
                    f.joint + 1,
                    f.f_hz,
                    f.zeta
                ))
                .panel(
                    Panel::new("t [s]", "velocity [rad/s]")
                        .line("estimated", &f.t, &f.velocity)
                        .dashed("fitted (3.16)", &f.t, &f.fitted),
                ),
        )?);
    }
    let poses: Vec<f64> = (1..=id.pose_mean_frequencies_hz.len())
        .map(|k| k as f64)
        .collect();
    out.push(write_figure(dir, "fig3_10_frequency_distribution.svg", &Figure::new("Fig. 3.10 analogue: mean identified natural frequency at different poses")
        .caption("The mean over the six joints of the identified frequencies at each identification pose.")
        .panel(Panel::new("pose", "mean frequency [Hz]").scatter("poses", &poses, &id.pose_mean_frequencies_hz)))?);
    // Figs. 3.12-3.14: settling.
    let names = ["unshaped", "conventional SI", "ZTD SI"];
    for (fig_no, axis, label) in [(12, 2, "Z"), (13, 2, "Z"), (14, 1, "Y")] {
        let mut p = Panel::new("t [s]", &format!("TCP {label} [mm]"));
        let r0 = &run.settling[0];
        let cmd: Vec<f64> = r0.command.iter().map(|c| 1e3 * c[axis]).collect();
        p = p.dashed("unshaped command", &r0.t, &cmd);
        for (k, r) in run.settling.iter().enumerate() {
            let y: Vec<f64> = r.tcp.iter().map(|c| 1e3 * c[axis]).collect();
            p = p.line(names[k], &r.t, &y);
        }
        if fig_no == 13 {
            let end = r0.command.last().map_or(0.0, |c| 1e3 * c[axis]);
            p = p.x_range(0.3, 1.5).y_range(end - 25.0, end + 25.0);
        }
        out.push(write_figure(dir, &format!("fig3_{fig_no}_settling_{}.svg", label.to_lowercase()), &Figure::new(&format!("Fig. 3.{fig_no} analogue: TCP {label}, unshaped and shaped"))
            .caption(&format!("The TCP under the industrial joint servo: unshaped, conventional SI (ends t₃ = {:.3} s late) and zero-time-delay SI on the normalised arc length (t_acc = {} s). Overshoot {:.2} / {:.2} / {:.2} mm.", run.report.settling.shaper_times.last().copied().unwrap_or(0.0), run.report.settling.t_acc_s, run.report.settling.unshaped.overshoot_mm, run.report.settling.conventional_si.overshoot_mm, run.report.settling.ztd_si.overshoot_mm))
            .panel(p))?);
    }
    Ok(out)
}
