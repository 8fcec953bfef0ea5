//! `thesis control`, Chapter 2: trajectory tracking of the flexible-joint 6-axis robot
//! ([`robotics::flexjoint`]) by (a) the benchmark, nominal rigid-body torque feedforward with a
//! PID, (b) backstepping (2.6a)-(2.6b) with the exact and with the nominal model, and (c) the
//! neuroadaptive controller (2.7)-(2.10) ([`crate::control_rbf`]); the Chapter 3 part is
//! [`crate::control_settle`].
//!
//! The time derivatives in `h`: `q̈` comes from the controller's model (its forward dynamics
//! at the measured state), `ẏ_d` from our AD (`f` evaluated on dual numbers along
//! `(q̇, q̈, q⃛_d, ...)`), never from finite differences. The reference is joint-space, built
//! from 9th-order rest-to-rest polynomials, so `q_d` has continuous derivatives to the fourth.

// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

use ocp_ad::Dual;
use robotics::dynamics::{forward_dynamics, gravity_torques, mass_matrix, rnea};
use robotics::flexjoint::sim::{simulate, tcp_position, Controller, Measurement, SimSettings};
use robotics::flexjoint::{FlexPlant, JOINTS, REFERENCE_POSE, TCP_POINT};
use robotics::kinematics::link_motions;
use robotics::{RoboticsError, Scalar};
use serde::Serialize;

use crate::control_rbf::Rbf;
use crate::error::Result;

/// Coefficients of the 9th-order rest-to-rest polynomial `s(τ)`, `s(0) = 0`, `s(1) = 1`, with
/// its first four derivatives zero at both ends.
const S9: [f64; 10] = [0.0, 0.0, 0.0, 0.0, 0.0, 126.0, -420.0, 540.0, -315.0, 70.0];

/// The `n`-th derivative of `s(τ)` at `τ ∈ [0, 1]`.
fn s9(tau: f64, n: usize) -> f64 {
    let tau = tau.clamp(0.0, 1.0);
    let mut v = 0.0;
    for (k, &c) in S9.iter().enumerate().skip(n) {
        let fall: f64 = (k - n + 1..=k).map(|x| x as f64).product();
        v += c * fall * tau.powi((k - n) as i32);
    }
    v
}

/// A joint-space reference: holds, and rest-to-rest moves by the 9th-order polynomial.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// Start pose (rad).
    pub start: Vec<f64>,
    /// `(t0, t1, from, to)`: a move between two poses; the pose is held between moves.
    pub moves: Vec<(f64, f64, Vec<f64>, Vec<f64>)>,
    /// Duration (s).
    pub duration: f64,
}

impl Reference {
    /// Chapter 2's reference (Figs. 2.3-2.4 analogue): from [`REFERENCE_POSE`] out by
    /// (0.8, 0.4, -0.4, 1.0, 0.8, 1.2) rad in 0.8 s and back in 0.8 s, with 0.2 s holds.
    pub fn chapter2() -> Reference {
        let a = REFERENCE_POSE.to_vec();
        let d = [0.8, 0.4, -0.4, 1.0, 0.8, 1.2];
        let b: Vec<f64> = a.iter().zip(d).map(|(a, d)| a + d).collect();
        Reference {
            start: a.clone(),
            moves: vec![(0.2, 1.0, a.clone(), b.clone()), (1.2, 2.0, b, a)],
            duration: 2.4,
        }
    }

    /// `q_d` and its first four time derivatives at `t`: `[q, q̇, q̈, q⃛, q⁗]`.
    pub fn at(&self, t: f64) -> [Vec<f64>; 5] {
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; JOINTS]);
        out[0] = self.start.clone();
        for (t0, t1, from, to) in &self.moves {
            if t < *t0 {
                break;
            }
            let len = t1 - t0;
            let tau = (t - t0) / len;
            for n in 0..5 {
                let sn = s9(tau, n) / len.powi(n as i32);
                for i in 0..JOINTS {
                    if n == 0 {
                        out[0][i] = from[i] + (to[i] - from[i]) * sn;
                    } else if t <= *t1 {
                        out[n][i] = (to[i] - from[i]) * sn;
                    }
                }
            }
        }
        out
    }
}

/// The TCP's position, velocity and acceleration along `(q, q̇, q̈)`.
pub fn tcp_motion(plant: &FlexPlant, d: &[Vec<f64>; 5]) -> Result<[[f64; 3]; 3]> {
    let m = &link_motions(&plant.chain, &d[0], &d[1], &d[2])?[JOINTS - 1];
    let p = m.pose.apply(&robotics::spatial::Vec3::from_f64(TCP_POINT));
    let v = m.point_velocity(TCP_POINT);
    let a = m.point_acceleration(TCP_POINT);
    Ok([[p.x, p.y, p.z], [v.x, v.y, v.z], [a.x, a.y, a.z]])
}

/// `f = M(q) a + C(q, q̇) w + G(q) - d_ℓ(θ)` of (2.6a), with `C(q, q̇) w` from two RNEA passes
/// (the Christoffel `C` is the polarisation of `c(v) = C(q, v) v`).
fn f_term<T: Scalar>(
    p: &FlexPlant,
    q: &[T],
    qd: &[T],
    a: &[T],
    w: &[T],
    th: &[T],
) -> std::result::Result<Vec<T>, RoboticsError> {
    let z = vec![T::zero(); JOINTS];
    let ma = rnea(&p.chain, q, &z, a, false)?;
    let plus: Vec<T> = qd
        .iter()
        .zip(w)
        .map(|(a, b)| a.clone() + b.clone())
        .collect();
    let minus: Vec<T> = qd
        .iter()
        .zip(w)
        .map(|(a, b)| a.clone() - b.clone())
        .collect();
    let cp = rnea(&p.chain, q, &plus, &z, false)?;
    let cm = rnea(&p.chain, q, &minus, &z, false)?;
    let g = gravity_torques(&p.chain, q)?;
    let (dl, _) = p.disturbances(th, &z);
    Ok((0..JOINTS)
        .map(|i| {
            ma[i].clone() + (cp[i].clone() - cm[i].clone()) * 0.25 + g[i].clone() - dl[i].clone()
        })
        .collect())
}

/// Gains of the backstepping controllers: `K_p = kp I`, `K_r = kr M_ii(q_ref)`,
/// `K_s = ks A` (per joint, so each loop has the rate `kr` or `ks` in 1/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BacksteppingGains {
    /// `K_p` (1/s).
    pub kp: f64,
    /// Rate of the `r` loop (1/s).
    pub kr: f64,
    /// Rate of the `s` loop (1/s).
    pub ks: f64,
}

impl Default for BacksteppingGains {
    fn default() -> Self {
        BacksteppingGains {
            kp: 30.0,
            kr: 40.0,
            ks: 150.0,
        }
    }
}

/// One logged sample of a backstepping run.
#[derive(Clone, Debug, PartialEq)]
pub struct BsSample {
    /// The augmented state X (2.8): `(q_d, q̇_d, q̈_d, q, q̇, R⁻¹θ, R⁻¹θ̇)`.
    pub x: Vec<f64>,
    /// The Lyapunov function `L = ½ rᵀ M r + ½ sᵀ A s` with the controller's model.
    pub lyapunov: f64,
}

/// The network part of the neuroadaptive controller: RBF features, weights, gains.
#[derive(Clone, Debug)]
pub struct Adaptive {
    /// The RBF network (centres and widths from iteration 1).
    pub rbf: Rbf,
    /// `W_1` (U x N).
    pub w1: Vec<Vec<f64>>,
    /// `W_2` (U x N).
    pub w2: Vec<Vec<f64>>,
    /// `F_1 = f1 I`, `F_2 = f2 I`.
    pub f: [f64; 2],
    /// `κ_1, κ_2`.
    pub kappa: [f64; 2],
    /// Per-joint scales of `κ_1`, `κ_2`: `√M_ii(q_ref)` and `√A_i`, so every joint's
    /// adaptation has the same rate (a diagonal `κ`; the Lyapunov argument of Section 2.4
    /// holds column by column).
    pub joint_scale: [Vec<f64>; 2],
    /// `γ_1, γ_2`.
    pub gamma: [f64; 2],
    /// Largest Frobenius norms of `W_1`, `W_2` over the run.
    pub max_norm: [f64; 2],
}

/// Backstepping (2.6a)-(2.6b) with the controller's `model`, optionally with the RBF
/// auxiliary model (2.7)-(2.10).
pub struct Backstepping {
    /// The model the controller uses (the true plant: "exact"; the nominal one otherwise).
    pub model: FlexPlant,
    /// The reference.
    pub reference: Reference,
    /// Gains.
    pub gains: BacksteppingGains,
    /// The auxiliary network, if any.
    pub adaptive: Option<Adaptive>,
    /// Controller sample period (s), for the weight update.
    pub sample: f64,
    /// The log, one entry per sample.
    pub log: Vec<BsSample>,
    m_ref: Vec<f64>,
    last_tau: Vec<f64>,
}

impl Backstepping {
    /// A backstepping controller on `model` tracking `reference`.
    pub fn new(
        model: FlexPlant,
        reference: Reference,
        gains: BacksteppingGains,
    ) -> Result<Backstepping> {
        let m = mass_matrix(&model.chain, &REFERENCE_POSE)?;
        let last_tau = model.holding_torque(&model.rest_state(&reference.start)?);
        Ok(Backstepping {
            model,
            reference,
            gains,
            adaptive: None,
            sample: 1e-3,
            log: Vec::new(),
            m_ref: (0..JOINTS).map(|i| m[i][i]).collect(),
            last_tau,
        })
    }
}

impl Controller for Backstepping {
    fn torque(&mut self, m: &Measurement<'_>) -> std::result::Result<Vec<f64>, RoboticsError> {
        let p = &self.model;
        let g = self.gains;
        let d = self.reference.at(m.t);
        let (q, qd, th, thd) = (m.q, m.qd, m.theta, m.thetad);
        let e: Vec<f64> = (0..JOINTS).map(|i| d[0][i] - q[i]).collect();
        let ed: Vec<f64> = (0..JOINTS).map(|i| d[1][i] - qd[i]).collect();
        let r: Vec<f64> = (0..JOINTS).map(|i| ed[i] + g.kp * e[i]).collect();
        let y = p.transmission(q, qd, th, thd);
        let (dl, dm) = p.disturbances(th, thd);
        let link: Vec<f64> = (0..JOINTS).map(|i| y[i] + dl[i]).collect();
        let qdd = forward_dynamics(&p.chain, q, qd, &link)?;
        let edd: Vec<f64> = (0..JOINTS).map(|i| d[2][i] - qdd[i]).collect();
        // f on dual numbers: value f, derivative ḟ along the motion.
        let dual = |v: &[f64], dv: &[f64]| -> Vec<Dual> {
            v.iter().zip(dv).map(|(a, b)| Dual::new(*a, *b)).collect()
        };
        let a: Vec<f64> = (0..JOINTS).map(|i| d[2][i] + g.kp * ed[i]).collect();
        let ad: Vec<f64> = (0..JOINTS).map(|i| d[3][i] + g.kp * edd[i]).collect();
        let w: Vec<f64> = (0..JOINTS).map(|i| d[1][i] + g.kp * e[i]).collect();
        let wd: Vec<f64> = (0..JOINTS).map(|i| d[2][i] + g.kp * ed[i]).collect();
        let f = f_term(
            p,
            &dual(q, qd),
            &dual(qd, &qdd),
            &dual(&a, &ad),
            &dual(&w, &wd),
            &dual(th, thd),
        )?;
        let rd: Vec<f64> = (0..JOINTS).map(|i| edd[i] + g.kp * ed[i]).collect();
        let kr: Vec<f64> = self.m_ref.iter().map(|mi| g.kr * mi).collect();
        let amat: Vec<f64> = (0..JOINTS)
            .map(|i| p.rotor[i] * p.gear[i] / p.damping[i])
            .collect();
        let mut yd: Vec<f64> = (0..JOINTS).map(|i| f[i].re + kr[i] * r[i]).collect();
        let mut ydd: Vec<f64> = (0..JOINTS).map(|i| f[i].du + kr[i] * rd[i]).collect();
        let x = augmented(&d, q, qd, th, thd, &p.gear);
        let mut net = [0.0; JOINTS];
        if let Some(ad) = &mut self.adaptive {
            // Ẋ from the reference and the model: (q̇_d, q̈_d, q⃛_d, q̇, q̈, R⁻¹θ̇, R⁻¹θ̈) with
            // θ̈ under the torque held since the last sample.
            let mut xd = Vec::with_capacity(7 * JOINTS);
            xd.extend_from_slice(&d[1]);
            xd.extend_from_slice(&d[2]);
            xd.extend_from_slice(&d[3]);
            xd.extend_from_slice(qd);
            xd.extend_from_slice(&qdd);
            xd.extend((0..JOINTS).map(|i| thd[i] / p.gear[i]));
            xd.extend(
                (0..JOINTS).map(|i| {
                    (self.last_tau[i] + dm[i] - y[i] / p.gear[i]) / (p.rotor[i] * p.gear[i])
                }),
            );
            let (ph, phd) = ad.rbf.features_with_rate(&x, &xd);
            let dt = self.sample;
            for i in 0..JOINTS {
                let (k1, k2) = (
                    ad.kappa[0] * ad.joint_scale[0][i],
                    ad.kappa[1] * ad.joint_scale[1][i],
                );
                let mut w1dot = vec![0.0; ph.len()];
                for (u, fu) in ph.iter().enumerate() {
                    w1dot[u] = ad.f[0] * (k1 * fu * r[i] - ad.gamma[0] * ad.w1[u][i]);
                }
                // f̂ and its rate d(κ W₁ᵀΦ)/dt = κ (Ẇ₁ᵀΦ + W₁ᵀΦ̇) join y_d and ẏ_d.
                let fhat: f64 = ph.iter().zip(&ad.w1).map(|(f, w)| f * w[i]).sum();
                let fhat_rate: f64 = (0..ph.len())
                    .map(|u| w1dot[u] * ph[u] + ad.w1[u][i] * phd[u])
                    .sum();
                yd[i] += k1 * fhat;
                ydd[i] += k1 * fhat_rate;
                let s_i = yd[i] - y[i];
                net[i] = k2 * ph.iter().zip(&ad.w2).map(|(f, w)| f * w[i]).sum::<f64>();
                // (2.10a)-(2.10b), explicit Euler at the sample rate.
                for u in 0..ph.len() {
                    let w2 = ad.w2[u][i];
                    ad.w1[u][i] += dt * w1dot[u];
                    ad.w2[u][i] += dt * ad.f[1] * (k2 * ph[u] * s_i - ad.gamma[1] * w2);
                }
            }
            let norm = |w: &Vec<Vec<f64>>| w.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
            ad.max_norm[0] = ad.max_norm[0].max(norm(&ad.w1));
            ad.max_norm[1] = ad.max_norm[1].max(norm(&ad.w2));
        }
        let s: Vec<f64> = (0..JOINTS).map(|i| yd[i] - y[i]).collect();
        let tau: Vec<f64> = (0..JOINTS)
            .map(|i| {
                let h = amat[i] * (ydd[i] - p.stiffness[i] * (thd[i] / p.gear[i] - qd[i]))
                    + p.rotor[i] * p.gear[i] * qdd[i]
                    + y[i] / p.gear[i]
                    - dm[i];
                h + net[i] + r[i] + g.ks * amat[i] * s[i]
            })
            .collect();
        self.last_tau = tau.clone();
        let mm = mass_matrix(&p.chain, q)?;
        let mut lyap = 0.0;
        for i in 0..JOINTS {
            for j in 0..JOINTS {
                lyap += 0.5 * r[i] * mm[i][j] * r[j];
            }
            lyap += 0.5 * amat[i] * s[i] * s[i];
        }
        self.log.push(BsSample { x, lyapunov: lyap });
        Ok(tau)
    }
}

/// The augmented state X of (2.8): `(q_d, q̇_d, q̈_d, q, q̇, R⁻¹θ, R⁻¹θ̇)`, 42 values.
pub fn augmented(
    d: &[Vec<f64>; 5],
    q: &[f64],
    qd: &[f64],
    th: &[f64],
    thd: &[f64],
    gear: &[f64],
) -> Vec<f64> {
    let mut x = Vec::with_capacity(7 * JOINTS);
    x.extend_from_slice(&d[0]);
    x.extend_from_slice(&d[1]);
    x.extend_from_slice(&d[2]);
    x.extend_from_slice(q);
    x.extend_from_slice(qd);
    x.extend(th.iter().zip(gear).map(|(t, r)| t / r));
    x.extend(thd.iter().zip(gear).map(|(t, r)| t / r));
    x
}

/// PID gains of the benchmark per joint: `K_P = m ω²`, `K_D = 2 ζ m ω`, `K_I = K_P ω / 4`
/// with `m = M_ii(q_ref) + R² J_m`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PidTuning {
    /// Bandwidth ω (rad/s).
    pub omega: f64,
    /// Damping ζ.
    pub zeta: f64,
}

/// The benchmark (Section 2.5): `τ = R⁻¹[(M_n(q_d) + J_mn R²) q̈_d + C_n(q_d, q̇_d) q̇_d +
/// G_n(q_d) + K_P e + K_D ė + K_I ∫e]`, `e = q_d - q` (the same link measurement as the
/// backstepping controllers).
pub struct FeedforwardPid {
    /// The nominal model.
    pub model: FlexPlant,
    /// The reference.
    pub reference: Reference,
    /// Gains (per joint).
    pub kp: Vec<f64>,
    /// Derivative gains.
    pub kd: Vec<f64>,
    /// Integral gains.
    pub ki: Vec<f64>,
    integral: Vec<f64>,
    sample: f64,
}

impl FeedforwardPid {
    /// The benchmark on the nominal `model` with the tuning `t`.
    pub fn new(model: FlexPlant, reference: Reference, t: PidTuning) -> Result<FeedforwardPid> {
        let m = mass_matrix(&model.chain, &REFERENCE_POSE)?;
        let mi: Vec<f64> = (0..JOINTS)
            .map(|i| m[i][i] + model.gear[i] * model.gear[i] * model.rotor[i])
            .collect();
        Ok(FeedforwardPid {
            kp: mi.iter().map(|m| m * t.omega * t.omega).collect(),
            kd: mi.iter().map(|m| 2.0 * t.zeta * m * t.omega).collect(),
            ki: mi.iter().map(|m| m * t.omega.powi(3) / 4.0).collect(),
            model,
            reference,
            integral: vec![0.0; JOINTS],
            sample: 1e-3,
        })
    }
}

impl Controller for FeedforwardPid {
    fn torque(&mut self, m: &Measurement<'_>) -> std::result::Result<Vec<f64>, RoboticsError> {
        let p = &self.model;
        let d = self.reference.at(m.t);
        let ff = rnea(&p.chain, &d[0], &d[1], &d[2], true)?;
        Ok((0..JOINTS)
            .map(|i| {
                let e = d[0][i] - m.q[i];
                let ed = d[1][i] - m.qd[i];
                self.integral[i] += e * self.sample;
                let r2j = p.gear[i] * p.gear[i] * p.rotor[i];
                (ff[i]
                    + r2j * d[2][i]
                    + self.kp[i] * e
                    + self.kd[i] * ed
                    + self.ki[i] * self.integral[i])
                    / p.gear[i]
            })
            .collect())
    }
}

/// Cartesian tracking errors of one controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axes {
    /// X (mm).
    pub x: f64,
    /// Y (mm).
    pub y: f64,
    /// Z (mm).
    pub z: f64,
}

/// One controller's result in the JSON.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControllerReport {
    /// `feedforward_pid`, `backstepping_exact`, `backstepping_nominal` or `neuroadaptive`.
    pub name: String,
    /// RMS TCP error per axis (mm).
    pub rms_error_mm: Axes,
    /// Largest |TCP error| per axis (mm).
    pub max_error_mm: Axes,
    /// Largest |TCP error| (mm).
    pub max_error_norm_mm: f64,
    /// Largest |R τ_m| / Table 5.2 torque limit over joints and time.
    pub peak_motor_torque_ratio: f64,
}

/// A tracking run: the report and the TCP error history `[t][axis]` (mm).
#[derive(Clone, Debug)]
pub struct TrackingRun {
    /// The summary.
    pub report: ControllerReport,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// TCP error (measured - desired) per sample (mm).
    pub error_mm: Vec<[f64; 3]>,
}

/// Simulates `controller` on `plant` along `reference` from rest at its start.
pub fn track(
    name: &str,
    plant: &FlexPlant,
    controller: &mut dyn Controller,
    reference: &Reference,
    torque_limits: &[f64],
) -> Result<TrackingRun> {
    let x0 = plant.rest_state(&reference.start)?;
    let s = SimSettings {
        duration: reference.duration,
        ..SimSettings::default()
    };
    let trace = simulate(plant, controller, &x0, &s)?;
    let mut err = Vec::with_capacity(trace.t.len());
    for (t, p) in trace.t.iter().zip(&trace.tcp) {
        let pd = tcp_position(plant, &reference.at(*t)[0])?;
        err.push([0, 1, 2].map(|i| 1e3 * (p[i] - pd[i])));
    }
    let n = err.len() as f64;
    let rms = |i: usize| (err.iter().map(|e| e[i] * e[i]).sum::<f64>() / n).sqrt();
    let max = |i: usize| err.iter().fold(0.0f64, |m, e| m.max(e[i].abs()));
    let norm = err.iter().fold(0.0f64, |m, e| {
        m.max((e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt())
    });
    let peak = trace.tau.iter().fold(0.0f64, |m, tau| {
        (0..JOINTS).fold(m, |m, i| {
            m.max((plant.gear[i] * tau[i]).abs() / torque_limits[i])
        })
    });
    Ok(TrackingRun {
        report: ControllerReport {
            name: name.into(),
            rms_error_mm: Axes {
                x: rms(0),
                y: rms(1),
                z: rms(2),
            },
            max_error_mm: Axes {
                x: max(0),
                y: max(1),
                z: max(2),
            },
            max_error_norm_mm: norm,
            peak_motor_torque_ratio: peak,
        },
        t: trace.t,
        error_mm: err,
    })
}

/// Settings of the neuroadaptive controller (2.7)-(2.10).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct NeuroSettings {
    /// Neurons U.
    pub neurons: usize,
    /// Principal components k.
    pub pca_components: usize,
    /// `F_1 = f1 I`, `F_2 = f2 I`.
    pub f: [f64; 2],
    /// `κ_1, κ_2`.
    pub kappa: [f64; 2],
    /// `γ_1, γ_2`.
    pub gamma: [f64; 2],
}

impl Default for NeuroSettings {
    fn default() -> Self {
        NeuroSettings {
            neurons: 50,
            pca_components: 2,
            f: [20000.0, 5000.0],
            kappa: [1.0, 1.0],
            gamma: [1e-3, 1e-3],
        }
    }
}

/// Chapter 2's runs: the four controllers' tracking runs, the network and its weights.
#[derive(Clone, Debug)]
pub struct Chapter2 {
    /// The reference.
    pub reference: Reference,
    /// The runs, in the JSON's order.
    pub runs: Vec<TrackingRun>,
    /// The network.
    pub rbf: Rbf,
    /// Largest Frobenius norms of `W_1`, `W_2` during iteration 2.
    pub weight_norms: [f64; 2],
    /// The benchmark's tuning.
    pub pid: PidTuning,
    /// The Lyapunov function along the exact-model run.
    pub lyapunov_exact: Vec<f64>,
}

/// The benchmark's tuning procedure: `ζ = 1`, and the bandwidth ω on a grid that minimises
/// the largest Cartesian error on the *nominal* plant (the model the benchmark knows), so the
/// comparison is fair; an unstable run counts as an infinite error.
pub fn tune_pid(nominal: &FlexPlant, reference: &Reference, limits: &[f64]) -> Result<PidTuning> {
    let mut best = (
        f64::INFINITY,
        PidTuning {
            omega: 10.0,
            zeta: 1.0,
        },
    );
    for omega in [3.0, 4.5, 6.0, 8.0, 10.0, 13.0] {
        let t = PidTuning { omega, zeta: 1.0 };
        let mut c = FeedforwardPid::new(nominal.clone(), reference.clone(), t)?;
        let err = match track("tuning", nominal, &mut c, reference, limits) {
            Ok(run) => run.report.max_error_norm_mm,
            Err(_) => f64::INFINITY,
        };
        if err < best.0 {
            best = (err, t);
        }
    }
    Ok(best.1)
}

/// Runs Chapter 2: tunes the benchmark, runs it, exact and nominal backstepping (nominal =
/// iteration 1), designs the RBF network from iteration 1 and runs iteration 2.
pub fn run_chapter2(
    truth: &FlexPlant,
    nominal: &FlexPlant,
    ns: &NeuroSettings,
) -> Result<Chapter2> {
    let reference = Reference::chapter2();
    let limits = robotics::models::m16ib20_drives()?.torque_limits();
    let pid = tune_pid(nominal, &reference, &limits)?;
    let mut bench = FeedforwardPid::new(nominal.clone(), reference.clone(), pid)?;
    let r_bench = track("feedforward_pid", truth, &mut bench, &reference, &limits)?;
    let gains = BacksteppingGains::default();
    let mut exact = Backstepping::new(truth.clone(), reference.clone(), gains)?;
    let r_exact = track("backstepping_exact", truth, &mut exact, &reference, &limits)?;
    let mut first = Backstepping::new(nominal.clone(), reference.clone(), gains)?;
    let r_nominal = track(
        "backstepping_nominal",
        truth,
        &mut first,
        &reference,
        &limits,
    )?;
    let data: Vec<Vec<f64>> = first.log.iter().map(|s| s.x.clone()).collect();
    let rbf = Rbf::design(&data, ns.neurons, ns.pca_components)?;
    let mut second = Backstepping::new(nominal.clone(), reference.clone(), gains)?;
    second.adaptive = Some(Adaptive {
        rbf: rbf.clone(),
        w1: vec![vec![0.0; JOINTS]; ns.neurons],
        w2: vec![vec![0.0; JOINTS]; ns.neurons],
        f: ns.f,
        kappa: ns.kappa,
        joint_scale: [
            second.m_ref.iter().map(|m| m.sqrt()).collect(),
            (0..JOINTS)
                .map(|i| (nominal.rotor[i] * nominal.gear[i] / nominal.damping[i]).sqrt())
                .collect(),
        ],
        gamma: ns.gamma,
        max_norm: [0.0; 2],
    });
    let r_neuro = track("neuroadaptive", truth, &mut second, &reference, &limits)?;
    let weight_norms = second.adaptive.as_ref().map_or([0.0; 2], |a| a.max_norm);
    Ok(Chapter2 {
        reference,
        runs: vec![r_bench, r_exact, r_nominal, r_neuro],
        rbf,
        weight_norms,
        pid,
        lyapunov_exact: exact.log.iter().map(|s| s.lyapunov).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_derivatives_match_finite_differences() {
        let r = Reference::chapter2();
        let h = 1e-5;
        for t in [0.35, 0.6, 1.5] {
            let (a, b, c) = (r.at(t - h), r.at(t), r.at(t + h));
            for n in 0..4 {
                for i in 0..JOINTS {
                    let fd = (c[n][i] - a[n][i]) / (2.0 * h);
                    assert!(
                        (fd - b[n + 1][i]).abs() < 1e-4 * (1.0 + b[n + 1][i].abs()),
                        "t {t} n {n} i {i}: {fd} vs {}",
                        b[n + 1][i]
                    );
                }
            }
        }
        let end = r.at(2.3);
        for i in 0..JOINTS {
            assert!((end[0][i] - r.start[i]).abs() < 1e-12 && end[1][i] == 0.0);
        }
    }

    #[test]
    fn the_exact_model_tracks_and_the_network_learns_in_iteration_two() {
        let truth = FlexPlant::reference().unwrap();
        let nominal = FlexPlant::nominal(&truth).unwrap();
        let c = run_chapter2(&truth, &nominal, &NeuroSettings::default()).unwrap();
        let err = |i: usize| c.runs[i].report.max_error_norm_mm;
        assert!(err(1) < 0.01, "exact backstepping: {} mm", err(1));
        let worst_baseline = err(0).min(err(2));
        assert!(
            err(2) > 1.0,
            "the nominal model's error should be visible: {} mm",
            err(2)
        );
        assert!(
            err(3) <= worst_baseline / 3.0,
            "iteration 2: {} mm vs {} mm",
            err(3),
            worst_baseline
        );
        assert!(
            c.weight_norms.iter().all(|w| w.is_finite() && *w < 1e4),
            "{:?}",
            c.weight_norms
        );
        assert!(c.rbf.explained_variance > 0.5 && c.rbf.centres.len() == 50);
        let peak = c.runs[3].report.peak_motor_torque_ratio;
        assert!(peak < 1.0, "iteration 2 within the torque limits: {peak}");
    }

    #[test]
    fn the_lyapunov_function_decreases_along_the_exact_model_run() {
        let truth = FlexPlant::reference().unwrap();
        let hold = Reference {
            start: REFERENCE_POSE.to_vec(),
            moves: vec![],
            duration: 0.4,
        };
        let mut c =
            Backstepping::new(truth.clone(), hold.clone(), BacksteppingGains::default()).unwrap();
        let mut q0 = REFERENCE_POSE.to_vec();
        for (i, q) in q0.iter_mut().enumerate() {
            *q += 0.01 * (1.0 + i as f64 * 0.1);
        }
        let x0 = truth.rest_state(&q0).unwrap();
        let s = SimSettings {
            duration: hold.duration,
            ..SimSettings::default()
        };
        simulate(&truth, &mut c, &x0, &s).unwrap();
        let l: Vec<f64> = c.log.iter().map(|s| s.lyapunov).collect();
        assert!(l[0] > 1e-3, "L(0) = {}", l[0]);
        let rises = l.windows(2).filter(|w| w[1] > w[0] * (1.0 + 1e-9)).count();
        assert_eq!(rises, 0, "L rose at {rises} samples");
        assert!(
            *l.last().unwrap() < 1e-6 * l[0],
            "L from {} to {}",
            l[0],
            l.last().unwrap()
        );
    }
}
