//! The six-axis robot carrying the flexible payload of Chapters 4 and 6, the jerk-limited
//! reference along the straight TCP line, and a simulator of the residual vibration.
//!
//! Payload (6.17): a mass-spring-damper along the tool X axis (link 6's +y, `models/README.md`
//! section 3), per unit mass
//! `r̈₁ = -c ṙ₁ - k r₁ + (ω₂² + ω₃²) r₁ - ẍ₁ + g·i` with `k = ω₀²`, `c = 2Dω₀`, `ω` the
//! tool-frame angular velocity (its components across tool X are link 6's x and z) and `ẍ₁`
//! the tool-X component of the TCP acceleration. The simulator assumes ideal tracking: the
//! robot follows the joint reference exactly (the payload does not load the robot's servo).

use crate::spatial::Vec3;
use ocp_core::ode::rk45;
use serde::{Deserialize, Serialize};

use crate::dynamics::solve_spd;
use crate::error::RoboticsError;
use crate::ik::{inverse_kinematics, IkTarget};
use crate::kinematics::{jacobian, link_motions};
use crate::model::Chain;

/// Link index of the flange (link 6) in the six-axis chain.
pub const TOOL_LINK: usize = 5;
/// The TCP in link 6 coordinates: 0.10 m beyond the flange along its normal.
pub const TCP: [f64; 3] = [0.10, 0.0, 0.0];
/// Tool pointing down (link 6's +x along -z), tool X (link 6's +y) along the base +x.
pub const TOOL_DOWN: [[f64; 3]; 3] = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]];
/// Gravity in the base frame (m/s²).
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// The payload's oscillator, per unit mass.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Payload {
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Damping ratio.
    pub zeta: f64,
}

impl Default for Payload {
    /// Section 4.4: 2.55 Hz, damping 0.04.
    fn default() -> Self {
        Payload {
            f_hz: 2.55,
            zeta: 0.04,
        }
    }
}

impl Payload {
    /// `K_p/M_p = ω₀²`.
    pub fn stiffness(&self) -> f64 {
        (2.0 * std::f64::consts::PI * self.f_hz).powi(2)
    }
    /// `C_p/M_p = 2Dω₀`.
    pub fn damping(&self) -> f64 {
        2.0 * self.zeta * 2.0 * std::f64::consts::PI * self.f_hz
    }
    /// `r̈₁` of (6.17b), generic over the scalar (numbers here, expressions in the OCP).
    pub fn deformation_acceleration<T: crate::Scalar>(
        &self,
        r: &T,
        v: &T,
        omega_perp_sq: &T,
        x1dd: &T,
        g_i: &T,
    ) -> T {
        v.clone() * (-self.damping()) - r.clone() * self.stiffness()
            + omega_perp_sq.clone() * r.clone()
            - x1dd.clone()
            + g_i.clone()
    }
}

/// A jerk-limited rest-to-rest profile of a distance (seven segments: jerk ±j, 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SCurve {
    /// Distance (m).
    pub length: f64,
    /// Segment durations (s).
    pub durations: [f64; 7],
    /// Jerk magnitude (m/s³).
    pub jerk: f64,
}

impl SCurve {
    /// The fastest profile over `length` within `v_max`, `a_max`, `jerk`.
    pub fn new(length: f64, v_max: f64, a_max: f64, jerk: f64) -> Result<SCurve, RoboticsError> {
        let all = [length, v_max, a_max, jerk];
        if !all.iter().all(|x| x.is_finite() && *x > 0.0) {
            return Err(RoboticsError::setting(
                "S-curve length, v_max, a_max, jerk",
                "positive and finite",
                format!("{length}, {v_max}, {a_max}, {jerk}"),
            ));
        }
        // Ramp times for a cruise speed v: jerk time tj, constant-acceleration time ta.
        let ramps = |v: f64| {
            if v * jerk < a_max * a_max {
                ((v / jerk).sqrt(), 0.0)
            } else {
                (a_max / jerk, v / a_max - a_max / jerk)
            }
        };
        // Distance of one ramp: average speed v/2 over 2tj + ta.
        let ramp_len = |v: f64| {
            let (tj, ta) = ramps(v);
            v * (2.0 * tj + ta) / 2.0
        };
        let mut v = v_max;
        if 2.0 * ramp_len(v) > length {
            let (mut lo, mut hi) = (0.0, v_max);
            for _ in 0..200 {
                v = 0.5 * (lo + hi);
                if 2.0 * ramp_len(v) > length {
                    hi = v;
                } else {
                    lo = v;
                }
            }
            v = lo;
        }
        let (tj, ta) = ramps(v);
        let tc = ((length - 2.0 * ramp_len(v)) / v).max(0.0);
        Ok(SCurve {
            length,
            durations: [tj, ta, tj, tc, tj, ta, tj],
            jerk,
        })
    }

    /// Total time (s).
    pub fn duration(&self) -> f64 {
        self.durations.iter().sum()
    }

    /// `(s, ṡ, s̈, s⃛)` at `t` (held at rest outside `[0, T]`).
    pub fn eval(&self, t: f64) -> [f64; 4] {
        const SIGN: [f64; 7] = [1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0];
        let (mut p, mut v, mut a) = (0.0, 0.0, 0.0);
        if t <= 0.0 {
            return [0.0; 4];
        }
        let mut rest = t;
        for (d, sg) in self.durations.iter().zip(SIGN) {
            let j = sg * self.jerk;
            let h = rest.min(*d);
            let (p1, v1, a1) = (
                p + v * h + a * h * h / 2.0 + j * h * h * h / 6.0,
                v + a * h + j * h * h / 2.0,
                a + j * h,
            );
            if rest <= *d {
                return [p1, v1, a1, j];
            }
            (p, v, a) = (p1, v1, a1);
            rest -= d;
        }
        [self.length, 0.0, 0.0, 0.0]
    }
}

/// The joint state `(q, q̇, q̈)` at a time.
pub type JointState = ([f64; 6], [f64; 6], [f64; 6]);

/// The Chapter 6 line: the TCP from `start` to `end` with the tool pointing down, along a
/// normalised arc length, converted to joint space by inverse kinematics.
#[derive(Clone, Debug)]
pub struct LineMotion {
    /// The robot.
    pub chain: Chain,
    /// TCP start (m).
    pub start: [f64; 3],
    /// TCP end (m).
    pub end: [f64; 3],
    /// Warm start of the inverse kinematics.
    pub q_init: [f64; 6],
}

impl LineMotion {
    /// The Chapter 6 example's line, (0.75, 0, 0.60) -> (1.45, 0, 0.60) m.
    pub fn chapter6(chain: Chain) -> LineMotion {
        LineMotion {
            chain,
            start: [0.75, 0.0, 0.60],
            end: [1.45, 0.0, 0.60],
            q_init: [0.0, 20.0, -20.0, 0.0, -50.0, -90.0].map(f64::to_radians),
        }
    }

    /// Length of the line (m).
    pub fn length(&self) -> f64 {
        (0..3)
            .map(|i| (self.end[i] - self.start[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// Joint state for the arc length `(s, ṡ, s̈)` in metres along the line (may leave
    /// `[0, L]`, e.g. a compensated command that overshoots). `q_guess` warm-starts the IK.
    pub fn joint_state(
        &self,
        s: [f64; 3],
        q_guess: &[f64; 6],
    ) -> Result<JointState, RoboticsError> {
        let l = self.length();
        let dir: Vec<f64> = (0..3).map(|i| (self.end[i] - self.start[i]) / l).collect();
        let target = IkTarget {
            link: TOOL_LINK,
            point: TCP,
            position: [0, 1, 2].map(|i| self.start[i] + s[0] * dir[i]),
            rotation: Some(TOOL_DOWN),
        };
        let q = inverse_kinematics(&self.chain, &target, q_guess, 1e-11, 200)?;
        let jac = jacobian(&self.chain, &q, TOOL_LINK, TCP)?;
        let rows = jac.rows(6);
        let solve = |rhs: &[f64]| -> Result<Vec<f64>, RoboticsError> {
            // Normal equations: J is square and regular along the line.
            let mut jtj = vec![vec![0.0; 6]; 6];
            let mut jtb = vec![0.0; 6];
            for r in 0..6 {
                for a in 0..6 {
                    jtb[a] += rows[r][a] * rhs[r];
                    for b in 0..6 {
                        jtj[a][b] += rows[r][a] * rows[r][b];
                    }
                }
            }
            solve_spd(&jtj, &jtb)
        };
        let mut twist = vec![0.0; 6];
        for i in 0..3 {
            twist[i] = s[1] * dir[i];
        }
        let qd = solve(&twist)?;
        // J q̈ = [a; 0] - J̇ q̇, with J̇ q̇ the point and angular accelerations at q̈ = 0.
        let m = &link_motions(&self.chain, &q, &qd, &[0.0; 6])?[TOOL_LINK];
        let bias = m.point_acceleration(TCP);
        let mut acc = vec![0.0; 6];
        for i in 0..3 {
            acc[i] = s[2] * dir[i] - bias[i];
            acc[i + 3] = -m.omega_dot[i];
        }
        let qdd = solve(&acc)?;
        let arr = |v: &[f64]| [v[0], v[1], v[2], v[3], v[4], v[5]];
        Ok((arr(&q), arr(&qd), arr(&qdd)))
    }
}

/// A joint trajectory tabulated on a uniform grid, interpolated by quintic Hermite pieces
/// (position, speed and acceleration continuous), held at rest after its end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTable {
    /// Grid spacing (s).
    pub dt: f64,
    /// `(q, q̇, q̈)` at `k dt`.
    pub states: Vec<JointState>,
}

impl JointTable {
    /// Tabulates `s(t) = (s, ṡ, s̈)` (metres along the line) every `dt` over `[0, t_end]`.
    pub fn from_line(
        line: &LineMotion,
        s: impl Fn(f64) -> [f64; 3],
        dt: f64,
        t_end: f64,
    ) -> Result<JointTable, RoboticsError> {
        if !(dt > 0.0 && t_end > 0.0) {
            return Err(RoboticsError::setting(
                "tabulation dt and t_end",
                "> 0",
                format!("{dt}, {t_end}"),
            ));
        }
        let n = (t_end / dt).ceil() as usize + 1;
        let mut states = Vec::with_capacity(n);
        let mut guess = line.q_init;
        for k in 0..n {
            let st = line.joint_state(s(k as f64 * dt), &guess)?;
            guess = st.0;
            states.push(st);
        }
        Ok(JointTable { dt, states })
    }

    /// Tabulates a joint motion `f(t) = (q, q̇, q̈)` every `dt` over `[0, t_end]` (the last
    /// sample at `t_end` itself), e.g. an optimised motion from its interpolants.
    pub fn sample(
        t_end: f64,
        dt: f64,
        f: impl Fn(f64) -> JointState,
    ) -> Result<JointTable, RoboticsError> {
        if dt.is_nan() || dt <= 0.0 {
            return Err(RoboticsError::setting("sampling interval", "> 0", dt));
        }
        let n = (t_end / dt).round() as usize + 1;
        let states = (0..n).map(|k| f((k as f64 * dt).min(t_end))).collect();
        Ok(JointTable { dt, states })
    }

    /// End time of the table (s).
    pub fn end(&self) -> f64 {
        self.dt * self.states.len().saturating_sub(1) as f64
    }

    /// `(q, q̇, q̈)` at `t`.
    pub fn at(&self, t: f64) -> JointState {
        let [q, qd, qdd, _] = self.with_jerk(t);
        (q, qd, qdd)
    }

    /// `(q, q̇, q̈, q⃛)` at `t`: the interpolant and its derivatives (the jerk is the
    /// interpolant's, piecewise quadratic, for torque-rate checks).
    pub fn with_jerk(&self, t: f64) -> [[f64; 6]; 4] {
        let n = self.states.len();
        if n == 0 {
            return [[0.0; 6]; 4];
        }
        let x = (t / self.dt).max(0.0);
        let k = x.floor() as usize;
        if k + 1 >= n {
            let q = self.states[n - 1].0;
            return [q, [0.0; 6], [0.0; 6], [0.0; 6]];
        }
        let (a, b) = (&self.states[k], &self.states[k + 1]);
        let h = self.dt;
        let u = x - k as f64;
        let mut out = [[0.0; 6]; 4];
        for i in 0..6 {
            let d = quintic(
                [a.0[i], a.1[i] * h, a.2[i] * h * h],
                [b.0[i], b.1[i] * h, b.2[i] * h * h],
                u,
            );
            for (j, dj) in d.iter().enumerate() {
                out[j][i] = dj / h.powi(j as i32);
            }
        }
        out
    }
}

/// Quintic Hermite on `[0, 1]` from `(p, p', p'')` at both ends: value and three derivatives.
fn quintic(a: [f64; 3], b: [f64; 3], u: f64) -> [f64; 4] {
    let (p0, v0, a0) = (a[0], a[1], a[2]);
    let (p1, v1, a1) = (b[0], b[1], b[2]);
    let c3 = 10.0 * (p1 - p0) - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
    let c4 = -15.0 * (p1 - p0) + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
    let c5 = 6.0 * (p1 - p0) - 3.0 * (v0 + v1) - 0.5 * a0 + 0.5 * a1;
    let c = [p0, v0, a0 / 2.0, c3, c4, c5];
    let mut out = [0.0; 4];
    for (k, ck) in c.iter().enumerate() {
        // d^j/du^j u^k = k!/(k-j)! u^(k-j)
        let mut f = 1.0;
        for (j, o) in out.iter_mut().enumerate().take(k + 1) {
            *o += ck * f * u.powi((k - j) as i32);
            f *= (k - j) as f64;
        }
    }
    out
}

/// What the payload and the path constraints (6.21) need from the robot at `(q, q̇, q̈)`.
#[derive(Clone, Debug)]
pub struct ToolInputs<T> {
    /// Tool-X component of the TCP acceleration `ẍ₁`.
    pub x1dd: T,
    /// `ω₂² + ω₃²`: the tool-frame angular velocity across tool X, squared.
    pub omega_perp_sq: T,
    /// `g·i`: gravity along tool X.
    pub g_i: T,
    /// Tool-frame angular velocity (link 6 coordinates).
    pub omega: Vec3<T>,
    /// TCP velocity in the base frame.
    pub velocity: Vec3<T>,
}

/// The robot's inputs to (6.17b), generic over the scalar (numbers for the simulator,
/// expressions for the OCP).
pub fn tool_inputs<T: crate::Scalar>(
    chain: &Chain,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> Result<ToolInputs<T>, RoboticsError> {
    let m = &link_motions(chain, q, qd, qdd)?[TOOL_LINK];
    let rot = &m.pose.rot;
    let acc = rot.tmul_vec(&m.point_acceleration(TCP));
    let omega = m.omega_local();
    let g = rot.tmul_vec(&Vec3::from_f64(GRAVITY));
    // Tool X is link 6's +y; across it are link 6's x and z.
    Ok(ToolInputs {
        x1dd: acc.y.clone(),
        omega_perp_sq: omega.x.clone() * omega.x.clone() + omega.z.clone() * omega.z.clone(),
        g_i: g.y.clone(),
        velocity: m.point_velocity(TCP),
        omega,
    })
}

/// The robot's tool-frame inputs of (6.17b) at a joint state: `(ẍ₁, ω₂² + ω₃², g·i)`.
pub fn payload_inputs(chain: &Chain, st: &JointState) -> Result<[f64; 3], RoboticsError> {
    let t = tool_inputs(chain, &st.0, &st.1, &st.2)?;
    Ok([t.x1dd, t.omega_perp_sq, t.g_i])
}

/// Simulator settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimSettings {
    /// Relative tolerance of the Dormand–Prince integrator.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Sampling interval of the output (s).
    pub sample: f64,
    /// How long to simulate after the motion ends (s).
    pub after: f64,
    /// Settling threshold on the tip acceleration (m/s²).
    pub settle_threshold: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            rtol: 1e-8,
            atol: 1e-10,
            sample: 2e-3,
            after: 2.0,
            settle_threshold: 0.05,
        }
    }
}

/// What a simulation measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimResult {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Deformation `r₁` (m).
    pub r: Vec<f64>,
    /// Deformation rate `ṙ₁` (m/s).
    pub v: Vec<f64>,
    /// Tool-X acceleration of the robot's TCP `ẍ₁` (m/s²).
    pub x1dd: Vec<f64>,
    /// Tool-X tip acceleration `ẍ₁ + r̈₁ - r₁(ω₂² + ω₃²)` (6.12) (m/s²).
    pub tip_accel: Vec<f64>,
    /// End of the motion (s).
    pub motion_time: f64,
    /// Largest |tip acceleration| after the motion (m/s²).
    pub residual_tip_accel: f64,
    /// Largest |r₁| after the motion (m).
    pub residual_deformation: f64,
    /// Time after the motion end until |tip acceleration| stays below the threshold (s).
    pub settling_time: f64,
    /// Accepted integrator steps.
    pub steps: usize,
}

/// Simulates the payload driven by the robot following `reference` exactly, from rest, up to
/// `motion_time + after`; the measures after `motion_time`.
pub fn simulate(
    chain: &Chain,
    payload: &Payload,
    reference: impl Fn(f64) -> JointState,
    motion_time: f64,
    s: &SimSettings,
) -> Result<SimResult, RoboticsError> {
    if !(s.sample > 0.0 && s.after >= 0.0 && s.rtol > 0.0 && s.atol > 0.0 && motion_time >= 0.0) {
        return Err(RoboticsError::setting(
            "simulation settings and motion time",
            "positive",
            format!("{s:?}, {motion_time}"),
        ));
    }
    let t_end = motion_time + s.after;
    let n = (t_end / s.sample).ceil() as usize + 1;
    let mut out = SimResult {
        t: Vec::with_capacity(n),
        r: Vec::with_capacity(n),
        v: Vec::with_capacity(n),
        x1dd: Vec::with_capacity(n),
        tip_accel: Vec::with_capacity(n),
        motion_time,
        residual_tip_accel: 0.0,
        residual_deformation: 0.0,
        settling_time: 0.0,
        steps: 0,
    };
    let mut x = vec![0.0, 0.0];
    let mut err = None;
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| match payload_inputs(chain, &reference(t)) {
        Ok([a, w2, g]) => {
            dx[0] = x[1];
            dx[1] = payload.deformation_acceleration(&x[0], &x[1], &w2, &a, &g);
        }
        Err(e) => {
            err = Some(e);
            dx[0] = f64::NAN;
            dx[1] = f64::NAN;
        }
    };
    let mut last_above = motion_time;
    for k in 0..n {
        let t = k as f64 * s.sample;
        let [a, w2, g] = payload_inputs(chain, &reference(t))?;
        let rdd = payload.deformation_acceleration(&x[0], &x[1], &w2, &a, &g);
        let tip = a + rdd - x[0] * w2;
        out.t.push(t);
        out.r.push(x[0]);
        out.v.push(x[1]);
        out.x1dd.push(a);
        out.tip_accel.push(tip);
        if t >= motion_time {
            out.residual_tip_accel = out.residual_tip_accel.max(tip.abs());
            out.residual_deformation = out.residual_deformation.max(x[0].abs());
            if tip.abs() > s.settle_threshold {
                last_above = t;
            }
        }
        if k + 1 < n {
            let Some((xn, steps)) = rk45(&mut rhs, t, t + s.sample, &x, s.rtol, s.atol) else {
                return Err(err.take().unwrap_or(RoboticsError::Integration { t }));
            };
            x = xn;
            out.steps += steps;
        }
    }
    out.settling_time = last_above - motion_time;
    Ok(out)
}
