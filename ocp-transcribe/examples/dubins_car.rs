//! A Dubins car around a disc, its speed a fixed parameter: built and compiled once, solved at
//! two speeds. The curvature is bounded (|kappa| <= 1 /m), so the path does not depend on the
//! speed and the time at 2 m/s is half the time at 1 m/s.
//!
//! `cargo run --release -p ocp-transcribe --example dubins_car`

use ocp_transcribe::prelude::*;

fn main() -> Result<(), TranscribeError> {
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
    // Outside the unit disc at the origin (squared distance, smooth).
    ocp.path(&(x.square() + y.square()), 1.0..)
        .named("clear of the disc");
    // Around the top: the guess decides between the two mirror-image optima.
    ocp.guess(&y, Guess::Via(vec![(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)]));
    ocp.minimize(tf);

    let options = SolverOptions {
        refine: true,
        ..SolverOptions::default()
    };
    let mut car = ocp.prepare(&Transcription::chebyshev_lobatto(30), &options)?;
    for v in [1.0, 2.0] {
        car.set_parameter("speed", v)?;
        let sol = car.solve()?;
        println!(
            "speed {v} m/s: {:?} after {} iterations, t_f = {:.5} s, dense violation {:.1e}, \
             derivatives {:.1} ms, solve {:.1} ms",
            sol.status,
            sol.iterations,
            sol.tf,
            sol.verification.max_violation_dense,
            1e3 * sol.timings.derivatives_s,
            1e3 * sol.timings.solve_s,
        );
    }
    Ok(())
}
