//! ocp-core (temporary)
#![warn(missing_docs)]
pub mod bounds;
pub mod error;
pub mod guess;
