//! Property test: on random convex QPs the interior-point solution matches clarabel's.
//!
//! ```text
//! min 1/2 x'Px + q'x   s.t.   l <= Cx <= u,   x_l <= x <= x_u
//! ```
//!
//! with `P = M'M + 0.1 I` (so the minimiser is unique), and bounds placed around a random point
//! `x_f`, which is therefore feasible. Rows are equalities, one- or two-sided; variables are
//! free, one- or two-sided bounded.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use ocp_ad::Expr;
use ocp_nlp::{solve, Options, Status, SymbolicNlp};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Qp {
    n: usize,
    p: Vec<Vec<f64>>,
    q: Vec<f64>,
    c: Vec<Vec<f64>>,
    l: Vec<f64>,
    u: Vec<f64>,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
}

/// A bound pair around `v`: kind 0 equality, 1 lower only, 2 upper only, 3 both, 4 none.
fn around(v: f64, kind: u8, a: f64, b: f64, allow_eq: bool) -> (f64, f64) {
    match kind {
        0 if allow_eq => (v, v),
        1 => (v - a, f64::INFINITY),
        2 => (f64::NEG_INFINITY, v + b),
        4 => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (v - a, v + b),
    }
}

fn qp_strategy() -> impl Strategy<Value = Qp> {
    (2usize..7, 1usize..6).prop_flat_map(|(n, m)| {
        (
            prop::collection::vec(-1.0f64..1.0, n * n),
            prop::collection::vec(-3.0f64..3.0, n),
            prop::collection::vec(-2.0f64..2.0, m * n),
            prop::collection::vec(-1.0f64..1.0, n),
            prop::collection::vec((0u8..5, 0.0f64..1.0, 0.0f64..1.0), m),
            prop::collection::vec((0u8..5, 0.0f64..2.0, 0.0f64..2.0), n),
        )
            .prop_map(move |(mm, q, cc, x_f, rows, vars)| {
                let mut p = vec![vec![0.0; n]; n];
                for i in 0..n {
                    for j in 0..n {
                        p[i][j] = (0..n).map(|k| mm[k * n + i] * mm[k * n + j]).sum::<f64>();
                    }
                    p[i][i] += 0.1;
                }
                let c: Vec<Vec<f64>> = (0..m).map(|i| cc[i * n..(i + 1) * n].to_vec()).collect();
                let mut l = vec![0.0; m];
                let mut u = vec![0.0; m];
                // At most n - 1 equalities keep the constraints consistent and the point free.
                let mut n_eq = 0;
                for i in 0..m {
                    let cx: f64 = (0..n).map(|j| c[i][j] * x_f[j]).sum();
                    let allow = n_eq + 1 < n;
                    let (lo, hi) = around(cx, rows[i].0, rows[i].1, rows[i].2, allow);
                    n_eq += usize::from(lo == hi);
                    l[i] = lo;
                    u[i] = hi;
                }
                let mut x_l = vec![0.0; n];
                let mut x_u = vec![0.0; n];
                for j in 0..n {
                    let (lo, hi) = around(x_f[j], vars[j].0, vars[j].1, vars[j].2, false);
                    x_l[j] = lo;
                    x_u[j] = hi;
                }
                Qp {
                    n,
                    p,
                    q,
                    c,
                    l,
                    u,
                    x_l,
                    x_u,
                }
            })
    })
}

fn objective(qp: &Qp, x: &[f64]) -> f64 {
    let n = qp.n;
    let mut f = 0.0;
    for i in 0..n {
        f += qp.q[i] * x[i];
        for j in 0..n {
            f += 0.5 * qp.p[i][j] * x[i] * x[j];
        }
    }
    f
}

fn ours(qp: &Qp) -> (Status, Vec<f64>) {
    let n = qp.n;
    let x = Expr::symbols("x", n);
    let mut f = Expr::from(0.0);
    for i in 0..n {
        f += qp.q[i] * &x[i];
        for j in 0..n {
            f += 0.5 * qp.p[i][j] * &x[i] * &x[j];
        }
    }
    let g: Vec<Expr> =
        qp.c.iter()
            .map(|row| {
                row.iter()
                    .zip(&x)
                    .fold(Expr::from(0.0), |a, (cij, xj)| a + *cij * xj)
            })
            .collect();
    let mut nlp = SymbolicNlp::new(&x, &f, &g)
        .unwrap()
        .with_bounds(&qp.x_l, &qp.x_u)
        .unwrap()
        .with_constraint_bounds(&qp.l, &qp.u)
        .unwrap();
    // With the default tol = 1e-8 a nearly active inequality keeps a multiplier ~mu/slack
    // that moves x by ~1e-5 (as in Ipopt); compare at a tighter tolerance.
    let tight = Options {
        tol: 1e-10,
        ..Options::default()
    };
    let sol = solve(&mut nlp, &tight).unwrap();
    (sol.status, sol.x)
}

/// Compressed columns from dense rows, keeping structural zeros out.
fn csc(rows: &[Vec<f64>], ncols: usize, upper_only: bool) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..ncols {
        for (i, row) in rows.iter().enumerate() {
            if (!upper_only || i <= j) && row[j] != 0.0 {
                rowval.push(i);
                nzval.push(row[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), ncols, colptr, rowval, nzval)
}

fn clarabel(qp: &Qp) -> (SolverStatus, Vec<f64>) {
    let n = qp.n;
    // Rows of A x + s = b: equalities (zero cone), then <= rows (nonnegative cone).
    let mut eq: Vec<(Vec<f64>, f64)> = Vec::new();
    let mut le: Vec<(Vec<f64>, f64)> = Vec::new();
    for (i, row) in qp.c.iter().enumerate() {
        if qp.l[i] == qp.u[i] {
            eq.push((row.clone(), qp.u[i]));
            continue;
        }
        if qp.u[i].is_finite() {
            le.push((row.clone(), qp.u[i]));
        }
        if qp.l[i].is_finite() {
            le.push((row.iter().map(|v| -v).collect(), -qp.l[i]));
        }
    }
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        if qp.x_u[j].is_finite() {
            le.push((e.clone(), qp.x_u[j]));
        }
        if qp.x_l[j].is_finite() {
            le.push((e.iter().map(|v| -v).collect(), -qp.x_l[j]));
        }
    }
    let rows: Vec<Vec<f64>> = eq.iter().chain(&le).map(|r| r.0.clone()).collect();
    let b: Vec<f64> = eq.iter().chain(&le).map(|r| r.1).collect();
    let mut cones = Vec::new();
    if !eq.is_empty() {
        cones.push(SupportedConeT::ZeroConeT(eq.len()));
    }
    if !le.is_empty() {
        cones.push(SupportedConeT::NonnegativeConeT(le.len()));
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .unwrap();
    let p = csc(&qp.p, n, true);
    let a = csc(&rows, n, false);
    let mut solver = DefaultSolver::new(&p, &qp.q, &a, &b, &cones, settings).unwrap();
    solver.solve();
    (solver.solution.status, solver.solution.x.clone())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn interior_point_matches_clarabel_on_random_convex_qps(qp in qp_strategy()) {
        let (cl_status, cl_x) = clarabel(&qp);
        prop_assume!(cl_status == SolverStatus::Solved);
        let (status, x) = ours(&qp);
        // At tol = 1e-10 round-off may stop the solver at the acceptable level; the solution
        // must still match clarabel's.
        prop_assert!(status.is_success(), "status {:?}", status);
        let (f, f_cl) = (objective(&qp, &x), objective(&qp, &cl_x));
        prop_assert!((f - f_cl).abs() <= 1e-6 * f_cl.abs().max(1.0), "f = {} vs clarabel {}", f, f_cl);
        for j in 0..qp.n {
            prop_assert!((x[j] - cl_x[j]).abs() <= 1e-5 * cl_x[j].abs().max(1.0),
                "x = {:?} vs clarabel {:?}", x, cl_x);
        }
    }
}
