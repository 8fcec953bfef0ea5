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

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::time::Instant;

use ocp_ad::{Expr, Function, SparseFunction, Workspace};
use ocp_core::{At, Bounds, Model};
use ocp_nlp::{EvalError, EvalResult, NlpProblem};

use crate::error::TranscribeError;
use crate::grid::Grid;

pub mod export;

/// A fast hasher for the integer keys of the pattern maps (the default SipHash dominated
/// the build of NLPs with many check points, whose interpolation rows give dense blocks).
#[derive(Default)]
struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// Map from a `(row, col)` pattern entry to its index.
type PairMap = HashMap<(usize, usize), usize, BuildHasherDefault<PairHasher>>;

/// An affine input `offset + sum_k c_k x[col_k]`.
#[derive(Debug, Clone, Default)]
struct Affine {
    offset: f64,
    terms: Vec<(usize, f64)>,
}

impl Affine {
    fn eval(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .fold(self.offset, |acc, &(c, a)| acc + a * x[c])
    }
}

/// Per output of an instance, where it goes and with which coefficient.
type Targets = Vec<Vec<(Target, f64)>>;

/// Where an output of an instance goes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Target {
    Row(usize),
    Objective,
}

/// A compiled knot function with its derivatives.
#[derive(Clone)]
struct KnotFn {
    name: String,
    f: Function,
    jac: SparseFunction,
    hess: SparseFunction,
    n_in: usize,
    n_out: usize,
}

/// An entry `h` of a knot function's Hessian at inputs `(k1, k2)` in one instance: it adds
/// `a_ta b_tb h` at NLP Hessian index `idx` for each `(ta, tb, idx)` of its scatter, with `a`,
/// `b` the terms of inputs `k1`, `k2`. A scatter (the pairs of terms that land in the lower
/// triangle, with their indices) serves every instance whose two inputs have the same
/// columns: all check points on a pseudospectral grid share them, whose interpolation rows
/// span every knot (a map per instance would stream `(N + 1)^2` entries per Hessian entry).
struct HessEntry {
    e: usize,
    k1: usize,
    k2: usize,
    scatter: std::ops::Range<usize>,
}

/// One evaluation site of a knot function.
struct Instance {
    func: usize,
    inputs: Vec<Affine>,
    outputs: Vec<Vec<(Target, f64)>>,
    /// (small Jacobian entry, NLP Jacobian index, coefficient)
    jac_map: Vec<(usize, usize, f64)>,
    /// (small Jacobian entry, gradient column, coefficient)
    grad_map: Vec<(usize, usize, f64)>,
    /// The small Hessian entries and their scatters.
    hess_map: Vec<HessEntry>,
    /// Offsets of this instance's values in the caches.
    val_at: usize,
    jac_at: usize,
}

/// What a group of constraint rows is, for reports and multipliers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum RowKind {
    /// Dynamics defect of a state (index) for defect row `r` of the grid.
    Defect {
        /// State index.
        state: usize,
        /// Defect row of the grid.
        r: usize,
    },
    /// Definition of a derivative's pseudo-state and its differentiation, at grid point `j`.
    Derivative {
        /// Derivative index.
        k: usize,
        /// Grid point.
        j: usize,
    },
    /// A path constraint (index into the model's path constraints) at grid point `j`.
    Path {
        /// Constraint index.
        c: usize,
        /// Grid point.
        j: usize,
    },
    /// A path constraint imposed at a check point `s` through the interpolant.
    Check {
        /// Constraint index.
        c: usize,
        /// Normalised time.
        s: f64,
    },
    /// A variable bound imposed at a check point through the interpolant.
    CheckBound {
        /// Grid variable index.
        v: usize,
        /// Normalised time.
        s: f64,
    },
    /// A boundary constraint.
    Boundary {
        /// Constraint index.
        c: usize,
    },
}

/// A check point: the path constraint `c` (or, for `bound = true`, the bounds of grid variable
/// `c`) imposed at normalised time `s` through the interpolant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CheckPoint {
    /// Normalised time in `(0, 1)`.
    pub s: f64,
    /// Path constraint index, or grid variable index when `bound` is true.
    pub c: usize,
    /// Whether this checks a variable bound rather than a path constraint.
    pub bound: bool,
}

/// Times spent building the NLP.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BuildTimes {
    /// Model validation, grid, index maps, patterns.
    pub build_s: f64,
    /// Compilation of the knot functions and their symbolic Jacobians and Hessians.
    pub derivatives_s: f64,
}

/// The variable layout at one grid point: `[x, u, d, w]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// States.
    pub ns: usize,
    /// Controls.
    pub nc: usize,
    /// Derivatives (and as many pseudo-states).
    pub nd: usize,
    /// Parameters.
    pub np: usize,
    /// Grid points.
    pub n_points: usize,
    /// Column of `t0` if free.
    pub t0_col: Option<usize>,
    /// Column of `tf` if free.
    pub tf_col: Option<usize>,
}

impl Layout {
    /// Variables per grid point.
    pub fn nz(&self) -> usize {
        self.ns + self.nc + 2 * self.nd
    }
    /// Column of grid variable `v` (0..nz) at point `j`.
    pub fn col(&self, j: usize, v: usize) -> usize {
        j * self.nz() + v
    }
    /// Column of parameter `i`.
    pub fn p_col(&self, i: usize) -> usize {
        self.n_points * self.nz() + i
    }
    /// Number of NLP variables.
    pub fn n(&self) -> usize {
        self.n_points * self.nz()
            + self.np
            + usize::from(self.t0_col.is_some())
            + usize::from(self.tf_col.is_some())
    }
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
    /// Linear part of g: (row, col, coef).
    linear: Vec<(usize, usize, f64)>,
    /// Jacobian index of each linear entry.
    linear_jac: Vec<usize>,
    jac_pattern: Vec<(usize, usize)>,
    hess_pattern: Vec<(usize, usize)>,
    /// The scatters of [`HessEntry`], one after the other: `(ta, tb, NLP Hessian index)`.
    hess_scatter: Vec<(usize, usize, usize)>,
    // Caches and buffers.
    val_cache: Vec<f64>,
    val_x: Option<Vec<f64>>,
    jac_cache: Vec<f64>,
    jac_x: Option<Vec<f64>>,
    in_buf: Vec<f64>,
    out_buf: Vec<f64>,
    ws_f: Vec<Workspace<f64>>,
    ws_j: Vec<Workspace<f64>>,
    ws_h: Vec<Workspace<f64>>,
    dyn_fn: Option<usize>,
    path_fn: Option<usize>,
}

fn compile(name: &str, inputs: &[Expr], outputs: &[Expr]) -> Result<KnotFn, TranscribeError> {
    let err = |e: ocp_ad::AdError| TranscribeError::Ad(format!("{name}: {e}"));
    let f = Function::new(name, inputs, outputs).map_err(err)?;
    let jac = f.jacobian().map_err(err)?;
    let hess = f.hessian_of_weighted_sum().map_err(err)?;
    Ok(KnotFn {
        name: name.to_string(),
        n_in: inputs.len(),
        n_out: outputs.len(),
        f,
        jac,
        hess,
    })
}

/// Symbols of a knot function, in input order: `[x, u, d, w, p, t, t0, tf]`.
pub fn point_symbols(model: &Model) -> Vec<Expr> {
    let mut s: Vec<Expr> = model.grid().map(|v| v.symbol.clone()).collect();
    s.extend(model.derivatives.iter().map(|d| d.value.clone()));
    s.extend(model.parameters.iter().map(|v| v.symbol.clone()));
    s.extend([model.t.clone(), model.t0.clone(), model.tf.clone()]);
    s
}

/// The knot functions of a model, compiled once with their sparse Jacobians and Lagrangian
/// Hessians: dynamics, path constraints (with the `der` definitions), start/end constraints,
/// Lagrange integrand, boundary function (with the Mayer cost), and each path constraint
/// alone once a check point imposes it ([`TranscribedNlp::with_functions`] compiles those on
/// the caller's thread, which owns the model's expressions).
#[derive(Clone)]
pub struct KnotFunctions {
    funcs: Vec<KnotFn>,
    dyn_fn: Option<usize>,
    path_fn: Option<usize>,
    start_fn: Option<usize>,
    end_fn: Option<usize>,
    lag_fn: Option<usize>,
    bnd_fn: Option<usize>,
    path_c: Vec<usize>,
    start_c: Vec<usize>,
    end_c: Vec<usize>,
    mayer: bool,
    /// Per whole-interval path constraint (position in `path_c`): its function alone, for the
    /// check points, compiled when the first check point imposes it.
    check_fn: Vec<Option<usize>>,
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
        let mut bnd_in: Vec<Expr> = model.endpoints.iter().map(|e| e.symbol.clone()).collect();
        bnd_in.extend(model.parameters.iter().map(|v| v.symbol.clone()));
        bnd_in.extend([t0s.clone(), tfs.clone()]);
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

    /// Compiles the function of each path constraint that `check_points` impose and that has
    /// none yet: a check point imposes one constraint, and evaluating the whole path function
    /// (every constraint and derivative definition) there would cost that many times more.
    /// Returns the seconds spent compiling (0 when every constraint had its function). Check
    /// points that name no whole-interval path constraint are left to
    /// [`TranscribedNlp::with_functions`] to report.
    fn compile_checks(
        &mut self,
        model: &Model,
        check_points: &[CheckPoint],
    ) -> Result<f64, TranscribeError> {
        let mut spent = 0.0;
        let mut syms = None;
        for cp in check_points.iter().filter(|cp| !cp.bound) {
            let Some(pos) = self.path_c.iter().position(|&c| c == cp.c) else {
                continue;
            };
            if self.check_fn[pos].is_some() {
                continue;
            }
            let t = Instant::now();
            let syms = syms.get_or_insert_with(|| point_symbols(model));
            let name = format!("path[{}]", model.path[cp.c].name);
            let kf = compile(&name, syms, std::slice::from_ref(&model.path[cp.c].expr))?;
            self.funcs.push(kf);
            self.check_fn[pos] = Some(self.funcs.len() - 1);
            spent += t.elapsed().as_secs_f64();
        }
        Ok(spent)
    }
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
        let derivatives_s = kf.compile_checks(model, check_points)?;
        let t_build = Instant::now();
        let ns = model.states.len();
        let nc = model.controls.len();
        let nd = model.der_vars.len();
        let np = model.parameters.len();
        let n_points = grid.len();
        let mut layout = Layout {
            ns,
            nc,
            nd,
            np,
            n_points,
            t0_col: None,
            tf_col: None,
        };
        let mut next = n_points * layout.nz() + np;
        if model.t0_kind.is_free() {
            layout.t0_col = Some(next);
            next += 1;
        }
        if model.tf_kind.is_free() {
            layout.tf_col = Some(next);
        }
        let n = layout.n();
        let nz = layout.nz();

        // Scales of the NLP variables.
        let grid_vars: Vec<&ocp_core::Variable> = model.grid().collect();
        let mut scale = vec![1.0; n];
        for j in 0..n_points {
            for (v, var) in grid_vars.iter().enumerate() {
                scale[layout.col(j, v)] = var.scale;
            }
        }
        for (i, p) in model.parameters.iter().enumerate() {
            scale[layout.p_col(i)] = p.scale;
        }

        let KnotFunctions {
            funcs,
            dyn_fn,
            path_fn,
            start_fn,
            end_fn,
            lag_fn,
            bnd_fn,
            path_c,
            start_c,
            end_c,
            mayer,
            check_fn,
            ..
        } = kf.clone();
        let build_a = t_build.elapsed().as_secs_f64();
        let t_build2 = Instant::now();

        // Affine inputs of a point (grid point j, or an interpolation row at s).
        let t0_fixed = match model.t0_kind {
            ocp_core::Time::Fixed(v) => v,
            _ => 0.0,
        };
        let tf_fixed = match model.tf_kind {
            ocp_core::Time::Fixed(v) => v,
            _ => 0.0,
        };
        let time_affine = |w0: f64, wf: f64| -> Affine {
            let mut a = Affine::default();
            match layout.t0_col {
                Some(c) => a.terms.push((c, w0)),
                None => a.offset += w0 * t0_fixed,
            }
            match layout.tf_col {
                Some(c) => a.terms.push((c, wf)),
                None => a.offset += wf * tf_fixed,
            }
            a.terms.retain(|&(_, w)| w != 0.0);
            a
        };
        let tail = |s: f64| -> Vec<Affine> {
            let mut v: Vec<Affine> = (0..np)
                .map(|i| Affine {
                    offset: 0.0,
                    terms: vec![(layout.p_col(i), scale[layout.p_col(i)])],
                })
                .collect();
            v.push(time_affine(1.0 - s, s));
            v.push(time_affine(1.0, 0.0));
            v.push(time_affine(0.0, 1.0));
            v
        };
        let point_inputs = |j: usize| -> Vec<Affine> {
            let mut v: Vec<Affine> = (0..nz)
                .map(|k| {
                    let c = layout.col(j, k);
                    Affine {
                        offset: 0.0,
                        terms: vec![(c, scale[c])],
                    }
                })
                .collect();
            v.extend(tail(grid.s[j]));
            v
        };
        let interp_inputs = |s: f64| -> Vec<Affine> {
            let row = grid.interpolation_row(s);
            let mut v: Vec<Affine> = (0..nz)
                .map(|k| Affine {
                    offset: 0.0,
                    terms: row
                        .iter()
                        .map(|&(j, l)| {
                            let c = layout.col(j, k);
                            (c, l * scale[c])
                        })
                        .collect(),
                })
                .collect();
            v.extend(tail(s));
            v
        };

        // Rows.
        let mut rows = Vec::new();
        let mut g_l = Vec::new();
        let mut g_u = Vec::new();
        let mut linear = Vec::new();
        let mut instances: Vec<(usize, Vec<Affine>, Targets)> = Vec::new();
        let mut push_row = |rows: &mut Vec<RowKind>, kind: RowKind, b: Bounds| -> usize {
            rows.push(kind);
            g_l.push(b.lo);
            g_u.push(b.hi);
            rows.len() - 1
        };

        // Dynamics defects and derivative rows, one dynamics instance per grid point.
        let mut dyn_targets: Vec<Vec<Vec<(Target, f64)>>> =
            vec![vec![Vec::new(); ns + nd]; n_points];
        for (r, def) in grid.defects.iter().enumerate() {
            for i in 0..ns {
                let rs = 1.0 / model.states[i].scale;
                let row = push_row(
                    &mut rows,
                    RowKind::Defect { state: i, r },
                    Bounds::fixed(0.0),
                );
                for &(j, a) in &def.a {
                    let c = layout.col(j, i);
                    linear.push((row, c, a * scale[c] * rs));
                }
                for &(j, b) in &def.b {
                    dyn_targets[j][i].push((Target::Row(row), -b * rs));
                }
            }
        }
        for j in 0..n_points {
            for k in 0..nd {
                let row = push_row(&mut rows, RowKind::Derivative { k, j }, Bounds::fixed(0.0));
                for &(l, a) in &grid.diff[j] {
                    let c = layout.col(l, ns + nc + nd + k);
                    linear.push((row, c, a * scale[c]));
                }
                dyn_targets[j][ns + k].push((Target::Row(row), -1.0));
            }
        }
        if let Some(f) = dyn_fn {
            for (j, targets) in dyn_targets.into_iter().enumerate() {
                instances.push((f, point_inputs(j), targets));
            }
        }
        // Path constraints and derivative definitions at every grid point.
        if let Some(f) = path_fn {
            for j in 0..n_points {
                let mut targets = Vec::new();
                for &c in &path_c {
                    let row = push_row(&mut rows, RowKind::Path { c, j }, model.path[c].bounds);
                    targets.push(vec![(Target::Row(row), 1.0)]);
                }
                for k in 0..nd {
                    let row = push_row(&mut rows, RowKind::Derivative { k, j }, Bounds::fixed(0.0));
                    targets.push(vec![(Target::Row(row), 1.0)]);
                }
                instances.push((f, point_inputs(j), targets));
            }
        }
        for (f, cs, j) in [(start_fn, &start_c, 0), (end_fn, &end_c, n_points - 1)] {
            if let Some(f) = f {
                let targets = cs
                    .iter()
                    .map(|&c| {
                        let row = push_row(&mut rows, RowKind::Path { c, j }, model.path[c].bounds);
                        vec![(Target::Row(row), 1.0)]
                    })
                    .collect();
                instances.push((f, point_inputs(j), targets));
            }
        }
        // Check points: path constraints through the interpolant, bounds as linear rows.
        for cp in check_points {
            if cp.bound {
                let Some(var) = grid_vars.get(cp.c) else {
                    return Err(TranscribeError::InvalidCheckPoint(format!(
                        "no grid variable {}",
                        cp.c
                    )));
                };
                let row = push_row(
                    &mut rows,
                    RowKind::CheckBound { v: cp.c, s: cp.s },
                    var.bounds,
                );
                for (j, l) in grid.interpolation_row(cp.s) {
                    let c = layout.col(j, cp.c);
                    linear.push((row, c, l * scale[c]));
                }
            } else {
                let Some(pos) = path_c.iter().position(|&c| c == cp.c) else {
                    return Err(TranscribeError::InvalidCheckPoint(format!(
                        "no path constraint {} on the whole interval",
                        cp.c
                    )));
                };
                let Some(f) = check_fn[pos] else {
                    return Err(TranscribeError::Ad(format!(
                        "internal: path constraint {} has no check-point function",
                        cp.c
                    )));
                };
                let row = push_row(
                    &mut rows,
                    RowKind::Check { c: cp.c, s: cp.s },
                    model.path[cp.c].bounds,
                );
                instances.push((f, interp_inputs(cp.s), vec![vec![(Target::Row(row), 1.0)]]));
            }
        }
        // Lagrange cost by quadrature.
        if let Some(f) = lag_fn {
            for j in 0..n_points {
                instances.push((
                    f,
                    point_inputs(j),
                    vec![vec![(Target::Objective, grid.quad[j])]],
                ));
            }
        }
        // Boundary constraints and Mayer cost.
        if let Some(f) = bnd_fn {
            let mut inputs: Vec<Affine> = model
                .endpoints
                .iter()
                .map(|e| {
                    let j = if e.at_final { n_points - 1 } else { 0 };
                    let c = layout.col(j, e.grid_index);
                    Affine {
                        offset: 0.0,
                        terms: vec![(c, scale[c])],
                    }
                })
                .collect();
            let t = tail(0.0);
            inputs.extend(t[..np].iter().cloned());
            inputs.extend(t[np + 1..].iter().cloned());
            let mut targets: Vec<Vec<(Target, f64)>> = (0..model.boundary.len())
                .map(|c| {
                    let row =
                        push_row(&mut rows, RowKind::Boundary { c }, model.boundary[c].bounds);
                    vec![(Target::Row(row), 1.0)]
                })
                .collect();
            if mayer {
                targets.push(vec![(Target::Objective, 1.0)]);
            }
            instances.push((f, inputs, targets));
        }

        // Patterns and scatter maps.
        let mut jac_index = PairMap::default();
        let mut jac_pattern = Vec::new();
        let mut jac_idx = |r: usize, c: usize, pat: &mut Vec<(usize, usize)>| -> usize {
            *jac_index.entry((r, c)).or_insert_with(|| {
                pat.push((r, c));
                pat.len() - 1
            })
        };
        let linear_jac: Vec<usize> = linear
            .iter()
            .map(|&(r, c, _)| jac_idx(r, c, &mut jac_pattern))
            .collect();
        let mut hess_index = PairMap::default();
        let mut hess_pattern = Vec::new();
        let mut hess_scatter = Vec::new();
        // Scatters by (columns of the first input, of the second, same input), the column
        // lists numbered.
        let mut col_lists: HashMap<Vec<usize>, usize, BuildHasherDefault<PairHasher>> =
            HashMap::default();
        let mut scatter_of: HashMap<_, _, BuildHasherDefault<PairHasher>> = HashMap::default();
        let mut cols = Vec::new();
        let mut built = Vec::with_capacity(instances.len());
        let (mut val_at, mut jac_at) = (0, 0);
        for (func, inputs, outputs) in instances {
            let kf = &funcs[func];
            let mut jac_map = Vec::new();
            let mut grad_map = Vec::new();
            for (e, (&r, &k)) in kf
                .jac
                .pattern
                .rows
                .iter()
                .zip(&kf.jac.pattern.cols)
                .enumerate()
            {
                for &(target, co) in &outputs[r] {
                    for &(col, ci) in &inputs[k].terms {
                        match target {
                            Target::Row(row) => {
                                jac_map.push((e, jac_idx(row, col, &mut jac_pattern), co * ci))
                            }
                            Target::Objective => grad_map.push((e, col, co * ci)),
                        }
                    }
                }
            }
            let mut hess_map = Vec::new();
            let used: Vec<bool> = outputs.iter().map(|o| !o.is_empty()).collect();
            // Inputs that some used output depends on: Hessian entries outside them are zero
            // for this instance (e.g. a check point that imposes one path constraint of many).
            let mut deps = vec![false; kf.n_in];
            for (&r, &k) in kf.jac.pattern.rows.iter().zip(&kf.jac.pattern.cols) {
                deps[k] |= used[r];
            }
            if used.iter().any(|&u| u) {
                let mut hidx = |p: usize, q: usize| -> usize {
                    *hess_index.entry((p, q)).or_insert_with(|| {
                        hess_pattern.push((p, q));
                        hess_pattern.len() - 1
                    })
                };
                // An input's columns: its one column, or the number of its list of several
                // (interpolation rows, the inputs worth sharing a scatter).
                let list: Vec<(bool, usize)> = inputs
                    .iter()
                    .map(|a| match a.terms.as_slice() {
                        [] => (false, usize::MAX),
                        [(c, _)] => (false, *c),
                        terms => {
                            cols.clear();
                            cols.extend(terms.iter().map(|t| t.0));
                            let id = match col_lists.get(cols.as_slice()) {
                                Some(&i) => i,
                                None => {
                                    let i = col_lists.len();
                                    col_lists.insert(cols.clone(), i);
                                    i
                                }
                            };
                            (true, id)
                        }
                    })
                    .collect();
                for (e, (&k1, &k2)) in kf
                    .hess
                    .pattern
                    .rows
                    .iter()
                    .zip(&kf.hess.pattern.cols)
                    .enumerate()
                {
                    if !(deps[k1] && deps[k2]) {
                        continue;
                    }
                    let mut push_scatter = |out: &mut Vec<(usize, usize, usize)>| {
                        let from = out.len();
                        for (ta, &(ca, _)) in inputs[k1].terms.iter().enumerate() {
                            for (tb, &(cb, _)) in inputs[k2].terms.iter().enumerate() {
                                if ca >= cb {
                                    out.push((ta, tb, hidx(ca, cb)));
                                }
                                if k1 != k2 && cb >= ca {
                                    out.push((ta, tb, hidx(cb, ca)));
                                }
                            }
                        }
                        from..out.len()
                    };
                    let (c1, c2) = (list[k1], list[k2]);
                    let scatter = if c1.0 || c2.0 {
                        scatter_of
                            .entry((c1, c2, k1 == k2))
                            .or_insert_with(|| push_scatter(&mut hess_scatter))
                            .clone()
                    } else {
                        push_scatter(&mut hess_scatter)
                    };
                    hess_map.push(HessEntry { e, k1, k2, scatter });
                }
            }
            let inst = Instance {
                func,
                inputs,
                outputs,
                jac_map,
                grad_map,
                hess_map,
                val_at,
                jac_at,
            };
            val_at += kf.n_out;
            jac_at += kf.jac.pattern.rows.len();
            built.push(inst);
        }

        // Bounds of the variables.
        let mut x_l = vec![f64::NEG_INFINITY; n];
        let mut x_u = vec![f64::INFINITY; n];
        for j in 0..n_points {
            for (v, var) in grid_vars.iter().enumerate() {
                let mut b = var.bounds;
                if j == 0 {
                    b = b.intersect(&var.initial);
                }
                if j + 1 == n_points {
                    b = b.intersect(&var.final_);
                }
                if b.lo > b.hi {
                    return Err(TranscribeError::Infeasible(format!(
                        "bounds of {} at an endpoint are empty",
                        var.name
                    )));
                }
                let c = layout.col(j, v);
                x_l[c] = b.lo / scale[c];
                x_u[c] = b.hi / scale[c];
            }
        }
        for (i, p) in model.parameters.iter().enumerate() {
            let c = layout.p_col(i);
            x_l[c] = p.bounds.lo / scale[c];
            x_u[c] = p.bounds.hi / scale[c];
        }
        for (col, kind) in [
            (layout.t0_col, model.t0_kind),
            (layout.tf_col, model.tf_kind),
        ] {
            if let (Some(c), ocp_core::Time::Free { bounds, .. }) = (col, kind) {
                x_l[c] = bounds.lo;
                x_u[c] = bounds.hi;
            }
        }

        let n_vals = val_at;
        let n_jac_small = jac_at;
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
            grid,
            layout,
            rows,
            check_points: check_points.to_vec(),
            times: BuildTimes {
                build_s: 0.0,
                derivatives_s,
            },
            scale,
            x_l,
            x_u,
            g_l,
            g_u,
            x0: vec![0.0; n],
            funcs,
            instances: built,
            linear,
            linear_jac,
            jac_pattern,
            hess_pattern,
            hess_scatter,
            val_cache: vec![0.0; n_vals],
            val_x: None,
            jac_cache: vec![0.0; n_jac_small],
            jac_x: None,
            in_buf: vec![0.0; max_in],
            out_buf: vec![0.0; max_out],
            ws_f: Vec::new(),
            ws_j: Vec::new(),
            ws_h: Vec::new(),
            dyn_fn,
            path_fn,
        };
        nlp.ws_f = nlp.funcs.iter().map(|k| k.f.workspace()).collect();
        nlp.ws_j = nlp
            .funcs
            .iter()
            .map(|k| k.jac.function.workspace())
            .collect();
        nlp.ws_h = nlp
            .funcs
            .iter()
            .map(|k| k.hess.function.workspace())
            .collect();
        nlp.x0 = nlp.initial_guess(model, start)?;
        nlp.times.build_s = build_a + t_build2.elapsed().as_secs_f64();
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
        let mut x = vec![0.0; n];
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
                let vals = self.point_outputs(self.path_fn, j, &x)?;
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

    /// Outputs of knot function `func` at grid point `j` (physical values) at NLP point `x`.
    fn point_outputs(
        &mut self,
        func: Option<usize>,
        j: usize,
        x: &[f64],
    ) -> Result<Vec<f64>, TranscribeError> {
        let Some(f) = func else { return Ok(Vec::new()) };
        // The first instance of `func` at grid point j: instances are created per point in order.
        let inst = self
            .instances
            .iter()
            .filter(|i| i.func == f)
            .nth(j)
            .ok_or_else(|| TranscribeError::Ad("internal: no instance".into()))?;
        let kf = &self.funcs[f];
        let ins: Vec<f64> = inst.inputs.iter().map(|a| a.eval(x)).collect();
        kf.f.eval(&ins)
            .map_err(|e| TranscribeError::Ad(format!("{}: {e}", kf.name)))
    }

    /// The scaled dynamics `G_j = (tf - t0) f(z_j)` (and `(tf - t0) d_j`) at every grid point, at
    /// NLP point `x`: `out[j][i]`.
    pub fn scaled_dynamics(&mut self, x: &[f64]) -> Result<Vec<Vec<f64>>, TranscribeError> {
        (0..self.layout.n_points)
            .map(|j| self.point_outputs(self.dyn_fn, j, x))
            .collect()
    }

    /// Physical value of NLP variable `c` at `x`.
    pub fn physical(&self, x: &[f64], c: usize) -> f64 {
        x[c] * self.scale[c]
    }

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

    /// The multipliers of the constraint rows, grouped by kind.
    pub fn row_kinds(&self) -> &[RowKind] {
        &self.rows
    }

    /// The NLP starting point.
    pub fn start(&self) -> &[f64] {
        &self.x0
    }

    /// Replaces the starting point (NLP units, length `n`).
    pub fn set_start(&mut self, x0: Vec<f64>) {
        if x0.len() == self.x0.len() {
            self.x0 = x0;
        }
    }

    /// Number of nonlinear knot-function instances (for reports).
    pub fn n_instances(&self) -> usize {
        self.instances.len()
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
