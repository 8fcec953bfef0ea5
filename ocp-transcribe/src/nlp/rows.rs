//! The constraint rows of the transcription and where the knot functions are evaluated: the
//! dynamics defects (linear operator part plus the dynamics at the grid points), the path
//! constraints and derivative definitions at every grid point, the endpoint constraints, the
//! check points, the running cost by quadrature and the boundary function.

use ocp_core::{Bounds, Model};
use serde::{Deserialize, Serialize};

use super::assemble::{Site, Target, Targets};
use super::knots::KnotFunctions;
use super::layout::{Inputs, Layout};
use crate::grid::Grid;

/// What a group of constraint rows is, for reports and multipliers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// A constraint at a point (`At::Point(s)`), imposed at `s` through the interpolant.
    Point {
        /// Constraint index.
        c: usize,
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckPoint {
    /// Normalised time in `(0, 1)`.
    pub s: f64,
    /// Path constraint index, or grid variable index when `bound` is true.
    pub c: usize,
    /// Whether this checks a variable bound rather than a path constraint.
    pub bound: bool,
}

/// The rows of a transcription with their bounds, the linear part of `g`, and the sites of the
/// knot functions.
#[derive(Default)]
pub(super) struct Rows {
    /// What each row is.
    pub kinds: Vec<RowKind>,
    /// Row bounds.
    pub g_l: Vec<f64>,
    pub g_u: Vec<f64>,
    /// Linear part of g: (row, col, coef).
    pub linear: Vec<(usize, usize, f64)>,
    /// Where the knot functions are evaluated, and where their outputs go.
    pub sites: Vec<Site>,
    /// The site of the dynamics at each grid point (if the model has dynamics).
    pub dynamics_at: Vec<usize>,
    /// The site of the path function at each grid point (if it has one).
    pub path_at: Vec<usize>,
}

impl Rows {
    /// A new row; returns its index.
    fn push(&mut self, kind: RowKind, b: Bounds) -> usize {
        self.kinds.push(kind);
        self.g_l.push(b.lo);
        self.g_u.push(b.hi);
        self.kinds.len() - 1
    }

    /// The rows of `model` on `grid`, with the check points' functions `check_fns` (see
    /// [`KnotFunctions::check_functions`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &Model,
        kf: &KnotFunctions,
        grid: &Grid,
        layout: Layout,
        scale: &[f64],
        inputs: &Inputs,
        check_points: &[CheckPoint],
        check_fns: &[Option<usize>],
    ) -> Rows {
        let mut rows = Rows::default();
        rows.dynamics(model, kf, grid, layout, scale, inputs);
        rows.path(model, kf, layout, inputs);
        rows.points(model, kf, inputs);
        rows.checks(model, grid, layout, scale, inputs, check_points, check_fns);
        // Lagrange cost by quadrature.
        if let Some(f) = kf.lag_fn {
            for j in 0..layout.n_points {
                rows.sites.push(Site::new(
                    f,
                    inputs.at_point(j),
                    vec![vec![(Target::Objective, grid.quad[j])]],
                ));
            }
        }
        rows.boundary(model, kf, inputs);
        rows
    }

    /// Dynamics defects and derivative rows, one dynamics site per grid point.
    fn dynamics(
        &mut self,
        model: &Model,
        kf: &KnotFunctions,
        grid: &Grid,
        layout: Layout,
        scale: &[f64],
        inputs: &Inputs,
    ) {
        let Layout { ns, nc, nd, .. } = layout;
        let mut targets: Vec<Targets> = vec![vec![Vec::new(); ns + nd]; layout.n_points];
        for (r, def) in grid.defects.iter().enumerate() {
            for i in 0..ns {
                let rs = 1.0 / model.states[i].scale;
                let row = self.push(RowKind::Defect { state: i, r }, Bounds::fixed(0.0));
                for &(j, a) in &def.a {
                    let c = layout.col(j, i);
                    self.linear.push((row, c, a * scale[c] * rs));
                }
                for &(j, b) in &def.b {
                    targets[j][i].push((Target::Row(row), -b * rs));
                }
            }
        }
        for j in 0..layout.n_points {
            for k in 0..nd {
                let row = self.push(RowKind::Derivative { k, j }, Bounds::fixed(0.0));
                for &(l, a) in &grid.diff[j] {
                    let c = layout.col(l, ns + nc + nd + k);
                    self.linear.push((row, c, a * scale[c]));
                }
                targets[j][ns + k].push((Target::Row(row), -1.0));
            }
        }
        if let Some(f) = kf.dyn_fn {
            for (j, targets) in targets.into_iter().enumerate() {
                self.dynamics_at.push(self.sites.len());
                self.sites.push(Site::new(f, inputs.at_point(j), targets));
            }
        }
    }

    /// Path constraints and derivative definitions at every grid point, and the constraints
    /// at the initial and final points.
    fn path(&mut self, model: &Model, kf: &KnotFunctions, layout: Layout, inputs: &Inputs) {
        if let Some(f) = kf.path_fn {
            for j in 0..layout.n_points {
                let mut targets = Vec::new();
                for &c in &kf.path_c {
                    let row = self.push(RowKind::Path { c, j }, model.path[c].bounds);
                    targets.push(vec![(Target::Row(row), 1.0)]);
                }
                for k in 0..layout.nd {
                    let row = self.push(RowKind::Derivative { k, j }, Bounds::fixed(0.0));
                    targets.push(vec![(Target::Row(row), 1.0)]);
                }
                self.path_at.push(self.sites.len());
                self.sites.push(Site::new(f, inputs.at_point(j), targets));
            }
        }
        let last = layout.n_points - 1;
        for (f, cs, j) in [(kf.start_fn, &kf.start_c, 0), (kf.end_fn, &kf.end_c, last)] {
            if let Some(f) = f {
                let targets = cs
                    .iter()
                    .map(|&c| {
                        let row = self.push(RowKind::Path { c, j }, model.path[c].bounds);
                        vec![(Target::Row(row), 1.0)]
                    })
                    .collect();
                self.sites.push(Site::new(f, inputs.at_point(j), targets));
            }
        }
    }

    /// The constraints at a fraction `s` of the horizon (`At::Point(s)`), exactly at
    /// `t0 + s (tf - t0)` through the interpolant, as a check point would impose them.
    fn points(&mut self, model: &Model, kf: &KnotFunctions, inputs: &Inputs) {
        for &(c, s, f) in &kf.point_c {
            let row = self.push(RowKind::Point { c, s }, model.path[c].bounds);
            let targets = vec![vec![(Target::Row(row), 1.0)]];
            self.sites
                .push(Site::new(f, inputs.interpolated(s), targets));
        }
    }

    /// Check points: path constraints through the interpolant, bounds as linear rows.
    #[allow(clippy::too_many_arguments)]
    fn checks(
        &mut self,
        model: &Model,
        grid: &Grid,
        layout: Layout,
        scale: &[f64],
        inputs: &Inputs,
        check_points: &[CheckPoint],
        check_fns: &[Option<usize>],
    ) {
        let vars: Vec<&ocp_core::Variable> = model.grid().collect();
        for (cp, f) in check_points.iter().zip(check_fns) {
            match *f {
                None => {
                    let row =
                        self.push(RowKind::CheckBound { v: cp.c, s: cp.s }, vars[cp.c].bounds);
                    for (j, l) in grid.interpolation_row_of(cp.s, cp.c < layout.ns) {
                        let c = layout.col(j, cp.c);
                        self.linear.push((row, c, l * scale[c]));
                    }
                }
                Some(f) => {
                    let row =
                        self.push(RowKind::Check { c: cp.c, s: cp.s }, model.path[cp.c].bounds);
                    let targets = vec![vec![(Target::Row(row), 1.0)]];
                    self.sites
                        .push(Site::new(f, inputs.interpolated(cp.s), targets));
                }
            }
        }
    }

    /// Boundary constraints and Mayer cost: one site of the boundary function.
    fn boundary(&mut self, model: &Model, kf: &KnotFunctions, inputs: &Inputs) {
        let Some(f) = kf.bnd_fn else { return };
        let mut ins: Vec<_> = model
            .endpoints
            .iter()
            .map(|e| inputs.endpoint(e.grid_index, e.at_final))
            .collect();
        ins.extend(inputs.parameters());
        ins.extend(inputs.times());
        ins.extend(inputs.fixed_parameters());
        let mut targets: Targets = (0..model.boundary.len())
            .map(|c| {
                let row = self.push(RowKind::Boundary { c }, model.boundary[c].bounds);
                vec![(Target::Row(row), 1.0)]
            })
            .collect();
        if kf.mayer {
            targets.push(vec![(Target::Objective, 1.0)]);
        }
        self.sites.push(Site::new(f, ins, targets));
    }
}
