//! A minimal test-only NLP from ocp-ad expressions (the library's own adapter is
//! `ocp_nlp::SymbolicNlp`; this one keeps the interior-point tests independent of it).

use ocp_ad::{Expr, Function, SparseFunction};
use ocp_nlp::{EvalError, EvalResult, NlpProblem};

pub struct Sym {
    n: usize,
    m: usize,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    pub x0: Vec<f64>,
    f: Function,
    g: Function,
    grad: SparseFunction,
    jac: SparseFunction,
    hess: SparseFunction,
}

fn err(e: ocp_ad::AdError) -> EvalError {
    EvalError(format!("{e:?}"))
}

impl Sym {
    /// min f(x) s.t. g_l <= g(x) <= g_u, free variables (set bounds through the fields).
    pub fn new(
        x: &[Expr],
        f: &Expr,
        g: &[Expr],
        g_l: Vec<f64>,
        g_u: Vec<f64>,
        x0: Vec<f64>,
    ) -> Sym {
        let n = x.len();
        let m = g.len();
        let ff = Function::new("f", x, std::slice::from_ref(f)).unwrap();
        let gg = Function::new("g", x, g).unwrap();
        let mut all = vec![f.clone()];
        all.extend(g.iter().cloned());
        let lag = Function::new("fg", x, &all).unwrap();
        Sym {
            n,
            m,
            x_l: vec![f64::NEG_INFINITY; n],
            x_u: vec![f64::INFINITY; n],
            g_l,
            g_u,
            x0,
            grad: ff.jacobian().unwrap(),
            jac: gg.jacobian().unwrap(),
            hess: lag.hessian_of_weighted_sum().unwrap(),
            f: ff,
            g: gg,
        }
    }
}

impl NlpProblem for Sym {
    fn n(&self) -> usize {
        self.n
    }
    fn m(&self) -> usize {
        self.m
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.x_l);
        x_u.copy_from_slice(&self.x_u);
        g_l.copy_from_slice(&self.g_l);
        g_u.copy_from_slice(&self.g_u);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.x0);
    }
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
        Ok(self.f.eval(x).map_err(err)?[0])
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        g.fill(0.0);
        let v = self.grad.function.eval(x).map_err(err)?;
        for (k, &c) in self.grad.pattern.cols.iter().enumerate() {
            g[c] += v[k];
        }
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        if self.m > 0 {
            g.copy_from_slice(&self.g.eval(x).map_err(err)?);
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let p = &self.jac.pattern;
        p.rows.iter().copied().zip(p.cols.iter().copied()).collect()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> EvalResult {
        if self.m > 0 {
            v.copy_from_slice(&self.jac.function.eval(x).map_err(err)?);
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let p = &self.hess.pattern;
        p.rows.iter().copied().zip(p.cols.iter().copied()).collect()
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> EvalResult {
        let mut inp = x.to_vec();
        inp.push(s);
        inp.extend_from_slice(l);
        v.copy_from_slice(&self.hess.function.eval(&inp).map_err(err)?);
        Ok(())
    }
}

/// Hock–Schittkowski 106 (a heat-exchanger design, badly scaled: constraint coefficients from
/// 2.5e-3 to 1.25e6, variables from 10 to 1e4) with the constants in the constraint bodies,
/// from its standard start; optimum f* = 7049.24802052.
#[allow(dead_code)]
pub fn hs106() -> Sym {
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
    p
}
