//! Check points evaluate only the path constraint they check (a function of its own, compiled
//! on first use and reused by later rounds): the check rows' values against the model's
//! expression at the interpolated point, their Jacobian and Hessian against finite differences.

mod common;

use common::{everything, lcg, Everything};
use ocp_ad::Function;
use ocp_core::{At, Model, Time};
use ocp_nlp::NlpProblem;
use ocp_transcribe::nlp::{point_symbols, CheckPoint, KnotFunctions, RowKind};
use ocp_transcribe::{Grid, Method, TranscribedNlp};

/// Path constraints 0, 1 and 3 on the whole interval, 2 at the start only: the position of a
/// whole-interval constraint among them (3 is the third) differs from its index.
fn model() -> Model {
    let Everything {
        mut ocp,
        x,
        v,
        u,
        p,
        t,
        tf,
        j,
    } = everything("checks");
    let jj = ocp.der(&(j.square() + &v));
    ocp.path(&(&jj + &u * &v), -10.0..=10.0);
    ocp.point(0.0, &j, 0.0);
    ocp.path(
        &((&x * &u).sin() * &p + &t * &v.square() + &jj * &x),
        -5.0..=5.0,
    );
    ocp.bounds(&x, -1.0..=2.0);
    ocp.bounds(&p, 0.1..=1.0);
    ocp.scale(&v, 2.0);
    ocp.scale(&u, 0.5);
    ocp.minimize_integral(u.square() + &x * &v);
    ocp.minimize(&tf + p.square());
    ocp.build().unwrap()
}

fn check_point(s: f64, c: usize) -> CheckPoint {
    CheckPoint { s, c, bound: false }
}

/// The inputs `[z, p, t, t0, tf]` of the knot functions at `s` through the interpolant, in
/// physical units, computed here from the grid and the layout alone.
fn interpolated_inputs(m: &Model, nlp: &TranscribedNlp, x: &[f64], s: f64) -> Vec<f64> {
    let l = nlp.layout;
    let row = nlp.grid.interpolation_row(s);
    let mut z: Vec<f64> = (0..l.nz())
        .map(|k| {
            row.iter()
                .map(|&(j, w)| w * nlp.physical(x, l.col(j, k)))
                .sum()
        })
        .collect();
    z.extend((0..l.np).map(|i| nlp.physical(x, l.p_col(i))));
    let time = |kind: Time, col: Option<usize>| match (kind, col) {
        (Time::Fixed(v), _) => v,
        (_, Some(c)) => x[c],
        (_, None) => panic!("a free time without a column"),
    };
    let (t0, tf) = (time(m.t0_kind, l.t0_col), time(m.tf_kind, l.tf_col));
    z.extend([(1.0 - s) * t0 + s * tf, t0, tf]);
    z
}

#[test]
fn check_rows_match_the_model_and_their_derivatives_match_finite_differences() {
    let m = model();
    assert_eq!(m.path[2].at, At::Initial);
    let cps = [
        check_point(0.37, 3),
        check_point(0.37, 1),
        CheckPoint {
            s: 0.52,
            c: 1,
            bound: true,
        },
        check_point(0.81, 3),
        check_point(0.13, 1),
    ];
    for (method, knots) in [
        (Method::ChebyshevLobatto, 6),
        (Method::Trapezoidal, 5),
        (Method::HermiteSimpson, 4),
    ] {
        let grid = Grid::new(method, knots).unwrap();
        let mut nlp = TranscribedNlp::new(&m, grid, &cps, None).unwrap();
        let (n, mm) = (nlp.n(), nlp.m());
        let mut seed = 11;
        let mut x: Vec<f64> = (0..n).map(|_| 0.2 + 0.6 * lcg(&mut seed)).collect();
        if let Some(c) = nlp.layout.tf_col {
            x[c] = 1.7;
        }
        let check_rows: Vec<(usize, usize, f64)> = nlp
            .rows
            .iter()
            .enumerate()
            .filter_map(|(r, k)| match *k {
                RowKind::Check { c, s } => Some((r, c, s)),
                _ => None,
            })
            .collect();
        assert_eq!(check_rows.len(), 4, "{method:?}");

        // Values: each check row is its own constraint at the interpolated point.
        let syms = point_symbols(&m);
        let mut g = vec![0.0; mm];
        nlp.constraints(&x, &mut g).unwrap();
        let (mut x_l, mut x_u, mut g_l, mut g_u) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; mm], vec![0.0; mm]);
        nlp.bounds(&mut x_l, &mut x_u, &mut g_l, &mut g_u);
        for &(r, c, s) in &check_rows {
            let f = Function::new("ref", &syms, &[&m.path[c].expr]).unwrap();
            let want = f.eval(&interpolated_inputs(&m, &nlp, &x, s)).unwrap()[0];
            assert!(
                (g[r] - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{method:?} check row {r} (c {c}, s {s}): {} vs {want}",
                g[r]
            );
            assert_eq!((g_l[r], g_u[r]), (m.path[c].bounds.lo, m.path[c].bounds.hi));
        }

        // Jacobian rows of the checks against central differences of g.
        let jp = nlp.jacobian_structure();
        let mut jv = vec![0.0; jp.len()];
        nlp.jacobian_values(&x, &mut jv).unwrap();
        let mut jd = vec![vec![0.0; n]; mm];
        for (&(r, c), v) in jp.iter().zip(&jv) {
            jd[r][c] += v;
        }
        let h = 1e-6;
        let (mut gp, mut gm) = (vec![0.0; mm], vec![0.0; mm]);
        for col in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[col] += h;
            xm[col] -= h;
            nlp.constraints(&xp, &mut gp).unwrap();
            nlp.constraints(&xm, &mut gm).unwrap();
            for &(r, _, _) in &check_rows {
                let fd = (gp[r] - gm[r]) / (2.0 * h);
                assert!(
                    (fd - jd[r][col]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{method:?} J[{r},{col}] {fd} vs {}",
                    jd[r][col]
                );
            }
        }

        // Hessian of sum_r lambda_r g_r over the check rows alone (sigma = 0, every other
        // multiplier 0) against central differences of the same sum's gradient.
        let mut lambda = vec![0.0; mm];
        for &(r, _, _) in &check_rows {
            lambda[r] = lcg(&mut seed) - 0.5;
        }
        let mut weighted_grad = |x: &[f64]| -> Vec<f64> {
            let mut v = vec![0.0; jp.len()];
            nlp.jacobian_values(x, &mut v).unwrap();
            let mut out = vec![0.0; n];
            for (&(r, c), val) in jp.iter().zip(&v) {
                out[c] += lambda[r] * val;
            }
            out
        };
        let mut hfd = vec![vec![0.0; n]; n];
        for (col, row) in hfd.iter_mut().enumerate() {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[col] += h;
            xm[col] -= h;
            let (a, b) = (weighted_grad(&xp), weighted_grad(&xm));
            for (k, hk) in row.iter_mut().enumerate() {
                *hk = (a[k] - b[k]) / (2.0 * h);
            }
        }
        let hp = nlp.hessian_structure();
        let mut hv = vec![0.0; hp.len()];
        nlp.hessian_values(&x, 0.0, &lambda, &mut hv).unwrap();
        let mut hd = vec![vec![0.0; n]; n];
        for (&(r, c), v) in hp.iter().zip(&hv) {
            hd[r][c] += v;
            if r != c {
                hd[c][r] += v;
            }
        }
        let mut nonzero = 0;
        for r in 0..n {
            for c in 0..n {
                let fd = hfd[c][r];
                nonzero += usize::from(hd[r][c] != 0.0);
                assert!(
                    (fd - hd[r][c]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{method:?} H[{r},{c}] {fd} vs {}",
                    hd[r][c]
                );
            }
        }
        assert!(nonzero > 0, "{method:?}: the check rows have a Hessian");
    }
}

#[test]
fn rounds_compile_each_checked_constraint_once() {
    let m = model();
    let mut kf = KnotFunctions::new(&m).unwrap();
    let base = kf.n_functions();
    let grid = || Grid::new(Method::ChebyshevLobatto, 6).unwrap();
    // No check points: nothing more is compiled.
    let none = TranscribedNlp::with_functions(&m, &mut kf, grid(), &[], None).unwrap();
    assert_eq!(kf.n_functions(), base);
    assert_eq!(none.times.derivatives_s, 0.0);
    // The first check points on constraint 3 compile its function, and report the time.
    let first = [check_point(0.3, 3), check_point(0.6, 3)];
    let nlp = TranscribedNlp::with_functions(&m, &mut kf, grid(), &first, None).unwrap();
    assert_eq!(kf.n_functions(), base + 1);
    assert!(nlp.times.derivatives_s > 0.0);
    let mut second = first.to_vec();
    second.extend([check_point(0.45, 1), check_point(0.9, 3)]);
    let nlp = TranscribedNlp::with_functions(&m, &mut kf, grid(), &second, None).unwrap();
    assert_eq!(kf.n_functions(), base + 2);
    let again = TranscribedNlp::with_functions(&m, &mut kf, grid(), &second, None).unwrap();
    assert_eq!(kf.n_functions(), base + 2);
    assert_eq!(again.times.derivatives_s, 0.0);
    // Same rows either way, one instance per check point.
    assert_eq!(nlp.rows, again.rows);
    assert_eq!(again.n_instances(), nlp.n_instances());
    // A check point on a constraint that holds only at the start is an error, not a panic.
    let bad = TranscribedNlp::with_functions(&m, &mut kf, grid(), &[check_point(0.5, 2)], None);
    assert!(bad.is_err());
    assert_eq!(kf.n_functions(), base + 2);
}
