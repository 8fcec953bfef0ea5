//! `ocp.Solution`: an `OcpSolution` with numpy arrays out.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use ocp_transcribe::OcpSolution;
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::ocp_error;

/// The solution of an optimal control problem: status, optimum, trajectories on the knots
/// (numpy arrays), interpolation between them, the verification and the time split.
#[pyclass(name = "Solution", module = "ocp", frozen)]
pub struct PySolution {
    /// The solution.
    pub sol: OcpSolution,
    /// Whether it solved and its verification between the knots met the tolerances.
    pub verified: bool,
}

impl PySolution {
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        states: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let list = if states {
            &self.sol.states
        } else {
            &self.sol.controls
        };
        match list.iter().find(|t| t.name == name) {
            Some(t) => Ok(t.values.clone().into_pyarray(py)),
            None => Err(PyKeyError::new_err(format!(
                "no {} named {name:?}; the {}: {}",
                if states { "state" } else { "control" },
                if states { "states are" } else { "controls are" },
                list.iter()
                    .map(|t| t.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    }

    fn names(&self) -> Vec<&str> {
        self.sol
            .states
            .iter()
            .chain(&self.sol.controls)
            .chain(&self.sol.derivatives)
            .map(|t| t.name.as_str())
            .collect()
    }
}

#[pymethods]
impl PySolution {
    /// How the solve ended: "solved", "acceptable", "infeasible", "max_iterations",
    /// "max_time", "diverging", "evaluation_error", "user_stop" or "failed".
    #[getter]
    fn status(&self) -> &'static str {
        self.sol.status.name()
    }

    /// True when the solve succeeded and the dense verification between the knots met the
    /// tolerances.
    #[getter]
    fn verified(&self) -> bool {
        self.verified
    }

    /// The optimal cost.
    #[getter]
    fn objective(&self) -> f64 {
        self.sol.objective
    }

    /// The initial time.
    #[getter]
    fn t0(&self) -> f64 {
        self.sol.t0
    }

    /// The final time.
    #[getter]
    fn tf(&self) -> f64 {
        self.sol.tf
    }

    /// NLP iterations over all refinement rounds.
    #[getter]
    fn iterations(&self) -> usize {
        self.sol.iterations
    }

    /// The problem's name.
    #[getter]
    fn problem(&self) -> &str {
        &self.sol.problem
    }

    /// Times of the knots (grid points) of the final mesh, shape (knots,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sol.times.clone().into_pyarray(py)
    }

    /// Names of the states.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.sol.states.iter().map(|t| t.name.clone()).collect()
    }

    /// Names of the controls.
    #[getter]
    fn control_names(&self) -> Vec<String> {
        self.sol.controls.iter().map(|t| t.name.clone()).collect()
    }

    /// The optimised parameters by name (the fixed ones are `Prepared.parameters`).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.sol.parameters {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The values of state `name` on `t`, shape (knots,).
    fn state<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.trajectory(py, name, true)
    }

    /// The values of control `name` on `t`, shape (knots,).
    fn control<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.trajectory(py, name, false)
    }

    /// A state, control or derivative interpolated at `times` (a number gives a float, an
    /// array an array of the same length), with the transcription's own interpolant.
    fn value(&self, py: Python<'_>, name: &str, times: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        if !self.names().contains(&name) {
            return Err(PyKeyError::new_err(format!(
                "no variable named {name:?}; the solution has: {}",
                self.names().join(", ")
            )));
        }
        let at = |t: f64| self.sol.value(name, t).unwrap_or(f64::NAN);
        if let Ok(t) = times.extract::<f64>() {
            return Ok(at(t).into_pyobject(py)?.into_any().unbind());
        }
        let ts: Vec<f64> = match times.extract::<PyReadonlyArray1<f64>>() {
            Ok(a) => a
                .as_slice()
                .map(<[f64]>::to_vec)
                .unwrap_or_else(|_| a.as_array().to_vec()),
            Err(_) => times.extract::<Vec<f64>>().map_err(|_| {
                PyTypeError::new_err("times must be a number, a 1-d array or a list of numbers")
            })?,
        };
        let v: Vec<f64> = ts.iter().map(|&t| at(t)).collect();
        Ok(v.into_pyarray(py).into_any().unbind())
    }

    /// The time split in seconds: build_s, derivatives_s, solve_s, total_s.
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.sol.timings;
        let d = PyDict::new(py);
        d.set_item("build_s", t.build_s)?;
        d.set_item("derivatives_s", t.derivatives_s)?;
        d.set_item("solve_s", t.solve_s)?;
        d.set_item("total_s", t.total_s)?;
        Ok(d)
    }

    /// The verification between the knots: max_violation_knots, max_violation_dense,
    /// samples, defect_resimulated and the worst sample per constraint.
    #[getter]
    fn verification<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let v = &self.sol.verification;
        let d = PyDict::new(py);
        d.set_item("max_violation_knots", v.max_violation_knots)?;
        d.set_item("max_violation_dense", v.max_violation_dense)?;
        d.set_item("samples", v.samples)?;
        d.set_item("defect_resimulated", v.defect_resimulated)?;
        let worst = PyDict::new(py);
        for w in &v.worst {
            worst.set_item(&w.name, (w.violation, w.t))?;
        }
        d.set_item("worst", worst)?;
        Ok(d)
    }

    /// Check points imposed in the last solve.
    #[getter]
    fn check_points(&self) -> usize {
        self.sol.check_points.len()
    }

    /// The solution as JSON (the format of `ocp solve --json`).
    fn to_json(&self) -> PyResult<String> {
        self.sol.to_json().map_err(|e| ocp_error(e.to_string()))
    }

    /// Pickling (for sweeps across processes): through the JSON text.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let module = py.import("ocp._ocp")?;
        let f = module.getattr("_solution_from_json")?;
        let args = (self.to_json()?, self.verified).into_pyobject(py)?;
        PyTuple::new(py, [f.into_any(), args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Solution(problem={:?}, status={:?}, verified={}, objective={:.6}, tf={:.6}, knots={}, iterations={})",
            self.sol.problem,
            self.sol.status.name(),
            if self.verified { "True" } else { "False" },
            self.sol.objective,
            self.sol.tf,
            self.sol.times.len(),
            self.sol.iterations
        )
    }
}

/// A `Solution` from its JSON text (unpickling).
#[pyfunction]
pub fn _solution_from_json(json: &str, verified: bool) -> PyResult<PySolution> {
    let sol = OcpSolution::from_json(json).map_err(|e| ocp_error(e.to_string()))?;
    Ok(PySolution { sol, verified })
}
