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
        reason: GuessError,
    },
    /// A state, control or derivative used directly in an endpoint expression.
    #[error(
        "{context} uses `{variable}` itself, a trajectory; endpoint expressions are evaluated \
         at the ends: write `final_value(&{variable})` for its value at tf (or \
         `initial_value(&{variable})` at t0)"
    )]
    TrajectoryInEndpointExpr {
        /// "the Mayer cost" or the boundary constraint.
        context: String,
        /// The variable's name.
        variable: String,
    },
    /// The path time `t` used in an endpoint expression.
    #[error(
        "{context} uses the path time `t`; at the ends write the final time (`final_time()`, tf) \
         or the initial time (`initial_time()`, t0)"
    )]
    TimeInEndpointExpr {
        /// "the Mayer cost" or the boundary constraint.
        context: String,
    },
    /// A builder call that needs a state got another kind of variable.
    #[error("{context}: `{name}` is not a state (only states have dynamics)")]
    NotAState {
        /// The builder call.
        context: String,
        /// The variable's name.
        name: String,
    },
    /// A state without an equation given by [`Ocp::ode`](crate::Ocp::ode).
    #[error("no equation for the state `{state}`: add `ocp.ode(&{state}, rhs)`")]
    MissingOde {
        /// The state's name.
        state: String,
    },
    /// A state with two equations.
    #[error("two equations for the state `{state}`: give each state one `ode`")]
    DuplicateOde {
        /// The state's name.
        state: String,
    },
    /// Dynamics given both ways.
    #[error("dynamics given both by `dynamics([...])` and by `ode(&x, rhs)`: use one of the two")]
    MixedDynamics,
    /// A point constraint outside the horizon.
    #[error("a point constraint at s = {s}: s is the fraction of the horizon, in [0, 1]")]
    InvalidPoint {
        /// The fraction given.
        s: f64,
    },
    /// A builder call that does not apply to a fixed parameter.
    #[error(
        "{context}: `{name}` is a fixed parameter, a known value; change it with \
         `set_parameter` between solves, or make it a decision variable with `parameter`"
    )]
    FixedParameterMisuse {
        /// The builder call.
        context: String,
        /// The parameter's name.
        name: String,
    },
}

/// Why an initial guess cannot be used.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GuessError {
    /// A NaN or infinite number.
    #[error("not a finite number")]
    NotFinite,
    /// No samples, or not as many values as abscissae.
    #[error("{values} values for {abscissae} abscissae: needs as many values as abscissae, at least one")]
    Lengths {
        /// Number of abscissae (times or fractions).
        abscissae: usize,
        /// Number of values.
        values: usize,
    },
    /// A via point outside the horizon.
    #[error("the via point at s = {s} is outside the horizon: s is its fraction, in [0, 1]")]
    FractionOutside {
        /// The fraction given.
        s: f64,
    },
    /// Abscissae that go back.
    #[error("abscissae must be non-decreasing: entry {index} is {value} after {previous}")]
    Decreasing {
        /// Index of the offending abscissa.
        index: usize,
        /// Its value.
        value: f64,
        /// The one before it.
        previous: f64,
    },
}
