//! The SQP solver on badly scaled problems: HS106 (a heat-exchanger design, constraint
//! coefficients from 2.5e-3 to 1.25e6, variables from 10 to 1e4) with the constants in the
//! constraint bodies, as Hock and Schittkowski state it. Its QPs stalled in clarabel before
//! the SQP scaled their rows (tests/ampl_solve.rs has the .nl form with the constants in
//! the bounds).

#[path = "common/sym.rs"]
mod sym;

use ocp_ad::Expr;
use ocp_nlp::{Algorithm, Options, Status};
use sym::Sym;

#[test]
fn hs106_with_the_constants_in_the_bodies_reaches_its_optimum() {
    let x: Vec<Expr> = (0..8)
        .map(|i| Expr::symbol(&format!("x{}", i + 1)))
        .collect();
    let f = &x[0] + &x[1] + &x[2];
    let g = [
        1.0 - 0.0025 * (&x[3] + &x[5]),
        1.0 - 0.0025 * (&x[4] + &x[6] - &x[3]),
        1.0 - 0.01 * (&x[7] - &x[4]),
        &x[0] * &x[5] - 833.33252 * &x[3] - 100.0 * &x[0] + 83333.333,
        &x[1] * &x[6] - 1250.0 * &x[4] - &x[1] * &x[3] + 1250.0 * &x[3],
        &x[2] * &x[7] - 1250000.0 - &x[2] * &x[4] + 2500.0 * &x[4],
    ];
    let x0 = vec![5000.0, 5000.0, 5000.0, 200.0, 350.0, 150.0, 225.0, 425.0];
    let mut p = Sym::new(&x, &f, &g, vec![0.0; 6], vec![f64::INFINITY; 6], x0);
    p.x_l = vec![100.0, 1000.0, 1000.0, 10.0, 10.0, 10.0, 10.0, 10.0];
    p.x_u = vec![1e4, 1e4, 1e4, 1e3, 1e3, 1e3, 1e3, 1e3];
    let opts = Options {
        algorithm: Algorithm::Sqp,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut p, &opts).unwrap();
    assert_eq!(sol.status, Status::Solved);
    // The optimum recorded for the .nl fixtures (tests/data/nl/expected.json).
    let f_star = 7049.24802052;
    assert!(
        (sol.objective - f_star).abs() <= 1e-7 * f_star,
        "f = {}",
        sol.objective
    );
    assert!(
        sol.constraint_violation <= 1e-6,
        "{}",
        sol.constraint_violation
    );
    eprintln!("hs106 (bodies): sqp {} iterations", sol.stats.iterations);
    // 16 with the weighted merit; 94 when one penalty weighed all rows alike (Ipopt: 17).
    assert!(
        sol.stats.iterations <= 30,
        "{} iterations",
        sol.stats.iterations
    );
}
