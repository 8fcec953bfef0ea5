//! `thesis control [--json OUT] [--plot DIR]`: Chapters 2 and 3 on the flexible-joint robot,
//! the JSON report and its summary lines ([`crate::control`], [`crate::control_settle`]).

use std::fmt::Write as _;
use std::path::Path;

use robotics::flexjoint::{FlexPlant, REFERENCE_POSE};
use serde::Serialize;

use crate::control::{
    run_chapter2, tcp_motion, Chapter2, ControllerReport, NeuroSettings, PidTuning,
};
use crate::control_settle::{
    run_identification, run_settling, Identification, Settling, SettlingRun,
};
use crate::doc::Block;
use crate::error::Result;

/// The nominal model's differences from the plant (Section 2.5).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NominalModel {
    /// Payload mass of the nominal model (kg; the plant's: 10).
    pub payload_kg: f64,
    /// Its centre of gravity along link 6's x (m; the plant's: 0.10).
    pub payload_com_x_m: f64,
    /// Nominal / true stiffness.
    pub stiffness_factor: f64,
    /// Nominal / true damping.
    pub damping_factor: f64,
    /// Whether the nominal model has friction and transmission error (it does not).
    pub friction_modelled: bool,
}

/// The plant's modal values.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlantReport {
    /// The joint modes (single-joint, locked motor) at the reference pose (Hz).
    pub joint_frequencies_hz: Vec<f64>,
    /// Their damping ratios.
    pub damping_ratios: Vec<f64>,
    /// The coupled locked-motor modes, by joint assignment (Hz).
    pub coupled_frequencies_hz: Vec<f64>,
    /// Their modal damping ratios.
    pub coupled_damping_ratios: Vec<f64>,
    /// The reference pose (rad).
    pub reference_pose: Vec<f64>,
    /// K (N m/rad).
    pub stiffness: Vec<f64>,
    /// D (N m s/rad).
    pub damping: Vec<f64>,
    /// The nominal model.
    pub nominal: NominalModel,
}

/// The Chapter 2 reference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReferenceReport {
    /// Duration (s).
    pub duration_s: f64,
    /// Peak TCP speed (m/s).
    pub peak_tcp_speed_mps: f64,
    /// Peak TCP acceleration (m/s²).
    pub peak_tcp_accel_mps2: f64,
}

/// The RBF network.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RbfReport {
    /// Neurons U.
    pub neurons: usize,
    /// Dimension of X.
    pub input_dim: usize,
    /// PCA components k.
    pub pca_components: usize,
    /// Share of the variance of X they explain.
    pub explained_variance: f64,
    /// Largest Frobenius norms of `W_1` and `W_2` during iteration 2.
    pub max_weight_norms: [f64; 2],
    /// The adaptation settings.
    pub settings: NeuroSettings,
}

/// `thesis control`'s JSON.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControlReport {
    /// The plant.
    pub plant: PlantReport,
    /// The reference.
    pub reference: ReferenceReport,
    /// The four controllers.
    pub controllers: Vec<ControllerReport>,
    /// The benchmark's tuning.
    pub pid: PidTuning,
    /// The network.
    pub rbf: RbfReport,
    /// Section 3.4's identification.
    pub identification: Identification,
    /// Figs. 3.12-3.14's settling study.
    pub settling: Settling,
}

/// Everything a plot needs besides the report.
pub struct ControlRun {
    /// The report.
    pub report: ControlReport,
    /// Chapter 2's runs.
    pub chapter2: Chapter2,
    /// The settling runs: unshaped, conventional SI, ZTD SI.
    pub settling: Vec<SettlingRun>,
}

/// Runs Chapters 2 and 3 on the flexible-joint robot.
pub fn run_control() -> Result<ControlRun> {
    let truth = FlexPlant::reference()?;
    let nominal = FlexPlant::nominal(&truth)?;
    let ns = NeuroSettings::default();
    let c2 = run_chapter2(&truth, &nominal, &ns)?;
    let (jf, jz) = truth.joint_modes(&REFERENCE_POSE)?;
    let (cf, cz) = truth.coupled_modes(&REFERENCE_POSE)?;
    let (mut vmax, mut amax) = (0.0f64, 0.0f64);
    let steps = (c2.reference.duration / 1e-3).round() as usize;
    for k in 0..=steps {
        let m = tcp_motion(&truth, &c2.reference.at(k as f64 * 1e-3))?;
        let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        vmax = vmax.max(n(m[1]));
        amax = amax.max(n(m[2]));
    }
    let identification = run_identification(&truth)?;
    let (settling, runs) = run_settling(&truth)?;
    let report = ControlReport {
        plant: PlantReport {
            joint_frequencies_hz: jf,
            damping_ratios: jz,
            coupled_frequencies_hz: cf,
            coupled_damping_ratios: cz,
            reference_pose: REFERENCE_POSE.to_vec(),
            stiffness: truth.stiffness.clone(),
            damping: truth.damping.clone(),
            nominal: NominalModel {
                payload_kg: 7.0,
                payload_com_x_m: 0.06,
                stiffness_factor: 0.8,
                damping_factor: 0.7,
                friction_modelled: false,
            },
        },
        reference: ReferenceReport {
            duration_s: c2.reference.duration,
            peak_tcp_speed_mps: vmax,
            peak_tcp_accel_mps2: amax,
        },
        controllers: c2.runs.iter().map(|r| r.report.clone()).collect(),
        pid: c2.pid,
        rbf: RbfReport {
            neurons: c2.rbf.centres.len(),
            input_dim: c2.rbf.mean.len(),
            pca_components: c2.rbf.basis.len(),
            explained_variance: c2.rbf.explained_variance,
            max_weight_norms: c2.weight_norms,
            settings: ns,
        },
        identification,
        settling,
    };
    Ok(ControlRun {
        report,
        chapter2: c2,
        settling: runs,
    })
}

/// The summary lines `thesis control` prints.
pub fn control_text(r: &ControlReport) -> String {
    let mut s = String::new();
    let f2 = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "plant joint modes (Hz): {}; damping: {}",
        f2(&r.plant.joint_frequencies_hz),
        f2(&r.plant.damping_ratios)
    );
    let _ = writeln!(
        s,
        "reference: {:.2} s, peak TCP speed {:.2} m/s, acceleration {:.1} m/s²",
        r.reference.duration_s, r.reference.peak_tcp_speed_mps, r.reference.peak_tcp_accel_mps2
    );
    for c in &r.controllers {
        let _ = writeln!(
            s,
            "{:<21} max |e| {:9.4} mm (x {:.4}, y {:.4}, z {:.4}), rms x {:.4} y {:.4} z {:.4} mm, peak torque ratio {:.3}",
            c.name, c.max_error_norm_mm, c.max_error_mm.x, c.max_error_mm.y, c.max_error_mm.z,
            c.rms_error_mm.x, c.rms_error_mm.y, c.rms_error_mm.z, c.peak_motor_torque_ratio
        );
    }
    let _ = writeln!(
        s,
        "RBF: {} neurons on X in R^{}, {} PCA components explain {:.3}; max |W1|_F {:.3}, |W2|_F {:.3}",
        r.rbf.neurons, r.rbf.input_dim, r.rbf.pca_components, r.rbf.explained_variance,
        r.rbf.max_weight_norms[0], r.rbf.max_weight_norms[1]
    );
    let id = &r.identification;
    let _ = writeln!(
        s,
        "identification of the coupled modes (Hz): {}; damping: {}; plant coupled modes: {} Hz, damping {}",
        f2(&id.frequencies_hz),
        f2(&id.damping_ratios),
        f2(&id.plant_frequencies_hz),
        f2(&id.plant_damping_ratios)
    );
    let st = &r.settling;
    for (name, m) in [
        ("unshaped", &st.unshaped),
        ("ztd_si", &st.ztd_si),
        ("conventional_si", &st.conventional_si),
    ] {
        let _ = writeln!(
            s,
            "settling {name:<16} overshoot {:.3} mm (whole run {:.3} mm), delay {:+.4} s, settled (1 mm) at {:.3} s",
            m.overshoot_mm, m.peak_excursion_mm, m.delay_s, m.settling_time_s
        );
    }
    let _ = writeln!(s, "ZTD path deviation {:.2e} mm", st.path_deviation_mm);
    s
}

/// Draws the Figs. 2.3-2.8, 3.8-3.10 and 3.12-3.14 analogues into `dir`
/// ([`crate::control_figures`]), returning the file names.
pub fn control_plots(run: &ControlRun, dir: &Path) -> Result<Vec<String>> {
    Ok(crate::figures::names(
        &crate::control_figures::control_figures(run, dir)?,
    ))
}

/// The `thesis all` report's blocks for Chapters 2-3 on the flexible-joint robot: runs the
/// study, writes `control.json` and the figures, returns the report blocks.
pub fn control_blocks(out: &Path) -> Result<Vec<Block>> {
    let run = run_control()?;
    let r = &run.report;
    print!("{}", control_text(r));
    crate::files::write_json(&out.join("control.json"), r)?;
    let drawn = crate::control_figures::control_figures(&run, out)?;
    let f2 = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    let mut b = vec![
        Block::Heading {
            level: 2,
            text: "Chapters 2 and 3 on the flexible-joint robot: neuroadaptive tracking, identification, smooth settling".into(),
            id: "chapter-2".into(),
        },
        Block::Para(format!(
            "The M-16iB/20-class robot with flexible joints (2.1a)-(2.1b), `robotics::flexjoint`: K, D set so that each joint's locked-motor mode at the reference pose (the other joints held) has Table 3.1's values: plant {} Hz, damping {}. With every joint flexible the coupled modes are {} Hz. Nominal model: payload 7 kg at 0.06 m instead of 10 kg at 0.10 m, stiffness ×0.8, damping ×0.7, no friction or transmission error. Simulated at 1 kHz with a zero-order hold (RK4, 4 steps per sample). Reference: {:.1} s, peak TCP speed {:.2} m/s, acceleration {:.1} m/s². Benchmark PID bandwidth {:.1} rad/s (the best of a grid on the nominal plant). RBF: {} neurons on X ∈ R^{}, {} PCA components ({:.1} % of the variance), largest weight norms |W1| = {:.2}, |W2| = {:.2}.",
            f2(&r.plant.joint_frequencies_hz),
            f2(&r.plant.damping_ratios),
            f2(&r.plant.coupled_frequencies_hz),
            r.reference.duration_s, r.reference.peak_tcp_speed_mps, r.reference.peak_tcp_accel_mps2,
            r.pid.omega, r.rbf.neurons, r.rbf.input_dim, r.rbf.pca_components,
            100.0 * r.rbf.explained_variance, r.rbf.max_weight_norms[0], r.rbf.max_weight_norms[1]
        )),
        Block::Table {
            head: ["controller", "max |e| (mm)", "max x / y / z (mm)", "rms x / y / z (mm)", "peak torque ratio"].iter().map(|s| s.to_string()).collect(),
            rows: r.controllers.iter().map(|c| vec![
                c.name.clone(),
                format!("{:.4}", c.max_error_norm_mm),
                format!("{:.4} / {:.4} / {:.4}", c.max_error_mm.x, c.max_error_mm.y, c.max_error_mm.z),
                format!("{:.4} / {:.4} / {:.4}", c.rms_error_mm.x, c.rms_error_mm.y, c.rms_error_mm.z),
                format!("{:.3}", c.peak_motor_torque_ratio),
            ]).collect(),
        },
    ];
    let id = &r.identification;
    b.push(Block::Para(format!(
        "Identification (Section 3.4, from the laser tracker by (3.13), FFT then least squares) of each joint's coupled mode, excited along its shape and fitted on its modal velocity (the velocities projected on the shape with the mass matrix): {} Hz, damping {}; the plant's coupled modes: {} Hz, damping {}; mean over the joints at three poses: {} Hz.",
        f2(&id.frequencies_hz), f2(&id.damping_ratios), f2(&id.plant_frequencies_hz), f2(&id.plant_damping_ratios), f2(&id.pose_mean_frequencies_hz)
    )));
    let st = &r.settling;
    b.push(Block::Table {
        head: [
            "settling",
            "overshoot (mm)",
            "peak excursion (mm)",
            "delay (s)",
            "settled within 1 mm (s)",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        rows: [
            ("unshaped", &st.unshaped),
            ("ZTD SI", &st.ztd_si),
            ("conventional SI", &st.conventional_si),
        ]
        .iter()
        .map(|(n, m)| {
            vec![
                n.to_string(),
                format!("{:.3}", m.overshoot_mm),
                format!("{:.3}", m.peak_excursion_mm),
                format!("{:+.4}", m.delay_s),
                format!("{:.3}", m.settling_time_s),
            ]
        })
        .collect(),
    });
    b.push(Block::Para(format!(
        "SI shaper A = {:.4?}, t = {:.4?} s, t_acc = {} s; the ZTD command's largest distance from the unshaped path: {:.1e} mm.",
        st.shaper_amplitudes, st.shaper_times, st.t_acc_s, st.path_deviation_mm
    )));
    b.extend(drawn.into_iter().map(Block::Figure));
    b.push(Block::Files(vec![(
        "control.json".into(),
        "thesis control's result".into(),
    )]));
    Ok(b)
}
