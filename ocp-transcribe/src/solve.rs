//! Solving a model: validate the options, compile once, then the rounds of [`crate::refine`].

use std::time::Instant;

use ocp_core::{Model, Ocp};

use crate::error::TranscribeError;
use crate::options::{SolverOptions, Transcription};
use crate::refine::Compiled;
use crate::solution::{OcpSolution, Timings};

/// `ocp.solve(&Transcription::chebyshev_lobatto(20), &SolverOptions::default())`.
pub trait Solve {
    /// Validates, transcribes, solves and verifies.
    fn solve(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<OcpSolution, TranscribeError>;
}

impl Solve for Ocp {
    fn solve(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<OcpSolution, TranscribeError> {
        let t = Instant::now();
        let model = self.build()?;
        let build = t.elapsed().as_secs_f64();
        let mut sol = solve(&model, tr, opts)?;
        sol.timings.build_s += build;
        sol.timings.total_s += build;
        Ok(sol)
    }
}

/// Solves `model` with transcription `tr`: the refinement loop if asked, verification always.
pub fn solve(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
) -> Result<OcpSolution, TranscribeError> {
    solve_from(model, tr, opts, None)
}

/// [`solve`] warm-started from a previous solution (same transcription: its NLP iterate and
/// multipliers; otherwise its interpolated trajectories).
pub fn solve_warm(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: &OcpSolution,
) -> Result<OcpSolution, TranscribeError> {
    previous.check()?;
    solve_from(model, tr, opts, Some(previous))
}

fn solve_from(
    model: &Model,
    tr: &Transcription,
    opts: &SolverOptions,
    previous: Option<&OcpSolution>,
) -> Result<OcpSolution, TranscribeError> {
    let started = Instant::now();
    opts.validate()?;
    let mut compiled = Compiled::new(model, opts)?;
    let timings = Timings {
        build_s: compiled.kf.build_s,
        derivatives_s: compiled.kf.derivatives_s,
        ..Timings::default()
    };
    compiled.solve(tr, opts, previous, timings, started)
}
