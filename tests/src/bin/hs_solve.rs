//! Solves one Hock–Schittkowski problem with an iteration log.
//!
//! `cargo run -p tests --bin hs_solve -- 71 [ipm|sqp|bfgs]`

use ocp_nlp::sqp::{SqpHessian, SqpOptions};
use ocp_nlp::{solve, Algorithm, Options};
use tests::hs::problems;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(number) = args.get(1).and_then(|a| a.parse::<u32>().ok()) else {
        eprintln!("usage: hs_solve NUMBER [ipm|sqp|bfgs]");
        return;
    };
    let Some(p) = problems().into_iter().find(|p| p.number == number) else {
        eprintln!("HS {number} is not in the collection");
        return;
    };
    let mut opts = Options {
        print_level: 5,
        ..Options::default()
    };
    match args.get(2).map(String::as_str) {
        Some("sqp") => opts.algorithm = Algorithm::Sqp,
        Some("bfgs") => {
            opts.algorithm = Algorithm::Sqp;
            opts.sqp = SqpOptions {
                hessian: SqpHessian::DampedBfgs,
                ..SqpOptions::default()
            };
        }
        _ => {}
    }
    let result = p
        .nlp()
        .map_err(|e| e.to_string())
        .and_then(|mut nlp| solve(&mut nlp, &opts).map_err(|e| e.to_string()));
    match result {
        Ok(sol) => println!(
            "{}: {:?} after {} iterations, f = {:.10e} (f* = {:.10e})\nx = {:?}",
            p.name(),
            sol.status,
            sol.stats.iterations,
            sol.objective,
            p.f_star,
            sol.x
        ),
        Err(e) => eprintln!("{}: {e}", p.name()),
    }
}
