//! The flexible-joint (indirect-drive) 6-axis robot of Chapters 2 and 3, model (2.1a)-(2.1b):
//!
//! ```text
//! M(q) q̈ + C(q, q̇) q̇ + G(q) = d_ℓ + y,      y = K (R⁻¹θ - q) + D (R⁻¹θ̇ - q̇)
//! J_m θ̈ = τ + d_m - R⁻¹ y
//! ```
//!
//! with the link dynamics of the M-16iB/20-class chain ([`crate::models::m16ib20`], RNEA/CRBA),
//! `J_m` and `R` from its drive data, diagonal stiffness `K` and damping `D`, motor-side
//! friction (Coulomb + viscous + Stribeck) in `d_m` and a small transmission error
//! `δ(θ)` (a position error of the gear output: `d_ℓ = K δ`, `d_m = -R⁻¹ K δ`).
//!
//! **The joint's mode.** Joint `i`'s mode is its link oscillating against its locked motor
//! with the other joints held, linearised at the reference pose [`REFERENCE_POSE`]:
//! `f_i = √(K_i / M_ii(q_ref)) / 2π`, `ζ_i = D_i / (2 √(K_i M_ii(q_ref)))`. [`FlexPlant::reference`]
//! chooses `K`, `D` so that these are Table 3.1's values; [`FlexPlant::joint_modes`] computes
//! them back from the plant. The identification of [`ident`] excites one joint at a time,
//! so it measures the same single-joint mode (up to the small coupling to the other joints).
//!
//! **True vs nominal** (Section 2.5, [`FlexPlant::nominal`]; our choices, documented here):
//! the nominal model has a payload of 7 kg instead of 10 kg with its centre of gravity at
//! 0.06 m instead of 0.10 m along link 6's x axis, stiffness `0.8 K`, damping `0.7 D`, the same
//! rotors and gears, and no friction or transmission error.
//!
//! [`sim`] integrates the plant (RK4 at a fixed step small against its fastest mode) under a
//! controller sampled at 1 kHz with a zero-order hold, with a motor encoder and a laser tracker
//! on the TCP.

pub mod ident;
pub mod sim;

use std::f64::consts::PI;

use crate::dynamics::{forward_dynamics, mass_matrix};
use crate::error::RoboticsError;
use crate::model::{Chain, Inertial};
use crate::models::{m16ib20_drives, m16ib20_without_payload};
use crate::scalar::Scalar;

/// Table 3.1: the estimated joint frequencies (Hz).
pub const TABLE_3_1_FREQUENCIES_HZ: [f64; 6] = [3.7, 4.7, 5.9, 4.3, 4.4, 4.4];
/// Table 3.1: the estimated joint damping ratios.
pub const TABLE_3_1_DAMPING: [f64; 6] = [0.11, 0.12, 0.07, 0.14, 0.23, 0.14];
/// The reference pose (rad) at which the joint modes are defined: arm forward, elbow slightly
/// raised, wrist bent by -1 rad (away from the wrist singularity q5 = 0).
pub const REFERENCE_POSE: [f64; 6] = [0.0, 0.2, 0.1, 0.0, -1.0, 0.0];
/// The TCP the laser tracker measures: a point on link 6 (link coordinates, m), 0.2 m out of
/// the flange along its normal.
pub const TCP_POINT: [f64; 3] = [0.2, 0.0, 0.0];
/// Number of joints.
pub const JOINTS: usize = 6;

/// Motor-side friction of one joint: `d_m = -[(F_c + (F_s - F_c) e^{-(θ̇/v_s)²}) tanh(θ̇/ε) + b θ̇]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Coulomb torque F_c (N m, motor side).
    pub coulomb: f64,
    /// Static (breakaway) torque F_s (N m).
    pub stiction: f64,
    /// Stribeck velocity v_s (rad/s, motor side).
    pub stribeck_velocity: f64,
    /// Viscous coefficient b (N m s/rad).
    pub viscous: f64,
    /// Smoothing velocity ε of the sign function (rad/s).
    pub smoothing: f64,
}

impl Friction {
    /// The friction torque on the motor at motor speed `w` (generic, for exact derivatives).
    pub fn torque<T: Scalar>(&self, w: &T) -> T {
        let x = w.clone() / self.stribeck_velocity;
        let level = (-(x.clone() * x)).exp() * (self.stiction - self.coulomb) + self.coulomb;
        -(level * (w.clone() / self.smoothing).tanh() + w.clone() * self.viscous)
    }
}

/// The flexible-joint plant (2.1a)-(2.1b). Vectors are in joint order.
#[derive(Clone, Debug, PartialEq)]
pub struct FlexPlant {
    /// Link dynamics (with the payload lumped into link 6).
    pub chain: Chain,
    /// Gear ratios R.
    pub gear: Vec<f64>,
    /// Rotor inertias J_m (kg m², motor side).
    pub rotor: Vec<f64>,
    /// Transmission stiffness K (N m/rad, link side).
    pub stiffness: Vec<f64>,
    /// Transmission damping D (N m s/rad, link side).
    pub damping: Vec<f64>,
    /// Motor-side friction per joint; `None`: frictionless.
    pub friction: Option<Vec<Friction>>,
    /// Transmission error amplitude per joint (rad, link side): `δ_i = a_i sin(θ_i)`, once per
    /// motor revolution; `None`: none.
    pub transmission_error: Option<Vec<f64>>,
}

/// The 10 kg payload of Chapter 5 at `com_x` along link 6's x axis, with `mass` (kg).
fn payload(mass: f64, com_x: f64) -> Inertial {
    Inertial::diagonal(
        mass,
        [com_x, 0.0, 0.0],
        0.01 * mass,
        0.01 * mass,
        0.01 * mass,
    )
}

fn chain_with_payload(mass: f64, com_x: f64) -> Result<Chain, RoboticsError> {
    let mut chain = m16ib20_without_payload()?;
    chain.attach_body(5, &payload(mass, com_x))?;
    Ok(chain)
}

impl FlexPlant {
    /// The "true" plant: the M-16iB/20-class robot with its 10 kg payload at 0.10 m, `K` and
    /// `D` chosen for Table 3.1's joint modes at [`REFERENCE_POSE`], friction and transmission
    /// error on.
    pub fn reference() -> Result<FlexPlant, RoboticsError> {
        let chain = chain_with_payload(10.0, 0.10)?;
        let drives = m16ib20_drives()?;
        drives.check(&chain)?;
        let m = mass_matrix(&chain, &REFERENCE_POSE)?;
        let mut stiffness = Vec::with_capacity(JOINTS);
        let mut damping = Vec::with_capacity(JOINTS);
        for i in 0..JOINTS {
            let w = 2.0 * PI * TABLE_3_1_FREQUENCIES_HZ[i];
            let k = m[i][i] * w * w;
            stiffness.push(k);
            damping.push(2.0 * TABLE_3_1_DAMPING[i] * (k * m[i][i]).sqrt());
        }
        let gear = drives.gear_ratios();
        // Friction: Coulomb ~1.5 % and stiction ~2.2 % of the motor's share of the torque
        // limit, viscous 1e-4 N m s/rad per N m of that share (our estimates).
        let friction = drives
            .torque_limits()
            .iter()
            .zip(&gear)
            .map(|(lim, r)| {
                let tm = lim / r;
                Friction {
                    coulomb: 0.015 * tm,
                    stiction: 0.022 * tm,
                    stribeck_velocity: 5.0,
                    viscous: 1e-4 * tm,
                    smoothing: 0.5,
                }
            })
            .collect();
        Ok(FlexPlant {
            chain,
            rotor: drives.drive.iter().map(|d| d.rotor_inertia).collect(),
            gear,
            stiffness,
            damping,
            friction: Some(friction),
            transmission_error: Some(vec![2e-5; JOINTS]),
        })
    }

    /// The nominal model of [`FlexPlant::reference`] (Section 2.5): payload 7 kg at 0.06 m,
    /// stiffness 0.8 K, damping 0.7 D, no friction, no transmission error.
    pub fn nominal(truth: &FlexPlant) -> Result<FlexPlant, RoboticsError> {
        Ok(FlexPlant {
            chain: chain_with_payload(7.0, 0.06)?,
            gear: truth.gear.clone(),
            rotor: truth.rotor.clone(),
            stiffness: truth.stiffness.iter().map(|k| 0.8 * k).collect(),
            damping: truth.damping.iter().map(|d| 0.7 * d).collect(),
            friction: None,
            transmission_error: None,
        })
    }

    /// The same plant without friction and transmission error.
    pub fn frictionless(&self) -> FlexPlant {
        FlexPlant {
            friction: None,
            transmission_error: None,
            ..self.clone()
        }
    }

    /// Joint `i`'s locked-motor mode at `q` (see the module doc): frequencies (Hz) and
    /// damping ratios.
    pub fn joint_modes(&self, q: &[f64]) -> Result<(Vec<f64>, Vec<f64>), RoboticsError> {
        let m = mass_matrix(&self.chain, q)?;
        let mut f = Vec::with_capacity(JOINTS);
        let mut z = Vec::with_capacity(JOINTS);
        for i in 0..JOINTS {
            let mi = m[i][i];
            f.push((self.stiffness[i] / mi).sqrt() / (2.0 * PI));
            z.push(self.damping[i] / (2.0 * (self.stiffness[i] * mi).sqrt()));
        }
        Ok((f, z))
    }

    /// The transmission torque `y = K (R⁻¹θ - q) + D (R⁻¹θ̇ - q̇)` (2.1a).
    pub fn transmission<T: Scalar>(&self, q: &[T], qd: &[T], th: &[T], thd: &[T]) -> Vec<T> {
        (0..JOINTS)
            .map(|i| {
                (th[i].clone() / self.gear[i] - q[i].clone()) * self.stiffness[i]
                    + (thd[i].clone() / self.gear[i] - qd[i].clone()) * self.damping[i]
            })
            .collect()
    }

    /// The disturbances `(d_ℓ, d_m)` at motor angles `th` and speeds `thd`.
    pub fn disturbances<T: Scalar>(&self, th: &[T], thd: &[T]) -> (Vec<T>, Vec<T>) {
        let mut dl = vec![T::zero(); JOINTS];
        let mut dm = vec![T::zero(); JOINTS];
        if let Some(te) = &self.transmission_error {
            for i in 0..JOINTS {
                let kd = th[i].sin() * (te[i] * self.stiffness[i]);
                dm[i] -= kd.clone() / self.gear[i];
                dl[i] += kd;
            }
        }
        if let Some(fr) = &self.friction {
            for i in 0..JOINTS {
                dm[i] += fr[i].torque(&thd[i]);
            }
        }
        (dl, dm)
    }

    /// The state derivative of `x = (q, q̇, θ, θ̇)` (24 values) under motor torques `tau`.
    pub fn derivative(&self, x: &[f64], tau: &[f64]) -> Result<Vec<f64>, RoboticsError> {
        if x.len() != 4 * JOINTS {
            return Err(RoboticsError::Dimension {
                what: "flexible-joint state",
                got: x.len(),
                expected: 4 * JOINTS,
            });
        }
        let (q, rest) = x.split_at(JOINTS);
        let (qd, rest) = rest.split_at(JOINTS);
        let (th, thd) = rest.split_at(JOINTS);
        let y = self.transmission(q, qd, th, thd);
        let (dl, dm) = self.disturbances(th, thd);
        let link: Vec<f64> = y.iter().zip(&dl).map(|(a, b)| a + b).collect();
        let qdd = forward_dynamics(&self.chain, q, qd, &link)?;
        let mut out = Vec::with_capacity(4 * JOINTS);
        out.extend_from_slice(qd);
        out.extend(qdd);
        out.extend_from_slice(thd);
        for i in 0..JOINTS {
            out.push((tau[i] + dm[i] - y[i] / self.gear[i]) / self.rotor[i]);
        }
        Ok(out)
    }

    /// The state at rest at `q` with the transmission carrying the static load: `θ` such that
    /// `K (R⁻¹θ - q) + d_ℓ = G(q)` (one fixed-point refinement for the transmission error).
    pub fn rest_state(&self, q: &[f64]) -> Result<Vec<f64>, RoboticsError> {
        let g = crate::dynamics::gravity_torques(&self.chain, q)?;
        let mut th: Vec<f64> = (0..JOINTS)
            .map(|i| self.gear[i] * (q[i] + g[i] / self.stiffness[i]))
            .collect();
        for _ in 0..3 {
            let (dl, _) = self.disturbances(&th, &[0.0; JOINTS]);
            for i in 0..JOINTS {
                th[i] = self.gear[i] * (q[i] + (g[i] - dl[i]) / self.stiffness[i]);
            }
        }
        let mut x = q.to_vec();
        x.extend([0.0; JOINTS]);
        x.extend(th);
        x.extend([0.0; JOINTS]);
        Ok(x)
    }

    /// The motor torque that holds the rest state `x` (gravity through the gears, minus the
    /// transmission-error reaction).
    pub fn holding_torque(&self, x: &[f64]) -> Vec<f64> {
        let (q, rest) = x.split_at(JOINTS);
        let (qd, rest) = rest.split_at(JOINTS);
        let (th, thd) = rest.split_at(JOINTS);
        let y = self.transmission(q, qd, th, thd);
        let (_, dm) = self.disturbances(th, thd);
        (0..JOINTS).map(|i| y[i] / self.gear[i] - dm[i]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_modes_are_table_3_1() {
        let p = FlexPlant::reference().unwrap();
        let (f, z) = p.joint_modes(&REFERENCE_POSE).unwrap();
        for i in 0..JOINTS {
            assert!(
                (f[i] / TABLE_3_1_FREQUENCIES_HZ[i] - 1.0).abs() < 0.10,
                "{f:?}"
            );
            assert!((z[i] / TABLE_3_1_DAMPING[i] - 1.0).abs() < 0.25, "{z:?}");
        }
    }

    #[test]
    fn the_rest_state_is_an_equilibrium() {
        let p = FlexPlant::reference().unwrap();
        let x = p.rest_state(&REFERENCE_POSE).unwrap();
        let tau = p.holding_torque(&x);
        let dx = p.derivative(&x, &tau).unwrap();
        let worst = dx.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(worst < 1e-6, "{dx:?}");
    }

    #[test]
    fn friction_opposes_motion_and_peaks_at_breakaway() {
        let f = Friction {
            coulomb: 1.0,
            stiction: 1.5,
            stribeck_velocity: 5.0,
            viscous: 0.01,
            smoothing: 0.05,
        };
        assert!(f.torque(&1.0) < 0.0 && f.torque(&-1.0) > 0.0);
        assert!(f.torque(&0.5) < -1.4, "breakaway above Coulomb");
        assert!((f.torque(&20.0) + 1.0 + 0.2).abs() < 1e-3);
    }
}
