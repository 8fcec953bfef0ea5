//! Typed errors of transcription and solution.

use thiserror::Error;

/// Why a problem could not be transcribed or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TranscribeError {
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ocp_core::ModelError),
    /// Compiling a knot function or its derivatives failed.
    #[error("compiling knot functions: {0}")]
    Ad(String),
    /// Too few knots for the method.
    #[error("{method} needs at least {min} knots, got {got}")]
    TooFewKnots {
        /// Method name.
        method: &'static str,
        /// Minimum.
        min: usize,
        /// Given.
        got: usize,
    },
    /// A check point that refers to nothing.
    #[error("invalid check point: {0}")]
    InvalidCheckPoint(String),
    /// A starting point of the wrong length.
    #[error("starting point has {got} values, the NLP has {expected} variables")]
    InvalidStart {
        /// NLP size.
        expected: usize,
        /// Given.
        got: usize,
    },
    /// A previous solution that cannot seed a warm start.
    #[error("invalid warm start: {0}")]
    InvalidWarmStart(String),
    /// The transcribed problem is infeasible by construction.
    #[error("infeasible: {0}")]
    Infeasible(String),
    /// The NLP solver rejected the problem.
    #[error("NLP solver: {0}")]
    Nlp(String),
    /// Reading or writing a file.
    #[error("{0}")]
    Io(String),
}
