//! The crate's setup errors: invalid options or problem data, found before a solve starts.
//! Solver outcomes are not errors; they are a [`crate::Status`].

use std::fmt;

use thiserror::Error;

/// Setup errors: invalid options or inconsistent problem data. Solver failures are not errors;
/// they are reported in [`crate::Solution::status`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NlpError {
    /// An option has an invalid value.
    #[error("invalid option {name} = {value}: {reason}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// The offending value.
        value: String,
        /// What is required.
        reason: &'static str,
    },
    /// A warm-start vector has the wrong length.
    #[error("{what} of the warm start: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// Which vector: "x", "lambda", "z_l" or "z_u".
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A variable or constraint bound pair breaks the rules of [`crate::validated`].
    #[error(transparent)]
    Bounds(#[from] BoundError),
    /// A sparsity pattern entry lies outside its matrix.
    #[error(
        "{matrix} pattern entry {entry} = ({row}, {col}) lies outside the {rows} x {cols} \
         matrix; patterns use 0-based (row, col) indices"
    )]
    PatternOutOfRange {
        /// The Jacobian or the Hessian.
        matrix: Matrix,
        /// Entry number in the pattern.
        entry: usize,
        /// Its row.
        row: usize,
        /// Its column.
        col: usize,
        /// Rows of the matrix (`m` for the Jacobian, `n` for the Hessian).
        rows: usize,
        /// Columns of the matrix (`n`).
        cols: usize,
    },
    /// A starting value is not finite.
    #[error("{what}[{index}] of the starting point is not finite; start from finite values")]
    NonFiniteStart {
        /// "x", "lambda", "z_l" or "z_u".
        what: &'static str,
        /// Offending index.
        index: usize,
    },
}

/// What a bound pair belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundOn {
    /// A variable: `x_L <= x_j <= x_U`.
    Variable,
    /// A constraint row: `g_L <= g_i(x) <= g_U`.
    Constraint,
}

impl fmt::Display for BoundOn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BoundOn::Variable => "variable",
            BoundOn::Constraint => "constraint",
        })
    }
}

/// A derivative matrix of the problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    /// The constraint Jacobian (`m x n`).
    Jacobian,
    /// The Hessian of the Lagrangian (`n x n`).
    Hessian,
}

impl fmt::Display for Matrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Matrix::Jacobian => "jacobian",
            Matrix::Hessian => "hessian",
        })
    }
}

/// A bound pair `[lower, upper]` that no solver accepts (the rules: [`crate::validated`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BoundError {
    /// A bound is NaN.
    #[error(
        "{on} {index}: bound pair [{lower}, {upper}] holds a NaN; for no bound use \
         +-inf (or a magnitude >= 1e19)"
    )]
    NaN {
        /// Variable or constraint.
        on: BoundOn,
        /// Its index.
        index: usize,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// The lower bound exceeds the upper bound.
    #[error("{on} {index}: lower bound {lower} > upper bound {upper}; swap or widen them")]
    LowerAboveUpper {
        /// Variable or constraint.
        on: BoundOn,
        /// Its index.
        index: usize,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// Both bounds are the same infinity (`[+inf, +inf]` or `[-inf, -inf]`, counting
    /// magnitudes >= 1e19 as infinite): no finite value satisfies them.
    #[error(
        "{on} {index}: bound pair [{lower}, {upper}] admits no finite value (magnitudes >= \
         1e19 are infinite); give a finite bound"
    )]
    NoFiniteValue {
        /// Variable or constraint.
        on: BoundOn,
        /// Its index.
        index: usize,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
}

impl BoundError {
    /// The index of the offending variable or constraint.
    pub fn index(&self) -> usize {
        match *self {
            BoundError::NaN { index, .. }
            | BoundError::LowerAboveUpper { index, .. }
            | BoundError::NoFiniteValue { index, .. } => index,
        }
    }
}
