//! [`SymbolicNlp`]: an [`NlpProblem`] built from ocp-ad expressions.
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! The objective, its gradient, the constraints, the sparse Jacobian and the lower triangle of
//! the Hessian of the Lagrangian `sigma f + lambda' g` are derived symbolically and compiled
//! once, at construction; evaluation reuses cached workspaces and allocates nothing.
//! Defaults follow CasADi's `nlpsol`: free variables, equality constraints `g(x) = 0`, start
//! at zero.

use ocp_ad::{AdError, Expr, Function, Workspace};
use thiserror::Error;

use crate::error::{BoundError, BoundOn};
use crate::problem::{EvalError, EvalResult, NlpProblem};
use crate::validated::classify_all;

/// Why a [`SymbolicNlp`] could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SymbolicNlpError {
    /// Compiling an expression failed (e.g. it depends on a symbol that is not a variable).
    #[error("compiling the NLP: {0}")]
    Ad(#[from] AdError),
    /// A vector of the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    Length {
        /// Which vector.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A bound pair that breaks the rules every solver applies ([`crate::validated`]).
    #[error(transparent)]
    Bounds(#[from] BoundError),
    /// A start value that is not finite.
    #[error("start value of index {index} is not finite: {value}")]
    NotFinite {
        /// The index.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// A compiled function with its cached workspace.
#[derive(Debug, Clone)]
struct Compiled {
    f: Function,
    ws: Workspace<f64>,
}

impl Compiled {
    fn new(name: &str, inputs: &[Expr], outputs: &[Expr]) -> Result<Self, AdError> {
        let f = Function::new(name, inputs, outputs)?;
        let ws = f.workspace();
        Ok(Self { f, ws })
    }

    fn eval(&mut self, inputs: &[f64], out: &mut [f64]) -> EvalResult {
        self.f
            .eval_into(inputs, out, &mut self.ws)
            .map_err(|e| EvalError(e.to_string()))?;
        match out.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => Err(EvalError(format!(
                "`{}` output {k} is {} at this point",
                self.f.name(),
                out[k]
            ))),
        }
    }
}

/// An [`NlpProblem`] from ocp-ad expressions, compiled once.
#[derive(Debug, Clone)]
pub struct SymbolicNlp {
    n: usize,
    m: usize,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    f: Compiled,
    grad: Compiled,
    g: Compiled,
    jac: Compiled,
    jac_pattern: Vec<(usize, usize)>,
    hess: Compiled,
    hess_pattern: Vec<(usize, usize)>,
    /// The Hessian's inputs `(x, sigma, lambda)`, reused.
    hess_in: Vec<f64>,
}

/// Both bound vectors have length `len` and every pair passes [`classify_all`].
fn check_bounds(on: BoundOn, len: usize, lo: &[f64], hi: &[f64]) -> Result<(), SymbolicNlpError> {
    for (v, what) in [(lo, "lower bounds"), (hi, "upper bounds")] {
        if v.len() != len {
            return Err(SymbolicNlpError::Length {
                what,
                expected: len,
                got: v.len(),
            });
        }
    }
    classify_all(on, lo, hi)?;
    Ok(())
}

impl SymbolicNlp {
    /// Compiles `min f(x) s.t. g(x)` over the symbols `x`. Errors if an expression depends on
    /// a symbol that is not in `x`, or `x` holds a non-symbol.
    pub fn new(x: &[Expr], f: &Expr, g: &[Expr]) -> Result<Self, SymbolicNlpError> {
        let (n, m) = (x.len(), g.len());
        let grad = ocp_ad::gradient(f, x);
        let jac = ocp_ad::jacobian(g, x);
        let sigma = Expr::symbol("sigma");
        let lambda = Expr::symbols("lambda", m);
        let mut lagrangian = &sigma * f;
        for (gi, li) in g.iter().zip(&lambda) {
            lagrangian += gi * li;
        }
        let hess = ocp_ad::hessian(&lagrangian, x);
        let hess_inputs: Vec<Expr> = x
            .iter()
            .cloned()
            .chain(std::iter::once(sigma))
            .chain(lambda)
            .collect();
        let jp = jac.pattern();
        let hp = hess.pattern();
        Ok(Self {
            n,
            m,
            x_l: vec![f64::NEG_INFINITY; n],
            x_u: vec![f64::INFINITY; n],
            g_l: vec![0.0; m],
            g_u: vec![0.0; m],
            x0: vec![0.0; n],
            f: Compiled::new("f", x, std::slice::from_ref(f))?,
            grad: Compiled::new("grad_f", x, &grad)?,
            g: Compiled::new("g", x, g)?,
            jac: Compiled::new("jac_g", x, &jac.values())?,
            jac_pattern: jp
                .rows
                .iter()
                .copied()
                .zip(jp.cols.iter().copied())
                .collect(),
            hess: Compiled::new("hess_lag", &hess_inputs, &hess.values())?,
            hess_pattern: hp
                .rows
                .iter()
                .copied()
                .zip(hp.cols.iter().copied())
                .collect(),
            hess_in: vec![0.0; n + 1 + m],
        })
    }

    /// Sets the variable bounds (default: free). Infinite bounds (or magnitudes >= 1e19)
    /// are absent bounds.
    pub fn with_bounds(mut self, x_l: &[f64], x_u: &[f64]) -> Result<Self, SymbolicNlpError> {
        check_bounds(BoundOn::Variable, self.n, x_l, x_u)?;
        self.x_l = x_l.to_vec();
        self.x_u = x_u.to_vec();
        Ok(self)
    }

    /// Sets the constraint bounds (default: `g(x) = 0`); `g_l == g_u` is an equality.
    pub fn with_constraint_bounds(
        mut self,
        g_l: &[f64],
        g_u: &[f64],
    ) -> Result<Self, SymbolicNlpError> {
        check_bounds(BoundOn::Constraint, self.m, g_l, g_u)?;
        self.g_l = g_l.to_vec();
        self.g_u = g_u.to_vec();
        Ok(self)
    }

    /// Sets the starting point (default: zero).
    pub fn with_start(mut self, x0: &[f64]) -> Result<Self, SymbolicNlpError> {
        if x0.len() != self.n {
            return Err(SymbolicNlpError::Length {
                what: "start",
                expected: self.n,
                got: x0.len(),
            });
        }
        if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
            return Err(SymbolicNlpError::NotFinite {
                index,
                value: x0[index],
            });
        }
        self.x0 = x0.to_vec();
        Ok(self)
    }
}

impl NlpProblem for SymbolicNlp {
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
        let mut out = [0.0];
        self.f.eval(x, &mut out)?;
        Ok(out[0])
    }
    fn gradient(&mut self, x: &[f64], grad: &mut [f64]) -> EvalResult {
        self.grad.eval(x, grad)
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        self.g.eval(x, g)
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jac_pattern.clone()
    }
    fn jacobian_values(&mut self, x: &[f64], vals: &mut [f64]) -> EvalResult {
        self.jac.eval(x, vals)
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.hess_pattern.clone()
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
        vals: &mut [f64],
    ) -> EvalResult {
        if x.len() != self.n || lambda.len() != self.m {
            return Err(EvalError(format!(
                "hessian_values: expected x of length {} and lambda of length {}, got {} and {}",
                self.n,
                self.m,
                x.len(),
                lambda.len()
            )));
        }
        self.hess_in[..self.n].copy_from_slice(x);
        self.hess_in[self.n] = sigma;
        self.hess_in[self.n + 1..].copy_from_slice(lambda);
        self.hess.eval(&self.hess_in, vals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// HS 71 from expressions: values and derivatives against hand-written formulas.
    #[test]
    fn hs071_derivatives_match_hand_formulas() {
        let x = Expr::symbols("x", 4);
        let f = &x[0] * &x[3] * (&x[0] + &x[1] + &x[2]) + &x[2];
        let g = vec![
            &x[0] * &x[1] * &x[2] * &x[3],
            x.iter().map(|v| v * v).fold(Expr::from(0.0), |a, b| a + b),
        ];
        let mut p = SymbolicNlp::new(&x, &f, &g)
            .unwrap()
            .with_bounds(&[1.0; 4], &[5.0; 4])
            .unwrap()
            .with_constraint_bounds(&[25.0, 40.0], &[f64::INFINITY, 40.0])
            .unwrap()
            .with_start(&[1.0, 5.0, 5.0, 1.0])
            .unwrap();
        let xv = [1.3, 4.1, 3.7, 1.9];
        assert!((p.objective(&xv).unwrap() - (1.3 * 1.9 * (1.3 + 4.1 + 3.7) + 3.7)).abs() < 1e-12);
        let mut grad = [0.0; 4];
        p.gradient(&xv, &mut grad).unwrap();
        assert!((grad[0] - 1.9 * (2.0 * 1.3 + 4.1 + 3.7)).abs() < 1e-12);
        let pat = p.jacobian_structure();
        let mut jac = vec![0.0; pat.len()];
        p.jacobian_values(&xv, &mut jac).unwrap();
        for (k, &(r, c)) in pat.iter().enumerate() {
            let expected = if r == 0 {
                xv.iter()
                    .enumerate()
                    .filter(|&(j, _)| j != c)
                    .map(|(_, v)| v)
                    .product()
            } else {
                2.0 * xv[c]
            };
            assert!((jac[k] - expected).abs() < 1e-12, "({r},{c})");
        }
        assert_eq!(pat.len(), 8);
        let hp = p.hessian_structure();
        assert!(hp.iter().all(|&(r, c)| r >= c));
        let mut h = vec![0.0; hp.len()];
        p.hessian_values(&xv, 2.0, &[0.5, -1.5], &mut h).unwrap();
        let mut dense = [[0.0; 4]; 4];
        for (k, &(r, c)) in hp.iter().enumerate() {
            dense[r][c] += h[k];
        }
        // d2/dx0dx3 of 2 f + 0.5 x0x1x2x3: 2 (2 x0 + x1 + x2) + 0.5 x1 x2
        let want = 2.0 * (2.0 * 1.3 + 4.1 + 3.7) + 0.5 * 4.1 * 3.7;
        assert!((dense[3][0] - want).abs() < 1e-12);
        // d2/dx1^2 = 2 * (-1.5)
        assert!((dense[1][1] + 3.0).abs() < 1e-12);
    }

    #[test]
    fn bad_builder_input_is_a_typed_error() {
        let x = Expr::symbols("x", 2);
        let y = Expr::symbol("y");
        let f = &x[0] + &y;
        assert!(matches!(
            SymbolicNlp::new(&x, &f, &[]),
            Err(SymbolicNlpError::Ad(_))
        ));
        let p = SymbolicNlp::new(&x, &x[0], &[]).unwrap();
        assert!(matches!(
            p.clone().with_bounds(&[0.0, 2.0], &[1.0, 1.0]),
            Err(SymbolicNlpError::Bounds(BoundError::LowerAboveUpper {
                index: 1,
                ..
            }))
        ));
        assert!(matches!(
            p.clone().with_start(&[0.0]),
            Err(SymbolicNlpError::Length { .. })
        ));
        assert!(matches!(
            p.with_start(&[0.0, f64::NAN]),
            Err(SymbolicNlpError::NotFinite { index: 1, .. })
        ));
    }

    #[test]
    fn nan_output_is_an_evaluation_error() {
        let x = Expr::symbols("x", 1);
        let mut p = SymbolicNlp::new(&x, &x[0].ln(), &[]).unwrap();
        assert!(p.objective(&[-1.0]).is_err());
        assert!(p.objective(&[1.0]).is_ok());
    }
}
