//! Input shaping (Chapters 3-4): the ZV, ZVD, EI and SI shapers, the percentage of residual
//! vibration (3.7), and the path-preserving shaping of the normalised arc length (3.10) in its
//! conventional, zero-time-delay (3.11)-(3.12) and modified zero-time-delay (4.9)-(4.17) forms.
//!
//! A shaper is a train of impulses `Σ A_i δ(t - t_i)` (3.3) with `t_1 = 0`, `A_i > 0`,
//! `Σ A_i = 1`. The plant is the damped oscillator `ω₀² / (s² + 2Dω₀s + ω₀²)` (3.1).

use ocp_ad::Expr;
use ocp_nlp::{Options, Status, SymbolicNlp};
use serde::{Deserialize, Serialize};

use crate::error::RoboticsError;

/// A train of impulses (3.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shaper {
    /// Amplitudes `A_i` (sum 1).
    pub amplitudes: Vec<f64>,
    /// Times `t_i` (s), increasing, `t_1 = 0`.
    pub times: Vec<f64>,
}

fn check_mode(f_hz: f64, zeta: f64) -> Result<(), RoboticsError> {
    if !(f_hz > 0.0 && f_hz.is_finite() && (0.0..1.0).contains(&zeta)) {
        return Err(RoboticsError::setting(
            "shaper frequency and damping ratio",
            "> 0 and in [0, 1)",
            format!("{f_hz} Hz and {zeta}"),
        ));
    }
    Ok(())
}

/// Damped period `2π/ω_d` (s) and the ratio `K = exp(-Dπ/√(1-D²))` of two half-period peaks.
fn damped(f_hz: f64, zeta: f64) -> (f64, f64) {
    let s = (1.0 - zeta * zeta).sqrt();
    (1.0 / (f_hz * s), (-zeta * std::f64::consts::PI / s).exp())
}

impl Shaper {
    /// Builds a shaper, checking (3.4) and the unit static gain (to 1%: printed designs are
    /// rounded, the thesis's SI amplitudes sum to 0.998).
    pub fn new(amplitudes: Vec<f64>, times: Vec<f64>) -> Result<Shaper, RoboticsError> {
        let ok = !amplitudes.is_empty()
            && amplitudes.len() == times.len()
            && amplitudes.iter().all(|a| a.is_finite() && *a >= 0.0)
            && times.iter().all(|t| t.is_finite() && *t >= 0.0)
            && times.windows(2).all(|w| w[1] >= w[0])
            && (amplitudes.iter().sum::<f64>() - 1.0).abs() < 1e-2;
        if !ok {
            return Err(RoboticsError::setting(
                "shaper amplitudes and times",
                "as many non-negative amplitudes summing to 1 as increasing times",
                format!("{amplitudes:?} at {times:?}"),
            ));
        }
        Ok(Shaper { amplitudes, times })
    }

    /// Zero vibration shaper (3.8): two impulses half a damped period apart.
    pub fn zv(f_hz: f64, zeta: f64) -> Result<Shaper, RoboticsError> {
        check_mode(f_hz, zeta)?;
        let (td, k) = damped(f_hz, zeta);
        Ok(Shaper {
            amplitudes: vec![1.0 / (1.0 + k), k / (1.0 + k)],
            times: vec![0.0, td / 2.0],
        })
    }

    /// Zero vibration and derivative shaper: `V = 0` and `∂V/∂ω = 0` at the design frequency.
    pub fn zvd(f_hz: f64, zeta: f64) -> Result<Shaper, RoboticsError> {
        check_mode(f_hz, zeta)?;
        let (td, k) = damped(f_hz, zeta);
        let d = (1.0 + k) * (1.0 + k);
        Ok(Shaper {
            amplitudes: vec![1.0 / d, 2.0 * k / d, k * k / d],
            times: vec![0.0, td / 2.0, td],
        })
    }

    /// Extra-insensitive shaper with tolerance `v_tol`: the undamped EI `((1+V)/4, (1-V)/2,
    /// (1+V)/4)` at `(0, T_d/2, T_d)`, weighted by `(1, K, K²)` as the damped ZVD is, with `V`
    /// chosen so that the residual at the design frequency is exactly `v_tol` (exact EI for
    /// `D = 0`; for `D > 0` the peak sits at the design frequency only to first order in `D`).
    pub fn ei(f_hz: f64, zeta: f64, v_tol: f64) -> Result<Shaper, RoboticsError> {
        check_mode(f_hz, zeta)?;
        if !(0.0..0.5).contains(&v_tol) {
            return Err(RoboticsError::setting("EI tolerance", "in [0, 0.5)", v_tol));
        }
        let (td, k) = damped(f_hz, zeta);
        // Residual at ω₀: K² V / (a₁ + a₂K + a₃K²) = v_tol, linear in V.
        let v = v_tol * (1.0 + k).powi(2) / 4.0 / (k * k - v_tol * (1.0 - k).powi(2) / 4.0);
        let a = [
            (1.0 + v) / 4.0,
            (1.0 - v) / 2.0 * k,
            (1.0 + v) / 4.0 * k * k,
        ];
        let s: f64 = a.iter().sum();
        Ok(Shaper {
            amplitudes: a.iter().map(|x| x / s).collect(),
            times: vec![0.0, td / 2.0, td],
        })
    }

    /// The delay `t_n` of the last impulse.
    pub fn delay(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// Percentage of residual vibration (3.7) on the oscillator of frequency `f_hz` and
    /// damping `zeta` (a ratio: 1 = unshaped).
    pub fn residual(&self, f_hz: f64, zeta: f64) -> f64 {
        let w0 = 2.0 * std::f64::consts::PI * f_hz;
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        let tn = self.delay();
        let (mut a, mut b) = (0.0, 0.0);
        for (ai, ti) in self.amplitudes.iter().zip(&self.times) {
            let e = ai * (-w0 * zeta * (tn - ti)).exp();
            a += e * (wd * ti).cos();
            b += e * (wd * ti).sin();
        }
        a.hypot(b)
    }

    /// The largest residual over `[f_lo, f_hi]` on a uniform grid of `n` frequencies, with
    /// the frequency where it occurs.
    pub fn max_residual(&self, f_lo: f64, f_hi: f64, zeta: f64, n: usize) -> (f64, f64) {
        let n = n.max(2);
        (0..n)
            .map(|i| f_lo + (f_hi - f_lo) * i as f64 / (n - 1) as f64)
            .map(|f| (self.residual(f, zeta), f))
            .fold(
                (f64::NEG_INFINITY, f_lo),
                |m, x| if x.0 > m.0 { x } else { m },
            )
    }

    /// The time-scaled shaper (4.13): every delay multiplied by `alpha`.
    pub fn time_scaled(&self, alpha: f64) -> Shaper {
        Shaper {
            amplitudes: self.amplitudes.clone(),
            times: self.times.iter().map(|t| alpha * t).collect(),
        }
    }

    /// The shaped signal `Σ A_i u(t - t_i)` (3.12), with `u` taken by the caller for any time
    /// (extended before 0 and after its end as it needs).
    pub fn apply(&self, u: impl Fn(f64) -> f64, t: f64) -> f64 {
        self.amplitudes
            .iter()
            .zip(&self.times)
            .map(|(a, ti)| a * u(t - ti))
            .sum()
    }

    /// The sensitivity curve (as Fig. 3.11): residual at `ratio · f_hz` for each ratio.
    pub fn sensitivity(&self, f_hz: f64, zeta: f64, ratios: &[f64]) -> Vec<f64> {
        ratios
            .iter()
            .map(|r| self.residual(r * f_hz, zeta))
            .collect()
    }
}

/// Settings of the SI design (3.9).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SiSettings {
    /// Number of impulses.
    pub impulses: usize,
    /// Design frequency (Hz).
    pub f_hz: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// Band `[f_lo, f_hi]` (Hz) where the residual must stay below `v0`.
    pub band: (f64, f64),
    /// Residual bound `V_0`.
    pub v0: f64,
    /// Frequency samples of (3.9) at the start.
    pub samples: usize,
    /// Points of the dense check of the band.
    pub dense: usize,
    /// Rounds of the exchange (the worst dense frequency joins the samples).
    pub max_rounds: usize,
}

impl Default for SiSettings {
    /// Section 3.4: three impulses, 4.5 Hz, damping 0.05, 15% over 3.6-5.4 Hz.
    fn default() -> Self {
        SiSettings {
            impulses: 3,
            f_hz: 4.5,
            zeta: 0.05,
            band: (3.6, 5.4),
            v0: 0.15,
            samples: 13,
            dense: 4001,
            max_rounds: 20,
        }
    }
}

/// An SI design and how it was found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SiDesign {
    /// The shaper.
    pub shaper: Shaper,
    /// The NLP status of the last round.
    pub status: Status,
    /// Frequencies the final round constrained (Hz).
    pub samples: Vec<f64>,
    /// Largest residual on the dense grid of the band.
    pub max_residual_in_band: f64,
    /// Total interior-point iterations over the rounds.
    pub iterations: usize,
}

/// Designs the SI shaper by the frequency-sampling optimisation (3.9) with our NLP solver:
/// `min t_n` over the amplitudes and delays, with `V(ω_j)² ≤ V_0²` at the samples. Because
/// (3.9) only constrains the samples, the band is then checked on a dense grid and the worst
/// frequency is added to the samples until the dense maximum is within `V_0 + 1e-6`
/// (an exchange method).
pub fn design_si(s: &SiSettings) -> Result<SiDesign, RoboticsError> {
    check_mode(s.f_hz, s.zeta)?;
    let n = s.impulses;
    if n < 2 || s.samples < 2 || !(s.band.0 > 0.0 && s.band.1 > s.band.0) || s.v0 <= 0.0 {
        return Err(RoboticsError::setting(
            "SI design settings",
            ">= 2 impulses, >= 2 samples, a band 0 < lo < hi and V0 > 0",
            format!("{s:?}"),
        ));
    }
    let (td, _) = damped(s.f_hz, s.zeta);
    let mut samples: Vec<f64> = (0..s.samples)
        .map(|i| s.band.0 + (s.band.1 - s.band.0) * i as f64 / (s.samples - 1) as f64)
        .collect();
    // Start: equal spacing over one damped period, binomial-like amplitudes.
    let mut x0: Vec<f64> = Vec::with_capacity(2 * n);
    let binom: Vec<f64> = (0..n).map(|i| binomial(n - 1, i)).collect();
    let bsum: f64 = binom.iter().sum();
    x0.extend(binom.iter().map(|b| b / bsum));
    x0.extend((1..n).map(|i| td * i as f64 / (n - 1) as f64));
    let opts = Options::default();
    let mut iterations = 0;
    let mut status = Status::Failed;
    for _ in 0..s.max_rounds {
        let sol = solve_si_round(s, &samples, &x0, &opts)?;
        iterations += sol.1;
        status = sol.2;
        x0 = sol.0;
        let shaper = si_shaper(n, &x0);
        let (vmax, fmax) = shaper.max_residual(s.band.0, s.band.1, s.zeta, s.dense);
        if vmax <= s.v0 + 1e-6 || !status.is_success() {
            return Ok(SiDesign {
                shaper,
                status,
                samples,
                max_residual_in_band: vmax,
                iterations,
            });
        }
        samples.push(fmax);
    }
    let shaper = si_shaper(n, &x0);
    let (vmax, _) = shaper.max_residual(s.band.0, s.band.1, s.zeta, s.dense);
    Ok(SiDesign {
        shaper,
        status,
        samples,
        max_residual_in_band: vmax,
        iterations,
    })
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |c, i| c * (n - i) as f64 / (i + 1) as f64)
}

/// Variables `(A_1..A_n, t_2..t_n)`; `t_1 = 0`.
fn si_shaper(n: usize, x: &[f64]) -> Shaper {
    let mut times = vec![0.0];
    times.extend_from_slice(&x[n..2 * n - 1]);
    Shaper {
        amplitudes: x[..n].to_vec(),
        times,
    }
}

fn solve_si_round(
    s: &SiSettings,
    samples: &[f64],
    x0: &[f64],
    opts: &Options,
) -> Result<(Vec<f64>, usize, Status), RoboticsError> {
    let n = s.impulses;
    let a: Vec<Expr> = (0..n).map(|i| Expr::symbol(&format!("A{i}"))).collect();
    let t: Vec<Expr> = (1..n).map(|i| Expr::symbol(&format!("t{i}"))).collect();
    let mut times = vec![Expr::from(0.0)];
    times.extend(t.iter().cloned());
    let tn = times[n - 1].clone();
    let mut g: Vec<Expr> = Vec::new();
    let (mut gl, mut gu) = (Vec::new(), Vec::new());
    // Unit static gain.
    g.push(a.iter().fold(Expr::from(0.0), |acc, x| acc + x));
    gl.push(1.0);
    gu.push(1.0);
    // Increasing delays (3.4).
    for i in 1..n {
        g.push(&times[i] - &times[i - 1]);
        gl.push(0.0);
        gu.push(f64::INFINITY);
    }
    for f in samples {
        let w0 = 2.0 * std::f64::consts::PI * f;
        let wd = w0 * (1.0 - s.zeta * s.zeta).sqrt();
        let (mut ca, mut cb) = (Expr::from(0.0), Expr::from(0.0));
        for i in 0..n {
            let e = &a[i] * ((&times[i] - &tn) * (w0 * s.zeta)).exp();
            ca += &e * (&times[i] * wd).cos();
            cb += &e * (&times[i] * wd).sin();
        }
        g.push(ca.square() + cb.square());
        gl.push(f64::NEG_INFINITY);
        gu.push(s.v0 * s.v0);
    }
    let mut x: Vec<Expr> = a.clone();
    x.extend(t.iter().cloned());
    let mut xl = vec![0.0; 2 * n - 1];
    let mut xu = vec![1.0; 2 * n - 1];
    for i in n..2 * n - 1 {
        xl[i] = 0.0;
        xu[i] = 10.0;
    }
    let mut nlp = SymbolicNlp::new(&x, &tn, &g)?
        .with_bounds(&xl, &xu)?
        .with_constraint_bounds(&gl, &gu)?
        .with_start(x0)?;
    let sol = ocp_nlp::solve(&mut nlp, opts)?;
    Ok((sol.x, sol.stats.iterations, sol.status))
}

/// Time scales of zero-time-delay shaping for a motion of length `t_motion` and a shaper of
/// delay `delay`: `α = (T - Δ_n)/T` (3.11), (4.5) and `α' = T/(T + Δ_n)` (4.11).
pub fn ztd_scales(t_motion: f64, delay: f64) -> (f64, f64) {
    ((t_motion - delay) / t_motion, t_motion / (t_motion + delay))
}

/// The motion length `T` that makes the printed `α` and `α'` consistent with a shaper delay
/// `Δ`: least squares of `α(T) - α`, `α'(T) - α'` over `T` (each scale alone gives
/// `T = Δ/(1-α)` and `T = α'Δ/(1-α')`; the Gauss-Newton iteration starts at their mean).
pub fn recover_motion_length(alpha: f64, alpha_prime: f64, delay: f64) -> f64 {
    let mut t = 0.5 * (delay / (1.0 - alpha) + alpha_prime * delay / (1.0 - alpha_prime));
    for _ in 0..50 {
        let (a, ap) = ztd_scales(t, delay);
        let r = [a - alpha, ap - alpha_prime];
        let j = [delay / (t * t), delay / ((t + delay) * (t + delay))];
        let step = (j[0] * r[0] + j[1] * r[1]) / (j[0] * j[0] + j[1] * j[1]);
        t -= step;
        if step.abs() < 1e-15 * t {
            break;
        }
    }
    t
}

/// How a normalised arc length `s(t)` on `[0, T]` is shaped (Sections 3.3, 4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ShapingMode {
    /// Conventional: `Σ A_i s(t - t_i)`, ends at `T + t_n`.
    Conventional,
    /// Zero time delay (3.11)-(3.12): `s` accelerated by `α = (T - t_n)/T`, then shaped; ends
    /// at `T`.
    ZeroTimeDelay,
    /// Modified zero time delay (4.9)-(4.17): `s` accelerated by `α' = T/(T + t_n)`, shaped by
    /// the time-scaled shaper (4.13), then filtered by the compensator `F(s)` (4.17).
    ModifiedZeroTimeDelay,
}

/// A shaped normalised arc length, tabulated on a uniform grid from 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapedPath {
    /// Sample spacing (s).
    pub dt: f64,
    /// `s` at `k dt`.
    pub s: Vec<f64>,
    /// When the command reaches its end value (s).
    pub motion_time: f64,
}

impl ShapedPath {
    /// Linear interpolation, held at both ends.
    pub fn at(&self, t: f64) -> f64 {
        let n = self.s.len();
        if n == 0 {
            return 0.0;
        }
        let x = (t / self.dt).max(0.0);
        let k = (x.floor() as usize).min(n - 1);
        if k + 1 >= n {
            return self.s[n - 1];
        }
        let w = x - k as f64;
        self.s[k] * (1.0 - w) + self.s[k + 1] * w
    }
}

/// Shapes the normalised arc length `s` (on `[0, t_motion]`, extended by 0 before and 1
/// after) for the oscillator `(f_hz, zeta)` with `shaper` (designed for that oscillator),
/// tabulated every `dt` up to `t_end`.
#[allow(clippy::too_many_arguments)] // the plant, the motion and the grid: all needed
pub fn shape_path(
    s: impl Fn(f64) -> f64,
    t_motion: f64,
    shaper: &Shaper,
    mode: ShapingMode,
    f_hz: f64,
    zeta: f64,
    dt: f64,
    t_end: f64,
) -> Result<ShapedPath, RoboticsError> {
    check_mode(f_hz, zeta)?;
    let tn = shaper.delay();
    if !(t_motion > tn && dt > 0.0 && t_end > 0.0) {
        return Err(RoboticsError::setting(
            "shaping's motion time (s) and dt",
            "longer than the shaper's delay and > 0",
            format!("{t_motion} (delay {tn}) and {dt}"),
        ));
    }
    let ext = |t: f64| {
        if t <= 0.0 {
            0.0
        } else if t >= t_motion {
            1.0
        } else {
            s(t)
        }
    };
    let steps = (t_end / dt).ceil() as usize + 1;
    let grid = (0..steps).map(|k| k as f64 * dt);
    Ok(match mode {
        ShapingMode::Conventional => ShapedPath {
            dt,
            s: grid.map(|t| shaper.apply(ext, t)).collect(),
            motion_time: t_motion + tn,
        },
        ShapingMode::ZeroTimeDelay => {
            let (alpha, _) = ztd_scales(t_motion, tn);
            ShapedPath {
                dt,
                s: grid.map(|t| shaper.apply(|x| ext(x / alpha), t)).collect(),
                motion_time: t_motion,
            }
        }
        ShapingMode::ModifiedZeroTimeDelay => {
            let (_, ap) = ztd_scales(t_motion, tn);
            let sf = shaper.time_scaled(ap);
            let x: Vec<f64> = grid.map(|t| sf.apply(|x| ext(x / ap), t)).collect();
            ShapedPath {
                dt,
                s: compensate(&x, dt, ap, f_hz, zeta),
                motion_time: t_motion,
            }
        }
    })
}

/// The compensator `F(s) = (s² + 2Dω₀s + ω₀²)/((α's)² + 2α'Dω₀s + ω₀²)` (4.17) applied to a
/// signal sampled every `dt` (zero initial state). Written as `F = 1/α'² + F₀` with the
/// strictly proper rest `F₀`, whose state `w` obeys
/// `α'² ẅ + 2α'Dω₀ ẇ + ω₀² w = 2Dω₀(1 - 1/α') ẋ + ω₀²(1 - 1/α'²) x`; to keep the input
/// derivative out, the state is `(w, α'²ẇ - 2Dω₀(1 - 1/α') x)`. Integrated with the exact
/// midpoint of a linear interpolation (RK4 on sub-steps).
pub fn compensate(x: &[f64], dt: f64, alpha_p: f64, f_hz: f64, zeta: f64) -> Vec<f64> {
    let w0 = 2.0 * std::f64::consts::PI * f_hz;
    let a2 = alpha_p * alpha_p;
    let c1 = 2.0 * zeta * w0 * (1.0 - 1.0 / alpha_p);
    let c0 = w0 * w0 * (1.0 - 1.0 / a2);
    // z1 = w, z2 = α'² ẇ - c1 x:  ż1 = (z2 + c1 x)/α'²,
    // ż2 = α'² ẅ - c1 ẋ = -2α'Dω₀ ẇ - ω₀² w + c0 x.
    let rhs = |z: [f64; 2], u: f64| {
        let wd = (z[1] + c1 * u) / a2;
        [
            wd,
            -2.0 * alpha_p * zeta * w0 * wd - w0 * w0 * z[0] + c0 * u,
        ]
    };
    let mut z = [0.0, 0.0];
    let mut out = Vec::with_capacity(x.len());
    let sub = 8;
    let h = dt / sub as f64;
    for k in 0..x.len() {
        out.push(x[k] / a2 + z[0]);
        if k + 1 == x.len() {
            break;
        }
        for j in 0..sub {
            let u = |th: f64| {
                let w = (j as f64 + th) / sub as f64;
                x[k] * (1.0 - w) + x[k + 1] * w
            };
            let k1 = rhs(z, u(0.0));
            let k2 = rhs([z[0] + 0.5 * h * k1[0], z[1] + 0.5 * h * k1[1]], u(0.5));
            let k3 = rhs([z[0] + 0.5 * h * k2[0], z[1] + 0.5 * h * k2[1]], u(0.5));
            let k4 = rhs([z[0] + h * k3[0], z[1] + h * k3[1]], u(1.0));
            for i in 0..2 {
                z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
    out
}

/// The impulse response `h(t) = ω₀/√(1-D²) e^{-Dω₀t} sin(ω_d t)` of (3.2) with `K = 1`.
pub fn impulse_response(t: f64, f_hz: f64, zeta: f64) -> f64 {
    if t < 0.0 {
        return 0.0;
    }
    let w0 = 2.0 * std::f64::consts::PI * f_hz;
    let s = (1.0 - zeta * zeta).sqrt();
    w0 / s * (-zeta * w0 * t).exp() * (w0 * s * t).sin()
}
