//! `thesis table53`: the study of Table 5.3, the 6-axis problem (5.37)-(5.43) over a grid of
//! knot counts, jerk weights μ and initialisations, each cell solved raw (the thesis's knot
//! setting) and verified (check points and refinement), in parallel with rayon.
//!
//! Models hold `Expr` graphs that are not `Send`, so every cell builds its own model on the
//! worker thread that solves it; only plain numbers cross threads.

use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use robotics::sixaxis::SixAxisSettings;
use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::files::write_json;
use crate::sixaxis::{
    init_by_name, is_solved, passes, sixaxis_options, solve_sixaxis, verify_sixaxis,
};

/// Knot counts N + 1 of Table 5.3.
pub const TABLE53_KNOTS: [usize; 9] = [8, 10, 11, 12, 14, 15, 16, 18, 19];
/// Jerk weights μ of Table 5.3.
pub const TABLE53_MU: [f64; 3] = [0.0, 0.3, 10.0];

/// One cell of Table 5.3.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Table53Cell {
    /// N + 1.
    pub knots: usize,
    /// Jerk weight.
    pub mu: f64,
    /// `naive` or `intuitive`.
    pub init: String,
    /// Raw solve (the thesis's setting): status.
    pub status: String,
    /// Raw: computation time (s), model build included.
    pub time_s: f64,
    /// Raw: final time (s).
    pub tf: f64,
    /// Raw: NLP iterations.
    pub iterations: usize,
    /// Raw: passes the dense check (2 % of every limit, 1 mm into a sphere).
    pub raw_passes_dense: bool,
    /// Raw: smallest dense clearance (m).
    pub raw_min_clearance_m: f64,
    /// Verified solve: status.
    pub verified_status: String,
    /// Verified: final time (s).
    pub verified_tf: f64,
    /// Verified: NLP iterations after the raw solve.
    pub verified_iterations: usize,
    /// Verified: computation time (s), the raw solve it starts from included.
    pub verified_time_s: f64,
    /// Verified: check points added.
    pub verified_check_points: usize,
    /// Verified: passes the dense check.
    pub verified_passes_dense: bool,
    /// An error message if a solve returned one.
    pub error: Option<String>,
}

/// Limits of a cell's verification. μ = 0 has no jerk penalty, so wherever no limit is active
/// the jerk is free and the raw interpolant swings between the knots (to several times a limit
/// at N + 1 = 14): each round's check points fix a peak and the next one appears, and every
/// check point on a torque row couples all knots densely in the KKT matrix. Those cells get a
/// budget in iterations (reproducible, unlike seconds on a shared machine); the others the
/// solver's default rounds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CellBudget {
    /// Most refinement rounds for μ = 0.
    pub mu0_rounds: usize,
    /// Most NLP iterations per refinement round for μ = 0.
    pub mu0_round_iter: usize,
}

impl Default for CellBudget {
    fn default() -> Self {
        CellBudget {
            mu0_rounds: 2,
            mu0_round_iter: 30,
        }
    }
}

/// Solves one cell (raw, then verified from it).
pub fn table53_cell(knots: usize, mu: f64, init: &str, budget: &CellBudget) -> Table53Cell {
    let mut cell = Table53Cell {
        knots,
        mu,
        init: init.to_string(),
        status: "Error".into(),
        time_s: f64::NAN,
        tf: f64::NAN,
        iterations: 0,
        raw_passes_dense: false,
        raw_min_clearance_m: f64::NAN,
        verified_status: "Error".into(),
        verified_tf: f64::NAN,
        verified_iterations: 0,
        verified_time_s: f64::NAN,
        verified_check_points: 0,
        verified_passes_dense: false,
        error: None,
    };
    let s = match init_by_name(init) {
        Ok(i) => SixAxisSettings {
            mu,
            init: i,
            ..Default::default()
        },
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let raw = match solve_sixaxis(&s, knots, false) {
        Ok(r) => {
            cell.status = format!("{:?}", r.sol.status);
            cell.time_s = r.time_s;
            cell.tf = r.sol.tf;
            cell.iterations = r.sol.iterations;
            cell.raw_passes_dense = is_solved(&r.sol.status) && passes(&r.check);
            cell.raw_min_clearance_m = r.check.min_clearance_m;
            r
        }
        Err(e) => {
            cell.error = Some(e.to_string());
            return cell;
        }
    };
    let (rounds, round_iter) = if mu == 0.0 {
        (budget.mu0_rounds, budget.mu0_round_iter)
    } else {
        let d = sixaxis_options(true);
        (d.max_rounds, d.nlp.max_iter)
    };
    match verify_sixaxis(&s, knots, &raw, rounds, round_iter) {
        Ok(v) => {
            let extra = v.as_ref().map_or(0, |r| r.sol.iterations);
            let r = v.as_ref().unwrap_or(&raw);
            cell.verified_status = format!("{:?}", r.sol.status);
            cell.verified_iterations = extra;
            cell.verified_tf = r.sol.tf;
            cell.verified_time_s = r.time_s;
            cell.verified_check_points = r.sol.check_points.len();
            cell.verified_passes_dense = is_solved(&r.sol.status) && passes(&r.check);
        }
        Err(e) => cell.error = Some(e.to_string()),
    }
    cell
}

/// The whole grid, in parallel; `progress` is called once per finished cell (from the worker
/// threads). Cells come back in table order (knots, then μ, then naive before intuitive).
pub fn table53(
    knots: &[usize],
    mus: &[f64],
    budget: &CellBudget,
    progress: &(dyn Fn(&Table53Cell) + Sync),
) -> Vec<Table53Cell> {
    let mut jobs = Vec::new();
    for &n in knots {
        for &mu in mus {
            for init in ["naive", "intuitive"] {
                jobs.push((n, mu, init));
            }
        }
    }
    jobs.par_iter()
        .map(|&(n, mu, init)| {
            let c = table53_cell(n, mu, init, budget);
            progress(&c);
            c
        })
        .collect()
}

/// A table over the grid: one row per N + 1, a column per (μ, init), each cell's text from
/// `text` (`None`: the cell was not run).
fn grid_table(
    cells: &[Table53Cell],
    knots: &[usize],
    mus: &[f64],
    text: impl Fn(Option<&Table53Cell>) -> String,
) -> String {
    let mut out = String::from("| N+1 |");
    for mu in mus {
        for init in ["naive", "intuitive"] {
            let _ = write!(out, " μ={mu} {init} |");
        }
    }
    out.push('\n');
    out.push_str(&"|---".repeat(1 + 2 * mus.len()));
    out.push_str("|\n");
    for &n in knots {
        let _ = write!(out, "| {n} |");
        for &mu in mus {
            for init in ["naive", "intuitive"] {
                let c = cells
                    .iter()
                    .find(|c| c.knots == n && c.mu == mu && c.init == init);
                let _ = write!(out, " {} |", text(c));
            }
        }
        out.push('\n');
    }
    out
}

/// Table 5.3 as the thesis prints it: one row per N + 1, a column per (μ, init), each cell
/// `computation time / t_f` (raw), `failed` for an unsolved cell, `*` when the raw result
/// fails the dense check.
pub fn format_table53(cells: &[Table53Cell], knots: &[usize], mus: &[f64]) -> String {
    grid_table(cells, knots, mus, |c| match c {
        Some(c) if c.status == "Solved" || c.status == "SolvedToAcceptableLevel" => format!(
            "{:.2} / {:.4}{}",
            c.time_s,
            c.tf,
            if c.raw_passes_dense { "" } else { "*" }
        ),
        Some(c) => format!("failed ({})", c.status),
        None => "-".into(),
    })
}

/// The verified results over the grid: `t_f (check points)`, or why a cell is not verified.
pub fn format_verified(cells: &[Table53Cell], knots: &[usize], mus: &[f64]) -> String {
    grid_table(cells, knots, mus, |c| match c {
        Some(c) if c.verified_passes_dense => {
            format!("{:.4} ({} cp)", c.verified_tf, c.verified_check_points)
        }
        Some(c) => format!(
            "not verified ({}, {:.4}, {} cp)",
            c.verified_status, c.verified_tf, c.verified_check_points
        ),
        None => "-".into(),
    })
}

/// `thesis table53`: the grid of `knots` x `mus` x (naive, intuitive) in parallel, a progress
/// line per finished cell, both tables, the timings; the cells as JSON to `json`.
pub fn run_table53(
    json: Option<&Path>,
    budget: &CellBudget,
    knots: &[usize],
    mus: &[f64],
) -> Result<()> {
    let t = Instant::now();
    let total = knots.len() * mus.len() * 2;
    let done = AtomicUsize::new(0);
    let progress = |c: &Table53Cell| {
        let k = done.fetch_add(1, Ordering::SeqCst) + 1;
        println!(
            "[{k}/{total}] N+1 = {} mu = {} {}: raw {} {:.3} s t_f = {:.4} s, {} it, dense {}; verified {} t_f = {:.4} s ({} check points, +{} it, {:.3} s in all), dense {}{}",
            c.knots, c.mu, c.init, c.status, c.time_s, c.tf, c.iterations,
            if c.raw_passes_dense { "pass" } else { "FAIL" },
            c.verified_status, c.verified_tf, c.verified_check_points, c.verified_iterations, c.verified_time_s,
            if c.verified_passes_dense { "pass" } else { "FAIL" },
            c.error.as_deref().map(|e| format!(" error: {e}")).unwrap_or_default()
        );
    };
    let cells = table53(knots, mus, budget, &progress);
    let wall = t.elapsed().as_secs_f64();
    println!("\nTable 5.3 (raw knot setting): computation time (s) / t_f (s); * = fails the dense check (2 % of a limit or 1 mm into a sphere between knots)\n");
    print!("{}", format_table53(&cells, knots, mus));
    println!(
        "\nVerified t_f (s) and check points added (refinement until the dense check passes):\n"
    );
    print!("{}", format_verified(&cells, knots, mus));
    let cpu: f64 = cells.iter().map(|c| c.time_s + c.verified_time_s).sum();
    println!(
        "\ngrid wall time {wall:.2} s on {} threads (sum of raw solve times {:.2} s, raw + verified {cpu:.2} s)",
        rayon::current_num_threads(),
        cells.iter().map(|c| c.time_s).sum::<f64>()
    );
    if let Some(p) = json {
        write_json(
            p,
            &serde_json::json!({
                "wall_time_s": wall,
                "threads": rayon::current_num_threads(),
                "cells": cells,
            }),
        )?;
    }
    Ok(())
}
