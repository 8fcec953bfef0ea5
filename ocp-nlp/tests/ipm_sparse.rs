//! The sparse LDLᵀ path (no pivoting) on a KKT matrix with structurally zero Hessian rows:
//! minimum-energy double integrator, explicit Euler,
//!
//! ```text
//! min h sum u_k^2   s.t.  x_{k+1} = x_k + h v_k,  v_{k+1} = v_k + h u_k,
//!                         x_0 = v_0 = 0,  x_N = 1,  v_N = 0,   h = 1 / N,
//! ```
//!
//! whose states have no curvature and no bounds (zero diagonal in the KKT matrix). The
//! continuous optimum is u(t) = 6 - 12 t with cost 12.
#![allow(clippy::needless_range_loop)]

use ocp_nlp::{EvalResult, LinearSolverChoice, NlpProblem, Options, Status};

struct DoubleIntegrator {
    n_stages: usize,
}

impl NlpProblem for DoubleIntegrator {
    fn n(&self) -> usize {
        3 * (self.n_stages + 1)
    }
    fn m(&self) -> usize {
        2 * self.n_stages
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(f64::NEG_INFINITY);
        x_u.fill(f64::INFINITY);
        let last = 3 * self.n_stages;
        for (j, v) in [
            (0, 0.0),
            (1, 0.0),
            (last, 1.0),
            (last + 1, 0.0),
            (last + 2, 0.0),
        ] {
            x_l[j] = v;
            x_u[j] = v;
        }
        g_l.fill(0.0);
        g_u.fill(0.0);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.fill(0.0);
    }
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
        let h = 1.0 / self.n_stages as f64;
        Ok(h * (0..self.n_stages)
            .map(|k| x[3 * k + 2].powi(2))
            .sum::<f64>())
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        let h = 1.0 / self.n_stages as f64;
        g.fill(0.0);
        for k in 0..self.n_stages {
            g[3 * k + 2] = 2.0 * h * x[3 * k + 2];
        }
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        let h = 1.0 / self.n_stages as f64;
        for k in 0..self.n_stages {
            g[2 * k] = x[3 * k + 3] - x[3 * k] - h * x[3 * k + 1];
            g[2 * k + 1] = x[3 * k + 4] - x[3 * k + 1] - h * x[3 * k + 2];
        }
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = Vec::new();
        for k in 0..self.n_stages {
            s.extend([(2 * k, 3 * k + 3), (2 * k, 3 * k), (2 * k, 3 * k + 1)]);
            s.extend([
                (2 * k + 1, 3 * k + 4),
                (2 * k + 1, 3 * k + 1),
                (2 * k + 1, 3 * k + 2),
            ]);
        }
        s
    }
    fn jacobian_values(&mut self, _: &[f64], v: &mut [f64]) -> EvalResult {
        let h = 1.0 / self.n_stages as f64;
        for k in 0..self.n_stages {
            v[6 * k..6 * k + 6].copy_from_slice(&[1.0, -1.0, -h, 1.0, -1.0, -h]);
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..self.n_stages).map(|k| (3 * k + 2, 3 * k + 2)).collect()
    }
    fn hessian_values(&mut self, _: &[f64], s: f64, _: &[f64], v: &mut [f64]) -> EvalResult {
        v.fill(2.0 * s / self.n_stages as f64);
        Ok(())
    }
}

#[test]
fn zero_curvature_states_with_sparse_and_dense_factorisations() {
    for n_stages in [10usize, 200, 2000] {
        let mut costs = Vec::new();
        for choice in [
            LinearSolverChoice::SparseLdlt,
            LinearSolverChoice::SparseLblt,
            LinearSolverChoice::DenseBunchKaufman,
        ] {
            if choice == LinearSolverChoice::DenseBunchKaufman && n_stages > 200 {
                continue;
            }
            let opts = Options {
                linear_solver: choice,
                ..Options::default()
            };
            let sol = ocp_nlp::solve(&mut DoubleIntegrator { n_stages }, &opts).unwrap();
            assert_eq!(sol.status, Status::Solved, "{choice:?} N = {n_stages}");
            // A convex QP: one Newton step and a few barrier-free iterations.
            assert!(
                sol.stats.iterations <= 3,
                "{} iterations",
                sol.stats.iterations
            );
            costs.push(sol.objective);
        }
        // Euler's discrete optimum converges to the continuous cost 12 at first order.
        assert!(
            (costs[0] - 12.0).abs() < 100.0 / n_stages as f64,
            "N = {n_stages}: {}",
            costs[0]
        );
        for c in &costs[1..] {
            assert!((costs[0] - c).abs() < 1e-9 * c);
        }
    }
}

/// `solve_reusing`: a KKT analysis carried from one solve to the next changes nothing in the
/// result, whether it fits (the same NLP again, at another tolerance) or not (another size);
/// a warm start from the solution takes the cached path too.
#[test]
fn a_reused_kkt_analysis_gives_the_iterates_of_a_fresh_one() {
    let opts = Options {
        linear_solver: LinearSolverChoice::SparseLdlt,
        ..Options::default()
    };
    let mut tight = opts.clone();
    tight.set_tol(1e-10);
    let fresh =
        |n_stages, o: &Options| ocp_nlp::solve(&mut DoubleIntegrator { n_stages }, o).unwrap();
    let mut cache = ocp_nlp::KktCache::default();
    for (n_stages, o) in [(200, &opts), (200, &tight), (100, &opts), (200, &opts)] {
        let p = &mut DoubleIntegrator { n_stages };
        let cached = ocp_nlp::solve_reusing(p, o, None, &mut cache).unwrap();
        let alone = fresh(n_stages, o);
        assert_eq!(cached.status, Status::Solved);
        assert_eq!(
            cached.stats.iterations, alone.stats.iterations,
            "N = {n_stages}"
        );
        assert_eq!(cached.x, alone.x, "N = {n_stages}");
        assert_eq!(cached.lambda, alone.lambda, "N = {n_stages}");
    }
    let first = fresh(200, &opts);
    let warm = ocp_nlp::WarmStart {
        x: first.x.clone(),
        lambda: first.lambda.clone(),
        z_l: first.z_l.clone(),
        z_u: first.z_u.clone(),
    };
    let p = &mut DoubleIntegrator { n_stages: 200 };
    let cached = ocp_nlp::solve_reusing(p, &tight, Some(&warm), &mut cache).unwrap();
    let alone = ocp_nlp::solve_warm(&mut DoubleIntegrator { n_stages: 200 }, &tight, &warm);
    assert_eq!(cached.x, alone.unwrap().x);
}
