//! A small dense NLP made of closures, for the interior-point tests.
#![allow(dead_code)]

use ocp_nlp::{EvalError, EvalResult, NlpProblem};

type F = Box<dyn FnMut(&[f64]) -> EvalResult<f64>>;
type V = Box<dyn FnMut(&[f64], &mut [f64]) -> EvalResult>;
type H = Box<dyn FnMut(&[f64], f64, &[f64], &mut [f64]) -> EvalResult>;

/// Dense problem: full Jacobian (row-major pattern) and full lower-triangular Hessian.
pub struct Dense {
    pub n: usize,
    pub m: usize,
    pub x_l: Vec<f64>,
    pub x_u: Vec<f64>,
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    pub x0: Vec<f64>,
    pub f: F,
    pub grad: V,
    pub g: V,
    /// Dense Jacobian, row-major m x n.
    pub jac: V,
    /// Dense lower triangle, rows i >= j in the order (0,0) (1,0) (1,1) (2,0) ...
    pub hess: H,
    pub iterations_seen: usize,
}

impl Dense {
    pub fn unconstrained(n: usize, x0: Vec<f64>, f: F, grad: V, hess: H) -> Dense {
        Dense {
            n,
            m: 0,
            x_l: vec![f64::NEG_INFINITY; n],
            x_u: vec![f64::INFINITY; n],
            g_l: vec![],
            g_u: vec![],
            x0,
            f,
            grad,
            g: Box::new(|_, _| Ok(())),
            jac: Box::new(|_, _| Ok(())),
            hess,
            iterations_seen: 0,
        }
    }
}

/// Index of (i, j), i >= j, in the dense lower-triangle order.
pub fn tri(i: usize, j: usize) -> usize {
    i * (i + 1) / 2 + j
}

impl NlpProblem for Dense {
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
        (self.f)(x)
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        (self.grad)(x, g)
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        (self.g)(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.m)
            .flat_map(|i| (0..self.n).map(move |j| (i, j)))
            .collect()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> EvalResult {
        (self.jac)(x, v)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.n)
            .flat_map(|i| (0..=i).map(move |j| (i, j)))
            .collect()
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> EvalResult {
        (self.hess)(x, s, l, v)
    }
    fn intermediate(&mut self, info: &ocp_nlp::IterationInfo) -> bool {
        self.iterations_seen = info.iter;
        true
    }
}

/// HS071 as a Dense problem.
pub fn hs071() -> Dense {
    Dense {
        n: 4,
        m: 2,
        x_l: vec![1.0; 4],
        x_u: vec![5.0; 4],
        g_l: vec![25.0, 40.0],
        g_u: vec![f64::INFINITY, 40.0],
        x0: vec![1.0, 5.0, 5.0, 1.0],
        f: Box::new(|x| Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])),
        grad: Box::new(|x, g| {
            g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
            g[1] = x[0] * x[3];
            g[2] = x[0] * x[3] + 1.0;
            g[3] = x[0] * (x[0] + x[1] + x[2]);
            Ok(())
        }),
        g: Box::new(|x, g| {
            g[0] = x[0] * x[1] * x[2] * x[3];
            g[1] = x.iter().map(|v| v * v).sum();
            Ok(())
        }),
        jac: Box::new(|x, v| {
            v[0] = x[1] * x[2] * x[3];
            v[1] = x[0] * x[2] * x[3];
            v[2] = x[0] * x[1] * x[3];
            v[3] = x[0] * x[1] * x[2];
            for j in 0..4 {
                v[4 + j] = 2.0 * x[j];
            }
            Ok(())
        }),
        hess: Box::new(|x, s, l, v| {
            v[0] = s * 2.0 * x[3] + 2.0 * l[1];
            v[1] = s * x[3] + l[0] * x[2] * x[3];
            v[2] = 2.0 * l[1];
            v[3] = s * x[3] + l[0] * x[1] * x[3];
            v[4] = l[0] * x[0] * x[3];
            v[5] = 2.0 * l[1];
            v[6] = s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
            v[7] = s * x[0] + l[0] * x[0] * x[2];
            v[8] = s * x[0] + l[0] * x[0] * x[1];
            v[9] = 2.0 * l[1];
            Ok(())
        }),
        iterations_seen: 0,
    }
}

/// The 2-D Rosenbrock function from (-1.2, 1).
pub fn rosenbrock() -> Dense {
    Dense::unconstrained(
        2,
        vec![-1.2, 1.0],
        Box::new(|x| Ok(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2))),
        Box::new(|x, g| {
            g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
            g[1] = 200.0 * (x[1] - x[0] * x[0]);
            Ok(())
        }),
        Box::new(|x, s, _, v| {
            v[0] = s * (1200.0 * x[0] * x[0] - 400.0 * x[1] + 2.0);
            v[1] = s * (-400.0 * x[0]);
            v[2] = s * 200.0;
            Ok(())
        }),
    )
}

pub fn nan_error() -> EvalError {
    EvalError("domain error".into())
}

/// Prints the iteration count when `OCP_NLP_LOG` is set (for comparisons with Ipopt).
pub fn report(name: &str, sol: &ocp_nlp::Solution) {
    if std::env::var("OCP_NLP_LOG").is_ok() {
        eprintln!(
            "REPORT {name}: {:?} after {} iterations, f = {:.10e}",
            sol.status, sol.stats.iterations, sol.objective
        );
    }
}
