//! Errors of model construction and evaluation.

/// What went wrong building or evaluating a robot model.
#[derive(Debug, thiserror::Error)]
pub enum RoboticsError {
    /// The URDF text could not be parsed.
    #[error("URDF parse error: {0}")]
    Urdf(String),
    /// A link name that the model does not have.
    #[error("link `{0}` not found")]
    UnknownLink(String),
    /// A frame name that the model does not have.
    #[error("frame `{0}` not found")]
    UnknownFrame(String),
    /// No serial chain connects the requested links.
    #[error("no serial chain from `{base}` to `{tip}`")]
    NoChain {
        /// Requested base link.
        base: String,
        /// Requested tip link.
        tip: String,
    },
    /// A joint type the serial-chain model does not support.
    #[error("joint `{name}`: unsupported type {kind}")]
    UnsupportedJoint {
        /// Joint name.
        name: String,
        /// Its URDF type.
        kind: String,
    },
    /// Inconsistent model data.
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// The drive-data TOML could not be read.
    #[error("drive data: {0}")]
    Drives(String),
    /// A vector of the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The expected length.
        expected: usize,
    },
    /// A matrix that should be positive definite is not (numerically).
    #[error("matrix not positive definite: pivot {index} is {value}")]
    NotPositiveDefinite {
        /// Pivot index.
        index: usize,
        /// Pivot value.
        value: f64,
    },
}
