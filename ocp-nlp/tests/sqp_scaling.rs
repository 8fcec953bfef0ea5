//! The SQP solver on badly scaled problems: HS106 (a heat-exchanger design, constraint
//! coefficients from 2.5e-3 to 1.25e6, variables from 10 to 1e4) with the constants in the
//! constraint bodies, as Hock and Schittkowski state it. Its QPs stalled in clarabel before
//! the SQP scaled their rows (tests/ampl_solve.rs has the .nl form with the constants in
//! the bounds).

#[path = "common/sym.rs"]
mod sym;

use ocp_nlp::{Algorithm, Options, Status};

#[test]
fn hs106_with_the_constants_in_the_bodies_reaches_its_optimum() {
    let mut p = sym::hs106();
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
