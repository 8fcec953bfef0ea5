//! The `.sol` file a solver leaves for AMPL (and Pyomo) to read:
//!
//! ```text
//! <message lines>
//! <blank line>
//! Options
//! <number of options>          (as given on line 1 of the .nl header)
//! <option 1> ...               (then vbtol, if option 2 is 3)
//! <m>  <number of duals written>
//! <n>  <number of primals written>
//! <dual 1> ... <primal 1> ...
//! objno <objno> <solve_result_num>
//! ```

use std::io::{self, Write};

use crate::result::Status;

/// AMPL's `solve_result_num` for a status, in AMPL's ranges (0-99 solved, 100-199 solved with
/// a warning, 200-299 infeasible, 300-399 unbounded, 400-499 limit reached, 500-599 failure),
/// numbered as Ipopt's AMPL driver does where it has the same status.
pub fn solve_result_num(status: Status) -> i64 {
    match status {
        Status::Solved => 0,
        Status::SolvedToAcceptableLevel => 1,
        Status::LocallyInfeasible => 200,
        Status::Diverging => 300,
        Status::MaxIterations => 400,
        Status::MaxTime => 401,
        Status::UserStop => 402,
        Status::Failed => 500,
        Status::EvaluationError => 501,
    }
}

/// What goes into a `.sol` file.
#[derive(Debug, Clone)]
pub struct SolFile<'a> {
    /// The solver's message (may span lines; must not contain a line `Options`).
    pub message: &'a str,
    /// The options of the `.nl` header (line 1), echoed back.
    pub options: &'a [i64],
    /// `vbtol` of the `.nl` header, if it had one.
    pub vbtol: Option<f64>,
    /// Number of constraints of the problem.
    pub n_cons: usize,
    /// Dual values in AMPL's sign convention (`∇f = Σ y_i ∇g_i` at a solution), or none.
    pub duals: Option<&'a [f64]>,
    /// Number of variables of the problem.
    pub n_vars: usize,
    /// Primal values, or none.
    pub primals: Option<&'a [f64]>,
    /// The objective number solved (1-based, 0 for none).
    pub objno: usize,
    /// See [`solve_result_num`].
    pub solve_result_num: i64,
}

/// Writes a `.sol` file. Reals are written with Rust's shortest round-trip formatting.
pub fn write_sol<W: Write>(w: &mut W, s: &SolFile) -> io::Result<()> {
    for line in s.message.lines() {
        // A message line reading `Options` would end the message early for a reader.
        if line.trim() == "Options" {
            writeln!(w, " {line}")?;
        } else {
            writeln!(w, "{line}")?;
        }
    }
    writeln!(w)?;
    writeln!(w, "Options")?;
    writeln!(w, "{}", s.options.len())?;
    for o in s.options {
        writeln!(w, "{o}")?;
    }
    if let (Some(3), Some(vb)) = (s.options.get(1), s.vbtol) {
        writeln!(w, "{}", real(vb))?;
    }
    let duals = s.duals.unwrap_or(&[]);
    let primals = s.primals.unwrap_or(&[]);
    writeln!(w, "{}", s.n_cons)?;
    writeln!(w, "{}", duals.len())?;
    writeln!(w, "{}", s.n_vars)?;
    writeln!(w, "{}", primals.len())?;
    for v in duals.iter().chain(primals) {
        writeln!(w, "{}", real(*v))?;
    }
    writeln!(w, "objno {} {}", s.objno, s.solve_result_num)?;
    Ok(())
}

/// A real as AMPL readers accept it (`Infinity`/`-Infinity`/`NaN` spelled as ASL does).
fn real(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 { "Infinity" } else { "-Infinity" }.into()
    } else {
        format!("{v:?}")
    }
}
