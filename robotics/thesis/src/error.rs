//! Errors of the thesis runs: a model error from robotics or ocp-core, a failed transcription
//! or solve, a file that cannot be written, or a bad command-line value.

use std::path::PathBuf;

/// What stopped a thesis run.
#[derive(Debug, thiserror::Error)]
pub enum ThesisError {
    /// Building or evaluating a robot model failed.
    #[error(transparent)]
    Robotics(#[from] robotics::RoboticsError),
    /// An `ocp-core` model could not be built.
    #[error(transparent)]
    Model(#[from] ocp_core::ModelError),
    /// Transcription or solve failed.
    #[error(transparent)]
    Transcribe(#[from] ocp_transcribe::TranscribeError),
    /// A result could not be serialised.
    #[error("serialising a result: {0}")]
    Json(#[from] serde_json::Error),
    /// A file or directory could not be written.
    #[error("writing {path}: {source}; check that the directory is writable")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file that cannot be read.
    #[error("reading {path}: {source}; check the path")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A URDF that does not describe a valid robot (`thesis robot`).
    #[error("{path}: {source}")]
    InvalidRobot {
        /// The URDF file.
        path: PathBuf,
        /// What is wrong with it.
        source: robotics::RoboticsError,
    },
    /// A solution without a trajectory the run needs (not a solution of the expected model).
    #[error("the solution has no trajectory `{0}`; pass a solution of the matching model")]
    MissingTrajectory(String),
    /// A command-line value out of its range.
    #[error("{what} must be {expected}, got `{got}`")]
    InvalidArgument {
        /// The option.
        what: &'static str,
        /// What is allowed.
        expected: &'static str,
        /// The value given.
        got: String,
    },
    /// A start or target pose of `thesis poses` inside an obstacle or the workspace margin.
    #[error("pose `{name}`: an end point is not clear ({clearance:.3} m); move it away from the obstacles")]
    PoseNotClear {
        /// The pose pair.
        name: String,
        /// Its smallest clearance (m).
        clearance: f64,
    },
}

impl ThesisError {
    /// The process exit code for this error: 2 for an input file that cannot be read or is
    /// not a valid robot, 1 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            ThesisError::Read { .. } | ThesisError::InvalidRobot { .. } => 2,
            _ => 1,
        }
    }
}

/// The result of a thesis run.
pub type Result<T, E = ThesisError> = std::result::Result<T, E>;
