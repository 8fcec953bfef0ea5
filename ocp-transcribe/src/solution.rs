//! The solution of a transcribed problem: knot values, interpolation, multipliers, statistics,
//! verification; serialisable and usable as a warm start.

use ocp_ad::{Expr, Function};
use ocp_core::Model;
use ocp_nlp::{Statistics, Status};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::TranscribeError;
use crate::grid::{Grid, Method};
use crate::nlp::{point_symbols, CheckPoint, RowKind};
use crate::sample::{uniform_times, PointInputs};

/// Values of one variable at the grid points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Variable name.
    pub name: String,
    /// Values at the grid points.
    pub values: Vec<f64>,
    /// Time derivatives at the grid points (states: the dynamics; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rates: Vec<f64>,
}

/// Multipliers of the constraints (Ipopt's sign convention, Lagrangian `f + lambda' g`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Multipliers {
    /// Per state: multipliers of its dynamics defect rows (costate estimates up to quadrature
    /// weights).
    pub defects: Vec<Vec<f64>>,
    /// Per path constraint: multipliers at the grid points (whole interval), at its one point
    /// otherwise.
    pub path: Vec<Vec<f64>>,
    /// Boundary constraints.
    pub boundary: Vec<f64>,
}

/// Time split of a solve, seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Model validation, grids, index maps, sparsity patterns.
    pub build_s: f64,
    /// Compiling knot functions and their symbolic derivatives.
    pub derivatives_s: f64,
    /// The NLP solver(s).
    pub solve_s: f64,
    /// Everything, verification and refinement included.
    pub total_s: f64,
}

/// The largest violation of one constraint on the dense samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// Constraint or variable name.
    pub name: String,
    /// Largest violation (0 if satisfied).
    pub violation: f64,
    /// Time of the largest violation.
    pub t: f64,
}

/// Verification of a solution between the knots.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Verification {
    /// Largest violation at the knots (path and boundary constraints, bounds).
    pub max_violation_knots: f64,
    /// Largest violation on the dense samples (path constraints and bounds through the
    /// interpolant).
    pub max_violation_dense: f64,
    /// Number of dense samples.
    pub samples: usize,
    /// Per constraint and bounded variable, the worst dense sample.
    pub worst: Vec<Worst>,
    /// Max-norm state defect at tf of an adaptive RK45 re-simulation under the interpolated
    /// control.
    pub defect_resimulated: f64,
    /// Per state, `x_sim(tf) - x(tf)`.
    pub defect_per_state: Vec<f64>,
    /// Largest relative state defect of the re-simulation at the grid points (every mesh
    /// point among them): `max |x_sim(t_j) - x_j| / (1 + |x_j|)` over states and points, where
    /// `x_sim` integrates the dynamics adaptively (RK45, tolerance 1e-3 of
    /// [`crate::SolverOptions::mesh_tolerance`], at most 1e-10) from the initial state under
    /// the interpolated controls.
    #[serde(default)]
    pub max_defect_resimulated: f64,
    /// Largest violation of the final conditions (the states' final bounds) by the
    /// re-simulated final state, relative to `1 + |x|`.
    #[serde(default)]
    pub final_violation_resimulated: f64,
    /// True only when the NLP solved, the re-simulation reproduces the states at every
    /// grid point within `mesh_tolerance` (relative to `1 + |x|`) and meets the final
    /// conditions as closely, and the bounds and path constraints hold on the dense samples
    /// within their accepted levels (`tolerance`, in each constraint's own units).
    #[serde(default)]
    pub verified: bool,
    /// Why the solution is not verified (empty when it is).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub reason: String,
}

/// One round of the refinement loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Round {
    /// Knots used.
    pub knots: usize,
    /// Check points used.
    pub check_points: usize,
    /// Solver status.
    pub status: Status,
    /// Iterations.
    pub iterations: usize,
    /// Objective.
    pub objective: f64,
    /// Verified dense violation after the round.
    pub max_violation_dense: f64,
}

/// One interval of the mesh, in time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeshInterval {
    /// Start.
    pub t0: f64,
    /// End.
    pub t1: f64,
    /// Degree of the state polynomial on it.
    pub degree: usize,
}

/// One mesh of the refinement: its size, error estimate and solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshRound {
    /// Mesh intervals.
    pub intervals: usize,
    /// Grid points (collocation points and the final point).
    pub points: usize,
    /// Largest relative re-simulation defect at the grid points (the error estimate).
    pub max_error: f64,
    /// Objective.
    pub objective: f64,
    /// NLP iterations on this mesh.
    pub iterations: usize,
    /// NLP solve time on this mesh, seconds.
    pub solve_time_s: f64,
}

/// Raw NLP data of the solution, for warm starts.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NlpData {
    /// Variables (NLP units).
    pub x: Vec<f64>,
    /// Constraint multipliers.
    pub lambda: Vec<f64>,
    /// Lower bound multipliers.
    pub z_l: Vec<f64>,
    /// Upper bound multipliers.
    pub z_u: Vec<f64>,
    /// Number of variables.
    pub n: usize,
    /// Number of constraints.
    pub m: usize,
    /// Nonzeros of the constraint Jacobian.
    pub nnz_jacobian: usize,
    /// Nonzeros of the Hessian's lower triangle.
    pub nnz_hessian: usize,
    /// What each constraint row is (to carry multipliers over when rows are added).
    pub rows: Vec<RowKind>,
    /// Constraint values at the solution.
    pub g: Vec<f64>,
}

/// The solution of an optimal control problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OcpSolution {
    /// Problem name.
    pub problem: String,
    /// How the (last) NLP solve ended.
    pub status: Status,
    /// The objective.
    pub objective: f64,
    /// The transcription.
    pub method: Method,
    /// Mesh (segment ends) in normalised time; the grid points for pseudospectral.
    pub mesh: Vec<f64>,
    /// The degree of each mesh interval (the mesh method; empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mesh_degrees: Vec<usize>,
    /// Grid points in normalised time `s in [0, 1]`.
    pub s: Vec<f64>,
    /// Initial time.
    pub t0: f64,
    /// Final time.
    pub tf: f64,
    /// Times of the grid points.
    pub times: Vec<f64>,
    /// States at the grid points (with their rates).
    pub states: Vec<Trajectory>,
    /// Controls at the grid points.
    pub controls: Vec<Trajectory>,
    /// Derivative variables (`der(...)`) at the grid points.
    pub derivatives: Vec<Trajectory>,
    /// Static parameters.
    pub parameters: Vec<(String, f64)>,
    /// Constraint multipliers.
    pub multipliers: Multipliers,
    /// Check points imposed in the last solve.
    pub check_points: Vec<CheckPoint>,
    /// Solver statistics of the last solve (iterations summed over rounds in `iterations`).
    pub stats: Statistics,
    /// Iterations over all rounds.
    pub iterations: usize,
    /// Time split.
    pub timings: Timings,
    /// Verification of the final solution.
    pub verification: Verification,
    /// The refinement rounds (one entry per solve).
    pub rounds: Vec<Round>,
    /// Per mesh solved, its size, error estimate and solve (one entry without mesh
    /// refinement).
    #[serde(default)]
    pub mesh_history: Vec<MeshRound>,
    /// NLP data for warm starts.
    pub nlp: NlpData,
}

impl OcpSolution {
    /// The mesh intervals in time with the degree of their state polynomials: one interval
    /// of degree N for Chebyshev–Lobatto, a segment each (degree 2 for trapezoidal, 3 for
    /// Hermite–Simpson) for the local methods.
    pub fn mesh_intervals(&self) -> Vec<MeshInterval> {
        let t = |s: f64| self.t0 + (self.tf - self.t0) * s;
        match self.method {
            Method::ChebyshevLobatto => vec![MeshInterval {
                t0: self.t0,
                t1: self.tf,
                degree: self.s.len().saturating_sub(1),
            }],
            Method::Mesh => self
                .mesh
                .windows(2)
                .zip(&self.mesh_degrees)
                .map(|(w, &degree)| MeshInterval {
                    t0: t(w[0]),
                    t1: t(w[1]),
                    degree,
                })
                .collect(),
            Method::Trapezoidal | Method::HermiteSimpson => self
                .mesh
                .windows(2)
                .map(|w| MeshInterval {
                    t0: t(w[0]),
                    t1: t(w[1]),
                    degree: if self.method == Method::Trapezoidal {
                        2
                    } else {
                        3
                    },
                })
                .collect(),
        }
    }

    /// The grid the solution lives on.
    pub fn grid(&self) -> Grid {
        match self.method {
            Method::ChebyshevLobatto => Grid::new(self.method, self.s.len())
                .unwrap_or_else(|| Grid::trapezoidal(self.mesh.clone())),
            Method::Trapezoidal => Grid::trapezoidal(self.mesh.clone()),
            Method::HermiteSimpson => Grid::hermite_simpson(self.mesh.clone()),
            Method::Mesh => Grid::mesh(&self.mesh, &self.mesh_degrees)
                .unwrap_or_else(|| Grid::trapezoidal(self.s.clone())),
        }
    }

    fn find(&self, name: &str) -> Option<(&Trajectory, bool)> {
        self.states
            .iter()
            .map(|t| (t, true))
            .chain(self.controls.iter().map(|t| (t, false)))
            .chain(self.derivatives.iter().map(|t| (t, false)))
            .find(|(t, _)| t.name == name)
    }

    /// Normalised time of `t`.
    fn normalised(&self, t: f64) -> f64 {
        (t - self.t0) / (self.tf - self.t0)
    }

    /// The interpolated value of a state, control or derivative at time `t` (barycentric for
    /// pseudospectral; the method's own interpolants for local collocation).
    pub fn value(&self, name: &str, t: f64) -> Option<f64> {
        if self.method == Method::ChebyshevLobatto && self.s.len() >= 2 {
            // The barycentric interpolant needs only the points and the closed-form weights
            // (5.21), invariant under the affine map zeta -> s: no grid is built per call.
            let (traj, _) = self.find(name)?;
            let s = self.normalised(t).clamp(0.0, 1.0);
            return Some(barycentric_cgl(&self.s, &traj.values, s));
        }
        let grid = self.grid();
        self.value_on(&grid, name, t)
    }

    /// [`OcpSolution::value`] with a grid built once by the caller.
    pub fn value_on(&self, grid: &Grid, name: &str, t: f64) -> Option<f64> {
        let (traj, is_state) = self.find(name)?;
        let s = self.normalised(t);
        if grid.method == Method::ChebyshevLobatto {
            // Pseudospectral states are the polynomial interpolant too (rates not needed).
            return Some(grid.interpolate_state(&traj.values, &traj.values, s));
        }
        if grid.method == Method::Mesh {
            // States: the interval's polynomial; controls: through its collocation points.
            return Some(if is_state {
                grid.interpolate_state(&traj.values, &traj.values, s)
            } else {
                grid.interpolate(&traj.values, s)
            });
        }
        Some(if is_state && traj.rates.len() == traj.values.len() {
            let g: Vec<f64> = traj.rates.iter().map(|r| r * (self.tf - self.t0)).collect();
            grid.interpolate_state(&traj.values, &g, s)
        } else {
            grid.interpolate(&traj.values, s)
        })
    }

    /// Samples `name` at `n` equally spaced times: `(times, values)`.
    pub fn sample(&self, name: &str, n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
        let grid = self.grid();
        let times = uniform_times(self.t0, self.tf, n.max(2));
        let values = times
            .iter()
            .map(|&t| self.value_on(&grid, name, t))
            .collect::<Option<Vec<f64>>>()?;
        Some((times, values))
    }

    /// JSON text.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }

    /// Reads a solution written by [`OcpSolution::to_json`] and checks that its grid and
    /// trajectories are consistent (so that interpolating it cannot fail).
    pub fn from_json(text: &str) -> Result<OcpSolution, SolutionError> {
        let sol: OcpSolution = serde_json::from_str(text)?;
        sol.check()?;
        Ok(sol)
    }

    /// Consistency of grid, mesh and trajectory lengths and of the time interval.
    pub fn check(&self) -> Result<(), SolutionError> {
        let n = self.s.len();
        if n < 2 || self.times.len() != n {
            return Err(SolutionError::TooFewPoints {
                points: n,
                times: self.times.len(),
            });
        }
        let mesh_ok = match self.method {
            Method::ChebyshevLobatto => true,
            Method::Trapezoidal => self.mesh.len() == n,
            Method::HermiteSimpson => self.mesh.len() >= 2 && 2 * self.mesh.len() - 1 == n,
            Method::Mesh => {
                self.mesh.len() == self.mesh_degrees.len() + 1
                    && self.mesh_degrees.iter().sum::<usize>() + 1 == n
                    && Grid::mesh(&self.mesh, &self.mesh_degrees).is_some()
            }
        };
        if !mesh_ok {
            return Err(SolutionError::MeshMismatch {
                method: self.method,
                mesh: self.mesh.len(),
                points: n,
            });
        }
        for t in self
            .states
            .iter()
            .chain(&self.controls)
            .chain(&self.derivatives)
        {
            if t.values.len() != n || !(t.rates.is_empty() || t.rates.len() == n) {
                return Err(SolutionError::TrajectoryLength {
                    name: t.name.clone(),
                    values: t.values.len(),
                    rates: t.rates.len(),
                    points: n,
                });
            }
        }
        if !(self.t0.is_finite() && self.tf.is_finite() && self.tf > self.t0) {
            return Err(SolutionError::TimeInterval {
                t0: self.t0,
                tf: self.tf,
            });
        }
        Ok(())
    }

    /// Values of a state, control or derivative at the knots.
    pub fn values(&self, name: &str) -> Option<&[f64]> {
        self.find(name).map(|(t, _)| t.values.as_slice())
    }

    /// Evaluates path expressions of `model` (e.g. torques, sphere distances) along the solution
    /// at the given times, through the interpolants: `out[k][i]` is `exprs[i]` at `times[k]`.
    pub fn evaluate(
        &self,
        model: &Model,
        exprs: &[Expr],
        times: &[f64],
    ) -> Result<Vec<Vec<f64>>, TranscribeError> {
        let f = Function::new("evaluate", &point_symbols(model), exprs)?;
        let grid = self.grid();
        let inputs = PointInputs::new(model, self, &grid);
        times
            .iter()
            .map(|&t| Ok(f.eval(&inputs.at(t, None))?))
            .collect()
    }
}

/// Why a solution cannot be read or used (e.g. as a warm start).
#[derive(Debug, Error)]
pub enum SolutionError {
    /// The text is not a solution's JSON.
    #[error("reading the solution JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// Fewer than two grid points, or not one time per point.
    #[error("a solution needs at least 2 grid points and one time per point, got {points} points and {times} times")]
    TooFewPoints {
        /// Grid points.
        points: usize,
        /// Times.
        times: usize,
    },
    /// A mesh that does not fit the grid points of the method.
    #[error("mesh of {mesh} points does not fit {points} grid points of {method:?}")]
    MeshMismatch {
        /// The method.
        method: Method,
        /// Mesh points.
        mesh: usize,
        /// Grid points.
        points: usize,
    },
    /// A trajectory with another number of values (or rates) than grid points.
    #[error("trajectory {name} has {values} values and {rates} rates for {points} grid points (rates: none or one per point)")]
    TrajectoryLength {
        /// Variable name.
        name: String,
        /// Its values.
        values: usize,
        /// Its rates.
        rates: usize,
        /// Grid points.
        points: usize,
    },
    /// Not a finite interval with `t0 < tf`.
    #[error("invalid time interval [{t0}, {tf}]: a solution needs finite t0 < tf")]
    TimeInterval {
        /// Initial time.
        t0: f64,
        /// Final time.
        tf: f64,
    },
}

/// The barycentric interpolant through the Chebyshev–Lobatto points `s` (ascending, on
/// `[0, 1]`) of `values` at `x`, with the weights `(-1)^j`, halved at the ends (5.21).
fn barycentric_cgl(s: &[f64], values: &[f64], x: f64) -> f64 {
    let n = s.len().min(values.len());
    let (mut num, mut den) = (0.0, 0.0);
    for j in 0..n {
        if x == s[j] {
            return values[j];
        }
        let mut w = if j % 2 == 0 { 1.0 } else { -1.0 };
        if j == 0 || j + 1 == n {
            w *= 0.5;
        }
        let c = w / (x - s[j]);
        num += c * values[j];
        den += c;
    }
    num / den
}
