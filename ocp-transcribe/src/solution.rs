//! The solution of a transcribed problem: knot values, interpolation, multipliers, statistics,
//! verification; serialisable and usable as a warm start.

use serde::{Deserialize, Serialize};

use ocp_nlp::{Statistics, Status};

use crate::grid::{Grid, Method};
use crate::nlp::{CheckPoint, RowKind};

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
    /// Per path constraint (whole interval): multipliers at the grid points.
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
    /// NLP data for warm starts.
    pub nlp: NlpData,
}

impl OcpSolution {
    /// The grid the solution lives on.
    pub fn grid(&self) -> Grid {
        match self.method {
            Method::ChebyshevLobatto => Grid::new(self.method, self.s.len())
                .unwrap_or_else(|| Grid::trapezoidal(self.mesh.clone())),
            Method::Trapezoidal => Grid::trapezoidal(self.mesh.clone()),
            Method::HermiteSimpson => Grid::hermite_simpson(self.mesh.clone()),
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
    pub fn normalised(&self, t: f64) -> f64 {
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
        let n = n.max(2);
        let times: Vec<f64> = (0..n)
            .map(|k| self.t0 + (self.tf - self.t0) * k as f64 / (n - 1) as f64)
            .collect();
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
    pub fn from_json(text: &str) -> Result<OcpSolution, String> {
        let sol: OcpSolution = serde_json::from_str(text).map_err(|e| e.to_string())?;
        sol.check()?;
        Ok(sol)
    }

    /// Consistency of grid, mesh and trajectory lengths.
    pub fn check(&self) -> Result<(), String> {
        let n = self.s.len();
        if n < 2 || self.times.len() != n {
            return Err(format!(
                "a solution needs at least 2 grid points and their times, got {n}"
            ));
        }
        let mesh_ok = match self.method {
            Method::ChebyshevLobatto => true,
            Method::Trapezoidal => self.mesh.len() == n,
            Method::HermiteSimpson => self.mesh.len() >= 2 && 2 * self.mesh.len() - 1 == n,
        };
        if !mesh_ok {
            return Err(format!(
                "mesh of {} points does not fit {n} grid points",
                self.mesh.len()
            ));
        }
        for t in self
            .states
            .iter()
            .chain(&self.controls)
            .chain(&self.derivatives)
        {
            if t.values.len() != n || !(t.rates.is_empty() || t.rates.len() == n) {
                return Err(format!(
                    "trajectory {} has {} values for {n} grid points",
                    t.name,
                    t.values.len()
                ));
            }
        }
        if !(self.t0.is_finite() && self.tf.is_finite() && self.tf > self.t0) {
            return Err(format!("invalid time interval [{}, {}]", self.t0, self.tf));
        }
        Ok(())
    }
}

/// Dormand–Prince RK5(4) with adaptive steps: integrates `x' = f(t, x)` from `t0` to `t1`.
/// Returns the state at `t1` and the number of accepted steps, or `None` if the step size
/// underflows or `f` returns non-finite values.
pub fn rk45(
    mut f: impl FnMut(f64, &[f64], &mut [f64]),
    t0: f64,
    t1: f64,
    x0: &[f64],
    rtol: f64,
    atol: f64,
) -> Option<(Vec<f64>, usize)> {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ];
    const B: [f64; 7] = [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ];
    const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    let n = x0.len();
    let mut x = x0.to_vec();
    let mut t = t0;
    let span = t1 - t0;
    if span <= 0.0 {
        return Some((x, 0));
    }
    let mut h = span / 100.0;
    let mut k = vec![vec![0.0; n]; 7];
    let mut y = vec![0.0; n];
    let mut steps = 0;
    f(t, &x, &mut k[0]);
    while t < t1 {
        if t + h > t1 {
            h = t1 - t;
        }
        for s in 1..7 {
            for i in 0..n {
                y[i] = x[i] + h * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            f(t + C[s] * h, &y, &mut k[s]);
        }
        // y holds the 5th-order solution (FSAL: stage 7 evaluated at it).
        let mut err = 0.0f64;
        for i in 0..n {
            let e = h * (0..7).map(|j| E[j] * k[j][i]).sum::<f64>();
            let sc = atol + rtol * x[i].abs().max(y[i].abs());
            err = err.max((e / sc).abs());
        }
        if !err.is_finite() || y.iter().any(|v| !v.is_finite()) {
            h *= 0.25;
            if h < 1e-14 * span {
                return None;
            }
            continue;
        }
        if err <= 1.0 {
            t += h;
            for i in 0..n {
                x[i] += h * (0..7).map(|j| B[j] * k[j][i]).sum::<f64>();
            }
            let last = k[6].clone();
            k[0] = last;
            steps += 1;
        }
        let factor = if err == 0.0 {
            5.0
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        h *= factor;
        if h < 1e-14 * span {
            return None;
        }
        if steps > 1_000_000 {
            return None;
        }
    }
    Some((x, steps))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk45_integrates_an_oscillator_accurately() {
        let (x, steps) = rk45(
            |_, x, dx| {
                dx[0] = x[1];
                dx[1] = -x[0];
            },
            0.0,
            10.0,
            &[1.0, 0.0],
            1e-10,
            1e-12,
        )
        .unwrap();
        assert!((x[0] - 10f64.cos()).abs() < 1e-8, "{x:?}");
        assert!((x[1] + 10f64.sin()).abs() < 1e-8);
        assert!(steps < 2000);
    }
}
