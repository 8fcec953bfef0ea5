//! Errors of the AMPL interface: every one names the construct and the byte offset.

use thiserror::Error;

use crate::memory::{human_bytes, AllocError};

/// An error reading an `.nl` file or writing a `.sol` file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NlError {
    /// The file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        message: String,
    },
    /// The input does not follow the `.nl` format.
    #[error("byte {offset}: {construct}: {message}")]
    Syntax {
        /// Byte offset (from the start of the file) of the token that failed.
        offset: usize,
        /// The construct being read (a header line, a segment, an expression, ...).
        construct: String,
        /// What is wrong.
        message: String,
    },
    /// A text file whose last line has no final newline: it was cut short (a number cut
    /// inside its digits would otherwise read as a different number).
    #[error(
        "line {line} (byte {offset}): the file ends inside a line (no final newline): \
         truncated file? Write it again, complete."
    )]
    Truncated {
        /// The 1-based line the file ends in.
        line: usize,
        /// Byte offset of the start of that line.
        offset: usize,
    },
    /// A well-formed construct this solver does not handle (complementarity, logical
    /// constraints, integer variables, imported functions, non-smooth rounding operators, ...).
    #[error("byte {offset}: unsupported {construct}: {message}")]
    Unsupported {
        /// Byte offset of the construct.
        offset: usize,
        /// The construct.
        construct: String,
        /// Why, and what to do instead.
        message: String,
    },
    /// The header declares a model larger than the memory limit allows; nothing of that size
    /// was allocated.
    #[error(
        "the header declares {n_vars} variables and {n_cons} constraints, estimated to need {} \
         to read, above the memory limit of {}; raise the limit (max_memory=SIZE) if the \
         machine has the memory",
        human_bytes(*estimate),
        human_bytes(*limit)
    )]
    TooLarge {
        /// Variables declared.
        n_vars: usize,
        /// Constraints declared.
        n_cons: usize,
        /// The estimate, in bytes.
        estimate: u64,
        /// The limit, in bytes.
        limit: u64,
    },
    /// A buffer of the model could not be allocated.
    #[error(transparent)]
    OutOfMemory(#[from] AllocError),
    /// The model read fine but cannot be turned into an NLP.
    #[error("building the NLP: {message}")]
    Model {
        /// What went wrong.
        message: String,
    },
}

impl NlError {
    /// The model could not be turned into an NLP (no such objective, compilation failed).
    pub fn model(message: impl Into<String>) -> NlError {
        NlError::Model {
            message: message.into(),
        }
    }

    /// The byte offset the error refers to, if any.
    pub fn offset(&self) -> Option<usize> {
        match self {
            NlError::Io { .. }
            | NlError::Model { .. }
            | NlError::TooLarge { .. }
            | NlError::OutOfMemory(_) => None,
            NlError::Syntax { offset, .. }
            | NlError::Unsupported { offset, .. }
            | NlError::Truncated { offset, .. } => Some(*offset),
        }
    }
}
