//! robotics: rigid-body kinematics and dynamics generic over the scalar, sphere collision
//! models, input shaping, and the thesis problems of Zhao (2018) expressed as `ocp-core` models.
//!
//! ```text
//!   thesis               the app (robotics/thesis): solves, verifies, studies, reports
//!     |     \
//!     |    ocp-transcribe  OCP -> NLP, verification, refinement
//!     |       |      \
//!   robotics  |       \    this crate: robots and the thesis problems as models
//!     |   \   |        \
//!     |   ocp-core    ocp-nlp   (robotics uses both: models, and the SI shaper's NLP)
//!      \      |       /
//!           ocp-ad
//! ```
//!
//! This crate builds models; it does not transcribe, solve or report them (that is the
//! `thesis` app's part), so it depends on `ocp-ad`, `ocp-core` and `ocp-nlp` only.
//!
//! - [`model`], [`urdf`]: serial chains from URDF (via `urdf-rs`; fixed links lumped) or from
//!   standard DH tables (per-joint sign and offset); [`urdf_check`]: the URDF's names, numbers
//!   and tree checked before a chain is built; [`spatial`]: rigid transforms over
//!   `ocp_ad::linalg`'s `Vec3` and `Mat3`;
//! - [`kinematics`]: link poses, point velocities and accelerations (5.36d), (6.17), geometric
//!   Jacobians, the tool-frame angular velocity; [`ik`]: numerical inverse kinematics;
//! - [`dynamics`]: inverse dynamics (RNEA), mass matrix (CRBA), gravity and Coriolis terms, the
//!   Christoffel Coriolis matrix, energies, forward dynamics; [`drives`]: gear ratios and rotor
//!   inertias, `R τ_m = [M + R J_m R] q̈ + C q̇ + G` (6.2) and its time derivative (5.42b);
//! - [`collision`]: sphere models and the constraints (5.10), (5.36e)-(5.36f), (5.41c)-(5.41e);
//! - [`models`]: the thesis's robots (`models/m16ib20.urdf`, `models/m16ib20_drives.toml`,
//!   the planar wafer robot) with their sphere sets; the inertial and drive values and the wafer
//!   geometry are **our estimates**, documented in `robotics/models/README.md`; the limits are
//!   Tables 5.1 and 5.2;
//! - [`wafer`], [`sixaxis`], [`itee`]: the problems (5.33)-(5.36), (5.37)-(5.43) and
//!   (6.18)-(6.22) as `ocp-core` models, with dense checks of a motion given as a function of
//!   time; [`pvd`]: the path-velocity-decomposition baseline for the wafer robot;
//! - [`shaping`]: ZV, ZVD, EI and SI shapers, zero-time-delay shaping (Chapters 3-4);
//!   [`flexible`]: the flexible payload and the residual-vibration simulator (Chapter 6);
//! - [`flexjoint`]: the flexible-joint robot (2.1a)-(2.1b), its 1 kHz simulator and the
//!   identification of Section 3.4 (Chapters 2-3).
//!
//! Everything that describes the robot is generic over [`Scalar`] (`f64`, `Dual`, `HyperDual`,
//! `Expr`), so one code path gives numbers for simulation, exact derivatives, and symbolic
//! graphs for the optimiser. Units: SI, angles in radians (degrees only in the drive TOML).
//!
//! The same kinematics gives numbers and a model:
//!
//! ```
//! use robotics::kinematics::frame_pose;
//! use robotics::models::m16ib20;
//! use robotics::wafer::{wafer_case, wafer_ocp};
//!
//! // The M-16iB/20's flange at q = 0 (the URDF's geometry).
//! let chain = m16ib20()?;
//! let flange = frame_pose(&chain, &[0.0; 6], "flange")?;
//! assert!((flange.pos.x - 0.990).abs() < 1e-12 && (flange.pos.z - 1.395).abs() < 1e-12);
//!
//! // The wafer robot's time-optimal problem of test case 1 as an ocp-core model:
//! // states (q, q̇, q̈), the jerk as control; a transcription solves it (see the thesis app).
//! let (q0, qf) = wafer_case(1)?;
//! let model = wafer_ocp(q0, qf, 0.0)?.ocp.build().expect("a valid model");
//! assert_eq!((model.states.len(), model.controls.len()), (9, 3));
//! # Ok::<(), robotics::RoboticsError>(())
//! ```
#![warn(missing_docs)]
// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

pub mod collision;
pub mod drives;
pub mod dynamics;
pub mod error;
pub mod flexible;
pub mod flexjoint;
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
pub mod urdf_check;
pub mod wafer;

pub use error::RoboticsError;
pub use scalar::Scalar;
