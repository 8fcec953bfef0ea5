//! The NLP callbacks: values, gradient, constraints, Jacobian and Hessian of the Lagrangian,
//! each a pass over the knot-function instances that scatters their small results.

use ocp_nlp::{EvalError, EvalResult, NlpProblem};

use super::assemble::Target;
use super::TranscribedNlp;

impl TranscribedNlp {
    fn eval_values(&mut self, x: &[f64]) -> EvalResult {
        if self.val_x.as_deref() == Some(x) {
            return Ok(());
        }
        for inst in &self.instances {
            let kf = &self.funcs[inst.func];
            for (b, a) in self.in_buf.iter_mut().zip(&inst.inputs) {
                *b = a.eval(x);
            }
            let out = &mut self.val_cache[inst.val_at..inst.val_at + kf.n_out];
            kf.f.eval_into(&self.in_buf[..kf.n_in], out, &mut self.ws_f[inst.func])
                .map_err(|e| EvalError(format!("{}: {e}", kf.name)))?;
            if out.iter().any(|v| !v.is_finite()) {
                return Err(EvalError(format!("{} is not finite", kf.name)));
            }
        }
        self.val_x = Some(x.to_vec());
        Ok(())
    }

    fn eval_jac(&mut self, x: &[f64]) -> EvalResult {
        if self.jac_x.as_deref() == Some(x) {
            return Ok(());
        }
        for inst in &self.instances {
            let kf = &self.funcs[inst.func];
            for (b, a) in self.in_buf.iter_mut().zip(&inst.inputs) {
                *b = a.eval(x);
            }
            let nnz = kf.jac.pattern.rows.len();
            let out = &mut self.jac_cache[inst.jac_at..inst.jac_at + nnz];
            kf.jac
                .function
                .eval_into(&self.in_buf[..kf.n_in], out, &mut self.ws_j[inst.func])
                .map_err(|e| EvalError(format!("{} Jacobian: {e}", kf.name)))?;
            if out.iter().any(|v| !v.is_finite()) {
                return Err(EvalError(format!("{} Jacobian is not finite", kf.name)));
            }
        }
        self.jac_x = Some(x.to_vec());
        Ok(())
    }
}

impl NlpProblem for TranscribedNlp {
    fn n(&self) -> usize {
        self.layout.n()
    }

    fn m(&self) -> usize {
        self.rows.len()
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
        self.eval_values(x)?;
        let mut f = 0.0;
        for inst in &self.instances {
            for (k, targets) in inst.outputs.iter().enumerate() {
                for &(t, c) in targets {
                    if t == Target::Objective {
                        f += c * self.val_cache[inst.val_at + k];
                    }
                }
            }
        }
        Ok(f)
    }

    fn gradient(&mut self, x: &[f64], grad: &mut [f64]) -> EvalResult {
        self.eval_jac(x)?;
        grad.fill(0.0);
        for inst in &self.instances {
            for &(e, col, c) in &inst.grad_map {
                grad[col] += c * self.jac_cache[inst.jac_at + e];
            }
        }
        Ok(())
    }

    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        self.eval_values(x)?;
        g.fill(0.0);
        for &(r, c, a) in &self.linear {
            g[r] += a * x[c];
        }
        for inst in &self.instances {
            for (k, targets) in inst.outputs.iter().enumerate() {
                for &(t, c) in targets {
                    if let Target::Row(r) = t {
                        g[r] += c * self.val_cache[inst.val_at + k];
                    }
                }
            }
        }
        Ok(())
    }

    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.jac_pattern.clone()
    }

    fn jacobian_values(&mut self, x: &[f64], vals: &mut [f64]) -> EvalResult {
        self.eval_jac(x)?;
        vals.fill(0.0);
        for (&(_, _, a), &idx) in self.linear.iter().zip(&self.linear_jac) {
            vals[idx] += a;
        }
        for inst in &self.instances {
            for &(e, idx, c) in &inst.jac_map {
                vals[idx] += c * self.jac_cache[inst.jac_at + e];
            }
        }
        Ok(())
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
        vals.fill(0.0);
        for inst in &self.instances {
            if inst.hess_map.is_empty() {
                continue;
            }
            let kf = &self.funcs[inst.func];
            let mut any = false;
            for (b, a) in self.in_buf.iter_mut().zip(&inst.inputs) {
                *b = a.eval(x);
            }
            for (k, targets) in inst.outputs.iter().enumerate() {
                let mut w = 0.0;
                for &(t, c) in targets {
                    w += c * match t {
                        Target::Row(r) => lambda[r],
                        Target::Objective => sigma,
                    };
                }
                any |= w != 0.0;
                self.in_buf[kf.n_in + k] = w;
            }
            if !any {
                continue;
            }
            let nnz = kf.hess.pattern.rows.len();
            let out = &mut self.out_buf[..nnz];
            kf.hess
                .function
                .eval_into(
                    &self.in_buf[..kf.n_in + kf.n_out],
                    out,
                    &mut self.ws_h[inst.func],
                )
                .map_err(|e| EvalError(format!("{} Hessian: {e}", kf.name)))?;
            for he in &inst.hess_map {
                let (a, b) = (&inst.inputs[he.k1].terms, &inst.inputs[he.k2].terms);
                let h = out[he.e];
                for &(ta, tb, idx) in &self.hess_scatter[he.scatter.clone()] {
                    vals[idx] += a[ta].1 * b[tb].1 * h;
                }
            }
        }
        if vals.iter().any(|v| !v.is_finite()) {
            return Err(EvalError("Hessian is not finite".into()));
        }
        Ok(())
    }
}
