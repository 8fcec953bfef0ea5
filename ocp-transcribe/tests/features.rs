//! Modelling features through a solve: free t0, parameters, boundary constraints in endpoint
//! values, scaling, initial guesses.

mod common;

use common::Brachistochrone;
use ocp_core::{Bounds, Guess, Model, Ocp};
use ocp_nlp::NlpProblem;
use ocp_transcribe::{solve, Grid, Method, SolverOptions, TranscribedNlp, Transcription};

const METHODS: [(Method, usize); 3] = [
    (Method::ChebyshevLobatto, 20),
    (Method::Trapezoidal, 41),
    (Method::HermiteSimpson, 21),
];

#[test]
fn free_initial_time_parameter_and_boundary_constraints() {
    // Rest to rest over a distance given by a parameter p in [1, 1] through a boundary
    // constraint final(x) - initial(x) = p; minimise the duration tf - t0: 2 sqrt(p) = 2.
    let mut ocp = Ocp::new("free_t0");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let p = ocp.parameter("p");
    ocp.bounds(&p, 1.0..=1.0);
    let t0 = ocp.free_initial_time(0.0..=1.0, 0.5);
    let tf = ocp.free_final_time(1.5..=10.0, 3.0);
    ocp.dynamics([&v, &u]);
    ocp.bounds(&u, -1.0..=1.0);
    ocp.initial([(&v, 0.0)]);
    ocp.final_([(&v, 0.0)]);
    let (x0, xf) = (ocp.initial_value(&x), ocp.final_value(&x));
    ocp.boundary(&(&xf - &x0 - &p), 0.0);
    ocp.boundary(&x0, 0.5);
    ocp.minimize(&tf - &t0);
    let m = ocp.build().unwrap();
    for (method, knots) in METHODS {
        let sol = solve(
            &m,
            &Transcription { method, knots },
            &SolverOptions::default(),
        )
        .unwrap();
        assert!(sol.status.is_success(), "{method:?}");
        assert!(
            (sol.tf - sol.t0 - 2.0).abs() < 2e-2,
            "{method:?}: {} {}",
            sol.t0,
            sol.tf
        );
        let xs = &sol.states[0].values;
        assert!((xs[0] - 0.5).abs() < 1e-6 && (xs[xs.len() - 1] - 1.5).abs() < 1e-6);
        assert_eq!(sol.parameters[0].0, "p");
        assert!((sol.parameters[0].1 - 1.0).abs() < 1e-8);
        assert!(sol.times[0] >= 0.0 && sol.times[0] <= 1.0);
    }
}

/// The brachistochrone with a constant guess of the angle and `v` scaled by `scale_v`.
fn brachistochrone(scale_v: f64) -> Model {
    let Brachistochrone {
        mut ocp,
        states: [_, _, v],
        theta,
    } = common::brachistochrone(1.0);
    ocp.guess(&theta, Guess::Constant(1.5));
    ocp.scale(&v, scale_v);
    ocp.build().unwrap()
}

#[test]
fn scaling_does_not_change_the_optimum() {
    let tr = Transcription::chebyshev_lobatto(16);
    let a = solve(&brachistochrone(1.0), &tr, &SolverOptions::default()).unwrap();
    let b = solve(&brachistochrone(6.0), &tr, &SolverOptions::default()).unwrap();
    assert!(a.status.is_success() && b.status.is_success());
    assert!((a.tf - b.tf).abs() < 1e-7, "{} vs {}", a.tf, b.tf);
    // The solution is reported in physical units.
    let va = a.states[2].values.last().unwrap();
    let vb = b.states[2].values.last().unwrap();
    assert!((va - vb).abs() < 1e-5);
}

#[test]
fn initial_guesses_reach_the_nlp_start() {
    let mut ocp = Ocp::new("guesses");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    ocp.fixed_final_time(2.0);
    ocp.dynamics([&v, &u]);
    ocp.initial([(&x, 0.0)]);
    ocp.final_([(&x, 4.0)]);
    ocp.bounds(&u, -1.0..=1.0);
    ocp.guess(&v, Guess::Via(vec![(0.0, 0.0), (0.5, 2.0), (1.0, 0.0)]));
    ocp.guess(&u, Guess::Linear(3.0, -3.0));
    let m = ocp.build().unwrap();
    let grid = Grid::new(Method::Trapezoidal, 5).unwrap();
    let nlp = TranscribedNlp::new(&m, grid, &[], None).unwrap();
    let mut x0 = vec![0.0; nlp.n()];
    nlp.initial_point(&mut x0);
    let l = nlp.layout;
    let at = |j: usize, k: usize| x0[l.col(j, k)];
    // x: linear between the fixed ends; v: through the via points; u: linear, clipped to bounds.
    assert_eq!([at(0, 0), at(2, 0), at(4, 0)], [0.0, 2.0, 4.0]);
    assert_eq!(
        [at(0, 1), at(1, 1), at(2, 1), at(4, 1)],
        [0.0, 1.0, 2.0, 0.0]
    );
    assert_eq!([at(0, 2), at(2, 2), at(3, 2)], [1.0, 0.0, -1.0]);
    // And bounds at the ends come from initial/final.
    let (mut xl, mut xu) = (vec![0.0; nlp.n()], vec![0.0; nlp.n()]);
    let (mut gl, mut gu) = (vec![0.0; nlp.m()], vec![0.0; nlp.m()]);
    nlp.bounds(&mut xl, &mut xu, &mut gl, &mut gu);
    assert_eq!((xl[l.col(4, 0)], xu[l.col(4, 0)]), (4.0, 4.0));
    assert_eq!(
        Bounds::new(xl[l.col(2, 2)], xu[l.col(2, 2)]),
        Bounds::new(-1.0, 1.0)
    );
}

#[test]
fn a_previous_solution_as_a_guess() {
    let m = brachistochrone(1.0);
    let coarse = solve(
        &m,
        &Transcription::trapezoidal(11),
        &SolverOptions::default(),
    )
    .unwrap();
    let (t, th) = coarse.sample("theta", 50).unwrap();
    let Brachistochrone {
        mut ocp,
        states,
        theta,
    } = common::brachistochrone(coarse.tf);
    ocp.guess(&theta, Guess::Samples { t, v: th });
    for (sym, name) in states.iter().zip(["x", "y", "v"]) {
        let (t, vals) = coarse.sample(name, 50).unwrap();
        ocp.guess(sym, Guess::Samples { t, v: vals });
    }
    let warm = solve(
        &ocp.build().unwrap(),
        &Transcription::chebyshev_lobatto(16),
        &SolverOptions::default(),
    )
    .unwrap();
    let cold = solve(
        &m,
        &Transcription::chebyshev_lobatto(16),
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(warm.status.is_success());
    assert!((warm.tf - cold.tf).abs() < 1e-7);
    assert!(
        warm.iterations <= cold.iterations,
        "{} vs {}",
        warm.iterations,
        cold.iterations
    );
}
