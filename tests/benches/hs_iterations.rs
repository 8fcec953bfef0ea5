//! Iterations on the Hock–Schittkowski set: our interior point and SQP side by side with
//! Ipopt's counts (CasADi's bundled Ipopt, `tests/data/ipopt_hs.json`, produced by
//! `scripts/ipopt_hs.py` on the same models). Prints per problem the iterations and the time
//! per iteration, and the ratio of the totals (target: IPM within 1.2x of Ipopt).
//!
//! `cargo bench -p tests --bench hs_iterations`

use std::time::Instant;

use ocp_nlp::sqp::{SqpHessian, SqpOptions};
use ocp_nlp::{solve, Algorithm, Options, Solution};
use serde_json::Value;
use tests::hs::problems;

fn run(p: &tests::hs::HsProblem, opts: &Options) -> (Solution, f64) {
    // Repeat short solves so the time per iteration is not timer noise.
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..3 {
        let mut nlp = match p.nlp() {
            Ok(nlp) => nlp,
            Err(e) => panic!("{}: {e}", p.name()),
        };
        let t = Instant::now();
        let sol = match solve(&mut nlp, opts) {
            Ok(s) => s,
            Err(e) => panic!("{}: {e}", p.name()),
        };
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(sol);
    }
    let sol = last.expect("three solves ran");
    let per_iter = best / sol.stats.iterations.max(1) as f64;
    (sol, per_iter)
}

fn ok(sol: &Solution, f_star: f64) -> &'static str {
    let err = (sol.objective - f_star).abs() / f_star.abs().max(1.0);
    if sol.status.is_success() && err <= 1e-6 {
        ""
    } else if sol.status.is_success() {
        "*"
    } else {
        "!"
    }
}

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/ipopt_hs.json");
    let ipopt: Value = std::fs::read_to_string(path)
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or(Value::Null);
    let ipm = Options::default();
    let sqp = Options {
        algorithm: Algorithm::Sqp,
        ..Options::default()
    };
    let bfgs = Options {
        algorithm: Algorithm::Sqp,
        sqp: SqpOptions {
            hessian: SqpHessian::DampedBfgs,
            ..SqpOptions::default()
        },
        ..Options::default()
    };
    println!(
        "{:8} {:>7} {:>10} | {:>7} {:>10} | {:>7} {:>10} | {:>7} {:>10}",
        "problem", "ipopt", "us/it", "ipm", "us/it", "sqp", "us/it", "bfgs", "us/it"
    );
    let mut totals = [0usize; 4];
    let mut times = [0f64; 4];
    let mut count = 0usize;
    for p in problems() {
        let reference = &ipopt["problems"][p.name()];
        let ipopt_it = reference["iterations"].as_u64().unwrap_or(0) as usize;
        let ipopt_t = reference["time_per_iteration_s"]
            .as_f64()
            .unwrap_or(f64::NAN);
        let (s_ipm, t_ipm) = run(&p, &ipm);
        let (s_sqp, t_sqp) = run(&p, &sqp);
        let (s_bfgs, t_bfgs) = run(&p, &bfgs);
        println!(
            "{:8} {:>7} {:>10.1} | {:>6}{:1} {:>10.1} | {:>6}{:1} {:>10.1} | {:>6}{:1} {:>10.1}",
            p.name(),
            ipopt_it,
            ipopt_t * 1e6,
            s_ipm.stats.iterations,
            ok(&s_ipm, p.f_star),
            t_ipm * 1e6,
            s_sqp.stats.iterations,
            ok(&s_sqp, p.f_star),
            t_sqp * 1e6,
            s_bfgs.stats.iterations,
            ok(&s_bfgs, p.f_star),
            t_bfgs * 1e6,
        );
        let its = [
            ipopt_it,
            s_ipm.stats.iterations,
            s_sqp.stats.iterations,
            s_bfgs.stats.iterations,
        ];
        let ts = [ipopt_t, t_ipm, t_sqp, t_bfgs];
        for k in 0..4 {
            totals[k] += its[k];
            times[k] += ts[k] * its[k] as f64;
        }
        count += 1;
    }
    println!("(* converged elsewhere than f*, ! did not converge)");
    println!(
        "totals over {count} problems: ipopt {} | ipm {} | sqp {} | sqp-bfgs {}",
        totals[0], totals[1], totals[2], totals[3]
    );
    if totals[0] > 0 {
        let r = |k: usize| totals[k] as f64 / totals[0] as f64;
        println!(
            "iterations / Ipopt's: ipm {:.2}x (target <= 1.2x), sqp {:.2}x, sqp-bfgs {:.2}x",
            r(1),
            r(2),
            r(3)
        );
        let per = |k: usize| times[k] / totals[k].max(1) as f64 * 1e6;
        println!(
            "mean time per iteration: ipopt {:.1} us | ipm {:.1} us ({:.2}x) | sqp {:.1} us ({:.2}x)",
            per(0),
            per(1),
            per(1) / per(0),
            per(2),
            per(2) / per(0)
        );
    } else {
        println!("no Ipopt reference: run scripts/ipopt_hs.py");
    }
}
