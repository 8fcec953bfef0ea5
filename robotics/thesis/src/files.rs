//! Writing the app's outputs: one place that names the path in every I/O error.

use std::path::Path;

use serde::Serialize;

use crate::error::{Result, ThesisError};

/// Creates `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| ThesisError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Writes `text` to `path`.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|source| ThesisError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `value` to `path` as pretty-printed JSON.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    write_text(path, &serde_json::to_string_pretty(value)?)
}
