//! Gradient-based NLP scaling (Ipopt's `nlp_scaling_method = gradient-based`): the objective
//! and each constraint are scaled down so that their gradients at the starting point are at
//! most `nlp_scaling_max_gradient` in max norm; nothing is scaled up.

use crate::options::{Options, ScalingMethod};

/// A Jacobian: pattern and values.
pub(crate) type JacobianRef<'a> = (&'a [(usize, usize)], &'a [f64]);

/// Scaling factors: `f_scaled = f * f`, `g_scaled_i = g_i * g[i]`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Scaling {
    pub f: f64,
    pub g: Vec<f64>,
}

impl Scaling {
    pub fn identity(m: usize) -> Self {
        Scaling {
            f: 1.0,
            g: vec![1.0; m],
        }
    }
}

fn factor(max_abs: f64, opts: &Options) -> f64 {
    if max_abs > opts.nlp_scaling_max_gradient {
        (opts.nlp_scaling_max_gradient / max_abs).max(opts.nlp_scaling_min_value)
    } else {
        1.0
    }
}

/// Factors from the gradient and the Jacobian at the start (either may be unavailable, e.g.
/// when the evaluation failed: then that part is not scaled). Only free variables count.
pub(crate) fn gradient_based(
    opts: &Options,
    grad: Option<&[f64]>,
    jac: Option<JacobianRef<'_>>,
    w_of_x: &[Option<usize>],
    m: usize,
) -> Scaling {
    let mut s = Scaling::identity(m);
    s.f = opts.obj_scaling_factor;
    if opts.nlp_scaling_method == ScalingMethod::None {
        return s;
    }
    if let Some(grad) = grad {
        let mx = grad
            .iter()
            .zip(w_of_x)
            .filter(|(_, w)| w.is_some())
            .fold(0.0f64, |a, (g, _)| a.max(g.abs()));
        s.f *= factor(mx * opts.obj_scaling_factor.abs(), opts);
    }
    if let Some((pattern, vals)) = jac {
        let mut row_max = vec![0.0f64; m];
        for (&(r, c), v) in pattern.iter().zip(vals) {
            if w_of_x[c].is_some() {
                row_max[r] = row_max[r].max(v.abs());
            }
        }
        for i in 0..m {
            s.g[i] = factor(row_max[i], opts);
        }
    }
    s
}
