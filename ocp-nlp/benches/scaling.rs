//! Scaling benchmark: time per interior-point iteration against problem size on a
//! discretised optimal-control problem (a torque-limited pendulum, explicit Euler):
//!
//! ```text
//! min  h sum_k (theta_k^2 + omega_k^2 + 0.1 u_k^2)
//! s.t. theta_{k+1} = theta_k + h omega_k,  omega_{k+1} = omega_k + h (u_k - sin theta_k),
//!      theta_0 = 1, omega_0 = 0, |u_k| <= 0.5,   k = 0..N-1, h = 10 / N
//! ```
//!
//! with 3 (N + 1) variables, from 10^2 to 10^5. The KKT matrix is banded after ordering, so
//! the time per iteration should grow linearly; the table prints it with the ratio
//! `(time/iter/n) / (time/iter/n of the smallest size)`, which should stay near 1.
//! Run: `cargo bench -p ocp-nlp --bench scaling`.

use std::time::Instant;

use ocp_nlp::{EvalResult, LinearSolverChoice, NlpProblem, Options};

struct Pendulum {
    n_stages: usize,
    h: f64,
}

impl Pendulum {
    fn new(n_stages: usize) -> Self {
        Pendulum {
            n_stages,
            h: 10.0 / n_stages as f64,
        }
    }
    // Variable layout: (theta_k, omega_k, u_k) for k = 0..=N.
    fn th(k: usize) -> usize {
        3 * k
    }
    fn om(k: usize) -> usize {
        3 * k + 1
    }
    fn u(k: usize) -> usize {
        3 * k + 2
    }
}

impl NlpProblem for Pendulum {
    fn n(&self) -> usize {
        3 * (self.n_stages + 1)
    }
    fn m(&self) -> usize {
        2 * self.n_stages
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        for k in 0..=self.n_stages {
            x_l[Self::th(k)] = f64::NEG_INFINITY;
            x_u[Self::th(k)] = f64::INFINITY;
            x_l[Self::om(k)] = f64::NEG_INFINITY;
            x_u[Self::om(k)] = f64::INFINITY;
            x_l[Self::u(k)] = -0.5;
            x_u[Self::u(k)] = 0.5;
        }
        x_l[0] = 1.0;
        x_u[0] = 1.0;
        x_l[1] = 0.0;
        x_u[1] = 0.0;
        g_l.fill(0.0);
        g_u.fill(0.0);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.fill(0.0);
        x[0] = 1.0;
    }
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
        let mut f = 0.0;
        for k in 0..=self.n_stages {
            f += x[Self::th(k)].powi(2) + x[Self::om(k)].powi(2) + 0.1 * x[Self::u(k)].powi(2);
        }
        Ok(self.h * f)
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        for k in 0..=self.n_stages {
            g[Self::th(k)] = 2.0 * self.h * x[Self::th(k)];
            g[Self::om(k)] = 2.0 * self.h * x[Self::om(k)];
            g[Self::u(k)] = 0.2 * self.h * x[Self::u(k)];
        }
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        let h = self.h;
        for k in 0..self.n_stages {
            let (th, om, u) = (x[Self::th(k)], x[Self::om(k)], x[Self::u(k)]);
            g[2 * k] = x[Self::th(k + 1)] - th - h * om;
            g[2 * k + 1] = x[Self::om(k + 1)] - om - h * (u - th.sin());
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::new();
        for k in 0..self.n_stages {
            let (r1, r2) = (2 * k, 2 * k + 1);
            s.extend([(r1, Self::th(k + 1)), (r1, Self::th(k)), (r1, Self::om(k))]);
            s.extend([
                (r2, Self::om(k + 1)),
                (r2, Self::om(k)),
                (r2, Self::th(k)),
                (r2, Self::u(k)),
            ]);
        }
        s
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> EvalResult {
        let h = self.h;
        for k in 0..self.n_stages {
            let th = x[Self::th(k)];
            v[7 * k..7 * k + 7].copy_from_slice(&[1.0, -1.0, -h, 1.0, -1.0, h * th.cos(), -h]);
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.n()).map(|i| (i, i)).collect()
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> EvalResult {
        let h = self.h;
        for k in 0..=self.n_stages {
            let curv = if k < self.n_stages {
                -h * x[Self::th(k)].sin() * l[2 * k + 1]
            } else {
                0.0
            };
            v[Self::th(k)] = 2.0 * h * s + curv;
            v[Self::om(k)] = 2.0 * h * s;
            v[Self::u(k)] = 0.2 * h * s;
        }
        Ok(())
    }
}

/// Dense Bunch–Kaufman against sparse LDLᵀ on small instances (to place `dense_max_dim`).
fn dense_vs_sparse() {
    println!("small KKT systems: dense Bunch-Kaufman vs sparse LDL^T (time per iteration)");
    println!(
        "{:>8} {:>14} {:>14} {:>8}",
        "n + m", "dense [us]", "sparse [us]", "ratio"
    );
    for &stages in &[4usize, 8, 16, 24, 32, 48, 64] {
        let mut per_iter = [0.0; 2];
        for (k, choice) in [
            LinearSolverChoice::DenseBunchKaufman,
            LinearSolverChoice::SparseLdlt,
        ]
        .into_iter()
        .enumerate()
        {
            let opts = Options {
                linear_solver: choice,
                ..Options::default()
            };
            let reps = 20;
            let t = Instant::now();
            let mut iters = 0;
            for _ in 0..reps {
                let mut p = Pendulum::new(stages);
                iters += ocp_nlp::solve(&mut p, &opts).map_or(1, |s| s.stats.iterations.max(1));
            }
            per_iter[k] = t.elapsed().as_secs_f64() / iters as f64;
        }
        let p = Pendulum::new(stages);
        println!(
            "{:>8} {:>14.1} {:>14.1} {:>8.2}",
            p.n() + p.m(),
            1e6 * per_iter[0],
            1e6 * per_iter[1],
            per_iter[0] / per_iter[1]
        );
    }
    println!();
}

fn main() {
    dense_vs_sparse();
    let opts = Options::default();
    println!("pendulum OCP, explicit Euler, interior point with sparse LDL^T (faer)");
    println!(
        "{:>8} {:>8} {:>6} {:>12} {:>12} {:>12} {:>10} {:>12}",
        "n", "m", "iters", "objective", "total [s]", "ms / iter", "linalg %", "ratio/n"
    );
    let mut base = None;
    for &stages in &[33usize, 333, 3333, 33333] {
        // Small sizes are repeated so that every timing covers at least ~0.1 s.
        let reps = (100_000 / (3 * stages)).max(1);
        let (n, m) = (3 * (stages + 1), 2 * stages);
        let t = Instant::now();
        let mut result = None;
        for _ in 0..reps {
            let mut p = Pendulum::new(stages);
            result = Some(ocp_nlp::solve(&mut p, &opts));
        }
        let sol = match result {
            Some(Ok(s)) => s,
            Some(Err(e)) => {
                println!("{n:>8} setup error: {e}");
                continue;
            }
            None => continue,
        };
        let total = t.elapsed().as_secs_f64() / reps as f64;
        let iters = sol.stats.iterations.max(1);
        let per_iter = total / iters as f64;
        let per_n = per_iter / n as f64;
        let b = *base.get_or_insert(per_n);
        println!(
            "{:>8} {:>8} {:>6} {:>12.6e} {:>12.4} {:>12.4} {:>9.1}% {:>12.2}   {:?}",
            n,
            m,
            iters,
            sol.objective,
            total,
            1e3 * per_iter,
            100.0 * sol.stats.time_linalg_s / total,
            per_n / b,
            sol.status
        );
    }
}
