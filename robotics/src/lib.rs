//! robotics: rigid-body kinematics and dynamics generic over the scalar, sphere collision
//! models, and the examples of Zhao (2018).
//!
//! - [`model`], [`urdf`]: serial chains from URDF or standard DH tables;
//! - [`kinematics`]: link poses, point velocities and accelerations, geometric Jacobians;
//!   [`ik`]: numerical inverse kinematics;
//! - [`dynamics`]: inverse dynamics (RNEA), mass matrix (CRBA), gravity and Coriolis terms,
//!   forward dynamics; [`drives`]: gear ratios and rotor inertias (5.38), (6.2);
//! - [`collision`]: sphere models and the collision constraints (5.10), (5.36e)-(5.36f),
//!   (5.41c)-(5.41e);
//! - [`models`]: the thesis's robots; [`pvd`]: the path-velocity-decomposition baseline.
//!
//! Everything that describes the robot is generic over [`Scalar`], so one code path gives `f64`
//! numbers for simulation and symbolic graphs for the optimiser.
#![warn(missing_docs)]
// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

pub mod collision;
pub mod drives;
pub mod dynamics;
pub mod error;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod models;
pub mod pvd;
pub mod scalar;
pub mod spatial;
pub mod urdf;

pub use error::RoboticsError;
pub use scalar::Scalar;
