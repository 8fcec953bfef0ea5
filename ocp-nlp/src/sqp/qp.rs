//! The convex QP subproblem of one SQP iteration, solved by clarabel.
//!
//! ```text
//! min_d  grad' d + 1/2 d' B d (+ nu * sum(elastic))
//! s.t.   c_lo <= J d (+ elastic) <= c_hi,   d_lo <= d <= d_hi
//! ```
//!
//! This is the only module that talks to clarabel (its API moves between minor versions).
//! Clarabel's form is `min 1/2 x'Px + q'x  s.t.  Ax + s = b, s in K` with stationarity
//! `Px + q + A'z = 0`; the multipliers are mapped back to the NLP's convention
//! (`grad + J' lambda - z_l + z_u = 0`, Ipopt's signs).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolution, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use thiserror::Error;

use crate::validated::INFINITE_BOUND;

/// Which side of a row or a variable bound is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// An equality row.
    Both,
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// A convex QP in the SQP's terms. `hess` is the lower triangle of `B` (duplicates summed),
/// `jac_rows[i]` the nonzeros `(col, value)` of row `i` of `J`.
pub(crate) struct Qp<'a> {
    pub hess: &'a [(usize, usize, f64)],
    pub grad: &'a [f64],
    pub jac_rows: &'a [Vec<(usize, f64)>],
    pub c_lo: &'a [f64],
    pub c_hi: &'a [f64],
    pub d_lo: &'a [f64],
    pub d_hi: &'a [f64],
    /// `Some(nu)`: every row gets elastic variables with cost `nu` (Sl1QP), so the QP is
    /// always feasible.
    pub elastic: Option<f64>,
    /// The weight of each row's elastic variables: their cost is `nu * w_i`, and
    /// `lin_viol` sums `w_i` times them (the SQP's weighted l1 merit).
    pub row_weights: &'a [f64],
    /// Augmented-Lagrangian convexification: adds `rho/2 (J_r d - target_r)^2 / |J_r|^2` for the rows
    /// and bounds predicted active. Zero on the predicted active face, so it leaves the QP's
    /// solution unchanged when that prediction holds; it makes `B` convex on the whole space
    /// when the reduced Hessian is positive definite (Debreu's lemma).
    pub rho: f64,
    pub active_rows: &'a [(usize, Side)],
    pub active_bounds: &'a [(usize, Side)],
}

/// The solution of a QP.
#[derive(Debug, Clone)]
pub(crate) struct QpSolution {
    pub d: Vec<f64>,
    pub lambda: Vec<f64>,
    pub z_l: Vec<f64>,
    pub z_u: Vec<f64>,
    /// The weighted l1 violation of the linearised constraints at `d` (`sum w_i` times the
    /// elastic variables).
    pub lin_viol: f64,
    /// Rows and bounds active at the solution.
    pub active_rows: Vec<(usize, Side)>,
    pub active_bounds: Vec<(usize, Side)>,
}

/// How a QP solve ended.
#[derive(Debug, Clone)]
pub(crate) enum QpOutcome {
    Solved(QpSolution),
    Infeasible,
    /// Clarabel found a ray of unboundedness (possible only numerically, as `B` is positive
    /// definite: a tiny shift makes the model nearly linear).
    Unbounded,
    /// Clarabel failed; the reason is shown in the log (through `Debug`).
    Failed(#[allow(dead_code)] QpFailure),
}

fn finite(v: f64) -> bool {
    v.abs() < INFINITE_BOUND
}

/// The target of an active row or bound: the value `J_r d` (or `d_j`) takes on its face.
fn target(lo: f64, hi: f64, side: Side) -> f64 {
    match side {
        Side::Lower => lo,
        Side::Upper | Side::Both => hi,
    }
}

/// Adds the convexification terms to the lower-triangular Hessian and the gradient.
pub(crate) fn convexify_terms(qp: &Qp<'_>, hess: &mut Vec<(usize, usize, f64)>, grad: &mut [f64]) {
    if qp.rho == 0.0 {
        return;
    }
    for &(r, side) in qp.active_rows {
        let row = &qp.jac_rows[r];
        // Each row is normalised, so rho is relative to the Hessian whatever the row's scale.
        let norm2: f64 = row.iter().map(|e| e.1 * e.1).sum();
        if norm2 == 0.0 {
            continue;
        }
        let rho = qp.rho / norm2;
        let t = target(qp.c_lo[r], qp.c_hi[r], side);
        for (a, &(ca, va)) in row.iter().enumerate() {
            grad[ca] -= rho * t * va;
            for &(cb, vb) in &row[..=a] {
                let (i, j) = if ca >= cb { (ca, cb) } else { (cb, ca) };
                hess.push((i, j, rho * va * vb));
            }
        }
    }
    let rho = qp.rho;
    for &(j, side) in qp.active_bounds {
        let t = target(qp.d_lo[j], qp.d_hi[j], side);
        hess.push((j, j, rho));
        grad[j] -= rho * t;
    }
}

/// Compressed columns from triplets, duplicates summed.
fn csc(nrows: usize, ncols: usize, mut trip: Vec<(usize, usize, f64)>) -> CscMatrix<f64> {
    trip.sort_unstable_by_key(|&(r, c, _)| (c, r));
    let mut colptr = vec![0usize; ncols + 1];
    let mut rowval = Vec::with_capacity(trip.len());
    let mut nzval: Vec<f64> = Vec::with_capacity(trip.len());
    let mut last: Option<(usize, usize)> = None;
    for (r, c, v) in trip {
        if last == Some((r, c)) {
            if let Some(x) = nzval.last_mut() {
                *x += v;
            }
            continue;
        }
        last = Some((r, c));
        rowval.push(r);
        nzval.push(v);
        colptr[c + 1] += 1;
    }
    for c in 0..ncols {
        colptr[c + 1] += colptr[c];
    }
    CscMatrix::new(nrows, ncols, colptr, rowval, nzval)
}

/// One constraint row of clarabel's `A`, remembered to map multipliers back.
#[derive(Clone, Copy)]
enum RowKind {
    /// `J_i d (+v - w) = b` (zero cone).
    Eq(usize),
    /// `J_i d (- t) <= hi`.
    Hi(usize),
    /// `-J_i d (- t) <= -lo`.
    Lo(usize),
    /// `d_j <= hi`.
    BoundHi(usize),
    /// `-d_j <= -lo`.
    BoundLo(usize),
    /// `-t <= 0` for an elastic variable.
    Elastic,
}

/// The factor of each row of `A` (given as triplets) that gives it unit max-norm; empty
/// rows keep 1.
fn row_scaling(nrows: usize, a_trip: &[(usize, usize, f64)]) -> Vec<f64> {
    super::merit::row_max_abs(nrows, a_trip.iter().map(|&(r, _, v)| (r, v)))
        .iter()
        .map(|&v| if v > 0.0 { 1.0 / v } else { 1.0 })
        .collect()
}

/// Solves the QP with clarabel: rows classified, `A` and `b` assembled and row-scaled,
/// clarabel run, and its solution mapped back to the NLP's multipliers and active set.
pub(crate) fn solve(qp: &Qp<'_>, tol: f64) -> QpOutcome {
    let n = qp.grad.len();
    let mut grad = qp.grad.to_vec();
    let mut hess = qp.hess.to_vec();
    convexify_terms(qp, &mut hess, &mut grad);
    let rows = Rows::of(qp);
    let (mut a_trip, mut b, el_w) = constraint_matrix(qp, &rows);
    // Each row of A scaled to unit max-norm (b with it). Clarabel's own equilibration is
    // bounded and iterates only a few times; rows like HS106's (coefficients 5e3, right-hand
    // sides 1e5, next to rows of 2.5e-3) leave its KKT system so badly scaled that the
    // static regularisation dominates and the solve stalls (`InsufficientProgress`).
    let row_scale = row_scaling(rows.kinds.len(), &a_trip);
    for t in &mut a_trip {
        t.2 *= row_scale[t.0];
    }
    for (b, s) in b.iter_mut().zip(&row_scale) {
        *b *= s;
    }
    let nv = n + rows.n_elastic;
    // Upper triangle of P from the lower triangle of B.
    let p_trip: Vec<(usize, usize, f64)> = hess.iter().map(|&(i, j, v)| (j, i, v)).collect();
    let p = csc(nv, nv, p_trip);
    let a = csc(rows.kinds.len(), nv, a_trip);
    let mut q = grad;
    let nu = qp.elastic.unwrap_or(0.0);
    q.extend(el_w.iter().map(|w| nu * w));
    match run_clarabel(&p, &q, &a, &b, rows.cones(), tol) {
        Ok(sol) => QpOutcome::Solved(unpack(qp, &rows, &row_scale, &el_w, &sol)),
        Err(QpFailure::Status(
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible,
        )) => QpOutcome::Infeasible,
        Err(QpFailure::Status(
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible,
        )) => QpOutcome::Unbounded,
        Err(failure) => QpOutcome::Failed(failure),
    }
}

/// The rows of clarabel's `A`: the zero cone first, then the nonnegative cone.
struct Rows {
    kinds: Vec<RowKind>,
    /// Equality rows (the zero cone).
    n_eq: usize,
    /// Elastic variables (and their `-t <= 0` rows): two per equality row, one per
    /// inequality row, in elastic mode.
    n_elastic: usize,
}

impl Rows {
    fn of(qp: &Qp<'_>) -> Rows {
        let (n, m) = (qp.grad.len(), qp.jac_rows.len());
        let is_eq = |i: usize| finite(qp.c_lo[i]) && qp.c_lo[i] == qp.c_hi[i];
        let mut kinds: Vec<RowKind> = (0..m).filter(|&i| is_eq(i)).map(RowKind::Eq).collect();
        let n_eq = kinds.len();
        for i in (0..m).filter(|&i| !is_eq(i)) {
            if finite(qp.c_hi[i]) {
                kinds.push(RowKind::Hi(i));
            }
            if finite(qp.c_lo[i]) {
                kinds.push(RowKind::Lo(i));
            }
        }
        let n_general = kinds.len();
        for j in 0..n {
            if finite(qp.d_hi[j]) {
                kinds.push(RowKind::BoundHi(j));
            }
            if finite(qp.d_lo[j]) {
                kinds.push(RowKind::BoundLo(j));
            }
        }
        let n_elastic = if qp.elastic.is_some() {
            n_eq * 2 + (n_general - n_eq)
        } else {
            0
        };
        kinds.extend(std::iter::repeat_n(RowKind::Elastic, n_elastic));
        Rows {
            kinds,
            n_eq,
            n_elastic,
        }
    }

    fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = Vec::new();
        if self.n_eq > 0 {
            cones.push(SupportedConeT::ZeroConeT(self.n_eq));
        }
        if self.kinds.len() > self.n_eq {
            cones.push(SupportedConeT::NonnegativeConeT(
                self.kinds.len() - self.n_eq,
            ));
        }
        cones
    }
}

/// `A` (triplets), `b`, and the weight of each elastic column.
type Constraints = (Vec<(usize, usize, f64)>, Vec<f64>, Vec<f64>);

/// Assembles `A d (+ elastic) + s = b` row by row.
fn constraint_matrix(qp: &Qp<'_>, rows: &Rows) -> Constraints {
    let n = qp.grad.len();
    let kinds = &rows.kinds;
    let mut a_trip: Vec<(usize, usize, f64)> = Vec::new();
    let mut b = Vec::with_capacity(kinds.len());
    // The next elastic column, and the weight of each elastic column.
    let mut el = n;
    let mut el_w: Vec<f64> = Vec::with_capacity(rows.n_elastic);
    for (r, kind) in kinds.iter().enumerate() {
        match *kind {
            RowKind::Eq(i) => {
                a_trip.extend(qp.jac_rows[i].iter().map(|&(c, v)| (r, c, v)));
                if qp.elastic.is_some() {
                    a_trip.push((r, el, 1.0));
                    a_trip.push((r, el + 1, -1.0));
                    el += 2;
                    el_w.extend([qp.row_weights[i]; 2]);
                }
                b.push(qp.c_hi[i]);
            }
            RowKind::Hi(i) => {
                a_trip.extend(qp.jac_rows[i].iter().map(|&(c, v)| (r, c, v)));
                if qp.elastic.is_some() {
                    a_trip.push((r, el, -1.0));
                    el += 1;
                    el_w.push(qp.row_weights[i]);
                }
                b.push(qp.c_hi[i]);
            }
            RowKind::Lo(i) => {
                a_trip.extend(qp.jac_rows[i].iter().map(|&(c, v)| (r, c, -v)));
                if qp.elastic.is_some() {
                    a_trip.push((r, el, -1.0));
                    el += 1;
                    el_w.push(qp.row_weights[i]);
                }
                b.push(-qp.c_lo[i]);
            }
            RowKind::BoundHi(j) => {
                a_trip.push((r, j, 1.0));
                b.push(qp.d_hi[j]);
            }
            RowKind::BoundLo(j) => {
                a_trip.push((r, j, -1.0));
                b.push(-qp.d_lo[j]);
            }
            RowKind::Elastic => {
                let col = n + (r - (kinds.len() - rows.n_elastic));
                a_trip.push((r, col, -1.0));
                b.push(0.0);
            }
        }
    }
    (a_trip, b, el_w)
}

/// Why clarabel gave no usable solution.
#[derive(Debug, Clone, PartialEq, Error)]
pub(crate) enum QpFailure {
    /// The settings were rejected.
    #[error("clarabel rejected its settings: {0}")]
    Settings(String),
    /// The problem data were rejected.
    #[error("clarabel rejected the QP data: {0}")]
    Setup(String),
    /// The solve ended without a solution.
    #[error("clarabel stopped with status {0:?}")]
    Status(SolverStatus),
    /// The solution holds a NaN or an infinity.
    #[error("clarabel returned a non-finite solution")]
    NonFinite,
}

/// Runs clarabel on `min 1/2 x'Px + q'x s.t. Ax + s = b, s in cones`.
fn run_clarabel(
    p: &CscMatrix<f64>,
    q: &[f64],
    a: &CscMatrix<f64>,
    b: &[f64],
    cones: Vec<SupportedConeT<f64>>,
    tol: f64,
) -> Result<DefaultSolution<f64>, QpFailure> {
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .presolve_enable(false)
        .build()
        .map_err(|e| QpFailure::Settings(e.to_string()))?;
    let mut solver = DefaultSolver::new(p, q, a, b, &cones, settings)
        .map_err(|e| QpFailure::Setup(format!("{e:?}")))?;
    solver.solve();
    let sol = solver.solution;
    if !matches!(
        sol.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Err(QpFailure::Status(sol.status));
    }
    if sol.x.iter().any(|v| !v.is_finite()) || sol.z.iter().any(|v| !v.is_finite()) {
        return Err(QpFailure::NonFinite);
    }
    Ok(sol)
}

/// Clarabel's solution in the SQP's terms: the step (clamped into its bounds), the
/// multipliers with Ipopt's signs, the linearised violation and the active set.
fn unpack(
    qp: &Qp<'_>,
    rows: &Rows,
    row_scale: &[f64],
    el_w: &[f64],
    sol: &DefaultSolution<f64>,
) -> QpSolution {
    let (n, m) = (qp.grad.len(), qp.jac_rows.len());
    let mut out = QpSolution {
        d: sol.x[..n].to_vec(),
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
        lin_viol: sol.x[n..]
            .iter()
            .zip(el_w)
            .map(|(t, w)| w * t.max(0.0))
            .sum(),
        active_rows: Vec::new(),
        active_bounds: Vec::new(),
    };
    for (r, kind) in rows.kinds.iter().enumerate() {
        // Back to the unscaled row: `z_r = e_r z~_r`, `s_r = s~_r / e_r`.
        let (z, s) = (sol.z[r] * row_scale[r], sol.s[r] / row_scale[r]);
        let active = z > s;
        match *kind {
            RowKind::Eq(i) => {
                out.lambda[i] += z;
                out.active_rows.push((i, Side::Both));
            }
            RowKind::Hi(i) => {
                out.lambda[i] += z;
                if active {
                    out.active_rows.push((i, Side::Upper));
                }
            }
            RowKind::Lo(i) => {
                out.lambda[i] -= z;
                if active {
                    out.active_rows.push((i, Side::Lower));
                }
            }
            RowKind::BoundHi(j) => {
                out.z_u[j] = z;
                if active {
                    out.active_bounds.push((j, Side::Upper));
                }
            }
            RowKind::BoundLo(j) => {
                out.z_l[j] = z;
                if active {
                    out.active_bounds.push((j, Side::Lower));
                }
            }
            RowKind::Elastic => {}
        }
    }
    // Clamp the step into its bounds (clarabel is feasible only to its tolerance).
    for j in 0..n {
        out.d[j] = out.d[j].clamp(qp.d_lo[j], qp.d_hi[j]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_qp_matches_hand_solution() {
        // min 1/2 (d0^2 + d1^2) - d0 - d1  s.t. d0 + d1 = 1, d0 <= 0.2
        let hess = [(0, 0, 1.0), (1, 1, 1.0)];
        let grad = [-1.0, -1.0];
        let jac_rows = vec![vec![(0, 1.0), (1, 1.0)]];
        let qp = Qp {
            hess: &hess,
            grad: &grad,
            jac_rows: &jac_rows,
            c_lo: &[1.0],
            c_hi: &[1.0],
            d_lo: &[f64::NEG_INFINITY, f64::NEG_INFINITY],
            d_hi: &[0.2, f64::INFINITY],
            elastic: None,
            row_weights: &[1.0],
            rho: 0.0,
            active_rows: &[],
            active_bounds: &[],
        };
        let QpOutcome::Solved(s) = solve(&qp, 1e-10) else {
            panic!("QP not solved")
        };
        assert!((s.d[0] - 0.2).abs() < 1e-7 && (s.d[1] - 0.8).abs() < 1e-7);
        // stationarity: d1 - 1 + lambda = 0 -> lambda = 0.2; d0 - 1 + lambda + z_u = 0 -> z_u = 0.6
        assert!((s.lambda[0] - 0.2).abs() < 1e-7, "{:?}", s.lambda);
        assert!((s.z_u[0] - 0.6).abs() < 1e-7, "{:?}", s.z_u);
        assert_eq!(s.active_bounds, vec![(0, Side::Upper)]);
    }

    #[test]
    fn infeasible_linearisation_is_reported_and_elastic_mode_solves_it() {
        // d0 >= 1 and d0 <= -1 (two rows), cannot both hold.
        let hess = [(0, 0, 1.0)];
        let grad = [0.0];
        let jac_rows = vec![vec![(0, 1.0)], vec![(0, 1.0)]];
        let mut qp = Qp {
            hess: &hess,
            grad: &grad,
            jac_rows: &jac_rows,
            c_lo: &[1.0, f64::NEG_INFINITY],
            c_hi: &[f64::INFINITY, -1.0],
            d_lo: &[f64::NEG_INFINITY],
            d_hi: &[f64::INFINITY],
            elastic: None,
            row_weights: &[1.0; 2],
            rho: 0.0,
            active_rows: &[],
            active_bounds: &[],
        };
        assert!(matches!(solve(&qp, 1e-10), QpOutcome::Infeasible));
        qp.elastic = Some(10.0);
        let QpOutcome::Solved(s) = solve(&qp, 1e-10) else {
            panic!("elastic QP not solved")
        };
        assert!((s.lin_viol - 2.0).abs() < 1e-6, "{}", s.lin_viol);
        assert!(s.d[0].abs() < 1e-6);
        // Weights 1 and 0.5: the elastic costs are 10 and 5, so the first row holds
        // (d0 = 1) and the second is violated by 2, a weighted violation of 1.
        qp.row_weights = &[1.0, 0.5];
        let QpOutcome::Solved(s) = solve(&qp, 1e-10) else {
            panic!("weighted elastic QP not solved")
        };
        assert!((s.d[0] - 1.0).abs() < 1e-6, "{}", s.d[0]);
        assert!((s.lin_viol - 1.0).abs() < 1e-6, "{}", s.lin_viol);
    }

    /// The second QP of HS106 from its published start (the exact Hessian with rho = 10 on
    /// the active row): rows with coefficients 5e3 and right-hand sides 1.7e5 next to rows of
    /// 2.5e-3. Clarabel stalled on it (`InsufficientProgress`) before the rows were scaled.
    #[test]
    fn badly_scaled_rows_of_hs106_are_solved_to_kkt_accuracy() {
        let hess = [
            (5, 0, -1.7012057995322435e-17),
            (3, 1, 0.0015390532453342014),
            (6, 1, -0.0015390532453342014),
            (4, 2, 9.16607030871318e-15),
            (7, 2, -9.16607030871318e-15),
            (0, 0, 1.0 / 3.0),
            (1, 1, 1.0 / 3.0),
            (2, 2, 1.0 / 3.0),
            (3, 3, 1.0 / 3.0),
            (4, 4, 1.0 / 3.0),
            (5, 5, 1.0 / 3.0),
            (6, 6, 1.0 / 3.0),
            (7, 7, 1.0 / 3.0),
        ];
        let grad = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let jac_rows = vec![
            vec![(0, 50.00000000000006), (3, -833.33252), (5, 4999.0)],
            vec![
                (1, 38.466715896673975),
                (3, -3749.038476331133),
                (4, -1250.0),
                (6, 4999.038476331133),
            ],
            vec![
                (2, 76.92381655673643),
                (4, -2499.000000000001),
                (7, 4999.000000000001),
            ],
            vec![(3, -0.0025), (5, -0.0025)],
            vec![(3, 0.0025), (4, -0.0025), (6, -0.0025)],
            vec![(4, 0.01), (7, -0.01)],
        ];
        let c_lo = [
            -171426.3656975571,
            12.948566068866057,
            -4732.6175753984135,
            -0.13942862417500768,
            -0.033642751650041935,
            -0.2307618344326352,
        ];
        let c_hi = [f64::INFINITY; 6];
        let d_lo = [
            -4899.0,
            -3999.038476331133,
            -3999.000000000001,
            -184.22855032999686,
            -338.0761834433093,
            -140.00000000000006,
            -222.69526622667084,
            -415.0000000000457,
        ];
        let d_hi = [
            5001.0,
            5000.961523668867,
            5000.999999999999,
            805.7714496700031,
            651.9238165566908,
            850.0,
            767.3047337733292,
            574.9999999999543,
        ];
        let qp = Qp {
            hess: &hess,
            grad: &grad,
            jac_rows: &jac_rows,
            c_lo: &c_lo,
            c_hi: &c_hi,
            d_lo: &d_lo,
            d_hi: &d_hi,
            elastic: None,
            row_weights: &[1.0; 6],
            rho: 10.0,
            active_rows: &[(1, Side::Lower)],
            active_bounds: &[],
        };
        let QpOutcome::Solved(s) = solve(&qp, 1e-10) else {
            panic!("QP not solved")
        };
        // Stationarity of the convexified QP in the NLP's signs:
        // grad + B d + J' lambda - z_l + z_u = 0.
        let (mut h, mut g) = (hess.to_vec(), grad.to_vec());
        convexify_terms(&qp, &mut h, &mut g);
        for &(i, j, v) in &h {
            g[i] += v * s.d[j];
            if i != j {
                g[j] += v * s.d[i];
            }
        }
        for (row, l) in jac_rows.iter().zip(&s.lambda) {
            for &(j, v) in row {
                g[j] += v * l;
            }
        }
        for j in 0..8 {
            g[j] += s.z_u[j] - s.z_l[j];
        }
        let scale = 1.0 + s.lambda.iter().fold(0.0f64, |a, l| a.max(l.abs()));
        assert!(g.iter().all(|r| r.abs() <= 1e-7 * scale), "{g:?}");
        // Feasibility of the rows, relative to their size.
        for (i, row) in jac_rows.iter().enumerate() {
            let jd: f64 = row.iter().map(|&(j, v)| v * s.d[j]).sum();
            let size = row.iter().fold(0.0f64, |a, e| a.max(e.1.abs()));
            assert!(jd >= c_lo[i] - 1e-7 * size, "row {i}: {jd} < {}", c_lo[i]);
        }
        // Complementarity: lambda <= 0 on these lower-bounded rows, zero unless active.
        for (i, row) in jac_rows.iter().enumerate() {
            let jd: f64 = row.iter().map(|&(j, v)| v * s.d[j]).sum();
            assert!(s.lambda[i] <= 1e-9 * scale, "lambda {i} = {}", s.lambda[i]);
            assert!(
                (s.lambda[i] * (jd - c_lo[i])).abs() <= 1e-6 * scale,
                "row {i}"
            );
        }
    }
}
