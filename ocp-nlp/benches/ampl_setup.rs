//! Read + derivative setup time of the largest .nl fixtures (text and binary).
//!
//! Measures, per fixture: reading the text file, reading the binary file (ratio to text), and
//! compiling the NLP's derivatives (objective gradient, Jacobian and Lagrangian Hessian, as the
//! solver's problem adapter does), as a ratio to the text read. Median of 5 runs.

use std::path::PathBuf;
use std::time::Instant;

use ocp_ad::Function;
use ocp_nlp::ampl::{read_nl_file, NlModel, ReadOptions};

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

fn setup(m: &NlModel) {
    let f = m.objective_to_minimize(1).expect("an objective");
    let fg = Function::new("f", &m.x, &[&f]).expect("f");
    let grad = ocp_ad::gradient(&f, &m.x);
    let _ = Function::new("grad", &m.x, &grad).expect("grad");
    let g = Function::new("g", &m.x, &m.constraints).expect("g");
    let _ = g.jacobian().expect("jacobian");
    // Lagrangian Hessian: sigma f + lambda' g, one weighted-sum Hessian of (f, g).
    let mut outs = vec![f];
    outs.extend(m.constraints.iter().cloned());
    let fg_all = Function::new("fg", &m.x, &outs).expect("fg");
    let _ = fg_all.hessian_of_weighted_sum().expect("hessian");
    std::hint::black_box(fg);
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
        let t_setup = time(|| setup(&m));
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
    }
}
