//! Reports of Chapters 3, 4 and 6 for the `thesis` command: the shaper checks and sensitivity
//! curves (`thesis shapers`), and the simulated comparison of the shaping methods on the
//! Chapter 6 line with its robustness study.

use serde::{Deserialize, Serialize};

use crate::error::RoboticsError;
use crate::flexible::{simulate, JointTable, LineMotion, Payload, SCurve, SimResult, SimSettings};
use crate::models::m16ib20;
use crate::shaping::{
    compensate, design_si, recover_motion_length, ztd_scales, Shaper, SiSettings,
};

/// A shaper with its dense in-band residual.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShaperCheck {
    /// Amplitudes.
    pub amplitudes: Vec<f64>,
    /// Times (s).
    pub times: Vec<f64>,
    /// Largest residual over the band on a dense grid.
    pub max_residual_in_band: f64,
}

/// Check (b): the ZVD's delay and the motion length behind α and α'.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZtdCheck {
    /// The shaper's name.
    pub shaper: String,
    /// Its delay (s).
    pub delay_s: f64,
    /// The recovered motion length (s).
    pub motion_length_s: f64,
    /// α at that length.
    pub alpha: f64,
    /// α' at that length.
    pub alpha_prime: f64,
}

/// A sensitivity curve (Fig. 3.11).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensitivity {
    /// The shaper's name.
    pub shaper: String,
    /// Frequency / design frequency.
    pub frequency_ratio: Vec<f64>,
    /// Residual vibration (3.7).
    pub residual: Vec<f64>,
}

/// `thesis shapers`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapersReport {
    /// Our SI design (3.9).
    pub si: ShaperCheck,
    /// The thesis's printed SI design.
    pub thesis_si: ShaperCheck,
    /// Check (b).
    pub ztd: ZtdCheck,
    /// Sensitivity curves of ZV, ZVD, EI, SI (at the SI's 4.5 Hz, damping 0.05).
    pub sensitivity: Vec<Sensitivity>,
}

/// Runs the two checks and the sensitivity curves.
pub fn run_shapers() -> Result<ShapersReport, RoboticsError> {
    let s = SiSettings::default();
    let d = design_si(&s)?;
    let dense = 20001;
    let check = |sh: &Shaper| ShaperCheck {
        amplitudes: sh.amplitudes.clone(),
        times: sh.times.clone(),
        max_residual_in_band: sh.max_residual(s.band.0, s.band.1, s.zeta, dense).0,
    };
    let thesis = Shaper::new(vec![0.3369, 0.4069, 0.2542], vec![0.0, 0.0891, 0.1766])?;
    let zvd = Shaper::zvd(2.55, 0.04)?;
    let t = recover_motion_length(0.4653, 0.6516, zvd.delay());
    let (alpha, alpha_prime) = ztd_scales(t, zvd.delay());
    let ratios: Vec<f64> = (0..=200).map(|k| k as f64 / 100.0).collect();
    let curves = [
        ("ZV", Shaper::zv(s.f_hz, s.zeta)?),
        ("ZVD", Shaper::zvd(s.f_hz, s.zeta)?),
        ("EI", Shaper::ei(s.f_hz, s.zeta, 0.05)?),
        ("SI", d.shaper.clone()),
    ];
    Ok(ShapersReport {
        si: check(&d.shaper),
        thesis_si: check(&thesis),
        ztd: ZtdCheck {
            shaper: "ZVD 2.55 Hz, damping 0.04".into(),
            delay_s: zvd.delay(),
            motion_length_s: t,
            alpha,
            alpha_prime,
        },
        sensitivity: curves
            .iter()
            .map(|(name, sh)| Sensitivity {
                shaper: name.to_string(),
                frequency_ratio: ratios.clone(),
                residual: sh.sensitivity(s.f_hz, s.zeta, &ratios),
            })
            .collect(),
    })
}

/// One method's simulated outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodResult {
    /// Method name.
    pub name: String,
    /// End of the robot command (s).
    pub motion_time_s: f64,
    /// Peak tool-X TCP acceleration (m/s²).
    pub peak_accel_mps2: f64,
    /// Peak tool-X TCP jerk (m/s³, from the sampled acceleration).
    pub peak_jerk: f64,
    /// Largest |tip acceleration| after the motion (m/s²).
    pub residual_tip_accel_mps2: f64,
    /// Largest |deformation| after the motion (m).
    pub residual_deformation_m: f64,
    /// Settling time to 0.05 m/s² after the motion (s).
    pub settling_time_s: f64,
}

impl MethodResult {
    fn of(name: &str, sim: &SimResult) -> MethodResult {
        let dt = sim.t.get(1).copied().unwrap_or(1.0) - sim.t.first().copied().unwrap_or(0.0);
        MethodResult {
            name: name.into(),
            motion_time_s: sim.motion_time,
            peak_accel_mps2: sim.x1dd.iter().fold(0.0, |m, a| m.max(a.abs())),
            peak_jerk: sim
                .x1dd
                .windows(2)
                .fold(0.0, |m, w| m.max(((w[1] - w[0]) / dt).abs())),
            residual_tip_accel_mps2: sim.residual_tip_accel,
            residual_deformation_m: sim.residual_deformation,
            settling_time_s: sim.settling_time,
        }
    }
}

/// Residual tip acceleration of one method against the true payload frequency.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robustness {
    /// Method name.
    pub name: String,
    /// True frequency / model frequency.
    pub frequency_ratio: Vec<f64>,
    /// Residual tip acceleration (m/s²).
    pub residual_tip_accel_mps2: Vec<f64>,
}

/// The shaping part of `thesis itee`: reference, conventional, ZTD and modified ZTD (all ZVD).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapingComparison {
    /// Motion time of the reference (s).
    pub tf: f64,
    /// Nominal results.
    pub methods: Vec<MethodResult>,
    /// Against the true frequency.
    pub robustness: Vec<Robustness>,
}

/// A method's name, motion time and arc-length command `(s, ṡ, s̈)` (m) every `dt`.
type Command = (String, f64, Vec<[f64; 3]>);

/// The commands of the four methods.
fn commands(sc: &SCurve, payload: &Payload, dt: f64) -> Result<Vec<Command>, RoboticsError> {
    let tf = sc.duration();
    let zvd = Shaper::zvd(payload.f_hz, payload.zeta)?;
    let t_end = tf + zvd.delay();
    let n = (t_end / dt).ceil() as usize + 1;
    let grid: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let (alpha, ap) = ztd_scales(tf, zvd.delay());
    let scaled = |t: f64, a: f64| {
        let e = sc.eval(t / a);
        [e[0], e[1] / a, e[2] / (a * a)]
    };
    let shaped = |sh: &Shaper, a: f64| -> Vec<[f64; 3]> {
        grid.iter()
            .map(|&t| std::array::from_fn(|i| sh.apply(|x| scaled(x, a)[i], t)))
            .collect()
    };
    let raw: Vec<[f64; 3]> = grid.iter().map(|&t| scaled(t, 1.0)).collect();
    let conv = shaped(&zvd, 1.0);
    let ztd = shaped(&zvd, alpha);
    // Modified ZTD: F(s) is linear and time invariant, so it filters s, ṡ, s̈ alike.
    let m = shaped(&zvd.time_scaled(ap), ap);
    let comp: Vec<Vec<f64>> = (0..3)
        .map(|i| {
            let x: Vec<f64> = m.iter().map(|v| v[i]).collect();
            compensate(&x, dt, ap, payload.f_hz, payload.zeta)
        })
        .collect();
    let mztd: Vec<[f64; 3]> = (0..n)
        .map(|k| [comp[0][k], comp[1][k], comp[2][k]])
        .collect();
    Ok(vec![
        ("reference".into(), tf, raw),
        ("conventional IS (ZVD)".into(), t_end, conv),
        ("ZTD-IS (ZVD)".into(), tf, ztd),
        ("modified ZTD-IS (ZVD)".into(), tf, mztd),
    ])
}

/// Simulates the shaping methods on the Chapter 6 line, nominal and against the true
/// frequency `ratios × 2.55 Hz` (the shapers designed for 2.55 Hz).
pub fn run_shaping_comparison(ratios: &[f64]) -> Result<ShapingComparison, RoboticsError> {
    let chain = m16ib20()?;
    let line = LineMotion::chapter6(chain.clone());
    let sc = SCurve::new(line.length(), 1.0, 10.0, 100.0)?;
    let payload = Payload::default();
    let dt = 0.005;
    let settings = SimSettings::default();
    let mut methods = Vec::new();
    let mut robustness = Vec::new();
    for (name, t_motion, cmd) in commands(&sc, &payload, dt)? {
        let table = JointTable::from_line(
            &line,
            |t| cmd[((t / dt).round() as usize).min(cmd.len() - 1)],
            dt,
            t_motion,
        )?;
        let sim = simulate(&chain, &payload, |t| table.at(t), t_motion, &settings)?;
        methods.push(MethodResult::of(&name, &sim));
        let mut res = Vec::new();
        for r in ratios {
            let p = Payload {
                f_hz: r * payload.f_hz,
                zeta: payload.zeta,
            };
            res.push(
                simulate(&chain, &p, |t| table.at(t), t_motion, &settings)?.residual_tip_accel,
            );
        }
        robustness.push(Robustness {
            name,
            frequency_ratio: ratios.to_vec(),
            residual_tip_accel_mps2: res,
        });
    }
    Ok(ShapingComparison {
        tf: sc.duration(),
        methods,
        robustness,
    })
}

/// `thesis itee`: the ITEE problem solved at `knots` points (verified between the knots with
/// check points), and its simulation beside the shaping methods' (the robust variant is not
/// part of this report yet).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IteeReport {
    /// Solver status of the last round.
    pub status: String,
    /// Optimal cost (6.18) per unit payload mass.
    pub objective: f64,
    /// Interior-point iterations over all rounds.
    pub iterations: usize,
    /// Time in the NLP solver (s).
    pub solve_time_s: f64,
    /// Build, derivatives, solve and verification (s).
    pub total_time_s: f64,
    /// Fixed motion time (s).
    pub tf: f64,
    /// Largest constraint violation on the dense verification grid.
    pub max_violation_dense: f64,
    /// Reference, shapers and ITEE-optimal, simulated on the nominal payload.
    pub methods: Vec<MethodResult>,
}

/// Solves the nominal ITEE problem at `knots` points and simulates it with the shapers.
pub fn run_itee(knots: usize) -> Result<IteeReport, RoboticsError> {
    use ocp_transcribe::{Solve, SolverOptions, Transcription};
    let chain = m16ib20()?;
    let line = LineMotion::chapter6(chain.clone());
    let sc = SCurve::new(line.length(), 1.0, 10.0, 100.0)?;
    let tf = sc.duration();
    let reference = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        0.01,
        tf,
    )?;
    let payload = Payload::default();
    let settings = SimSettings::default();
    let sim0 = simulate(&chain, &payload, |t| reference.at(t), tf, &settings)?;
    let s = crate::itee::IteeSettings::nominal(payload, tf);
    let w = crate::itee::itee_ocp(&s, &reference, std::slice::from_ref(&sim0))?;
    let opts = SolverOptions {
        refine: true,
        tolerance: 1e-3,
        // The NLP to 1e-6 (the dense verification to 1e-3 is the check that matters): the
        // default 1e-8 costs ~600 more iterations for the 4th digit of J.
        nlp: ocp_nlp::Options {
            tol: 1e-6,
            ..Default::default()
        },
        ..Default::default()
    };
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(knots), &opts)
        .map_err(|e| RoboticsError::InvalidModel(format!("ITEE solve: {e}")))?;
    let opt = crate::itee::joint_table(&sol, 0.005)?;
    let sim1 = simulate(&chain, &payload, |t| opt.at(t), tf, &settings)?;
    let mut methods = run_shaping_comparison(&[])?.methods;
    methods.push(MethodResult::of("ITEE-optimal", &sim1));
    Ok(IteeReport {
        status: format!("{:?}", sol.status),
        objective: sol.objective,
        iterations: sol.iterations,
        solve_time_s: sol.timings.solve_s,
        total_time_s: sol.timings.total_s,
        tf,
        max_violation_dense: sol.verification.max_violation_dense,
        methods,
    })
}
