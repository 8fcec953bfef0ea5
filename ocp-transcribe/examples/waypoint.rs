//! A double integrator through a waypoint at half time: rest at x = 0, at x = 1 at t = 1,
//! back at rest at x = 0 at t = 2, with the least control energy. The optimum is two
//! minimum-energy rest-to-rest cubics, cost 24.
//!
//! `cargo run --release -p ocp-transcribe --example waypoint`

use ocp_transcribe::prelude::*;

fn main() -> Result<(), TranscribeError> {
    let mut ocp = Ocp::new("waypoint");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    ocp.fixed_final_time(2.0);
    ocp.ode(&x, v.clone());
    ocp.ode(&v, u.clone());
    ocp.initial([(&x, 0), (&v, 0)]);
    ocp.final_([(&x, 0), (&v, 0)]);
    ocp.point(0.5, &x, 1).named("waypoint");
    ocp.minimize_integral(u.square());

    let sol = ocp.solve(
        &Transcription::chebyshev_lobatto(30),
        &SolverOptions::default(),
    )?;
    let x_mid = sol.value("x", 1.0).unwrap_or(f64::NAN);
    println!(
        "{:?}: cost {:.6} (exact 24), x(1) = {:.9}, {} iterations",
        sol.status, sol.objective, x_mid, sol.iterations
    );
    Ok(())
}
