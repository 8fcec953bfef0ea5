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
}

impl Method {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Method::ChebyshevLobatto => "chebyshev-lobatto",
            Method::Trapezoidal => "trapezoidal",
            Method::HermiteSimpson => "hermite-simpson",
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
    rule: Rule,
}

/// The interpolation rule of a grid: the pseudospectral one carries its CGL data, so no
/// method can be asked for a rule it does not have.
#[derive(Debug, Clone)]
enum Rule {
    Pseudospectral(ChebyshevLobatto),
    Trapezoidal,
    HermiteSimpson,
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
        }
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

    /// The interpolation row at `s`: `X(s) ~ sum_j l_j X_j` (barycentric for pseudospectral,
    /// linear for trapezoidal, quadratic through segment ends and midpoint for Hermite–Simpson).
    pub fn interpolation_row(&self, s: f64) -> Row {
        let s = s.clamp(0.0, 1.0);
        match &self.rule {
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

    /// Interpolates grid values with [`Grid::interpolation_row`].
    pub fn interpolate(&self, values: &[f64], s: f64) -> f64 {
        if let Rule::Pseudospectral(cgl) = &self.rule {
            // Barycentric, without building the row.
            return cgl.interpolate(values, 2.0 * s.clamp(0.0, 1.0) - 1.0);
        }
        self.interpolation_row(s)
            .iter()
            .map(|&(j, l)| l * values[j])
            .sum()
    }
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
