//! Warm starts at the barrier parameter of the warm point (`WarmStartMu::Complementarity`)
//! against Ipopt's rule (`mu_init` as given): the same optima, far fewer iterations from a
//! previous optimum and from that of a nearby problem.

mod common;

use common::*;
use ocp_nlp::{Options, Solution, Status, WarmStart, WarmStartMu};

fn warm_of(sol: &Solution) -> WarmStart {
    WarmStart {
        x: sol.x.clone(),
        lambda: sol.lambda.clone(),
        z_l: sol.z_l.clone(),
        z_u: sol.z_u.clone(),
    }
}

fn with_rule(rule: WarmStartMu) -> Options {
    Options {
        warm_start_mu: rule,
        ..Options::default()
    }
}

/// HS071 with the equality `sum x_i^2 = r`.
fn hs071_radius(r: f64) -> Dense {
    let mut p = hs071();
    p.g_l[1] = r;
    p.g_u[1] = r;
    p
}

#[test]
fn a_warm_start_from_the_optimum_stops_at_once() {
    let cold = ocp_nlp::solve(&mut hs071(), &Options::default()).unwrap();
    assert_eq!(cold.status, Status::Solved);
    let warm = warm_of(&cold);
    let ours = with_rule(WarmStartMu::Complementarity);
    let sol = ocp_nlp::solve_warm(&mut hs071(), &ours, &warm).unwrap();
    report("a_warm_start_from_the_optimum_stops_at_once", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!(
        (sol.objective - 17.0140172891563).abs() < 1e-7,
        "{}",
        sol.objective
    );
    assert!(
        sol.stats.iterations <= 2,
        "{} iterations",
        sol.stats.iterations
    );
    let ipopt = with_rule(WarmStartMu::MuInit);
    let old = ocp_nlp::solve_warm(&mut hs071(), &ipopt, &warm).unwrap();
    assert_eq!(old.status, Status::Solved);
    assert!(
        sol.stats.iterations < old.stats.iterations,
        "matched mu {} vs mu_init {}",
        sol.stats.iterations,
        old.stats.iterations
    );
}

#[test]
fn a_warm_start_of_a_nearby_problem_reaches_its_optimum_in_fewer_iterations() {
    let first = ocp_nlp::solve(&mut hs071(), &Options::default()).unwrap();
    let warm = warm_of(&first);
    for r in [40.2, 41.0] {
        let cold = ocp_nlp::solve(&mut hs071_radius(r), &Options::default()).unwrap();
        assert_eq!(cold.status, Status::Solved);
        let ours = with_rule(WarmStartMu::Complementarity);
        let sol = ocp_nlp::solve_warm(&mut hs071_radius(r), &ours, &warm).unwrap();
        report("nearby problem", &sol);
        assert_eq!(sol.status, Status::Solved);
        assert!(
            (sol.objective - cold.objective).abs() < 1e-7,
            "r = {r}: warm {} cold {}",
            sol.objective,
            cold.objective
        );
        for (a, b) in sol.x.iter().zip(&cold.x) {
            assert!(
                (a - b).abs() < 1e-5,
                "r = {r}: x {:?} vs {:?}",
                sol.x,
                cold.x
            );
        }
        let ipopt = with_rule(WarmStartMu::MuInit);
        let old = ocp_nlp::solve_warm(&mut hs071_radius(r), &ipopt, &warm).unwrap();
        assert!(
            sol.stats.iterations < old.stats.iterations.min(cold.stats.iterations),
            "r = {r}: matched mu {} vs mu_init {} and cold {}",
            sol.stats.iterations,
            old.stats.iterations,
            cold.stats.iterations
        );
    }
}

#[test]
fn a_warm_start_without_multipliers_solves_as_a_cold_start_and_a_bad_rule_is_named() {
    let cold = ocp_nlp::solve(&mut hs071(), &Options::default()).unwrap();
    let warm = WarmStart {
        x: vec![1.0, 5.0, 5.0, 1.0],
        lambda: vec![0.0, 0.0],
        z_l: vec![0.0; 4],
        z_u: vec![0.0; 4],
    };
    let sol = ocp_nlp::solve_warm(&mut hs071(), &Options::default(), &warm).unwrap();
    report("no multipliers", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!(
        (sol.objective - cold.objective).abs() < 1e-7,
        "{}",
        sol.objective
    );
    let parsed: Result<Options, _> = serde_json::from_str(r#"{"warm_start_mu": "central"}"#);
    let err = parsed.unwrap_err().to_string();
    assert!(
        err.contains("mu_init") && err.contains("complementarity"),
        "{err}"
    );
}
