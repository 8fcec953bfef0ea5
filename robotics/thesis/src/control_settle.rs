//! `thesis control`, Chapter 3 on the flexible-joint robot: the identification of Section 3.4
//! and the smooth-settling study of Figs. 3.12-3.14.
//!
//! Both use an industrial-style joint controller ([`JointServo`]): a stiff motor-side PD
//! (bandwidth 400 rad/s on the rotor inertia, critically damped) around a motor reference
//! `θ_d = R (q_c + K⁻¹ G(q_c))` (static deflection compensated), with rigid-body torque
//! feedforward `J_m R q̈_c + R⁻¹ (M q̈_c + C q̇_c + G)`. Its compensation uses the robot's
//! calibrated model (the true plant's inertia and stiffness, no friction): Chapter 3 is about
//! the vibration, not model error. The PD holds each motor far stiffer than the transmission
//! (`J_m ω² ≫ K/R²`), so after a motion each link rings against a practically locked motor:
//! the joint mode of [`robotics::flexjoint`], which the identification therefore measures.
//!
//! Identification: what is identified is each joint's coupled mode of the locked-motor
//! linearisation ([`FlexPlant::coupled_modes`]; with every joint flexible the single-joint
//! modes of Table 3.1 are not what a free vibration of this arm shows). Per joint a rapid
//! rest-to-rest move along that mode's shape (0.1 rad on its largest joint, in 0.7 of its
//! period, ending at the pose), then 0.8 s of free vibration measured by the laser tracker;
//! joint velocities by (3.13), then the fit (3.14)-(3.16) of the modal velocity
//! `η̇ = φᵀ M(q₀) q̇ / φᵀ M(q₀) φ` (a modal filter with the mode's shape φ scaled to 1 on its
//! largest joint: the other modes that the move and the non-proportional damping excite are
//! projected out). Repeated at three poses (Fig. 3.10). [`identify_joint`] is the thesis's literal experiment (one joint
//! moved), whose fits mix the coupled modes.
//!
//! Settling: a straight TCP line (0.29 m along (0.2, 0.05, -0.2) m in 0.5 s, trapezoidal
//! speed with 0.15 s ramps, the orientation held), unshaped; mostly radial and down, it rings
//! the coupled modes of joints 2-3 rather than the 3.2 Hz base-rotation mode, which lies below
//! the SI shaper's 3.6-5.4 Hz band (along (0, 0.25, -0.15) m the ZTD command's TCP overshoots
//! during the motion almost as far as the unshaped one's: 19.2 mm against 20.2 mm). The study
//! runs with the SI shaper (Section 3.4's design) on the normalised arc
//! length (3.10), conventional (ends t_3 late) and zero-time-delay (3.11)-(3.12) with
//! `t_acc = 0.2 s`. Joint commands by inverse kinematics of the shaped arc length, so every
//! command stays on the unshaped path. Overshoot: the largest excursion of the TCP past the
//! target along the motion direction, after the command ends (peak excursion: the same over the
//! whole run, while the command still moves too); settling time: from the motion
//! start until the TCP stays within 1 mm of the target (the thesis's "settled").

// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

use rayon::prelude::*;
use robotics::dynamics::{gravity_torques, mass_matrix, rnea};
use robotics::flexjoint::ident::{fit_free_vibration, joint_velocities_from_tcp};
use robotics::flexjoint::sim::{
    simulate, tcp_position, Controller, Measurement, SimSettings, Trace,
};
use robotics::flexjoint::{locked_motor_modes, FlexPlant, JOINTS, REFERENCE_POSE, TCP_POINT};
use robotics::ik::{inverse_kinematics, IkTarget};
use robotics::kinematics::frame_pose;
use robotics::shaping::{design_si, Shaper, SiSettings};
use robotics::RoboticsError;
use serde::Serialize;

use crate::error::Result;

/// Bandwidth of the servo's motor loop (rad/s): about six times the highest coupled mode
/// (10.9 Hz), so the motors are practically locked while the links ring.
pub const SERVO_BANDWIDTH: f64 = 400.0;

/// The industrial-style joint controller tracking a tabulated joint command.
pub struct JointServo {
    /// The compensation model.
    pub model: FlexPlant,
    /// Joint command `(q, q̇, q̈)` per sample.
    pub command: Vec<[Vec<f64>; 3]>,
    /// Sample period (s).
    pub sample: f64,
}

impl Controller for JointServo {
    fn torque(&mut self, m: &Measurement<'_>) -> std::result::Result<Vec<f64>, RoboticsError> {
        let k = ((m.t / self.sample).round() as usize).min(self.command.len() - 1);
        let [q, qd, qdd] = &self.command[k];
        let p = &self.model;
        let g = gravity_torques(&p.chain, q)?;
        let ff = rnea(&p.chain, q, qd, qdd, true)?;
        Ok((0..JOINTS)
            .map(|i| {
                let (r, jm) = (p.gear[i], p.rotor[i]);
                let th_d = r * (q[i] + g[i] / p.stiffness[i]);
                let kp = jm * SERVO_BANDWIDTH * SERVO_BANDWIDTH;
                let kd = 2.0 * jm * SERVO_BANDWIDTH;
                jm * r * qdd[i]
                    + ff[i] / r
                    + kp * (th_d - m.theta[i])
                    + kd * (r * qd[i] - m.thetad[i])
            })
            .collect())
    }
}

/// Runs `command` (sampled every 1 ms) on `plant` from rest at its first pose.
pub fn run_servo(plant: &FlexPlant, command: Vec<[Vec<f64>; 3]>) -> Result<Trace> {
    let x0 = plant.rest_state(&command[0][0])?;
    let s = SimSettings {
        duration: (command.len() - 1) as f64 * 1e-3,
        ..SimSettings::default()
    };
    let mut c = JointServo {
        model: plant.frictionless(),
        command,
        sample: 1e-3,
    };
    Ok(simulate(plant, &mut c, &x0, &s)?)
}

/// Derivatives of a tabulated command by central differences (a noise-free command).
fn with_rates(q: Vec<Vec<f64>>, dt: f64) -> Vec<[Vec<f64>; 3]> {
    let n = q.len();
    let d = |a: &[f64], b: &[f64], h: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| (b - a) / h).collect()
    };
    let v: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            if k == 0 || k == n - 1 {
                vec![0.0; JOINTS]
            } else {
                d(&q[k - 1], &q[k + 1], 2.0 * dt)
            }
        })
        .collect();
    let a: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            if k == 0 || k == n - 1 {
                vec![0.0; JOINTS]
            } else {
                d(&v[k - 1], &v[k + 1], 2.0 * dt)
            }
        })
        .collect();
    q.into_iter()
        .zip(v)
        .zip(a)
        .map(|((q, v), a)| [q, v, a])
        .collect()
}

/// One joint's identification: the estimated velocity after the move and its fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointFit {
    /// Joint (0-based).
    pub joint: usize,
    /// Times from the start of the free vibration (s).
    pub t: Vec<f64>,
    /// The fitted signal (rad/s): joint i's velocity by (3.13), or for a coupled mode its
    /// modal velocity on joint i's scale.
    pub velocity: Vec<f64>,
    /// Every joint's velocity by (3.13) (rad/s), `[sample][joint]`.
    pub joint_velocities: Vec<Vec<f64>>,
    /// Fitted frequency (Hz).
    pub f_hz: f64,
    /// Fitted damping ratio.
    pub zeta: f64,
    /// The fitted curve (3.16) at `t`.
    pub fitted: Vec<f64>,
}

/// Identifies joint `i`'s mode at pose `q0`.
pub fn identify_joint(plant: &FlexPlant, q0: &[f64], i: usize) -> Result<JointFit> {
    let mut dir = vec![0.0; JOINTS];
    dir[i] = 1.0;
    identify_along(plant, q0, i, &dir, 0.2, false)
}

/// Identifies the coupled mode of joint `i` at `q0` (see [`FlexPlant::coupled_modes`]) by a
/// rapid move along its mode shape (scaled to 0.1 rad on its largest joint), so that the free
/// vibration is that mode alone.
pub fn identify_coupled_mode(plant: &FlexPlant, q0: &[f64], i: usize) -> Result<JointFit> {
    let modes = locked_motor_modes(&plant.chain, q0, &plant.stiffness, &plant.damping)?;
    let m = modes
        .iter()
        .find(|m| m.joint == i)
        .ok_or(RoboticsError::Integration { t: 0.0 })?;
    let big = m.shape.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let dir: Vec<f64> = m.shape.iter().map(|x| x / big).collect();
    let lead = (0..JOINTS)
        .max_by(|&a, &b| dir[a].abs().total_cmp(&dir[b].abs()))
        .unwrap_or(i);
    let mut fit = identify_along(plant, q0, lead, &dir, (0.7 / m.f_hz).min(0.2), true)?;
    fit.joint = i;
    Ok(fit)
}

/// A rapid move along `dir` ending at `q0`, then the fit of joint `i`'s estimated velocity or,
/// if `modal`, of the modal velocity `dirᵀ M(q0) q̇ / dirᵀ M(q0) dir`.
fn identify_along(
    plant: &FlexPlant,
    q0: &[f64],
    i: usize,
    dir: &[f64],
    move_s: f64,
    modal: bool,
) -> Result<JointFit> {
    let (free_s, amp): (f64, f64) = (0.8, 0.1);
    let n = ((move_s + free_s) / 1e-3).round() as usize + 1;
    let q: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            let tau = (k as f64 * 1e-3 / move_s).min(1.0);
            let s = tau.powi(3) * (10.0 - 15.0 * tau + 6.0 * tau * tau);
            (0..JOINTS)
                .map(|j| q0[j] + amp * (s - 1.0) * dir[j])
                .collect()
        })
        .collect();
    let trace = run_servo(plant, with_rates(q, 1e-3))?;
    let start = (move_s / 1e-3).round() as usize + 20;
    let qs: Vec<Vec<f64>> = trace.x[start..]
        .iter()
        .map(|x| {
            (0..JOINTS)
                .map(|j| x[2 * JOINTS + j] / plant.gear[j])
                .collect()
        })
        .collect();
    let v = joint_velocities_from_tcp(
        &plant.chain,
        JOINTS - 1,
        TCP_POINT,
        &qs,
        &trace.tcp_measured[start..],
        1e-3,
    )?;
    let t: Vec<f64> = (0..qs.len()).map(|k| k as f64 * 1e-3).collect();
    let vi: Vec<f64> = if modal {
        let m = mass_matrix(&plant.chain, q0)?;
        let mdir: Vec<f64> = (0..JOINTS)
            .map(|r| (0..JOINTS).map(|c| m[r][c] * dir[c]).sum())
            .collect();
        let norm: f64 = (0..JOINTS).map(|r| dir[r] * mdir[r]).sum::<f64>() / dir[i];
        v.iter()
            .map(|v| (0..JOINTS).map(|r| mdir[r] * v[r]).sum::<f64>() / norm)
            .collect()
    } else {
        v.iter().map(|v| v[i]).collect()
    };
    let fit = fit_free_vibration(&t, &vi, 1.5, 15.0)?;
    let w0 = 2.0 * std::f64::consts::PI * fit.f_hz;
    let wd = w0 * (1.0 - fit.zeta * fit.zeta).sqrt();
    let fitted = t
        .iter()
        .map(|&t| {
            let e = (-fit.zeta * w0 * t).exp();
            let (c, s) = ((wd * t).cos(), (wd * t).sin());
            -fit.zeta * w0 * e * (fit.c1 * c + fit.c2 * s) + wd * e * (fit.c2 * c - fit.c1 * s)
        })
        .collect();
    Ok(JointFit {
        joint: i,
        t,
        velocity: vi,
        joint_velocities: v,
        f_hz: fit.f_hz,
        zeta: fit.zeta,
        fitted,
    })
}

/// The poses of the frequency distribution (Fig. 3.10): the reference pose and two others.
pub const IDENT_POSES: [[f64; 6]; 3] = [
    REFERENCE_POSE,
    [0.5, 0.0, 0.3, 0.3, -0.8, 0.2],
    [-0.4, 0.35, -0.1, -0.3, -1.2, -0.3],
];

/// The identification result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// Identified frequencies at the reference pose (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Identified damping ratios at the reference pose.
    pub damping_ratios: Vec<f64>,
    /// The plant's coupled mode of each joint at the reference pose (Hz), for comparison.
    pub plant_frequencies_hz: Vec<f64>,
    /// Their damping ratios (damped eigenvalues).
    pub plant_damping_ratios: Vec<f64>,
    /// The mean identified frequency of all joints at each pose of [`IDENT_POSES`] (Hz).
    pub pose_mean_frequencies_hz: Vec<f64>,
    /// The fits at the reference pose (Figs. 3.8-3.9); not in the JSON.
    #[serde(skip)]
    pub fits: Vec<JointFit>,
}

/// Identifies every joint's coupled mode at every pose of [`IDENT_POSES`] (in parallel).
pub fn run_identification(plant: &FlexPlant) -> Result<Identification> {
    let jobs: Vec<(usize, usize)> = (0..IDENT_POSES.len())
        .flat_map(|p| (0..JOINTS).map(move |j| (p, j)))
        .collect();
    let fits: Vec<JointFit> = jobs
        .par_iter()
        .map(|&(p, j)| identify_coupled_mode(plant, &IDENT_POSES[p], j))
        .collect::<Result<_>>()?;
    let (pf, pz) = plant.coupled_modes(&REFERENCE_POSE)?;
    let pose_mean = (0..IDENT_POSES.len())
        .map(|p| {
            fits[p * JOINTS..(p + 1) * JOINTS]
                .iter()
                .map(|f| f.f_hz)
                .sum::<f64>()
                / JOINTS as f64
        })
        .collect();
    let reference: Vec<JointFit> = fits[..JOINTS].to_vec();
    Ok(Identification {
        frequencies_hz: reference.iter().map(|f| f.f_hz).collect(),
        damping_ratios: reference.iter().map(|f| f.zeta).collect(),
        plant_frequencies_hz: pf,
        plant_damping_ratios: pz,
        pose_mean_frequencies_hz: pose_mean,
        fits: reference,
    })
}

/// One settling run's measures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SettlingMeasures {
    /// Largest excursion past the target along the motion direction after the command ends (mm).
    pub overshoot_mm: f64,
    /// Largest excursion past the target along the motion direction over the whole run, also
    /// while the command still moves (mm).
    pub peak_excursion_mm: f64,
    /// When the command ends, minus when the unshaped command ends (s); <= 0: no delay.
    pub delay_s: f64,
    /// From the motion start until the TCP stays within 1 mm of the target (s).
    pub settling_time_s: f64,
}

/// The settling study's JSON.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Settling {
    /// The unshaped command.
    pub unshaped: SettlingMeasures,
    /// Zero-time-delay SI shaping on the arc length.
    pub ztd_si: SettlingMeasures,
    /// Conventional SI shaping on the arc length.
    pub conventional_si: SettlingMeasures,
    /// Largest distance of the ZTD-shaped command's TCP from the unshaped command's path (mm).
    pub path_deviation_mm: f64,
    /// The same for the conventional SI command (mm).
    pub conventional_path_deviation_mm: f64,
    /// The SI shaper: amplitudes.
    pub shaper_amplitudes: Vec<f64>,
    /// The SI shaper: times (s).
    pub shaper_times: Vec<f64>,
    /// `t_acc` (s).
    pub t_acc_s: f64,
}

/// A settling run for the plots: times, TCP (m), command TCP (m).
#[derive(Clone, Debug, PartialEq)]
pub struct SettlingRun {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Measured TCP (m).
    pub tcp: Vec<[f64; 3]>,
    /// Commanded TCP (m).
    pub command: Vec<[f64; 3]>,
}

/// The motion of the study: length, duration, ramp time, settle window.
const LINE: [f64; 3] = [0.2, 0.05, -0.2];
/// Duration of the unshaped motion (s).
pub const T_MOTION: f64 = 0.5;
const T_RAMP: f64 = 0.15;
const T_SETTLE: f64 = 2.0;
/// `t_acc` of Section 3.4.
pub const T_ACC: f64 = 0.2;

/// The unshaped normalised arc length: a trapezoidal speed profile (ramps `T_RAMP`).
fn arc(t: f64) -> f64 {
    let (t1, tm) = (T_RAMP, T_MOTION);
    let v = 1.0 / (tm - t1);
    let a = v / t1;
    if t <= 0.0 {
        0.0
    } else if t < t1 {
        0.5 * a * t * t
    } else if t < tm - t1 {
        0.5 * a * t1 * t1 + v * (t - t1)
    } else if t < tm {
        1.0 - 0.5 * a * (tm - t).powi(2)
    } else {
        1.0
    }
}

/// Runs the study: unshaped, conventional SI and ZTD SI on the arc length.
pub fn run_settling(plant: &FlexPlant) -> Result<(Settling, Vec<SettlingRun>)> {
    let si = design_si(&SiSettings::default())?;
    let shaper: Shaper = si.shaper;
    let tn = shaper.delay();
    let q0 = REFERENCE_POSE.to_vec();
    let start = frame_pose(&plant.chain, &q0, "flange")?;
    let p0 = tcp_position(plant, &q0)?;
    let p1 = [0, 1, 2].map(|i| p0[i] + LINE[i]);
    let rot = start.rot.m;
    let k = (T_MOTION - T_ACC) / T_MOTION;
    let unshaped = |t: f64| arc(t);
    let conventional = |t: f64| shaper.apply(arc, t);
    let ztd = |t: f64| shaper.apply(|x| arc(x / k), t);
    let ends = [T_MOTION, T_MOTION + tn, T_MOTION - T_ACC + tn];
    let n = ((T_MOTION + tn + T_SETTLE) / 1e-3).round() as usize + 1;
    let profiles: [&(dyn Fn(f64) -> f64 + Sync); 3] = [&unshaped, &conventional, &ztd];
    let runs: Vec<(SettlingMeasures, SettlingRun, f64)> = profiles
        .par_iter()
        .zip(ends)
        .map(|(s, end)| -> Result<(SettlingMeasures, SettlingRun, f64)> {
            let mut q = q0.clone();
            let mut qs = Vec::with_capacity(n);
            let mut cmd = Vec::with_capacity(n);
            for j in 0..n {
                let sv = s(j as f64 * 1e-3);
                let target = IkTarget {
                    link: JOINTS - 1,
                    point: TCP_POINT,
                    position: [0, 1, 2].map(|i| p0[i] + sv * LINE[i]),
                    rotation: Some(rot),
                };
                q = inverse_kinematics(&plant.chain, &target, &q, 1e-11, 100)?;
                cmd.push(tcp_position(plant, &q)?);
                qs.push(q.clone());
            }
            let trace = run_servo(plant, with_rates(qs, 1e-3))?;
            let len = LINE.iter().map(|x| x * x).sum::<f64>().sqrt();
            let u = LINE.map(|x| x / len);
            let dist = |p: &[f64; 3]| (0..3).map(|i| (p[i] - p1[i]).powi(2)).sum::<f64>().sqrt();
            let (mut over, mut peak) = (0.0f64, 0.0f64);
            let mut settle = 0.0;
            for (j, p) in trace.tcp.iter().enumerate() {
                let t = trace.t[j];
                let past: f64 = (0..3).map(|i| (p[i] - p1[i]) * u[i]).sum();
                peak = peak.max(past);
                if t >= end {
                    over = over.max(past);
                }
                if dist(p) > 1e-3 {
                    settle = t + 1e-3;
                }
            }
            // Path deviation: distance of the command's TCP from the segment p0-p1.
            let dev = cmd.iter().fold(0.0f64, |m, c| {
                let along: f64 = (0..3)
                    .map(|i| (c[i] - p0[i]) * u[i])
                    .sum::<f64>()
                    .clamp(0.0, len);
                let off = (0..3)
                    .map(|i| (c[i] - p0[i] - along * u[i]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                m.max(off)
            });
            Ok((
                SettlingMeasures {
                    overshoot_mm: 1e3 * over,
                    peak_excursion_mm: 1e3 * peak,
                    delay_s: end - T_MOTION,
                    settling_time_s: settle,
                },
                SettlingRun {
                    t: trace.t,
                    tcp: trace.tcp,
                    command: cmd,
                },
                1e3 * dev,
            ))
        })
        .collect::<Result<_>>()?;
    let mut it = runs.into_iter();
    let (u, ru, _) = it.next().ok_or(RoboticsError::Integration { t: 0.0 })?;
    let (c, rc, dc) = it.next().ok_or(RoboticsError::Integration { t: 0.0 })?;
    let (z, rz, dz) = it.next().ok_or(RoboticsError::Integration { t: 0.0 })?;
    Ok((
        Settling {
            unshaped: u,
            ztd_si: z,
            conventional_si: c,
            path_deviation_mm: dz,
            conventional_path_deviation_mm: dc,
            shaper_amplitudes: shaper.amplitudes.clone(),
            shaper_times: shaper.times.clone(),
            t_acc_s: T_ACC,
        },
        vec![ru, rc, rz],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ztd_shaping_settles_smoothly_without_delay_on_the_path() {
        let p = FlexPlant::reference().unwrap();
        let (s, runs) = run_settling(&p).unwrap();
        assert!(s.unshaped.overshoot_mm > 1.0, "{s:?}");
        assert!(
            s.ztd_si.overshoot_mm <= 2.0 / 3.0 * s.unshaped.overshoot_mm,
            "{s:?}"
        );
        assert!(
            s.ztd_si.peak_excursion_mm <= 2.0 / 3.0 * s.unshaped.peak_excursion_mm,
            "the ZTD command's TCP overshoots while it moves: {s:?}"
        );
        assert!(s.ztd_si.delay_s <= 0.0, "{s:?}");
        assert!(
            (s.conventional_si.delay_s - s.shaper_times[2]).abs() < 1e-12,
            "{s:?}"
        );
        assert!(s.path_deviation_mm < 1e-3, "{s:?}");
        assert_eq!(runs.len(), 3);
    }

    #[test]
    fn identification_recovers_the_coupled_modes() {
        let p = FlexPlant::reference().unwrap();
        let id = run_identification(&p).unwrap();
        assert_eq!(id.frequencies_hz.len(), JOINTS);
        for j in 0..JOINTS {
            let df = id.frequencies_hz[j] / id.plant_frequencies_hz[j] - 1.0;
            let dz = id.damping_ratios[j] / id.plant_damping_ratios[j] - 1.0;
            assert!(
                df.abs() < 0.05,
                "joint {}: frequency off by {df:.3}: {id:?}",
                j + 1
            );
            assert!(
                dz.abs() < 0.15,
                "joint {}: damping off by {dz:.3}: {id:?}",
                j + 1
            );
        }
        assert_eq!(id.pose_mean_frequencies_hz.len(), IDENT_POSES.len());
        assert!(id
            .fits
            .iter()
            .all(|f| f.joint_velocities.len() == f.t.len()));
    }
}
