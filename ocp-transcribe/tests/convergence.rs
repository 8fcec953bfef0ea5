//! Convergence orders on a smooth problem: min 1/2 int_0^1 (x^2 + u^2), x' = u, x(0) = 1,
//! J* = tanh(1)/2. Pseudospectral converges exponentially in N, trapezoidal at order 2,
//! Hermite–Simpson at order 4.

mod common;

use ocp_core::{Model, Ocp};
use ocp_transcribe::{solve, Method, SolverOptions, Transcription};

fn model() -> Model {
    common::problem("lq_smooth.toml")
}

fn error(m: &Model, method: Method, knots: usize) -> f64 {
    let mut opts = SolverOptions::default();
    opts.nlp.tol = 1e-12;
    let sol = solve(m, &Transcription { method, knots }, &opts).unwrap();
    assert!(
        sol.status.is_success(),
        "{method:?} {knots}: {:?}",
        sol.status
    );
    (sol.objective - 1f64.tanh() / 2.0).abs()
}

/// The same problem with the cost as a state (`z' = (x^2 + u^2)/2`, minimise `z(1)`).
fn mayer_model() -> Model {
    let mut ocp = Ocp::new("lq_mayer");
    let [x, z] = ocp.states(["x", "z"]);
    let u = ocp.control("u");
    ocp.fixed_final_time(1.0);
    ocp.dynamics([u.clone(), 0.5 * (x.square() + u.square())]);
    ocp.initial([(&x, 1.0), (&z, 0.0)]);
    let zf = ocp.final_value(&z);
    ocp.minimize(zf);
    ocp.build().unwrap()
}

#[test]
fn pseudospectral_converges_exponentially() {
    // Measured: 3.9e-2, 1.0e-5, 7.3e-9, 7.7e-12 for N + 1 = 3, 5, 7, 9.
    let m = mayer_model();
    let e: Vec<f64> = [3, 5, 7, 9]
        .iter()
        .map(|&n| error(&m, Method::ChebyshevLobatto, n))
        .collect();
    for w in e.windows(2) {
        assert!(w[1] < 1e-2 * w[0], "{e:?}");
    }
    assert!(e[3] < 1e-10, "{e:?}");
}

#[test]
fn pseudospectral_with_clenshaw_curtis_running_cost() {
    // The thesis' quadrature (5.22) of the running cost: Clenshaw-Curtis is exact to degree N
    // only, which costs spectral accuracy once the error is below ~1e-8 (measured: 6.6e-4,
    // 5.5e-6, 6.4e-8, 7.3e-9, 1.6e-9 for N + 1 = 3, 5, 7, 9, 11; about N^-6 beyond 9).
    let m = model();
    let e: Vec<f64> = [3, 5, 7, 11]
        .iter()
        .map(|&n| error(&m, Method::ChebyshevLobatto, n))
        .collect();
    assert!(e[1] < 1e-2 * e[0] && e[2] < 1e-1 * e[1], "{e:?}");
    assert!(e[3] < 5e-9, "{e:?}");
}

#[test]
fn trapezoidal_is_second_order() {
    let m = model();
    let e: Vec<f64> = [11, 21, 41]
        .iter()
        .map(|&n| error(&m, Method::Trapezoidal, n))
        .collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 2.0).abs() < 0.2, "order {order}: {e:?}");
    }
}

#[test]
fn hermite_simpson_is_fourth_order() {
    let m = model();
    let e: Vec<f64> = [3, 5, 9]
        .iter()
        .map(|&n| error(&m, Method::HermiteSimpson, n))
        .collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 4.0).abs() < 0.4, "order {order}: {e:?}");
    }
}

#[test]
fn pseudospectral_with_the_running_cost_as_a_state_converges_exponentially() {
    let m = model();
    let e: Vec<f64> = [3, 5, 7, 9]
        .iter()
        .map(|&n| {
            let mut opts = SolverOptions {
                running_cost: ocp_transcribe::RunningCost::State,
                ..SolverOptions::default()
            };
            opts.nlp.tol = 1e-12;
            let sol = solve(&m, &Transcription::chebyshev_lobatto(n), &opts).unwrap();
            assert!(sol.status.is_success());
            assert_eq!(sol.states.last().unwrap().name, "running_cost");
            (sol.objective - 1f64.tanh() / 2.0).abs()
        })
        .collect();
    for w in e.windows(2) {
        assert!(w[1] < 1e-2 * w[0], "{e:?}");
    }
    assert!(e[3] < 1e-10, "{e:?}");
}
