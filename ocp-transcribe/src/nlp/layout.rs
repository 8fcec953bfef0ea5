//! Where each variable lives in the NLP: the columns of the grid variables, parameters and
//! free times, their scales and bounds, and the knot functions' inputs as affine functions of
//! the columns.

use ocp_core::{Model, Time};

use crate::error::TranscribeError;
use crate::grid::Grid;

/// The variable layout: at each grid point `[x, u, d, w]`, then the parameters, then `t0` and
/// `tf` if free.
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
    /// The layout of `model` on `n_points` grid points.
    pub fn new(model: &Model, n_points: usize) -> Layout {
        let mut layout = Layout {
            ns: model.states.len(),
            nc: model.controls.len(),
            nd: model.der_vars.len(),
            np: model.parameters.len(),
            n_points,
            t0_col: None,
            tf_col: None,
        };
        let mut next = n_points * layout.nz() + layout.np;
        if model.t0_kind.is_free() {
            layout.t0_col = Some(next);
            next += 1;
        }
        if model.tf_kind.is_free() {
            layout.tf_col = Some(next);
        }
        layout
    }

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

    /// The scale of each NLP variable (physical = scale * NLP value): the variables'
    /// `scale`, 1 for the pseudo-states and the times.
    pub(crate) fn scales(&self, model: &Model) -> Result<Vec<f64>, TranscribeError> {
        let mut scale = filled(self.n(), 1.0, "the variable scales")?;
        for j in 0..self.n_points {
            for (v, var) in model.grid().enumerate() {
                scale[self.col(j, v)] = var.scale;
            }
        }
        for (i, p) in model.parameters.iter().enumerate() {
            scale[self.p_col(i)] = p.scale;
        }
        Ok(scale)
    }

    /// The bounds of the NLP variables (scaled): a grid variable's bounds, intersected with
    /// its initial and final conditions at the ends.
    pub(crate) fn bounds(
        &self,
        model: &Model,
        scale: &[f64],
    ) -> Result<(Vec<f64>, Vec<f64>), TranscribeError> {
        let n = self.n();
        let mut x_l = filled(n, f64::NEG_INFINITY, "the variable bounds")?;
        let mut x_u = filled(n, f64::INFINITY, "the variable bounds")?;
        for j in 0..self.n_points {
            for (v, var) in model.grid().enumerate() {
                let mut b = var.bounds;
                if j == 0 {
                    b = b.intersect(&var.initial);
                }
                if j + 1 == self.n_points {
                    b = b.intersect(&var.final_);
                }
                if b.lo > b.hi {
                    return Err(TranscribeError::EmptyEndpointBounds {
                        variable: var.name.clone(),
                        end: if j == 0 { "initial" } else { "final" },
                    });
                }
                let c = self.col(j, v);
                x_l[c] = b.lo / scale[c];
                x_u[c] = b.hi / scale[c];
            }
        }
        for (i, p) in model.parameters.iter().enumerate() {
            let c = self.p_col(i);
            x_l[c] = p.bounds.lo / scale[c];
            x_u[c] = p.bounds.hi / scale[c];
        }
        for (col, kind) in [(self.t0_col, model.t0_kind), (self.tf_col, model.tf_kind)] {
            if let (Some(c), Time::Free { bounds, .. }) = (col, kind) {
                x_l[c] = bounds.lo;
                x_u[c] = bounds.hi;
            }
        }
        Ok((x_l, x_u))
    }
}

/// `n` copies of `value`, an error instead of an abort when the memory is not there.
fn filled(n: usize, value: f64, what: &'static str) -> Result<Vec<f64>, TranscribeError> {
    let mut v = crate::memory::try_zeros(n, what)?;
    v.fill(value);
    Ok(v)
}

/// An affine input `offset + sum_k c_k x[col_k]`.
#[derive(Debug, Clone, Default)]
pub(super) struct Affine {
    pub offset: f64,
    pub terms: Vec<(usize, f64)>,
}

impl Affine {
    /// A scaled column: `scale x[col]`.
    fn column(col: usize, scale: f64) -> Affine {
        Affine {
            offset: 0.0,
            terms: vec![(col, scale)],
        }
    }

    /// The value at `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms
            .iter()
            .fold(self.offset, |acc, &(c, a)| acc + a * x[c])
    }
}

/// The inputs `[z, p, t, t0, tf, q]` of the knot functions as affine functions of the NLP
/// variables, at a grid point or through the interpolant at any normalised time.
pub(super) struct Inputs<'a> {
    layout: Layout,
    scale: &'a [f64],
    grid: &'a Grid,
    /// `t0` and `tf` when fixed (0 when free).
    t0_fixed: f64,
    tf_fixed: f64,
    /// The values of the fixed parameters: constant inputs.
    fixed: Vec<f64>,
}

impl<'a> Inputs<'a> {
    pub fn new(model: &Model, layout: Layout, scale: &'a [f64], grid: &'a Grid) -> Self {
        let fixed = |kind: Time| match kind {
            Time::Fixed(v) => v,
            _ => 0.0,
        };
        Inputs {
            layout,
            scale,
            grid,
            t0_fixed: fixed(model.t0_kind),
            tf_fixed: fixed(model.tf_kind),
            fixed: model.fixed_parameter_values(),
        }
    }

    /// `w0 t0 + wf tf`.
    fn time(&self, w0: f64, wf: f64) -> Affine {
        let mut a = Affine::default();
        match self.layout.t0_col {
            Some(c) => a.terms.push((c, w0)),
            None => a.offset += w0 * self.t0_fixed,
        }
        match self.layout.tf_col {
            Some(c) => a.terms.push((c, wf)),
            None => a.offset += wf * self.tf_fixed,
        }
        a.terms.retain(|&(_, w)| w != 0.0);
        a
    }

    /// The parameters.
    pub fn parameters(&self) -> Vec<Affine> {
        (0..self.layout.np)
            .map(|i| {
                let c = self.layout.p_col(i);
                Affine::column(c, self.scale[c])
            })
            .collect()
    }

    /// `[t0, tf]`.
    pub fn times(&self) -> [Affine; 2] {
        [self.time(1.0, 0.0), self.time(0.0, 1.0)]
    }

    /// The fixed parameters, at their values.
    pub fn fixed_parameters(&self) -> impl Iterator<Item = Affine> + '_ {
        self.fixed.iter().map(|&offset| Affine {
            offset,
            terms: Vec::new(),
        })
    }

    /// `[p, t, t0, tf, q]` at normalised time `s`.
    fn tail(&self, s: f64) -> Vec<Affine> {
        let mut v = self.parameters();
        v.push(self.time(1.0 - s, s));
        v.extend(self.times());
        v.extend(self.fixed_parameters());
        v
    }

    /// The inputs at grid point `j`.
    pub fn at_point(&self, j: usize) -> Vec<Affine> {
        let l = self.layout;
        let mut v: Vec<Affine> = (0..l.nz())
            .map(|k| {
                let c = l.col(j, k);
                Affine::column(c, self.scale[c])
            })
            .collect();
        v.extend(self.tail(self.grid.s[j]));
        v
    }

    /// The inputs at normalised time `s` through the interpolant.
    pub fn interpolated(&self, s: f64) -> Vec<Affine> {
        let l = self.layout;
        let row = self.grid.interpolation_row_of(s, true);
        let other = self.grid.interpolation_row_of(s, false);
        let mut v: Vec<Affine> = (0..l.nz())
            .map(|k| Affine {
                offset: 0.0,
                terms: if k < l.ns { &row } else { &other }
                    .iter()
                    .map(|&(j, w)| {
                        let c = l.col(j, k);
                        (c, w * self.scale[c])
                    })
                    .collect(),
            })
            .collect();
        v.extend(self.tail(s));
        v
    }

    /// A grid variable's value at an end (`at_final`) of the interval.
    pub fn endpoint(&self, grid_index: usize, at_final: bool) -> Affine {
        let j = if at_final {
            self.layout.n_points - 1
        } else {
            0
        };
        let c = self.layout.col(j, grid_index);
        Affine::column(c, self.scale[c])
    }
}
