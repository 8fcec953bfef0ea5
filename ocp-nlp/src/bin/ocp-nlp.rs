//! `ocp-nlp`: the AMPL solver executable of ocp-nlp.
//!
//! ```text
//! ocp-nlp STUB[.nl] [-AMPL] [key=value ...] [--solver ipm|sqp] [--json OUT.json] [--exit-status]
//! ```
//!
//! Reads `STUB.nl` (text or binary), solves it, prints a summary and, with `-AMPL` (as AMPL
//! and Pyomo call solvers), writes `STUB.sol`. Options are `key=value` words, first from the
//! environment variable `ocp_nlp_options` (or `ocp-nlp_options`, the name Pyomo derives from
//! the executable), then from the command line. Keys are the fields of `ocp_nlp::Options`
//! (`tol`, `max_iter`, `print_level`, `mu_strategy`, ...), the AMPL-style aliases `outlev`
//! (print_level), `maxit` (max_iter), `max_cpu_time` (max_wall_time), and the driver's own
//! `objno` (1-based objective, 0 for none), `relax_integrality` (yes/no), `max_memory` (a
//! size such as `2G` or `500M`: a file whose model is estimated to need more to read is refused
//! before it is allocated; default half the machine's memory) and `solver` or `algorithm`
//! (ipm/sqp; Pyomo does not pass an option named `solver`, so use `algorithm` there).
//!
//! Outputs are written whole or not at all (a temporary file beside the target, renamed into
//! place). With `-AMPL`, a `STUB.sol` left by an earlier run is removed before the file is
//! read, so a run that fails before solving (unreadable file, bad model) never leaves an old
//! `.sol` to be taken for its answer; a solve that ends in any status, failures included,
//! writes its `.sol` with that status (AMPL's convention).
//!
//! The directory of `--json OUT` is checked before the file is read, so a typo there does not
//! cost the solve.
//!
//! Exit codes: 0 after a solve whatever its status (AMPL's convention), 1 when the run failed
//! (file not read, model not built), 2 for a bad command line (an output directory that does
//! not exist included), 3 when an output could not be written after the solve. With
//! `--exit-status` the status of the solve is the exit code instead of 0:
//! 0 solved (or solved to the acceptable level), 10 locally infeasible, 11 iteration limit,
//! 12 time limit, 13 diverging, 14 evaluation error, 15 stopped by the user, 16 other failure.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use ocp_nlp::ampl::{
    read_nl_file, solve_result_num, write_sol, NlError, NlModel, ReadOptions, SolFile,
};
use ocp_nlp::{Algorithm, NlpError, Options, Solution, Status};
use serde_json::{json, Map, Value};
use thiserror::Error;

const USAGE: &str = "usage: ocp-nlp STUB[.nl] [-AMPL] [key=value ...] [--solver ipm|sqp] \
                     [--json OUT.json] [--exit-status]\n       ocp-nlp -v | --version | -h | --help\n\
                     exit codes: 0 after a solve, 1 run failed, 2 bad command line, 3 output not \
                     written; with --exit-status a solve exits with its status: 0 solved, \
                     10 infeasible, 11 iteration limit, 12 time limit, 13 diverging, \
                     14 evaluation error, 15 stopped by the user, 16 other failure";

/// Why the driver stopped: a bad command line (exit code 2) or a failed run (exit code 1).
#[derive(Debug, Error)]
enum CliError {
    #[error("option {key}={value}: expected yes or no")]
    NotABool { key: String, value: String },
    #[error("solver {0}: expected ipm or sqp")]
    UnknownSolver(String),
    #[error("option `{0}`: expected key=value")]
    NotKeyValue(String),
    #[error("objno={0}: expected an integer >= 0")]
    BadObjno(String),
    #[error("unknown option `{key}`; known options: {known}")]
    UnknownOption { key: String, known: String },
    #[error("option {key}={value}: expected a size in bytes, e.g. 2G, 500M or 1048576")]
    NotASize { key: String, value: String },
    #[error("option {key}={value}: expected a number")]
    NotANumber { key: String, value: String },
    #[error("invalid option value: {0}")]
    OptionValue(serde_json::Error),
    #[error("{0}")]
    MissingValue(&'static str),
    #[error("unknown flag `{0}`\n{USAGE}")]
    UnknownFlag(String),
    #[error("unexpected argument `{0}`\n{USAGE}")]
    UnexpectedArgument(String),
    #[error("{USAGE}")]
    NoFile,
    #[error("--json {}: the directory {} does not exist", path.display(), dir.display())]
    NoOutputDir { path: PathBuf, dir: PathBuf },
    #[error("{}: {source}", path.display())]
    Read { path: PathBuf, source: NlError },
    #[error(transparent)]
    Model(#[from] NlError),
    #[error(transparent)]
    Solve(#[from] NlpError),
    #[error("{}: cannot remove the .sol file of an earlier run: {source}", path.display())]
    StaleSol {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// Everything the command line and the environment ask for.
struct Invocation {
    nl: PathBuf,
    stub: PathBuf,
    ampl: bool,
    json: Option<PathBuf>,
    /// `--exit-status`: the solve's status as the exit code.
    exit_status: bool,
    options: Options,
    read: ReadOptions,
    objno: Option<usize>,
}

fn version() -> String {
    format!(
        "ocp-nlp {} (AMPL solver interface; interior-point and SQP NLP solvers)",
        env!("CARGO_PKG_VERSION")
    )
}

fn parse_bool(key: &str, v: &str) -> Result<bool, CliError> {
    match v.to_ascii_lowercase().as_str() {
        "yes" | "true" | "1" | "on" => Ok(true),
        "no" | "false" | "0" | "off" => Ok(false),
        _ => Err(CliError::NotABool {
            key: key.into(),
            value: v.into(),
        }),
    }
}

fn algorithm(v: &str) -> Result<Algorithm, CliError> {
    match v {
        "ipm" | "interior_point" => Ok(Algorithm::InteriorPoint),
        "sqp" => Ok(Algorithm::Sqp),
        _ => Err(CliError::UnknownSolver(v.into())),
    }
}

/// Applies `key=value` words to the options (by their serde names) and the driver settings.
fn apply_options(words: &[String], inv: &mut Invocation) -> Result<(), CliError> {
    let Value::Object(mut fields) = serde_json::to_value(&inv.options)? else {
        unreachable!("Options serialises to a JSON object (a struct)")
    };
    for w in words {
        let (key, value) = w
            .split_once('=')
            .ok_or_else(|| CliError::NotKeyValue(w.clone()))?;
        let key = match key {
            "outlev" => "print_level",
            "maxit" => "max_iter",
            "max_cpu_time" => "max_wall_time",
            k => k,
        };
        match key {
            "objno" => {
                inv.objno = Some(
                    value
                        .parse()
                        .map_err(|_| CliError::BadObjno(value.into()))?,
                )
            }
            "relax_integrality" => inv.read.relax_integrality = parse_bool(key, value)?,
            "max_memory" => {
                inv.read.max_memory =
                    ocp_nlp::memory::parse_bytes(value).ok_or_else(|| CliError::NotASize {
                        key: key.to_string(),
                        value: value.to_string(),
                    })?
            }
            "solver" | "algorithm" => {
                fields.insert("algorithm".into(), serde_json::to_value(algorithm(value)?)?);
            }
            _ => set_field(&mut fields, key, value)?,
        }
    }
    inv.options = serde_json::from_value(Value::Object(fields)).map_err(CliError::OptionValue)?;
    Ok(())
}

/// Sets one option field, parsing `value` as the type the field already has.
fn set_field(fields: &mut Map<String, Value>, key: &str, value: &str) -> Result<(), CliError> {
    let old = fields.get(key).ok_or_else(|| {
        let mut known: Vec<&str> = fields.keys().map(String::as_str).collect();
        known.extend([
            "objno",
            "relax_integrality",
            "max_memory",
            "solver",
            "outlev",
            "maxit",
        ]);
        CliError::UnknownOption {
            key: key.into(),
            known: known.join(" "),
        }
    })?;
    let new = match old {
        Value::Bool(_) => Value::Bool(parse_bool(key, value)?),
        Value::Number(_) => {
            if let Ok(i) = value.parse::<i64>() {
                json!(i)
            } else {
                let f: f64 = value.parse().map_err(|_| CliError::NotANumber {
                    key: key.into(),
                    value: value.into(),
                })?;
                json!(f)
            }
        }
        _ => Value::String(value.to_string()),
    };
    fields.insert(key.to_string(), new);
    Ok(())
}

fn parse_args(args: &[String]) -> Result<Option<Invocation>, CliError> {
    let mut file = None;
    let mut ampl = false;
    let mut json = None;
    let mut exit_status = false;
    let mut solver = None;
    let mut words = Vec::new();
    if let Ok(env) = std::env::var("ocp_nlp_options").or_else(|_| std::env::var("ocp-nlp_options"))
    {
        words.extend(env.split_whitespace().map(str::to_string));
    }
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "-v" | "--version" | "-h" | "--help" => return Ok(None),
            "-AMPL" => ampl = true,
            "--exit-status" => exit_status = true,
            "--json" => {
                let path = it
                    .next()
                    .ok_or(CliError::MissingValue("--json needs a file"))?;
                json = Some(PathBuf::from(path));
            }
            "--solver" => {
                let name = it
                    .next()
                    .ok_or(CliError::MissingValue("--solver needs ipm or sqp"))?;
                solver = Some(algorithm(name)?);
            }
            s if s.contains('=') && !s.starts_with('-') => words.push(s.to_string()),
            s if s.starts_with('-') => return Err(CliError::UnknownFlag(s.into())),
            s if file.is_none() => file = Some(s.to_string()),
            s => return Err(CliError::UnexpectedArgument(s.into())),
        }
    }
    let file = file.ok_or(CliError::NoFile)?;
    if let Some(path) = &json {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(CliError::NoOutputDir {
                path: path.clone(),
                dir,
            });
        }
    }
    let (nl, stub) = match file.strip_suffix(".nl") {
        Some(stub) => (PathBuf::from(&file), PathBuf::from(stub)),
        None => {
            let with = PathBuf::from(format!("{file}.nl"));
            if with.exists() || !Path::new(&file).exists() {
                (with, PathBuf::from(&file))
            } else {
                (PathBuf::from(&file), PathBuf::from(&file))
            }
        }
    };
    let mut inv = Invocation {
        nl,
        stub,
        ampl,
        json,
        exit_status,
        options: Options::default(),
        read: ReadOptions::default(),
        objno: None,
    };
    apply_options(&words, &mut inv)?;
    if let Some(a) = solver {
        inv.options.algorithm = a;
    }
    Ok(Some(inv))
}

fn status_message(s: Status) -> &'static str {
    match s {
        Status::Solved => "Optimal Solution Found",
        Status::SolvedToAcceptableLevel => "Solved To Acceptable Level",
        Status::LocallyInfeasible => {
            "Converged to a locally infeasible point. Problem may be infeasible"
        }
        Status::MaxIterations => "Maximum Number of Iterations Exceeded",
        Status::MaxTime => "Maximum Wall Time Exceeded",
        Status::Diverging => "Iterates diverging; problem might be unbounded",
        Status::EvaluationError => {
            "Function evaluation failed at a point the solver could not avoid"
        }
        Status::UserStop => "Stopped by the user",
        Status::Failed => "Solver failure",
    }
}

/// The exit code `--exit-status` gives a solve that ended with `s`.
fn status_exit_code(s: Status) -> u8 {
    match s {
        Status::Solved | Status::SolvedToAcceptableLevel => 0,
        Status::LocallyInfeasible => 10,
        Status::MaxIterations => 11,
        Status::MaxTime => 12,
        Status::Diverging => 13,
        Status::EvaluationError => 14,
        Status::UserStop => 15,
        Status::Failed => 16,
    }
}

/// The path of `STUB.sol`.
fn sol_path(inv: &Invocation) -> PathBuf {
    PathBuf::from(format!("{}.sol", inv.stub.display()))
}

/// Writes `bytes` to `path` whole or not at all: into a temporary file in the same directory,
/// then renamed over `path` (the temporary file is removed if anything fails).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let r = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    r.map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        CliError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

fn write_outputs(
    inv: &Invocation,
    model: &NlModel,
    objno: usize,
    sol: &Solution,
    solve_s: f64,
) -> Result<(), CliError> {
    let objective = model.ampl_objective(objno, sol);
    let message = format!(
        "ocp-nlp {}: {}\n{} iterations, objective {objective:.16e}",
        env!("CARGO_PKG_VERSION"),
        status_message(sol.status),
        sol.stats.iterations
    );
    // A closed stdout (e.g. a pipe) must not stop the .sol file from being written.
    let _ = writeln!(std::io::stdout(), "{message}");
    if inv.ampl {
        let duals = model.ampl_duals(objno, sol);
        let sol_path = sol_path(inv);
        let mut buf = Vec::new();
        write_sol(
            &mut buf,
            &SolFile {
                message: &message,
                options: &model.header.options,
                vbtol: model.header.vbtol,
                n_cons: model.m(),
                duals: Some(&duals),
                n_vars: model.n(),
                primals: Some(&sol.x),
                objno,
                solve_result_num: solve_result_num(sol.status),
            },
        )
        .map_err(|source| CliError::Write {
            path: sol_path.clone(),
            source,
        })?;
        write_atomic(&sol_path, &buf)?;
    }
    if let Some(path) = &inv.json {
        let v = json!({
            "status": sol.status.name(),
            "objective": objective,
            "iterations": sol.stats.iterations,
            "solve_time_s": solve_s,
            "x": sol.x,
        });
        let text = serde_json::to_string_pretty(&v)?;
        write_atomic(path, text.as_bytes())?;
    }
    Ok(())
}

/// Reads, solves and writes the outputs; returns the status of the solve.
fn run(inv: &Invocation) -> Result<Status, CliError> {
    let t0 = Instant::now();
    if inv.ampl {
        let path = sol_path(inv);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(CliError::StaleSol { path, source }),
        }
    }
    let model = read_nl_file(&inv.nl, &inv.read).map_err(|source| CliError::Read {
        path: inv.nl.clone(),
        source,
    })?;
    let objno = inv.objno.unwrap_or_else(|| model.default_objno());
    let t_read = t0.elapsed().as_secs_f64();
    let mut nlp = model.to_nlp(objno)?;
    let t_setup = t0.elapsed().as_secs_f64() - t_read;
    if inv.options.print_level > 0 {
        eprintln!(
            "ocp-nlp: {} variables, {} constraints; read {t_read:.3} s, derivative setup {t_setup:.3} s",
            model.n(),
            model.m()
        );
    }
    let t1 = Instant::now();
    let sol = ocp_nlp::solve(&mut nlp, &inv.options)?;
    let solve_s = t1.elapsed().as_secs_f64();
    write_outputs(inv, &model, objno, &sol, solve_s)?;
    Ok(sol.status)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse_args(&args) {
        Ok(None) => {
            let _ = writeln!(std::io::stdout(), "{}\n{USAGE}", version());
            ExitCode::SUCCESS
        }
        Ok(Some(inv)) => match run(&inv) {
            Ok(status) if inv.exit_status => ExitCode::from(status_exit_code(status)),
            Ok(_) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("ocp-nlp: {e}");
                match e {
                    CliError::Write { .. } => ExitCode::from(3),
                    _ => ExitCode::FAILURE,
                }
            }
        },
        Err(e) => {
            eprintln!("ocp-nlp: {e}");
            ExitCode::from(2)
        }
    }
}
