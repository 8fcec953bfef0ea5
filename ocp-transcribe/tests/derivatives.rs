//! The assembled NLP derivatives against finite differences, for every transcription, on a
//! model that uses every feature (free tf, parameter, time, der, check points, scaling).

mod common;

use common::{everything, lcg, Everything};
use ocp_core::Bounds;
use ocp_nlp::NlpProblem;
use ocp_transcribe::nlp::CheckPoint;
use ocp_transcribe::{Grid, Method, TranscribedNlp};

fn model() -> ocp_core::Model {
    let Everything {
        mut ocp,
        x,
        v,
        u,
        p,
        tf,
        j,
        ..
    } = everything("everything");
    ocp.bounds(&j, -2.0..=2.0);
    let jj = ocp.der(&(j.square() + &v));
    ocp.path(&(&jj + &u), -10.0..=10.0);
    ocp.point(0.0, &j, 0.0);
    ocp.bounds(&x, -1.0..=2.0);
    ocp.bounds(&p, 0.1..=1.0);
    ocp.scale(&v, 2.0);
    ocp.minimize_integral(u.square() + &x * &v);
    let xf = ocp.final_value(&x);
    let x0 = ocp.initial_value(&x);
    let v0 = ocp.initial_value(&v);
    ocp.minimize(&tf + p.square() + &xf * &v0);
    ocp.boundary(&(&xf - &x0), Bounds::fixed(1.0));
    ocp.build().unwrap()
}

fn check(method: Method, knots: usize) {
    let m = model();
    let grid = Grid::new(method, knots).unwrap();
    let cps = [
        CheckPoint {
            s: 0.37,
            c: 0,
            bound: false,
        },
        CheckPoint {
            s: 0.61,
            c: 0,
            bound: true,
        },
    ];
    let mut nlp = TranscribedNlp::new(&m, grid, &cps, None).unwrap();
    let (n, mm) = (nlp.n(), nlp.m());
    let mut seed = 7;
    let mut x: Vec<f64> = (0..n).map(|_| 0.2 + 0.6 * lcg(&mut seed)).collect();
    if let Some(c) = nlp.layout.tf_col {
        x[c] = 1.7;
    }
    let lambda: Vec<f64> = (0..mm).map(|_| lcg(&mut seed) - 0.5).collect();
    let sigma = 0.7;

    let jp = nlp.jacobian_structure();
    let mut jv = vec![0.0; jp.len()];
    nlp.jacobian_values(&x, &mut jv).unwrap();
    let mut jd = vec![vec![0.0; n]; mm];
    for (&(r, c), v) in jp.iter().zip(&jv) {
        jd[r][c] += v;
    }
    let mut grad = vec![0.0; n];
    nlp.gradient(&x, &mut grad).unwrap();
    let h = 1e-6;
    let mut gp = vec![0.0; mm];
    let mut gm = vec![0.0; mm];
    for c in 0..n {
        let mut xp = x.clone();
        xp[c] += h;
        let mut xm = x.clone();
        xm[c] -= h;
        nlp.constraints(&xp, &mut gp).unwrap();
        nlp.constraints(&xm, &mut gm).unwrap();
        for r in 0..mm {
            let fd = (gp[r] - gm[r]) / (2.0 * h);
            assert!(
                (fd - jd[r][c]).abs() < 1e-5 * (1.0 + fd.abs()),
                "{method:?} J[{r},{c}] {fd} vs {}",
                jd[r][c]
            );
        }
        let fd = (nlp.objective(&xp).unwrap() - nlp.objective(&xm).unwrap()) / (2.0 * h);
        assert!(
            (fd - grad[c]).abs() < 1e-5 * (1.0 + fd.abs()),
            "{method:?} grad[{c}]"
        );
    }

    // Hessian of the Lagrangian against differences of its gradient.
    let lag_grad = |nlp: &mut TranscribedNlp, x: &[f64]| -> Vec<f64> {
        let mut g = vec![0.0; n];
        nlp.gradient(x, &mut g).unwrap();
        let mut v = vec![0.0; jp.len()];
        nlp.jacobian_values(x, &mut v).unwrap();
        let mut out: Vec<f64> = g.iter().map(|gi| sigma * gi).collect();
        for (&(r, c), val) in jp.iter().zip(&v) {
            out[c] += lambda[r] * val;
        }
        out
    };
    let hp = nlp.hessian_structure();
    assert!(hp.iter().all(|&(r, c)| r >= c));
    let mut hv = vec![0.0; hp.len()];
    nlp.hessian_values(&x, sigma, &lambda, &mut hv).unwrap();
    let mut hd = vec![vec![0.0; n]; n];
    for (&(r, c), v) in hp.iter().zip(&hv) {
        hd[r][c] += v;
        if r != c {
            hd[c][r] += v;
        }
    }
    for c in 0..n {
        let mut xp = x.clone();
        xp[c] += h;
        let mut xm = x.clone();
        xm[c] -= h;
        let (a, b) = (lag_grad(&mut nlp, &xp), lag_grad(&mut nlp, &xm));
        for r in 0..n {
            let fd = (a[r] - b[r]) / (2.0 * h);
            assert!(
                (fd - hd[r][c]).abs() < 1e-4 * (1.0 + fd.abs()),
                "{method:?} H[{r},{c}] {fd} vs {}",
                hd[r][c]
            );
        }
    }
}

#[test]
fn chebyshev_lobatto_derivatives_match_finite_differences() {
    check(Method::ChebyshevLobatto, 6);
}

#[test]
fn trapezoidal_derivatives_match_finite_differences() {
    check(Method::Trapezoidal, 5);
}

#[test]
fn hermite_simpson_derivatives_match_finite_differences() {
    check(Method::HermiteSimpson, 4);
}
