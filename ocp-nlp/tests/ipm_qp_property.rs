//! Property test: on random strictly convex QPs with equality, inequality and bound
//! constraints, the interior-point solution matches clarabel's.
#![allow(clippy::needless_range_loop, non_snake_case)]

mod common;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use common::*;
use ocp_nlp::{LinearSolverChoice, Options, Status};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Qp {
    n: usize,
    p: Vec<Vec<f64>>,
    q: Vec<f64>,
    a: Vec<f64>,
    b: f64,
    g: Vec<Vec<f64>>,
    h: Vec<f64>,
}

fn qp_strategy() -> impl Strategy<Value = Qp> {
    (2usize..6, 1usize..5).prop_flat_map(|(n, k)| {
        (
            prop::collection::vec(-1.0f64..1.0, n * n),
            prop::collection::vec(-3.0f64..3.0, n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec(-1.0f64..1.0, k * n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec(0.0f64..1.0, k),
        )
            .prop_map(move |(m, q, a, g, x_feas, margin)| {
                // P = M M' + 0.1 I (strictly convex); constraints feasible at x_feas.
                let mut p = vec![vec![0.0; n]; n];
                for i in 0..n {
                    for j in 0..n {
                        p[i][j] = (0..n).map(|l| m[i * n + l] * m[j * n + l]).sum::<f64>();
                    }
                    p[i][i] += 0.1;
                }
                let b = (0..n).map(|j| a[j] * x_feas[j]).sum();
                let g: Vec<Vec<f64>> = (0..k).map(|r| g[r * n..(r + 1) * n].to_vec()).collect();
                let h = (0..k)
                    .map(|r| (0..n).map(|j| g[r][j] * x_feas[j]).sum::<f64>() + margin[r])
                    .collect();
                Qp {
                    n,
                    p,
                    q,
                    a,
                    b,
                    g,
                    h,
                }
            })
    })
}

/// The QP as an NLP: g = (a'x, G x), a'x = b, G x <= h, -5 <= x <= 5.
fn as_nlp(qp: &Qp) -> Dense {
    let n = qp.n;
    let k = qp.g.len();
    let (p1, p2, p3) = (qp.p.clone(), qp.p.clone(), qp.p.clone());
    let (q1, q2) = (qp.q.clone(), qp.q.clone());
    let (a1, g1) = (qp.a.clone(), qp.g.clone());
    let (a2, g2) = (qp.a.clone(), qp.g.clone());
    let mut g_u = vec![qp.b];
    g_u.extend(&qp.h);
    let mut g_l = vec![qp.b];
    g_l.extend(std::iter::repeat_n(f64::NEG_INFINITY, k));
    Dense {
        n,
        m: k + 1,
        x_l: vec![-5.0; n],
        x_u: vec![5.0; n],
        g_l,
        g_u,
        x0: vec![0.0; n],
        f: Box::new(move |x| {
            let mut f = 0.0;
            for i in 0..n {
                f += q1[i] * x[i];
                for j in 0..n {
                    f += 0.5 * x[i] * p1[i][j] * x[j];
                }
            }
            Ok(f)
        }),
        grad: Box::new(move |x, gr| {
            for i in 0..n {
                gr[i] = q2[i] + (0..n).map(|j| p2[i][j] * x[j]).sum::<f64>();
            }
            Ok(())
        }),
        g: Box::new(move |x, g| {
            g[0] = (0..n).map(|j| a1[j] * x[j]).sum();
            for r in 0..k {
                g[r + 1] = (0..n).map(|j| g1[r][j] * x[j]).sum();
            }
            Ok(())
        }),
        jac: Box::new(move |_, v| {
            v[..n].copy_from_slice(&a2);
            for r in 0..k {
                v[(r + 1) * n..(r + 2) * n].copy_from_slice(&g2[r]);
            }
            Ok(())
        }),
        hess: Box::new(move |_, s, _, v| {
            for i in 0..n {
                for j in 0..=i {
                    v[tri(i, j)] = s * p3[i][j];
                }
            }
            Ok(())
        }),
        iterations_seen: 0,
    }
}

fn clarabel_solve(qp: &Qp) -> Option<(Vec<f64>, f64)> {
    let n = qp.n;
    let k = qp.g.len();
    let mut p_upper = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in i..n {
            p_upper[i][j] = qp.p[i][j];
        }
    }
    let P = CscMatrix::from(&p_upper);
    let mut rows = vec![qp.a.clone()];
    rows.extend(qp.g.iter().cloned());
    let mut b = vec![qp.b];
    b.extend(&qp.h);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        rows.push(e.clone());
        b.push(5.0);
        e[j] = -1.0;
        rows.push(e);
        b.push(5.0);
    }
    let A = CscMatrix::from(&rows);
    let cones = [ZeroConeT(1), NonnegativeConeT(k + 2 * n)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&P, &qp.q, &A, &b, &cones, settings).ok()?;
    solver.solve();
    if solver.solution.status != SolverStatus::Solved {
        return None;
    }
    Some((solver.solution.x.clone(), solver.solution.obj_val))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn interior_point_matches_clarabel_on_convex_qps(qp in qp_strategy()) {
        // Feasible by construction and bounded by the box: clarabel must solve it.
        let (x_ref, f_ref) = clarabel_solve(&qp).expect("clarabel failed");
        // With the default tol = 1e-8 a nearly active inequality (slack ~1e-4) keeps a
        // multiplier ~mu/slack that moves x by ~1e-5, exactly as in Ipopt; compare tighter.
        let tight = Options { tol: 1e-10, ..Options::default() };
        // tol = 1e-10 is near round-off for some random QPs: the solver may then stop at the
        // acceptable level; the solution itself must still match clarabel's.
        let sol = ocp_nlp::solve(&mut as_nlp(&qp), &tight).unwrap();
        prop_assert!(sol.status.is_success(), "status {:?}", sol.status);
        prop_assert!((sol.objective - f_ref).abs() <= 1e-6 * (1.0 + f_ref.abs()),
            "objective {} vs clarabel {}", sol.objective, f_ref);
        for j in 0..qp.n {
            prop_assert!((sol.x[j] - x_ref[j]).abs() <= 1e-5, "x {:?} vs {:?}", sol.x, x_ref);
        }
        // The sparse LDL^T path (no pivoting) must agree with the dense Bunch-Kaufman one.
        let opts = Options { linear_solver: LinearSolverChoice::SparseLdlt, ..tight };
        let sparse = ocp_nlp::solve(&mut as_nlp(&qp), &opts).unwrap();
        prop_assert!(sparse.status.is_success(), "sparse status {:?}", sparse.status);
        for j in 0..qp.n {
            prop_assert!((sparse.x[j] - x_ref[j]).abs() <= 1e-5, "sparse x {:?} vs {:?}", sparse.x, x_ref);
        }
    }
}

/// A case proptest found: zero constraint rows with zero right-hand side (0 <= 0).
#[test]
fn zero_rows_with_zero_margin() {
    let qp = Qp {
        n: 2,
        p: vec![
            vec![0.8891109323583687, 0.01013673992088937],
            vec![0.01013673992088937, 0.3682231270973575],
        ],
        q: vec![0.5844931995294104, 1.4490509741815376],
        a: vec![0.9660127762726891, 0.8116894584317995],
        b: 0.5490275655266408,
        g: vec![
            vec![0.0, 0.0],
            vec![0.0, 0.0],
            vec![0.45961026256100096, -0.03918325399544713],
        ],
        h: vec![0.0, 0.0, 0.49571117979362944],
    };
    let (x_ref, f_ref) = clarabel_solve(&qp).expect("clarabel failed");
    let opts = Options {
        print_level: if std::env::var("OCP_NLP_LOG").is_ok() {
            5
        } else {
            0
        },
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut as_nlp(&qp), &opts).unwrap();
    assert_eq!(sol.status, Status::Solved, "{sol:?}");
    assert!((sol.objective - f_ref).abs() <= 1e-6 * (1.0 + f_ref.abs()));
    for j in 0..qp.n {
        assert!((sol.x[j] - x_ref[j]).abs() <= 1e-5);
    }
}
