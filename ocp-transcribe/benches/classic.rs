//! Build / derivative / solve times and iterations of the classic problems at
//! N + 1 in {8, 12, 20, 35, 100} (pseudospectral) and the same knot counts for the local
//! methods. Prints one line per run and the solve time relative to the N + 1 = 8 baseline of
//! the same problem and method.
//!
//! `cargo bench -p ocp-transcribe --bench classic` (add `-- quick` for N + 1 <= 20 only).
//! `python3 scripts/casadi_cgl.py` runs the same CGL transcription in CasADi + Ipopt for
//! comparison (not in CI).

#[path = "../tests/common/mod.rs"]
mod common;

use ocp_transcribe::{solve, Method, SolverOptions, Transcription};

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let problems = [
        "double_integrator.toml",
        "bryson_denham.toml",
        "brachistochrone.toml",
        "triple_integrator_jerk.toml",
        "double_integrator_der.toml",
        "double_integrator_vlimit.toml",
    ];
    let knots: &[usize] = if quick {
        &[8, 12, 20]
    } else {
        &[8, 12, 20, 35, 100]
    };
    println!(
        "{:<28} {:<18} {:>4} {:>6} {:>6} {:>9} {:>9} {:>9} {:>9} {:>5} {:>14} {:>7}",
        "problem",
        "method",
        "N+1",
        "n",
        "m",
        "build_ms",
        "deriv_ms",
        "solve_ms",
        "total_ms",
        "iter",
        "objective",
        "x base"
    );
    for file in problems {
        let model = common::problem(file);
        for method in [
            Method::ChebyshevLobatto,
            Method::Trapezoidal,
            Method::HermiteSimpson,
        ] {
            let mut base = None;
            for &k in knots {
                let tr = Transcription { method, knots: k };
                let opts = SolverOptions::default();
                // Best of three (the first run warms caches).
                let mut best: Option<ocp_transcribe::OcpSolution> = None;
                for _ in 0..3 {
                    let sol = solve(&model, &tr, &opts).unwrap();
                    if best
                        .as_ref()
                        .is_none_or(|b| sol.timings.total_s < b.timings.total_s)
                    {
                        best = Some(sol);
                    }
                }
                let s = best.unwrap();
                let t = s.timings;
                let b = *base.get_or_insert(t.solve_s);
                println!(
                    "{:<28} {:<18} {:>4} {:>6} {:>6} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>5} {:>14.8} {:>7.1}{}",
                    model.name,
                    method.name(),
                    k,
                    s.nlp.n,
                    s.nlp.m,
                    1e3 * t.build_s,
                    1e3 * t.derivatives_s,
                    1e3 * t.solve_s,
                    1e3 * t.total_s,
                    s.iterations,
                    s.objective,
                    t.solve_s / b,
                    if s.status.is_success() { "" } else { "  (not solved)" }
                );
            }
        }
    }
}
