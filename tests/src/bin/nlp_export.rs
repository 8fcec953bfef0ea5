//! Writes the first-round (raw) NLP of a thesis robot problem exactly as ocp-nlp sees it, as
//! an expression DAG in JSON ([`ocp_transcribe::NlpDag`]), for `scripts/ipopt_nlp.py` (CasADi +
//! Ipopt on the same NLP); or solves that NLP with ocp-nlp and prints the result as JSON.
//!
//! ```text
//! cargo run --release -p tests --bin nlp_export -- wafer1 --out /tmp/wafer1.json
//! cargo run --release -p tests --bin nlp_export -- wafer1 --solve 5
//! ```
//! Problems: `wafer1`, `wafer2` (N + 1 = 20, `wafer_options(false)`), `sixaxis` (N + 1 = 12,
//! μ = 0.3, intuitive start, `sixaxis_options(false)`), `itee` (nominal, N + 1 = 15, the first
//! round of `itee_options()`: no check points, NLP tol 1e-4, objective scaling 1000), or a
//! problem file `FILE.toml` (the default `SolverOptions`). `--method M` (`chebyshev-lobatto`,
//! `trapezoidal`, `hermite-simpson`) and `--knots K` override the transcription.
//!
//! `--solve R`: R solves (each from a new transcription of the same model), the best by
//! solve time printed: iterations, status, objective, the times of the transcription (knot
//! functions, derivatives, patterns) and of the solve, and the optimum `x`. `--print-level L`
//! prints ocp-nlp's iteration log (level 5: Ipopt's columns) to stderr; `--tol T` replaces
//! the NLP tolerance (and raises the acceptable one to at least `T`), in both modes.
//!
//! `--refined`: instead of the first round, the NLP of the final round of the verified solve
//! (the problem's options with `refine = true`: its knots and check points, found by running
//! that solve once first, untimed), at the full NLP tolerance and from the model's guesses
//! (a cold start: our pipeline warm-starts that round from the previous one).

use std::time::Instant;

use ocp_core::{Model, Ocp};
use ocp_transcribe::{
    cold_round, first_round, symbolic_nlp_for, CheckPoint, Method, Solve, SolverOptions,
    Transcription,
};
use robotics::flexible::{simulate, Payload, SimSettings};
use robotics::itee::chapter6_reference;
use robotics::itee::{itee_ocp, IteeSettings};
use robotics::models::m16ib20;
use robotics::sixaxis::{sixaxis_middle, sixaxis_ocp, Init, SixAxisSettings};
use robotics::wafer::{wafer_case, wafer_ocp};
use serde_json::json;
use thesis::ch6::itee_options;
use thesis::sixaxis::sixaxis_options;
use thesis::wafer::wafer_options;

/// The problem's OCP, knots and solver options (`refine` selects the verified solve's).
fn problem(name: &str, refine: bool) -> Result<(Ocp, usize, SolverOptions), String> {
    let e = |e: robotics::RoboticsError| e.to_string();
    match name {
        "wafer1" | "wafer2" => {
            let case = if name == "wafer1" { 1 } else { 2 };
            let (q0, qf) = wafer_case(case).map_err(e)?;
            Ok((
                wafer_ocp(q0, qf, 0.0).map_err(e)?.ocp,
                20,
                wafer_options(refine),
            ))
        }
        "sixaxis" => {
            let s = SixAxisSettings {
                mu: 0.3,
                init: Init::Intuitive(sixaxis_middle()),
                ..Default::default()
            };
            Ok((sixaxis_ocp(&s).map_err(e)?.ocp, 12, sixaxis_options(refine)))
        }
        "itee" => {
            // As `solve_itee`: the flexible model simulated along the S-curve reference.
            let (_, sc, reference) = chapter6_reference(0.01).map_err(e)?;
            let s = IteeSettings::nominal(Payload::default(), sc.duration());
            let chain = m16ib20().map_err(e)?;
            let sims = s
                .payloads
                .iter()
                .map(|p| {
                    simulate(
                        &chain,
                        p,
                        |t| reference.at(t),
                        s.tf,
                        &SimSettings::default(),
                    )
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(e)?;
            Ok((
                itee_ocp(&s, &reference, &sims).map_err(e)?.ocp,
                15,
                SolverOptions {
                    refine,
                    ..itee_options()
                },
            ))
        }
        file if file.ends_with(".toml") => {
            let p = ocp_core::load(std::path::Path::new(file)).map_err(|e| e.to_string())?;
            Ok((
                p.ocp,
                20,
                SolverOptions {
                    refine,
                    ..Default::default()
                },
            ))
        }
        _ => Err(format!(
            "unknown problem {name:?} (wafer1, wafer2, sixaxis, itee, or a problem file FILE.toml)"
        )),
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args
        .first()
        .ok_or("usage: nlp_export PROBLEM [--out FILE | --solve R]")?;
    let flag = |f: &str| {
        args.iter()
            .position(|a| a == f)
            .and_then(|i| args.get(i + 1))
    };
    let refined = args.iter().any(|a| a == "--refined");
    let (ocp, mut knots, mut opts) = problem(name, refined)?;
    let method = match flag("--method") {
        Some(m) => Method::from_name(m).ok_or_else(|| format!("unknown --method {m:?}"))?,
        None => Method::ChebyshevLobatto,
    };
    if let Some(k) = flag("--knots") {
        knots = k.parse().map_err(|_| format!("bad --knots {k:?}"))?;
    }
    // The final round's knots and check points, from one verified solve.
    let mut final_cps: Option<Vec<CheckPoint>> = None;
    if refined {
        let sol = ocp
            .solve(&Transcription { method, knots }, &opts)
            .map_err(|e| e.to_string())?;
        if let Some(r) = sol.rounds.last() {
            knots = r.knots;
        }
        eprintln!(
            "{name}: verified solve {:?}, {} rounds, final round {} knots, {} check points",
            sol.status,
            sol.rounds.len(),
            knots,
            sol.check_points.len()
        );
        final_cps = Some(sol.check_points);
    }
    let round = |model: &Model, tr: &Transcription, opts: &SolverOptions| match &final_cps {
        Some(cps) => cold_round(model, tr, opts, cps),
        None => first_round(model, tr, opts),
    };
    if let Some(t) = flag("--tol") {
        let tol: f64 = t.parse().map_err(|_| format!("bad --tol {t:?}"))?;
        // No `round_tol` for the first round: this tolerance.
        opts.round_tol = 0.0;
        opts.nlp.set_tol(tol);
    }
    if let Some(l) = flag("--print-level") {
        opts.nlp.print_level = l.parse().map_err(|_| format!("bad --print-level {l:?}"))?;
    }
    let tr = Transcription { method, knots };
    let t = Instant::now();
    let model: Model = ocp.build().map_err(|e| e.to_string())?;
    let model_s = t.elapsed().as_secs_f64();

    if let Some(reps) = flag("--solve") {
        let reps: usize = reps.parse().map_err(|_| format!("bad --solve {reps:?}"))?;
        let mut best: Option<serde_json::Value> = None;
        let mut best_s = f64::INFINITY;
        for _ in 0..reps.max(1) {
            let t = Instant::now();
            let (mut nlp, nlp_opts) = round(&model, &tr, &opts).map_err(|e| e.to_string())?;
            let setup_s = t.elapsed().as_secs_f64();
            let t = Instant::now();
            let sol = ocp_nlp::solve(&mut nlp, &nlp_opts).map_err(|e| e.to_string())?;
            let solve_s = t.elapsed().as_secs_f64();
            if solve_s < best_s {
                best_s = solve_s;
                best = Some(json!({
                    "problem": name,
                    "check_points": nlp.check_points.len(),
                    "n": nlp.layout.n(),
                    "m": nlp.rows.len(),
                    "iterations": sol.stats.iterations,
                    "status": format!("{:?}", sol.status),
                    "objective": sol.objective,
                    "model_s": model_s,
                    "setup_s": setup_s,
                    "build_s": nlp.times.build_s,
                    "derivatives_s": nlp.times.derivatives_s,
                    "solve_s": solve_s,
                    "eval_s": sol.stats.time_eval_s,
                    "linalg_s": sol.stats.time_linalg_s,
                    "tol": nlp_opts.tol,
                    "obj_scaling_factor": nlp_opts.obj_scaling_factor,
                    "x": sol.x,
                }));
            }
        }
        println!("{}", best.unwrap_or_default());
        return Ok(());
    }

    let t = Instant::now();
    let (nlp, nlp_opts) = round(&model, &tr, &opts).map_err(|e| e.to_string())?;
    let dag = symbolic_nlp_for(&nlp, &nlp_opts, name).map_err(|e| e.to_string())?;
    let text = serde_json::to_string(&dag).map_err(|e| e.to_string())?;
    eprintln!(
        "{name}: n {}, m {}, {} nodes, exported in {:.1} ms",
        dag.n,
        dag.m,
        dag.nodes.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    match flag("--out") {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("{path}: {e}")),
        None => {
            println!("{text}");
            Ok(())
        }
    }
}

fn main() {
    if let Err(e) = run() {
        eprintln!("nlp_export: {e}");
        std::process::exit(1);
    }
}
