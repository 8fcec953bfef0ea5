//! Motor drives: gear ratios, rotor inertias and actuator limits, and the motor-side dynamics
//! (5.38b), (6.2).
//!
//! With `R = diag(gear ratios)`, `J_m = diag(rotor inertias)` and an ideal, frictionless
//! transmission, the motor equation `J_m R q̈ = τ_m - R⁻¹ τ` (5.38b) combines with the link
//! dynamics `τ = M q̈ + C q̇ + G` (5.38a) into (6.2):
//! `R τ_m = [M(q) + R J_m R] q̈ + C(q, q̇) q̇ + G(q)`.
//! The planner's torque limits (Table 5.2, (5.42a)) bound this *scaled motor torque* `R τ_m`,
//! i.e. the motor torque referred to the joint side; its time derivative is
//! `R τ̇_m = R J_m R q⃛ + τ̇` (5.42b).

use ocp_ad::{Dual, Expr};
use serde::Deserialize;

use crate::dynamics::{bias_torques, inverse_dynamics, mass_matrix, solve_spd};
use crate::error::RoboticsError;
use crate::model::Chain;
use crate::scalar::Scalar;

/// Drive data and actuator limits of one joint. Angles in the TOML are in degrees.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    /// Joint name (must match the chain's joint).
    pub joint: String,
    /// Gear ratio R (motor turns per joint turn).
    pub gear_ratio: f64,
    /// Rotor inertia J_m (kg m²), motor side.
    pub rotor_inertia: f64,
    /// Lower joint position limit (deg).
    pub position_min_deg: f64,
    /// Upper joint position limit (deg).
    pub position_max_deg: f64,
    /// Joint speed limit (deg/s).
    pub velocity_max_deg_s: f64,
    /// Limit of the scaled motor torque |R τ_m| (N m).
    pub scaled_torque_max: f64,
    /// Limit of the scaled motor torque rate |R τ̇_m| (N m/s).
    pub scaled_torque_rate_max: f64,
}

/// The drives of every joint, in chain order.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drives {
    /// One entry per joint.
    pub drive: Vec<Drive>,
}

impl Drives {
    /// Reads drive data from TOML text (`[[drive]]` tables).
    pub fn from_toml_str(text: &str) -> Result<Drives, RoboticsError> {
        let d: Drives = toml::from_str(text)?;
        for (i, dr) in d.drive.iter().enumerate() {
            if dr.gear_ratio.is_nan()
                || dr.gear_ratio <= 0.0
                || dr.rotor_inertia.is_nan()
                || dr.rotor_inertia < 0.0
            {
                return Err(RoboticsError::data(
                    format!("drive {i} (`{}`)", dr.joint),
                    "gear ratio must be > 0 and rotor inertia >= 0",
                ));
            }
            if dr.position_min_deg.is_nan() || dr.position_min_deg >= dr.position_max_deg {
                return Err(RoboticsError::data(
                    format!("drive {i} (`{}`)", dr.joint),
                    "position_min_deg must be below position_max_deg",
                ));
            }
        }
        Ok(d)
    }

    /// Checks that the drives match the chain's joints, in order and by name.
    pub fn check(&self, chain: &Chain) -> Result<(), RoboticsError> {
        chain.check_len("drives", self.drive.len())?;
        for (d, j) in self.drive.iter().zip(&chain.joints) {
            if d.joint != j.name {
                return Err(RoboticsError::data(
                    format!("drive `{}` (at joint `{}`)", d.joint, j.name),
                    "does not match the chain's joint; list the drives in joint order",
                ));
            }
        }
        Ok(())
    }

    /// Gear ratios R.
    pub fn gear_ratios(&self) -> Vec<f64> {
        self.drive.iter().map(|d| d.gear_ratio).collect()
    }

    /// Reflected rotor inertias `R² J_m` (the diagonal of `R J_m R`).
    pub fn reflected_inertia(&self) -> Vec<f64> {
        self.drive
            .iter()
            .map(|d| d.gear_ratio * d.gear_ratio * d.rotor_inertia)
            .collect()
    }

    /// Position limits (rad): (lower, upper).
    pub fn position_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.drive
                .iter()
                .map(|d| d.position_min_deg.to_radians())
                .collect(),
            self.drive
                .iter()
                .map(|d| d.position_max_deg.to_radians())
                .collect(),
        )
    }

    /// Speed limits (rad/s).
    pub fn velocity_limits(&self) -> Vec<f64> {
        self.drive
            .iter()
            .map(|d| d.velocity_max_deg_s.to_radians())
            .collect()
    }

    /// Scaled motor torque limits |R τ_m| (N m).
    pub fn torque_limits(&self) -> Vec<f64> {
        self.drive.iter().map(|d| d.scaled_torque_max).collect()
    }

    /// Scaled motor torque-rate limits |R τ̇_m| (N m/s).
    pub fn torque_rate_limits(&self) -> Vec<f64> {
        self.drive
            .iter()
            .map(|d| d.scaled_torque_rate_max)
            .collect()
    }

    /// Scaled motor torque `R τ_m = [M + R J_m R] q̈ + C q̇ + G` (6.2).
    pub fn scaled_motor_torque<T: Scalar>(
        &self,
        chain: &Chain,
        q: &[T],
        qd: &[T],
        qdd: &[T],
    ) -> Result<Vec<T>, RoboticsError> {
        self.check(chain)?;
        let tau = inverse_dynamics(chain, q, qd, qdd)?;
        Ok(tau
            .into_iter()
            .zip(qdd)
            .zip(self.reflected_inertia())
            .map(|((t, a), r2j)| t + a.clone() * r2j)
            .collect())
    }

    /// Motor torque `τ_m` itself: the scaled torque divided by R.
    pub fn motor_torque<T: Scalar>(
        &self,
        chain: &Chain,
        q: &[T],
        qd: &[T],
        qdd: &[T],
    ) -> Result<Vec<T>, RoboticsError> {
        let s = self.scaled_motor_torque(chain, q, qd, qdd)?;
        Ok(s.into_iter()
            .zip(self.gear_ratios())
            .map(|(t, r)| t / r)
            .collect())
    }

    /// The mass matrix with the reflected rotor inertias, `M(q) + R J_m R`.
    pub fn mass_matrix_with_rotors<T: Scalar>(
        &self,
        chain: &Chain,
        q: &[T],
    ) -> Result<Vec<Vec<T>>, RoboticsError> {
        self.check(chain)?;
        let mut m = mass_matrix(chain, q)?;
        for (i, r2j) in self.reflected_inertia().into_iter().enumerate() {
            m[i][i] += T::from(r2j);
        }
        Ok(m)
    }

    /// Forward dynamics with the drives (6.19a):
    /// `q̈ = [M + R J_m R]⁻¹ (R τ_m - C q̇ - G)`, given the scaled motor torque `R τ_m`.
    pub fn forward_dynamics<T: Scalar>(
        &self,
        chain: &Chain,
        q: &[T],
        qd: &[T],
        scaled_torque: &[T],
    ) -> Result<Vec<T>, RoboticsError> {
        chain.check_len("scaled_torque", scaled_torque.len())?;
        let m = self.mass_matrix_with_rotors(chain, q)?;
        let h = bias_torques(chain, q, qd)?;
        let rhs: Vec<T> = scaled_torque
            .iter()
            .zip(h)
            .map(|(t, h)| t.clone() - h)
            .collect();
        solve_spd(&m, &rhs)
    }

    /// Scaled motor torque rate `R τ̇_m = R J_m R q⃛ + τ̇` (5.42b) along a motion passing
    /// through `(q, q̇, q̈, q⃛)`: the exact time derivative of [`Self::scaled_motor_torque`],
    /// by forward-mode dual numbers through the inverse dynamics (`q + q̇ ε`, `q̇ + q̈ ε`,
    /// `q̈ + q⃛ ε`).
    pub fn scaled_torque_rate(
        &self,
        chain: &Chain,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        qddd: &[f64],
    ) -> Result<Vec<f64>, RoboticsError> {
        chain.check_len("qddd", qddd.len())?;
        chain.check_len("qdd", qdd.len())?;
        chain.check_len("qd", qd.len())?;
        chain.check_len("q", q.len())?;
        let dual = |a: &[f64], b: &[f64]| -> Vec<Dual> {
            a.iter().zip(b).map(|(&x, &y)| Dual::new(x, y)).collect()
        };
        let t = self.scaled_motor_torque(chain, &dual(q, qd), &dual(qd, qdd), &dual(qdd, qddd))?;
        Ok(t.into_iter().map(|d| d.du).collect())
    }

    /// The symbolic scaled torque rate `R τ̇_m = R J_m R q⃛ + τ̇` (5.42b), with
    /// `τ̇ = ∂τ/∂q q̇ + ∂τ/∂q̇ q̈ + ∂τ/∂q̈ q⃛` by a symbolic Jacobian-vector product. `q`, `qd`,
    /// `qdd` must be symbols (the state); `qddd` any expressions.
    pub fn scaled_torque_rate_expr(
        &self,
        chain: &Chain,
        q: &[Expr],
        qd: &[Expr],
        qdd: &[Expr],
        qddd: &[Expr],
    ) -> Result<Vec<Expr>, RoboticsError> {
        chain.check_len("qddd", qddd.len())?;
        if let Some(x) = q.iter().chain(qd).chain(qdd).find(|x| !x.is_symbol()) {
            return Err(RoboticsError::setting(
                "scaled_torque_rate_expr's q, qd, qdd",
                "symbols",
                format!("`{x}`"),
            ));
        }
        let tau = self.scaled_motor_torque(chain, q, qd, qdd)?;
        let wrt: Vec<Expr> = q.iter().chain(qd).chain(qdd).cloned().collect();
        let dir: Vec<Expr> = qd.iter().chain(qdd).chain(qddd).cloned().collect();
        Ok(ocp_ad::jvp(&tau, &wrt, &dir))
    }
}
