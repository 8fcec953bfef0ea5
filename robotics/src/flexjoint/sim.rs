//! The flexible-joint simulator: the continuous plant integrated by classical RK4 with a fixed
//! step, a controller sampled every `sample` seconds with a zero-order hold on its torques,
//! a motor encoder (θ) and a laser tracker on the TCP (optional Gaussian noise, seeded).
//!
//! Step size: the default 0.25 ms (4 steps per 1 ms sample) is small against the plant's
//! fastest dynamics (the locked-motor modes are 4-6 Hz; the motor-against-spring modes and
//! the damping rates are below 200 rad/s, so `ω h < 0.05`, where RK4's relative error per step
//! is about `(ω h)⁵ / 120 < 1e-8`); the test `halving_the_step_changes_nothing` checks it on a
//! closed-loop run (the TCP agrees within 0.1 µm).

use crate::error::RoboticsError;
use crate::flexjoint::{FlexPlant, JOINTS, TCP_POINT};
use crate::kinematics::point_position;

/// What a controller sees at a sample: the full plant state (the thesis's controllers assume
/// link and motor sensing), the encoder and the laser tracker.
#[derive(Clone, Debug)]
pub struct Measurement<'a> {
    /// Sample time (s).
    pub t: f64,
    /// Link positions q (rad).
    pub q: &'a [f64],
    /// Link speeds q̇ (rad/s).
    pub qd: &'a [f64],
    /// Motor angles θ (rad, motor side): the encoder.
    pub theta: &'a [f64],
    /// Motor speeds θ̇ (rad/s).
    pub thetad: &'a [f64],
    /// The laser tracker's TCP position (m), with its noise.
    pub tcp: [f64; 3],
}

/// A sampled controller: motor torques for a measurement, held until the next sample.
pub trait Controller {
    /// The motor torques τ (N m, motor side).
    fn torque(&mut self, m: &Measurement<'_>) -> Result<Vec<f64>, RoboticsError>;
}

/// Simulator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimSettings {
    /// Controller sample period (s); 1 ms.
    pub sample: f64,
    /// RK4 steps per sample.
    pub substeps: usize,
    /// Simulated time (s).
    pub duration: f64,
    /// Standard deviation of the laser tracker's noise per axis (m).
    pub tracker_noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            sample: 1e-3,
            substeps: 4,
            duration: 1.0,
            tracker_noise: 0.0,
            seed: 1,
        }
    }
}

/// A simulated run, one row per sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// States `(q, q̇, θ, θ̇)` at the samples.
    pub x: Vec<Vec<f64>>,
    /// Torques applied from each sample on.
    pub tau: Vec<Vec<f64>>,
    /// The true TCP position (m).
    pub tcp: Vec<[f64; 3]>,
    /// The laser tracker's measurement of it (m).
    pub tcp_measured: Vec<[f64; 3]>,
}

/// A small deterministic generator (SplitMix64) with Gaussian samples (Box–Muller).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// A uniform sample in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal sample.
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The TCP position at link positions `q`.
pub fn tcp_position(plant: &FlexPlant, q: &[f64]) -> Result<[f64; 3], RoboticsError> {
    let p = point_position(&plant.chain, q, JOINTS - 1, TCP_POINT)?;
    Ok([p.x, p.y, p.z])
}

fn rk4_step(plant: &FlexPlant, x: &[f64], tau: &[f64], h: f64) -> Result<Vec<f64>, RoboticsError> {
    let axpy = |a: &[f64], k: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(k).map(|(a, k)| a + s * k).collect()
    };
    let k1 = plant.derivative(x, tau)?;
    let k2 = plant.derivative(&axpy(x, &k1, 0.5 * h), tau)?;
    let k3 = plant.derivative(&axpy(x, &k2, 0.5 * h), tau)?;
    let k4 = plant.derivative(&axpy(x, &k3, h), tau)?;
    Ok((0..x.len())
        .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect())
}

/// Simulates `plant` from `x0` under `controller` for `settings.duration`.
pub fn simulate(
    plant: &FlexPlant,
    controller: &mut dyn Controller,
    x0: &[f64],
    settings: &SimSettings,
) -> Result<Trace, RoboticsError> {
    let valid = settings.sample > 0.0
        && settings.duration > 0.0
        && settings.substeps > 0
        && settings.tracker_noise >= 0.0;
    if !valid {
        return Err(RoboticsError::setting(
            "simulator settings",
            "a sample period > 0, a duration > 0, >= 1 substep and a noise >= 0",
            format!("{settings:?}"),
        ));
    }
    let steps = (settings.duration / settings.sample).round() as usize;
    let h = settings.sample / settings.substeps as f64;
    let mut rng = Rng::new(settings.seed);
    let mut x = x0.to_vec();
    let mut trace = Trace {
        t: Vec::with_capacity(steps + 1),
        x: Vec::with_capacity(steps + 1),
        tau: Vec::with_capacity(steps + 1),
        tcp: Vec::with_capacity(steps + 1),
        tcp_measured: Vec::with_capacity(steps + 1),
    };
    for k in 0..=steps {
        let t = k as f64 * settings.sample;
        let tcp = tcp_position(plant, &x[..JOINTS])?;
        let mut meas = tcp;
        if settings.tracker_noise > 0.0 {
            for m in &mut meas {
                *m += settings.tracker_noise * rng.normal();
            }
        }
        let tau = controller.torque(&Measurement {
            t,
            q: &x[..JOINTS],
            qd: &x[JOINTS..2 * JOINTS],
            theta: &x[2 * JOINTS..3 * JOINTS],
            thetad: &x[3 * JOINTS..],
            tcp: meas,
        })?;
        if tau.len() != JOINTS || tau.iter().any(|v| !v.is_finite()) {
            return Err(RoboticsError::Integration { t });
        }
        trace.t.push(t);
        trace.x.push(x.clone());
        trace.tcp.push(tcp);
        trace.tcp_measured.push(meas);
        if k < steps {
            for _ in 0..settings.substeps {
                x = rk4_step(plant, &x, &tau, h)?;
            }
            if x.iter().any(|v| !v.is_finite()) {
                return Err(RoboticsError::Integration { t });
            }
        }
        trace.tau.push(tau);
    }
    Ok(trace)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flexjoint::REFERENCE_POSE;

    /// A motor-side PD holding the rest pose after a step in joint 2's motor reference.
    struct Hold {
        th0: Vec<f64>,
        tau0: Vec<f64>,
        gear: Vec<f64>,
        rotor: Vec<f64>,
    }

    impl Controller for Hold {
        fn torque(&mut self, m: &Measurement<'_>) -> Result<Vec<f64>, RoboticsError> {
            Ok((0..JOINTS)
                .map(|i| {
                    let step = if i == 1 && m.t > 0.05 {
                        0.02 * self.gear[i]
                    } else {
                        0.0
                    };
                    let r2j = self.gear[i] * self.gear[i] * self.rotor[i];
                    let (kp, kd) = (r2j * 900.0, r2j * 60.0);
                    self.tau0[i]
                        + (kp * (self.th0[i] + step - m.theta[i]) - kd * m.thetad[i])
                            / (self.gear[i] * self.gear[i])
                })
                .collect())
        }
    }

    fn run(substeps: usize) -> Trace {
        let p = FlexPlant::reference().unwrap();
        let x0 = p.rest_state(&REFERENCE_POSE).unwrap();
        let mut c = Hold {
            th0: x0[12..18].to_vec(),
            tau0: p.holding_torque(&x0),
            gear: p.gear.clone(),
            rotor: p.rotor.clone(),
        };
        let s = SimSettings {
            duration: 0.6,
            substeps,
            ..SimSettings::default()
        };
        simulate(&p, &mut c, &x0, &s).unwrap()
    }

    #[test]
    fn halving_the_step_changes_nothing() {
        let (a, b) = (run(4), run(8));
        let moved = (0..3).fold(0.0f64, |m, i| {
            m.max((a.tcp.last().unwrap()[i] - a.tcp[0][i]).abs())
        });
        assert!(moved > 0.005, "the step moved the TCP by {moved} m");
        let diff = a.tcp.iter().zip(&b.tcp).fold(0.0f64, |m, (p, q)| {
            (0..3).fold(m, |m, i| m.max((p[i] - q[i]).abs()))
        });
        assert!(diff < 1e-7, "RK4 at 0.25 ms vs 0.125 ms: {diff} m");
    }

    #[test]
    fn the_noise_is_deterministic_and_standard() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        let xs: Vec<f64> = (0..20000).map(|_| a.normal()).collect();
        let ys: Vec<f64> = (0..20000).map(|_| b.normal()).collect();
        assert_eq!(xs, ys);
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }
}
