//! Identification of Section 3.4: joint velocities from the laser tracker's TCP positions by
//! (3.13), `q̇ = J(q)⁻¹ [ṗ; 0]` (the tracker measures no angular velocity, so it is taken as
//! zero; `ṗ` by central differences of the measured positions), and the free-vibration fit
//! (3.14)-(3.16): an FFT-like first guess (the peak of the signal's discrete Fourier
//! transform on a fine grid), then least squares.
//!
//! The fit: the velocity of (3.14) is `η̇(t) = e^{-σt} (a cos ω_d t + b sin ω_d t)` with
//! `σ = Dω₀`, `a = ω_d C₂ - σ C₁`, `b = -(σ C₂ + ω_d C₁)` (3.16). For fixed `(σ, ω_d)` it is
//! linear in `(a, b)`, so `(a, b)` are eliminated by linear least squares and
//! Levenberg–Marquardt runs on `(σ, ω_d)` alone (variable projection).

use std::f64::consts::PI;

use crate::error::RoboticsError;
use crate::kinematics::jacobian;
use crate::model::Chain;

/// A fitted free vibration (3.14)-(3.16).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeVibration {
    /// Natural frequency ω₀ / 2π (Hz).
    pub f_hz: f64,
    /// Damping ratio D.
    pub zeta: f64,
    /// C₁ = η(0) of (3.15).
    pub c1: f64,
    /// C₂ of (3.15).
    pub c2: f64,
    /// RMS of the fit's residual, relative to the signal's RMS.
    pub relative_residual: f64,
}

/// Solves the square system `a x = b` by Gaussian elimination with partial pivoting.
pub fn solve_dense(a: &[Vec<f64>], b: &[f64]) -> Result<Vec<f64>, RoboticsError> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a.to_vec();
    let mut x = b.to_vec();
    for c in 0..n {
        let p = (c..n)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap_or(c);
        if m[p][c].abs() <= 1e-12 || m[p][c].is_nan() {
            return Err(RoboticsError::NotPositiveDefinite {
                index: c,
                value: m[p][c],
            });
        }
        m.swap(p, c);
        x.swap(p, c);
        for r in c + 1..n {
            let f = m[r][c] / m[c][c];
            for k in c..n {
                m[r][k] -= f * m[c][k];
            }
            x[r] -= f * x[c];
        }
    }
    for c in (0..n).rev() {
        let s: f64 = (c + 1..n).map(|k| m[c][k] * x[k]).sum();
        x[c] = (x[c] - s) / m[c][c];
    }
    Ok(x)
}

/// Joint velocities by (3.13) from the TCP positions `p` (m) sampled every `dt` at joint
/// positions `q` (from the encoders), for the TCP `point` of link `link`. The first and last
/// samples use one-sided differences.
pub fn joint_velocities_from_tcp(
    chain: &Chain,
    link: usize,
    point: [f64; 3],
    q: &[Vec<f64>],
    p: &[[f64; 3]],
    dt: f64,
) -> Result<Vec<Vec<f64>>, RoboticsError> {
    let n = p.len();
    if q.len() != n || n < 3 || dt.is_nan() || dt <= 0.0 {
        return Err(RoboticsError::setting(
            "the identification's samples",
            "as many joint samples as positions, at least 3, and dt > 0",
            format!("{} joint, {} position samples, dt {dt}", q.len(), n),
        ));
    }
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let (a, b) = if k == 0 {
            (0, 1)
        } else if k == n - 1 {
            (n - 2, n - 1)
        } else {
            (k - 1, k + 1)
        };
        let h = (b - a) as f64 * dt;
        let pd: Vec<f64> = (0..3).map(|i| (p[b][i] - p[a][i]) / h).collect();
        let jac = jacobian(chain, &q[k], link, point)?.rows(6);
        let rhs = [pd[0], pd[1], pd[2], 0.0, 0.0, 0.0];
        out.push(solve_dense(&jac, &rhs)?);
    }
    Ok(out)
}

/// The linear least-squares `(a, b)` and the residual of `v ≈ e^{-σt}(a cos ω t + b sin ω t)`.
fn project(t: &[f64], v: &[f64], sigma: f64, wd: f64) -> ([f64; 2], Vec<f64>) {
    let basis: Vec<[f64; 2]> = t
        .iter()
        .map(|&t| {
            let e = (-sigma * t).exp();
            [e * (wd * t).cos(), e * (wd * t).sin()]
        })
        .collect();
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (g, &y) in basis.iter().zip(v) {
        s11 += g[0] * g[0];
        s12 += g[0] * g[1];
        s22 += g[1] * g[1];
        r1 += g[0] * y;
        r2 += g[1] * y;
    }
    let det = s11 * s22 - s12 * s12;
    let ab = if det.abs() > 1e-300 {
        [(s22 * r1 - s12 * r2) / det, (s11 * r2 - s12 * r1) / det]
    } else {
        [0.0, 0.0]
    };
    let res = basis
        .iter()
        .zip(v)
        .map(|(g, y)| y - ab[0] * g[0] - ab[1] * g[1])
        .collect();
    (ab, res)
}

/// The frequency (Hz) of the largest discrete-Fourier-transform magnitude of `v` (sampled at
/// times `t`) on a 0.01 Hz grid over `[f_lo, f_hi]`, refined by a parabola through the peak.
pub fn dft_peak(t: &[f64], v: &[f64], f_lo: f64, f_hi: f64) -> f64 {
    let mag = |f: f64| {
        let w = 2.0 * PI * f;
        let (mut re, mut im) = (0.0, 0.0);
        for (&t, &y) in t.iter().zip(v) {
            re += y * (w * t).cos();
            im -= y * (w * t).sin();
        }
        (re * re + im * im).sqrt()
    };
    let df = 0.01;
    let n = ((f_hi - f_lo) / df).ceil().max(1.0) as usize;
    let m: Vec<f64> = (0..=n).map(|k| mag(f_lo + k as f64 * df)).collect();
    let k = (0..m.len())
        .max_by(|&a, &b| m[a].total_cmp(&m[b]))
        .unwrap_or(0);
    let mut f = f_lo + k as f64 * df;
    if k > 0 && k + 1 < m.len() {
        let den = m[k - 1] - 2.0 * m[k] + m[k + 1];
        if den.abs() > 0.0 {
            f += 0.5 * df * (m[k - 1] - m[k + 1]) / den;
        }
    }
    f
}

/// Fits the free-vibration velocity (3.16) to `v` at times `t` (from the start of the free
/// vibration): DFT first guess of the frequency in `[f_lo, f_hi]` Hz, damping guess 0.1, then
/// Levenberg–Marquardt on `(σ, ω_d)` with `(a, b)` eliminated.
pub fn fit_free_vibration(
    t: &[f64],
    v: &[f64],
    f_lo: f64,
    f_hi: f64,
) -> Result<FreeVibration, RoboticsError> {
    let energy: f64 = v.iter().map(|x| x * x).sum();
    if t.len() != v.len()
        || t.len() < 8
        || !energy.is_finite()
        || energy <= 0.0
        || f_lo.is_nan()
        || f_hi <= f_lo
        || f_lo <= 0.0
    {
        return Err(RoboticsError::setting(
            "the free-vibration fit's data",
            "at least 8 samples of a nonzero, finite signal and a band 0 < f_lo < f_hi",
            format!(
                "{} samples, energy {energy}, band [{f_lo}, {f_hi}] Hz",
                t.len()
            ),
        ));
    }
    let sse = |p: [f64; 2]| -> f64 { project(t, v, p[0], p[1]).1.iter().map(|r| r * r).sum() };
    let wd0 = 2.0 * PI * dft_peak(t, v, f_lo, f_hi);
    let mut p = [0.1 * wd0, wd0];
    let mut cost = sse(p);
    let mut lambda = 1e-3;
    for _ in 0..200 {
        // Jacobian of the projected residual by central differences.
        let r0 = project(t, v, p[0], p[1]).1;
        let hs = [1e-6 * p[1].max(1.0), 1e-6 * p[1].max(1.0)];
        let mut jac = vec![[0.0; 2]; r0.len()];
        for c in 0..2 {
            let mut a = p;
            let mut b = p;
            a[c] += hs[c];
            b[c] -= hs[c];
            let (ra, rb) = (project(t, v, a[0], a[1]).1, project(t, v, b[0], b[1]).1);
            for k in 0..r0.len() {
                jac[k][c] = (ra[k] - rb[k]) / (2.0 * hs[c]);
            }
        }
        let (mut a11, mut a12, mut a22, mut g1, mut g2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (j, r) in jac.iter().zip(&r0) {
            a11 += j[0] * j[0];
            a12 += j[0] * j[1];
            a22 += j[1] * j[1];
            g1 += j[0] * r;
            g2 += j[1] * r;
        }
        let mut improved = false;
        for _ in 0..20 {
            let (b11, b22) = (a11 * (1.0 + lambda), a22 * (1.0 + lambda));
            let det = b11 * b22 - a12 * a12;
            if det == 0.0 || det.is_nan() {
                break;
            }
            let step = [-(b22 * g1 - a12 * g2) / det, -(b11 * g2 - a12 * g1) / det];
            let trial = [p[0] + step[0], p[1] + step[1]];
            let c = sse(trial);
            if trial[1] > 0.0 && c < cost {
                let rel = (cost - c) / cost.max(1e-300);
                p = trial;
                cost = c;
                lambda = (lambda * 0.3).max(1e-12);
                improved = rel > 1e-14;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    let (ab, _) = project(t, v, p[0], p[1]);
    let (sigma, wd) = (p[0], p[1]);
    let w0 = (sigma * sigma + wd * wd).sqrt();
    // a = ω_d C₂ - σ C₁, b = -(σ C₂ + ω_d C₁).
    let det = -(wd * wd + sigma * sigma);
    let c1 = (ab[0] * sigma + ab[1] * wd) / det;
    let c2 = (-ab[0] * wd + ab[1] * sigma) / det;
    Ok(FreeVibration {
        f_hz: w0 / (2.0 * PI),
        zeta: sigma / w0,
        c1,
        c2,
        relative_residual: (cost / energy).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flexjoint::sim::Rng;

    /// The velocity (3.16) of the free vibration (3.14) with known parameters.
    fn eta_dot(t: f64, f: f64, zeta: f64, c1: f64, c2: f64) -> f64 {
        let w0 = 2.0 * PI * f;
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        let e = (-zeta * w0 * t).exp();
        -zeta * w0 * e * (c1 * (wd * t).cos() + c2 * (wd * t).sin())
            + wd * e * (c2 * (wd * t).cos() - c1 * (wd * t).sin())
    }

    #[test]
    fn a_synthetic_free_vibration_is_recovered() {
        let t: Vec<f64> = (0..1500).map(|k| k as f64 * 1e-3).collect();
        let mut rng = Rng::new(3);
        for (f, zeta, c1, c2) in [(3.7, 0.11, 0.002, -0.001), (5.9, 0.07, -0.001, 0.0005)] {
            let clean: Vec<f64> = t.iter().map(|&t| eta_dot(t, f, zeta, c1, c2)).collect();
            let peak = clean.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let noisy: Vec<f64> = clean
                .iter()
                .map(|x| x + 0.01 * peak * rng.normal())
                .collect();
            let fit = fit_free_vibration(&t, &noisy, 1.0, 15.0).unwrap();
            assert!((fit.f_hz / f - 1.0).abs() < 0.005, "{fit:?}");
            assert!((fit.zeta / zeta - 1.0).abs() < 0.03, "{fit:?}");
            assert!((fit.c1 / c1 - 1.0).abs() < 0.03, "{fit:?}");
            assert!((fit.c2 / c2 - 1.0).abs() < 0.05, "{fit:?}");
        }
    }

    #[test]
    fn a_silent_signal_is_an_error_that_says_so() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 1e-3).collect();
        let e = fit_free_vibration(&t, &vec![0.0; 100], 1.0, 15.0).unwrap_err();
        assert!(e.to_string().contains("nonzero"), "{e}");
    }

    #[test]
    fn dense_solve_matches_a_known_system() {
        let a = vec![
            vec![0.0, 2.0, 1.0],
            vec![1.0, 1.0, 0.0],
            vec![3.0, 0.0, 1.0],
        ];
        let x = solve_dense(&a, &[7.0, 3.0, 6.0]).unwrap();
        for (xi, e) in x.iter().zip([1.0, 2.0, 3.0]) {
            assert!((xi - e).abs() < 1e-12, "{x:?}");
        }
    }
}
