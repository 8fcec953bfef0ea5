//! ocp-core: the modelling language for optimal control problems
//!
//! ```text
//! min  phi(x(t0), x(tf), t0, tf, p) + int_t0^tf L(x, u, p, t) dt
//! s.t. x' = f(x, u, p, t),  c_lo <= c(x, u, p, t) <= c_hi,  b_lo <= b(x(t0), x(tf), t0, tf, p) <= b_hi
//! ```
//!
//! Build a problem with [`Ocp`] (or read one from a TOML file with [`file::load`]), validate it
//! with [`Ocp::build`] into a [`Model`], and hand that to a transcription (ocp-transcribe).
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
