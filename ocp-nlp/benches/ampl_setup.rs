//! Read + derivative setup time of the largest .nl fixtures (text and binary).
//!
//! Measures, per fixture: reading the text file, reading the binary file (ratio to text), and
//! the derivative setup `NlModel::to_nlp` (ocp_nlp::SymbolicNlp: objective, gradient,
//! constraints, sparse Jacobian and Lagrangian Hessian derived and compiled once), as a ratio
//! to the text read; then one solve with the interior-point solver. Median of 5 runs.

use std::path::PathBuf;
use std::time::Instant;

use ocp_nlp::ampl::{read_nl_file, ReadOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time<T>(f: impl Fn() -> T) -> f64 {
    median(
        (0..5)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(f());
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/nl");
    let opts = ReadOptions::default();
    for name in ["rosen_chain", "circle_points"] {
        let text = dir.join(format!("{name}.nl"));
        let bin = dir.join(format!("{name}.bin.nl"));
        let m = read_nl_file(&text, &opts).expect("reads");
        let t_text = time(|| read_nl_file(&text, &opts).expect("reads"));
        let t_bin = time(|| read_nl_file(&bin, &opts).expect("reads"));
        let t_setup = time(|| m.to_nlp(1).expect("compiles"));
        let mut nlp = m.to_nlp(1).expect("compiles");
        let t = Instant::now();
        let sol = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default()).expect("solves");
        let t_solve = t.elapsed().as_secs_f64();
        let bytes = std::fs::metadata(&text).map(|md| md.len()).unwrap_or(0);
        println!(
            "{name}: n = {}, m = {}, {} defined variables, {} KiB text",
            m.n(),
            m.m(),
            m.defined.len(),
            bytes / 1024
        );
        println!("  read text     {:8.2} ms", t_text * 1e3);
        println!(
            "  read binary   {:8.2} ms  ({:.2} x text)",
            t_bin * 1e3,
            t_bin / t_text
        );
        println!(
            "  derivatives   {:8.2} ms  ({:.2} x text read)",
            t_setup * 1e3,
            t_setup / t_text
        );
        println!(
            "  ipm solve     {:8.2} ms  ({:?}, {} iterations, f = {:.6e})",
            t_solve * 1e3,
            sol.status,
            sol.stats.iterations,
            sol.objective
        );
    }
}
