//! The SQP's view of the callbacks: counted, timed and checked for finiteness, and the
//! primal point with everything evaluated there.

use std::time::Instant;

use super::Sqp;
use crate::problem::NlpProblem;
use crate::result::Statistics;

/// Counting, timing, finiteness-checking wrapper of the callbacks.
pub(super) struct Oracle<'p, P: ?Sized> {
    pub p: &'p mut P,
    pub stats: Statistics,
}

impl<P: NlpProblem + ?Sized> Oracle<'_, P> {
    fn timed<T>(&mut self, f: impl FnOnce(&mut P) -> Option<T>) -> Option<T> {
        let t = Instant::now();
        let r = f(self.p);
        self.stats.time_eval_s += t.elapsed().as_secs_f64();
        r
    }
    fn objective(&mut self, x: &[f64]) -> Option<f64> {
        self.stats.n_obj += 1;
        self.timed(|p| p.objective(x).ok().filter(|v| v.is_finite()))
    }
    fn gradient(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_grad += 1;
        self.timed(|p| p.gradient(x, out).ok())
            .filter(|_| all_finite(out))
    }
    fn constraints(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_con += 1;
        self.timed(|p| p.constraints(x, out).ok())
            .filter(|_| all_finite(out))
    }
    fn jacobian(&mut self, x: &[f64], out: &mut [f64]) -> Option<()> {
        self.stats.n_jac += 1;
        self.timed(|p| p.jacobian_values(x, out).ok())
            .filter(|_| all_finite(out))
    }
    /// The Hessian of `sigma f + lambda' g` in the order of the validated pattern.
    pub fn hessian(
        &mut self,
        x: &[f64],
        sigma: f64,
        lambda: &[f64],
        out: &mut [f64],
    ) -> Option<()> {
        self.stats.n_hess += 1;
        self.timed(|p| p.hessian_values(x, sigma, lambda, out).ok())
            .filter(|_| all_finite(out))
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// One primal point with everything evaluated there.
#[derive(Clone)]
pub(super) struct Point {
    pub x: Vec<f64>,
    pub f: f64,
    pub g: Vec<f64>,
    pub grad: Vec<f64>,
    pub jac: Vec<f64>,
}

impl<P: NlpProblem + ?Sized> Sqp<'_, P> {
    /// Evaluates f, g (and, if `derivs`, grad and J) at `x`; `None` if an evaluation fails.
    pub(super) fn eval(&mut self, x: Vec<f64>, derivs: bool) -> Option<Point> {
        let d = &self.data;
        let mut pt = Point {
            f: 0.0,
            g: vec![0.0; d.m],
            grad: vec![0.0; d.n],
            jac: vec![0.0; d.jac.len()],
            x,
        };
        pt.f = self.oracle.objective(&pt.x)?;
        self.oracle.constraints(&pt.x, &mut pt.g)?;
        if derivs {
            self.derivs(&mut pt)?;
        }
        Some(pt)
    }

    /// Evaluates grad f and J at `pt` (f and g known).
    pub(super) fn derivs(&mut self, pt: &mut Point) -> Option<()> {
        self.oracle.gradient(&pt.x, &mut pt.grad)?;
        self.oracle.jacobian(&pt.x, &mut pt.jac)
    }
}
