//! Typed errors of transcription and solution.

use thiserror::Error;

use crate::nlp::CheckPoint;
use crate::options::OptionsError;
use crate::solution::SolutionError;

/// Why a problem could not be transcribed or solved.
#[derive(Debug, Error)]
pub enum TranscribeError {
    /// The model is invalid.
    #[error(transparent)]
    Model(#[from] ocp_core::ModelError),
    /// The solver options are invalid.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// Compiling or evaluating a knot function or its derivatives failed.
    #[error("knot functions: {0}")]
    Ad(#[from] ocp_ad::AdError),
    /// Too few knots for the method.
    #[error("{method} needs at least {min} knots, got {got}: give `Transcription` more knots")]
    TooFewKnots {
        /// Method name.
        method: &'static str,
        /// Minimum.
        min: usize,
        /// Given.
        got: usize,
    },
    /// A check point on a variable bound names no grid variable.
    #[error(
        "check point at s = {} names grid variable {}, but the model has {grid_variables} \
         (states, controls, derivatives)", .point.s, .point.c
    )]
    NoSuchCheckVariable {
        /// The check point.
        point: CheckPoint,
        /// Number of grid variables of the model.
        grid_variables: usize,
    },
    /// A check point names a path constraint that is not imposed on the whole interval.
    #[error(
        "check point at s = {} names path constraint {}, which is not a whole-interval path \
         constraint (`At::Path`): check points impose only those", .point.s, .point.c
    )]
    NotAPathConstraint {
        /// The check point.
        point: CheckPoint,
    },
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
    InvalidWarmStart(#[from] SolutionError),
    /// The bounds of a variable and its initial or final condition do not intersect.
    #[error(
        "infeasible: the bounds of `{variable}` and its {end} condition do not intersect; widen \
         one of them"
    )]
    EmptyEndpointBounds {
        /// Variable name.
        variable: String,
        /// "initial" or "final".
        end: &'static str,
    },
    /// An equation that is not finite at the initial guess, found before the NLP starts.
    #[error(
        "{equation} is {value} at t = {t} at the initial guess: give a guess (`Ocp::guess`) or \
         bounds that keep it finite there"
    )]
    NotFiniteAtGuess {
        /// Which equation: the dynamics of a state, a path constraint, a derivative definition.
        equation: String,
        /// The time of the grid point.
        t: f64,
        /// Its value there (NaN or infinite).
        value: f64,
    },
    /// A parameter name that is not a fixed parameter of the model.
    #[error(
        "`{name}` is {}; the fixed parameters are: {}",
        if *.optimised {
            "an optimised parameter (the solver chooses its value), not a fixed one"
        } else {
            "no parameter of the model"
        },
        names_or_none(.fixed)
    )]
    NotAFixedParameter {
        /// The name given.
        name: String,
        /// Whether it names an optimised parameter.
        optimised: bool,
        /// The fixed parameters.
        fixed: Vec<String>,
    },
    /// A fixed parameter set to NaN or infinity.
    #[error("the fixed parameter `{name}` cannot be {value}: give a finite value")]
    NotFiniteParameter {
        /// The parameter.
        name: String,
        /// The value given.
        value: f64,
    },
    /// The transcription would need more memory than [`crate::SolverOptions::max_memory`].
    #[error(
        "{method} with {knots} knots and {check_points} check points needs about {} (estimated \
         before allocating), over the limit of {} (`max_memory`, `--max-memory`): reduce the \
         knots or the check points, or raise the limit",
        crate::memory::human_bytes(*.estimate), crate::memory::human_bytes(*.limit)
    )]
    TooLarge {
        /// Method name.
        method: &'static str,
        /// Knots of the transcription.
        knots: usize,
        /// Check points it would impose.
        check_points: u64,
        /// The estimate, in bytes.
        estimate: u64,
        /// The limit, in bytes.
        limit: u64,
    },
    /// An allocation of a transcription buffer failed.
    #[error(
        "out of memory allocating {what} ({}): reduce the knots or the check points, or lower \
         `max_memory` (`--max-memory`) below what the machine can give",
        crate::memory::human_bytes(*.bytes)
    )]
    OutOfMemory {
        /// The buffer.
        what: &'static str,
        /// Its size in bytes.
        bytes: u64,
    },
    /// The NLP solver rejected the problem.
    #[error("NLP solver: {0}")]
    Nlp(#[from] ocp_nlp::NlpError),
}

/// `a, b, c`, or `none (declare one with Ocp::fixed_parameter)`.
fn names_or_none(names: &[String]) -> String {
    if names.is_empty() {
        "none (declare one with `Ocp::fixed_parameter`)".into()
    } else {
        names.join(", ")
    }
}
