//! ocp-core: the modelling language for optimal control problems
//!
//! ```text
//! min  phi(x(t0), x(tf), t0, tf, p) + int_t0^tf L(x, u, p, t) dt
//! s.t. x' = f(x, u, p, t),  c_lo <= c(x, u, p, t) <= c_hi,  b_lo <= b(x(t0), x(tf), t0, tf, p) <= b_hi
//! ```
//!
//! Its place in the layers: it builds on ocp-ad (every expression is an [`ocp_ad::Expr`]) and
//! knows nothing of discretisation; ocp-transcribe turns its [`Model`] into an NLP and solves
//! it, robotics writes the thesis problems with it.
//!
//! Build a problem with [`Ocp`] (or read one from a TOML file with [`file::load`]), validate it
//! with [`Ocp::build`] into a [`Model`], and hand that to a transcription (ocp-transcribe).
//! [`ode::rk45`] integrates ODEs for whoever simulates a model's dynamics.
//!
//! ```
//! use ocp_core::{At, ModelError, Ocp};
//!
//! // A cart of unknown mass pushed from rest to rest in minimum time.
//! let mut ocp = Ocp::new("cart");
//! let [x, v] = ocp.states(["x", "v"]);
//! let f = ocp.control("f");
//! let mass = ocp.fixed_parameter("mass", 2.0);
//! let tf = ocp.free_final_time(0.1..=10.0, 2.0);
//! ocp.ode(&x, v.clone());
//! ocp.ode(&v, &f / &mass);
//! ocp.bounds(&f, -1..=1);
//! ocp.initial([(&x, 0.0), (&v, 0.0)]);
//! ocp.final_([(&x, 1.0), (&v, 0.0)]);
//! ocp.point(0.5, &v, ..=1.0).named("speed at half time");
//! ocp.minimize(tf);
//! let model = ocp.build()?;
//! assert_eq!(model.path[0].at, At::Point(0.5));
//! assert_eq!(model.fixed_parameter("mass").map(|p| p.value), Some(2.0));
//!
//! // Mistakes are typed errors that say how to fix them.
//! let mut wrong = ocp.clone();
//! wrong.minimize(x.clone());
//! let e = wrong.build().unwrap_err();
//! assert!(e.to_string().contains("final_value(&x)"));
//! # Ok::<(), ModelError>(())
//! ```
#![warn(missing_docs)]

pub mod bounds;
pub mod error;
pub mod file;
pub mod guess;
pub mod model;
pub mod ocp;
pub mod ode;
pub mod parse;

pub use bounds::{Bounds, IntoBounds};
pub use error::{GuessError, ModelError};
pub use file::{load, load_str, FileError};
pub use guess::Guess;
pub use model::{At, FixedParameter, Kind, Model, Time, Variable};
pub use ocp::{Constraint, Ocp};
pub use parse::{parse, ParseError, Scope};
