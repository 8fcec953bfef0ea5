//! What to solve with: the transcription (method and knots) and the solver options, validated
//! before anything is built.

use std::borrow::Cow;

use ocp_ad::Expr;
use ocp_core::Model;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::TranscribeError;
use crate::grid::{Grid, Method};

/// A transcription: method and number of knots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Transcription {
    /// The method.
    pub method: Method,
    /// Pseudospectral: `N + 1` points; local methods: mesh points (segments + 1).
    pub knots: usize,
}

impl Transcription {
    /// Chebyshev–Gauss–Lobatto pseudospectral with `N + 1 = n_points`.
    pub fn chebyshev_lobatto(n_points: usize) -> Self {
        Transcription {
            method: Method::ChebyshevLobatto,
            knots: n_points,
        }
    }

    /// Trapezoidal collocation with `knots` mesh points.
    pub fn trapezoidal(knots: usize) -> Self {
        Transcription {
            method: Method::Trapezoidal,
            knots,
        }
    }

    /// Hermite–Simpson collocation with `knots` mesh points (`2 knots - 1` grid points).
    pub fn hermite_simpson(knots: usize) -> Self {
        Transcription {
            method: Method::HermiteSimpson,
            knots,
        }
    }

    /// The grid of this transcription (an error for too few knots).
    pub(crate) fn grid(&self) -> Result<Grid, TranscribeError> {
        Grid::new(self.method, self.knots).ok_or(TranscribeError::TooFewKnots {
            method: self.method.name(),
            min: 2,
            got: self.knots,
        })
    }

    /// The next, finer transcription of mesh refinement (at most `max_knots`): 1.5 times the
    /// points for pseudospectral, every segment halved for the local methods.
    pub(crate) fn refined(&self, max_knots: usize) -> Transcription {
        let knots = match self.method {
            Method::ChebyshevLobatto => (self.knots as f64 * 1.5).round() as usize,
            _ => 2 * self.knots - 1,
        };
        Transcription {
            method: self.method,
            knots: knots.min(max_knots),
        }
    }
}

/// Options of [`crate::solve()`].
#[derive(Debug, Clone)]
pub struct SolverOptions {
    /// Options of the NLP solver.
    pub nlp: ocp_nlp::Options,
    /// Check points imposed from the start on every path constraint, equally spaced.
    pub check_points: usize,
    /// Run the refinement loop (check points at the worst dense samples, then more knots).
    pub refine: bool,
    /// Tolerance of the dense verification (absolute, in the constraint's units).
    pub tolerance: f64,
    /// Accuracy asked of the trajectory: the re-simulation of the interpolated control must
    /// reproduce the states at every grid point within this, relative to `1 + |x|`, for the
    /// solution to count as verified; mesh refinement refines until its error estimate is
    /// below it.
    pub mesh_tolerance: f64,
    /// Tolerance of the dense verification for variable bounds, relative to the variable's
    /// scale (`Variable::scale`, e.g. the limit itself): a bound counts as met when its
    /// violation is at most `max(tolerance, bound_tolerance * scale)`. 0 (the default): the
    /// absolute `tolerance` alone. The reported violations are the raw ones either way.
    pub bound_tolerance: f64,
    /// Accepted dense violation of particular path constraints, instead of `tolerance`: each
    /// `(prefix, tol)` applies `tol` (absolute, in the constraint's units) to the path
    /// constraints whose name starts with `prefix` (the first match wins), e.g. 1 % of a limit
    /// for a constraint that is a scaled rate. Empty (the default): `tolerance` for all.
    pub path_tolerances: Vec<(String, f64)>,
    /// Barrier parameter at the start of the warm-started re-solves of the refinement loop
    /// (the previous iterate is nearly optimal: a large `mu` would only push it away).
    pub refine_mu_init: f64,
    /// NLP tolerance of the refinement rounds (0, the default: `nlp.tol`). A looser one
    /// spends no iterations on digits the next round's check points would move anyway: a
    /// round that passes the dense check at this tolerance is then polished by one more
    /// warm-started solve at `nlp.tol`, which is verified again (and refined further if it
    /// fails), so the returned optimum always meets `nlp.tol`.
    pub round_tol: f64,
    /// Most refinement rounds (solves after the first).
    pub max_rounds: usize,
    /// Most check points added per violated constraint per round (one per grid interval: the
    /// worst local maximum of the violation in it).
    pub points_per_round: usize,
    /// Once a variable bound is violated beyond its accepted level, check points go also to
    /// its lesser local maxima whose violation exceeds this fraction of that level. A bound's
    /// check row is linear (cheap), and a control at its bound overshoots between the knots in
    /// every interval of the arc: imposing the lesser peaks at once saves the rounds that
    /// would find them one by one. 1 (the default): only the peaks above the accepted level.
    /// Measured with 0.25: wafer robot case 2 50 -> 38 iterations (5 -> 4 solves), case 1
    /// 41 -> 40; `triple_integrator_jerk.toml` refined 45 -> 37 (52 with `round_tol` 1e-4 as
    /// well: which of the two helps depends on the problem).
    pub bound_peak_fraction: f64,
    /// Refine the mesh instead of adding check points when `refine` is set: hp refinement
    /// (Legendre–Gauss–Radau intervals of their own degrees, see [`crate::Grid::mesh`]) from
    /// the transcription's grid until the solution is verified at `mesh_tolerance`.
    pub adaptive_mesh: bool,
    /// Most meshes refined after the first with `adaptive_mesh` (the mesh budget): when it is
    /// spent the last solution is returned, unverified, and its reason says so.
    pub max_meshes: usize,
    /// Raise the number of knots when check points stop helping.
    pub mesh_refinement: bool,
    /// Upper limit of knots for mesh refinement.
    pub max_knots: usize,
    /// Dense samples per grid point in the verification (at least 1).
    pub dense_factor: usize,
    /// How the running cost `int L dt` is discretised.
    pub running_cost: RunningCost,
    /// Most memory, in bytes, a transcription may need: its estimate (from the model's sizes,
    /// the knots and the check points, before anything is allocated) above this is refused
    /// with [`TranscribeError::TooLarge`]. Default: half the machine's memory (`MemTotal` of
    /// `/proc/meminfo`), else 4 GiB.
    pub max_memory: u64,
}

/// Discretisation of the running (Lagrange) cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunningCost {
    /// The method's quadrature, e.g. Clenshaw–Curtis (5.22) for pseudospectral (the default).
    #[default]
    Quadrature,
    /// An extra state `c' = L`, `c(t0) = 0`, with `c(tf)` added to the Mayer cost. With
    /// pseudospectral collocation this keeps spectral accuracy where Clenshaw–Curtis (exact to
    /// degree N only) limits it; the state appears in the solution as `running_cost`.
    State,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            nlp: ocp_nlp::Options::default(),
            check_points: 0,
            refine: false,
            tolerance: 1e-6,
            mesh_tolerance: 1e-6,
            bound_tolerance: 0.0,
            path_tolerances: Vec::new(),
            refine_mu_init: 1e-5,
            round_tol: 0.0,
            max_rounds: 8,
            points_per_round: 64,
            bound_peak_fraction: 1.0,
            adaptive_mesh: false,
            max_meshes: 12,
            mesh_refinement: true,
            max_knots: 200,
            dense_factor: 20,
            running_cost: RunningCost::Quadrature,
            max_memory: crate::memory::default_max_memory(),
        }
    }
}

/// An invalid field of [`SolverOptions`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OptionsError {
    /// A tolerance or barrier parameter that must be a positive number.
    #[error("`{option}` must be positive and finite, got {value}")]
    NotPositive {
        /// The field of [`SolverOptions`].
        option: &'static str,
        /// The value given.
        value: f64,
    },
    /// A value outside its range.
    #[error("`{option}` must be in {range}, got {value}")]
    OutOfRange {
        /// The field of [`SolverOptions`].
        option: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range, e.g. `[0, 1]`.
        range: &'static str,
    },
    /// The tolerance of an entry of [`SolverOptions::path_tolerances`].
    #[error("`path_tolerances`: the tolerance of the prefix `{prefix}` must be positive and finite, got {value}")]
    PathTolerance {
        /// The entry's prefix.
        prefix: String,
        /// Its tolerance.
        value: f64,
    },
    /// A memory size that is not a positive number of bytes with an optional suffix.
    #[error("`max_memory`: `{value}` is no size: give bytes, or a number with K, M, G or T (e.g. `2G`, `500M`)")]
    Size {
        /// The text given.
        value: String,
    },
    /// An invalid option of the NLP solver (`SolverOptions::nlp`).
    #[error("`nlp`: {0}")]
    Nlp(#[from] ocp_nlp::NlpError),
}

impl OptionsError {
    /// The field of [`SolverOptions`] that is invalid (for a command line to name its flag).
    pub fn option(&self) -> &'static str {
        match self {
            OptionsError::NotPositive { option, .. } | OptionsError::OutOfRange { option, .. } => {
                option
            }
            OptionsError::PathTolerance { .. } => "path_tolerances",
            OptionsError::Size { .. } => "max_memory",
            OptionsError::Nlp(_) => "nlp",
        }
    }
}

impl SolverOptions {
    /// Checks every field ([`crate::solve()`] calls it before building anything).
    pub fn validate(&self) -> Result<(), OptionsError> {
        let positive = |option: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(OptionsError::NotPositive { option, value })
            }
        };
        let within = |option: &'static str, value: f64, ok: bool, range: &'static str| {
            if ok {
                Ok(())
            } else {
                Err(OptionsError::OutOfRange {
                    option,
                    value,
                    range,
                })
            }
        };
        positive("tolerance", self.tolerance)?;
        positive("mesh_tolerance", self.mesh_tolerance)?;
        positive("refine_mu_init", self.refine_mu_init)?;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        within(
            "bound_tolerance",
            self.bound_tolerance,
            non_negative(self.bound_tolerance),
            "[0, inf)",
        )?;
        within(
            "round_tol",
            self.round_tol,
            non_negative(self.round_tol),
            "[0, inf) (0: the NLP tolerance)",
        )?;
        within(
            "bound_peak_fraction",
            self.bound_peak_fraction,
            (0.0..=1.0).contains(&self.bound_peak_fraction),
            "[0, 1]",
        )?;
        within(
            "dense_factor",
            self.dense_factor as f64,
            self.dense_factor >= 1,
            "1, 2, ...",
        )?;
        within(
            "max_memory",
            self.max_memory as f64,
            self.max_memory > 0,
            "1, 2, ... bytes",
        )?;
        for (prefix, value) in &self.path_tolerances {
            if !(value.is_finite() && *value > 0.0) {
                return Err(OptionsError::PathTolerance {
                    prefix: prefix.clone(),
                    value: *value,
                });
            }
        }
        self.nlp.validate()?;
        Ok(())
    }

    /// Whether the refinement rounds are solved at the looser `round_tol` (then polished).
    pub(crate) fn loose_rounds(&self) -> bool {
        self.refine && self.round_tol > self.nlp.tol
    }

    /// The model as the transcription sees it: the running cost moved into a state if asked.
    pub(crate) fn costed<'a>(&self, model: &'a Model) -> Cow<'a, Model> {
        match self.running_cost {
            RunningCost::Quadrature => Cow::Borrowed(model),
            RunningCost::State => Cow::Owned(running_cost_as_state(model)),
        }
    }
}

/// The model with its running cost moved into an extra state (see [`RunningCost::State`]).
fn running_cost_as_state(model: &Model) -> Model {
    if model.lagrange.as_constant() == Some(0.0) {
        return model.clone();
    }
    let mut m = model.clone();
    let mut name = "running_cost".to_string();
    while m.variable(&name).is_some() {
        name.push('_');
    }
    let ns = m.states.len();
    m.states.push(ocp_core::Variable {
        name: name.clone(),
        symbol: Expr::symbol(&name),
        kind: ocp_core::Kind::State,
        bounds: ocp_core::Bounds::FREE,
        initial: ocp_core::Bounds::fixed(0.0),
        final_: ocp_core::Bounds::FREE,
        scale: 1.0,
        guess: None,
    });
    m.dynamics.push(m.lagrange.clone());
    for e in &mut m.endpoints {
        if e.grid_index >= ns {
            e.grid_index += 1;
        }
    }
    let end = Expr::symbol(&format!("final({name})"));
    m.endpoints.push(ocp_core::model::Endpoint {
        symbol: end.clone(),
        grid_index: ns,
        at_final: true,
    });
    m.mayer = &m.mayer + &end;
    m.lagrange = Expr::constant(0.0);
    m
}
