//! The path-velocity-decomposition baseline for the wafer robot (the thesis compares its
//! trajectory optimisation against such a planner, its ref. 76).
//!
//! 1. **Path.** The straight joint-space line from `q0` to `qf` (the thesis's initial guess)
//!    bent through one via point so that it clears the corner spheres and the workspace walls:
//!    `q(s) = (1 - s) q0 + s qf + 4 s (1 - s) b`, `s ∈ [0, 1]`, which passes through
//!    `q_via = (q0 + qf)/2 + b` at `s = ½`. A single smooth (quadratic) segment rather than two
//!    straight ones: a polyline has a corner at the via point, where the motion would have to
//!    stop. The bulge `b` is found by a grid search and Nelder–Mead on the motion time,
//!    subject to a clearance of at least ε on a dense sampling of the path.
//! 2. **Time scaling.** `s(t) = ŝ(t / T)` with `ŝ` a rest-to-rest 7-phase S-curve (jerk
//!    `+J_a, 0, -J_a`, cruise, `-J_d, 0, +J_d`, the phase fractions free). Along the fixed
//!    path every limit is homogeneous in `1/T`:
//!    `q̇ = q' ŝ' / T`, `q̈ = (q'' ŝ'² + q' ŝ'') / T²`, `q⃛ = (q''' ŝ'³ + 3 q'' ŝ' ŝ'' + q' ŝ''') / T³`,
//!    and the wafer acceleration `(x'' ŝ'² + x' ŝ'') / T²`, so for a given shape the least
//!    feasible `T` is the largest of `|·|/v`, `√(|·|/a)`, `∛(|·|/j)` over a dense sampling -
//!    exact, no bisection needed. Nelder–Mead then minimises `T` over the phase fractions.
//!
//! The result is time-optimal within this family, not the exact jerk-limited time-optimal
//! scaling of the path (a third-order TOPP problem): its `t_f` is an upper bound on that.

use crate::collision::SphereModel;
use crate::error::RoboticsError;
use crate::kinematics::link_motions;
use crate::model::Chain;
use crate::models::{wafer_robot, wafer_spheres, WaferLimits, WAFER_LIMITS, WAFER_LINKS};

/// `q(s) = (1 - s) q0 + s qf + 4 s (1 - s) b`.
#[derive(Clone, Debug, PartialEq)]
pub struct ViaPath {
    /// Start.
    pub q0: Vec<f64>,
    /// End.
    pub qf: Vec<f64>,
    /// Bulge `b`: the via point minus the midpoint of the straight line.
    pub bulge: Vec<f64>,
}

impl ViaPath {
    /// The path through `via` at `s = ½`.
    pub fn through(q0: &[f64], via: &[f64], qf: &[f64]) -> ViaPath {
        let bulge = (0..q0.len())
            .map(|i| via[i] - 0.5 * (q0[i] + qf[i]))
            .collect();
        ViaPath {
            q0: q0.to_vec(),
            qf: qf.to_vec(),
            bulge,
        }
    }

    /// The via point `q(½)`.
    pub fn via(&self) -> Vec<f64> {
        self.eval(0.5)[0].clone()
    }

    /// `[q, q', q'', q''']` at `s`.
    pub fn eval(&self, s: f64) -> [Vec<f64>; 4] {
        let n = self.q0.len();
        let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for i in 0..n {
            let (a, f, b) = (self.q0[i], self.qf[i], self.bulge[i]);
            out[0][i] = (1.0 - s) * a + s * f + 4.0 * s * (1.0 - s) * b;
            out[1][i] = f - a + 4.0 * (1.0 - 2.0 * s) * b;
            out[2][i] = -8.0 * b;
        }
        out
    }
}

/// A rest-to-rest S-curve `ŝ(τ)` on `τ ∈ [0, 1]` from 0 to 1 with piecewise-constant jerk:
/// phases `(t1, +J_a), (t2, 0), (t1, -J_a), (t4, 0), (t5, -J_d), (t6, 0), (t5, +J_d)`.
#[derive(Clone, Debug, PartialEq)]
pub struct SCurve {
    /// Phase durations (fractions of the motion, summing to 1), in order.
    pub phases: [f64; 7],
    /// Jerk in each phase (normalised: for `T = 1`).
    pub jerks: [f64; 7],
    /// State `(ŝ, ŝ', ŝ'')` at the start of each phase.
    starts: [[f64; 3]; 7],
}

impl SCurve {
    /// The S-curve of the fractions `(t1, t2, t4, t5, t6)` (normalised to sum 1 as
    /// `2 t1 + t2 + t4 + 2 t5 + t6 = 1`; `t1`, `t5` must be positive).
    pub fn new(f: [f64; 5]) -> Option<SCurve> {
        let [t1, t2, t4, t5, t6] = f;
        if !(t1 > 0.0 && t5 > 0.0 && t2 >= 0.0 && t4 >= 0.0 && t6 >= 0.0) {
            return None;
        }
        let sum = 2.0 * t1 + t2 + t4 + 2.0 * t5 + t6;
        let [t1, t2, t4, t5, t6] = [t1 / sum, t2 / sum, t4 / sum, t5 / sum, t6 / sum];
        // Peak speed v = J_a t1 (t1 + t2) = J_d t5 (t5 + t6); the distance is
        // v [(2 t1 + t2)/2 + t4 + (2 t5 + t6)/2] = 1.
        let v = 1.0 / ((2.0 * t1 + t2) / 2.0 + t4 + (2.0 * t5 + t6) / 2.0);
        let ja = v / (t1 * (t1 + t2));
        let jd = v / (t5 * (t5 + t6));
        let phases = [t1, t2, t1, t4, t5, t6, t5];
        let jerks = [ja, 0.0, -ja, 0.0, -jd, 0.0, jd];
        let mut starts = [[0.0; 3]; 7];
        let mut x = [0.0; 3];
        for k in 0..7 {
            starts[k] = x;
            x = Self::advance(x, jerks[k], phases[k]);
        }
        Some(SCurve {
            phases,
            jerks,
            starts,
        })
    }

    fn advance(x: [f64; 3], j: f64, u: f64) -> [f64; 3] {
        [
            x[0] + x[1] * u + x[2] * u * u / 2.0 + j * u * u * u / 6.0,
            x[1] + x[2] * u + j * u * u / 2.0,
            x[2] + j * u,
        ]
    }

    /// `(ŝ, ŝ', ŝ'', ŝ''')` at `τ` in phase `k` at offset `u`.
    fn at_phase(&self, k: usize, u: f64) -> [f64; 4] {
        let x = Self::advance(self.starts[k], self.jerks[k], u);
        [x[0], x[1], x[2], self.jerks[k]]
    }

    /// `(ŝ, ŝ', ŝ'', ŝ''')` at `τ ∈ [0, 1]` (the jerk of the phase `τ` falls in).
    pub fn eval(&self, tau: f64) -> [f64; 4] {
        let mut t0 = 0.0;
        for k in 0..7 {
            if tau <= t0 + self.phases[k] || k == 6 {
                return self.at_phase(k, (tau - t0).clamp(0.0, self.phases[k]));
            }
            t0 += self.phases[k];
        }
        [1.0, 0.0, 0.0, 0.0]
    }

    /// Samples covering every phase, both ends of each included (so both one-sided jerks at a
    /// switch are seen): about `n` in all.
    pub fn samples(&self, n: usize) -> Vec<[f64; 4]> {
        let mut out = Vec::with_capacity(n + 14);
        for k in 0..7 {
            let m = ((self.phases[k] * n as f64).ceil() as usize).max(1);
            for i in 0..=m {
                out.push(self.at_phase(k, self.phases[k] * i as f64 / m as f64));
            }
        }
        out
    }
}

/// Path-derivative data of the wafer robot at one point: joint `q', q'', q'''` and wafer-centre
/// `x', x''` (x and y).
struct PathPoint {
    dq: [Vec<f64>; 3],
    dx: [[f64; 2]; 2],
}

fn path_point(chain: &Chain, path: &ViaPath, s: f64) -> Result<PathPoint, RoboticsError> {
    let [q, d1, d2, d3] = path.eval(s);
    // The velocity/acceleration recursion with (q̇, q̈) := (q', q'') gives (x', x'').
    let m = &link_motions(chain, &q, &d1, &d2)?[2];
    let p = [WAFER_LINKS[2], 0.0, 0.0];
    let v = m.point_velocity(p);
    let a = m.point_acceleration(p);
    Ok(PathPoint {
        dq: [d1, d2, d3],
        dx: [[v.x, v.y], [a.x, a.y]],
    })
}

/// The least `T` for which `s(t) = ŝ(t/T)` along `path` meets every limit of `limits` at the
/// samples of the shape (about `n` of them).
pub fn min_time(
    chain: &Chain,
    path: &ViaPath,
    shape: &SCurve,
    limits: &WaferLimits,
    n: usize,
) -> Result<f64, RoboticsError> {
    let mut t: f64 = 0.0;
    for [s, s1, s2, s3] in shape.samples(n) {
        let p = path_point(chain, path, s)?;
        for i in 0..3 {
            let [d1, d2, d3] = [p.dq[0][i], p.dq[1][i], p.dq[2][i]];
            let v = (d1 * s1).abs() / limits.velocity[i];
            let a = (d2 * s1 * s1 + d1 * s2).abs() / limits.acceleration[i];
            let j = (d3 * s1 * s1 * s1 + 3.0 * d2 * s1 * s2 + d1 * s3).abs() / limits.jerk[i];
            t = t.max(v).max(a.sqrt()).max(j.cbrt());
        }
        for k in 0..2 {
            let w = (p.dx[1][k] * s1 * s1 + p.dx[0][k] * s2).abs() / limits.wafer_acceleration;
            t = t.max(w.sqrt());
        }
    }
    Ok(t)
}

/// Smallest clearance (surface distance; the spheres of the model) along the path, sampled at
/// `n + 1` points.
pub fn path_clearance(
    chain: &Chain,
    model: &SphereModel,
    path: &ViaPath,
    n: usize,
) -> Result<f64, RoboticsError> {
    let mut c = f64::INFINITY;
    for k in 0..=n {
        let q = &path.eval(k as f64 / n as f64)[0];
        c = c.min(model.clearances(chain, q)?.min());
    }
    Ok(c)
}

/// Nelder–Mead minimisation (standard coefficients), for the few-dimensional, non-smooth
/// searches of this module.
fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> f64, x0: &[f64], step: f64, iters: usize) -> Vec<f64> {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.to_vec(), f(x0)));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let fx = f(&x);
        simplex.push((x, fx));
    }
    for _ in 0..iters {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let best = simplex[0].1;
        let worst = simplex[n].1;
        if (worst - best).abs() <= 1e-10 * (1.0 + best.abs()) {
            break;
        }
        let mut c = vec![0.0; n];
        for (x, _) in &simplex[..n] {
            for i in 0..n {
                c[i] += x[i] / n as f64;
            }
        }
        let along =
            |t: f64, w: &[f64]| -> Vec<f64> { (0..n).map(|i| c[i] + t * (w[i] - c[i])).collect() };
        let xw = simplex[n].0.clone();
        let xr = along(-1.0, &xw);
        let fr = f(&xr);
        if fr < simplex[0].1 {
            let xe = along(-2.0, &xw);
            let fe = f(&xe);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let xc = if fr < worst {
                along(-0.5, &xw)
            } else {
                along(0.5, &xw)
            };
            let fc = f(&xc);
            if fc < fr.min(worst) {
                simplex[n] = (xc, fc);
            } else {
                let x0 = simplex[0].0.clone();
                for (x, fx) in simplex.iter_mut().skip(1) {
                    for i in 0..n {
                        x[i] = x0[i] + 0.5 * (x[i] - x0[i]);
                    }
                    *fx = f(x);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    simplex.swap_remove(0).0
}

/// Phase fractions from unconstrained parameters (t1, t5 kept away from 0).
fn shape_of(p: &[f64]) -> Option<SCurve> {
    SCurve::new([
        0.01 + p[0] * p[0],
        p[1] * p[1],
        p[2] * p[2],
        0.01 + p[3] * p[3],
        p[4] * p[4],
    ])
}

/// The baseline's result.
#[derive(Clone, Debug)]
pub struct Baseline {
    /// The collision-free path.
    pub path: ViaPath,
    /// The time-scaling shape.
    pub shape: SCurve,
    /// Motion time (s).
    pub tf: f64,
    /// Smallest clearance along the path (m), sampled densely.
    pub min_clearance: f64,
    /// The jerk-only lower bound `max_i (32 |qf_i - q0_i| / j_i)^(1/3)` (`models/README.md`).
    pub jerk_lower_bound: f64,
}

impl Baseline {
    /// `(q, q̇, q̈, q⃛)` at time `t ∈ [0, t_f]`.
    pub fn sample(&self, t: f64) -> [Vec<f64>; 4] {
        let tau = (t / self.tf).clamp(0.0, 1.0);
        let [s, s1, s2, s3] = self.shape.eval(tau);
        let (s1, s2, s3) = (s1 / self.tf, s2 / self.tf.powi(2), s3 / self.tf.powi(3));
        let [q, d1, d2, d3] = self.path.eval(s);
        let n = q.len();
        let qd = (0..n).map(|i| d1[i] * s1).collect();
        let qdd = (0..n).map(|i| d2[i] * s1 * s1 + d1[i] * s2).collect();
        let qddd = (0..n)
            .map(|i| d3[i] * s1 * s1 * s1 + 3.0 * d2[i] * s1 * s2 + d1[i] * s3)
            .collect();
        [q, qd, qdd, qddd]
    }
}

/// The path-velocity-decomposition baseline for the wafer robot between `q0` and `qf`
/// (see the module documentation).
pub fn wafer_baseline(q0: &[f64], qf: &[f64]) -> Result<Baseline, RoboticsError> {
    let chain = wafer_robot();
    chain.check_len("q0", q0.len())?;
    chain.check_len("qf", qf.len())?;
    let model = wafer_spheres();
    let limits = WAFER_LIMITS;
    // Searches sample the path coarsely and ask for a little more than ε; the result is
    // verified on a dense sampling.
    let (n_search, n_final) = (120, 4000);
    let need = model.epsilon + 2e-3;
    let bang = SCurve::new([0.25, 0.0, 0.0, 0.25, 0.0]).ok_or(RoboticsError::NoBaseline(
        "the default S-curve shape is infeasible",
    ))?;
    let cost = |b: &[f64], shape: &SCurve, n: usize| -> f64 {
        let path = ViaPath {
            q0: q0.to_vec(),
            qf: qf.to_vec(),
            bulge: b.to_vec(),
        };
        let cl = path_clearance(&chain, &model, &path, n).unwrap_or(f64::NEG_INFINITY);
        let t = min_time(&chain, &path, shape, &limits, n).unwrap_or(f64::INFINITY);
        // Collision: a penalty that grows with the penetration, so the search is led out.
        if cl < need {
            t + 100.0 + 1000.0 * (need - cl)
        } else {
            t
        }
    };
    // Grid search over the bulge.
    let grid: Vec<f64> = (-6..=6).map(|k| 0.25 * k as f64).collect();
    let mut best = (vec![0.0; 3], f64::INFINITY);
    for &b0 in &grid {
        for &b1 in &grid {
            for &b2 in &grid {
                let b = [b0, b1, b2];
                let c = cost(&b, &bang, 40);
                if c < best.1 {
                    best = (b.to_vec(), c);
                }
            }
        }
    }
    // Alternate: refine the path for the shape, then the shape for the path.
    let mut bulge = best.0;
    let mut p = vec![0.5, 0.0, 0.0, 0.5, 0.0];
    let mut shape = bang;
    for _ in 0..2 {
        bulge = nelder_mead(&mut |b| cost(b, &shape, n_search), &bulge, 0.1, 300);
        let path = ViaPath {
            q0: q0.to_vec(),
            qf: qf.to_vec(),
            bulge: bulge.clone(),
        };
        p = nelder_mead(
            &mut |p| match shape_of(p) {
                Some(s) => min_time(&chain, &path, &s, &limits, n_search).unwrap_or(f64::INFINITY),
                None => f64::INFINITY,
            },
            &p,
            0.1,
            400,
        );
        shape = shape_of(&p).ok_or(RoboticsError::NoBaseline(
            "the S-curve search found no feasible shape",
        ))?;
    }
    let path = ViaPath {
        q0: q0.to_vec(),
        qf: qf.to_vec(),
        bulge,
    };
    let min_clearance = path_clearance(&chain, &model, &path, n_final)?;
    if min_clearance < model.epsilon {
        return Err(RoboticsError::NoClearPath {
            clearance: min_clearance,
        });
    }
    let tf = min_time(&chain, &path, &shape, &limits, n_final)?;
    let jerk_lower_bound = (0..3)
        .map(|i| (32.0 * (qf[i] - q0[i]).abs() / limits.jerk[i]).cbrt())
        .fold(0.0, f64::max);
    Ok(Baseline {
        path,
        shape,
        tf,
        min_clearance,
        jerk_lower_bound,
    })
}
