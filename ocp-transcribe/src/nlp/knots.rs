//! The knot functions: the model's dynamics, path, endpoint, running-cost and boundary
//! expressions compiled once, with their sparse Jacobians and Lagrangian Hessians, as
//! functions of one grid point's inputs `[x, u, d, w, p, t, t0, tf]`.

use std::time::Instant;

use ocp_ad::{Expr, Function, SparseFunction};
use ocp_core::{At, Model};

use super::CheckPoint;
use crate::error::TranscribeError;

/// A compiled knot function with its derivatives.
#[derive(Clone)]
pub(super) struct KnotFn {
    pub name: String,
    pub f: Function,
    pub jac: SparseFunction,
    pub hess: SparseFunction,
    pub n_in: usize,
    pub n_out: usize,
}

/// Compiles a knot function with its sparse Jacobian and Lagrangian Hessian.
fn compile(name: &str, inputs: &[Expr], outputs: &[Expr]) -> Result<KnotFn, TranscribeError> {
    let f = Function::new(name, inputs, outputs)?;
    let jac = f.jacobian()?;
    let hess = f.hessian_of_weighted_sum()?;
    Ok(KnotFn {
        name: name.to_string(),
        n_in: inputs.len(),
        n_out: outputs.len(),
        f,
        jac,
        hess,
    })
}

/// Symbols of a knot function, in input order: `[x, u, d, w, p, t, t0, tf, q]` (`q` the
/// fixed parameters, inputs whose values the transcription holds).
pub fn point_symbols(model: &Model) -> Vec<Expr> {
    let mut s: Vec<Expr> = model.grid().map(|v| v.symbol.clone()).collect();
    s.extend(model.derivatives.iter().map(|d| d.value.clone()));
    s.extend(model.parameters.iter().map(|v| v.symbol.clone()));
    s.extend([model.t.clone(), model.t0.clone(), model.tf.clone()]);
    s.extend(model.fixed_parameter_symbols());
    s
}

/// The knot functions of a model, compiled once with their sparse Jacobians and Lagrangian
/// Hessians: dynamics, path constraints (with the `der` definitions), start/end constraints,
/// Lagrange integrand, boundary function (with the Mayer cost), each constraint at a point
/// (`At::Point`) alone, and each path constraint alone once a check point imposes it ([`TranscribedNlp::with_functions`](super::TranscribedNlp::with_functions) compiles those on
/// the caller's thread, which owns the model's expressions).
#[derive(Clone)]
pub struct KnotFunctions {
    pub(super) funcs: Vec<KnotFn>,
    pub(super) dyn_fn: Option<usize>,
    pub(super) path_fn: Option<usize>,
    pub(super) start_fn: Option<usize>,
    pub(super) end_fn: Option<usize>,
    pub(super) lag_fn: Option<usize>,
    pub(super) bnd_fn: Option<usize>,
    pub(super) path_c: Vec<usize>,
    pub(super) start_c: Vec<usize>,
    pub(super) end_c: Vec<usize>,
    /// The constraints at a point (`At::Point(s)`): `(constraint, s, function)`.
    pub(super) point_c: Vec<(usize, f64, usize)>,
    pub(super) mayer: bool,
    /// Per whole-interval path constraint (position in `path_c`): its function alone, for the
    /// check points, compiled when the first check point imposes it.
    pub(super) check_fn: Vec<Option<usize>>,
    /// Seconds spent building the symbolic knot expressions.
    pub build_s: f64,
    /// Seconds spent compiling them and their derivatives.
    pub derivatives_s: f64,
}

impl KnotFunctions {
    /// Builds and compiles the knot functions of `model`.
    pub fn new(model: &Model) -> Result<KnotFunctions, TranscribeError> {
        let t_build = Instant::now();
        // Symbolic knot functions (compiled below, timed separately).
        let syms = point_symbols(model);
        let (t0s, tfs) = (&model.t0, &model.tf);
        let dt = tfs - t0s;
        let mut dyn_out: Vec<Expr> = model.dynamics.iter().map(|f| &dt * f).collect();
        dyn_out.extend(model.der_vars.iter().map(|d| &dt * &d.symbol));
        let path_c: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == At::Path)
            .collect();
        let mut path_out: Vec<Expr> = path_c.iter().map(|&c| model.path[c].expr.clone()).collect();
        path_out.extend(model.derivatives.iter().map(|d| &d.value - &d.of));
        let start_c: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == At::Initial)
            .collect();
        let end_c: Vec<usize> = (0..model.path.len())
            .filter(|&c| model.path[c].at == At::Final)
            .collect();
        let lagr = model.lagrange.as_constant() != Some(0.0);
        let mayer = model.mayer.as_constant() != Some(0.0);
        let bnd_in = model.boundary_symbols();
        let mut bnd_out: Vec<Expr> = model.boundary.iter().map(|b| b.expr.clone()).collect();
        if mayer {
            bnd_out.push(model.mayer.clone());
        }
        let build_s = t_build.elapsed().as_secs_f64();

        let t_der = Instant::now();
        let mut funcs = Vec::new();
        let mut add =
            |name: &str, ins: &[Expr], outs: &[Expr]| -> Result<Option<usize>, TranscribeError> {
                if outs.is_empty() {
                    return Ok(None);
                }
                funcs.push(compile(name, ins, outs)?);
                Ok(Some(funcs.len() - 1))
            };
        let dyn_fn = add("dynamics", &syms, &dyn_out)?;
        let path_fn = add("path", &syms, &path_out)?;
        let start_fn = add(
            "path_start",
            &syms,
            &start_c
                .iter()
                .map(|&c| model.path[c].expr.clone())
                .collect::<Vec<_>>(),
        )?;
        let end_fn = add(
            "path_end",
            &syms,
            &end_c
                .iter()
                .map(|&c| model.path[c].expr.clone())
                .collect::<Vec<_>>(),
        )?;
        let lag_fn = if lagr {
            add("lagrange", &syms, &[&dt * &model.lagrange])?
        } else {
            None
        };
        let bnd_fn = add("boundary", &bnd_in, &bnd_out)?;
        let mut point_c = Vec::new();
        for (c, pc) in model.path.iter().enumerate() {
            if let At::Point(s) = pc.at {
                let name = format!("point[{}]", pc.name);
                funcs.push(compile(&name, &syms, std::slice::from_ref(&pc.expr))?);
                point_c.push((c, s, funcs.len() - 1));
            }
        }
        let derivatives_s = t_der.elapsed().as_secs_f64();
        Ok(KnotFunctions {
            funcs,
            dyn_fn,
            path_fn,
            start_fn,
            end_fn,
            lag_fn,
            bnd_fn,
            check_fn: vec![None; path_c.len()],
            path_c,
            start_c,
            end_c,
            point_c,
            mayer,
            build_s,
            derivatives_s,
        })
    }

    /// Number of compiled knot functions, the check-point functions compiled so far included
    /// (refinement rounds reuse them).
    pub fn n_functions(&self) -> usize {
        self.funcs.len()
    }

    /// The function of each check point (`None` for a bound's, whose row is linear),
    /// compiling that of each path constraint the points impose on first use: a check point
    /// imposes one constraint, and evaluating the whole path function (every constraint and
    /// derivative definition) there would cost that many times more. Also returns the
    /// seconds spent compiling (0 when every constraint had its function).
    pub(super) fn check_functions(
        &mut self,
        model: &Model,
        check_points: &[CheckPoint],
    ) -> Result<(Vec<Option<usize>>, f64), TranscribeError> {
        let mut spent = 0.0;
        let mut syms = None;
        let n_grid = model.grid().count();
        let mut out = Vec::with_capacity(check_points.len());
        for &cp in check_points {
            if cp.bound {
                if cp.c >= n_grid {
                    return Err(TranscribeError::NoSuchCheckVariable {
                        point: cp,
                        grid_variables: n_grid,
                    });
                }
                out.push(None);
                continue;
            }
            let Some(pos) = self.path_c.iter().position(|&c| c == cp.c) else {
                return Err(TranscribeError::NotAPathConstraint { point: cp });
            };
            if self.check_fn[pos].is_none() {
                let t = Instant::now();
                let syms = syms.get_or_insert_with(|| point_symbols(model));
                let name = format!("path[{}]", model.path[cp.c].name);
                let kf = compile(&name, syms, std::slice::from_ref(&model.path[cp.c].expr))?;
                self.funcs.push(kf);
                self.check_fn[pos] = Some(self.funcs.len() - 1);
                spent += t.elapsed().as_secs_f64();
            }
            out.push(self.check_fn[pos]);
        }
        Ok((out, spent))
    }
}
