//! The reference of the re-solve benchmark: the README's Dubins car prepared and re-solved in
//! Rust alone, in the same build and process as the Python calls it is compared with.

use std::time::Instant;

use ocp_core::Guess;
use ocp_transcribe::prelude::*;
use pyo3::prelude::*;

use crate::{ocp_error, without_gil};

/// The Dubins car around the unit disc (README), its speed a fixed parameter.
fn dubins() -> Ocp {
    let mut ocp = Ocp::new("dubins_car");
    let [x, y, heading] = ocp.states(["x", "y", "heading"]);
    let kappa = ocp.control("kappa");
    let speed = ocp.fixed_parameter("speed", 1.0);
    let tf = ocp.free_final_time(0.1..=30.0, 8.0);
    ocp.ode(&x, &speed * &heading.cos());
    ocp.ode(&y, &speed * &heading.sin());
    ocp.ode(&heading, &speed * &kappa);
    ocp.bounds(&kappa, -1..=1);
    ocp.initial([(&x, -3.0), (&y, 0.0), (&heading, 0.0)]);
    ocp.final_([(&x, 3.0), (&y, 0.0), (&heading, 0.0)]);
    ocp.path(&(x.square() + y.square()), 1.0..)
        .named("clear of the disc");
    ocp.guess(&y, Guess::Via(vec![(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)]));
    ocp.minimize(tf);
    ocp
}

/// CPU time of the calling thread (s): the clock of Python's `time.thread_time()`.
fn thread_time() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant of the platform.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// Benchmark reference (not API): prepares the README's Dubins car at `knots` CGL points
/// (refined), solves it once, then for each speed of `speeds` sets it and re-solves, all in
/// Rust; returns the thread CPU time and the wall time of each `set_parameter` + `solve` (s)
/// and the final times.
#[pyfunction]
fn _rust_dubins_resolves(
    py: Python<'_>,
    knots: usize,
    speeds: Vec<f64>,
) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    without_gil(py, || -> Result<_, TranscribeError> {
        let opts = SolverOptions {
            refine: true,
            ..SolverOptions::default()
        };
        let mut car = dubins().prepare(&Transcription::chebyshev_lobatto(knots), &opts)?;
        car.solve()?;
        let mut cpu = Vec::with_capacity(speeds.len());
        let mut wall = Vec::with_capacity(speeds.len());
        let mut tfs = Vec::with_capacity(speeds.len());
        for v in speeds {
            let (c, t) = (thread_time(), Instant::now());
            car.set_parameter("speed", v)?;
            let sol = car.solve()?;
            wall.push(t.elapsed().as_secs_f64());
            cpu.push(thread_time() - c);
            tfs.push(sol.tf);
        }
        Ok((cpu, wall, tfs))
    })
    .map_err(|e| ocp_error(e.to_string()))
}

/// Registers the benchmark reference.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_rust_dubins_resolves, m)?)
}
