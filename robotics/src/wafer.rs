//! The wafer-handling robot's time-optimal problem (5.33)-(5.36) as an `ocp-core` model.
//!
//! State `(q, q̇, q̈)` (9), control the jerk `q⃛` (3), dynamics (5.35) (a triple integrator),
//! cost `t_f` (5.33); path constraints: joint speed, acceleration and jerk bounds
//! (5.36a)-(5.36c) as variable bounds, the wafer-centre acceleration (5.36d), the whole robot
//! spheres inside the workspace (5.36e) and clear of the corner spheres (5.36f) (squared
//! distances, see [`crate::collision`]); rest to rest between two ports (5.11). Initial guess
//! as the thesis: positions linear between the ports, zero rates, `t_f = 10 s`.

use ocp_ad::Expr;
use ocp_core::{Guess, Ocp};
use serde::Serialize;

use crate::error::RoboticsError;
use crate::models::{
    wafer_acceleration, wafer_robot, wafer_spheres, WAFER_LIMITS, WAFER_PORT_LEFT,
    WAFER_PORT_LOWER, WAFER_PORT_RIGHT,
};

/// The thesis's test cases: 1 to the right port, 2 to the left, both from the lower port.
pub fn wafer_case(case: u8) -> Result<([f64; 3], [f64; 3]), RoboticsError> {
    match case {
        1 => Ok((WAFER_PORT_LOWER, WAFER_PORT_RIGHT)),
        2 => Ok((WAFER_PORT_LOWER, WAFER_PORT_LEFT)),
        _ => Err(RoboticsError::UnknownWaferCase(case)),
    }
}

/// The model and its symbols.
#[derive(Debug, Clone)]
pub struct WaferOcp {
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
}

/// The problem from `q0` to `qf`; `margin ∈ [0, 1)` tightens every limit to `(1 - margin)`
/// of Table 5.1 (the thesis's remedy for violations between knots).
pub fn wafer_ocp(q0: [f64; 3], qf: [f64; 3], margin: f64) -> Result<WaferOcp, RoboticsError> {
    if !(0.0..1.0).contains(&margin) {
        return Err(RoboticsError::setting("margin", "in [0, 1)", margin));
    }
    let scale = 1.0 - margin;
    let lim = WAFER_LIMITS;
    let mut ocp = Ocp::new("wafer");
    let q: Vec<Expr> = (1..=3).map(|i| ocp.state(&format!("q{i}"))).collect();
    let qd: Vec<Expr> = (1..=3).map(|i| ocp.state(&format!("qd{i}"))).collect();
    let qdd: Vec<Expr> = (1..=3).map(|i| ocp.state(&format!("qdd{i}"))).collect();
    let jerk: Vec<Expr> = (1..=3).map(|i| ocp.control(&format!("jerk{i}"))).collect();
    ocp.free_final_time((0.1, 20.0), 10.0);
    let tf = ocp.final_time();
    ocp.minimize(tf);
    ocp.dynamics(
        qd.iter()
            .chain(&qdd)
            .chain(&jerk)
            .cloned()
            .collect::<Vec<_>>(),
    );
    for i in 0..3 {
        let (v, a, j) = (
            lim.velocity[i] * scale,
            lim.acceleration[i] * scale,
            lim.jerk[i] * scale,
        );
        ocp.bounds(&qd[i], (-v, v));
        ocp.bounds(&qdd[i], (-a, a));
        ocp.bounds(&jerk[i], (-j, j));
        ocp.initial([(&q[i], q0[i]), (&qd[i], 0.0), (&qdd[i], 0.0)]);
        ocp.final_([(&q[i], qf[i]), (&qd[i], 0.0), (&qdd[i], 0.0)]);
        ocp.guess(&q[i], Guess::Linear(q0[i], qf[i]));
        ocp.guess(&qd[i], Guess::Constant(0.0));
        ocp.guess(&qdd[i], Guess::Constant(0.0));
        ocp.guess(&jerk[i], Guess::Constant(0.0));
        // Typical magnitudes, so the NLP sees numbers of order one.
        ocp.scale(&qd[i], lim.velocity[i]);
        ocp.scale(&qdd[i], lim.acceleration[i]);
        ocp.scale(&jerk[i], lim.jerk[i]);
    }
    let acc = wafer_acceleration(&q, &qd, &qdd)?;
    let aw = lim.wafer_acceleration * scale;
    for (axis, e) in [("x", &acc.x), ("y", &acc.y)] {
        ocp.path(e, (-aw, aw))
            .named(&format!("wafer acceleration {axis}"));
    }
    let chain = wafer_robot();
    wafer_spheres()
        .constraints(&chain, &q)?
        .add_as_path(&mut ocp);
    Ok(WaferOcp {
        ocp,
        q,
        qd,
        qdd,
        jerk,
    })
}

/// Peak ratios `max |value| / limit` over a dense sampling (Table 5.1 limits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Peaks {
    /// Joint speed.
    pub joint_velocity_ratio: f64,
    /// Joint acceleration.
    pub joint_acceleration_ratio: f64,
    /// Joint jerk.
    pub joint_jerk_ratio: f64,
    /// Wafer-centre acceleration (x or y).
    pub wafer_acceleration_ratio: f64,
}

/// A wafer-robot motion sampled densely and checked with this crate's own functions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DenseCheck {
    /// Peak ratios against Table 5.1.
    pub peak: Peaks,
    /// Smallest surface distance between a robot sphere and a corner sphere or a wall (m).
    pub min_clearance_m: f64,
    /// Sample times.
    pub t: Vec<f64>,
    /// Joint positions, velocities, accelerations and jerks at the samples (`[k][i]`).
    pub q: Vec<[f64; 3]>,
    /// Joint speeds.
    pub qd: Vec<[f64; 3]>,
    /// Joint accelerations.
    pub qdd: Vec<[f64; 3]>,
    /// Joint jerks.
    pub jerk: Vec<[f64; 3]>,
    /// Wafer-centre position (x, y).
    pub wafer: Vec<[f64; 2]>,
    /// Wafer-centre acceleration (x, y).
    pub wafer_acceleration: Vec<[f64; 2]>,
}

/// Samples `f(t) -> (q, q̇, q̈, q⃛)` at `n + 1` equally spaced times on `[0, tf]` and checks
/// the limits and clearances.
pub fn check_dense(
    tf: f64,
    n: usize,
    f: &dyn Fn(f64) -> [[f64; 3]; 4],
) -> Result<DenseCheck, RoboticsError> {
    let chain = wafer_robot();
    let spheres = wafer_spheres();
    let lim = WAFER_LIMITS;
    let mut c = DenseCheck {
        peak: Peaks::default(),
        min_clearance_m: f64::INFINITY,
        t: Vec::new(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        jerk: Vec::new(),
        wafer: Vec::new(),
        wafer_acceleration: Vec::new(),
    };
    for k in 0..=n {
        let t = tf * k as f64 / n as f64;
        let [q, qd, qdd, jerk] = f(t);
        for i in 0..3 {
            let p = &mut c.peak;
            p.joint_velocity_ratio = p.joint_velocity_ratio.max(qd[i].abs() / lim.velocity[i]);
            p.joint_acceleration_ratio = p
                .joint_acceleration_ratio
                .max(qdd[i].abs() / lim.acceleration[i]);
            p.joint_jerk_ratio = p.joint_jerk_ratio.max(jerk[i].abs() / lim.jerk[i]);
        }
        let a = wafer_acceleration(&q, &qd, &qdd)?;
        c.peak.wafer_acceleration_ratio = c
            .peak
            .wafer_acceleration_ratio
            .max(a.x.abs().max(a.y.abs()) / lim.wafer_acceleration);
        c.min_clearance_m = c.min_clearance_m.min(spheres.clearances(&chain, &q)?.min());
        let w = crate::models::wafer_centre(&q)?;
        c.t.push(t);
        c.q.push(q);
        c.qd.push(qd);
        c.qdd.push(qdd);
        c.jerk.push(jerk);
        c.wafer.push([w.x, w.y]);
        c.wafer_acceleration.push([a.x, a.y]);
    }
    Ok(c)
}
