//! robotics: rigid-body kinematics and dynamics generic over the scalar, sphere collision
//! models, and the examples of Zhao (2018).
//!
//! - [`model`], [`urdf`]: serial chains from URDF (via `urdf-rs`; fixed links lumped) or from
//!   standard DH tables (per-joint sign and offset);
//! - [`kinematics`]: link poses, point velocities and accelerations (5.36d), (6.17), geometric
//!   Jacobians, the tool-frame angular velocity; [`ik`]: numerical inverse kinematics;
//! - [`dynamics`]: inverse dynamics (RNEA), mass matrix (CRBA), gravity and Coriolis terms, the
//!   Christoffel Coriolis matrix, energies, forward dynamics; [`drives`]: gear ratios and rotor
//!   inertias, `R τ_m = [M + R J_m R] q̈ + C q̇ + G` (6.2) and its time derivative (5.42b);
//! - [`collision`]: sphere models and the constraints (5.10), (5.36e)-(5.36f), (5.41c)-(5.41e);
//! - [`models`]: the thesis's robots (`models/m16ib20.urdf`, `models/m16ib20_drives.toml`,
//!   the planar wafer robot) with their sphere sets; the inertial and drive values and the wafer
//!   geometry are **estimates** (robot-models.md), the limits are Tables 5.1 and 5.2;
//! - [`wafer`], [`sixaxis`]: the problems (5.33)-(5.36) and (5.37)-(5.43) as `ocp-core` models;
//!   [`pvd`]: the path-velocity-decomposition baseline for the wafer robot.
//!
//! Everything that describes the robot is generic over [`Scalar`] (`f64`, `Dual`, `HyperDual`,
//! `Expr`), so one code path gives numbers for simulation, exact derivatives, and symbolic
//! graphs for the optimiser. Units: SI, angles in radians (degrees only in the drive TOML).
#![warn(missing_docs)]
// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

pub mod collision;
pub mod drives;
pub mod dynamics;
pub mod error;
pub mod flexible;
pub mod ik;
pub mod itee;
pub mod kinematics;
pub mod model;
pub mod models;
pub mod pvd;
pub mod scalar;
pub mod shaping;
pub mod sixaxis;
pub mod spatial;
pub mod urdf;
pub mod wafer;

pub use error::RoboticsError;
pub use scalar::Scalar;
