//! `thesis shapers` and `thesis itee`, Chapters 3, 4 and 6: the shaper checks and sensitivity
//! curves, the ITEE problem (nominal and robust) solved with check points, and the simulated
//! comparison of the shaping methods on the Chapter 6 line with its robustness study.

use std::fmt::Write as _;
use std::path::Path;

use ocp_transcribe::{OcpSolution, Solve, SolverOptions, Transcription};
use robotics::flexible::{simulate, JointTable, Payload, SCurve, SimResult, SimSettings};
use robotics::itee::{chapter6_reference, itee_ocp, robust_settings, IteeSettings, ROBUST_RATIOS};
use robotics::models::m16ib20;
use robotics::shaping::{
    compensate, design_si, recover_motion_length, ztd_scales, Shaper, SiSettings,
};
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::motion::joint_motion;
use crate::sixaxis::max6;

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
pub fn run_shapers() -> Result<ShapersReport> {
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

/// Peak ratios of a joint motion against Table 5.2 (the limits the ITEE problem enforces),
/// per joint, on a dense sampling of `[0, motion time]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LimitRatios {
    /// max |q̇_i| / q̇_max,i.
    pub joint_velocity_ratio: [f64; 6],
    /// max |R τ_m,i| / limit.
    pub motor_torque_ratio: [f64; 6],
    /// max |R τ̇_m,i| / limit (the exact time derivative along the tabulated motion).
    pub torque_rate_ratio: [f64; 6],
    /// Largest of the three peaks.
    pub max_ratio: f64,
    /// `max_ratio <= 1 + 1e-3` (the dense verification's tolerance).
    pub within_limits: bool,
}

/// [`LimitRatios`] of `table` sampled every millisecond over `[0, t_end]`.
pub fn limit_ratios(table: &JointTable, t_end: f64) -> Result<LimitRatios> {
    limit_ratios_of(&|t| table.with_jerk(t), t_end)
}

/// [`LimitRatios`] of a motion `t -> (q, q̇, q̈, q⃛)` sampled every millisecond over
/// `[0, t_end]`.
pub fn limit_ratios_of(motion: &dyn Fn(f64) -> [[f64; 6]; 4], t_end: f64) -> Result<LimitRatios> {
    // The 6-axis problem's dense check against the full Table 5.2 limits.
    let full_limits = robotics::sixaxis::SixAxisSettings {
        torque_fraction: 1.0,
        margin: 0.0,
        ..Default::default()
    };
    let n = (t_end / 1e-3).ceil().max(1.0) as usize;
    let check = robotics::sixaxis::check_dense(&full_limits, t_end, n, motion)?;
    let mut c = LimitRatios {
        joint_velocity_ratio: check.joint_velocity_ratio,
        motor_torque_ratio: check.motor_torque_ratio,
        torque_rate_ratio: check.torque_rate_ratio,
        max_ratio: 0.0,
        within_limits: true,
    };
    c.max_ratio = c
        .joint_velocity_ratio
        .iter()
        .chain(&c.motor_torque_ratio)
        .chain(&c.torque_rate_ratio)
        .fold(0.0, |m, x| m.max(*x));
    c.within_limits = c.max_ratio <= 1.0 + 1e-3;
    Ok(c)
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
    /// Peak joint speed, motor torque and torque-rate ratios against Table 5.2 (shaped
    /// references as they come: no limit was imposed on them).
    pub limits: LimitRatios,
}

impl MethodResult {
    fn of(run: &MethodRun) -> Result<MethodResult> {
        let sim = &run.sim;
        let dt = sim.t.get(1).copied().unwrap_or(1.0) - sim.t.first().copied().unwrap_or(0.0);
        Ok(MethodResult {
            name: run.name.clone(),
            motion_time_s: sim.motion_time,
            peak_accel_mps2: sim.x1dd.iter().fold(0.0, |m, a| m.max(a.abs())),
            peak_jerk: sim
                .x1dd
                .windows(2)
                .fold(0.0, |m, w| m.max(((w[1] - w[0]) / dt).abs())),
            residual_tip_accel_mps2: sim.residual_tip_accel,
            residual_deformation_m: sim.residual_deformation,
            settling_time_s: sim.settling_time,
            limits: run.limits.clone(),
        })
    }
}

/// The joint motion `(q, q̇, q̈)` of a solution of [`itee_ocp`], tabulated every `dt` from its
/// interpolants, for the simulator.
pub fn joint_table(sol: &OcpSolution, dt: f64) -> Result<JointTable> {
    let motion = joint_motion::<6>(sol, None)?;
    Ok(JointTable::sample(sol.tf, dt, |t| {
        let [q, qd, qdd, _] = motion(t);
        (q, qd, qdd)
    })?)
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

impl Robustness {
    /// The largest residual over the ratios within `[lo, hi]`.
    pub fn worst(&self, lo: f64, hi: f64) -> f64 {
        self.frequency_ratio
            .iter()
            .zip(&self.residual_tip_accel_mps2)
            .filter(|(r, _)| **r >= lo - 1e-12 && **r <= hi + 1e-12)
            .fold(0.0, |m, (_, x)| m.max(*x))
    }
}

/// One method's joint command and its nominal simulation.
#[derive(Clone, Debug)]
pub struct MethodRun {
    /// Method name.
    pub name: String,
    /// End of the command (s).
    pub motion_time: f64,
    /// The joint command.
    pub table: JointTable,
    /// Its simulation on the nominal payload.
    pub sim: SimResult,
    /// Its peaks against Table 5.2.
    pub limits: LimitRatios,
}

impl MethodRun {
    /// Simulates `table` on the nominal payload.
    pub fn new(name: &str, table: JointTable, motion_time: f64) -> Result<Self> {
        let limits = limit_ratios(&table, motion_time)?;
        Self::with_limits(name, table, motion_time, limits)
    }

    /// An ITEE solution: simulated from its table every 5 ms, its limits checked on its own
    /// interpolants (the table's jerk is a resampling, ~0.2% off at the peaks).
    pub fn of_solution(name: &str, sol: &OcpSolution) -> Result<Self> {
        let table = joint_table(sol, 0.005)?;
        let limits = limit_ratios_of(&joint_motion::<6>(sol, None)?, sol.tf)?;
        Self::with_limits(name, table, sol.tf, limits)
    }

    fn with_limits(
        name: &str,
        table: JointTable,
        motion_time: f64,
        limits: LimitRatios,
    ) -> Result<Self> {
        let chain = m16ib20()?;
        let sim = simulate(
            &chain,
            &Payload::default(),
            |t| table.at(t),
            motion_time,
            &SimSettings::default(),
        )?;
        Ok(MethodRun {
            name: name.into(),
            motion_time,
            table,
            sim,
            limits,
        })
    }

    /// Residual tip acceleration with the payload's true frequency `ratios × 2.55 Hz`.
    pub fn robustness(&self, ratios: &[f64]) -> Result<Robustness> {
        let chain = m16ib20()?;
        let nominal = Payload::default();
        let mut res = Vec::with_capacity(ratios.len());
        for r in ratios {
            let p = Payload {
                f_hz: r * nominal.f_hz,
                zeta: nominal.zeta,
            };
            let sim = simulate(
                &chain,
                &p,
                |t| self.table.at(t),
                self.motion_time,
                &SimSettings::default(),
            )?;
            res.push(sim.residual_tip_accel);
        }
        Ok(Robustness {
            name: self.name.clone(),
            frequency_ratio: ratios.to_vec(),
            residual_tip_accel_mps2: res,
        })
    }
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
fn commands(sc: &SCurve, payload: &Payload, dt: f64) -> Result<Vec<Command>> {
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

/// The joint commands of the shaping methods on the Chapter 6 line (the shapers designed for
/// 2.55 Hz), simulated on the nominal payload.
pub fn shaping_runs() -> Result<Vec<MethodRun>> {
    let (line, sc, _) = chapter6_reference(0.01)?;
    let payload = Payload::default();
    let dt = 0.005;
    let mut runs = Vec::new();
    for (name, t_motion, cmd) in commands(&sc, &payload, dt)? {
        let table = JointTable::from_line(
            &line,
            |t| cmd[((t / dt).round() as usize).min(cmd.len() - 1)],
            dt,
            t_motion,
        )?;
        runs.push(MethodRun::new(&name, table, t_motion)?);
    }
    Ok(runs)
}

/// Simulates the shaping methods on the Chapter 6 line, nominal and against the true
/// frequency `ratios × 2.55 Hz` (the shapers designed for 2.55 Hz).
pub fn run_shaping_comparison(ratios: &[f64]) -> Result<ShapingComparison> {
    let runs = shaping_runs()?;
    Ok(ShapingComparison {
        tf: runs[0].motion_time,
        methods: runs
            .iter()
            .map(MethodResult::of)
            .collect::<Result<_, _>>()?,
        robustness: runs
            .iter()
            .map(|r| r.robustness(ratios))
            .collect::<Result<_, _>>()?,
    })
}

/// `thesis itee`: the ITEE problem solved at `knots` points (verified between the knots with
/// check points), and its simulation beside the shaping methods'.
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
    /// Reference, shapers, ITEE-optimal and robust ITEE, simulated on the nominal payload.
    pub methods: Vec<MethodResult>,
    /// The robust ITEE problem's solve (payload models at [`ROBUST_RATIOS`] × 2.55 Hz).
    pub robust: SolveSummary,
    /// Knots of the robust ITEE problem.
    pub robust_knots: usize,
    /// The payload models of the robust variant (× 2.55 Hz).
    pub robust_models: Vec<f64>,
    /// Every method simulated with the payload's true frequency at [`STUDY_RATIOS`] × the
    /// model's.
    pub robustness: Vec<Robustness>,
}

/// Default knots of the robust variant: at the thesis's N+1 = 15 the motion has too little
/// freedom for five payload models (worst residual over ±20% 6.2 m/s², measured); at 20 it is
/// 0.7 m/s².
pub const ROBUST_KNOTS: usize = 20;

/// The true payload frequencies of the robustness study, × the model's 2.55 Hz.
pub const STUDY_RATIOS: [f64; 9] = [0.8, 0.85, 0.9, 0.95, 1.0, 1.05, 1.1, 1.15, 1.2];

/// A solve's outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolveSummary {
    /// Solver status of the last round.
    pub status: String,
    /// Optimal cost.
    pub objective: f64,
    /// Interior-point iterations over all rounds.
    pub iterations: usize,
    /// Time in the NLP solver (s).
    pub solve_time_s: f64,
    /// Build, derivatives, solve and verification (s).
    pub total_time_s: f64,
    /// Largest constraint violation on the dense verification grid.
    pub max_violation_dense: f64,
}

impl SolveSummary {
    fn of(sol: &OcpSolution) -> SolveSummary {
        SolveSummary {
            status: format!("{:?}", sol.status),
            objective: sol.objective,
            iterations: sol.iterations,
            solve_time_s: sol.timings.solve_s,
            total_time_s: sol.timings.total_s,
            max_violation_dense: sol.verification.max_violation_dense,
        }
    }
}

/// The ITEE solution and the comparison, with the runs behind it (for plots).
#[derive(Clone, Debug)]
pub struct IteeRun {
    /// What `thesis itee --json` writes.
    pub report: IteeReport,
    /// Each method's command and nominal simulation, in the order of `report.methods`.
    pub runs: Vec<MethodRun>,
    /// The ITEE solution.
    pub sol: OcpSolution,
    /// The robust ITEE solution.
    pub robust_sol: OcpSolution,
}

/// NLP tolerance of the nominal ITEE problem, on the objective scaled by
/// [`ITEE_OBJ_SCALING`].
pub const ITEE_NLP_TOL: f64 = 1e-4;

/// Factor on the ITEE cost (`obj_scaling_factor`): J ~ 1e-2 against constraint rows of order
/// 1 leaves the cost's gradient tiny (the NLP's gradient scaling only scales down), so the
/// unscaled solve crawls at mu 1e-7 with steps of norm up to 1e12 cut to alpha ~1e-11
/// (measured at N+1 = 15: tol 1e-6, 228 iterations; x 1000 and tol 1e-4: 100 iterations,
/// J 0.035% lower, i.e. closer to the optimum with check points; x 100 at tol 1e-4: 116,
/// x 300: 167).
pub const ITEE_OBJ_SCALING: f64 = 1000.0;

/// Solver options of the nominal ITEE problem: check points only (the thesis's N+1 = 15 is
/// the problem), NLP tolerance [`ITEE_NLP_TOL`] on the cost scaled by [`ITEE_OBJ_SCALING`].
pub fn itee_options() -> SolverOptions {
    SolverOptions {
        refine: true,
        tolerance: 1e-3,
        nlp: {
            let mut o = ocp_nlp::Options {
                obj_scaling_factor: ITEE_OBJ_SCALING,
                ..Default::default()
            };
            o.set_tol(ITEE_NLP_TOL);
            o
        },
        // The refinement re-solves from mu 1e-3 (measured at N+1 = 15 with the unscaled cost:
        // 228 iterations over 4 rounds; the transcription's default 1e-5 took 412 over 6; with
        // the scaled cost 1e-4 took 122 against 100, and 1e-5 went on to 53 knots).
        refine_mu_init: 1e-3,
        // More knots only when check points stall: measured, a round whose dense violation
        // rose a little moved the scaled solve to 23, 35, then 53 knots (J 8.8e-3 there, 66 s)
        // -- a different problem. The check points alone meet the verification.
        mesh_refinement: false,
        ..Default::default()
    }
}

/// [`itee_options`] with the NLP tolerance `tol` (the dense verification stays at 1e-3).
pub fn itee_options_tol(tol: f64) -> SolverOptions {
    let mut o = itee_options();
    o.nlp.tol = tol;
    o.nlp.acceptable_tol = ocp_nlp::Options::default().acceptable_tol.max(tol);
    o
}

/// Solver options of the robust ITEE problem (the cost unscaled: J ~ 0.25 with the tail
/// costs; mesh refinement allowed), NLP tolerance [`ROBUST_NLP_TOL`], dense verification
/// [`ROBUST_DENSE_FACTOR`] samples per knot.
pub fn robust_options() -> SolverOptions {
    SolverOptions {
        refine: true,
        tolerance: 1e-3,
        nlp: ocp_nlp::Options {
            tol: ROBUST_NLP_TOL,
            acceptable_tol: ocp_nlp::Options::default()
                .acceptable_tol
                .max(ROBUST_NLP_TOL),
            ..Default::default()
        },
        refine_mu_init: 1e-3,
        dense_factor: ROBUST_DENSE_FACTOR,
        ..Default::default()
    }
}

/// Dense verification samples per knot of the robust variant: ~0.75 ms at 20 knots. Its
/// torque-rate limits are active and their peaks narrow: the default 20 per knot left the
/// optimum 0.25% over between the samples (measured with 1 ms samples).
pub const ROBUST_DENSE_FACTOR: usize = 60;

/// NLP tolerance of the robust variant: measured at N+1 = 20, 1e-4 takes 93 iterations where
/// 1e-6 takes 410, for the same robustness (worst residual over ±20% 0.716 vs 0.715 m/s²).
pub const ROBUST_NLP_TOL: f64 = 1e-4;

/// Solves the ITEE problem `s` at `knots` points from the reference (its deformation guess
/// from the reference simulated on each payload model).
pub fn solve_itee(s: &IteeSettings, reference: &JointTable, knots: usize) -> Result<OcpSolution> {
    solve_itee_with(s, reference, knots, &itee_options())
}

/// [`solve_itee`] with other solver options.
pub fn solve_itee_with(
    s: &IteeSettings,
    reference: &JointTable,
    knots: usize,
    opts: &SolverOptions,
) -> Result<OcpSolution> {
    let chain = m16ib20()?;
    let settings = SimSettings::default();
    let sims = s
        .payloads
        .iter()
        .map(|p| simulate(&chain, p, |t| reference.at(t), s.tf, &settings))
        .collect::<Result<Vec<_>, _>>()?;
    let w = itee_ocp(s, reference, &sims)?;
    Ok(w.ocp
        .solve(&Transcription::chebyshev_lobatto(knots), opts)?)
}

/// Solves the nominal ITEE problem at `knots` points and the robust one at `robust_knots`,
/// and simulates them with the shapers.
pub fn run_itee(knots: usize, robust_knots: usize) -> Result<IteeRun> {
    run_itee_with(knots, robust_knots, &itee_options())
}

/// [`run_itee`] with the nominal problem's solver options `opts`.
pub fn run_itee_with(knots: usize, robust_knots: usize, opts: &SolverOptions) -> Result<IteeRun> {
    let (_, sc, reference) = chapter6_reference(0.01)?;
    let tf = sc.duration();
    let s = IteeSettings::nominal(Payload::default(), tf);
    // The nominal and robust solves are independent: on two threads the robust one no longer
    // waits for the nominal one's refinement rounds.
    let (sol, (robust_sol, runs)) = rayon::join(
        || solve_itee_with(&s, &reference, knots, opts),
        || {
            let robust = solve_itee_with(
                &robust_settings(tf),
                &reference,
                robust_knots,
                &robust_options(),
            );
            (robust, shaping_runs())
        },
    );
    let (sol, robust_sol, mut runs) = (sol?, robust_sol?, runs?);
    runs.push(MethodRun::of_solution("ITEE-optimal", &sol)?);
    runs.push(MethodRun::of_solution("robust ITEE", &robust_sol)?);
    Ok(IteeRun {
        report: IteeReport {
            status: format!("{:?}", sol.status),
            objective: sol.objective,
            iterations: sol.iterations,
            solve_time_s: sol.timings.solve_s,
            total_time_s: sol.timings.total_s,
            tf,
            max_violation_dense: sol.verification.max_violation_dense,
            methods: runs
                .iter()
                .map(MethodResult::of)
                .collect::<Result<_, _>>()?,
            robust: SolveSummary::of(&robust_sol),
            robust_knots,
            robust_models: ROBUST_RATIOS.to_vec(),
            robustness: runs
                .iter()
                .map(|r| r.robustness(&STUDY_RATIOS))
                .collect::<Result<_, _>>()?,
        },
        runs,
        sol,
        robust_sol,
    })
}

/// One line per method: motion time, peaks, residual, Table 5.2 ratios.
pub fn itee_methods_text(r: &IteeReport) -> String {
    let mut s = String::new();
    for m in &r.methods {
        let l = &m.limits;
        let _ = writeln!(
            s,
            "  {:<24} motion {:.3} s, peak accel {:.3} m/s², residual tip accel {:.5} m/s², settling {:.3} s; Table 5.2 peaks: speed {:.3}, torque {:.3}, torque rate {:.3}{}",
            m.name, m.motion_time_s, m.peak_accel_mps2, m.residual_tip_accel_mps2, m.settling_time_s,
            max6(&l.joint_velocity_ratio), max6(&l.motor_torque_ratio), max6(&l.torque_rate_ratio),
            if l.within_limits { "" } else { "  BREAKS THE LIMITS" }
        );
    }
    let _ = write!(
        s,
        "  robustness: residual tip accel (m/s²) at true/model frequency"
    );
    if let Some(first) = r.robustness.first() {
        for f in &first.frequency_ratio {
            let _ = write!(s, " {f:>8.2}");
        }
    }
    s.push('\n');
    for rb in &r.robustness {
        let _ = write!(s, "  {:<24}", rb.name);
        for x in &rb.residual_tip_accel_mps2 {
            let _ = write!(s, " {x:>8.4}");
        }
        let _ = writeln!(
            s,
            "   worst ±10% {:.4}, ±20% {:.4}",
            rb.worst(0.9, 1.1),
            rb.worst(0.8, 1.2)
        );
    }
    s
}

/// The Figs. 6.4-6.10 analogues (see [`crate::figures::shaping::itee_figures`]); returns
/// the file names.
pub fn itee_plots(run: &IteeRun, dir: &Path) -> Result<Vec<String>> {
    Ok(crate::figures::names(
        &crate::figures::shaping::itee_figures(run, dir)?,
    ))
}
