//! The native module `ocp._ocp` of the Python package `ocp`: PyO3 bindings of the public Rust
//! API of ocp-transcribe (the builder, prepared re-solves, solutions), ocp-nlp (AMPL `.nl`
//! files) and the thesis examples. The package `ocp` (python/ocp/__init__.py) re-exports it
//! and adds the sweeps.
//!
//! Models hold `Expr` graphs (`Rc`, interned per thread), so the classes that own them are
//! `unsendable`: PyO3 refuses their use from another thread. Solves release the GIL
//! ([`without_gil`]) while running on the calling thread.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

mod bench;
mod expr;
mod nl;
mod options;
mod problem;
mod solution;
mod thesis;

create_exception!(
    ocp,
    OcpError,
    PyException,
    "An error of ocp: an invalid model, options or file, or a failed transcription; the message \
     names the problem and the fix."
);

/// An `ocp.OcpError` with `message`.
pub(crate) fn ocp_error(message: String) -> PyErr {
    OcpError::new_err(message)
}

/// A value moved into and out of [`Python::allow_threads`] although it is not `Send`.
struct OnThisThread<T>(T);

// SAFETY: `without_gil` runs its closure on the calling thread (allow_threads only releases the
// GIL), so the non-`Send` data it touches (`Rc` expression graphs, thread-local interners) never
// crosses threads. That data is owned by `unsendable` Python objects of this thread, which PyO3
// refuses to other threads, or by the closure itself.
unsafe impl<T> Send for OnThisThread<T> {}

impl<T> OnThisThread<T> {
    fn into_inner(self) -> T {
        self.0
    }
}

/// Runs `f` with the GIL released, on this thread: other Python threads run meanwhile.
pub(crate) fn without_gil<R>(py: Python<'_>, f: impl FnOnce() -> R) -> R {
    let job = OnThisThread(f);
    py.allow_threads(move || OnThisThread(job.into_inner()()))
        .into_inner()
}

/// The native module.
#[pymodule]
fn _ocp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("OcpError", m.py().get_type::<OcpError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    expr::register(m)?;
    problem::register(m)?;
    m.add_class::<solution::PySolution>()?;
    m.add_function(wrap_pyfunction!(solution::_solution_from_json, m)?)?;
    nl::register(m)?;
    thesis::register(m)?;
    bench::register(m)?;
    Ok(())
}
