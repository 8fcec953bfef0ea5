//! The 6-axis robot's time-optimal problem (5.37)-(5.43) as an `ocp-core` model.
//!
//! Formulation: state `(q, q̇, q̈)` (18), control the jerk `q⃛` (6), a triple integrator, and the
//! scaled motor torque from the inverse dynamics with the drives (6.2),
//! `R τ_m = [M(q) + R J_m R] q̈ + C(q, q̇) q̇ + G(q)`. This is equivalent to the thesis's
//! `(q, q̇)` state with torque control (5.37)-(5.38): τ and q̈ determine each other through
//! the dynamics, the torque rate (5.42b) `R τ̇_m = R J_m R q⃛ + τ̇` becomes an explicit path
//! expression (a symbolic Jacobian-vector product of the inverse dynamics), the jerk of the
//! cost (5.39) is the control itself, and the end conditions `q̈ = 0` (5.43) are plain state
//! bounds. It trades 6 more variables per knot for a model with no `M(q)⁻¹`.
//!
//! Cost `t_f + μ ∫ q⃛ᵀ Q q⃛ dt`, `Q = diag(1/R_i²)` (5.39)-(5.40); path constraints: joint
//! positions and speeds of Table 5.2 (5.41a)-(5.41b), the sphere model's workspace,
//! self-collision and obstacle rows (5.41c)-(5.41e), and the scaled motor torque and torque
//! rate within `torque_fraction` (0.8 in the thesis) of Table 5.2 (5.42a)-(5.42b), as rows
//! divided by their Table 5.2 limits; rest to rest with zero acceleration (5.43);
//! `t_f ∈ [0.2, 10]` s. Solving it (settings, refinement, the grid of Table 5.3) is the
//! `thesis` app's part.

use ocp_ad::Expr;
use ocp_core::{Guess, Ocp};
use serde::Serialize;

use crate::error::RoboticsError;
use crate::models::{m16ib20, m16ib20_drives, m16ib20_spheres};

/// Degrees to radians for a 6-vector.
pub fn deg(v: [f64; 6]) -> [f64; 6] {
    v.map(f64::to_radians)
}

/// The start of the Chapter 5 scenario, (-59.04, 41.64, -13.55, 0, -34.81, 59.04) deg.
pub fn sixaxis_start() -> [f64; 6] {
    deg([-59.04, 41.64, -13.55, 0.0, -34.81, 59.04])
}

/// The target, (59.04, 41.64, -13.55, 0, -34.81, -59.04) deg.
pub fn sixaxis_target() -> [f64; 6] {
    deg([59.04, 41.64, -13.55, 0.0, -34.81, -59.04])
}

/// The intuitive initialisation's middle point, (0, 0, -20, 0, -70, 0) deg.
pub fn sixaxis_middle() -> [f64; 6] {
    deg([0.0, 0.0, -20.0, 0.0, -70.0, 0.0])
}

/// How the motion is initialised.
#[derive(Clone, Debug, PartialEq)]
pub enum Init {
    /// The straight joint-space line, rates zero, `t_f` = 10 s (the thesis's naive start).
    Naive,
    /// A smooth rest-to-rest motion through a middle point, reached at half time, with the
    /// rates its exact derivatives and `t_f` where its peak joint speed meets the limit (see
    /// [`intuitive_guess`]).
    Intuitive([f64; 6]),
}

/// Samples `(s, [q, q̇, q̈, q⃛])` of one joint's initial guess at fractions `s` of the horizon.
pub type GuessSamples = Vec<(f64, [f64; 4])>;

/// The intuitive initial guess through `q_mid`: `q(s) = q0 + (qf - q0) σ(s) + (q_mid - (q0 +
/// qf)/2) β(s)` with the minimum-jerk blend `σ = 10 s³ - 15 s⁴ + 6 s⁵` and the bump `β = 64
/// s³ (1 - s)³` (`β(1/2) = 1`), both with zero rate and acceleration at the ends, so the
/// guess meets (5.43) and is a consistent triple-integrator trajectory. Its duration is the
/// shortest at which no joint exceeds its speed limit `vmax`. Returns `t_f` and, per joint,
/// samples `(s, [q, q̇, q̈, q⃛])` at `n + 1` equally spaced `s`.
pub fn intuitive_guess(
    q0: &[f64; 6],
    qf: &[f64; 6],
    mid: &[f64; 6],
    vmax: &[f64],
    n: usize,
) -> (f64, Vec<GuessSamples>) {
    // Derivatives in s of σ and β, orders 0..=3.
    let sigma = |s: f64| {
        [
            s * s * s * (10.0 - 15.0 * s + 6.0 * s * s),
            30.0 * s * s * (1.0 - s) * (1.0 - s),
            60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
            60.0 * (1.0 - 6.0 * s + 6.0 * s * s),
        ]
    };
    let beta = |s: f64| {
        let (a, b) = (s * (1.0 - s), 1.0 - 2.0 * s);
        // β = 64 a³ with a' = b, b' = -2.
        [
            64.0 * a * a * a,
            192.0 * a * a * b,
            384.0 * a * b * b - 384.0 * a * a,
            384.0 * b * b * b - 2304.0 * a * b,
        ]
    };
    let samples: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
    let ds = |i: usize, s: f64| -> [f64; 4] {
        let (a, b) = (qf[i] - q0[i], mid[i] - 0.5 * (q0[i] + qf[i]));
        let (sg, bt) = (sigma(s), beta(s));
        std::array::from_fn(|k| a * sg[k] + b * bt[k] + if k == 0 { q0[i] } else { 0.0 })
    };
    let mut tf: f64 = 0.2;
    for i in 0..6 {
        for &s in &samples {
            tf = tf.max(ds(i, s)[1].abs() / vmax[i]);
        }
    }
    let joints = (0..6)
        .map(|i| {
            samples
                .iter()
                .map(|&s| {
                    let d = ds(i, s);
                    (
                        s,
                        [d[0], d[1] / tf, d[2] / (tf * tf), d[3] / (tf * tf * tf)],
                    )
                })
                .collect()
        })
        .collect();
    (tf, joints)
}

/// Settings of the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct SixAxisSettings {
    /// Start configuration (rad).
    pub q0: [f64; 6],
    /// Target configuration (rad).
    pub qf: [f64; 6],
    /// Jerk weight μ of (5.39).
    pub mu: f64,
    /// Fraction of Table 5.2's torque and torque-rate limits enforced (0.8 in the thesis).
    pub torque_fraction: f64,
    /// Extra tightening of every limit, `(1 - margin)` (0 for the thesis's setting).
    pub margin: f64,
    /// Initial guess of the positions.
    pub init: Init,
}

impl Default for SixAxisSettings {
    fn default() -> Self {
        SixAxisSettings {
            q0: sixaxis_start(),
            qf: sixaxis_target(),
            mu: 0.3,
            torque_fraction: 0.8,
            margin: 0.0,
            init: Init::Intuitive(sixaxis_middle()),
        }
    }
}

/// The model and its symbols.
#[derive(Debug, Clone)]
pub struct SixAxisOcp {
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
    /// Scaled motor torques `R τ_m`.
    pub torque: Vec<Expr>,
    /// Scaled motor torque rates `R τ̇_m`.
    pub torque_rate: Vec<Expr>,
}

impl SixAxisSettings {
    /// Checks the settings: margin in [0, 1), torque fraction in (0, 1], μ ≥ 0.
    pub fn validate(&self) -> Result<(), RoboticsError> {
        let fraction_ok = self.torque_fraction > 0.0 && self.torque_fraction <= 1.0;
        if !((0.0..1.0).contains(&self.margin) && fraction_ok) {
            return Err(RoboticsError::setting(
                "margin and torque_fraction",
                "in [0, 1) and (0, 1]",
                format!("{} and {}", self.margin, self.torque_fraction),
            ));
        }
        if self.mu.is_nan() || self.mu < 0.0 {
            return Err(RoboticsError::setting("mu", ">= 0", self.mu));
        }
        Ok(())
    }
}

/// The sphere model's rows (5.41c)-(5.41e) as named path constraints on `q`.
fn add_sphere_rows(ocp: &mut Ocp, q: &[Expr]) -> Result<(), RoboticsError> {
    m16ib20_spheres()
        .constraints(&m16ib20()?, q)?
        .add_as_path(ocp);
    Ok(())
}

/// Builds the problem.
pub fn sixaxis_ocp(s: &SixAxisSettings) -> Result<SixAxisOcp, RoboticsError> {
    s.validate()?;
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
    drives.check(&chain)?;
    let scale = 1.0 - s.margin;
    let (qmin, qmax) = drives.position_limits();
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let gear = drives.gear_ratios();

    let mut ocp = Ocp::new("sixaxis");
    let q: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("q{i}"))).collect();
    let qd: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("qd{i}"))).collect();
    let qdd: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("qdd{i}"))).collect();
    let jerk: Vec<Expr> = (1..=6).map(|i| ocp.control(&format!("jerk{i}"))).collect();
    let intuitive = match &s.init {
        Init::Naive => None,
        Init::Intuitive(m) => Some(intuitive_guess(&s.q0, &s.qf, m, &vmax, 64)),
    };
    ocp.free_final_time((0.2, 10.0), intuitive.as_ref().map_or(10.0, |g| g.0));
    ocp.minimize(ocp.final_time());
    ocp.dynamics(
        qd.iter()
            .chain(&qdd)
            .chain(&jerk)
            .cloned()
            .collect::<Vec<_>>(),
    );
    if s.mu > 0.0 {
        ocp.minimize_integral(jerk_cost(&jerk, &gear, s.mu));
    }
    for i in 0..6 {
        ocp.bounds(&q[i], (qmin[i], qmax[i]));
        let v = vmax[i] * scale;
        ocp.bounds(&qd[i], (-v, v));
        ocp.initial([(&q[i], s.q0[i]), (&qd[i], 0.0), (&qdd[i], 0.0)]);
        ocp.final_([(&q[i], s.qf[i]), (&qd[i], 0.0), (&qdd[i], 0.0)]);
        match &intuitive {
            None => {
                ocp.guess(&q[i], Guess::Linear(s.q0[i], s.qf[i]));
                for v in [&qd[i], &qdd[i], &jerk[i]] {
                    ocp.guess(v, Guess::Constant(0.0));
                }
            }
            Some((_, joints)) => {
                for (k, v) in [&q[i], &qd[i], &qdd[i], &jerk[i]].into_iter().enumerate() {
                    ocp.guess(
                        v,
                        Guess::Via(joints[i].iter().map(|p| (p.0, p.1[k])).collect()),
                    );
                }
            }
        }
        ocp.scale(&qd[i], vmax[i]);
        // Typical accelerations and jerks: what the torque limit allows against the reflected
        // inertia, and 15 x that (the torque-rate limits are 15 x the torque limits).
        let a_typ = tmax[i] / (drives.reflected_inertia()[i] + 1.0);
        ocp.scale(&qdd[i], a_typ);
        ocp.scale(&jerk[i], 15.0 * a_typ);
    }
    let torque = drives.scaled_motor_torque(&chain, &q, &qd, &qdd)?;
    let torque_rate = drives.scaled_torque_rate_expr(&chain, &q, &qd, &qdd, &jerk)?;
    // The rows are the torque and torque rate as fractions of Table 5.2's limits: the
    // verification's absolute tolerance then means the same share of every limit (in N m/s a
    // tolerance of 1e-3 would ask for 1e-7 of a torque-rate limit), and the NLP rows are O(1).
    let bound = s.torque_fraction * scale;
    for i in 0..6 {
        ocp.path(&(&torque[i] / tmax[i]), (-bound, bound))
            .named(&format!("motor torque {}", i + 1));
        ocp.path(&(&torque_rate[i] / rmax[i]), (-bound, bound))
            .named(&format!("motor torque rate {}", i + 1));
    }
    add_sphere_rows(&mut ocp, &q)?;
    Ok(SixAxisOcp {
        ocp,
        q,
        qd,
        qdd,
        jerk,
        torque,
        torque_rate,
    })
}

/// Clearances over a dense sampling (m, surface distances).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SixAxisClearance {
    /// Robot spheres to the obstacle.
    pub obstacle: f64,
    /// Self-collision pairs.
    #[serde(rename = "self")]
    pub self_collision: f64,
    /// Robot spheres to the workspace walls.
    pub workspace: f64,
}

/// A 6-axis motion checked on a dense sampling: peak ratios per joint (against the limits the
/// planner enforced) and clearances. The torque rate is the exact time derivative of the
/// motor torque along the sampled motion (dual numbers), not a difference of knot torques.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SixAxisCheck {
    /// max |q̇_i| / q̇_max,i.
    pub joint_velocity_ratio: [f64; 6],
    /// max |R τ_m,i| / enforced limit.
    pub motor_torque_ratio: [f64; 6],
    /// max |R τ̇_m,i| / enforced limit.
    pub torque_rate_ratio: [f64; 6],
    /// Largest position-limit violation (rad, 0 if none).
    pub position_violation: f64,
    /// Smallest clearances.
    pub clearance: SixAxisClearance,
    /// Smallest of the three clearances.
    pub min_clearance_m: f64,
}

/// Checks `f(t) -> (q, q̇, q̈, q⃛)` at `n + 1` times on `[0, tf]` against the settings' limits.
pub fn check_dense(
    s: &SixAxisSettings,
    tf: f64,
    n: usize,
    f: &dyn Fn(f64) -> [[f64; 6]; 4],
) -> Result<SixAxisCheck, RoboticsError> {
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
    let spheres = m16ib20_spheres();
    let scale = 1.0 - s.margin;
    let (qmin, qmax) = drives.position_limits();
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let mut c = SixAxisCheck {
        joint_velocity_ratio: [0.0; 6],
        motor_torque_ratio: [0.0; 6],
        torque_rate_ratio: [0.0; 6],
        position_violation: 0.0,
        clearance: SixAxisClearance {
            obstacle: f64::INFINITY,
            self_collision: f64::INFINITY,
            workspace: f64::INFINITY,
        },
        min_clearance_m: f64::INFINITY,
    };
    for k in 0..=n {
        let [q, qd, qdd, jerk] = f(tf * k as f64 / n as f64);
        let tau = drives.scaled_motor_torque(&chain, &q, &qd, &qdd)?;
        let rate = drives.scaled_torque_rate(&chain, &q, &qd, &qdd, &jerk)?;
        for i in 0..6 {
            let vr = qd[i].abs() / (vmax[i] * scale);
            c.joint_velocity_ratio[i] = c.joint_velocity_ratio[i].max(vr);
            let tr = tau[i].abs() / (tmax[i] * s.torque_fraction * scale);
            c.motor_torque_ratio[i] = c.motor_torque_ratio[i].max(tr);
            let rr = rate[i].abs() / (rmax[i] * s.torque_fraction * scale);
            c.torque_rate_ratio[i] = c.torque_rate_ratio[i].max(rr);
            let pv = (qmin[i] - q[i]).max(q[i] - qmax[i]);
            c.position_violation = c.position_violation.max(pv);
        }
        let cl = spheres.clearances(&chain, &q)?;
        c.clearance.obstacle = c.clearance.obstacle.min(cl.obstacle);
        c.clearance.self_collision = c.clearance.self_collision.min(cl.self_collision);
        c.clearance.workspace = c.clearance.workspace.min(cl.workspace);
        c.min_clearance_m = c.min_clearance_m.min(cl.min());
    }
    Ok(c)
}

/// The thesis's own formulation (5.37)-(5.38), for cross-checking [`sixaxis_ocp`]: state
/// `(q, q̇, R τ_m)` (18), control the scaled motor torque rate `R τ̇_m` (6). The torque is a
/// state because (5.42b) bounds its rate and (5.39) penalises the jerk, which needs `τ̇`:
/// `q̈ = [M + R J_m R]⁻¹ (R τ_m - C q̇ - G)` (forward dynamics, a symbolic SPD solve) and
/// `q⃛ = d q̈/dt` (a Jacobian-vector product along `(q̇, q̈, R τ̇_m)`). Rest with zero
/// acceleration (5.43) means `R τ_m = G(q)` at both ends. The map `(q, q̇, q̈, q⃛) ↔
/// (q, q̇, R τ_m, R τ̇_m)` is a smooth bijection, so both models have the same optima in
/// continuous time; their discretisations differ only in which quantity is a polynomial.
///
/// In the returned [`SixAxisOcp`], `qdd` and `jerk` are the expressions above and `torque`,
/// `torque_rate` the state and control (named `tau{i}` and `taud{i}`).
pub fn sixaxis_tau_ocp(s: &SixAxisSettings) -> Result<SixAxisOcp, RoboticsError> {
    s.validate()?;
    let chain = m16ib20()?;
    let drives = m16ib20_drives()?;
    drives.check(&chain)?;
    let scale = 1.0 - s.margin;
    let (qmin, qmax) = drives.position_limits();
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let gear = drives.gear_ratios();
    let zero = [0.0; 6];
    let g0 = drives.scaled_motor_torque(&chain, &s.q0, &zero, &zero)?;
    let gf = drives.scaled_motor_torque(&chain, &s.qf, &zero, &zero)?;

    let mut ocp = Ocp::new("sixaxis_tau");
    let q: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("q{i}"))).collect();
    let qd: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("qd{i}"))).collect();
    let tau: Vec<Expr> = (1..=6).map(|i| ocp.state(&format!("tau{i}"))).collect();
    let taud: Vec<Expr> = (1..=6).map(|i| ocp.control(&format!("taud{i}"))).collect();
    ocp.free_final_time((0.2, 10.0), 10.0);
    ocp.minimize(ocp.final_time());
    let qdd = drives.forward_dynamics(&chain, &q, &qd, &tau)?;
    let wrt: Vec<Expr> = q.iter().chain(&qd).chain(&tau).cloned().collect();
    let dir: Vec<Expr> = qd.iter().chain(&qdd).chain(&taud).cloned().collect();
    let jerk = ocp_ad::jvp(&qdd, &wrt, &dir);
    ocp.dynamics(
        qd.iter()
            .chain(&qdd)
            .chain(&taud)
            .cloned()
            .collect::<Vec<_>>(),
    );
    if s.mu > 0.0 {
        ocp.minimize_integral(jerk_cost(&jerk, &gear, s.mu));
    }
    for i in 0..6 {
        ocp.bounds(&q[i], (qmin[i], qmax[i]));
        let v = vmax[i] * scale;
        ocp.bounds(&qd[i], (-v, v));
        let t = tmax[i] * s.torque_fraction * scale;
        ocp.bounds(&tau[i], (-t, t));
        let r = rmax[i] * s.torque_fraction * scale;
        ocp.bounds(&taud[i], (-r, r));
        ocp.initial([(&q[i], s.q0[i]), (&qd[i], 0.0), (&tau[i], g0[i])]);
        ocp.final_([(&q[i], s.qf[i]), (&qd[i], 0.0), (&tau[i], gf[i])]);
        let guess = match &s.init {
            Init::Naive => Guess::Linear(s.q0[i], s.qf[i]),
            Init::Intuitive(m) => Guess::Via(vec![(0.0, s.q0[i]), (0.5, m[i]), (1.0, s.qf[i])]),
        };
        ocp.guess(&q[i], guess);
        ocp.guess(&qd[i], Guess::Constant(0.0));
        ocp.guess(&tau[i], Guess::Linear(g0[i], gf[i]));
        ocp.guess(&taud[i], Guess::Constant(0.0));
        ocp.scale(&qd[i], vmax[i]);
        ocp.scale(&tau[i], tmax[i]);
        ocp.scale(&taud[i], rmax[i]);
    }
    add_sphere_rows(&mut ocp, &q)?;
    Ok(SixAxisOcp {
        ocp,
        q,
        qd,
        qdd,
        jerk,
        torque: tau,
        torque_rate: taud,
    })
}

/// The smoothing term of (5.39)-(5.40): `mu * sum_i (jerk_i / R_i)^2`.
fn jerk_cost(jerk: &[Expr], gear: &[f64], mu: f64) -> Expr {
    let mut l = Expr::constant(0.0);
    for (j, r) in jerk.iter().zip(gear) {
        l += j.square() * (mu / (r * r));
    }
    l
}
