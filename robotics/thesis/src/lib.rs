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
//! [`ch6`] (Chapters 3, 4 and 6: shapers, the ITEE problem and the robustness study),
//! [`control_cli`] (`thesis control`, Chapters 2-3 on the flexible-joint robot: [`control`],
//! [`control_rbf`], [`control_settle`], [`control_figures`]),
//! [`report`] (`thesis all`) and [`robot`] (`thesis robot`: a URDF checked and described).
//! [`cli`] parses the command line; [`plot`] draws figures (plotters, SVG), [`figures`]
//! holds the thesis figures, [`doc`] renders the report as Markdown and HTML, and [`files`]
//! writes the outputs; [`motion`] reads a solved model's joint motion for the library's checks.
//!
//! The wafer robot's test case 2, raw (the thesis's 20 knots, no refinement):
//!
//! ```
//! let run = thesis::wafer::run_wafer(2, 20, 0.0, false)?;
//! println!("{}", thesis::wafer::summary_line(&run.result));
//! assert!(run.result.solve.tf < run.result.baseline_tf);
//! # Ok::<(), thesis::ThesisError>(())
//! ```
#![warn(missing_docs)]

pub mod ch6;
pub mod cli;
pub mod control;
pub mod control_cli;
pub mod control_figures;
pub mod control_rbf;
pub mod control_settle;
pub mod doc;
pub mod error;
pub mod figures;
pub mod files;
pub mod motion;
pub mod plot;
pub mod report;
pub mod robot;
pub mod sixaxis;
pub mod table53;
pub mod wafer;

pub use error::ThesisError;

use ocp_transcribe::OcpSolution;
use serde::Serialize;

/// What the JSON of every robot solve holds: how it ended, the optimum, the work, the
/// verification, and the knot solution.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolveReport {
    /// Solver status of the last round.
    pub status: String,
    /// Optimal cost.
    pub objective: f64,
    /// Final time (s).
    pub tf: f64,
    /// Interior-point iterations over all rounds.
    pub iterations: usize,
    /// Time in the NLP solver (s).
    pub solve_time_s: f64,
    /// Model, transcription, solves and refinement (s).
    pub total_time_s: f64,
    /// Largest constraint violation at the knots.
    pub max_violation_knots: f64,
    /// Largest constraint violation on the verification's dense grid.
    pub max_violation_dense: f64,
    /// Whether the solution is verified (`ocp_transcribe::Verification::verified`: solved,
    /// the re-simulated dynamics within the mesh tolerance, the dense checks passed).
    pub verified: bool,
    /// Why not, if not.
    pub reason: String,
    /// Largest relative state defect of the re-simulation at the knots.
    pub max_defect_resimulated: f64,
    /// The mesh intervals with their degrees.
    pub mesh: Vec<ocp_transcribe::MeshInterval>,
    /// Per mesh solved: size, error, objective, iterations, time.
    pub mesh_history: Vec<ocp_transcribe::MeshRound>,
    /// Knots of the final mesh.
    pub knots: usize,
    /// Check points added by the verification.
    pub check_points: usize,
    /// Knot times (s).
    pub times: Vec<f64>,
    /// Joint positions `q1..qn` at the knots, `[knot][joint]`.
    pub q: Vec<Vec<f64>>,
}

impl SolveReport {
    /// The report of `sol` for a robot of `joints` joints, `total_time_s` measured by the run.
    pub fn of(sol: &OcpSolution, joints: usize, total_time_s: f64) -> SolveReport {
        SolveReport {
            status: format!("{:?}", sol.status),
            objective: sol.objective,
            tf: sol.tf,
            iterations: sol.iterations,
            solve_time_s: sol.timings.solve_s,
            total_time_s,
            max_violation_knots: sol.verification.max_violation_knots,
            max_violation_dense: sol.verification.max_violation_dense,
            verified: sol.verification.verified,
            reason: sol.verification.reason.clone(),
            max_defect_resimulated: sol.verification.max_defect_resimulated,
            mesh: sol.mesh_intervals(),
            mesh_history: sol.mesh_history.clone(),
            knots: sol.times.len(),
            check_points: sol.check_points.len(),
            times: sol.times.clone(),
            q: (0..sol.times.len())
                .map(|j| (0..joints).map(|i| sol.states[i].values[j]).collect())
                .collect(),
        }
    }
}
