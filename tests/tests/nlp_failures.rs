//! How both solvers fail: infeasible problems report local infeasibility, unbounded ones
//! diverge, and a NaN at a trial point is survived.

use ocp_ad::Expr;
use ocp_nlp::{solve, Algorithm, Options, Status, SymbolicNlp};

const INF: f64 = f64::INFINITY;

fn both() -> [(&'static str, Options); 2] {
    [
        ("interior point", Options::default()),
        (
            "sqp",
            Options {
                algorithm: Algorithm::Sqp,
                ..Options::default()
            },
        ),
    ]
}

#[test]
fn disjoint_disc_and_half_plane_are_locally_infeasible() {
    // x1^2 + x2^2 <= 1 and x1 >= 2: the l1 violation is stationary at (1, 0).
    for (name, opts) in both() {
        let x = Expr::symbols("x", 2);
        let f = &x[0] + &x[1];
        let g = [x[0].powi(2) + x[1].powi(2), x[0].clone()];
        let mut nlp = SymbolicNlp::new(&x, &f, &g)
            .unwrap()
            .with_constraint_bounds(&[-INF, 2.0], &[1.0, INF])
            .unwrap()
            .with_start(&[-0.5, 2.0])
            .unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        assert_eq!(sol.status, Status::LocallyInfeasible, "{name}: {:?}", sol.x);
        assert!(sol.constraint_violation > 0.1, "{name}");
    }
}

#[test]
fn an_equality_without_real_solutions_is_locally_infeasible() {
    // x^2 + 1 = 0 has no real solution; the violation is stationary at x = 0.
    for (name, opts) in both() {
        let x = Expr::symbols("x", 1);
        let f = x[0].powi(2);
        let g = [x[0].powi(2) + 1.0];
        let mut nlp = SymbolicNlp::new(&x, &f, &g)
            .unwrap()
            .with_start(&[3.0])
            .unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        assert_eq!(sol.status, Status::LocallyInfeasible, "{name}: {:?}", sol.x);
        assert!(sol.x[0].abs() < 1e-3, "{name}: {:?}", sol.x);
    }
}

#[test]
fn an_objective_unbounded_below_diverges() {
    // min -x1 - x2 s.t. x1 = x2: the iterates run off along the feasible line.
    for (name, opts) in both() {
        let x = Expr::symbols("x", 2);
        let f = -(&x[0]) - &x[1];
        let g = [&x[0] - &x[1]];
        let mut nlp = SymbolicNlp::new(&x, &f, &g).unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        assert_eq!(sol.status, Status::Diverging, "{name}: {:?}", sol.x);
        assert!(sol.objective < -1e10, "{name}: {}", sol.objective);
    }
}

#[test]
fn a_nan_at_a_trial_point_is_survived() {
    // min x - 2 ln(x) from x = 10: the full Newton step lands at x = -30, where ln is NaN.
    for (name, opts) in both() {
        let x = Expr::symbols("x", 1);
        let f = &x[0] - 2.0 * x[0].ln();
        let mut nlp = SymbolicNlp::new(&x, &f, &[])
            .unwrap()
            .with_start(&[10.0])
            .unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        assert_eq!(sol.status, Status::Solved, "{name}");
        assert!((sol.x[0] - 2.0).abs() < 1e-6, "{name}: {:?}", sol.x);
        assert!(
            (sol.objective - (2.0 - 2.0 * 2f64.ln())).abs() < 1e-10,
            "{name}"
        );
    }
}

#[test]
fn a_nan_in_a_constraint_at_a_trial_point_is_survived() {
    // min (x - 3)^2 + 10 (x - 3) s.t. sqrt(x) >= 1: from x = 4 the full Newton step lands
    // at x = -2, where sqrt is NaN.
    for (name, opts) in both() {
        let x = Expr::symbols("x", 1);
        let f = (&x[0] - 3.0).powi(2) + 10.0 * (&x[0] - 3.0);
        let g = [x[0].sqrt()];
        let mut nlp = SymbolicNlp::new(&x, &f, &g)
            .unwrap()
            .with_constraint_bounds(&[1.0], &[INF])
            .unwrap()
            .with_start(&[4.0])
            .unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        // f' = 2(x - 3) + 10 = 0 at x = -2, outside the domain: the optimum is x = 1.
        assert_eq!(sol.status, Status::Solved, "{name}: {:?}", sol.x);
        assert!((sol.x[0] - 1.0).abs() < 1e-6, "{name}: {:?}", sol.x);
    }
}

#[test]
fn a_nan_at_the_start_is_an_evaluation_error() {
    for (name, opts) in both() {
        let x = Expr::symbols("x", 1);
        let f = x[0].ln();
        let mut nlp = SymbolicNlp::new(&x, &f, &[])
            .unwrap()
            .with_start(&[-1.0])
            .unwrap();
        let sol = solve(&mut nlp, &opts).unwrap();
        assert_eq!(sol.status, Status::EvaluationError, "{name}");
    }
}
