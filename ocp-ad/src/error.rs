//! Typed errors of ocp-ad.

use thiserror::Error;

/// Everything that can go wrong when building, compiling or evaluating functions.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AdError {
    /// The number of inputs passed to a function does not match its signature.
    #[error("function `{function}`: expected {expected} inputs, got {got} (pass one value per input symbol, in the order given to `Function::new`)")]
    InputLength {
        /// Function name.
        function: String,
        /// Number of inputs in the signature.
        expected: usize,
        /// Number of inputs given.
        got: usize,
    },
    /// The output buffer has the wrong length.
    #[error("function `{function}`: expected an output buffer of length {expected}, got {got}")]
    OutputLength {
        /// Function name.
        function: String,
        /// Number of outputs of the function.
        expected: usize,
        /// Length of the buffer given.
        got: usize,
    },
    /// An output depends on a symbol that is not among the inputs.
    #[error(
        "function `{function}`: output {output} depends on symbol `{name}`, which is not an input; add it to the inputs, or `substitute` a value for it"
    )]
    UnknownSymbol {
        /// Function name.
        function: String,
        /// Name of the free symbol.
        name: String,
        /// Index of the first output found to depend on it.
        output: usize,
    },
    /// An input of a function is not a symbol.
    #[error("function `{function}`: input {index} is not a symbol but `{expr}`; inputs are symbols made by `Expr::symbol` (compile the expression as an output instead)")]
    NotASymbol {
        /// Function name.
        function: String,
        /// Index of the offending input.
        index: usize,
        /// The expression given, printed.
        expr: String,
    },
    /// The same symbol appears twice among the inputs.
    #[error("function `{function}`: symbol `{name}` appears twice among the inputs (at {first} and {second}); give each input once")]
    DuplicateInput {
        /// Function name.
        function: String,
        /// Symbol name.
        name: String,
        /// First index.
        first: usize,
        /// Second index.
        second: usize,
    },
    /// A workspace created by another function was passed to `eval_into`.
    #[error("function `{function}`: the workspace was created for another function; make one with this function's `workspace()`")]
    WorkspaceMismatch {
        /// Function name.
        function: String,
    },
    /// Matrix or vector dimensions do not fit the operation.
    #[error("dimension mismatch in {op}: {lhs:?} vs {rhs:?}")]
    DimensionMismatch {
        /// The operation.
        op: &'static str,
        /// Shape (rows, cols) of the left operand.
        lhs: (usize, usize),
        /// Shape (rows, cols) of the right operand.
        rhs: (usize, usize),
    },
    /// A scalar was required but something of another shape was given.
    #[error("{what}: expected a scalar (1 x 1), got shape {shape:?}")]
    NotScalar {
        /// What needed the scalar.
        what: String,
        /// The shape given.
        shape: (usize, usize),
    },
    /// A function is too large for the 32-bit register indices of the tape.
    #[error("function `{function}` is too large for a tape ({nodes} nodes, register indices are 32-bit); split it into several functions")]
    TooLarge {
        /// Function name.
        function: String,
        /// Number of nodes.
        nodes: usize,
    },
}
