//! The thesis figures the runs here reproduce, drawn with [`crate::plot`], each numbered as
//! the thesis numbers it: [`wafer`] (Figs. 5.8-5.12), [`sixaxis`] (Figs. 5.15-5.20) and
//! [`shaping`] (Figs. 3.2, 3.5, 3.11, 4.3-4.5, 4.9, 4.12 and 6.4-6.10).

pub mod shaping;
pub mod sixaxis;
pub mod wafer;

use std::path::Path;

use serde::Serialize;

use crate::error::Result;
use crate::files::{create_dir, write_text};
use crate::plot::{thesis_number, Figure, Rgb};

/// A figure written to disk: its file name, title and report caption.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Drawn {
    /// File name inside the output directory.
    pub file: String,
    /// The title drawn on it (names the thesis figure).
    pub title: String,
    /// What it shows, which thesis figure it mirrors and how ours differs.
    pub caption: String,
}

impl Drawn {
    /// The thesis figure it mirrors (`"5.10"`), from its title.
    pub fn thesis_number(&self) -> Option<String> {
        thesis_number(&self.title)
    }
}

/// Renders `fig` and writes it to `dir/file` (the directory created if needed).
pub fn write_figure(dir: &Path, file: &str, fig: &Figure) -> Result<Drawn> {
    create_dir(dir)?;
    write_text(&dir.join(file), &fig.svg()?)?;
    Ok(Drawn {
        file: file.to_string(),
        title: fig.title.clone(),
        caption: fig.caption.clone(),
    })
}

/// The file names of `drawn`.
pub fn names(drawn: &[Drawn]) -> Vec<String> {
    drawn.iter().map(|d| d.file.clone()).collect()
}

/// Grey of robot poses.
pub const POSE_GREY: Rgb = (90, 90, 90);

/// Evenly spaced instants `0, tf/(n-1), ..., tf`.
pub fn instants(tf: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| tf * k as f64 / (n.max(2) - 1) as f64)
        .collect()
}

/// Column `i` of rows `[k][i]`.
pub fn column<const N: usize>(rows: &[[f64; N]], i: usize) -> Vec<f64> {
    rows.iter().map(|r| r[i]).collect()
}
