//! The interior-point method always returns: every loop (main, restoration, inertia
//! corrections, line-search cuts) ends with a status within the iteration budget.

mod common;

use std::time::{Duration, Instant};

use common::*;
use ocp_nlp::ampl::{read_nl, ReadOptions};
use ocp_nlp::{EvalError, Options, Status};

/// `min ln(x)`, x free, from x = 1 (the objective falls without bound as x -> 0+).
fn log_objective() -> Dense {
    let bad = || EvalError("ln of a non-positive number".into());
    Dense::unconstrained(
        1,
        vec![1.0],
        Box::new(move |x| {
            if x[0] > 0.0 {
                Ok(x[0].ln())
            } else {
                Err(bad())
            }
        }),
        Box::new(|x, g| {
            g[0] = 1.0 / x[0];
            Ok(())
        }),
        Box::new(|x, s, _, v| {
            v[0] = -s / (x[0] * x[0]);
            Ok(())
        }),
    )
}

fn assert_honest(sol: &ocp_nlp::Solution, started: Instant) {
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "took {:?}",
        started.elapsed()
    );
    assert!(
        matches!(sol.status, Status::Diverging | Status::MaxIterations),
        "{:?}",
        sol.status
    );
    // The best iterate: the lowest objective reached, not the start.
    assert!(sol.x[0] > 0.0 && sol.x[0] < 1e-3, "{:?}", sol.x);
    assert!(sol.objective < -10.0, "{}", sol.objective);
}

#[test]
fn log_objective_terminates_with_an_honest_status() {
    let mut p = log_objective();
    let started = Instant::now();
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    assert_honest(&sol, started);
    assert!(sol.stats.iterations <= Options::default().max_iter);
}

/// The same problem as a two-line Pyomo model writes it.
const LN_X_NL: &str = "g3 1 1 0\t# problem lnx
 1 0 1 0 0 \t# vars, constraints, objectives, ranges, eqns
 0 1 0 0 0 0\t# nonlinear constrs, objs; ccons: lin, nonlin, nd, nzlb
 0 0\t# network constraints: nonlinear, linear
 0 1 0 \t# nonlinear vars in constraints, objectives, both
 0 0 0 1\t# linear network variables; functions; arith, flags
 0 0 0 0 0 \t# discrete variables: binary, integer, nonlinear (b,c,o)
 0 1 \t# nonzeros in Jacobian, obj. gradient
 0 0\t# max name lengths: constraints, variables
 0 0 0 0 0\t# common exprs: b,c,o,c1,o1
O0 0
o43
v0
x1
0 1
b
3
G0 1
0 0
";

#[test]
fn log_objective_from_nl_terminates() {
    let model = read_nl(LN_X_NL.as_bytes(), &ReadOptions::default()).unwrap();
    let mut nlp = model.to_nlp(1).unwrap();
    let started = Instant::now();
    let sol = ocp_nlp::solve(&mut nlp, &Options::default()).unwrap();
    assert_honest(&sol, started);
}

#[test]
fn log_objective_respects_a_small_iteration_limit() {
    let opts = Options {
        max_iter: 5,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut log_objective(), &opts).unwrap();
    assert_eq!(sol.status, Status::MaxIterations);
    assert_eq!(sol.stats.iterations, 5);
}

/// Every trial point fails to evaluate (only the start evaluates): the line search cuts the
/// step a bounded number of times and the solve ends with a failure status, in seconds.
#[test]
fn a_line_search_that_never_finds_a_point_is_bounded() {
    let bad = || EvalError("outside the domain".into());
    let mut p = Dense::unconstrained(
        1,
        vec![1.0],
        Box::new(move |x| if x[0] == 1.0 { Ok(x[0]) } else { Err(bad()) }),
        Box::new(|_, g| {
            g[0] = 1.0;
            Ok(())
        }),
        Box::new(|_, _, _, v| {
            v[0] = 1.0;
            Ok(())
        }),
    );
    let started = Instant::now();
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    assert!(started.elapsed() < Duration::from_secs(5));
    assert_eq!(sol.status, Status::MaxIterations);
    assert!(sol.stats.iterations <= Options::default().max_iter);
}

#[test]
fn log_objective_terminates_under_sqp() {
    let opts = Options {
        algorithm: ocp_nlp::Algorithm::Sqp,
        ..Options::default()
    };
    let started = Instant::now();
    let sol = ocp_nlp::solve(&mut log_objective(), &opts).unwrap();
    assert!(started.elapsed() < Duration::from_secs(5));
    assert!(!sol.status.is_success(), "{:?}", sol.status);
}
