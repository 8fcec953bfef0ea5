//! Solving a model: validate the options, compile once, then the refinement rounds; a
//! [`PreparedSolve`] keeps the compiled model for re-solves with other fixed parameters.

use std::borrow::Cow;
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

    /// Validates, builds and compiles once, for [`PreparedSolve::solve`] and re-solves after
    /// [`PreparedSolve::set_parameter`].
    fn prepare(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<PreparedSolve, TranscribeError>;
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

    fn prepare(
        &self,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<PreparedSolve, TranscribeError> {
        let t = Instant::now();
        let model = self.build()?;
        let build = t.elapsed().as_secs_f64();
        let mut prepared = PreparedSolve::new(&model, tr, opts)?;
        prepared.setup.build_s += build;
        prepared.setup.total_s += build;
        Ok(prepared)
    }
}

/// A model transcribed and compiled once (knot functions, derivatives, verification), solved
/// any number of times: after [`PreparedSolve::set_parameter`] changes a fixed parameter, the
/// next [`PreparedSolve::solve`] derives nothing again and warm-starts from the previous
/// solution (its iterate and multipliers, and with `opts.refine` its check points, the
/// refinement rounds running as in [`solve`]).
pub struct PreparedSolve {
    compiled: Compiled<'static>,
    tr: Transcription,
    opts: SolverOptions,
    previous: Option<OcpSolution>,
    /// What the preparation spent, reported by the first solve.
    setup: Timings,
}

impl PreparedSolve {
    /// Validates `opts` and compiles `model` for transcription `tr`.
    pub fn new(
        model: &Model,
        tr: &Transcription,
        opts: &SolverOptions,
    ) -> Result<PreparedSolve, TranscribeError> {
        let started = Instant::now();
        opts.validate()?;
        let model = Cow::Owned(opts.costed(model).into_owned());
        crate::memory::check(
            &model,
            tr,
            crate::memory::uniform_check_points(&model, opts),
            opts,
        )?;
        tr.grid()?;
        let compiled = Compiled::from_costed(model)?;
        let setup = Timings {
            build_s: compiled.kf.build_s,
            derivatives_s: compiled.kf.derivatives_s,
            total_s: started.elapsed().as_secs_f64(),
            ..Timings::default()
        };
        Ok(PreparedSolve {
            compiled,
            tr: *tr,
            opts: opts.clone(),
            previous: None,
            setup,
        })
    }

    /// Sets the value of the fixed parameter `name` (see `Ocp::fixed_parameter`) for the next
    /// solves. An unknown name, or that of an optimised parameter, is an error that lists the
    /// fixed parameters.
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), TranscribeError> {
        let model = self.compiled.model.to_mut();
        match model.fixed_parameters.iter_mut().find(|q| q.name == name) {
            Some(_) if !value.is_finite() => Err(TranscribeError::NotFiniteParameter {
                name: name.to_string(),
                value,
            }),
            Some(q) => {
                q.value = value;
                Ok(())
            }
            None => Err(TranscribeError::NotAFixedParameter {
                name: name.to_string(),
                optimised: model.parameters.iter().any(|p| p.name == name),
                fixed: model
                    .fixed_parameters
                    .iter()
                    .map(|q| q.name.clone())
                    .collect(),
            }),
        }
    }

    /// Solves at the current fixed parameters, warm-started from the last successful solve's
    /// solution (a failed solve's iterate is no better a start than the earlier optimum).
    pub fn solve(&mut self) -> Result<OcpSolution, TranscribeError> {
        let started = Instant::now();
        let setup = std::mem::take(&mut self.setup);
        let mut sol = self.compiled.solve(
            &self.tr,
            &self.opts,
            self.previous.as_ref(),
            Timings {
                total_s: 0.0,
                ..setup
            },
            started,
        )?;
        sol.timings.total_s += setup.total_s;
        if sol.status.is_success() {
            self.previous = Some(sol.clone());
        }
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
    let mut compiled = Compiled::from_costed(opts.costed(model))?;
    let timings = Timings {
        build_s: compiled.kf.build_s,
        derivatives_s: compiled.kf.derivatives_s,
        ..Timings::default()
    };
    compiled.solve(tr, opts, previous, timings, started)
}
