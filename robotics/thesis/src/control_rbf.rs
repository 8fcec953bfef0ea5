//! The RBF network of the neuroadaptive controller, Section 2.3's initial training stage:
//! the first iteration's augmented states X (H x n) are standardised (each column centred and
//! divided by its standard deviation, so joint angles and speeds weigh alike), projected by
//! PCA (2.11)-(2.12) onto the plane of the first `k = 2` right singular vectors (from the
//! eigenvectors of `X_Sᵀ X_S`, cyclic Jacobi), and `U` centres are placed uniformly by arc
//! length along the projected curve; every width is the largest distance between adjacent
//! centres (Section 2.3). In the original space (2.13) `Λ_i = Q_p Λ_p Q_pᵀ` is singular, so
//! (2.9) is read with its pseudo-inverse: `φ_i(X) = exp(-½ |Q_pᵀ X̃ - μ_p,i|² / w²)`.

// Index loops mirror the matrix formulas (i, j, k as in the equations).
#![allow(clippy::needless_range_loop)]

use robotics::flexjoint::symmetric_eigen;
use serde::Serialize;

use crate::error::{Result, ThesisError};

/// The designed network: standardisation, PCA plane, centres and width.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Rbf {
    /// Column means of the data.
    pub mean: Vec<f64>,
    /// Column scales (standard deviations, floored).
    pub scale: Vec<f64>,
    /// The `k` principal directions `ν_1..ν_k` (each of length n).
    pub basis: Vec<Vec<f64>>,
    /// Centres on the plane `μ_p,i` (U x k).
    pub centres: Vec<Vec<f64>>,
    /// The common width w on the plane.
    pub width: f64,
    /// Share of the variance the `k` components explain.
    pub explained_variance: f64,
    /// The projected data (H x k), for Fig. 2.5.
    pub projected: Vec<Vec<f64>>,
}

impl Rbf {
    /// Designs `neurons` Gaussian units with `k` principal components from `data` (H rows of
    /// the augmented state).
    pub fn design(data: &[Vec<f64>], neurons: usize, k: usize) -> Result<Rbf> {
        let h = data.len();
        let n = data.first().map_or(0, Vec::len);
        if h < neurons.max(2) || n < k || neurons < 2 || k == 0 {
            return Err(ThesisError::InvalidArgument {
                what: "the RBF design data",
                expected: "at least as many samples as neurons (>= 2) and >= k columns",
                got: format!("{h} samples of {n} values for {neurons} neurons, k = {k}"),
            });
        }
        let mean: Vec<f64> = (0..n)
            .map(|j| data.iter().map(|r| r[j]).sum::<f64>() / h as f64)
            .collect();
        let scale: Vec<f64> = (0..n)
            .map(|j| {
                let v = data.iter().map(|r| (r[j] - mean[j]).powi(2)).sum::<f64>() / h as f64;
                v.sqrt().max(1e-6)
            })
            .collect();
        let xs: Vec<Vec<f64>> = data
            .iter()
            .map(|r| (0..n).map(|j| (r[j] - mean[j]) / scale[j]).collect())
            .collect();
        let mut cov = vec![vec![0.0; n]; n];
        for r in &xs {
            for i in 0..n {
                for j in i..n {
                    cov[i][j] += r[i] * r[j];
                }
            }
        }
        for i in 0..n {
            for j in 0..i {
                cov[i][j] = cov[j][i];
            }
        }
        let (vals, vecs) = symmetric_eigen(&cov);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| vals[b].total_cmp(&vals[a]));
        let total: f64 = vals.iter().map(|v| v.max(0.0)).sum();
        let basis: Vec<Vec<f64>> = order[..k]
            .iter()
            .map(|&c| (0..n).map(|r| vecs[r][c]).collect())
            .collect();
        let explained = order[..k].iter().map(|&c| vals[c].max(0.0)).sum::<f64>() / total;
        let projected: Vec<Vec<f64>> = xs
            .iter()
            .map(|x| basis.iter().map(|b| dot(b, x)).collect())
            .collect();
        // Arc length along the projected curve, then centres uniform in it.
        let mut arc = vec![0.0; h];
        for i in 1..h {
            arc[i] = arc[i - 1] + dist(&projected[i], &projected[i - 1]);
        }
        let len = arc[h - 1];
        let mut centres = Vec::with_capacity(neurons);
        let mut j = 0;
        for u in 0..neurons {
            let target = len * u as f64 / (neurons - 1) as f64;
            while j + 1 < h && arc[j + 1] < target {
                j += 1;
            }
            let (a, b) = (j, (j + 1).min(h - 1));
            let span = arc[b] - arc[a];
            let w = if span > 0.0 {
                ((target - arc[a]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            centres.push(
                (0..k)
                    .map(|c| projected[a][c] * (1.0 - w) + projected[b][c] * w)
                    .collect::<Vec<f64>>(),
            );
        }
        let width = centres
            .windows(2)
            .map(|p| dist(&p[0], &p[1]))
            .fold(0.0f64, f64::max)
            .max(1e-9);
        Ok(Rbf {
            mean,
            scale,
            basis,
            centres,
            width,
            explained_variance: explained,
            projected,
        })
    }

    /// The activations `Φ(X)` and their rates `Φ̇` along `Ẋ = xd`.
    pub fn features_with_rate(&self, x: &[f64], xd: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let phi = self.features(x);
        let xs: Vec<f64> = x
            .iter()
            .zip(&self.mean)
            .zip(&self.scale)
            .map(|((x, m), s)| (x - m) / s)
            .collect();
        let xsd: Vec<f64> = xd.iter().zip(&self.scale).map(|(v, s)| v / s).collect();
        let z: Vec<f64> = self.basis.iter().map(|b| dot(b, &xs)).collect();
        let zd: Vec<f64> = self.basis.iter().map(|b| dot(b, &xsd)).collect();
        let w2 = self.width * self.width;
        let rate = self
            .centres
            .iter()
            .zip(&phi)
            .map(|(c, p)| {
                let proj: f64 = z
                    .iter()
                    .zip(c)
                    .zip(&zd)
                    .map(|((z, c), zd)| (z - c) * zd)
                    .sum();
                -p * proj / w2
            })
            .collect();
        (phi, rate)
    }

    /// The activations `Φ(X)` (2.9) at the augmented state `x`.
    pub fn features(&self, x: &[f64]) -> Vec<f64> {
        let xs: Vec<f64> = x
            .iter()
            .zip(&self.mean)
            .zip(&self.scale)
            .map(|((x, m), s)| (x - m) / s)
            .collect();
        let z: Vec<f64> = self.basis.iter().map(|b| dot(b, &xs)).collect();
        self.centres
            .iter()
            .map(|c| (-0.5 * dist(&z, c).powi(2) / (self.width * self.width)).exp())
            .collect()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises_a_known_matrix() {
        let a = vec![
            vec![2.0, 1.0, 0.0],
            vec![1.0, 2.0, 0.0],
            vec![0.0, 0.0, 5.0],
        ];
        let (mut vals, _) = symmetric_eigen(&a);
        vals.sort_by(f64::total_cmp);
        for (v, e) in vals.iter().zip([1.0, 3.0, 5.0]) {
            assert!((v - e).abs() < 1e-12, "{vals:?}");
        }
    }

    #[test]
    fn a_planar_curve_is_explained_by_two_components() {
        // A circle embedded in 5-D along two fixed directions, and a constant column.
        let data: Vec<Vec<f64>> = (0..400)
            .map(|k| {
                let t = k as f64 * 0.0157;
                let (c, s) = (t.cos(), t.sin());
                vec![c + s, c - s, 0.5 * c, 0.0, 2.0 * s]
            })
            .collect();
        let rbf = Rbf::design(&data, 20, 2).unwrap();
        assert!(rbf.explained_variance > 0.99, "{}", rbf.explained_variance);
        assert_eq!(rbf.centres.len(), 20);
        // A centre's own point activates its unit fully.
        let phi = rbf.features(&data[0]);
        assert!((phi[0] - 1.0).abs() < 1e-6, "{:?}", &phi[..3]);
    }
}
