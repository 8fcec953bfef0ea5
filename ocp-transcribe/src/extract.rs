//! Extraction: the NLP's result as an [`OcpSolution`] (trajectories at the knots, parameters,
//! times, multipliers by constraint, the raw NLP data for warm starts).

use ocp_core::Model;
use ocp_nlp::NlpProblem;

use crate::grid::Method;
use crate::nlp::{RowKind, TranscribedNlp};
use crate::solution::{Multipliers, NlpData, OcpSolution, Timings, Trajectory, Verification};

/// The solution of `model` from the NLP result `res` (not yet verified).
pub(crate) fn extract(
    model: &Model,
    nlp: &TranscribedNlp,
    res: &ocp_nlp::Solution,
    method: Method,
) -> OcpSolution {
    let l = nlp.layout;
    let x = &res.x;
    let t0 = l.t0_col.map_or_else(|| model.t0_kind.guess(), |c| x[c]);
    let tf = l.tf_col.map_or_else(|| model.tf_kind.guess(), |c| x[c]);
    let g = nlp.scaled_dynamics(x).unwrap_or_default();
    let col = |j: usize, v: usize| nlp.physical(x, l.col(j, v));
    let traj = |v: usize, name: &str, rates: bool| Trajectory {
        name: name.to_string(),
        values: (0..l.n_points).map(|j| col(j, v)).collect(),
        rates: if rates && g.len() == l.n_points {
            (0..l.n_points).map(|j| g[j][v] / (tf - t0)).collect()
        } else {
            Vec::new()
        },
    };
    let states = model
        .states
        .iter()
        .enumerate()
        .map(|(i, v)| traj(i, &v.name, true))
        .collect();
    let controls = model
        .controls
        .iter()
        .enumerate()
        .map(|(i, v)| traj(l.ns + i, &v.name, false))
        .collect();
    let derivatives = model
        .der_vars
        .iter()
        .enumerate()
        .map(|(i, v)| traj(l.ns + l.nc + i, &v.name, false))
        .collect();
    let parameters = model
        .parameters
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.clone(), nlp.physical(x, l.p_col(i))))
        .collect();
    // Physical iterate for warm starts (independent of the scaling of the next NLP).
    let xp: Vec<f64> = (0..x.len()).map(|c| nlp.physical(x, c)).collect();
    OcpSolution {
        problem: model.name.clone(),
        status: res.status,
        objective: res.objective,
        method,
        mesh: nlp.grid.mesh.clone(),
        mesh_degrees: nlp.grid.degrees.clone(),
        s: nlp.grid.s.clone(),
        t0,
        tf,
        times: nlp.grid.s.iter().map(|s| t0 + (tf - t0) * s).collect(),
        states,
        controls,
        derivatives,
        parameters,
        multipliers: multipliers(model, nlp, &res.lambda),
        check_points: nlp.check_points.clone(),
        stats: res.stats.clone(),
        iterations: res.stats.iterations,
        timings: Timings::default(),
        verification: Verification::default(),
        rounds: Vec::new(),
        mesh_history: Vec::new(),
        nlp: NlpData {
            x: xp,
            lambda: res.lambda.clone(),
            z_l: res.z_l.clone(),
            z_u: res.z_u.clone(),
            n: nlp.n(),
            m: nlp.m(),
            nnz_jacobian: nlp.jacobian_structure().len(),
            nnz_hessian: nlp.hessian_structure().len(),
            rows: nlp.rows.clone(),
            g: res.g.clone(),
        },
    }
}

/// The constraint multipliers grouped by what their rows are.
fn multipliers(model: &Model, nlp: &TranscribedNlp, lambda: &[f64]) -> Multipliers {
    let mut mult = Multipliers {
        defects: vec![Vec::new(); nlp.layout.ns],
        path: vec![Vec::new(); model.path.len()],
        boundary: vec![0.0; model.boundary.len()],
    };
    for (r, kind) in nlp.rows.iter().enumerate() {
        let lam = lambda.get(r).copied().unwrap_or(0.0);
        match *kind {
            RowKind::Defect { state, .. } => mult.defects[state].push(lam),
            RowKind::Path { c, .. } | RowKind::Point { c, .. } => mult.path[c].push(lam),
            RowKind::Boundary { c } => mult.boundary[c] = lam,
            _ => {}
        }
    }
    mult
}
