//! ocp-transcribe: direct transcription of optimal control problems into sparse NLPs.
#![warn(missing_docs)]

pub mod chebyshev;
pub mod grid;
