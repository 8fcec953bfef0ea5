//! The transcribed NLP: knot functions compiled once, evaluated at every knot, and the sparse
//! Jacobian and Hessian assembled from their blocks plus the constant operator blocks.
//!
//! Every nonlinear piece is an *instance* of a small compiled function (dynamics, path
//! constraints, Lagrange integrand, boundary function) whose inputs are affine in the NLP
//! variables: a knot's variables with their scale factors, `t = (1 - s) t0 + s tf`, or for a
//! check point the interpolation row `sum_j l_j(s) X_j` (a check point is an instance of the
//! one path constraint it imposes, compiled alone on first use). With `y = c + M x` the chain
//! rule gives the NLP Jacobian `J_f M` and Hessian `M' H_f M` by scattering the small
//! functions' sparse values with precomputed coefficients; nothing of size "whole NLP" is ever
//! built symbolically.

use std::time::Instant;

use ocp_core::Model;

use crate::error::TranscribeError;
use crate::grid::Grid;
use crate::memory::try_zeros;

mod assemble;
mod eval;
pub mod export;
mod knots;
mod layout;
mod rows;

use assemble::{patterns, Instance};
use knots::KnotFn;
pub use knots::{point_symbols, KnotFunctions};
use layout::Inputs;
pub use layout::Layout;
use rows::Rows;
pub use rows::{CheckPoint, RowKind};

/// Times spent building the NLP.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BuildTimes {
    /// Model validation, grid, index maps, patterns.
    pub build_s: f64,
    /// Compilation of the knot functions and their symbolic Jacobians and Hessians.
    pub derivatives_s: f64,
}

/// The NLP of a transcribed optimal control problem.
pub struct TranscribedNlp {
    /// The grid.
    pub grid: Grid,
    /// The variable layout.
    pub layout: Layout,
    /// What each constraint row is.
    pub rows: Vec<RowKind>,
    /// The check points included.
    pub check_points: Vec<CheckPoint>,
    /// Build timings.
    pub times: BuildTimes,
    /// Scale of each NLP variable (physical = scale * NLP value).
    pub scale: Vec<f64>,
    x_l: Vec<f64>,
    x_u: Vec<f64>,
    g_l: Vec<f64>,
    g_u: Vec<f64>,
    x0: Vec<f64>,
    funcs: Vec<KnotFn>,
    instances: Vec<Instance>,
    /// The instance of the dynamics, and of the path function, at each grid point.
    dynamics_at: Vec<usize>,
    path_at: Vec<usize>,
    /// Linear part of g: (row, col, coef).
    linear: Vec<(usize, usize, f64)>,
    /// Jacobian index of each linear entry.
    linear_jac: Vec<usize>,
    jac_pattern: Vec<(usize, usize)>,
    hess_pattern: Vec<(usize, usize)>,
    /// The Hessian scatters of the instances, one after the other: `(ta, tb, NLP Hessian
    /// index)`.
    hess_scatter: Vec<(usize, usize, usize)>,
    // Caches and buffers.
    val_cache: Vec<f64>,
    val_x: Option<Vec<f64>>,
    jac_cache: Vec<f64>,
    jac_x: Option<Vec<f64>>,
    in_buf: Vec<f64>,
    out_buf: Vec<f64>,
    ws_f: Vec<ocp_ad::Workspace<f64>>,
    ws_j: Vec<ocp_ad::Workspace<f64>>,
    ws_h: Vec<ocp_ad::Workspace<f64>>,
}

impl TranscribedNlp {
    /// Transcribes `model` on `grid` with the given check points and initial guess (`x0` in
    /// physical units at the grid, or `None` for the model's guesses).
    pub fn new(
        model: &Model,
        grid: Grid,
        check_points: &[CheckPoint],
        start: Option<&[f64]>,
    ) -> Result<TranscribedNlp, TranscribeError> {
        let mut kf = KnotFunctions::new(model)?;
        let mut nlp = Self::with_functions(model, &mut kf, grid, check_points, start)?;
        nlp.times.build_s += kf.build_s;
        nlp.times.derivatives_s += kf.derivatives_s;
        Ok(nlp)
    }

    /// [`TranscribedNlp::new`] with knot functions compiled earlier (the refinement loop
    /// compiles them once per model, not once per round). The functions of the path
    /// constraints that `check_points` impose are compiled into `kf` on first use and reused
    /// by later calls; their compile time is this NLP's `times.derivatives_s`.
    pub fn with_functions(
        model: &Model,
        kf: &mut KnotFunctions,
        grid: Grid,
        check_points: &[CheckPoint],
        start: Option<&[f64]>,
    ) -> Result<TranscribedNlp, TranscribeError> {
        let (check_fns, derivatives_s) = kf.check_functions(model, check_points)?;
        let t_build = Instant::now();
        let layout = Layout::new(model, grid.len());
        let scale = layout.scales(model)?;
        let inputs = Inputs::new(model, layout, &scale, &grid);
        let rows = Rows::new(
            model,
            kf,
            &grid,
            layout,
            &scale,
            &inputs,
            check_points,
            &check_fns,
        );
        let (x_l, x_u) = layout.bounds(model, &scale)?;
        let funcs = kf.funcs.clone();
        let p = patterns(&funcs, &rows.linear, rows.sites);
        let max_in = funcs.iter().map(|f| f.n_in + f.n_out).max().unwrap_or(0);
        let max_out = funcs
            .iter()
            .map(|f| {
                f.n_out
                    .max(f.jac.pattern.rows.len())
                    .max(f.hess.pattern.rows.len())
            })
            .max()
            .unwrap_or(0);
        let mut nlp = TranscribedNlp {
            layout,
            rows: rows.kinds,
            check_points: check_points.to_vec(),
            times: BuildTimes {
                build_s: 0.0,
                derivatives_s,
            },
            x_l,
            x_u,
            g_l: rows.g_l,
            g_u: rows.g_u,
            x0: try_zeros(layout.n(), "the starting point")?,
            instances: p.instances,
            dynamics_at: rows.dynamics_at,
            path_at: rows.path_at,
            linear: rows.linear,
            linear_jac: p.linear_jac,
            jac_pattern: p.jac_pattern,
            hess_pattern: p.hess_pattern,
            hess_scatter: p.hess_scatter,
            val_cache: try_zeros(p.n_vals, "the function values")?,
            val_x: None,
            jac_cache: try_zeros(p.n_jac, "the Jacobian values")?,
            jac_x: None,
            in_buf: vec![0.0; max_in],
            out_buf: vec![0.0; max_out],
            ws_f: funcs.iter().map(|k| k.f.workspace()).collect(),
            ws_j: funcs.iter().map(|k| k.jac.function.workspace()).collect(),
            ws_h: funcs.iter().map(|k| k.hess.function.workspace()).collect(),
            funcs,
            grid,
            scale,
        };
        nlp.x0 = nlp.initial_guess(model, start)?;
        nlp.times.build_s = t_build.elapsed().as_secs_f64();
        Ok(nlp)
    }

    /// The starting point: given physical grid values (or the model's guesses), with the
    /// derivative pseudo-states set consistently (`w = e`, `d = Dd w / (tf - t0)`).
    fn initial_guess(
        &mut self,
        model: &Model,
        start: Option<&[f64]>,
    ) -> Result<Vec<f64>, TranscribeError> {
        let n = self.layout.n();
        let l = self.layout;
        let mut x = try_zeros(n, "the starting point")?;
        let (mut t0, mut tf) = (model.t0_kind.guess(), model.tf_kind.guess());
        let given = match start {
            Some(s) if s.len() == n => {
                for c in 0..n {
                    x[c] = s[c] / self.scale[c];
                }
                if let Some(c) = l.t0_col {
                    t0 = x[c];
                }
                if let Some(c) = l.tf_col {
                    tf = x[c];
                }
                true
            }
            Some(s) => {
                return Err(TranscribeError::InvalidStart {
                    expected: n,
                    got: s.len(),
                })
            }
            None => false,
        };
        if !given {
            let grid_vars: Vec<&ocp_core::Variable> = model.grid().collect();
            for j in 0..l.n_points {
                for (v, var) in grid_vars.iter().enumerate() {
                    let c = l.col(j, v);
                    let val = Model::guess_value(var, self.grid.s[j], t0, tf);
                    x[c] = val / self.scale[c];
                }
            }
            for (i, p) in model.parameters.iter().enumerate() {
                let c = l.p_col(i);
                let g = p
                    .guess
                    .as_ref()
                    .map(|g| g.value(0.0, t0))
                    .unwrap_or(p.bounds.typical());
                x[c] = p.bounds.clamp(g) / self.scale[c];
            }
            if let Some(c) = l.t0_col {
                x[c] = t0;
            }
            if let Some(c) = l.tf_col {
                x[c] = tf;
            }
        }
        // Consistent derivative pseudo-states, in order (later ones may use earlier d's).
        for k in 0..l.nd {
            let wk = l.ns + l.nc + l.nd + k;
            let dk = l.ns + l.nc + k;
            let mut w = vec![0.0; l.n_points];
            for (j, wj) in w.iter_mut().enumerate() {
                let vals = self.site_outputs(self.path_at[j], &x)?;
                // Outputs of path: [user path..., w_k - e_k]; e = w - output.
                let n_user = vals.len() - l.nd;
                let wc = l.col(j, wk);
                *wj = x[wc] * self.scale[wc] - vals[n_user + k];
            }
            for j in 0..l.n_points {
                let c = l.col(j, wk);
                x[c] = w[j] / self.scale[c];
            }
            for j in 0..l.n_points {
                let dw: f64 = self.grid.diff[j].iter().map(|&(i, a)| a * w[i]).sum();
                let c = l.col(j, dk);
                x[c] = dw / (tf - t0) / self.scale[c];
            }
        }
        Ok(x)
    }

    /// Outputs of the knot function of instance `i` (physical values) at NLP point `x`.
    fn site_outputs(&self, i: usize, x: &[f64]) -> Result<Vec<f64>, TranscribeError> {
        let inst = &self.instances[i];
        let ins: Vec<f64> = inst.inputs.iter().map(|a| a.eval(x)).collect();
        Ok(self.funcs[inst.func].f.eval(&ins)?)
    }

    /// The scaled dynamics `G_j = (tf - t0) f(z_j)` (and `(tf - t0) d_j`) at every grid point,
    /// at NLP point `x`: `out[j][i]` (empty without dynamics).
    pub(crate) fn scaled_dynamics(&self, x: &[f64]) -> Result<Vec<Vec<f64>>, TranscribeError> {
        self.dynamics_at
            .iter()
            .map(|&i| self.site_outputs(i, x))
            .collect()
    }

    /// Physical value of NLP variable `c` at `x`.
    pub fn physical(&self, x: &[f64], c: usize) -> f64 {
        x[c] * self.scale[c]
    }

    /// Checks that the dynamics and the whole-interval path constraints are finite at the
    /// starting point; otherwise the error names the first equation that is not, and the time.
    pub(crate) fn check_start(&self, model: &Model) -> Result<(), TranscribeError> {
        let x = &self.x0;
        let l = self.layout;
        let t0 = l.t0_col.map_or_else(|| model.t0_kind.guess(), |c| x[c]);
        let tf = l.tf_col.map_or_else(|| model.tf_kind.guess(), |c| x[c]);
        let path_c: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == ocp_core::At::Path)
            .collect();
        let der_name = |k: usize| format!("the definition of `{}`", model.der_vars[k].name);
        for j in 0..l.n_points {
            let t = t0 + (tf - t0) * self.grid.s[j];
            let not_finite =
                |site: Option<&usize>| -> Result<Option<(usize, f64)>, TranscribeError> {
                    let Some(&i) = site else { return Ok(None) };
                    let out = self.site_outputs(i, x)?;
                    Ok(out.iter().position(|v| !v.is_finite()).map(|k| (k, out[k])))
                };
            if let Some((k, value)) = not_finite(self.dynamics_at.get(j))? {
                let equation = match model.states.get(k) {
                    Some(state) => format!("the dynamics of `{}`", state.name),
                    None => der_name(k - l.ns),
                };
                return Err(TranscribeError::NotFiniteAtGuess { equation, t, value });
            }
            if let Some((k, value)) = not_finite(self.path_at.get(j))? {
                let equation = match path_c.get(k) {
                    Some(&c) => format!("path constraint `{}`", model.path[c].name),
                    None => der_name(k - path_c.len()),
                };
                return Err(TranscribeError::NotFiniteAtGuess { equation, t, value });
            }
        }
        Ok(())
    }

    /// Number of nonlinear knot-function instances (for reports).
    pub fn n_instances(&self) -> usize {
        self.instances.len()
    }
}
