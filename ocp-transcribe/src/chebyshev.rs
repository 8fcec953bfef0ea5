//! Chebyshev–Gauss–Lobatto pseudospectral building blocks, thesis Section 5.3.
//!
//! The thesis numbers the Chebyshev–Lobatto points as `zeta_i = cos(i pi / N)` (5.14), i.e. from
//! `+1` down to `-1`, so that its knots (5.15) run backwards in time. We store the *same points in
//! ascending order*, `zeta_i = -cos(i pi / N) = cos((N - i) pi / N)`, so that knot `0` is the
//! initial time. Reversing the order of the points permutes the rows and columns of the
//! differentiation matrix (5.30) and multiplies the barycentric weights (5.21a) by `(-1)^N`, which
//! changes neither the interpolant (5.20) nor the derivative: the discretisation is identical.
//!
//! - barycentric weights (5.21): `v_j = (-1)^j delta_j` with `delta_j = 1/2` at the ends,
//! - Clenshaw–Curtis weights (5.26)-(5.27), in Waldvogel's (2006) explicit form,
//! - differentiation matrix (5.30) (Berrut & Trefethen 2004), whose diagonal is the negative sum
//!   of the off-diagonal row, so that `D` maps constants to zero to rounding.

use std::f64::consts::PI;

/// The Chebyshev–Lobatto points on `[-1, 1]` with `N + 1 = n_points` points and everything the
/// pseudospectral transcription needs of them.
#[derive(Debug, Clone, PartialEq)]
pub struct ChebyshevLobatto {
    /// The points `zeta_0 = -1 < zeta_1 < ... < zeta_N = 1` (ascending form of (5.14)).
    pub zeta: Vec<f64>,
    /// Barycentric weights (5.21a) with the halved end weights of (5.21b).
    pub v: Vec<f64>,
    /// Clenshaw–Curtis quadrature weights on `[-1, 1]` (5.26)-(5.27): they sum to 2.
    pub w: Vec<f64>,
    /// Differentiation matrix (5.30), row-major, `(N + 1) x (N + 1)`: `(D X)_i = X'(zeta_i)`.
    pub d: Vec<f64>,
}

impl ChebyshevLobatto {
    /// The `N + 1 = n_points` point rule; `None` for fewer than 2 points.
    pub fn new(n_points: usize) -> Option<Self> {
        if n_points < 2 {
            return None;
        }
        let zeta = points(n_points);
        let v = barycentric_weights(n_points);
        let w = clenshaw_curtis_weights(n_points);
        let d = differentiation_matrix(&zeta, &v);
        Some(ChebyshevLobatto { zeta, v, w, d })
    }

    /// Number of points `N + 1`.
    pub fn len(&self) -> usize {
        self.zeta.len()
    }

    /// Always false (a rule has at least two points).
    pub fn is_empty(&self) -> bool {
        self.zeta.is_empty()
    }

    /// Entry `D_ij` of the differentiation matrix.
    pub fn d(&self, i: usize, j: usize) -> f64 {
        self.d[i * self.len() + j]
    }

    /// The Lagrange basis `l_j(zeta)` at one point (5.20): interpolation is `sum_j l_j X_j`,
    /// linear in the knot values.
    pub fn lagrange_row(&self, zeta: f64) -> Vec<f64> {
        lagrange_row(&self.zeta, &self.v, zeta)
    }

    /// The barycentric interpolant (5.20) of the knot values `values` at `zeta`.
    pub fn interpolate(&self, values: &[f64], zeta: f64) -> f64 {
        barycentric(&self.zeta, &self.v, values, zeta)
    }
}

/// Chebyshev–Lobatto points in ascending order, `-cos(i pi / N)`, symmetrised so that
/// `zeta_i = -zeta_{N-i}` exactly (the sine form is accurate near the ends).
fn points(n_points: usize) -> Vec<f64> {
    let n = (n_points - 1) as f64;
    (0..n_points)
        .map(|i| {
            // -cos(i pi / N) = sin(pi (2i - N) / (2N)), accurate and exactly antisymmetric.
            (PI * (2.0 * i as f64 - n) / (2.0 * n)).sin()
        })
        .collect()
}

/// Barycentric weights (5.21): `(-1)^j`, halved at both ends.
fn barycentric_weights(n_points: usize) -> Vec<f64> {
    (0..n_points)
        .map(|j| {
            let s = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j + 1 == n_points {
                0.5 * s
            } else {
                s
            }
        })
        .collect()
}

/// Clenshaw–Curtis weights (5.26)-(5.27) on `[-1, 1]` (Waldvogel 2006):
/// `w_j = c_j / N (1 - sum_{k=1}^{floor(N/2)} b_k / (4k^2 - 1) cos(2 k theta_j))`, `theta_j = j pi / N`.
///
/// (The thesis prints `cos(2 k zeta_j)`; the angle is `theta_j`, as in Waldvogel's paper.)
/// The weights are symmetric, so the ascending order needs no change.
fn clenshaw_curtis_weights(n_points: usize) -> Vec<f64> {
    let n = n_points - 1;
    let nf = n as f64;
    (0..n_points)
        .map(|j| {
            let theta = j as f64 * PI / nf;
            let mut s = 1.0;
            for k in 1..=n / 2 {
                let b = if 2 * k == n { 1.0 } else { 2.0 };
                let kf = k as f64;
                s -= b / (4.0 * kf * kf - 1.0) * (2.0 * kf * theta).cos();
            }
            let c = if j == 0 || j == n { 1.0 } else { 2.0 };
            c / nf * s
        })
        .collect()
}

/// Differentiation matrix (5.30) for points `x` with barycentric weights `v` (row-major):
/// `D_ij = (v_j / v_i) / (x_i - x_j)` for `i != j`, `D_ii = -sum_{j != i} D_ij`.
pub(crate) fn differentiation_matrix(x: &[f64], v: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut d = vec![0.0; n * n];
    for i in 0..n {
        let mut diag = 0.0;
        for j in 0..n {
            if i != j {
                let dij = (v[j] / v[i]) / (x[i] - x[j]);
                d[i * n + j] = dij;
                diag -= dij;
            }
        }
        d[i * n + i] = diag;
    }
    d
}

/// Barycentric weights `1 / prod_{k != j} (x_j - x_k)` of any distinct points, scaled to
/// a largest magnitude of 1 (the interpolant does not change).
pub(crate) fn weights(x: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = (0..x.len())
        .map(|j| {
            let p: f64 = (0..x.len())
                .filter(|&k| k != j)
                .map(|k| x[j] - x[k])
                .product();
            1.0 / p
        })
        .collect();
    let big = v.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    if big > 0.0 {
        v.iter_mut().for_each(|w| *w /= big);
    }
    v
}

/// Legendre `P_n(x)` and `P_{n-1}(x)` by the three-term recurrence (`P_{-1} = 0`).
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (0.0, 1.0);
    for k in 1..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    (p1, p0)
}

/// The `n >= 1` Legendre–Gauss–Radau points on `[-1, 1)` (`-1` included: the roots of
/// `P_{n-1} + P_n`), ascending, and their quadrature weights (exact to degree `2n - 2`):
/// `2 / n^2` at `-1`, `(1 - x) / (n P_{n-1}(x))^2` elsewhere.
pub(crate) fn radau(n: usize) -> (Vec<f64>, Vec<f64>) {
    let nf = n as f64;
    let mut x = vec![-1.0; n];
    let mut w = vec![2.0 / (nf * nf); n];
    for j in 1..n {
        // Newton from the Chebyshev–Gauss–Radau point on (1 + x) q(x) = P_{n-1} + P_n.
        let mut t = -(2.0 * PI * j as f64 / (2.0 * nf - 1.0)).cos();
        for _ in 0..100 {
            let f = |t: f64| {
                let (pn, pm) = legendre(n, t);
                pn + pm
            };
            // Derivative by a central difference of the smooth polynomial is not accurate
            // enough near the ends: use P_n' = n (x P_n - P_{n-1}) / (x^2 - 1).
            let (pn, pm) = legendre(n, t);
            let (pm1, pm2) = legendre(n - 1, t);
            let dpn = nf * (t * pn - pm) / (t * t - 1.0);
            let dpm = if n > 1 {
                (nf - 1.0) * (t * pm1 - pm2) / (t * t - 1.0)
            } else {
                0.0
            };
            let step = f(t) / (dpn + dpm);
            t -= step;
            if step.abs() < 1e-16 {
                break;
            }
        }
        x[j] = t;
        let (_, pm) = legendre(n, t);
        w[j] = (1.0 - t) / (nf * pm).powi(2);
    }
    (x, w)
}

/// Lagrange basis values `l_j(t)` at `t` from the barycentric formula (5.20).
pub(crate) fn lagrange_row(x: &[f64], v: &[f64], t: f64) -> Vec<f64> {
    let mut row = vec![0.0; x.len()];
    if let Some(k) = x.iter().position(|&xk| xk == t) {
        row[k] = 1.0;
        return row;
    }
    let mut denom = 0.0;
    for (j, (&xj, &vj)) in x.iter().zip(v).enumerate() {
        let c = vj / (t - xj);
        row[j] = c;
        denom += c;
    }
    for r in &mut row {
        *r /= denom;
    }
    row
}

/// The barycentric interpolant (5.20) through `(x_j, f_j)` evaluated at `t`.
fn barycentric(x: &[f64], v: &[f64], f: &[f64], t: f64) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for ((&xj, &vj), &fj) in x.iter().zip(v).zip(f) {
        if t == xj {
            return fj;
        }
        let c = vj / (t - xj);
        num += c * fj;
        den += c;
    }
    num / den
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial of degree `deg` with awkward coefficients, its derivative and integral on [-1,1].
    fn poly(deg: usize) -> (Vec<f64>, impl Fn(f64) -> f64, impl Fn(f64) -> f64, f64) {
        let c: Vec<f64> = (0..=deg).map(|k| ((k as f64) * 0.7 + 0.3).sin()).collect();
        let c1 = c.clone();
        let c2 = c.clone();
        let p = move |t: f64| c1.iter().rev().fold(0.0, |acc, &ck| acc * t + ck);
        let dp = move |t: f64| {
            c2.iter()
                .enumerate()
                .skip(1)
                .map(|(k, &ck)| k as f64 * ck * t.powi(k as i32 - 1))
                .sum()
        };
        let integral = c
            .iter()
            .enumerate()
            .map(|(k, &ck)| {
                if k % 2 == 0 {
                    2.0 * ck / (k as f64 + 1.0)
                } else {
                    0.0
                }
            })
            .sum();
        (c, p, dp, integral)
    }

    #[test]
    fn points_are_ascending_chebyshev_lobatto() {
        for n_points in [2, 3, 8, 12, 35] {
            let z = points(n_points);
            let n = (n_points - 1) as f64;
            for (i, &zi) in z.iter().enumerate() {
                assert!((zi + (i as f64 * PI / n).cos()).abs() < 1e-15);
            }
            assert_eq!(z[0], -1.0);
            assert_eq!(z[n_points - 1], 1.0);
        }
    }

    #[test]
    fn clenshaw_curtis_integrates_degree_n_exactly() {
        for n_points in [2, 3, 4, 8, 12, 20, 35] {
            let cc = ChebyshevLobatto::new(n_points).unwrap();
            for deg in 0..n_points {
                let (_, p, _, exact) = poly(deg);
                let q: f64 = cc.zeta.iter().zip(&cc.w).map(|(&z, &w)| w * p(z)).sum();
                assert!(
                    (q - exact).abs() < 1e-13,
                    "N+1={n_points} deg={deg}: {q} vs {exact}"
                );
            }
            assert!(cc.w.iter().all(|&w| w > 0.0));
        }
    }

    #[test]
    fn differentiation_matrix_is_exact_for_degree_n() {
        for n_points in [2, 3, 5, 8, 12, 20, 35] {
            let cc = ChebyshevLobatto::new(n_points).unwrap();
            let n = cc.len();
            for deg in 0..n_points {
                let (_, p, dp, _) = poly(deg);
                let x: Vec<f64> = cc.zeta.iter().map(|&z| p(z)).collect();
                for i in 0..n {
                    let dx: f64 = (0..n).map(|j| cc.d(i, j) * x[j]).sum();
                    let tol = 1e-12 * (n * n) as f64;
                    assert!(
                        (dx - dp(cc.zeta[i])).abs() < tol,
                        "N+1={n_points} deg={deg}"
                    );
                }
            }
        }
    }

    #[test]
    fn differentiation_matrix_matches_the_textbook_corner_entry() {
        // Trefethen, Spectral Methods in MATLAB: D_00 = (2N^2 + 1)/6 in descending order, so
        // -(2N^2 + 1)/6 at the left end in ascending order.
        for n_points in [3, 9, 21] {
            let cc = ChebyshevLobatto::new(n_points).unwrap();
            let n = (n_points - 1) as f64;
            assert!((cc.d(0, 0) + (2.0 * n * n + 1.0) / 6.0).abs() < 1e-10);
        }
    }

    #[test]
    fn barycentric_reproduces_polynomials() {
        for n_points in [2, 4, 8, 20, 35] {
            let cc = ChebyshevLobatto::new(n_points).unwrap();
            let (_, p, _, _) = poly(n_points - 1);
            let x: Vec<f64> = cc.zeta.iter().map(|&z| p(z)).collect();
            for k in 0..=200 {
                let t = -1.0 + 2.0 * k as f64 / 200.0;
                let a = cc.interpolate(&x, t);
                let row = cc.lagrange_row(t);
                let b: f64 = row.iter().zip(&x).map(|(l, xj)| l * xj).sum();
                assert!((a - p(t)).abs() < 1e-12, "N+1={n_points} t={t}");
                assert!((b - p(t)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn spectral_accuracy_on_a_smooth_function() {
        // Derivative of exp(sin(pi x)) converges exponentially in N.
        let f = |t: f64| (PI * t).sin().exp();
        let df = |t: f64| PI * (PI * t).cos() * (PI * t).sin().exp();
        let err = |n_points: usize| {
            let cc = ChebyshevLobatto::new(n_points).unwrap();
            let x: Vec<f64> = cc.zeta.iter().map(|&z| f(z)).collect();
            (0..n_points)
                .map(|i| {
                    let dx: f64 = (0..n_points).map(|j| cc.d(i, j) * x[j]).sum();
                    (dx - df(cc.zeta[i])).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e10, e20, e30) = (err(11), err(21), err(31));
        assert!(e20 < 1e-2 * e10, "{e10} {e20}");
        assert!(e30 < 1e-2 * e20, "{e20} {e30}");
        assert!(e30 < 1e-6, "{e30}");
    }
}
