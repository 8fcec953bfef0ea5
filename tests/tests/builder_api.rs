//! The builder API end to end, written as a model writer would, against the prelude:
//! `state_vec`, `ode`, integer bounds, `point`, `fixed_parameter` with `prepare` /
//! `set_parameter` / `solve`, and the error that names the fix of a Mayer-cost slip.

use ocp_transcribe::prelude::*;

/// A Dubins car from (-3, 0) to (3, 0), heading 0 at both ends, around the unit disc, in
/// minimum time; the curvature is bounded, the speed a fixed parameter.
fn dubins_car(speed: f64) -> Ocp {
    let mut ocp = Ocp::new("dubins_car");
    let p = ocp.state_vec("p", 2);
    let heading = ocp.state("heading");
    let kappa = ocp.control("kappa");
    let v = ocp.fixed_parameter("speed", speed);
    let tf = ocp.free_final_time(0.1..=30.0, 8.0);
    ocp.ode(&heading, &v * &kappa);
    ocp.ode(&p[1], &v * &heading.sin());
    ocp.ode(&p[0], &v * &heading.cos());
    ocp.bounds(&kappa, -1..=1);
    ocp.initial([(&p[0], -3.0), (&p[1], 0.0), (&heading, 0.0)]);
    ocp.final_([(&p[0], 3.0), (&p[1], 0.0), (&heading, 0.0)]);
    ocp.path(&(p[0].square() + p[1].square()), 1..)
        .named("clear of the disc");
    ocp.guess(&p[1], Guess::Via(vec![(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)]));
    ocp.minimize(tf);
    ocp
}

fn refined() -> SolverOptions {
    SolverOptions {
        refine: true,
        ..SolverOptions::default()
    }
}

#[test]
fn a_prepared_dubins_car_re_solves_at_a_new_speed_without_deriving_again() {
    let tr = Transcription::chebyshev_lobatto(30);
    let mut car = dubins_car(1.0).prepare(&tr, &refined()).unwrap();
    let slow = car.solve().unwrap();
    car.set_parameter("speed", 2.0).unwrap();
    let fast = car.solve().unwrap();
    assert!(slow.status.is_success(), "{:?}", slow.status);
    assert!(fast.status.is_success(), "{:?}", fast.status);
    // Clear of the disc between the knots too (squared distance, m^2).
    assert!(fast.verification.max_violation_dense < 1e-5);
    // The path does not depend on the speed: twice as fast, half the time.
    assert!(
        (slow.tf / fast.tf - 2.0).abs() < 1e-4,
        "{} / {}",
        slow.tf,
        fast.tf
    );
    // Around the disc: longer than the straight 6 m, shorter than the half circle of radius 3.
    assert!(
        slow.tf > 6.0 && slow.tf < 3.0 * std::f64::consts::PI,
        "{}",
        slow.tf
    );
    // Nothing derived again, and the same optimum as a fresh solve at the new speed.
    assert!(
        fast.timings.derivatives_s < 0.01 * slow.timings.derivatives_s,
        "{} vs {}",
        fast.timings.derivatives_s,
        slow.timings.derivatives_s
    );
    let fresh = dubins_car(2.0).solve(&tr, &refined()).unwrap();
    assert!(
        (fresh.tf - fast.tf).abs() < 1e-6 * fresh.tf,
        "{} vs {}",
        fresh.tf,
        fast.tf
    );
    assert!(
        fast.iterations <= fresh.iterations,
        "{} > {}",
        fast.iterations,
        fresh.iterations
    );
}

#[test]
fn unknown_or_optimised_parameters_cannot_be_set() {
    let mut ocp = dubins_car(1.0);
    ocp.parameter("drag");
    let mut car = ocp
        .prepare(
            &Transcription::chebyshev_lobatto(10),
            &SolverOptions::default(),
        )
        .unwrap();
    for name in ["sped", "drag"] {
        let e = car.set_parameter(name, 2.0).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains(name) && msg.contains("speed"), "{msg}");
    }
    for bad in [f64::NAN, f64::INFINITY] {
        let msg = car.set_parameter("speed", bad).unwrap_err().to_string();
        assert!(msg.contains("`speed`") && msg.contains("finite"), "{msg}");
    }
}

#[test]
fn a_waypoint_at_half_time_is_met_exactly_there() {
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
    let sol = ocp
        .solve(
            &Transcription::chebyshev_lobatto(30),
            &SolverOptions::default(),
        )
        .unwrap();
    assert!(sol.status.is_success(), "{:?}", sol.status);
    // Two minimum-energy rest-to-rest cubics x = 3s^2 - 2s^3: cost 2 * 12.
    assert!(
        (sol.objective - 24.0).abs() < 0.01 * 24.0,
        "{}",
        sol.objective
    );
    let x_mid = sol.value("x", 1.0).unwrap();
    assert!((x_mid - 1.0).abs() < 1e-7, "x(1) = {x_mid}");
    // Without the waypoint the car would not move at all.
    assert!(sol.value("x", 0.5).unwrap() > 0.4);
}

#[test]
fn a_state_in_the_mayer_cost_gets_the_error_that_names_the_fix() {
    let mut ocp = Ocp::new("slip");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    ocp.fixed_final_time(1.0);
    ocp.ode(&x, v.clone());
    ocp.ode(&v, u.clone());
    ocp.initial([(&x, 0), (&v, 0)]);
    ocp.minimize(x.clone());
    let e = ocp
        .solve(
            &Transcription::chebyshev_lobatto(10),
            &SolverOptions::default(),
        )
        .unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("final_value(&x)"), "{msg}");
}
