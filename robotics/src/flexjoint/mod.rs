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
//! `f_i = √(K_i / M_ii(q_ref)) / 2π`, `ζ_i = D_i / (2 √(K_i M_ii(q_ref)))`.
//! [`FlexPlant::reference`] chooses `K`, `D` so that these are Table 3.1's values;
//! [`FlexPlant::joint_modes`] computes them back from the plant. With every joint flexible the
//! same linearisation has coupled modes ([`locked_motor_modes`]), and the strong inertial
//! coupling of this arm (joints 2-3, and 1-4-6 at the reference pose) moves them far from the
//! single-joint values; no diagonal `K` can place the coupled modes of joints 2 and 3 at 4.7
//! and 5.9 Hz (for a 2 x 2 block the frequency ratio is at least `√((1+c)/(1-c))`, `c` the
//! normalised inertial coupling), so Table 3.1 is matched by the single-joint modes.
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
/// The TCP the laser tracker measures: a point on link 6 (link coordinates, m), 0.15 m out of
/// the flange along its normal and 0.1 m off the joint-6 axis (as on a welding gun), so every
/// joint's motion moves it.
pub const TCP_POINT: [f64; 3] = [0.15, 0.0, 0.1];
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
    /// damping ratios, in joint order.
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

    /// The coupled locked-motor modes at `q` ([`locked_motor_modes`]) in joint order of their
    /// assignment, with the frequencies (Hz) and damping ratios of the damped eigenvalues
    /// ([`damped_modes`]).
    pub fn coupled_modes(&self, q: &[f64]) -> Result<(Vec<f64>, Vec<f64>), RoboticsError> {
        let modes = locked_motor_modes(&self.chain, q, &self.stiffness, &self.damping)?;
        let damped = damped_modes(&self.chain, q, &self.stiffness, &self.damping, &modes)?;
        let mut f = vec![0.0; JOINTS];
        let mut z = vec![0.0; JOINTS];
        for (m, (fd, zd)) in modes.iter().zip(damped) {
            f[m.joint] = fd;
            z[m.joint] = zd;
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

/// A coupled mode of the locked-motor linearisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency (Hz).
    pub f_hz: f64,
    /// Modal damping ratio `φᵀ D φ / 2ω`.
    pub zeta: f64,
    /// The joint it belongs to (largest kinetic-energy share, one-to-one).
    pub joint: usize,
    /// The mass-normalised shape φ.
    pub shape: Vec<f64>,
}

/// Eigenvalues and eigenvectors (the columns of the returned matrix) of a symmetric matrix,
/// by the cyclic Jacobi method.
pub fn symmetric_eigen(a: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = a.len();
    let mut m = a.to_vec();
    let mut v = vec![vec![0.0; n]; n];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..100 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..n {
            for j in 0..n {
                if i == j {
                    diag += m[i][j] * m[i][j];
                } else {
                    off += m[i][j] * m[i][j];
                }
            }
        }
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if m[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * m[p][q]);
                let t = if theta == 0.0 {
                    1.0
                } else {
                    theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
                };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k][p], m[k][q]);
                    m[k][p] = c * mkp - s * mkq;
                    m[k][q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p][k], m[q][k]);
                    m[p][k] = c * mpk - s * mqk;
                    m[q][k] = s * mpk + c * mqk;
                }
                for row in v.iter_mut() {
                    let (vp, vq) = (row[p], row[q]);
                    row[p] = c * vp - s * vq;
                    row[q] = s * vp + c * vq;
                }
            }
        }
    }
    ((0..n).map(|i| m[i][i]).collect(), v)
}

/// The coupled locked-motor modes at `q` for stiffness `k` and damping `d` (module doc).
pub fn locked_motor_modes(
    chain: &Chain,
    q: &[f64],
    k: &[f64],
    d: &[f64],
) -> Result<Vec<Mode>, RoboticsError> {
    let m = mass_matrix(chain, q)?;
    let n = m.len();
    // Cholesky M = L Lᵀ, then A = L⁻¹ K L⁻ᵀ (K diagonal).
    let mut l = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut s = m[j][j];
        for p in 0..j {
            s -= l[j][p] * l[j][p];
        }
        if s.is_nan() || s <= 0.0 {
            return Err(RoboticsError::NotPositiveDefinite { index: j, value: s });
        }
        l[j][j] = s.sqrt();
        for i in j + 1..n {
            let mut s = m[i][j];
            for p in 0..j {
                s -= l[i][p] * l[j][p];
            }
            l[i][j] = s / l[j][j];
        }
    }
    // Linv = L⁻¹ by forward substitution.
    let mut linv = vec![vec![0.0; n]; n];
    for c in 0..n {
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for p in 0..i {
                s -= l[i][p] * linv[p][c];
            }
            linv[i][c] = s / l[i][i];
        }
    }
    let mut a = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            a[i][j] = (0..n).map(|p| linv[i][p] * k[p] * linv[j][p]).sum();
        }
    }
    let (vals, vecs) = symmetric_eigen(&a);
    let mut modes: Vec<(f64, Vec<f64>)> = (0..n)
        .map(|c| {
            // φ = L⁻ᵀ v.
            let phi: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|p| linv[p][i] * vecs[p][c]).sum())
                .collect();
            (vals[c].max(0.0).sqrt(), phi)
        })
        .collect();
    modes.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Energy shares and the greedy one-to-one assignment.
    let mut pairs = Vec::with_capacity(n * n);
    for (c, (_, phi)) in modes.iter().enumerate() {
        for i in 0..n {
            let mphi: f64 = (0..n).map(|p| m[i][p] * phi[p]).sum();
            pairs.push(((phi[i] * mphi).abs(), i, c));
        }
    }
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut joint_of = vec![usize::MAX; n];
    let mut taken = vec![false; n];
    for (_, i, c) in pairs {
        if joint_of[c] == usize::MAX && !taken[i] {
            joint_of[c] = i;
            taken[i] = true;
        }
    }
    Ok(modes
        .into_iter()
        .zip(joint_of)
        .map(|((w, phi), joint)| {
            let dd: f64 = (0..n).map(|i| d[i] * phi[i] * phi[i]).sum();
            Mode {
                f_hz: w / (2.0 * PI),
                zeta: dd / (2.0 * w),
                joint,
                shape: phi,
            }
        })
        .collect())
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Cx(f64, f64);

impl Cx {
    fn add(self, o: Cx) -> Cx {
        Cx(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: Cx) -> Cx {
        Cx(self.0 - o.0, self.1 - o.1)
    }
    fn mul(self, o: Cx) -> Cx {
        Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn conj(self) -> Cx {
        Cx(self.0, -self.1)
    }
    fn abs2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
    fn div(self, o: Cx) -> Cx {
        let d = o.abs2();
        Cx(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
}

/// Solves the complex system `a x = b` by Gaussian elimination with partial pivoting.
fn solve_complex(mut a: Vec<Vec<Cx>>, mut b: Vec<Cx>) -> Option<Vec<Cx>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs2().total_cmp(&a[j][c].abs2()))?;
        if a[p][c].abs2() == 0.0 || a[p][c].abs2().is_nan() {
            return None;
        }
        a.swap(p, c);
        b.swap(p, c);
        for r in c + 1..n {
            let f = a[r][c].div(a[c][c]);
            for k in c..n {
                a[r][k] = a[r][k].sub(f.mul(a[c][k]));
            }
            b[r] = b[r].sub(f.mul(b[c]));
        }
    }
    for c in (0..n).rev() {
        let mut s = b[c];
        for k in c + 1..n {
            s = s.sub(a[c][k].mul(b[k]));
        }
        b[c] = s.div(a[c][c]);
    }
    Some(b)
}

/// The damped modes of the locked-motor linearisation: the complex eigenvalues of
/// `[[0, I], [-M⁻¹K, -M⁻¹D]]` nearest each undamped mode of [`locked_motor_modes`], by
/// Rayleigh-quotient inverse iteration started from that mode. Returns, per mode of
/// `modes` (same order), the natural frequency `|λ| / 2π` (Hz) and damping `-Re λ / |λ|`:
/// with non-proportional damping these are what a free vibration shows.
pub fn damped_modes(
    chain: &Chain,
    q: &[f64],
    k: &[f64],
    d: &[f64],
    modes: &[Mode],
) -> Result<Vec<(f64, f64)>, RoboticsError> {
    let m = mass_matrix(chain, q)?;
    let n = m.len();
    // M⁻¹K and M⁻¹D column by column.
    let mut mk = vec![vec![0.0; n]; n];
    let mut md = vec![vec![0.0; n]; n];
    for c in 0..n {
        let mut e = vec![0.0; n];
        e[c] = 1.0;
        let x = ident::solve_dense(&m, &e)?;
        for r in 0..n {
            mk[r][c] = x[r] * k[c];
            md[r][c] = x[r] * d[c];
        }
    }
    let mut a = vec![vec![0.0; 2 * n]; 2 * n];
    for i in 0..n {
        a[i][n + i] = 1.0;
        for j in 0..n {
            a[n + i][j] = -mk[i][j];
            a[n + i][n + j] = -md[i][j];
        }
    }
    let apply = |x: &[Cx]| -> Vec<Cx> {
        (0..2 * n)
            .map(|r| (0..2 * n).fold(Cx(0.0, 0.0), |s, c| s.add(Cx(a[r][c], 0.0).mul(x[c]))))
            .collect()
    };
    let mut out = Vec::with_capacity(modes.len());
    for mode in modes {
        let w = 2.0 * PI * mode.f_hz;
        let z = mode.zeta.min(0.9);
        let mut sigma = Cx(-z * w, w * (1.0 - z * z).sqrt());
        let mut x: Vec<Cx> = mode.shape.iter().map(|p| Cx(*p, 0.0)).collect();
        x.extend(mode.shape.iter().map(|p| sigma.mul(Cx(*p, 0.0))));
        for _ in 0..30 {
            let shifted: Vec<Vec<Cx>> = (0..2 * n)
                .map(|r| {
                    (0..2 * n)
                        .map(|c| {
                            let v = Cx(a[r][c], 0.0);
                            if r == c {
                                v.sub(sigma)
                            } else {
                                v
                            }
                        })
                        .collect()
                })
                .collect();
            let Some(y) = solve_complex(shifted, x.clone()) else {
                break; // σ is an eigenvalue to working precision
            };
            let norm = y.iter().map(|v| v.abs2()).sum::<f64>().sqrt();
            x = y.iter().map(|v| Cx(v.0 / norm, v.1 / norm)).collect();
            let ax = apply(&x);
            let num = x
                .iter()
                .zip(&ax)
                .fold(Cx(0.0, 0.0), |s, (xi, ai)| s.add(xi.conj().mul(*ai)));
            let next = num; // xᴴx = 1
            let done = next.sub(sigma).abs2() < 1e-24 * next.abs2();
            sigma = next;
            if done {
                break;
            }
        }
        let mag = sigma.abs2().sqrt();
        out.push((mag / (2.0 * PI), -sigma.0 / mag));
    }
    Ok(out)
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
    fn coupled_modes_solve_the_generalised_eigenproblem() {
        let p = FlexPlant::reference().unwrap();
        let m = mass_matrix(&p.chain, &REFERENCE_POSE).unwrap();
        let modes =
            locked_motor_modes(&p.chain, &REFERENCE_POSE, &p.stiffness, &p.damping).unwrap();
        let mut joints: Vec<usize> = modes.iter().map(|m| m.joint).collect();
        joints.sort_unstable();
        assert_eq!(joints, (0..JOINTS).collect::<Vec<_>>());
        for md in &modes {
            let w2 = (2.0 * PI * md.f_hz).powi(2);
            let phi = &md.shape;
            let mut norm = 0.0;
            for i in 0..JOINTS {
                let mphi: f64 = (0..JOINTS).map(|j| m[i][j] * phi[j]).sum();
                norm += phi[i] * mphi;
                let res = p.stiffness[i] * phi[i] - w2 * mphi;
                assert!(
                    res.abs() < 1e-6 * p.stiffness[i].max(1.0),
                    "mode {md:?}: {res}"
                );
            }
            assert!((norm - 1.0).abs() < 1e-9, "{norm}");
        }
    }

    #[test]
    fn damped_modes_match_the_exact_values_under_stiffness_proportional_damping() {
        // D = α K: the modes stay real, ζ_k = α ω_k / 2 exactly.
        let p = FlexPlant::reference().unwrap();
        let alpha = 0.004;
        let d: Vec<f64> = p.stiffness.iter().map(|k| alpha * k).collect();
        let modes = locked_motor_modes(&p.chain, &REFERENCE_POSE, &p.stiffness, &d).unwrap();
        let damped = damped_modes(&p.chain, &REFERENCE_POSE, &p.stiffness, &d, &modes).unwrap();
        for (m, (f, z)) in modes.iter().zip(damped) {
            let w = 2.0 * PI * m.f_hz;
            assert!((f / m.f_hz - 1.0).abs() < 1e-9, "{f} vs {}", m.f_hz);
            assert!(
                (z - alpha * w / 2.0).abs() < 1e-9,
                "{z} vs {}",
                alpha * w / 2.0
            );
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
