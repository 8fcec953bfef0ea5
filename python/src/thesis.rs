//! `ocp.thesis`: the examples of Zhao (2018) as the `thesis` app runs them, each returning the
//! dict of its `--json` output.

use std::cell::RefCell;

use pyo3::prelude::*;
use pyo3::types::PyModule;
use robotics::flexible::Payload;
use robotics::itee::{chapter6_reference, robust_settings, IteeSettings};
use serde::Serialize;
use thesis::ch6::{
    itee_options_tol, robust_options, run_itee_with, solve_itee_with, MethodRun, ITEE_NLP_TOL,
    ROBUST_KNOTS,
};
use thesis::sixaxis::run_sixaxis;
use thesis::table53::{table53_cell as cell, CellBudget};
use thesis::wafer::run_wafer;

use crate::{ocp_error, without_gil};

/// `value` as a Python object through its JSON (the same dict as the command's `--json`).
fn to_py(py: Python<'_>, value: Result<impl Serialize, String>) -> PyResult<PyObject> {
    let value = value.map_err(ocp_error)?;
    let text = serde_json::to_string(&value).map_err(|e| ocp_error(e.to_string()))?;
    Ok(py.import("json")?.call_method1("loads", (text,))?.unbind())
}

/// The wafer-handling robot of Section 5.4 (`thesis wafer`): test case 1 or 2 at `knots` CGL
/// points, every limit tightened by `margin`, verified between the knots unless
/// `refine=False`.
#[pyfunction]
#[pyo3(signature = (case=2, knots=20, margin=0.0, refine=true))]
fn wafer(py: Python<'_>, case: u8, knots: usize, margin: f64, refine: bool) -> PyResult<PyObject> {
    let r = without_gil(py, || {
        run_wafer(case, knots, margin, refine)
            .map(|run| run.result)
            .map_err(|e| e.to_string())
    });
    to_py(py, r)
}

/// The 6-axis industrial robot of Section 5.4 (`thesis sixaxis`): `knots` CGL points, jerk
/// weight `mu`, initialisation "naive" or "intuitive".
#[pyfunction]
#[pyo3(signature = (knots=12, mu=0.3, init="intuitive", refine=true))]
fn sixaxis(py: Python<'_>, knots: usize, mu: f64, init: &str, refine: bool) -> PyResult<PyObject> {
    let r = without_gil(py, || {
        run_sixaxis(knots, mu, init, refine).map_err(|e| e.to_string())
    });
    to_py(py, r)
}

/// The ITEE vibration suppression of Section 6.3 (`thesis itee`): the nominal problem at
/// `knots` points, the robust one at `robust_knots`, and their simulation beside the shapers.
#[pyfunction]
#[pyo3(signature = (knots=15, robust_knots=ROBUST_KNOTS, nlp_tol=ITEE_NLP_TOL))]
fn itee(py: Python<'_>, knots: usize, robust_knots: usize, nlp_tol: f64) -> PyResult<PyObject> {
    let r = without_gil(py, || {
        run_itee_with(knots, robust_knots, &itee_options_tol(nlp_tol))
            .map(|run| run.report)
            .map_err(|e| e.to_string())
    });
    to_py(py, r)
}

/// One cell of Table 5.3 (`thesis table53`): the 6-axis problem at `knots` points, jerk
/// weight `mu`, initialisation `init`, solved raw and then verified (a μ = 0 cell within the
/// budget of `mu0_rounds` rounds of `mu0_round_iter` iterations).
#[pyfunction]
#[pyo3(signature = (knots, mu, init, mu0_rounds=None, mu0_round_iter=None))]
fn table53_cell(
    py: Python<'_>,
    knots: usize,
    mu: f64,
    init: &str,
    mu0_rounds: Option<usize>,
    mu0_round_iter: Option<usize>,
) -> PyResult<PyObject> {
    let d = CellBudget::default();
    let budget = CellBudget {
        mu0_rounds: mu0_rounds.unwrap_or(d.mu0_rounds),
        mu0_round_iter: mu0_round_iter.unwrap_or(d.mu0_round_iter),
    };
    let c = without_gil(py, || cell(knots, mu, init, &budget));
    to_py(py, Ok(c))
}

thread_local! {
    /// Solved ITEE commands of this thread by (knots, robust), for repeated simulations.
    static ITEE_RUNS: RefCell<Vec<((usize, bool), MethodRun)>> = const { RefCell::new(Vec::new()) };
}

/// The ITEE-optimal (or robust ITEE) command at `knots` points, solved once per process thread.
fn itee_run(knots: usize, robust: bool) -> Result<MethodRun, String> {
    let key = (knots, robust);
    if let Some(r) = ITEE_RUNS.with(|c| {
        c.borrow()
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, r)| r.clone())
    }) {
        return Ok(r);
    }
    let err = |e: thesis::ThesisError| e.to_string();
    let (_, sc, reference) = chapter6_reference(0.01).map_err(|e| e.to_string())?;
    let tf = sc.duration();
    let (settings, opts, name) = if robust {
        (robust_settings(tf), robust_options(), "robust ITEE")
    } else {
        (
            IteeSettings::nominal(Payload::default(), tf),
            itee_options_tol(ITEE_NLP_TOL),
            "ITEE-optimal",
        )
    };
    let sol = solve_itee_with(&settings, &reference, knots, &opts).map_err(err)?;
    let run = MethodRun::of_solution(name, &sol).map_err(err)?;
    ITEE_RUNS.with(|c| c.borrow_mut().push((key, run.clone())));
    Ok(run)
}

/// Residual tip acceleration (m/s²) after the ITEE-optimal motion (`robust=True`: the robust
/// variant) when the payload's true frequency is `ratio` × the model's 2.55 Hz, one per ratio.
/// The command is solved once per worker process and reused (about 0.6 s at N+1 = 15); each
/// ratio then costs one simulation.
#[pyfunction]
#[pyo3(signature = (ratios, knots=None, robust=false))]
fn itee_residuals(
    py: Python<'_>,
    ratios: Vec<f64>,
    knots: Option<usize>,
    robust: bool,
) -> PyResult<Vec<f64>> {
    let knots = knots.unwrap_or(if robust { ROBUST_KNOTS } else { 15 });
    without_gil(py, || {
        let run = itee_run(knots, robust)?;
        let r = run.robustness(&ratios).map_err(|e| e.to_string())?;
        Ok(r.residual_tip_accel_mps2)
    })
    .map_err(ocp_error)
}

/// Registers the submodule `_ocp.thesis`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let t = PyModule::new(m.py(), "thesis")?;
    t.add_function(wrap_pyfunction!(wafer, &t)?)?;
    t.add_function(wrap_pyfunction!(sixaxis, &t)?)?;
    t.add_function(wrap_pyfunction!(itee, &t)?)?;
    t.add_function(wrap_pyfunction!(table53_cell, &t)?)?;
    t.add_function(wrap_pyfunction!(itee_residuals, &t)?)?;
    m.add_submodule(&t)
}
