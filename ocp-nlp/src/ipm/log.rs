//! The Ipopt-style iteration log, written to stderr or a shared buffer when `print_level > 0`.

use std::io::Write;

use super::{residuals::Errors, Ipm, Outcome};
use crate::options::{Options, Output};

/// Log sink and verbosity.
#[derive(Debug, Clone)]
pub(crate) struct Log {
    level: u8,
    out: Output,
}

/// `v` in Ipopt's exponent format, e.g. `1.6109693e+01`.
pub(crate) fn sci(v: f64, prec: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let s = format!("{v:.prec$e}");
    match s.split_once('e') {
        Some((mant, exp)) => {
            let e: i32 = exp.parse().unwrap_or(0);
            format!("{mant}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
        }
        None => s,
    }
}

impl Log {
    pub fn new(opts: &Options) -> Log {
        Log {
            level: opts.print_level,
            out: opts.output.clone(),
        }
    }

    fn write(&self, s: &str) {
        match &self.out {
            Output::Stderr => {
                let _ = writeln!(std::io::stderr(), "{s}");
            }
            Output::Buffer(b) => {
                if let Ok(mut b) = b.lock() {
                    b.push_str(s);
                    b.push('\n');
                }
            }
        }
    }

    pub fn header(&self, n: usize, m: usize, nnz_jac: usize, nnz_hess: usize) {
        if self.level == 0 {
            return;
        }
        self.write(&format!(
            "ocp-nlp interior point (Wächter & Biegler 2006)\n\
             variables (incl. slacks): {n}, equality constraints: {m}\n\
             nonzeros in Jacobian: {nnz_jac}, in Hessian: {nnz_hess}\n"
        ));
    }

    #[allow(clippy::too_many_arguments)]
    pub fn line(
        &self,
        iter: usize,
        resto: bool,
        obj: f64,
        e: &Errors,
        mu: f64,
        step: &super::StepInfo,
    ) {
        if self.level < 5 {
            return;
        }
        if iter.is_multiple_of(10) {
            self.write(
                "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls",
            );
        }
        let rg = if step.reg > 0.0 {
            format!("{:5.1}", step.reg.log10())
        } else {
            "    -".to_string()
        };
        self.write(&format!(
            "{:4}{} {:>14} {:>8} {:>8} {:5.1} {:>8} {} {:>8} {:>8}{} {:2}",
            iter,
            if resto { 'r' } else { ' ' },
            sci(obj, 7),
            sci(e.unscaled_pr, 2),
            sci(e.dual, 2),
            mu.log10(),
            sci(step.d_norm, 2),
            rg,
            sci(step.alpha_du, 2),
            sci(step.alpha_pr, 2),
            step.tag,
            step.ls
        ));
    }

    pub fn footer(&self, outcome: Outcome, iters: usize) {
        if self.level == 0 {
            return;
        }
        let msg = match outcome {
            Outcome::Solved => "Optimal Solution Found.",
            Outcome::Acceptable => "Solved To Acceptable Level.",
            Outcome::MaxIter => "Maximum Number of Iterations Exceeded.",
            Outcome::MaxTime => "Maximum wall time exceeded.",
            Outcome::Diverging => "Iterates diverging; problem might be unbounded.",
            Outcome::UserStop => "Stopping optimization at current point as requested by user.",
            Outcome::Infeasible => {
                "Converged to a point of local infeasibility. Problem may be infeasible."
            }
            Outcome::EvalError => "Invalid number in NLP function or derivative detected.",
            _ => "Restoration phase failed / numerical failure.",
        };
        self.write(&format!("\nNumber of iterations: {iters}\nEXIT: {msg}"));
    }

    pub fn message(&self, s: &str) {
        if self.level >= 5 {
            self.write(s);
        }
    }
}

impl Ipm<'_> {
    pub(crate) fn print_iteration(&self, e: &Errors) {
        let obj = self.f / self.prob.obj_scale();
        self.log
            .line(self.iter, self.resto, obj, e, self.mu, &self.last);
    }
}
