//! Hock–Schittkowski problem 71 with hand-written derivatives:
//!
//! ```text
//! min  x1 x4 (x1 + x2 + x3) + x3
//! s.t. x1 x2 x3 x4 >= 25,  x1^2 + x2^2 + x3^2 + x4^2 = 40,  1 <= x <= 5
//! ```
//!
//! from x0 = (1, 5, 5, 1); the optimum is f* = 17.0140173 at (1, 4.743, 3.821, 1.379).
//! Run with `cargo run --release -p ocp-nlp --example hs071`.

use ocp_nlp::{EvalResult, NlpProblem, Options};

struct Hs071;

impl NlpProblem for Hs071 {
    fn n(&self) -> usize {
        4
    }
    fn m(&self) -> usize {
        2
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.fill(1.0);
        x_u.fill(5.0);
        g_l.copy_from_slice(&[25.0, 40.0]);
        g_u.copy_from_slice(&[f64::INFINITY, 40.0]);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&[1.0, 5.0, 5.0, 1.0]);
    }
    fn objective(&mut self, x: &[f64]) -> EvalResult<f64> {
        Ok(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    }
    fn gradient(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
        g[1] = x[0] * x[3];
        g[2] = x[0] * x[3] + 1.0;
        g[3] = x[0] * (x[0] + x[1] + x[2]);
        Ok(())
    }
    fn constraints(&mut self, x: &[f64], g: &mut [f64]) -> EvalResult {
        g[0] = x[0] * x[1] * x[2] * x[3];
        g[1] = x.iter().map(|v| v * v).sum();
        Ok(())
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        (0..2).flat_map(|i| (0..4).map(move |j| (i, j))).collect()
    }
    fn jacobian_values(&mut self, x: &[f64], v: &mut [f64]) -> EvalResult {
        v[0] = x[1] * x[2] * x[3];
        v[1] = x[0] * x[2] * x[3];
        v[2] = x[0] * x[1] * x[3];
        v[3] = x[0] * x[1] * x[2];
        for j in 0..4 {
            v[4 + j] = 2.0 * x[j];
        }
        Ok(())
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        (0..4).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
    }
    fn hessian_values(&mut self, x: &[f64], s: f64, l: &[f64], v: &mut [f64]) -> EvalResult {
        // Order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
        v[0] = s * 2.0 * x[3] + 2.0 * l[1];
        v[1] = s * x[3] + l[0] * x[2] * x[3];
        v[2] = 2.0 * l[1];
        v[3] = s * x[3] + l[0] * x[1] * x[3];
        v[4] = l[0] * x[0] * x[3];
        v[5] = 2.0 * l[1];
        v[6] = s * (2.0 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
        v[7] = s * x[0] + l[0] * x[0] * x[2];
        v[8] = s * x[0] + l[0] * x[0] * x[1];
        v[9] = 2.0 * l[1];
        Ok(())
    }
}

fn main() -> Result<(), ocp_nlp::NlpError> {
    let opts = Options {
        print_level: 5,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut Hs071, &opts)?;
    println!("status    {:?}", sol.status);
    println!("objective {:.10}", sol.objective);
    println!("x         {:?}", sol.x);
    println!("lambda    {:?}", sol.lambda);
    println!("z_l       {:?}", sol.z_l);
    println!("z_u       {:?}", sol.z_u);
    println!(
        "{} iterations, {:.3} ms total ({:.3} ms in evaluations, {:.3} ms in linear algebra)",
        sol.stats.iterations,
        1e3 * sol.stats.time_total_s,
        1e3 * sol.stats.time_eval_s,
        1e3 * sol.stats.time_linalg_s
    );
    Ok(())
}
