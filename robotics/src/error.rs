//! Errors of model construction and evaluation.

/// What went wrong building or evaluating a robot model.
#[derive(Debug, thiserror::Error)]
pub enum RoboticsError {
    /// The URDF text could not be parsed.
    #[error("URDF parse error: {0}")]
    Urdf(#[from] urdf_rs::UrdfError),
    /// A URDF element (link or joint, by name) with data no robot has.
    #[error("URDF {item}: {problem}")]
    InvalidUrdf {
        /// The element, e.g. ``link `link_3` ``.
        item: String,
        /// What is wrong and what is expected.
        problem: crate::urdf_check::UrdfProblem,
    },
    /// The drive-data TOML could not be parsed.
    #[error("drive data: {0}")]
    DrivesToml(#[from] toml::de::Error),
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
    /// Inconsistent robot data: a link, joint, drive or sphere and what is wrong with it.
    #[error("{item}: {problem}")]
    ModelData {
        /// The link, joint, drive or sphere, by name.
        item: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A setting or argument outside its domain.
    #[error("{what} must be {expected}, got {got}")]
    InvalidSetting {
        /// The setting.
        what: &'static str,
        /// What is allowed.
        expected: &'static str,
        /// The value given.
        got: String,
    },
    /// A wafer test case the thesis does not define.
    #[error("wafer test case {0} does not exist; use 1 or 2")]
    UnknownWaferCase(u8),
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
    /// Inverse kinematics stopped making progress before reaching the target pose.
    #[error("inverse kinematics stalled at pose error {error:.3e}; start closer to the target")]
    IkStalled {
        /// The remaining pose error.
        error: f64,
    },
    /// Inverse kinematics used its iterations without reaching the target pose.
    #[error("inverse kinematics did not converge in {iterations} iterations (pose error {error:.3e}); start closer to the target")]
    IkMaxIterations {
        /// The iteration limit.
        iterations: usize,
        /// The remaining pose error.
        error: f64,
    },
    /// The simulator's adaptive Runge–Kutta step failed (step size underflow).
    #[error("integration failed at t = {t} s; loosen the tolerances or shorten the sample")]
    Integration {
        /// Time of the failed step (s).
        t: f64,
    },
    /// The path-velocity-decomposition baseline found no admissible S-curve.
    #[error("PVD baseline: {0}")]
    NoBaseline(&'static str),
    /// The path-velocity-decomposition baseline found no collision-free via path.
    #[error("PVD baseline: no collision-free via path found (clearance {clearance:.4} m)")]
    NoClearPath {
        /// The best path's smallest clearance (m).
        clearance: f64,
    },
    /// A symbolic NLP (the SI shaper design) could not be built.
    #[error("SI design NLP: {0}")]
    SymbolicNlp(#[from] ocp_nlp::SymbolicNlpError),
    /// The SI shaper design NLP failed.
    #[error("SI design NLP: {0}")]
    Nlp(#[from] ocp_nlp::NlpError),
}

impl RoboticsError {
    /// [`RoboticsError::ModelData`] of `item` (a link, joint, drive or sphere, named).
    pub fn data(item: impl Into<String>, problem: &'static str) -> Self {
        RoboticsError::ModelData {
            item: item.into(),
            problem,
        }
    }

    /// [`RoboticsError::InvalidSetting`]: `what` must be `expected`, got `got`.
    pub fn setting(
        what: &'static str,
        expected: &'static str,
        got: impl std::fmt::Display,
    ) -> Self {
        RoboticsError::InvalidSetting {
            what,
            expected,
            got: got.to_string(),
        }
    }
}
