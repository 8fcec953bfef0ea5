//! The figures of `thesis control` (Figs. 2.3-2.8, 3.8-3.10, 3.12-3.14 analogues), drawn with
//! [`crate::plot`] from a [`ControlRun`].

use std::path::Path;

use robotics::flexjoint::{FlexPlant, JOINTS};

use crate::control::tcp_motion;
use crate::control_cli::ControlRun;
use crate::control_settle::T_MOTION;
use crate::error::Result;
use crate::figures::{write_figure, Drawn};
use crate::plot::{Figure, Limit, Panel};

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
    out.push(write_figure(
        dir,
        "fig2_5_manifold.svg",
        &Figure::new("Fig. 2.5 analogue: manifold of iteration 1 with the RBF centres")
            .caption(&format!(
                "Iteration 1's augmented states X ∈ R^{} (each coordinate standardised, so the \
                 axes are dimensionless) projected on their first two principal components \
                 ({:.1} % of the variance), and the {} centres placed uniformly by arc length \
                 along the projected curve; every width is {:.3} (the largest distance between \
                 adjacent centres). The thesis draws the manifold of its experiment's data; ours \
                 is of the simulated first iteration (nominal backstepping on the true plant).",
                c2.rbf.mean.len(),
                100.0 * c2.rbf.explained_variance,
                c2.rbf.centres.len(),
                c2.rbf.width
            ))
            .panel(
                Panel::new(
                    "principal component 1 of standardised X [-]",
                    "principal component 2 of standardised X [-]",
                )
                .line("iteration 1 data", &z1, &z2)
                .scatter("RBF centres", &c1, &cc2),
            ),
    )?);
    // Figs. 2.6-2.8: the tracking errors.
    // The runs in the JSON's order: benchmark, exact, nominal (iteration 1), iteration 2.
    let (bench, first, second) = (0, 2, 3);
    for (axis, name) in ["X", "Y", "Z"].iter().enumerate() {
        let e = |r: usize| -> Vec<f64> { c2.runs[r].error_mm.iter().map(|e| e[axis]).collect() };
        let peak = |r: usize| e(r).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let fig = Figure::new(&format!(
            "Fig. 2.{} analogue: Cartesian tracking error in {name} direction",
            6 + axis
        ))
        .caption(&format!(
            "Simulated TCP error in {name} (measured - desired) of the benchmark (nominal \
             torque feedforward + PID), the neuroadaptive controller's first iteration (nominal \
             backstepping) and its second iteration (online-trained RBF network), all on the \
             true plant; largest |error| {:.3} / {:.3} / {:.4} mm. The thesis measured these \
             on the real robot along its own reference; ours are simulations of the \
             flexible-joint model with a nominal model that differs from the plant.",
            peak(bench),
            peak(first),
            peak(second)
        ))
        .panel(
            Panel::new("t [s]", &format!("{name} error [mm]"))
                .line("feedforward + PID", t, &e(bench))
                .line("iteration 1", t, &e(first))
                .line("iteration 2", t, &e(second)),
        );
        out.push(write_figure(
            dir,
            &format!("fig2_{}_error_{}.svg", 6 + axis, name.to_lowercase()),
            &fig,
        )?);
    }
    out.extend(chapter3_figures(run, dir)?);
    Ok(out)
}

/// The Chapter 3 figures: identification (Figs. 3.8-3.10) and settling (Figs. 3.12-3.14).
fn chapter3_figures(run: &ControlRun, dir: &Path) -> Result<Vec<Drawn>> {
    let mut out = Vec::new();
    let id = &run.report.identification;
    if let Some(f) = id.fits.first() {
        let mut p = Panel::new("t after the move [s]", "estimated joint velocity [rad/s]");
        for j in 0..JOINTS {
            let v: Vec<f64> = f.joint_velocities.iter().map(|v| v[j]).collect();
            p = p.line(&format!("joint {}", j + 1), &f.t, &v);
        }
        out.push(write_figure(
            dir,
            "fig3_8_joint_velocities.svg",
            &Figure::new(
                "Fig. 3.8 analogue: estimated joint velocity during one of the residual vibrations",
            )
            .caption(&format!(
                "Every joint's velocity by (3.13) from the simulated laser tracker's TCP \
                 positions (angular velocity taken as zero) after the identification move \
                 along joint {}'s coupled mode, at the reference pose. The thesis moved one \
                 joint at a time on the real robot; here each move follows a coupled mode's \
                 shape, and the fit uses the modal velocity (Fig. 3.9 analogue).",
                f.joint + 1
            ))
            .panel(p),
        )?);
    }
    if let Some(f) = id.fits.first() {
        out.push(write_figure(
            dir,
            "fig3_9_fit.svg",
            &Figure::new("Fig. 3.9 analogue: estimated joint velocity and fitted free vibration")
                .caption(&format!(
                    "Joint {}'s coupled mode: its modal velocity (the joint velocities by \
                     (3.13) projected on the mode shape with the mass matrix, on the largest \
                     joint's scale) and the least-squares fit of (3.16) started from the DFT \
                     peak: {:.3} Hz, damping {:.3}; the plant's coupled mode: {:.3} Hz, \
                     damping {:.3}. The thesis fits one joint's velocity.",
                    f.joint + 1,
                    f.f_hz,
                    f.zeta,
                    id.plant_frequencies_hz.first().copied().unwrap_or(f64::NAN),
                    id.plant_damping_ratios.first().copied().unwrap_or(f64::NAN)
                ))
                .panel(
                    Panel::new("t after the move [s]", "modal velocity [rad/s]")
                        .line("estimated by (3.13), modal filter", &f.t, &f.velocity)
                        .dashed("fitted (3.16)", &f.t, &f.fitted),
                ),
        )?);
    }
    let poses: Vec<f64> = (1..=id.pose_mean_frequencies_hz.len())
        .map(|k| k as f64)
        .collect();
    out.push(write_figure(
        dir,
        "fig3_10_frequency_distribution.svg",
        &Figure::new("Fig. 3.10 analogue: mean identified natural frequency at different poses")
            .caption(&format!(
                "The mean over the six joints of the identified frequencies at each of {} \
                 identification poses: {}. The thesis repeated the estimation at more \
                 positions of the real robot.",
                poses.len(),
                id.pose_mean_frequencies_hz
                    .iter()
                    .map(|f| format!("{f:.2} Hz"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
            .panel(
                Panel::new("identification pose [no.]", "mean frequency [Hz]")
                    .scatter("mean over the joints", &poses, &id.pose_mean_frequencies_hz)
                    .x_range(0.5, poses.len() as f64 + 0.5),
            ),
    )?);
    out.extend(settling_figures(run, dir)?);
    Ok(out)
}

/// Figs. 3.12-3.14: the settling study.
fn settling_figures(run: &ControlRun, dir: &Path) -> Result<Vec<Drawn>> {
    let names = ["unshaped", "conventional SI", "ZTD SI"];
    let st = &run.report.settling;
    let t3 = st.shaper_times.last().copied().unwrap_or(0.0);
    let measures = format!(
        "Overshoot past the target along the line after the command ends (over the whole run): \
         unshaped {:.2} ({:.2}) mm, conventional SI {:.2} ({:.2}) mm, ZTD SI {:.2} ({:.2}) mm; \
         the conventional command ends t₃ = {:.3} s late, the ZTD command {:.3} s early.",
        st.unshaped.overshoot_mm,
        st.unshaped.peak_excursion_mm,
        st.conventional_si.overshoot_mm,
        st.conventional_si.peak_excursion_mm,
        st.ztd_si.overshoot_mm,
        st.ztd_si.peak_excursion_mm,
        t3,
        -st.ztd_si.delay_s
    );
    let differs = format!(
        "Simulated: the flexible-joint model under a stiff industrial-style joint servo, a \
         straight 0.29 m TCP line along (0.2, 0.05, -0.2) m in 0.5 s (mostly radial and down: \
         a line along Y turns the base, whose 3.2 Hz mode lies below the shaper's 3.6-5.4 Hz \
         band), SI shaper of Section 3.4 (4.5 Hz, damping 0.05) on \
         the normalised arc length, t_acc = {} s; the thesis shows measurements of the real \
         robot's motion.",
        st.t_acc_s
    );
    let mm =
        |v: &[[f64; 3]], axis: usize| -> Vec<f64> { v.iter().map(|c| 1e3 * c[axis]).collect() };
    let mut out = Vec::new();
    // Fig. 3.12: commands and motions, Z.
    let mut cmds = Panel::new("t [s]", "commanded TCP Z [mm]").title("motion commands");
    let mut meas = Panel::new("t [s]", "measured TCP Z [mm]").title("motions");
    for (k, r) in run.settling.iter().enumerate() {
        cmds = cmds.line(names[k], &r.t, &mm(&r.command, 2));
        meas = meas.line(names[k], &r.t, &mm(&r.tcp, 2));
    }
    out.push(write_figure(
        dir,
        "fig3_12_commands_and_motions.svg",
        &Figure::new("Fig. 3.12 analogue: motion command, unshaped motion and shaped motion (Z)")
            .caption(&format!(
                "Left: the TCP Z of the three joint commands (unshaped, conventional SI, ZTD SI); \
             right: the resulting TCP Z. {measures} {differs}"
            ))
            .columns(2)
            .panel(cmds)
            .panel(meas),
    )?);
    // Figs. 3.13-3.14: the end of the motion, Z and Y.
    for (fig_no, axis, label) in [(13, 2, "Z"), (14, 1, "Y")] {
        let r0 = &run.settling[0];
        let end = r0.command.last().map_or(0.0, |c| 1e3 * c[axis]);
        // The zoom: every run's largest distance from the target after 0.45 s, plus 20 %.
        let half = 1.2
            * run
                .settling
                .iter()
                .flat_map(|r| r.t.iter().zip(&r.tcp))
                .filter(|(t, _)| **t >= 0.45 && **t <= 1.6)
                .fold(2.0f64, |m, (_, p)| m.max((1e3 * p[axis] - end).abs()));
        let ends = [&st.unshaped, &st.conventional_si, &st.ztd_si].map(|m| T_MOTION + m.delay_s);
        let residual: Vec<f64> = run
            .settling
            .iter()
            .zip(ends)
            .map(|(r, e)| {
                r.t.iter()
                    .zip(&r.tcp)
                    .filter(|(t, _)| **t >= e)
                    .fold(0.0f64, |m, (_, p)| m.max((1e3 * p[axis] - end).abs()))
            })
            .collect();
        let mut p = Panel::new("t [s]", &format!("TCP {label} [mm]")).dashed(
            "unshaped command",
            &r0.t,
            &mm(&r0.command, axis),
        );
        p.limits.push(Limit {
            name: "target ± 1 mm (settled)".into(),
            values: vec![end + 1.0, end - 1.0],
            vertical: false,
        });
        for (k, r) in run.settling.iter().enumerate() {
            p = p.line(names[k], &r.t, &mm(&r.tcp, axis));
        }
        p = p.x_range(0.2, 1.6).y_range(end - half, end + half);
        out.push(write_figure(
            dir,
            &format!("fig3_{fig_no}_settling_{}.svg", label.to_lowercase()),
            &Figure::new(&format!(
                "Fig. 3.{fig_no} analogue: effect of the ZTD shaping in {label} direction"
            ))
            .caption(&format!(
                "The end of the motion in {label}: the TCP of the three commands against the \
                 unshaped command. Largest |TCP {label} - target| after each command ends: \
                 unshaped {:.2} mm, conventional SI {:.2} mm, ZTD SI {:.2} mm{}. {measures} \
                 {differs}",
                residual[0],
                residual[1],
                residual[2],
                if residual[2] > residual[0] {
                    format!(
                        " (in {label} the ZTD command rings more than the unshaped one: its \
                         compressed motion excites the base mode outside the shaper's band \
                         harder; the thesis shows a reduction in {label})"
                    )
                } else {
                    String::new()
                }
            ))
            .panel(p),
        )?);
    }
    Ok(out)
}
