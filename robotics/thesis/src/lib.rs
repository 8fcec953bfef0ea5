//! thesis: the application that solves, verifies and reports the examples of Zhao (2018) that
//! the `robotics` crate expresses as `ocp-core` models.
//!
//! ```text
//!   thesis               this crate: settings, runs, studies, plots, report, CLI
//!     |     \
//!     |    ocp-transcribe  OCP -> NLP, verification, refinement
//!     |       |      \
//!   robotics  |       \    robots and the thesis problems as ocp-core models
//!     |   \   |        \
//!     |   ocp-core    ocp-nlp
//!      \      |       /
//!           ocp-ad
//! ```
//!
//! Each command of the `thesis` binary is a function here, so tests and benches call the runs
//! directly: [`wafer`] (Section 5.4, wafer robot), [`sixaxis`] (Section 5.4, 6-axis robot, and
//! the solver settings every 6-axis run uses), [`table53`] (the grid of Table 5.3, in parallel),
//! [`ch6`] (Chapters 3, 4 and 6: shapers, the ITEE problem and the robustness study) and
//! [`report`] (`thesis all`). [`cli`] parses the command line; [`svg`] and [`files`] write the
//! outputs; [`motion`] reads a solved model's joint motion for the library's checks.
//!
//! The wafer robot's test case 2, raw (the thesis's 20 knots, no refinement):
//!
//! ```
//! let run = thesis::wafer::run_wafer(2, 20, 0.0, false)?;
//! println!("{}", thesis::wafer::summary_line(&run.result));
//! assert!(run.result.tf < run.result.baseline_tf);
//! # Ok::<(), thesis::ThesisError>(())
//! ```
#![warn(missing_docs)]

pub mod ch6;
pub mod cli;
pub mod error;
pub mod files;
pub mod motion;
pub mod report;
pub mod sixaxis;
pub mod svg;
pub mod table53;
pub mod wafer;

pub use error::ThesisError;

use ocp_transcribe::OcpSolution;

/// The joint positions `q1..qn` of `sol` at its knots, `[knot][joint]` (the JSON results).
pub fn knot_positions(sol: &OcpSolution, n: usize) -> Vec<Vec<f64>> {
    (0..sol.times.len())
        .map(|j| (0..n).map(|i| sol.states[i].values[j]).collect())
        .collect()
}
