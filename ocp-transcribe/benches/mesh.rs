//! hp mesh refinement on the example problems with known optima: mesh size, NLP iterations,
//! time and the objective's error, best of `REPEATS` runs (a plain harness: `cargo bench -p
//! ocp-transcribe --bench mesh [-- REPEATS]`).

use std::time::Instant;

use ocp_transcribe::{solve, SolverOptions, Transcription};

fn main() {
    let repeats: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(5);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/problems");
    let problems = [
        ("double_integrator.toml", 2.0),
        ("bryson_denham.toml", 4.0),
        ("double_integrator_vlimit.toml", 2.5),
        ("triple_integrator_jerk.toml", 32f64.cbrt()),
        ("brachistochrone.toml", 0.805_563_829_516_398_8),
    ];
    let opts = SolverOptions {
        refine: true,
        adaptive_mesh: true,
        ..SolverOptions::default()
    };
    println!(
        "{:<32} {:>8} {:>9} {:>7} {:>6} {:>10} {:>9} {:>9}",
        "problem",
        "verified",
        "intervals",
        "points",
        "meshes",
        "iterations",
        "rel.error",
        "best [ms]"
    );
    for (file, optimum) in problems {
        let model = match ocp_core::load(&dir.join(file)).map(|p| p.ocp.build()) {
            Ok(Ok(m)) => m,
            other => {
                eprintln!("{file}: {other:?}");
                continue;
            }
        };
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..repeats.max(1) {
            let t = Instant::now();
            match solve(&model, &Transcription::chebyshev_lobatto(20), &opts) {
                Ok(sol) => {
                    best = best.min(t.elapsed().as_secs_f64());
                    last = Some(sol);
                }
                Err(e) => eprintln!("{file}: {e}"),
            }
        }
        if let Some(sol) = last {
            println!(
                "{:<32} {:>8} {:>9} {:>7} {:>6} {:>10} {:>9.1e} {:>9.2}",
                file,
                sol.verification.verified,
                sol.mesh_intervals().len(),
                sol.s.len(),
                sol.mesh_history.len(),
                sol.iterations,
                (sol.objective - optimum).abs() / optimum,
                1e3 * best
            );
        }
    }
}
