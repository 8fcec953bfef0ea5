//! `ocp.solve_nl`: an AMPL `.nl` file solved by ocp-nlp.

use std::path::PathBuf;
use std::time::Instant;

use numpy::IntoPyArray;
use ocp_nlp::ampl::{read_nl_file, ReadOptions};
use ocp_nlp::Options;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

use crate::options::apply_nlp;
use crate::{ocp_error, without_gil};

/// Reads the AMPL `.nl` file at `path` (text or binary) and solves it with ocp-nlp. Keywords
/// are the solver's options as the `ocp-nlp` command takes them (`tol`, `max_iter`,
/// `print_level` (default 0 here), `algorithm` "ipm"/"sqp", ...) plus `objno` (1-based
/// objective) and `relax_integrality`. Returns a dict: status, objective (in the model's
/// sense), iterations, x, duals (AMPL's signs), constraint_violation, solve_time_s, n, m.
#[pyfunction]
#[pyo3(signature = (path, **options))]
pub fn solve_nl<'py>(
    py: Python<'py>,
    path: PathBuf,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut opts = Options {
        print_level: 0,
        ..Options::default()
    };
    let mut read = ReadOptions::default();
    let mut objno = None;
    let mut items = Vec::new();
    if let Some(kw) = options {
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "objno" => objno = Some(v.extract::<usize>()?),
                "relax_integrality" => {
                    read.relax_integrality = v
                        .downcast::<PyBool>()
                        .map_err(|_| PyTypeError::new_err("relax_integrality: expected a bool"))?
                        .is_true()
                }
                "algorithm" | "solver" => {
                    let name: String = v.extract()?;
                    opts.algorithm = match name.as_str() {
                        "ipm" | "interior_point" => ocp_nlp::Algorithm::InteriorPoint,
                        "sqp" => ocp_nlp::Algorithm::Sqp,
                        _ => {
                            return Err(PyTypeError::new_err(format!(
                                "algorithm {name:?}: expected \"ipm\" or \"sqp\""
                            )))
                        }
                    }
                }
                _ => items.push((key, v)),
            }
        }
    }
    apply_nlp(
        &mut opts,
        &items,
        &["objno", "relax_integrality", "algorithm"],
    )?;
    let run = without_gil(py, || -> Result<_, String> {
        let model = read_nl_file(&path, &read).map_err(|e| format!("{}: {e}", path.display()))?;
        let objno = objno.unwrap_or_else(|| model.default_objno());
        let mut nlp = model.to_nlp(objno).map_err(|e| e.to_string())?;
        let t = Instant::now();
        let sol = ocp_nlp::solve(&mut nlp, &opts).map_err(|e| e.to_string())?;
        let solve_s = t.elapsed().as_secs_f64();
        let objective = model.ampl_objective(objno, &sol);
        let duals = model.ampl_duals(objno, &sol);
        Ok((sol, objective, duals, solve_s, model.n(), model.m()))
    })
    .map_err(ocp_error)?;
    let (sol, objective, duals, solve_s, n, m) = run;
    let d = PyDict::new(py);
    d.set_item("status", sol.status.name())?;
    d.set_item("objective", objective)?;
    d.set_item("iterations", sol.stats.iterations)?;
    d.set_item("x", sol.x.into_pyarray(py))?;
    d.set_item("duals", duals.into_pyarray(py))?;
    d.set_item("constraint_violation", sol.constraint_violation)?;
    d.set_item("solve_time_s", solve_s)?;
    d.set_item("n", n)?;
    d.set_item("m", m)?;
    Ok(d)
}

/// Registers `solve_nl`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve_nl, m)?)
}
