//! Harder classical problems (degenerate, badly scaled, singular Hessians) built with
//! ocp-ad, each against its published optimum and Ipopt 3.14's iteration count (CasADi).
#![allow(clippy::needless_range_loop)]

mod common;
#[path = "common/sym.rs"]
mod sym;

use ocp_ad::Expr;
use ocp_nlp::{Options, Status};
use sym::Sym;

const INF: f64 = f64::INFINITY;

fn vars(n: usize) -> Vec<Expr> {
    (0..n)
        .map(|i| Expr::symbol(&format!("x{}", i + 1)))
        .collect()
}

fn opts() -> Options {
    Options {
        print_level: if std::env::var("OCP_NLP_LOG").is_ok() {
            5
        } else {
            0
        },
        mu_strategy: if std::env::var("OCP_NLP_ADAPTIVE").is_ok() {
            ocp_nlp::MuStrategy::Adaptive
        } else {
            ocp_nlp::MuStrategy::Monotone
        },
        ..Options::default()
    }
}

/// Solves, checks the optimum (relative 1e-6) and that iterations stay within 1.5x + 3 of
/// Ipopt's.
fn check(name: &str, mut p: Sym, f_star: f64, ipopt_iters: usize) {
    let sol = ocp_nlp::solve(&mut p, &opts()).unwrap();
    common::report(name, &sol);
    assert!(sol.status.is_success(), "{name}: {:?}", sol.status);
    assert!(
        (sol.objective - f_star).abs() <= 1e-6 * (1.0 + f_star.abs()),
        "{name}: f = {} vs {f_star}",
        sol.objective
    );
    assert!(
        sol.stats.iterations <= ipopt_iters * 3 / 2 + 3,
        "{name}: {} iterations vs Ipopt's {ipopt_iters}",
        sol.stats.iterations
    );
}

#[test]
fn hs006() {
    let x = vars(2);
    let f = (1.0 - &x[0]).square();
    let g = [10.0 * (&x[1] - x[0].square())];
    check(
        "hs006",
        Sym::new(&x, &f, &g, vec![0.0], vec![0.0], vec![-1.2, 1.0]),
        0.0,
        5,
    );
}

#[test]
fn hs013_solution_is_not_a_kkt_point() {
    let x = vars(2);
    let f = (&x[0] - 2.0).square() + x[1].square();
    let g = [(1.0 - &x[0]).powi(3) - &x[1]];
    let mut p = Sym::new(&x, &f, &g, vec![0.0], vec![INF], vec![-2.0, -2.0]);
    p.x_l = vec![0.0, 0.0];
    // The minimiser (1, 0) violates LICQ (no multipliers exist); interior methods approach
    // it slowly: Ipopt 3.14 stops after 55 iterations at f = 0.99458.
    let sol = ocp_nlp::solve(&mut p, &opts()).unwrap();
    common::report("hs013", &sol);
    assert!(sol.status.is_success(), "{:?}", sol.status);
    assert!((sol.objective - 1.0).abs() < 1e-2, "{}", sol.objective);
    assert!(sol.stats.iterations <= 100);
}

#[test]
fn hs026_singular_hessian_at_the_solution() {
    let x = vars(3);
    let f = (&x[0] - &x[1]).square() + (&x[1] - &x[2]).powi(4);
    let g = [(1.0 + x[1].square()) * &x[0] + x[2].powi(4) - 3.0];
    let sol_p = Sym::new(&x, &f, &g, vec![0.0], vec![0.0], vec![-2.6, 2.0, 2.0]);
    let mut p = sol_p;
    let sol = ocp_nlp::solve(&mut p, &opts()).unwrap();
    common::report("hs026", &sol);
    assert!(sol.status.is_success());
    assert!(sol.objective < 1e-8, "{}", sol.objective);
}

#[test]
fn hs039() {
    let x = vars(4);
    let f = -x[0].clone();
    let g = [
        &x[1] - x[0].powi(3) - x[2].square(),
        x[0].square() - &x[1] - x[3].square(),
    ];
    check(
        "hs039",
        Sym::new(&x, &f, &g, vec![0.0; 2], vec![0.0; 2], vec![2.0; 4]),
        -1.0,
        13,
    );
}

#[test]
fn hs040() {
    let x = vars(4);
    let f = -(&x[0] * &x[1] * &x[2] * &x[3]);
    let g = [
        x[0].powi(3) + x[1].square() - 1.0,
        x[0].square() * &x[3] - &x[2],
        x[3].square() - &x[1],
    ];
    check(
        "hs040",
        Sym::new(&x, &f, &g, vec![0.0; 3], vec![0.0; 3], vec![0.8; 4]),
        -0.25,
        3,
    );
}

#[test]
fn hs106_badly_scaled_heat_exchanger() {
    let p = sym::hs106();
    check("hs106", p, 7049.24802, 17);
}

#[test]
fn hs111_exponentials() {
    let c = [
        -6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.1, -10.708, -26.662, -22.179,
    ];
    let x = vars(10);
    let e: Vec<Expr> = x.iter().map(|v| v.exp()).collect();
    let mut s = Expr::from(0.0);
    for v in &e {
        s += v;
    }
    let ls = s.ln();
    let mut f = Expr::from(0.0);
    for j in 0..10 {
        f += &e[j] * (c[j] + &x[j] - &ls);
    }
    let g = [
        &e[0] + 2.0 * &e[1] + 2.0 * &e[2] + &e[5] + &e[9] - 2.0,
        &e[3] + 2.0 * &e[4] + &e[5] + &e[6] - 1.0,
        &e[2] + &e[6] + &e[7] + 2.0 * &e[8] + &e[9] - 1.0,
    ];
    let mut p = Sym::new(&x, &f, &g, vec![0.0; 3], vec![0.0; 3], vec![-2.3; 10]);
    p.x_l = vec![-100.0; 10];
    p.x_u = vec![100.0; 10];
    check("hs111", p, -47.76109026, 15);
}

#[test]
fn start_far_from_a_nonconvex_feasible_set() {
    // A nonconvex equality far from the start: x1^2 + x2^2 = 1e4 from (1, 0.5) (from a
    // symmetric start the iterates stay on the diagonal and find the maximum +5000).
    let x = vars(2);
    let f = &x[0] * &x[1];
    let g = [x[0].square() + x[1].square()];
    let mut p = Sym::new(&x, &f, &g, vec![1e4], vec![1e4], vec![1.0, 0.5]);
    let sol = ocp_nlp::solve(&mut p, &opts()).unwrap();
    common::report("far_circle", &sol);
    assert_eq!(sol.status, Status::Solved);
    assert!((sol.objective + 5000.0).abs() < 1e-6, "{}", sol.objective);
    // Ipopt 3.14: 19 iterations.
    assert!(sol.stats.iterations <= 30, "{}", sol.stats.iterations);
}
