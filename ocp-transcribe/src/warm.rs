//! Warm starts from a previous solution: on the same grid its NLP iterate and multipliers (row
//! by row), otherwise its interpolated trajectories on the new grid.

use std::collections::HashMap;

use ocp_core::Model;
use ocp_nlp::{NlpProblem, WarmStart};

use crate::grid::Grid;
use crate::nlp::{Layout, RowKind, TranscribedNlp};
use crate::solution::OcpSolution;

/// Whether `p` lives on `grid` (the same method and points): then its NLP iterate fits.
fn same_grid(p: &OcpSolution, grid: &Grid) -> bool {
    p.s.len() == grid.len() && p.method == grid.method && p.mesh == grid.mesh
}

/// Physical start values on `grid` from a previous solution: its iterate when the layout is
/// the same (the pseudo-states included), otherwise its interpolants at the new grid points
/// (the pseudo-states are then made consistent by the transcription).
pub(crate) fn start_from(model: &Model, grid: &Grid, p: &OcpSolution) -> Vec<f64> {
    let layout = Layout::new(model, grid.len());
    if p.nlp.x.len() == layout.n() && same_grid(p, grid) {
        return p.nlp.x.clone();
    }
    let old = p.grid();
    let mut x = vec![0.0; layout.n()];
    for (j, &s) in grid.s.iter().enumerate() {
        let t = p.t0 + (p.tf - p.t0) * s;
        for (v, var) in model.grid().enumerate() {
            x[layout.col(j, v)] = p.value_on(&old, &var.name, t).unwrap_or(0.0);
        }
    }
    for (i, (_, v)) in p.parameters.iter().enumerate().take(layout.np) {
        x[layout.p_col(i)] = *v;
    }
    if let Some(c) = layout.t0_col {
        x[c] = p.t0;
    }
    if let Some(c) = layout.tf_col {
        x[c] = p.tf;
    }
    x
}

/// The iterate and multipliers of `p` for `nlp` when the grid is unchanged: each row's
/// multiplier is that of the first row of `p` of the same kind (new rows start at 0).
pub(crate) fn warm_start(nlp: &TranscribedNlp, p: &OcpSolution) -> Option<WarmStart> {
    if p.nlp.x.len() != nlp.n() || !same_grid(p, &nlp.grid) {
        return None;
    }
    // The solution stores the physical iterate; the NLP's is scaled.
    let x: Vec<f64> = p.nlp.x.iter().zip(&nlp.scale).map(|(v, s)| v / s).collect();
    let mut old_row: HashMap<RowKey, usize> = HashMap::with_capacity(p.nlp.rows.len());
    for (k, kind) in p.nlp.rows.iter().enumerate() {
        old_row.entry(RowKey::of(kind)).or_insert(k);
    }
    let lambda = nlp
        .rows
        .iter()
        .map(|kind| {
            old_row
                .get(&RowKey::of(kind))
                .and_then(|&k| p.nlp.lambda.get(k))
                .copied()
                .unwrap_or(0.0)
        })
        .collect();
    Some(WarmStart {
        x,
        lambda,
        z_l: p.nlp.z_l.clone(),
        z_u: p.nlp.z_u.clone(),
    })
}

/// A [`RowKind`] as a hash key (the normalised time of a check point by its bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum RowKey {
    Defect(usize, usize),
    Derivative(usize, usize),
    Path(usize, usize),
    Check(usize, u64),
    CheckBound(usize, u64),
    Point(usize),
    Boundary(usize),
}

impl RowKey {
    fn of(kind: &RowKind) -> RowKey {
        match *kind {
            RowKind::Defect { state, r } => RowKey::Defect(state, r),
            RowKind::Derivative { k, j } => RowKey::Derivative(k, j),
            RowKind::Path { c, j } => RowKey::Path(c, j),
            // `+ 0.0` maps -0 to 0, as `==` on the times does.
            RowKind::Check { c, s } => RowKey::Check(c, (s + 0.0).to_bits()),
            RowKind::CheckBound { v, s } => RowKey::CheckBound(v, (s + 0.0).to_bits()),
            RowKind::Point { c, .. } => RowKey::Point(c),
            RowKind::Boundary { c } => RowKey::Boundary(c),
        }
    }
}
