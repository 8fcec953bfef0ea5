//! The `ocp` command: solve an optimal control problem given as a TOML file.
//!
//! ```text
//! ocp solve FILE.toml [--knots N] [--method chebyshev-lobatto|trapezoidal|hermite-simpson]
//!     [--check-points K] [--refine] [--tolerance TOL] [--round-tol TOL] [--json OUT.json]
//!     [--csv OUT.csv]
//!     [--plot DIR] [--cost-state] [--verbose] [--max-memory SIZE]
//! ```
//!
//! Exit status: 0 solved (or solved to the acceptable level), 1 the solver did not succeed
//! or the transcription needs more memory than `--max-memory`, 2 bad input (problem file,
//! options, files).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use ocp_transcribe::memory::parse_bytes;
use ocp_transcribe::report::{csv, summary_json, svg_plot};
use ocp_transcribe::{
    solve, Method, OptionsError, RunningCost, SolverOptions, TranscribeError, Transcription,
};
use thiserror::Error;

#[derive(Parser)]
#[command(
    name = "ocp",
    version,
    about = "Optimal control problems from TOML files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Transcribe, solve, verify and report.
    Solve {
        /// The problem file (see docs/problem-format.md).
        file: PathBuf,
        /// Knots: N + 1 for chebyshev-lobatto, mesh points for the local methods.
        #[arg(long)]
        knots: Option<usize>,
        /// chebyshev-lobatto (default), trapezoidal or hermite-simpson.
        #[arg(long)]
        method: Option<String>,
        /// Check points per path constraint, equally spaced, imposed from the first solve
        /// (a count such as `64` or `1e3`).
        #[arg(long, value_parser = parse_count)]
        check_points: Option<usize>,
        /// Refinement loop: check points at the worst dense samples, then more knots.
        #[arg(long)]
        refine: bool,
        /// Tolerance of the dense verification (default 1e-6).
        #[arg(long)]
        tolerance: Option<f64>,
        /// NLP tolerance of the refinement rounds; the round that verifies is polished at the
        /// full NLP tolerance (default: every round at the full tolerance).
        #[arg(long)]
        round_tol: Option<f64>,
        /// Once a variable bound is violated between the knots, check points also at its lesser
        /// overshoots above this fraction (0 to 1) of the accepted level, in the same round
        /// (default 1: only the violated ones).
        #[arg(long)]
        bound_peak_fraction: Option<f64>,
        /// Write the JSON summary here.
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the knot values as CSV here.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Write one SVG plot per state and control into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Integrate the running cost as an extra state instead of by quadrature.
        #[arg(long)]
        cost_state: bool,
        /// Print the solver's iteration log.
        #[arg(long)]
        verbose: bool,
        /// Most memory the transcription may need, e.g. `2G`, `500M` (default: half the
        /// machine's memory); a larger estimate is refused before allocating, with exit 1.
        #[arg(long)]
        max_memory: Option<String>,
    },
}

/// A count: a non-negative integer, also in exponent notation (`1e3`).
fn parse_count(s: &str) -> Result<usize, String> {
    if let Ok(n) = s.parse::<usize>() {
        return Ok(n);
    }
    match s.parse::<f64>() {
        Ok(x) if x >= 0.0 && x.fract() == 0.0 && x < usize::MAX as f64 => Ok(x as usize),
        _ => Err(format!("`{s}` is not a count (0, 1, 2, ... or e.g. 1e3)")),
    }
}

/// Why the command could not solve and report: all exit with status 2.
#[derive(Debug, Error)]
enum CliError {
    /// The problem file (its message locates the error).
    #[error(transparent)]
    File(#[from] ocp_core::FileError),
    /// The model in it.
    #[error(transparent)]
    Model(#[from] ocp_core::ModelError),
    /// A method name that is none of the three.
    #[error("unknown method `{0}` (chebyshev-lobatto, trapezoidal, hermite-simpson)")]
    Method(String),
    /// An option value, by its flag.
    #[error("--{}: {source}", .source.option().replace('_', "-"))]
    Options {
        /// What is wrong.
        #[from]
        source: OptionsError,
    },
    /// Transcription or solve.
    #[error(transparent)]
    Transcribe(#[from] TranscribeError),
    /// Writing an output.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// Encoding the JSON summary.
    #[error("writing the JSON summary: {0}")]
    Json(#[from] serde_json::Error),
}

impl CliError {
    /// 1 for a problem too large for the memory (the input is valid, the machine too
    /// small), 2 for bad input.
    fn exit_code(&self) -> u8 {
        match self {
            CliError::Transcribe(
                TranscribeError::TooLarge { .. } | TranscribeError::OutOfMemory { .. },
            ) => 1,
            _ => 2,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// `std::fs::write` with the path in the error.
fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), CliError> {
    std::fs::write(path, contents).map_err(|source| CliError::Io {
        path: path.to_path_buf(),
        source,
    })
}

fn run(cli: Cli) -> Result<ExitCode, CliError> {
    let Command::Solve {
        file,
        knots,
        method,
        check_points,
        refine,
        tolerance,
        round_tol,
        bound_peak_fraction,
        json,
        csv: csv_out,
        plot,
        cost_state,
        verbose,
        max_memory,
    } = cli.command;
    let problem = ocp_core::load(&file)?;
    let model = problem.ocp.build()?;
    let hints = &problem.solve;
    let method_name = method
        .or(hints.method.clone())
        .unwrap_or_else(|| "chebyshev-lobatto".into());
    let method = Method::from_name(&method_name).ok_or(CliError::Method(method_name))?;
    let knots = knots.or(hints.knots).unwrap_or(match method {
        Method::ChebyshevLobatto => 20,
        _ => 41,
    });
    let tr = Transcription { method, knots };
    let mut opts = SolverOptions {
        check_points: check_points.or(hints.check_points).unwrap_or(0),
        refine: refine || hints.refine.unwrap_or(false),
        ..SolverOptions::default()
    };
    if let Some(t) = tolerance.or(hints.tolerance) {
        opts.tolerance = t;
    }
    if let Some(t) = round_tol.or(hints.round_tol) {
        opts.round_tol = t;
    }
    if let Some(f) = bound_peak_fraction.or(hints.bound_peak_fraction) {
        opts.bound_peak_fraction = f;
    }
    if verbose {
        opts.nlp.print_level = 5;
    }
    if cost_state {
        opts.running_cost = RunningCost::State;
    }
    if let Some(m) = max_memory {
        opts.max_memory = parse_bytes(&m)?;
    }
    opts.validate()?;
    let sol = solve(&model, &tr, &opts)?;

    let v = &sol.verification;
    println!("problem            {}", sol.problem);
    println!(
        "method             {} ({} knots)",
        method.name(),
        sol.times.len()
    );
    println!("status             {:?}", sol.status);
    println!("objective          {:.10}", sol.objective);
    println!("t0, tf             {:.10}, {:.10}", sol.t0, sol.tf);
    println!("iterations         {}", sol.iterations);
    println!(
        "NLP                n = {}, m = {}, nnz(J) = {}, nnz(H) = {}",
        sol.nlp.n, sol.nlp.m, sol.nlp.nnz_jacobian, sol.nlp.nnz_hessian
    );
    println!(
        "time [s]           build {:.4}, derivatives {:.4}, solve {:.4}, total {:.4}",
        sol.timings.build_s, sol.timings.derivatives_s, sol.timings.solve_s, sol.timings.total_s
    );
    println!(
        "solver time [s]    callbacks {:.4}, linear algebra {:.4} (last solve)",
        sol.stats.time_eval_s, sol.stats.time_linalg_s
    );
    println!("violation knots    {:.3e}", v.max_violation_knots);
    println!(
        "violation dense    {:.3e} ({} samples)",
        v.max_violation_dense, v.samples
    );
    println!("defect resimulated {:.3e}", v.defect_resimulated);
    if sol.rounds.len() > 1 || opts.refine {
        println!("refinement         {} solve(s)", sol.rounds.len());
        for (k, r) in sol.rounds.iter().enumerate() {
            println!(
                "  round {k}: knots {}, check points {}, {:?}, {} it, J = {:.8}, dense violation {:.3e}",
                r.knots, r.check_points, r.status, r.iterations, r.objective, r.max_violation_dense
            );
        }
    }
    for w in v.worst.iter().filter(|w| w.violation > 0.0) {
        println!(
            "  worst {:<12} {:.3e} at t = {:.6}",
            w.name, w.violation, w.t
        );
    }

    if let Some(path) = json {
        write(&path, serde_json::to_string_pretty(&summary_json(&sol))?)?;
    }
    if let Some(path) = csv_out {
        write(&path, csv(&sol))?;
    }
    if let Some(dir) = plot {
        std::fs::create_dir_all(&dir).map_err(|source| CliError::Io {
            path: dir.clone(),
            source,
        })?;
        for t in sol.states.iter().chain(&sol.controls) {
            if let Some(svg) = svg_plot(&sol, &t.name, 400) {
                write(&dir.join(format!("{}.svg", t.name)), svg)?;
            }
        }
    }
    Ok(if sol.status.is_success() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
