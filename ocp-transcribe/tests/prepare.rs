//! The builder API's transcription side: fixed parameters and prepared re-solves, constraints
//! at a point of the horizon, options validated by the library, a non-finite initial guess.

mod common;

use common::{double_integrator, DoubleIntegrator};
use ocp_transcribe::prelude::*;

/// The minimum-time double integrator to `x(tf) = reach`, `reach` a fixed parameter:
/// `tf = 2 sqrt(reach)`.
fn reach(value: f64) -> Ocp {
    let mut ocp = Ocp::new("reach");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let reach = ocp.fixed_parameter("reach", value);
    let tf = ocp.free_final_time(0.1..=10.0, 2.0);
    ocp.ode(&x, v.clone());
    ocp.ode(&v, u.clone());
    ocp.bounds(&u, -1..=1);
    ocp.initial([(&x, 0.0), (&v, 0.0)]);
    ocp.final_([(&v, 0.0)]);
    // Through the path constraint and the boundary function both.
    ocp.path(&(&x - 1.5 * &reach), ..=0.0);
    let xf = ocp.final_value(&x);
    ocp.boundary(&(&xf - &reach), 0.0);
    ocp.minimize(tf);
    ocp
}

#[test]
fn a_prepared_solve_re_solves_a_new_fixed_parameter_without_deriving_again() {
    let tr = Transcription::chebyshev_lobatto(20);
    for refine in [false, true] {
        let opts = SolverOptions {
            refine,
            tolerance: 1e-3,
            ..SolverOptions::default()
        };
        let mut s = reach(1.0).prepare(&tr, &opts).unwrap();
        let first = s.solve().unwrap();
        s.set_parameter("reach", 2.25).unwrap();
        let second = s.solve().unwrap();
        let fresh = reach(2.25).solve(&tr, &opts).unwrap();
        for sol in [&first, &second, &fresh] {
            assert!(sol.status.is_success(), "{:?}", sol.status);
        }
        assert!((first.tf - 2.0).abs() < 2e-2, "{}", first.tf);
        assert!((second.tf - 3.0).abs() < 3e-2, "{}", second.tf);
        assert!(
            (second.objective - fresh.objective).abs() < 1e-6 * fresh.objective,
            "{} vs {}",
            second.objective,
            fresh.objective
        );
        assert!(
            second.timings.derivatives_s < 0.01 * first.timings.derivatives_s,
            "{} vs {}",
            second.timings.derivatives_s,
            first.timings.derivatives_s
        );
        assert!(
            second.iterations <= fresh.iterations,
            "refine {refine}: {} vs {}",
            second.iterations,
            fresh.iterations
        );
    }
}

#[test]
fn only_fixed_parameters_can_be_set() {
    let mut ocp = reach(1.0);
    ocp.parameter("mass");
    let mut s = ocp
        .prepare(&Transcription::trapezoidal(11), &SolverOptions::default())
        .unwrap();
    for (name, optimised) in [("rech", false), ("mass", true)] {
        match s.set_parameter(name, 1.0).unwrap_err() {
            TranscribeError::NotAFixedParameter {
                name: n,
                optimised: o,
                fixed,
            } => {
                assert_eq!((n.as_str(), o), (name, optimised));
                assert_eq!(fixed, ["reach"]);
            }
            e => panic!("{e}"),
        }
    }
}

#[test]
fn a_point_constraint_holds_at_its_fraction_of_a_free_horizon() {
    // Minimum time with |u| <= 1 and v = 0.25 at a third of the horizon.
    for (method, knots) in [
        (Method::ChebyshevLobatto, 20),
        (Method::Trapezoidal, 31),
        (Method::HermiteSimpson, 16),
    ] {
        let DoubleIntegrator { mut ocp, v, .. } = double_integrator("via");
        ocp.point(1.0 / 3.0, &v, 0.25);
        let sol = ocp
            .solve(&Transcription { method, knots }, &SolverOptions::default())
            .unwrap();
        assert!(sol.status.is_success(), "{method:?}: {:?}", sol.status);
        let at = sol.value("v", sol.t0 + (sol.tf - sol.t0) / 3.0).unwrap();
        assert!((at - 0.25).abs() < 1e-7, "{method:?}: v = {at}");
        assert!(sol.verification.max_violation_knots < 1e-6);
    }
}

#[test]
fn invalid_options_are_rejected_by_the_library() {
    let m = double_integrator("di").ocp.build().unwrap();
    let tr = Transcription::chebyshev_lobatto(10);
    let bad = [
        (
            SolverOptions {
                tolerance: 0.0,
                ..SolverOptions::default()
            },
            "tolerance",
        ),
        (
            SolverOptions {
                bound_peak_fraction: 1.5,
                ..SolverOptions::default()
            },
            "bound_peak_fraction",
        ),
        (
            SolverOptions {
                dense_factor: 0,
                ..SolverOptions::default()
            },
            "dense_factor",
        ),
    ];
    for (opts, option) in bad {
        match ocp_transcribe::solve(&m, &tr, &opts).unwrap_err() {
            TranscribeError::Options(e) => assert_eq!(e.option(), option, "{e}"),
            e => panic!("{e}"),
        }
    }
}

#[test]
fn a_non_finite_guess_names_the_equation_and_the_time() {
    let mut ocp = Ocp::new("singular");
    let x = ocp.state("x");
    let u = ocp.control("u");
    ocp.fixed_final_time(1.0);
    ocp.ode(&x, &u / &x);
    ocp.initial([(&x, 0.0)]);
    ocp.minimize_integral(u.square());
    let e = ocp
        .solve(
            &Transcription::chebyshev_lobatto(8),
            &SolverOptions::default(),
        )
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(e, TranscribeError::NotFiniteAtGuess { t, .. } if t == 0.0),
        "{msg}"
    );
    assert!(msg.contains("dynamics of `x`"), "{msg}");
}
