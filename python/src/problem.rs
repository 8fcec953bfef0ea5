//! `ocp.Problem` (the builder of ocp-core's `Ocp`), `ocp.Prepared` (a compiled problem for
//! re-solves) and `ocp.load` (TOML problem files).

use std::path::PathBuf;

use ocp_ad::Expr;
use ocp_core::{file::SolveHints, Bounds, Guess, Model, Ocp};
use ocp_transcribe::{PreparedSolve, Solve, SolverOptions, Transcription};
use pyo3::exceptions::{PyKeyError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::expr::{expr_arg, type_name, PyExpr};
use crate::options::{solver_options, transcription, Acceptance};
use crate::solution::PySolution;
use crate::{ocp_error, without_gil};

/// Default knots when neither the call nor a problem file's `[solve]` table gives them.
const DEFAULT_KNOTS: usize = 20;

/// An optimal control problem, built like ocp-core's `Ocp`:
///
/// ```python
/// p = ocp.Problem("dubins_car")
/// x, y, heading = p.states(["x", "y", "heading"])
/// kappa = p.control("kappa")
/// speed = p.fixed_parameter("speed", 1.0)
/// tf = p.free_final_time(0.1, 30.0, guess=8.0)
/// p.ode(x, speed * ocp.cos(heading))
/// ...
/// sol = p.solve(knots=30)
/// ```
#[pyclass(name = "Problem", module = "ocp", unsendable)]
pub struct PyProblem {
    ocp: Ocp,
    /// The variables declared through this object, by name.
    vars: Vec<(String, Expr)>,
    /// A problem file's `[solve]` table (defaults of `solve` / `prepare`).
    hints: SolveHints,
}

fn bounds(lower: Option<f64>, upper: Option<f64>) -> Bounds {
    Bounds::new(
        lower.unwrap_or(f64::NEG_INFINITY),
        upper.unwrap_or(f64::INFINITY),
    )
}

/// An endpoint value: a number (equality) or a `(lower, upper)` pair, `None` for no bound.
fn endpoint_bounds(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Bounds> {
    if let Ok(x) = v.extract::<f64>() {
        return Ok(Bounds::fixed(x));
    }
    if let Ok((lo, hi)) = v.extract::<(Option<f64>, Option<f64>)>() {
        return Ok(bounds(lo, hi));
    }
    Err(PyTypeError::new_err(format!(
        "the value of {name} must be a number or a (lower, upper) pair, not {}",
        type_name(v)
    )))
}

impl PyProblem {
    fn declare(&mut self, name: &str, e: Expr) -> PyExpr {
        self.vars.push((name.to_string(), e.clone()));
        PyExpr::new(e)
    }

    fn model(&self) -> PyResult<Model> {
        self.ocp.build().map_err(|e| ocp_error(e.to_string()))
    }

    /// The variable named `name`: one declared here, else one of the built model (a loaded
    /// problem file).
    fn lookup(&self, name: &str) -> PyResult<Expr> {
        if let Some((_, e)) = self.vars.iter().find(|(n, _)| n == name) {
            return Ok(e.clone());
        }
        if let Ok(m) = self.ocp.build() {
            let vars = m
                .states
                .iter()
                .chain(&m.controls)
                .chain(&m.parameters)
                .chain(&m.der_vars);
            if let Some(v) = vars.into_iter().find(|v| v.name == name) {
                return Ok(v.symbol.clone());
            }
            if let Some(q) = m.fixed_parameters.iter().find(|q| q.name == name) {
                return Ok(q.symbol.clone());
            }
        }
        let names = self.variable_names();
        Err(PyKeyError::new_err(format!(
            "no variable named {name:?}; the problem has: {}",
            names.join(", ")
        )))
    }

    fn variable_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.vars.iter().map(|(n, _)| n.clone()).collect();
        if let Ok(m) = self.ocp.build() {
            for v in m
                .states
                .iter()
                .chain(&m.controls)
                .chain(&m.parameters)
                .chain(&m.der_vars)
            {
                if !names.contains(&v.name) {
                    names.push(v.name.clone());
                }
            }
            for q in &m.fixed_parameters {
                if !names.contains(&q.name) {
                    names.push(q.name.clone());
                }
            }
        }
        names
    }

    fn endpoints(
        &mut self,
        values: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
        at_final: bool,
    ) -> PyResult<()> {
        let mut list = Vec::new();
        for d in values.into_iter().chain(kwargs) {
            for (k, v) in d.iter() {
                let name: String = k.extract()?;
                list.push((self.lookup(&name)?, endpoint_bounds(&name, &v)?));
            }
        }
        if at_final {
            self.ocp.final_(list);
        } else {
            self.ocp.initial(list);
        }
        Ok(())
    }

    fn setup(
        &self,
        knots: Option<usize>,
        method: Option<&str>,
        refine: Option<bool>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<(Transcription, SolverOptions)> {
        let knots = knots.or(self.hints.knots).unwrap_or(DEFAULT_KNOTS);
        let method = method
            .or(self.hints.method.as_deref())
            .unwrap_or("chebyshev-lobatto");
        let tr = transcription(method, knots)?;
        let mut opts = SolverOptions::default();
        if let Some(c) = self.hints.check_points {
            opts.check_points = c;
        }
        if let Some(t) = self.hints.tolerance {
            opts.tolerance = t;
        }
        if let Some(t) = self.hints.round_tol {
            opts.round_tol = t;
        }
        if let Some(f) = self.hints.bound_peak_fraction {
            opts.bound_peak_fraction = f;
        }
        let refine = refine.or(self.hints.refine).unwrap_or(true);
        let given = solver_options(refine, kwargs)?;
        let mut o = given.clone();
        // The file's hints apply where the call did not set the option.
        let set = |k: &str| kwargs.is_some_and(|d| d.contains(k).unwrap_or(false));
        if !set("check_points") {
            o.check_points = opts.check_points;
        }
        if !set("tolerance") {
            o.tolerance = opts.tolerance;
        }
        if !set("round_tol") {
            o.round_tol = opts.round_tol;
        }
        if !set("bound_peak_fraction") {
            o.bound_peak_fraction = opts.bound_peak_fraction;
        }
        Ok((tr, o))
    }
}

#[pymethods]
impl PyProblem {
    /// An empty problem named `name`, `t0 = 0`, no final time yet.
    #[new]
    fn new(name: &str) -> PyProblem {
        PyProblem {
            ocp: Ocp::new(name),
            vars: Vec::new(),
            hints: SolveHints::default(),
        }
    }

    /// The problem's name.
    #[getter]
    fn name(&self) -> &str {
        self.ocp.name()
    }

    /// A new state.
    fn state(&mut self, name: &str) -> PyExpr {
        let e = self.ocp.state(name);
        self.declare(name, e)
    }

    /// New states, one per name: `x, v = p.states(["x", "v"])`.
    fn states(&mut self, names: Vec<String>) -> Vec<PyExpr> {
        names.iter().map(|n| self.state(n)).collect()
    }

    /// A new control.
    fn control(&mut self, name: &str) -> PyExpr {
        let e = self.ocp.control(name);
        self.declare(name, e)
    }

    /// New controls, one per name.
    fn controls(&mut self, names: Vec<String>) -> Vec<PyExpr> {
        names.iter().map(|n| self.control(n)).collect()
    }

    /// A static parameter chosen by the optimiser.
    fn parameter(&mut self, name: &str) -> PyExpr {
        let e = self.ocp.parameter(name);
        self.declare(name, e)
    }

    /// A known parameter of value `value`; `Prepared.set_parameter` changes it between solves
    /// without deriving anything again.
    fn fixed_parameter(&mut self, name: &str, value: f64) -> PyExpr {
        let e = self.ocp.fixed_parameter(name, value);
        self.declare(name, e)
    }

    /// The variable (state, control, parameter) named `name`.
    fn variable(&self, name: &str) -> PyResult<PyExpr> {
        self.lookup(name).map(PyExpr::new)
    }

    /// The time `t`, for path expressions.
    fn time(&self) -> PyExpr {
        PyExpr::new(self.ocp.time())
    }

    /// Fixes the final time to `tf`; returns the symbol `tf`.
    fn fixed_final_time(&mut self, tf: f64) -> PyExpr {
        PyExpr::new(self.ocp.fixed_final_time(tf))
    }

    /// A free final time in `[lower, upper]` with initial guess `guess` (default: the middle
    /// of the interval); returns the symbol `tf` (e.g. for `minimize(tf)`).
    #[pyo3(signature = (lower, upper, guess=None))]
    fn free_final_time(&mut self, lower: f64, upper: f64, guess: Option<f64>) -> PyExpr {
        let g = guess.unwrap_or(0.5 * (lower + upper));
        PyExpr::new(self.ocp.free_final_time(Bounds::new(lower, upper), g))
    }

    /// The dynamics of state `x`: `x' = rhs`.
    fn ode(&mut self, x: PyRef<'_, PyExpr>, rhs: &Bound<'_, PyAny>) -> PyResult<()> {
        let rhs = expr_arg(rhs, "the right-hand side of ode()")?;
        self.ocp.ode(&x.expr, rhs);
        Ok(())
    }

    /// Bounds `lower <= var <= upper` on a state, control or parameter for the whole horizon
    /// (`None`: no bound on that side).
    #[pyo3(signature = (var, lower=None, upper=None))]
    fn bounds(&mut self, var: PyRef<'_, PyExpr>, lower: Option<f64>, upper: Option<f64>) {
        self.ocp.bounds(&var.expr, bounds(lower, upper));
    }

    /// Values at `t0` by variable name: `p.initial(x=0.0, v=(None, 1.0))` (a number fixes the
    /// value, a pair bounds it); names that are no identifiers go in a dict:
    /// `p.initial({"q[0]": 0.0})`.
    #[pyo3(signature = (values=None, **kwargs))]
    fn initial(
        &mut self,
        values: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        self.endpoints(values, kwargs, false)
    }

    /// Values at `tf` by variable name, as `initial`.
    #[pyo3(signature = (values=None, **kwargs))]
    fn r#final(
        &mut self,
        values: Option<&Bound<'_, PyDict>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<()> {
        self.endpoints(values, kwargs, true)
    }

    /// A path constraint `lower <= expr <= upper` on the whole horizon, optionally named.
    #[pyo3(signature = (expr, lower=None, upper=None, name=None))]
    fn path(
        &mut self,
        expr: &Bound<'_, PyAny>,
        lower: Option<f64>,
        upper: Option<f64>,
        name: Option<&str>,
    ) -> PyResult<()> {
        let e = expr_arg(expr, "the expression of path()")?;
        let c = self.ocp.path(&e, bounds(lower, upper));
        if let Some(n) = name {
            c.named(n);
        }
        Ok(())
    }

    /// A constraint `lower <= expr <= upper` at the single time `t0 + s (tf - t0)`,
    /// `s` in `[0, 1]` (a waypoint).
    #[pyo3(signature = (s, expr, lower=None, upper=None, name=None))]
    fn point(
        &mut self,
        s: f64,
        expr: &Bound<'_, PyAny>,
        lower: Option<f64>,
        upper: Option<f64>,
        name: Option<&str>,
    ) -> PyResult<()> {
        let e = expr_arg(expr, "the expression of point()")?;
        let c = self.ocp.point(s, &e, bounds(lower, upper));
        if let Some(n) = name {
            c.named(n);
        }
        Ok(())
    }

    /// A boundary constraint `lower <= expr <= upper` in endpoint values
    /// (`initial_value`, `final_value`), `t0`, `tf` and parameters.
    #[pyo3(signature = (expr, lower=None, upper=None, name=None))]
    fn boundary(
        &mut self,
        expr: &Bound<'_, PyAny>,
        lower: Option<f64>,
        upper: Option<f64>,
        name: Option<&str>,
    ) -> PyResult<()> {
        let e = expr_arg(expr, "the expression of boundary()")?;
        let c = self.ocp.boundary(&e, bounds(lower, upper));
        if let Some(n) = name {
            c.named(n);
        }
        Ok(())
    }

    /// The value of a state or control at `t0`, for boundary constraints and `minimize`.
    fn initial_value(&mut self, x: PyRef<'_, PyExpr>) -> PyExpr {
        PyExpr::new(self.ocp.initial_value(&x.expr))
    }

    /// The value of a state or control at `tf`, for boundary constraints and `minimize`.
    fn final_value(&mut self, x: PyRef<'_, PyExpr>) -> PyExpr {
        PyExpr::new(self.ocp.final_value(&x.expr))
    }

    /// The time derivative of a path expression, as a new variable that can be bounded and
    /// used in constraints and costs.
    fn der(&mut self, expr: &Bound<'_, PyAny>) -> PyResult<PyExpr> {
        let e = expr_arg(expr, "the expression of der()")?;
        let d = self.ocp.der(&e);
        let name = d.name().unwrap_or_default();
        Ok(self.declare(&name, d))
    }

    /// Adds an endpoint (Mayer) term to the cost: endpoint values, `t0`, `tf`, parameters.
    fn minimize(&mut self, expr: &Bound<'_, PyAny>) -> PyResult<()> {
        let e = expr_arg(expr, "the cost of minimize()")?;
        self.ocp.minimize(e);
        Ok(())
    }

    /// Adds a running (Lagrange) term `integral of expr dt` to the cost.
    fn minimize_integral(&mut self, expr: &Bound<'_, PyAny>) -> PyResult<()> {
        let e = expr_arg(expr, "the integrand of minimize_integral()")?;
        self.ocp.minimize_integral(e);
        Ok(())
    }

    /// The initial guess of a variable: a constant `value`, `via=[(s, value), ...]` points at
    /// fractions `s` of the horizon, or `times=` / `values=` samples at absolute times.
    #[pyo3(signature = (var, value=None, *, via=None, times=None, values=None))]
    fn guess(
        &mut self,
        var: PyRef<'_, PyExpr>,
        value: Option<f64>,
        via: Option<Vec<(f64, f64)>>,
        times: Option<Vec<f64>>,
        values: Option<Vec<f64>>,
    ) -> PyResult<()> {
        let g = match (value, via, times, values) {
            (Some(v), None, None, None) => Guess::Constant(v),
            (None, Some(p), None, None) => Guess::Via(p),
            (None, None, Some(t), Some(v)) => Guess::samples(&t, &v),
            _ => {
                return Err(PyTypeError::new_err(
                    "guess(var, value) | guess(var, via=[(s, v), ...]) | \
                     guess(var, times=[...], values=[...]): give exactly one form",
                ))
            }
        };
        self.ocp.guess(&var.expr, g);
        Ok(())
    }

    /// The typical magnitude of a variable (the NLP works with `value / scale`).
    fn scale(&mut self, var: PyRef<'_, PyExpr>, scale: f64) {
        self.ocp.scale(&var.expr, scale);
    }

    /// Checks the problem; raises `ocp.OcpError` naming the first mistake and its fix.
    fn check(&self) -> PyResult<()> {
        self.model().map(|_| ())
    }

    /// Transcribes, solves and verifies: `knots` points (default: the problem file's, else
    /// 20), `method` "chebyshev-lobatto" (default), "trapezoidal" or "hermite-simpson",
    /// `refine` (check points and mesh refinement until the verification passes); further
    /// keywords set solver options (`tolerance`, `check_points`, `max_rounds`, ... and the
    /// NLP solver's `tol`, `max_iter`, `print_level`, ...). The GIL is released while solving.
    #[pyo3(signature = (knots=None, method=None, refine=None, **options))]
    fn solve(
        &self,
        py: Python<'_>,
        knots: Option<usize>,
        method: Option<&str>,
        refine: Option<bool>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PySolution> {
        let (tr, opts) = self.setup(knots, method, refine, options)?;
        let model = self.model()?;
        let acceptance = Acceptance::new(&model, &opts);
        let ocp = &self.ocp;
        let sol =
            without_gil(py, || ocp.solve(&tr, &opts)).map_err(|e| ocp_error(e.to_string()))?;
        let verified = acceptance.verified(&sol);
        Ok(PySolution { sol, verified })
    }

    /// Validates, transcribes and compiles once (same arguments as `solve`), for re-solves
    /// after `Prepared.set_parameter`.
    #[pyo3(signature = (knots=None, method=None, refine=None, **options))]
    fn prepare(
        &self,
        py: Python<'_>,
        knots: Option<usize>,
        method: Option<&str>,
        refine: Option<bool>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyPrepared> {
        let (tr, opts) = self.setup(knots, method, refine, options)?;
        let model = self.model()?;
        let acceptance = Acceptance::new(&model, &opts);
        let ocp = &self.ocp;
        let prepared =
            without_gil(py, || ocp.prepare(&tr, &opts)).map_err(|e| ocp_error(e.to_string()))?;
        let fixed = model
            .fixed_parameters
            .iter()
            .map(|q| (q.name.clone(), q.value))
            .collect();
        Ok(PyPrepared {
            prepared,
            acceptance,
            fixed,
        })
    }

    fn __repr__(&self) -> String {
        format!("Problem({:?})", self.ocp.name())
    }
}

/// A problem transcribed and compiled once: `set_parameter` changes a fixed parameter,
/// `solve` re-solves warm-started from the last successful solve, deriving nothing again.
#[pyclass(name = "Prepared", module = "ocp", unsendable)]
pub struct PyPrepared {
    prepared: PreparedSolve,
    acceptance: Acceptance,
    /// The fixed parameters and their current values.
    fixed: Vec<(String, f64)>,
}

#[pymethods]
impl PyPrepared {
    /// Sets the fixed parameter `name` to `value` for the next solves; an unknown name (or
    /// that of an optimised parameter) raises `ocp.OcpError` listing the fixed parameters.
    fn set_parameter(&mut self, name: &str, value: f64) -> PyResult<()> {
        self.prepared
            .set_parameter(name, value)
            .map_err(|e| ocp_error(e.to_string()))?;
        if let Some(q) = self.fixed.iter_mut().find(|q| q.0 == name) {
            q.1 = value;
        }
        Ok(())
    }

    /// The fixed parameters and their current values.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.fixed {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// Solves at the current fixed parameters (the GIL is released while solving).
    fn solve(&mut self, py: Python<'_>) -> PyResult<PySolution> {
        let prepared = &mut self.prepared;
        let sol = without_gil(py, || prepared.solve()).map_err(|e| ocp_error(e.to_string()))?;
        let verified = self.acceptance.verified(&sol);
        Ok(PySolution { sol, verified })
    }

    fn __repr__(&self) -> String {
        let p: Vec<String> = self.fixed.iter().map(|(k, v)| format!("{k}={v}")).collect();
        format!("Prepared({})", p.join(", "))
    }
}

/// Loads a TOML problem file (format: docs/problem-format.md) as a `Problem`; its `[solve]`
/// table gives the defaults of `solve` and `prepare`.
#[pyfunction]
pub fn load(path: PathBuf) -> PyResult<PyProblem> {
    let file = ocp_core::load(&path).map_err(|e| ocp_error(e.to_string()))?;
    Ok(PyProblem {
        ocp: file.ocp,
        vars: Vec::new(),
        hints: file.solve,
    })
}

/// Loads a problem from TOML text (`name` is used in error messages).
#[pyfunction]
#[pyo3(signature = (text, name="<string>"))]
pub fn loads(text: &str, name: &str) -> PyResult<PyProblem> {
    let file = ocp_core::load_str(text, name).map_err(|e| ocp_error(e.to_string()))?;
    Ok(PyProblem {
        ocp: file.ocp,
        vars: Vec::new(),
        hints: file.solve,
    })
}

/// Registers `Problem`, `Prepared`, `load`, `loads`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyProblem>()?;
    m.add_class::<PyPrepared>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(loads, m)?)?;
    Ok(())
}
