//! Typed errors of model building and problem files.

use thiserror::Error;

/// Why a model is invalid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// An expression uses a symbol that is not allowed where it is used.
    #[error("unknown symbol in {context}: {detail}")]
    UnknownSymbol {
        /// Where (e.g. "dynamics", "path constraint c0").
        context: String,
        /// What ocp-ad reported (names the symbol).
        detail: String,
    },
    /// The dynamics have the wrong number of components.
    #[error("dynamics have {got} components, but the problem has {expected} states")]
    DynamicsLength {
        /// Number of states.
        expected: usize,
        /// Number of dynamics expressions.
        got: usize,
    },
    /// No dynamics were given.
    #[error("no dynamics given")]
    NoDynamics,
    /// No final time was given.
    #[error("no final time given (use fixed_final_time or free_final_time)")]
    NoFinalTime,
    /// Bounds with `lo > hi` (or an empty infinite interval).
    #[error("empty bounds for {what}: lo = {lo} > hi = {hi}")]
    EmptyBounds {
        /// What the bounds are for.
        what: String,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// A free time without finite bounds.
    #[error("free {which} needs finite bounds")]
    FreeTimeUnbounded {
        /// "t0" or "tf".
        which: String,
    },
    /// The final time cannot exceed the initial time.
    #[error("the final time must exceed the initial time: min tf = {tf_min} <= max t0 = {t0_max}")]
    TimeOrder {
        /// Largest possible initial time.
        t0_max: f64,
        /// Smallest possible final time.
        tf_min: f64,
    },
    /// A NaN or infinite number where a finite one is needed.
    #[error("not a finite number: {what}")]
    NotFinite {
        /// Which number.
        what: String,
    },
    /// Something that must be a variable of the problem is not.
    #[error("{context}: `{expr}` is not a variable of the problem")]
    NotAVariable {
        /// The builder call.
        context: String,
        /// The expression given.
        expr: String,
    },
    /// Two variables with the same name (or a reserved name: t, t0, tf).
    #[error("duplicate or reserved name `{0}`")]
    DuplicateName(String),
    /// An initial guess that cannot be used.
    #[error("invalid guess for {variable}: {reason}")]
    InvalidGuess {
        /// The variable.
        variable: String,
        /// Why.
        reason: String,
    },
}
