//! The time grids of the transcriptions and their linear operators.
//!
//! Every method is described on normalised time `s in [0, 1]` (`t = t0 + (tf - t0) s`) by
//!
//! - grid points `s_j` where all path variables are NLP unknowns,
//! - dynamics defect rows `sum_j a_rj X_j - sum_j b_rj G_j = 0` with `G_j = (tf - t0) f(z_j)`,
//! - a differentiation operator `(Dd X)_j ~ dX/ds(s_j)` for `der(...)`,
//! - quadrature weights `q_j` with `int_0^1 g ds ~ sum_j q_j g(s_j)`,
//! - an interpolation row: `X(s) ~ sum_j l_j(s) X_j`, linear in the grid values.
//!
//! | method | grid | defects | `der` |
//! |---|---|---|---|
//! | Chebyshev–Lobatto | `N + 1` CGL points | `2 D X = G` at every point (5.32) | `2 D` (5.29) |
//! | trapezoidal | mesh points | `X_{k+1} - X_k = h/2 (G_k + G_{k+1})` | 3-point finite differences |
//! | Hermite–Simpson | mesh points and midpoints | Simpson + Hermite midpoint (separated form) | 3-point finite differences |
//! | mesh (hp) | per interval: Legendre–Gauss–Radau points and the interval's end; the last interval Chebyshev–Lobatto | `(2/h) D X = G` at each interval's collocation points | the interval's `(2/h) D` |
//!
//! The mesh method ([`Grid::mesh`]) gives every interval its own degree `d`: its state is the
//! polynomial through its `d + 1` points, continuous with the next interval's (the end point
//! is shared). Interior intervals collocate at their `d` Radau points (the start included, the
//! end not), so the control of an interval is the degree `d - 1` polynomial through its own
//! points and may jump at the boundary to the next: a switch of a bang-bang control on a
//! boundary is represented exactly. The last interval is Chebyshev–Lobatto, collocated at all
//! its points, so that every grid point's control enters a defect (a Radau end would leave
//! the final control free) and a one-interval mesh is the thesis's transcription.

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

use serde::{Deserialize, Serialize};

use crate::chebyshev::{self, ChebyshevLobatto};

/// A transcription method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Chebyshev–Gauss–Lobatto pseudospectral collocation (thesis Section 5.3).
    ChebyshevLobatto,
    /// Trapezoidal collocation on a mesh.
    Trapezoidal,
    /// Hermite–Simpson collocation (separated form, midpoint unknowns) on a mesh.
    HermiteSimpson,
    /// Mesh intervals with their own degrees: Legendre–Gauss–Radau collocation per interval,
    /// the last interval Chebyshev–Lobatto (see [`Grid::mesh`]).
    Mesh,
}

impl Method {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Method::ChebyshevLobatto => "chebyshev-lobatto",
            Method::Trapezoidal => "trapezoidal",
            Method::HermiteSimpson => "hermite-simpson",
            Method::Mesh => "mesh",
        }
    }

    /// Parses a command-line name.
    pub fn from_name(s: &str) -> Option<Method> {
        match s {
            "chebyshev-lobatto" | "chebyshev" | "pseudospectral" | "cgl" => {
                Some(Method::ChebyshevLobatto)
            }
            "trapezoidal" | "trapezoid" => Some(Method::Trapezoidal),
            "hermite-simpson" | "hs" => Some(Method::HermiteSimpson),
            "mesh" | "hp" | "radau" => Some(Method::Mesh),
            _ => None,
        }
    }
}

/// A sparse row: `(column, coefficient)` pairs.
pub type Row = Vec<(usize, f64)>;

/// One dynamics defect row: `sum a X - sum b G`.
#[derive(Debug, Clone, PartialEq)]
pub struct DefectRow {
    /// Coefficients of the state values at grid points.
    pub a: Row,
    /// Coefficients of the scaled dynamics `G_j = (tf - t0) f_j`.
    pub b: Row,
}

/// The grid and operators of one method.
#[derive(Debug, Clone)]
pub struct Grid {
    /// The method.
    pub method: Method,
    /// Grid points in `[0, 1]`, increasing.
    pub s: Vec<f64>,
    /// Mesh points (segment ends) for local methods; the grid itself for pseudospectral.
    pub mesh: Vec<f64>,
    /// Dynamics defect rows (the same for every state).
    pub defects: Vec<DefectRow>,
    /// Differentiation operator rows `d/ds`, one per grid point.
    pub diff: Vec<Row>,
    /// Quadrature weights on `[0, 1]`.
    pub quad: Vec<f64>,
    /// The degree of each mesh interval (mesh method; empty otherwise).
    pub degrees: Vec<usize>,
    rule: Rule,
}

/// One interval of a mesh grid.
#[derive(Debug, Clone)]
struct Piece {
    /// Its ends in normalised time.
    a: f64,
    b: f64,
    /// Grid index of its first point; its points are `start..=start + degree`.
    start: usize,
    /// Its points mapped to `[-1, 1]`.
    tau: Vec<f64>,
    /// Barycentric weights of all its points (the state interpolant).
    w_state: Vec<f64>,
    /// Barycentric weights of its collocation points (the control interpolant): all points
    /// of the last interval, the Radau points (all but the end) otherwise.
    w_control: Vec<f64>,
}

impl Piece {
    fn tau_of(&self, s: f64) -> f64 {
        2.0 * (s - self.a) / (self.b - self.a) - 1.0
    }

    fn row(&self, s: f64, state: bool) -> Row {
        let (n, w) = if state {
            (self.tau.len(), &self.w_state)
        } else {
            (self.w_control.len(), &self.w_control)
        };
        chebyshev::lagrange_row(&self.tau[..n], w, self.tau_of(s))
            .into_iter()
            .enumerate()
            .filter(|(_, l)| *l != 0.0)
            .map(|(i, l)| (self.start + i, l))
            .collect()
    }
}

/// The interpolation rule of a grid: the pseudospectral one carries its CGL data, so no
/// method can be asked for a rule it does not have.
#[derive(Debug, Clone)]
enum Rule {
    Pseudospectral(ChebyshevLobatto),
    Trapezoidal,
    HermiteSimpson,
    Mesh(Vec<Piece>),
}

impl Grid {
    /// The grid of `method` with `knots` points (pseudospectral: `N + 1`; local methods: mesh
    /// points, i.e. segments + 1). `None` for fewer than 2 (pseudospectral, trapezoidal) or
    /// 2 (Hermite–Simpson) knots.
    pub fn new(method: Method, knots: usize) -> Option<Grid> {
        if knots < 2 {
            return None;
        }
        match method {
            Method::ChebyshevLobatto => {
                // The rule costs O(N^2) cosines and divisions: built once per size per process.
                static CACHE: OnceLock<Mutex<HashMap<usize, Grid>>> = OnceLock::new();
                let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
                if let Some(g) = cache.lock().ok().and_then(|c| c.get(&knots).cloned()) {
                    return Some(g);
                }
                let g = Self::chebyshev_lobatto(knots)?;
                if let Ok(mut c) = cache.lock() {
                    c.insert(knots, g.clone());
                }
                Some(g)
            }
            Method::Trapezoidal => {
                let mesh = uniform(knots);
                Some(Self::trapezoidal(mesh))
            }
            Method::HermiteSimpson => {
                let mesh = uniform(knots);
                Some(Self::hermite_simpson(mesh))
            }
            Method::Mesh => {
                // Equal intervals of degree 4 (the last takes the remainder).
                let m = ((knots - 1) / 4).max(1);
                let mut degrees = vec![4; m];
                degrees[m - 1] = knots - 1 - 4 * (m - 1);
                Self::mesh(&uniform(m + 1), &degrees)
            }
        }
    }

    /// The mesh grid on the intervals `[bounds[k], bounds[k + 1]]` (increasing from 0 to 1)
    /// with degrees `degrees[k] >= 1` (see the module notes): `sum degrees + 1` points. `None`
    /// for inconsistent lengths, bounds that do not increase from 0 to 1, or a zero degree.
    pub fn mesh(bounds: &[f64], degrees: &[usize]) -> Option<Grid> {
        let m = degrees.len();
        let ordered = bounds.windows(2).all(|w| w[1] > w[0]);
        if m == 0
            || bounds.len() != m + 1
            || !ordered
            || bounds[0] != 0.0
            || bounds[m] != 1.0
            || degrees.contains(&0)
        {
            return None;
        }
        let n: usize = degrees.iter().sum::<usize>() + 1;
        let mut s = Vec::with_capacity(n);
        let mut defects = Vec::new();
        let mut diff = vec![Vec::new(); n];
        let mut quad = vec![0.0; n];
        let mut pieces = Vec::with_capacity(m);
        let mut start = 0;
        for (k, &d) in degrees.iter().enumerate() {
            let (a, b) = (bounds[k], bounds[k + 1]);
            let h = b - a;
            let last = k + 1 == m;
            // Points on [-1, 1] and quadrature weights of the collocated ones.
            let (tau, w_quad) = if last {
                let cgl = ChebyshevLobatto::new(d + 1)?;
                (cgl.zeta.clone(), cgl.w.clone())
            } else {
                let (mut tau, w) = chebyshev::radau(d);
                tau.push(1.0);
                (tau, w)
            };
            let w_state = chebyshev::weights(&tau);
            let collocated = if last { d + 1 } else { d };
            let w_control = chebyshev::weights(&tau[..collocated]);
            let dm = chebyshev::differentiation_matrix(&tau, &w_state);
            let np = d + 1;
            for i in 0..np {
                if i < d || last {
                    s.push(a + 0.5 * h * (tau[i] + 1.0));
                }
                let row: Row = (0..np)
                    .map(|j| (start + j, 2.0 / h * dm[i * np + j]))
                    .collect();
                if i < collocated {
                    defects.push(DefectRow {
                        a: row.clone(),
                        b: vec![(start + i, 1.0)],
                    });
                    quad[start + i] += 0.5 * h * w_quad[i];
                }
                // A shared end point's derivative row is the next interval's.
                if i < d || last {
                    diff[start + i] = row;
                }
            }
            pieces.push(Piece {
                a,
                b,
                start,
                tau,
                w_state,
                w_control,
            });
            start += d;
        }
        // The ends exactly.
        s[0] = 0.0;
        s[n - 1] = 1.0;
        Some(Grid {
            method: Method::Mesh,
            s,
            mesh: bounds.to_vec(),
            defects,
            diff,
            quad,
            degrees: degrees.to_vec(),
            rule: Rule::Mesh(pieces),
        })
    }

    /// The Chebyshev–Lobatto grid, built from scratch (see the cache in [`Grid::new`]).
    fn chebyshev_lobatto(knots: usize) -> Option<Grid> {
        let method = Method::ChebyshevLobatto;
        let cgl = ChebyshevLobatto::new(knots)?;
        let n = cgl.len();
        let s: Vec<f64> = cgl.zeta.iter().map(|z| 0.5 * (z + 1.0)).collect();
        // d/ds = 2 d/dzeta.
        let diff: Vec<Row> = (0..n)
            .map(|i| (0..n).map(|j| (j, 2.0 * cgl.d(i, j))).collect())
            .collect();
        let defects = (0..n)
            .map(|i| DefectRow {
                a: diff[i].clone(),
                b: vec![(i, 1.0)],
            })
            .collect();
        let quad = cgl.w.iter().map(|w| 0.5 * w).collect();
        Some(Grid {
            method,
            mesh: s.clone(),
            s,
            defects,
            diff,
            quad,
            degrees: Vec::new(),
            rule: Rule::Pseudospectral(cgl),
        })
    }

    /// Trapezoidal collocation on a given mesh (increasing, from 0 to 1).
    pub fn trapezoidal(mesh: Vec<f64>) -> Grid {
        let n = mesh.len();
        let mut defects = Vec::new();
        let mut quad = vec![0.0; n];
        for k in 0..n - 1 {
            let h = mesh[k + 1] - mesh[k];
            defects.push(DefectRow {
                a: vec![(k, -1.0), (k + 1, 1.0)],
                b: vec![(k, 0.5 * h), (k + 1, 0.5 * h)],
            });
            quad[k] += 0.5 * h;
            quad[k + 1] += 0.5 * h;
        }
        let diff = finite_differences(&mesh);
        Grid {
            method: Method::Trapezoidal,
            s: mesh.clone(),
            mesh,
            defects,
            diff,
            quad,
            degrees: Vec::new(),
            rule: Rule::Trapezoidal,
        }
    }

    /// Hermite–Simpson collocation (separated form) on a given mesh.
    pub fn hermite_simpson(mesh: Vec<f64>) -> Grid {
        let m = mesh.len() - 1;
        let mut s = Vec::with_capacity(2 * m + 1);
        for k in 0..m {
            s.push(mesh[k]);
            s.push(0.5 * (mesh[k] + mesh[k + 1]));
        }
        s.push(mesh[m]);
        let mut defects = Vec::new();
        let mut quad = vec![0.0; s.len()];
        for k in 0..m {
            let h = mesh[k + 1] - mesh[k];
            let (a, c, b) = (2 * k, 2 * k + 1, 2 * k + 2);
            // Simpson: X_b - X_a = h/6 (G_a + 4 G_c + G_b).
            defects.push(DefectRow {
                a: vec![(a, -1.0), (b, 1.0)],
                b: vec![(a, h / 6.0), (c, 4.0 * h / 6.0), (b, h / 6.0)],
            });
            // Hermite midpoint: X_c - (X_a + X_b)/2 = h/8 (G_a - G_b).
            defects.push(DefectRow {
                a: vec![(c, 1.0), (a, -0.5), (b, -0.5)],
                b: vec![(a, h / 8.0), (b, -h / 8.0)],
            });
            quad[a] += h / 6.0;
            quad[c] += 4.0 * h / 6.0;
            quad[b] += h / 6.0;
        }
        let diff = finite_differences(&s);
        Grid {
            method: Method::HermiteSimpson,
            s,
            mesh,
            defects,
            diff,
            quad,
            degrees: Vec::new(),
            rule: Rule::HermiteSimpson,
        }
    }

    /// Number of grid points.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Always false: a grid has at least two points.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// The segment of the mesh containing `s` (local methods).
    fn segment(&self, s: f64) -> usize {
        let m = self.mesh.len() - 1;
        self.mesh.partition_point(|&x| x <= s).clamp(1, m) - 1
    }

    /// The interpolation row at `s` of a state (`state`) or of a control, derivative or
    /// pseudo-state: the same for every method but the mesh, where a control is the
    /// polynomial through its interval's collocation points (and may jump at a boundary).
    pub fn interpolation_row_of(&self, s: f64, state: bool) -> Row {
        match &self.rule {
            Rule::Mesh(pieces) => {
                pieces[self.segment(s.clamp(0.0, 1.0))].row(s.clamp(0.0, 1.0), state)
            }
            _ => self.interpolation_row(s),
        }
    }

    /// The interpolation row at `s`: `X(s) ~ sum_j l_j X_j` (barycentric for pseudospectral,
    /// linear for trapezoidal, quadratic through segment ends and midpoint for Hermite–Simpson,
    /// the state polynomial of its interval for the mesh).
    pub fn interpolation_row(&self, s: f64) -> Row {
        let s = s.clamp(0.0, 1.0);
        match &self.rule {
            Rule::Mesh(pieces) => pieces[self.segment(s)].row(s, true),
            Rule::Pseudospectral(cgl) => cgl
                .lagrange_row(2.0 * s - 1.0)
                .into_iter()
                .enumerate()
                .filter(|(_, l)| *l != 0.0)
                .collect(),
            Rule::Trapezoidal => {
                let k = self.segment(s);
                let (a, b) = (self.mesh[k], self.mesh[k + 1]);
                let th = (s - a) / (b - a);
                vec![(k, 1.0 - th), (k + 1, th)]
            }
            Rule::HermiteSimpson => {
                let k = self.segment(s);
                let idx = [2 * k, 2 * k + 1, 2 * k + 2];
                let x = [self.s[idx[0]], self.s[idx[1]], self.s[idx[2]]];
                let v = weights3(&x);
                let row = chebyshev::lagrange_row(&x, &v, s);
                idx.into_iter().zip(row).collect()
            }
        }
    }

    /// The state interpolant at `s` from grid values `x` and scaled dynamics values `g`
    /// (`g_j = (tf - t0) f_j = dX/ds`): barycentric for pseudospectral, the quadratic with
    /// end slopes for trapezoidal, the cubic Hermite–Simpson interpolant (Kelly 2017).
    pub fn interpolate_state(&self, x: &[f64], g: &[f64], s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        match &self.rule {
            Rule::Pseudospectral(cgl) => cgl.interpolate(x, 2.0 * s - 1.0),
            Rule::Mesh(pieces) => apply(&pieces[self.segment(s)].row(s, true), x),
            Rule::Trapezoidal => {
                let k = self.segment(s);
                let h = self.mesh[k + 1] - self.mesh[k];
                let tau = s - self.mesh[k];
                x[k] + g[k] * tau + tau * tau / (2.0 * h) * (g[k + 1] - g[k])
            }
            Rule::HermiteSimpson => {
                let k = self.segment(s);
                let h = self.mesh[k + 1] - self.mesh[k];
                let tau = s - self.mesh[k];
                let (fa, fc, fb) = (g[2 * k], g[2 * k + 1], g[2 * k + 2]);
                x[2 * k]
                    + fa * tau
                    + tau * tau / (2.0 * h) * (-3.0 * fa + 4.0 * fc - fb)
                    + tau.powi(3) / (3.0 * h * h) * (2.0 * fa - 4.0 * fc + 2.0 * fb)
            }
        }
    }

    /// Interpolates grid values of a control (or any non-state) with
    /// [`Grid::interpolation_row_of`].
    pub fn interpolate(&self, values: &[f64], s: f64) -> f64 {
        if let Rule::Pseudospectral(cgl) = &self.rule {
            // Barycentric, without building the row.
            return cgl.interpolate(values, 2.0 * s.clamp(0.0, 1.0) - 1.0);
        }
        apply(&self.interpolation_row_of(s, false), values)
    }
}

/// A row applied to grid values.
fn apply(row: &Row, values: &[f64]) -> f64 {
    row.iter().map(|&(j, l)| l * values[j]).sum()
}

fn uniform(n: usize) -> Vec<f64> {
    (0..n).map(|k| k as f64 / (n - 1) as f64).collect()
}

/// Barycentric weights of three points.
fn weights3(x: &[f64; 3]) -> [f64; 3] {
    [
        1.0 / ((x[0] - x[1]) * (x[0] - x[2])),
        1.0 / ((x[1] - x[0]) * (x[1] - x[2])),
        1.0 / ((x[2] - x[0]) * (x[2] - x[1])),
    ]
}

/// Second-order finite-difference rows on any increasing grid: the derivative of the quadratic
/// through three neighbouring points (centred inside, one-sided at the ends; two points: the
/// difference quotient).
fn finite_differences(s: &[f64]) -> Vec<Row> {
    let n = s.len();
    if n == 2 {
        let h = s[1] - s[0];
        return vec![vec![(0, -1.0 / h), (1, 1.0 / h)]; 2];
    }
    (0..n)
        .map(|j| {
            let c = j.clamp(1, n - 2);
            let idx = [c - 1, c, c + 1];
            let x = [s[idx[0]], s[idx[1]], s[idx[2]]];
            let d = chebyshev::differentiation_matrix(&x, &weights3(&x));
            let r = j + 1 - c; // row of the 3x3 matrix for point j
            idx.iter()
                .enumerate()
                .map(|(k, &i)| (i, d[r * 3 + k]))
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn apply(row: &Row, v: &[f64]) -> f64 {
        row.iter().map(|&(j, c)| c * v[j]).sum()
    }

    #[test]
    fn quadrature_integrates_on_zero_one() {
        // Degree exactness: CGL N, trapezoidal 1, Simpson 3.
        for (m, knots, deg) in [
            (Method::ChebyshevLobatto, 9, 8),
            (Method::Trapezoidal, 7, 1),
            (Method::HermiteSimpson, 5, 3),
        ] {
            let g = Grid::new(m, knots).unwrap();
            for p in 0..=deg {
                let q: f64 = g.s.iter().zip(&g.quad).map(|(s, w)| w * s.powi(p)).sum();
                assert!((q - 1.0 / (p as f64 + 1.0)).abs() < 1e-13, "{m:?} p={p}");
            }
        }
    }

    #[test]
    fn defects_vanish_on_exact_polynomials() {
        // x(s) = s^3: trapezoidal is exact for degree <= 2 states with linear g, HS for cubic.
        let x = |s: f64| s * s * s - 0.5 * s;
        let dx = |s: f64| 3.0 * s * s - 0.5;
        for (m, knots) in [(Method::ChebyshevLobatto, 5), (Method::HermiteSimpson, 4)] {
            let g = Grid::new(m, knots).unwrap();
            let xv: Vec<f64> = g.s.iter().map(|&s| x(s)).collect();
            let gv: Vec<f64> = g.s.iter().map(|&s| dx(s)).collect();
            for r in &g.defects {
                assert!((apply(&r.a, &xv) - apply(&r.b, &gv)).abs() < 1e-13, "{m:?}");
            }
            for (j, row) in g.diff.iter().enumerate() {
                if m == Method::ChebyshevLobatto {
                    assert!((apply(row, &xv) - gv[j]).abs() < 1e-12);
                }
            }
            for k in 0..=50 {
                let s = k as f64 / 50.0;
                assert!(
                    (g.interpolate_state(&xv, &gv, s) - x(s)).abs() < 1e-12,
                    "{m:?}"
                );
            }
        }
        let g = Grid::new(Method::Trapezoidal, 6).unwrap();
        let q = |s: f64| s * s;
        let xv: Vec<f64> = g.s.iter().map(|&s| q(s)).collect();
        let gv: Vec<f64> = g.s.iter().map(|&s| 2.0 * s).collect();
        for r in &g.defects {
            assert!((apply(&r.a, &xv) - apply(&r.b, &gv)).abs() < 1e-13);
        }
    }

    #[test]
    fn a_mesh_grid_is_exact_for_polynomials_of_its_degrees() {
        let bounds = [0.0, 0.3, 0.45, 1.0];
        let degrees = [5, 3, 6];
        let g = Grid::mesh(&bounds, &degrees).unwrap();
        assert_eq!(g.len(), 15);
        assert!(g.s.windows(2).all(|w| w[1] > w[0]));
        // Quadrature: Radau with d points is exact to degree 2d - 2, CGL with d + 1 to d.
        for p in 0..=4 {
            let q: f64 = g.s.iter().zip(&g.quad).map(|(s, w)| w * s.powi(p)).sum();
            let exact: f64 = bounds
                .windows(2)
                .map(|w| (w[1].powi(p + 1) - w[0].powi(p + 1)) / (p as f64 + 1.0))
                .sum();
            assert!((q - exact).abs() < 1e-13, "p = {p}: {q} vs {exact}");
        }
        // A cubic state: defects vanish, derivatives and interpolants are exact.
        let x = |s: f64| s * s * s - 0.5 * s + 0.2;
        let dx = |s: f64| 3.0 * s * s - 0.5;
        let xv: Vec<f64> = g.s.iter().map(|&s| x(s)).collect();
        let gv: Vec<f64> = g.s.iter().map(|&s| dx(s)).collect();
        for r in &g.defects {
            assert!((apply(&r.a, &xv) - apply(&r.b, &gv)).abs() < 1e-10);
        }
        assert_eq!(g.defects.len(), 5 + 3 + 7);
        for (j, row) in g.diff.iter().enumerate() {
            assert!((apply(row, &xv) - gv[j]).abs() < 1e-10, "diff {j}");
        }
        for k in 0..=60 {
            let s = k as f64 / 60.0;
            assert!((g.interpolate_state(&xv, &xv, s) - x(s)).abs() < 1e-12);
            // Quadratics are within every interval's control degree (2, 2, 6).
            let qv: Vec<f64> = g.s.iter().map(|&s| s * s).collect();
            assert!((g.interpolate(&qv, s) - s * s).abs() < 1e-12);
        }
    }

    #[test]
    fn a_mesh_control_may_jump_at_a_boundary() {
        let g = Grid::mesh(&[0.0, 0.5, 1.0], &[3, 3]).unwrap();
        // +1 on the first interval's collocation points, -1 from the boundary on.
        let u: Vec<f64> =
            g.s.iter()
                .map(|&s| if s < 0.5 { 1.0 } else { -1.0 })
                .collect();
        assert!((g.interpolate(&u, 0.499_999) - 1.0).abs() < 1e-12);
        assert!((g.interpolate(&u, 0.5) + 1.0).abs() < 1e-12);
        assert!((g.interpolate(&u, 0.2) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_meshes_are_refused() {
        assert!(Grid::mesh(&[0.0, 1.0], &[0]).is_none());
        assert!(Grid::mesh(&[0.0, 0.6, 0.5, 1.0], &[2, 2, 2]).is_none());
        assert!(Grid::mesh(&[0.0, 1.0], &[2, 2]).is_none());
    }

    #[test]
    fn finite_differences_are_exact_for_quadratics_on_uneven_grids() {
        let s = [0.0, 0.1, 0.35, 0.4, 0.8, 1.0];
        let rows = finite_differences(&s);
        let v: Vec<f64> = s.iter().map(|x| 2.0 * x * x - x + 3.0).collect();
        for (j, row) in rows.iter().enumerate() {
            assert!((apply(row, &v) - (4.0 * s[j] - 1.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn interpolation_rows_reproduce_their_degree() {
        for (m, knots, deg) in [
            (Method::ChebyshevLobatto, 7, 6),
            (Method::Trapezoidal, 5, 1),
            (Method::HermiteSimpson, 4, 2),
        ] {
            let g = Grid::new(m, knots).unwrap();
            let v: Vec<f64> = g.s.iter().map(|s| s.powi(deg)).collect();
            for k in 0..=40 {
                let s = k as f64 / 40.0;
                assert!((g.interpolate(&v, s) - s.powi(deg)).abs() < 1e-12, "{m:?}");
            }
        }
    }
}
