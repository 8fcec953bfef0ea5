#![allow(clippy::needless_range_loop)]
//! The interior-point solver on small hand-written problems with known optima.

mod common;

use common::*;
use ocp_nlp::{LinearSolverChoice, MuStrategy, Options, Status};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

#[test]
fn hs071_reaches_the_published_optimum_with_ipopt_multipliers() {
    let mut p = hs071();
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report(
        "hs071_reaches_the_published_optimum_with_ipopt_multipliers",
        &sol,
    );
    assert_eq!(sol.status, Status::Solved);
    assert!(
        close(sol.objective, 17.014017289, 1e-8),
        "{}",
        sol.objective
    );
    let x_star = [1.0, 4.74299963, 3.82114998, 1.37940829];
    for j in 0..4 {
        assert!((sol.x[j] - x_star[j]).abs() < 1e-6, "{:?}", sol.x);
    }
    // Ipopt reports lambda = (-0.552294, 0.161469) and z_L[0] = 1.08787.
    assert!(
        (sol.lambda[0] + 0.55229366).abs() < 1e-6,
        "{:?}",
        sol.lambda
    );
    assert!((sol.lambda[1] - 0.16146856).abs() < 1e-6);
    assert!((sol.z_l[0] - 1.08787121).abs() < 1e-6);
    // Bounds are relaxed by bound_relax_factor = 1e-8 (relative), as in Ipopt.
    assert!(
        sol.constraint_violation < 1e-6,
        "{}",
        sol.constraint_violation
    );
    assert!(
        sol.stats.iterations <= 12,
        "{} iterations",
        sol.stats.iterations
    );
    assert!(sol.stats.n_hess >= sol.stats.iterations);
}

#[test]
fn hs071_with_every_linear_solver_and_mu_strategy() {
    for ls in [
        LinearSolverChoice::SparseLdlt,
        LinearSolverChoice::SparseLblt,
        LinearSolverChoice::DenseBunchKaufman,
    ] {
        for mu in [MuStrategy::Monotone, MuStrategy::Adaptive] {
            let opts = Options {
                linear_solver: ls,
                mu_strategy: mu,
                ..Options::default()
            };
            let sol = ocp_nlp::solve(&mut hs071(), &opts).unwrap();
            report("hs071_with_every_linear_solver_and_mu_strategy", &sol);
            assert_eq!(sol.status, Status::Solved, "{ls:?} {mu:?}");
            assert!(close(sol.objective, 17.014017289, 1e-8), "{ls:?} {mu:?}");
        }
    }
}

#[test]
fn rosenbrock_unconstrained_needs_inertia_correction() {
    let sol = ocp_nlp::solve(&mut rosenbrock(), &Options::default()).unwrap();
    report("rosenbrock_unconstrained_needs_inertia_correction", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!(
        (sol.x[0] - 1.0).abs() < 1e-6 && (sol.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        sol.x
    );
    assert!(sol.objective < 1e-12);
    // Ipopt 3.14 (CasADi) takes 21 iterations from the same start.
    assert!(sol.stats.iterations <= 25, "{}", sol.stats.iterations);
}

/// min 0.5 |x - a|^2 over the box [0, 1]^n with a outside the box in some coordinates:
/// the solution is the projection of a, the multipliers the clipped gradient.
#[test]
fn bound_constrained_qp_gives_the_projection() {
    let a = [2.0, -1.0, 0.5, 1.5, -0.25];
    let n = a.len();
    let mut p = Dense::unconstrained(
        n,
        vec![0.5; n],
        Box::new(move |x| Ok(0.5 * x.iter().zip(&a).map(|(x, a)| (x - a).powi(2)).sum::<f64>())),
        Box::new(move |x, g| {
            for j in 0..n {
                g[j] = x[j] - a[j];
            }
            Ok(())
        }),
        Box::new(move |_, s, _, v| {
            v.fill(0.0);
            for j in 0..n {
                v[tri(j, j)] = s;
            }
            Ok(())
        }),
    );
    p.x_l = vec![0.0; n];
    p.x_u = vec![1.0; n];
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("bound_constrained_qp_gives_the_projection", &sol);
    assert_eq!(sol.status, Status::Solved);
    for j in 0..n {
        let proj = a[j].clamp(0.0, 1.0);
        assert!((sol.x[j] - proj).abs() < 1e-7, "{:?}", sol.x);
        // z_l - z_u = x - a at the solution
        let zl = (proj - a[j]).max(0.0);
        let zu = (a[j] - proj).max(0.0);
        assert!((sol.z_l[j] - zl).abs() < 1e-6 && (sol.z_u[j] - zu).abs() < 1e-6);
    }
}

/// min x1 + x2 s.t. x1^2 + x2^2 = 2: optimum (-1, -1), lambda = 1/2.
#[test]
fn equality_constrained_circle() {
    let mut p = Dense {
        n: 2,
        m: 1,
        x_l: vec![f64::NEG_INFINITY; 2],
        x_u: vec![f64::INFINITY; 2],
        g_l: vec![2.0],
        g_u: vec![2.0],
        x0: vec![2.0, 0.5],
        f: Box::new(|x| Ok(x[0] + x[1])),
        grad: Box::new(|_, g| {
            g.fill(1.0);
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[0] + x[1] * x[1];
            Ok(())
        }),
        jac: Box::new(|x, v| {
            v[0] = 2.0 * x[0];
            v[1] = 2.0 * x[1];
            Ok(())
        }),
        hess: Box::new(|_, _, l, v| {
            v[0] = 2.0 * l[0];
            v[1] = 0.0;
            v[2] = 2.0 * l[0];
            Ok(())
        }),
        iterations_seen: 0,
    };
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("equality_constrained_circle", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!(
        (sol.x[0] + 1.0).abs() < 1e-7 && (sol.x[1] + 1.0).abs() < 1e-7,
        "{:?}",
        sol.x
    );
    assert!((sol.lambda[0] - 0.5).abs() < 1e-7);
    // Ipopt 3.14: 9 iterations.
    assert!(sol.stats.iterations <= 11, "{}", sol.stats.iterations);
    assert!(p.iterations_seen == sol.stats.iterations);
}

#[test]
fn fixed_variables_are_parameters_with_multipliers() {
    // HS071 with x4 fixed at its optimal value: same optimum; the fixed variable's
    // multiplier is the Lagrangian gradient there.
    let mut p = hs071();
    p.x_l[3] = 1.37940829;
    p.x_u[3] = 1.37940829;
    p.x0[3] = 1.37940829;
    let sol = ocp_nlp::solve(&mut p, &Options::default()).unwrap();
    report("fixed_variables_are_parameters_with_multipliers", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!(
        close(sol.objective, 17.014017289, 1e-7),
        "{}",
        sol.objective
    );
    assert_eq!(sol.x[3], 1.37940829);
}
