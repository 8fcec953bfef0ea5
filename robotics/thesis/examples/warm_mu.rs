//! The warm-start barrier parameter (`ocp_nlp::Options::warm_start_mu`) side by side:
//! `MuInit` (Ipopt's rule: the warm-started solve starts at `mu_init`, for refinement rounds
//! the transcription's `refine_mu_init`) against `Complementarity` (the warm point's average
//! complementarity, at most that `mu_init`), on the solves that warm-start:
//!
//! - `thesis itee`: the nominal ITEE problem at N+1 = 15 and the robust one at N+1 = 20, whose
//!   refinement rounds re-solve warm with more check points;
//! - the 6-axis robot's verification (`verify_sixaxis`: a raw solve, intuitive start, then
//!   refinement rounds warm-started from it) at N+1 = 12, mu = 0.3, and at the Table 5.3
//!   cell N+1 = 8, mu = 0 with its iteration budget;
//! - every verification of Table 5.3 (`thesis table53`), from the same raw solve;
//! - prepared re-solves (`PreparedSolve`): a Dubins car solved at speeds 1, 1.25, 1.5, 2 m/s,
//!   each solve warm-started from the previous one.
//!
//! Prints, per rule, each round's iterations and the totals, the objective and the wall time.
//!
//! `cargo run --release -p thesis --example warm_mu`

use std::time::Instant;

use ocp_nlp::WarmStartMu;
use ocp_transcribe::prelude::*;
use robotics::flexible::Payload;
use robotics::itee::{chapter6_reference, robust_settings, IteeSettings};
use robotics::sixaxis::{sixaxis_middle, sixaxis_ocp, Init, SixAxisSettings};
use thesis::ch6::{itee_options, robust_options, solve_itee_with, ROBUST_KNOTS};
use thesis::sixaxis::{
    check_solution, init_by_name, is_solved, meets_tolerance, passes, sixaxis_options,
    DENSE_SAMPLES,
};
use thesis::table53::{CellBudget, TABLE53_KNOTS, TABLE53_MU};

const RULES: [WarmStartMu; 2] = [WarmStartMu::MuInit, WarmStartMu::Complementarity];

fn rounds(sol: &OcpSolution) -> String {
    sol.rounds
        .iter()
        .map(|r| format!("{}", r.iterations))
        .collect::<Vec<_>>()
        .join("+")
}

fn line(case: &str, rule: WarmStartMu, sol: &OcpSolution, wall: f64) {
    println!(
        "{case:<22} {:<16} {:?}: J {:.8e}, rounds {} = {} iterations, NLP solve {:.3} s, wall {:.3} s",
        format!("{rule:?}"),
        sol.status,
        sol.objective,
        rounds(sol),
        sol.iterations,
        sol.timings.solve_s,
        wall
    );
}

fn itee(rule: WarmStartMu) -> Result<(), Box<dyn std::error::Error>> {
    let (_, sc, reference) = chapter6_reference(0.01)?;
    let tf = sc.duration();
    let mut opts = itee_options();
    opts.nlp.warm_start_mu = rule;
    let t = Instant::now();
    let s = IteeSettings::nominal(Payload::default(), tf);
    let sol = solve_itee_with(&s, &reference, 15, &opts)?;
    line("itee N+1=15", rule, &sol, t.elapsed().as_secs_f64());
    let mut opts = robust_options();
    opts.nlp.warm_start_mu = rule;
    let t = Instant::now();
    let sol = solve_itee_with(&robust_settings(tf), &reference, ROBUST_KNOTS, &opts)?;
    let case = format!("robust itee N+1={ROBUST_KNOTS}");
    line(&case, rule, &sol, t.elapsed().as_secs_f64());
    Ok(())
}

/// `verify_sixaxis` with the rule: a raw solve at `knots`, then at most `max_rounds`
/// refinement rounds of at most `round_iter` iterations, warm-started from it.
fn sixaxis(
    rule: WarmStartMu,
    knots: usize,
    mu: f64,
    budget: Option<(usize, usize)>,
) -> Result<(), Box<dyn std::error::Error>> {
    let s = SixAxisSettings {
        mu,
        init: Init::Intuitive(sixaxis_middle()),
        ..Default::default()
    };
    let tr = Transcription::chebyshev_lobatto(knots);
    let t = Instant::now();
    let w = sixaxis_ocp(&s)?;
    let raw = w.ocp.solve(&tr, &sixaxis_options(false))?;
    let mut opts = sixaxis_options(true);
    opts.nlp.warm_start_mu = rule;
    if let Some((rounds, iter)) = budget {
        opts.max_rounds = rounds;
        opts.nlp.max_iter = iter;
    }
    let model = sixaxis_ocp(&s)?.ocp.build()?;
    let t_warm = Instant::now();
    let sol = ocp_transcribe::solve_warm(&model, &tr, &opts, &raw)?;
    let warm_wall = t_warm.elapsed().as_secs_f64();
    println!(
        "sixaxis N+1={knots} mu={mu} {:<16} raw {:?} t_f {:.6} s, {} iterations; verified t_f {:.6} s, dense violation {:.2e}:",
        format!("{rule:?}"),
        raw.status,
        raw.tf,
        raw.iterations,
        sol.tf,
        sol.verification.max_violation_dense,
    );
    line("  warm rounds", rule, &sol, warm_wall);
    println!("  (raw + warm wall {:.3} s)", t.elapsed().as_secs_f64());
    Ok(())
}

fn dubins(rule: WarmStartMu) -> Result<(), Box<dyn std::error::Error>> {
    let mut ocp = Ocp::new("dubins_car");
    let [x, y, heading] = ocp.states(["x", "y", "heading"]);
    let kappa = ocp.control("kappa");
    let speed = ocp.fixed_parameter("speed", 1.0);
    let tf = ocp.free_final_time(0.1..=30.0, 8.0);
    ocp.ode(&x, &speed * &heading.cos());
    ocp.ode(&y, &speed * &heading.sin());
    ocp.ode(&heading, &speed * &kappa);
    ocp.bounds(&kappa, -1..=1);
    ocp.initial([(&x, -3.0), (&y, 0.0), (&heading, 0.0)]);
    ocp.final_([(&x, 3.0), (&y, 0.0), (&heading, 0.0)]);
    ocp.path(&(x.square() + y.square()), 1.0..);
    ocp.guess(&y, Guess::Via(vec![(0.0, 0.0), (0.5, 1.5), (1.0, 0.0)]));
    ocp.minimize(tf);
    let mut options = SolverOptions {
        refine: true,
        ..SolverOptions::default()
    };
    options.nlp.warm_start_mu = rule;
    let mut car = ocp.prepare(&Transcription::chebyshev_lobatto(30), &options)?;
    for v in [1.0, 1.25, 1.5, 2.0] {
        car.set_parameter("speed", v)?;
        let t = Instant::now();
        let sol = car.solve()?;
        line(
            &format!("dubins speed {v}"),
            rule,
            &sol,
            t.elapsed().as_secs_f64(),
        );
    }
    Ok(())
}

/// One verification of a Table 5.3 cell.
struct Cell {
    /// Solved and passing the dense check.
    pass: bool,
    iterations: usize,
    tf: f64,
    status: String,
    wall_s: f64,
}

/// Verifies a Table 5.3 cell warm from `raw` with `opts`.
fn verify_cell(
    s: &SixAxisSettings,
    model: &ocp_core::Model,
    tr: &Transcription,
    opts: &SolverOptions,
    raw: &OcpSolution,
) -> Result<Cell, Box<dyn std::error::Error>> {
    let t = Instant::now();
    let sol = ocp_transcribe::solve_warm(model, tr, opts, raw)?;
    let wall_s = t.elapsed().as_secs_f64();
    let pass = is_solved(&sol.status) && passes(&check_solution(s, &sol, DENSE_SAMPLES)?);
    Ok(Cell {
        pass,
        iterations: sol.iterations,
        tf: sol.tf,
        status: format!("{:?}", sol.status),
        wall_s,
    })
}

/// The verifications of Table 5.3 (`thesis table53`: every knot count, mu and start whose raw
/// solve does not already meet the tolerance), each with both rules from the same raw solve.
fn table53_grid() -> Result<(), Box<dyn std::error::Error>> {
    let budget = CellBudget::default();
    // Per rule: cells verified (passing the dense check), iterations, wall s.
    let mut totals = [(0usize, 0usize, 0.0f64); 2];
    let mut cells = 0;
    for knots in TABLE53_KNOTS {
        for mu in TABLE53_MU {
            for init in ["naive", "intuitive"] {
                let s = SixAxisSettings {
                    mu,
                    init: init_by_name(init)?,
                    ..Default::default()
                };
                let tr = Transcription::chebyshev_lobatto(knots);
                let raw = sixaxis_ocp(&s)?.ocp.solve(&tr, &sixaxis_options(false))?;
                let model = sixaxis_ocp(&s)?.ocp.build()?;
                let d = sixaxis_options(true);
                if is_solved(&raw.status) && meets_tolerance(&model, &raw.verification, &d) {
                    continue;
                }
                cells += 1;
                let (rounds, iter) = if mu == 0.0 {
                    (budget.mu0_rounds, budget.mu0_round_iter)
                } else {
                    (d.max_rounds, d.nlp.max_iter)
                };
                let mut text = format!("table53 N+1={knots:<2} mu={mu:<4} {init:<9}");
                for (k, rule) in RULES.into_iter().enumerate() {
                    let mut opts = d.clone();
                    opts.max_rounds = rounds;
                    opts.nlp.max_iter = iter;
                    opts.nlp.warm_start_mu = rule;
                    match verify_cell(&s, &model, &tr, &opts, &raw) {
                        Ok(c) => {
                            totals[k].0 += c.pass as usize;
                            totals[k].1 += c.iterations;
                            totals[k].2 += c.wall_s;
                            let verdict = if c.pass { "pass" } else { "FAIL" };
                            text += &format!(
                                " | {rule:?}: {verdict} {} {} it t_f {:.5} {:.3} s",
                                c.status, c.iterations, c.tf, c.wall_s
                            );
                        }
                        Err(e) => text += &format!(" | {rule:?}: error {e}"),
                    }
                }
                println!("{text}");
            }
        }
    }
    for (k, rule) in RULES.into_iter().enumerate() {
        let (pass, it, wall) = totals[k];
        println!(
            "table53 verifications {rule:?}: {pass} of {cells} pass the dense check, {it} iterations, {wall:.2} s"
        );
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for rule in RULES {
        itee(rule)?;
    }
    for rule in RULES {
        sixaxis(rule, 12, 0.3, None)?;
    }
    // A Table 5.3 mu = 0 cell: its verification budget (thesis::table53::CellBudget).
    let b = CellBudget::default();
    for rule in RULES {
        sixaxis(rule, 8, 0.0, Some((b.mu0_rounds, b.mu0_round_iter)))?;
    }
    for rule in RULES {
        dubins(rule)?;
    }
    table53_grid()
}
