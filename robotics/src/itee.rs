//! The optimal vibration suppression problem (6.18)-(6.22) of Section 6.3 as an `ocp-core`
//! model, nominal (one payload) or robust (several payload frequencies at once).
//!
//! Formulation: as [`crate::sixaxis`], state `(q, q̇, q̈)` with the jerk `q⃛` as control and the
//! scaled motor torque `R τ_m` from the inverse dynamics with the drives (6.2), which is
//! equivalent to (6.19a); per payload model `k` the deformation `(r₁, ṙ₁)` with (6.19b).
//! Fixed `t_f`; cost `Σ_k ∫ t ½ ω₀ₖ² r₁ₖ² dt` (6.18) per unit payload mass; path
//! constraints (6.20) with Table 5.2's limits, (6.21) with `|ω_i| <= ω_max` (tool frame,
//! per component) and the base-frame TCP speeds `|ẋ₂|, |ẋ₃| <= v_off`; end conditions
//! (6.22a)-(6.22c) with zero jerk at both ends. The deformation's acceleration and jerk at
//! `t_f` (6.22d) are implied: with `r₁ = ṙ₁ = 0`, `q̇ = q̈ = q⃛ = 0` and `g·i = 0` at `t_f`,
//! (6.19b) gives `r̈₁ = 0` and its derivative `r⃛₁ = 0`, so they are dropped (duplicate rows).
//! Optionally ([`IteeSettings::planar`]) the out-of-plane joints q1, q4, q6 are held at the
//! reference's values (the reference, the end conditions and gravity all lie in one vertical
//! plane); then (6.21)'s lateral rows are satisfied identically.

use ocp_ad::Expr;
use ocp_core::{Guess, Ocp};
use serde::{Deserialize, Serialize};

use crate::error::RoboticsError;
use crate::flexible::{tool_inputs, JointTable, LineMotion, Payload, SCurve, SimResult};
use crate::models::{m16ib20, m16ib20_drives};

/// Settings of the ITEE problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IteeSettings {
    /// Payload models (one: ITEE; several: the robust variant).
    pub payloads: Vec<Payload>,
    /// Fixed motion time (s).
    pub tf: f64,
    /// Bound on each tool-frame angular velocity component (rad/s), (6.21a).
    pub omega_max: f64,
    /// Bound on the base-frame TCP speeds across the motion (m/s), (6.21b).
    pub off_speed_max: f64,
    /// Hold the out-of-plane joints q1, q4, q6 at the reference's (constant) values, so the
    /// motion stays in the reference's vertical plane (off by default: the thesis's problem
    /// has all six joints free). The lateral joints are a nearly flat direction of the cost
    /// (they lower the optimum by 0.4% only), which the interior-point method crawls along
    /// when asked for tolerance 1e-8; planar, it converges in fewer iterations.
    #[serde(default)]
    pub planar: bool,
    /// Per payload model, whether its rest at `t_f` (6.22d), `r₁ = ṙ₁ = 0`, is imposed (empty:
    /// all). A model not held at rest pays the rest of its ITEE cost after `t_f` instead
    /// ([`tail_cost`], a Mayer term). The robust variant imposes rest on the nominal model
    /// only: rest of five models at once is more than the 15-knot motion can give within
    /// the limits (the interior point reports local infeasibility, measured).
    #[serde(default)]
    pub end_rest: Vec<bool>,
    /// Weight of [`tail_cost`] for the models not held at rest (1: the ITEE cost over
    /// `[0, ∞)`; larger: residual vibration after `t_f` counts more than deformation during
    /// the motion).
    #[serde(default = "one")]
    pub tail_weight: f64,
    /// Per payload model, the weight of its cost (empty: all 1). Weight 0 for all but one
    /// model gives that model's ITEE problem with the others as passive states: the start
    /// of a warm-started robust solve with the same NLP layout.
    #[serde(default)]
    pub weights: Vec<f64>,
    /// Bound (m/s²) on a collocation-defect control `e_k` added to each model's `r̈₁` (0: none).
    /// Chebyshev–Lobatto collocation asks each state polynomial of degree N to meet its ODE at
    /// all N + 1 knots, which for a passive oscillator costs the robot's motion two conditions
    /// per payload model; with several models these crowd out the motion's own freedom.
    /// A small `e_k` absorbs them; the simulator measures the true response.
    #[serde(default)]
    pub defect_bound: f64,
}

fn one() -> f64 {
    1.0
}

impl IteeSettings {
    /// The thesis's problem for one payload over `tf`.
    pub fn nominal(payload: Payload, tf: f64) -> IteeSettings {
        IteeSettings {
            payloads: vec![payload],
            tf,
            omega_max: 0.05,
            off_speed_max: 0.02,
            planar: false,
            end_rest: Vec::new(),
            tail_weight: 1.0,
            weights: Vec::new(),
            defect_bound: 0.0,
        }
    }

    /// The robust variant: payload frequencies `ratios × f` sharing one robot motion.
    pub fn robust(payload: Payload, tf: f64, ratios: &[f64]) -> IteeSettings {
        IteeSettings {
            payloads: ratios
                .iter()
                .map(|r| Payload {
                    f_hz: r * payload.f_hz,
                    zeta: payload.zeta,
                })
                .collect(),
            end_rest: ratios.iter().map(|r| (r - 1.0).abs() < 1e-12).collect(),
            ..IteeSettings::nominal(payload, tf)
        }
    }
}

/// The model and its symbols.
#[derive(Debug, Clone)]
pub struct IteeOcp {
    /// The problem.
    pub ocp: Ocp,
    /// Joint positions.
    pub q: Vec<Expr>,
    /// Joint speeds.
    pub qd: Vec<Expr>,
    /// Joint accelerations.
    pub qdd: Vec<Expr>,
    /// Joint jerks (the control).
    pub jerk: Vec<Expr>,
    /// Deformation of each payload model.
    pub r: Vec<Expr>,
    /// Deformation rate of each payload model.
    pub v: Vec<Expr>,
}

/// Builds the problem, with the reference `reference` (and its simulations `sims`, one per
/// payload model, for the deformation guess) as initial guess; start and end from the
/// reference's ends.
pub fn itee_ocp(
    s: &IteeSettings,
    reference: &JointTable,
    sims: &[SimResult],
) -> Result<IteeOcp, RoboticsError> {
    if s.payloads.is_empty() || sims.len() != s.payloads.len() || s.tf.is_nan() || s.tf <= 0.0 {
        return Err(RoboticsError::setting(
            "ITEE payloads, simulations and tf",
            ">= 1 payload with one simulation each and tf > 0",
            format!(
                "{} payloads, {} simulations, tf {}",
                s.payloads.len(),
                sims.len(),
                s.tf
            ),
        ));
    }
    if reference.states.len() < 2 {
        return Err(RoboticsError::setting(
            "ITEE reference samples",
            "at least two",
            reference.states.len(),
        ));
    }
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
    drives.check(&chain)?;
    let (qmin, qmax) = drives.position_limits();
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let q0 = reference.at(0.0).0;
    let qf = reference.at(s.tf).0;

    let mut ocp = Ocp::new("itee");
    let q: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("q{i}"))).collect();
    let qd: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("qd{i}"))).collect();
    let qdd: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("qdd{i}"))).collect();
    let np = s.payloads.len();
    let r: Vec<Expr> = (0..np).map(|k| ocp.state(&format!("r{k}"))).collect();
    let v: Vec<Expr> = (0..np).map(|k| ocp.state(&format!("v{k}"))).collect();
    let jerk: Vec<Expr> = (1..=6).map(|i| ocp.control(&format!("jerk{i}"))).collect();
    let defect: Vec<Expr> = if s.defect_bound > 0.0 {
        (0..np)
            .map(|k| {
                let e = ocp.control(&format!("e{k}"));
                ocp.bounds(&e, (-s.defect_bound, s.defect_bound));
                ocp.scale(&e, s.defect_bound);
                e
            })
            .collect()
    } else {
        Vec::new()
    };
    ocp.fixed_final_time(s.tf);
    let tool = tool_inputs(&chain, &q, &qd, &qdd)?;
    let mut f: Vec<Expr> = qd.iter().chain(&qdd).chain(&jerk).cloned().collect();
    f.extend(v.iter().cloned());
    for (k, p) in s.payloads.iter().enumerate() {
        f.push(
            p.deformation_acceleration(&r[k], &v[k], &tool.omega_perp_sq, &tool.x1dd, &tool.g_i)
                + defect
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| Expr::constant(0.0)),
        );
    }
    ocp.dynamics(f);
    let t = ocp.time();
    let mut l = Expr::constant(0.0);
    for (k, p) in s.payloads.iter().enumerate() {
        let w = s.weights.get(k).copied().unwrap_or(1.0);
        l += &t * r[k].square() * (0.5 * p.stiffness() * w);
    }
    ocp.minimize_integral(l);

    // The guess: the reference on a grid, its jerk by differences of q̈.
    let n = reference.states.len();
    let times: Vec<f64> = (0..n).map(|k| k as f64 * reference.dt).collect();
    let col = |f: &dyn Fn(usize) -> f64| Guess::Samples {
        t: times.clone(),
        v: (0..n).map(f).collect(),
    };
    for i in 0..6 {
        ocp.bounds(&q[i], (qmin[i], qmax[i]));
        ocp.bounds(&qd[i], (-vmax[i], vmax[i]));
        ocp.initial([
            (&q[i], q0[i]),
            (&qd[i], 0.0),
            (&qdd[i], 0.0),
            (&jerk[i], 0.0),
        ]);
        ocp.final_([
            (&q[i], qf[i]),
            (&qd[i], 0.0),
            (&qdd[i], 0.0),
            (&jerk[i], 0.0),
        ]);
        ocp.guess(&q[i], col(&|k| reference.states[k].0[i]));
        ocp.guess(&qd[i], col(&|k| reference.states[k].1[i]));
        ocp.guess(&qdd[i], col(&|k| reference.states[k].2[i]));
        ocp.guess(
            &jerk[i],
            col(&|k| {
                let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                (reference.states[b].2[i] - reference.states[a].2[i])
                    / ((b - a).max(1) as f64 * reference.dt)
            }),
        );
        ocp.scale(&qd[i], vmax[i]);
        let a_typ = tmax[i] / (drives.reflected_inertia()[i] + 1.0);
        ocp.scale(&qdd[i], a_typ);
        ocp.scale(&jerk[i], 15.0 * a_typ);
    }
    if s.planar {
        for i in [0, 3, 5] {
            // The reference's q1, q4, q6 are constant up to round-off of the inverse kinematics.
            let slack = 1e-9;
            ocp.bounds(&q[i], (q0[i].min(qf[i]) - slack, q0[i].max(qf[i]) + slack));
            ocp.bounds(&qd[i], (0.0, 0.0));
            ocp.bounds(&qdd[i], (0.0, 0.0));
            ocp.bounds(&jerk[i], (0.0, 0.0));
        }
    }
    for k in 0..np {
        ocp.initial([(&r[k], 0.0), (&v[k], 0.0)]);
        if s.end_rest.get(k).copied().unwrap_or(true) {
            ocp.final_([(&r[k], 0.0), (&v[k], 0.0)]);
        } else {
            // Not at rest at t_f: its cost continues while it rings out.
            let [p11, p12, p22] = tail_cost(&s.payloads[k], s.tf)
                .map(|p| p * s.tail_weight * s.weights.get(k).copied().unwrap_or(1.0));
            let (rf, vf) = (ocp.final_value(&r[k]), ocp.final_value(&v[k]));
            ocp.minimize(rf.square() * p11 + &rf * &vf * (2.0 * p12) + vf.square() * p22);
        }
        let sim = &sims[k];
        ocp.guess(
            &r[k],
            Guess::Samples {
                t: sim.t.clone(),
                v: sim.r.clone(),
            },
        );
        ocp.guess(
            &v[k],
            Guess::Samples {
                t: sim.t.clone(),
                v: sim.v.clone(),
            },
        );
        ocp.scale(&r[k], 0.01);
        ocp.scale(&v[k], 0.1);
    }
    let torque = drives.scaled_motor_torque(&chain, &q, &qd, &qdd)?;
    let torque_rate = drives.scaled_torque_rate_expr(&chain, &q, &qd, &qdd, &jerk)?;
    for i in 0..6 {
        ocp.path(&torque[i], (-tmax[i], tmax[i]))
            .named(&format!("motor torque {}", i + 1));
        ocp.path(&torque_rate[i], (-rmax[i], rmax[i]))
            .named(&format!("motor torque rate {}", i + 1));
    }
    for (i, w) in [&tool.omega.x, &tool.omega.y, &tool.omega.z]
        .iter()
        .enumerate()
    {
        ocp.path(w, (-s.omega_max, s.omega_max))
            .named(&format!("tool angular velocity {}", i + 1));
    }
    for (name, e) in [("y", &tool.velocity.y), ("z", &tool.velocity.z)] {
        ocp.path(e, (-s.off_speed_max, s.off_speed_max))
            .named(&format!("TCP speed {name}"));
    }
    Ok(IteeOcp {
        ocp,
        q,
        qd,
        qdd,
        jerk,
        r,
        v,
    })
}

/// The rest of the ITEE cost after `t_f`, `∫_{t_f}^∞ t ½ ω₀² r₁² dt`, of the payload ringing
/// out freely from `(r₁, ṙ₁)(t_f)` (the robot at rest, tool X horizontal: `g·i = 0`): the
/// quadratic form `[P₁₁, P₁₂, P₂₂]` in `(r₁, ṙ₁)(t_f)`, by quadrature of the free response
/// `r₁(t_f + s) = a(s) r₁ + b(s) ṙ₁` (Simpson, 64 points a period) until it has decayed by
/// `e⁻²⁵`.
pub fn tail_cost(p: &Payload, tf: f64) -> [f64; 3] {
    let w0 = 2.0 * std::f64::consts::PI * p.f_hz;
    let z = p.zeta.clamp(1e-3, 0.999);
    let wd = w0 * (1.0 - z * z).sqrt();
    let sigma = z * w0;
    let end = 25.0 / sigma;
    let n = 2 * ((end * wd / (2.0 * std::f64::consts::PI)) * 32.0).ceil() as usize;
    let h = end / n as f64;
    let mut out = [0.0; 3];
    for k in 0..=n {
        let sk = k as f64 * h;
        let e = (-sigma * sk).exp();
        let a = e * ((wd * sk).cos() + sigma / wd * (wd * sk).sin());
        let b = e * (wd * sk).sin() / wd;
        // Simpson weights.
        let simpson = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let wgt = simpson * h / 3.0 * (tf + sk) * 0.5 * w0 * w0;
        out[0] += wgt * a * a;
        out[1] += wgt * a * b;
        out[2] += wgt * b * b;
    }
    out
}

/// The Chapter 6 line, its S-curve (v_max 1 m/s, a_max 10 m/s², jerk 100 m/s³) and the
/// reference in joint space every `dt`: the motion the ITEE problem starts from and the
/// shapers filter.
pub fn chapter6_reference(dt: f64) -> Result<(LineMotion, SCurve, JointTable), RoboticsError> {
    let chain = m16ib20()?;
    let line = LineMotion::chapter6(chain);
    let sc = SCurve::new(line.length(), 1.0, 10.0, 100.0)?;
    let table = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        dt,
        sc.duration(),
    )?;
    Ok((line, sc, table))
}

/// The payload frequencies of the robust ITEE variant, × the nominal 2.55 Hz. The nominal
/// model is held at rest at `t_f`; the others pay their ITEE cost after `t_f` too
/// ([`tail_cost`], weight [`ROBUST_TAIL_WEIGHT`]); each model's `r̈₁` has a
/// collocation-defect control bounded by [`ROBUST_DEFECT_BOUND`] (see
/// [`IteeSettings::defect_bound`]).
pub const ROBUST_RATIOS: [f64; 5] = [0.8, 0.9, 1.0, 1.1, 1.2];
/// Weight of the off-nominal models' cost after `t_f` (the residual vibration is the point of
/// the robust variant; measured at N+1 = 15: weights 1 to 100 give the same motion).
pub const ROBUST_TAIL_WEIGHT: f64 = 100.0;
/// Bound on the collocation-defect controls (m/s², 1e-4 of the peak acceleration).
pub const ROBUST_DEFECT_BOUND: f64 = 1e-3;

/// The robust ITEE settings over `tf`.
pub fn robust_settings(tf: f64) -> IteeSettings {
    IteeSettings {
        tail_weight: ROBUST_TAIL_WEIGHT,
        defect_bound: ROBUST_DEFECT_BOUND,
        ..IteeSettings::robust(Payload::default(), tf, &ROBUST_RATIOS)
    }
}
