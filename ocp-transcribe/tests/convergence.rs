//! Convergence orders on a smooth problem: min 1/2 int_0^1 (x^2 + u^2), x' = u, x(0) = 1,
//! J* = tanh(1)/2. Pseudospectral converges exponentially in N, trapezoidal at order 2,
//! Hermite–Simpson at order 4.

use ocp_core::{load, Model};
use ocp_transcribe::{solve, Method, SolverOptions, Transcription};

fn model() -> Model {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/problems/lq_smooth.toml");
    load(&p).unwrap().ocp.build().unwrap()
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

#[test]
fn pseudospectral_converges_exponentially() {
    let m = model();
    let e: Vec<f64> = [3, 5, 7, 9]
        .iter()
        .map(|&n| error(&m, Method::ChebyshevLobatto, n))
        .collect();
    for w in e.windows(2) {
        assert!(w[1] < 0.02 * w[0] || w[1] < 1e-12, "{e:?}");
    }
    assert!(e[3] < 1e-10, "{e:?}");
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
