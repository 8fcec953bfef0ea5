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
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A result could not be serialised.
    #[error("serialising a result: {0}")]
    Json(#[from] serde_json::Error),
    /// An output path that cannot be written, found before the run: nothing was solved.
    #[error("cannot write {path}: {source}; nothing was solved: fix the path and run again")]
    OutputPath {
        /// The file or directory.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A file or directory could not be written after the work (the results printed so far
    /// stand; the file does not).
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
    /// The process exit code for this error: 2 for bad input found before any work (an input
    /// file that cannot be read or is not a valid robot, an output path that cannot be
    /// written), 3 for an output that could not be written after the work, 1 for everything
    /// else (a model or solve that failed).
    pub fn exit_code(&self) -> u8 {
        match self {
            ThesisError::Read { .. }
            | ThesisError::InvalidRobot { .. }
            | ThesisError::OutputPath { .. } => 2,
            ThesisError::Io { .. } => 3,
            _ => 1,
        }
    }
}

/// The result of a thesis run.
pub type Result<T, E = ThesisError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    fn io_error() -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::PermissionDenied, "denied")
    }

    #[test]
    fn exit_codes_tell_bad_input_from_a_failed_write_after_the_work() {
        let path = PathBuf::from("out.json");
        let before = ThesisError::OutputPath {
            path: path.clone(),
            source: io_error(),
        };
        let after = ThesisError::Io {
            path,
            source: io_error(),
        };
        assert_eq!(before.exit_code(), 2);
        assert!(
            before.to_string().contains("nothing was solved"),
            "{before}"
        );
        assert_eq!(after.exit_code(), 3);
        let failed = ThesisError::MissingTrajectory("q1".into());
        assert_eq!(failed.exit_code(), 1);
    }
}
