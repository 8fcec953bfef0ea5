//! The `ocp` command: solve an optimal control problem given as a TOML file.
//!
//! ```text
//! ocp solve FILE.toml [--knots N] [--method chebyshev-lobatto|trapezoidal|hermite-simpson]
//!     [--check-points K] [--no-refine] [--mesh-tol TOL] [--tolerance TOL] [--round-tol TOL]
//!     [--json OUT.json] [--csv OUT.csv]
//!     [--plot DIR] [--cost-state] [--verbose] [--max-memory SIZE]
//! ```
//!
//! The solve refines and verifies by default; `--no-refine` gives the raw solution on the
//! given grid (still verified). The last line printed is `VERIFIED` or `NOT VERIFIED (reason)`.
//!
//! Exit status: 0 solved and verified, 4 solved but not verified (the reason is on the last
//! line), 1 the solver did not succeed or the transcription needs more memory than
//! `--max-memory`, 2 bad input (problem file, options, output paths, checked before the
//! solve), 3 an output could not be written after the solve. Every output is written to a
//! temporary file beside it and renamed into place.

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
        /// Refine (the default; kept for older scripts).
        #[arg(long, conflicts_with = "no_refine")]
        refine: bool,
        /// The raw solve on the given grid: no refinement (the result is still verified).
        #[arg(long)]
        no_refine: bool,
        /// How to refine: `mesh` (the default: hp mesh refinement until the re-simulation
        /// meets --mesh-tol) or `check-points` (constraints imposed at the worst dense samples
        /// between the knots of the given grid, then more knots).
        #[arg(long, default_value = "mesh", value_parser = ["mesh", "check-points"])]
        refinement: String,
        /// Most mesh refinements with `--refinement mesh` (default 12); when spent, the last
        /// solution is reported NOT VERIFIED with the reason.
        #[arg(long)]
        max_meshes: Option<usize>,
        /// Accuracy asked of the trajectory: the re-simulated states must meet the grid points
        /// within this, relative to 1 + |x| (default 1e-6).
        #[arg(long)]
        mesh_tol: Option<f64>,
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

/// Why the command could not solve and report (exit status: [`CliError::exit_code`]).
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
    /// An output path that cannot be written, found before the solve.
    #[error("--{flag} {}: {reason}; nothing was solved", .path.display())]
    OutputPath {
        /// The flag (`json`, `csv`, `plot`).
        flag: &'static str,
        /// The file or directory.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Writing an output after the solve (exit 3).
    #[error("writing {}: {source} (the solve finished: its summary is above)", .path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// Encoding the JSON summary (exit 3).
    #[error("writing the JSON summary: {0}")]
    Json(#[from] serde_json::Error),
}

impl CliError {
    /// 1 for a problem too large for the memory (the input is valid, the machine too
    /// small), 3 for an output that could not be written after the solve, 2 for bad input.
    fn exit_code(&self) -> u8 {
        match self {
            CliError::Transcribe(
                TranscribeError::TooLarge { .. } | TranscribeError::OutOfMemory { .. },
            ) => 1,
            CliError::Write { .. } | CliError::Json(_) => 3,
            _ => 2,
        }
    }
}

/// The directory a file path is in (`.` for a bare name).
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// A hidden file beside `path` named after it, for a temporary copy.
fn beside(path: &Path, what: &str) -> Option<PathBuf> {
    let name = path.file_name()?.to_string_lossy().into_owned();
    Some(parent_dir(path).join(format!(".{name}.{}.{what}", std::process::id())))
}

/// Whether a file can be created in `dir` (a probe file, removed again).
fn probe_dir(dir: &Path) -> Result<(), String> {
    let probe = dir.join(format!(".ocp-probe.{}", std::process::id()));
    std::fs::File::create(&probe).map_err(|e| format!("cannot create a file in it: {e}"))?;
    std::fs::remove_file(&probe).ok();
    Ok(())
}

/// Checks, before the solve, that the output file `path` can be written.
fn check_output_file(flag: &'static str, path: &Path) -> Result<(), CliError> {
    let fail = |reason: String| CliError::OutputPath {
        flag,
        path: path.to_path_buf(),
        reason,
    };
    if path.file_name().is_none() {
        return Err(fail("names no file".into()));
    }
    if path.is_dir() {
        return Err(fail("is a directory: give a file name".into()));
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(fail(format!(
            "its directory {} does not exist: create it first",
            dir.display()
        )));
    }
    probe_dir(dir).map_err(|r| fail(format!("its directory {}: {r}", dir.display())))
}

/// Creates the plot directory `dir` if needed, before the solve, and checks it can be written.
/// Returns a guard that removes the directory again if this run created it and ends before
/// writing into it (a failed solve leaves no empty directory behind).
fn check_output_dir(dir: &Path) -> Result<CreatedDir, CliError> {
    let fail = |reason: String| CliError::OutputPath {
        flag: "plot",
        path: dir.to_path_buf(),
        reason,
    };
    if dir.exists() && !dir.is_dir() {
        return Err(fail("is a file, not a directory".into()));
    }
    let created = CreatedDir((!dir.exists()).then(|| dir.to_path_buf()));
    std::fs::create_dir_all(dir).map_err(|e| fail(format!("cannot be created: {e}")))?;
    probe_dir(dir).map_err(fail)?;
    Ok(created)
}

/// A directory this run created, removed on drop while still empty unless [`CreatedDir::keep`]
/// was called.
struct CreatedDir(Option<PathBuf>);

impl CreatedDir {
    fn keep(mut self) {
        self.0 = None;
    }
}

impl Drop for CreatedDir {
    fn drop(&mut self) {
        if let Some(dir) = &self.0 {
            // remove_dir refuses a directory that is not empty: nothing written is lost.
            std::fs::remove_dir(dir).ok();
        }
    }
}

/// Writes `contents` to `path` whole or not at all: into a temporary file beside it, then
/// renamed over it (an earlier file stays whole until then).
fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), CliError> {
    let fail = |source| CliError::Write {
        path: path.to_path_buf(),
        source,
    };
    let tmp = beside(path, "tmp").ok_or_else(|| fail(std::io::ErrorKind::InvalidInput.into()))?;
    let written = (|| {
        use std::io::Write as _;
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents.as_ref())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if written.is_err() {
        std::fs::remove_file(&tmp).ok();
    }
    written.map_err(fail)
}

/// Exit status of a solve that succeeded but whose solution is not verified.
const NOT_VERIFIED: u8 = 4;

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

fn run(cli: Cli) -> Result<ExitCode, CliError> {
    let Command::Solve {
        file,
        knots,
        method,
        check_points,
        refine,
        no_refine,
        refinement,
        max_meshes,
        mesh_tol,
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
    // The outputs are checked before the solve: a typo costs no solve.
    for (flag, path) in [("json", &json), ("csv", &csv_out)] {
        if let Some(p) = path {
            check_output_file(flag, p)?;
        }
    }
    let plot_dir = plot.as_deref().map(check_output_dir).transpose()?;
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
        refine: refine || !no_refine && hints.refine.unwrap_or(true),
        adaptive_mesh: refinement == "mesh",
        ..SolverOptions::default()
    };
    if let Some(t) = tolerance.or(hints.tolerance) {
        opts.tolerance = t;
    }
    if let Some(m) = max_meshes {
        opts.max_meshes = m;
    }
    if let Some(t) = mesh_tol {
        opts.mesh_tolerance = t;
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
        "method             {} ({} knots, {} mesh intervals)",
        sol.method.name(),
        sol.times.len(),
        sol.mesh_intervals().len()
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
    println!(
        "defect resimulated {:.3e} at tf, {:.3e} at worst grid point (relative to 1 + |x|)",
        v.defect_resimulated, v.max_defect_resimulated
    );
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
        for t in sol.states.iter().chain(&sol.controls) {
            if let Some(svg) = svg_plot(&sol, &t.name, 400) {
                write(&dir.join(format!("{}.svg", t.name)), svg)?;
            }
        }
    }
    if let Some(dir) = plot_dir {
        dir.keep();
    }
    if v.verified {
        println!("VERIFIED");
    } else {
        println!("NOT VERIFIED ({})", v.reason);
    }
    Ok(if !sol.status.is_success() {
        ExitCode::from(1)
    } else if !v.verified {
        ExitCode::from(NOT_VERIFIED)
    } else {
        ExitCode::SUCCESS
    })
}
