//! Keyword options of `Problem.solve` / `Problem.prepare` / `ocp.solve_nl`: the fields of
//! `SolverOptions` by name, everything else a field of the NLP solver's options (its serde
//! names, as the `ocp-nlp` command's `key=value` words).

use ocp_core::Model;
use ocp_transcribe::{Method, OcpSolution, RunningCost, SolverOptions, Transcription};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use serde_json::Value;

use crate::expr::type_name;

/// The `SolverOptions` fields a keyword may set (the NLP solver's are listed by its options).
const TRANSCRIBE_OPTIONS: [&str; 14] = [
    "check_points",
    "tolerance",
    "bound_tolerance",
    "path_tolerances",
    "refine_mu_init",
    "round_tol",
    "max_rounds",
    "points_per_round",
    "bound_peak_fraction",
    "mesh_refinement",
    "max_knots",
    "dense_factor",
    "running_cost",
    "max_memory",
];

/// The transcription named `method` with `knots` points.
pub fn transcription(method: &str, knots: usize) -> PyResult<Transcription> {
    let m = match method.replace('_', "-").to_ascii_lowercase().as_str() {
        "chebyshev-lobatto" | "cgl" | "pseudospectral" => Method::ChebyshevLobatto,
        "trapezoidal" => Method::Trapezoidal,
        "hermite-simpson" => Method::HermiteSimpson,
        _ => {
            return Err(PyValueError::new_err(format!(
                "method {method:?}: expected \"chebyshev-lobatto\", \"trapezoidal\" or \
                 \"hermite-simpson\""
            )))
        }
    };
    Ok(Transcription { method: m, knots })
}

fn number(key: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "option {key}: expected a number, got a bool"
        )));
    }
    v.extract::<f64>().map_err(|_| {
        PyTypeError::new_err(format!(
            "option {key}: expected a number, got {}",
            type_name(v)
        ))
    })
}

fn count(key: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    if v.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "option {key}: expected a non-negative integer, got a bool"
        )));
    }
    v.extract::<usize>().map_err(|_| {
        PyTypeError::new_err(format!(
            "option {key}: expected a non-negative integer, got {}",
            v.repr().map(|r| r.to_string()).unwrap_or_default()
        ))
    })
}

fn flag(key: &str, v: &Bound<'_, PyAny>) -> PyResult<bool> {
    v.downcast::<PyBool>().map(|b| b.is_true()).map_err(|_| {
        PyTypeError::new_err(format!(
            "option {key}: expected True or False, got {}",
            type_name(v)
        ))
    })
}

/// A Python value as JSON for an NLP option of the same kind as `old`.
fn json_value(key: &str, old: &Value, v: &Bound<'_, PyAny>) -> PyResult<Value> {
    Ok(match old {
        Value::Bool(_) => Value::Bool(flag(key, v)?),
        Value::Number(n) if n.is_f64() => serde_json::json!(number(key, v)?),
        Value::Number(_) => {
            if v.is_instance_of::<PyInt>() {
                serde_json::json!(v.extract::<i64>()?)
            } else {
                serde_json::json!(number(key, v)?)
            }
        }
        Value::String(_) => Value::String(
            v.downcast::<PyString>()
                .map_err(|_| {
                    PyTypeError::new_err(format!(
                        "option {key}: expected a string, got {}",
                        type_name(v)
                    ))
                })?
                .to_string(),
        ),
        _ if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() => {
            serde_json::json!(number(key, v)?)
        }
        _ => Value::String(v.str()?.to_string()),
    })
}

/// Applies NLP solver options (serde names of `ocp_nlp::Options`, with the aliases of the
/// `ocp-nlp` command: `maxit`, `outlev`, `solver`) to `nlp`.
pub fn apply_nlp(
    nlp: &mut ocp_nlp::Options,
    items: &[(String, Bound<'_, PyAny>)],
    also_known: &[&str],
) -> PyResult<()> {
    if items.is_empty() {
        return Ok(());
    }
    let Ok(Value::Object(mut fields)) = serde_json::to_value(&*nlp) else {
        return Err(PyValueError::new_err(
            "the NLP options did not serialise to a JSON object",
        ));
    };
    for (key, v) in items {
        let key = match key.as_str() {
            "maxit" => "max_iter",
            "outlev" => "print_level",
            "solver" => "algorithm",
            k => k,
        };
        let Some(old) = fields.get(key) else {
            let mut known: Vec<&str> = also_known.to_vec();
            known.extend(fields.keys().map(String::as_str));
            return Err(PyTypeError::new_err(format!(
                "unknown option {key:?}; the options are: {}",
                known.join(", ")
            )));
        };
        let new = json_value(key, old, v)?;
        fields.insert(key.to_string(), new);
    }
    *nlp = serde_json::from_value(Value::Object(fields))
        .map_err(|e| PyValueError::new_err(format!("invalid NLP option: {e}")))?;
    Ok(())
}

/// `SolverOptions` with `refine` and the keyword options applied.
pub fn solver_options(refine: bool, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<SolverOptions> {
    let mut o = SolverOptions {
        refine,
        ..SolverOptions::default()
    };
    let mut nlp_items = Vec::new();
    if let Some(kw) = kwargs {
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "check_points" => o.check_points = count(&key, &v)?,
                "tolerance" => o.tolerance = number(&key, &v)?,
                "bound_tolerance" => o.bound_tolerance = number(&key, &v)?,
                "path_tolerances" => {
                    let d = v.downcast::<PyDict>().map_err(|_| {
                        PyTypeError::new_err(
                            "option path_tolerances: expected a dict {name prefix: tolerance}",
                        )
                    })?;
                    o.path_tolerances = d
                        .iter()
                        .map(|(p, t)| Ok((p.extract::<String>()?, number(&key, &t)?)))
                        .collect::<PyResult<_>>()?;
                }
                "refine_mu_init" => o.refine_mu_init = number(&key, &v)?,
                "round_tol" => o.round_tol = number(&key, &v)?,
                "max_rounds" => o.max_rounds = count(&key, &v)?,
                "points_per_round" => o.points_per_round = count(&key, &v)?,
                "bound_peak_fraction" => o.bound_peak_fraction = number(&key, &v)?,
                "mesh_refinement" => o.mesh_refinement = flag(&key, &v)?,
                "max_knots" => o.max_knots = count(&key, &v)?,
                "dense_factor" => o.dense_factor = count(&key, &v)?,
                "running_cost" => {
                    o.running_cost = match v.extract::<String>()?.as_str() {
                        "quadrature" => RunningCost::Quadrature,
                        "state" => RunningCost::State,
                        other => {
                            return Err(PyValueError::new_err(format!(
                            "option running_cost {other:?}: expected \"quadrature\" or \"state\""
                        )))
                        }
                    }
                }
                "max_memory" => o.max_memory = count(&key, &v)? as u64,
                "tol" => o.nlp.set_tol(number(&key, &v)?),
                _ => nlp_items.push((key, v)),
            }
        }
    }
    let mut known = vec!["knots", "method", "refine"];
    known.extend(TRANSCRIBE_OPTIONS);
    apply_nlp(&mut o.nlp, &nlp_items, &known)?;
    Ok(o)
}

/// What a solution's verification accepts, per checked item: for deciding `verified`.
#[derive(Clone, Debug, Default)]
pub struct Acceptance {
    tolerance: f64,
    /// Variable name and accepted bound violation.
    bounds: Vec<(String, f64)>,
    path_tolerances: Vec<(String, f64)>,
    path_names: Vec<String>,
}

impl Acceptance {
    /// The accepted levels of `model` solved with `opts`.
    pub fn new(model: &Model, opts: &SolverOptions) -> Acceptance {
        let vars = model
            .states
            .iter()
            .chain(&model.controls)
            .chain(&model.der_vars);
        Acceptance {
            tolerance: opts.tolerance,
            bounds: vars
                .map(|v| {
                    let level = opts.tolerance.max(opts.bound_tolerance * v.scale.abs());
                    (v.name.clone(), level)
                })
                .collect(),
            path_tolerances: opts.path_tolerances.clone(),
            path_names: model.path.iter().map(|c| c.name.clone()).collect(),
        }
    }

    fn level(&self, name: &str) -> f64 {
        if self.path_names.iter().any(|n| n == name) {
            return self
                .path_tolerances
                .iter()
                .find(|(p, _)| name.starts_with(p.as_str()))
                .map_or(self.tolerance, |(_, t)| *t);
        }
        self.bounds
            .iter()
            .find(|(n, _)| n == name)
            .map_or(self.tolerance, |(_, t)| *t)
    }

    /// True when `sol` solved and every constraint meets its accepted level on the dense
    /// samples between the knots.
    pub fn verified(&self, sol: &OcpSolution) -> bool {
        let v = &sol.verification;
        sol.status.is_success()
            && !v.max_violation_dense.is_nan()
            && (v.max_violation_dense <= self.tolerance
                || v.worst.iter().all(|w| w.violation <= self.level(&w.name)))
    }
}
