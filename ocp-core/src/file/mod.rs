//! Problem files: the same model as the builder, from TOML with expressions as text.
//!
//! The format is documented in `docs/problem-format.md`. Every error names the file, the line
//! and the column.

use std::path::Path;

use ocp_ad::Expr;
use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use crate::bounds::Bounds;
use crate::error::ModelError;
use crate::guess::Guess;
use crate::model::{At, Time};
use crate::ocp::Ocp;
use crate::parse::{parse, Scope};

mod values;

/// An error in a problem file, with its place.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{file}:{line}:{column}: {message}")]
pub struct FileError {
    /// The file (or `<string>`).
    pub file: String,
    /// 1-based line (0 if the error has no single place, e.g. a missing section).
    pub line: usize,
    /// 1-based column.
    pub column: usize,
    /// What is wrong.
    pub message: String,
    /// The model error behind it, if the file parsed but the model is invalid.
    pub model: Option<ModelError>,
}

/// Settings a problem file may suggest to the solver (the `[solve]` table); command-line options
/// override them.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolveHints {
    /// Number of knots (pseudospectral: N + 1) or mesh points (local collocation).
    pub knots: Option<usize>,
    /// "chebyshev-lobatto", "trapezoidal" or "hermite-simpson".
    pub method: Option<String>,
    /// Check points per path constraint.
    pub check_points: Option<usize>,
    /// Run the refinement loop.
    pub refine: Option<bool>,
    /// Tolerance of the dense verification.
    pub tolerance: Option<f64>,
    /// NLP tolerance of the refinement rounds (the verified one is polished at the full one).
    pub round_tol: Option<f64>,
    /// Check points also at a violated bound's lesser overshoots above this fraction of the
    /// accepted level, in the same round.
    pub bound_peak_fraction: Option<f64>,
}

/// A loaded problem file: the builder (validated with [`Ocp::build`]) and the solver hints.
#[derive(Debug, Clone)]
pub struct ProblemFile {
    /// The problem.
    pub ocp: Ocp,
    /// The `[solve]` table.
    pub solve: SolveHints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: Option<String>,
    time: RawTime,
    #[serde(default)]
    states: Vec<RawVar>,
    #[serde(default)]
    controls: Vec<RawVar>,
    #[serde(default)]
    parameters: Vec<RawVar>,
    #[serde(default)]
    define: Vec<RawDefine>,
    dynamics: Spanned<toml::Table>,
    #[serde(default)]
    constraints: Vec<RawConstraint>,
    #[serde(default)]
    boundary: Vec<RawConstraint>,
    #[serde(default)]
    objective: RawObjective,
    #[serde(default)]
    solve: SolveHints,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTime {
    t0: Option<Spanned<toml::Value>>,
    tf: Spanned<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVar {
    name: Spanned<String>,
    lower: Option<f64>,
    upper: Option<f64>,
    initial: Option<Spanned<toml::Value>>,
    #[serde(rename = "final")]
    final_: Option<Spanned<toml::Value>>,
    guess: Option<Spanned<toml::Value>>,
    scale: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDefine {
    name: Spanned<String>,
    expr: Spanned<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConstraint {
    name: Option<String>,
    expr: Spanned<String>,
    lower: Option<f64>,
    upper: Option<f64>,
    equal: Option<f64>,
    at: Option<Spanned<toml::Value>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObjective {
    mayer: Option<Spanned<String>>,
    lagrange: Option<Spanned<String>>,
}

/// Loads a problem file.
pub fn load(path: &Path) -> Result<ProblemFile, FileError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| FileError {
        file: file.clone(),
        line: 0,
        column: 0,
        message: format!("cannot read: {e}"),
        model: None,
    })?;
    load_str(&text, &file)
}

/// 1-based (line, column) of byte offset `at` in `text`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

struct Loader<'a> {
    text: &'a str,
    file: &'a str,
}

impl Loader<'_> {
    fn err_at(&self, at: usize, message: impl Into<String>) -> FileError {
        let (line, column) = line_col(self.text, at);
        FileError {
            file: self.file.to_string(),
            line,
            column,
            message: message.into(),
            model: None,
        }
    }

    /// Parses an expression string, mapping parse errors into file coordinates.
    fn expr(&self, s: &Spanned<String>, scope: &mut dyn Scope) -> Result<Expr, FileError> {
        parse(s.get_ref(), scope).map_err(|e| {
            let start = s.span().start;
            let (line0, col0) = line_col(self.text, start);
            // The string starts after its opening quote(s).
            let quote = if self.text[start..].starts_with("\"\"\"")
                || self.text[start..].starts_with("'''")
            {
                3
            } else {
                1
            };
            let (line, column) = if e.line == 1 {
                (line0, col0 + quote + e.column - 1)
            } else {
                (line0 + e.line - 1 - usize::from(quote == 3), e.column)
            };
            FileError {
                file: self.file.to_string(),
                line,
                column,
                message: e.message,
                model: None,
            }
        })
    }
}

/// The names visible in a problem file and the special functions `der`, `initial`, `final`.
struct FileScope<'a> {
    ocp: &'a mut Ocp,
    names: Vec<(String, Expr)>,
    endpoints: bool,
}

impl Scope for FileScope<'_> {
    fn symbol(&self, name: &str) -> Option<Expr> {
        self.names.symbol(name)
    }

    fn special(&mut self, name: &str, args: &[Expr]) -> Option<Result<Expr, String>> {
        match name {
            "der" => Some(if args.len() != 1 {
                Err("`der` takes 1 argument".into())
            } else if self.endpoints {
                Err("`der` is a path expression; at an endpoint use a constraint with at = \"initial\" or \"final\"".into())
            } else {
                Ok(self.ocp.der(&args[0]))
            }),
            "initial" | "final" => Some(if args.len() != 1 || !args[0].is_symbol() {
                Err(format!("`{name}` takes one variable name"))
            } else if !self.endpoints {
                Err(format!(
                    "`{name}(...)` is for boundary constraints and the Mayer cost"
                ))
            } else if name == "initial" {
                Ok(self.ocp.initial_value(&args[0]))
            } else {
                Ok(self.ocp.final_value(&args[0]))
            }),
            _ => None,
        }
    }
}

/// Loads a problem from TOML text; `file` names it in errors.
pub fn load_str(text: &str, file: &str) -> Result<ProblemFile, FileError> {
    let l = Loader { text, file };
    let raw: Raw = toml::from_str(text).map_err(|e| {
        let at = e.span().map(|s| s.start).unwrap_or(0);
        l.err_at(at, e.message().to_string())
    })?;

    let mut ocp = Ocp::new(raw.name.as_deref().unwrap_or("problem"));
    let mut names: Vec<(String, Expr)> = vec![
        ("t".into(), ocp.time()),
        ("t0".into(), ocp.initial_time()),
        ("tf".into(), ocp.final_time()),
    ];

    let time = |t: &Spanned<toml::Value>, which: &str| -> Result<Time, FileError> {
        values::time(t.get_ref(), which).map_err(|m| l.err_at(t.span().start, m))
    };
    if let Some(t0) = &raw.time.t0 {
        match time(t0, "t0")? {
            Time::Fixed(v) => ocp.fixed_initial_time(v),
            Time::Free { bounds, guess } => ocp.free_initial_time(bounds, guess),
        };
    }
    match time(&raw.time.tf, "tf")? {
        Time::Fixed(v) => ocp.fixed_final_time(v),
        Time::Free { bounds, guess } => ocp.free_final_time(bounds, guess),
    };

    let mut declared = Vec::new();
    for (list, kind) in [(&raw.states, 0), (&raw.controls, 1), (&raw.parameters, 2)] {
        for v in list {
            let name = v.name.get_ref();
            if names.iter().any(|(n, _)| n == name) {
                return Err(l.err_at(v.name.span().start, format!("duplicate name `{name}`")));
            }
            let valid = name
                .chars()
                .next()
                .is_some_and(|c| c.is_alphabetic() || c == '_')
                && name.chars().all(|c| c.is_alphanumeric() || c == '_');
            if !valid {
                return Err(l.err_at(v.name.span().start, format!("invalid name `{name}`")));
            }
            let s = match kind {
                0 => ocp.state(name),
                1 => ocp.control(name),
                _ => ocp.parameter(name),
            };
            let lo = v.lower.unwrap_or(f64::NEG_INFINITY);
            let hi = v.upper.unwrap_or(f64::INFINITY);
            if lo > hi {
                return Err(l.err_at(
                    v.name.span().start,
                    format!("`{name}`: lower = {lo} > upper = {hi}"),
                ));
            }
            let bounds = Bounds::new(lo, hi);
            ocp.bounds(&s, bounds);
            let end = |key: &str, e: &Spanned<toml::Value>| {
                values::end(e.get_ref(), key, name).map_err(|m| l.err_at(e.span().start, m))
            };
            if let Some(e) = &v.initial {
                ocp.initial([(&s, end("initial", e)?)]);
            }
            if let Some(e) = &v.final_ {
                ocp.final_([(&s, end("final", e)?)]);
            }
            if let Some(g) = &v.guess {
                let guess = values::guess(g.get_ref(), name)
                    .and_then(|guess| guess_within(guess, name, &bounds))
                    .map_err(|m| l.err_at(g.span().start, m))?;
                ocp.guess(&s, guess);
            }
            if let Some(sc) = v.scale {
                ocp.scale(&s, sc);
            }
            names.push((name.clone(), s.clone()));
            declared.push((name.clone(), s, kind, v.name.span().start));
        }
    }

    for d in &raw.define {
        let name = d.name.get_ref();
        if names.iter().any(|(n, _)| n == name) {
            return Err(l.err_at(d.name.span().start, format!("duplicate name `{name}`")));
        }
        let e = {
            let mut scope = FileScope {
                ocp: &mut ocp,
                names: names.clone(),
                endpoints: false,
            };
            l.expr(&d.expr, &mut scope)?
        };
        names.push((name.clone(), e));
    }

    // Dynamics: one entry per state, by name.
    let dyn_table = raw.dynamics.get_ref();
    let mut f = Vec::new();
    for (name, _, kind, at) in &declared {
        if *kind != 0 {
            continue;
        }
        let Some(value) = dyn_table.get(name) else {
            return Err(l.err_at(*at, format!("state `{name}` has no entry in [dynamics]")));
        };
        let Some(text_value) = value.as_str() else {
            return Err(l.err_at(
                raw.dynamics.span().start,
                format!("dynamics of `{name}` must be a string expression"),
            ));
        };
        // Locate the string in the file for error positions: search after the table header.
        let start = find_key_value(text, raw.dynamics.span().start, name).unwrap_or(0);
        let spanned = Spanned::new(start..start + text_value.len() + 2, text_value.to_string());
        let mut scope = FileScope {
            ocp: &mut ocp,
            names: names.clone(),
            endpoints: false,
        };
        f.push(l.expr(&spanned, &mut scope)?);
    }
    for key in dyn_table.keys() {
        if !declared.iter().any(|(n, _, k, _)| n == key && *k == 0) {
            let at = find_key_value(text, raw.dynamics.span().start, key).unwrap_or(0);
            return Err(l.err_at(at, format!("`{key}` in [dynamics] is not a state")));
        }
    }
    ocp.dynamics(&f);

    let bounds_of = |c: &RawConstraint| -> Result<Bounds, FileError> {
        let b = match (c.equal, c.lower, c.upper) {
            (Some(v), None, None) => Bounds::fixed(v),
            (Some(_), _, _) => {
                return Err(l.err_at(
                    c.expr.span().start,
                    "give either `equal` or `lower`/`upper`, not both",
                ))
            }
            (None, lo, hi) => {
                Bounds::new(lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY))
            }
        };
        if b.lo > b.hi {
            return Err(l.err_at(
                c.expr.span().start,
                format!("lower = {} > upper = {}", b.lo, b.hi),
            ));
        }
        Ok(b)
    };

    for c in &raw.constraints {
        let at = match &c.at {
            None => At::Path,
            Some(at) => values::at(at.get_ref()).map_err(|m| l.err_at(at.span().start, m))?,
        };
        let b = bounds_of(c)?;
        let e = {
            let mut scope = FileScope {
                ocp: &mut ocp,
                names: names.clone(),
                endpoints: false,
            };
            l.expr(&c.expr, &mut scope)?
        };
        let constraint = ocp.path_constraint(&e, b, at);
        if let Some(n) = &c.name {
            constraint.named(n);
        }
    }
    for c in &raw.boundary {
        if c.at.is_some() {
            return Err(l.err_at(c.expr.span().start, "boundary constraints take no `at`"));
        }
        let b = bounds_of(c)?;
        let e = {
            let mut scope = FileScope {
                ocp: &mut ocp,
                names: names.clone(),
                endpoints: true,
            };
            l.expr(&c.expr, &mut scope)?
        };
        let constraint = ocp.boundary(&e, b);
        if let Some(n) = &c.name {
            constraint.named(n);
        }
    }
    if let Some(m) = &raw.objective.mayer {
        let mut scope = FileScope {
            ocp: &mut ocp,
            names: names.clone(),
            endpoints: true,
        };
        let e = l.expr(m, &mut scope)?;
        ocp.minimize(e);
    }
    if let Some(m) = &raw.objective.lagrange {
        let mut scope = FileScope {
            ocp: &mut ocp,
            names: names.clone(),
            endpoints: false,
        };
        let e = l.expr(m, &mut scope)?;
        ocp.minimize_integral(e);
    }
    // Validate now so that model errors are reported against the file, at the key they come
    // from where the error names one.
    if let Err(e) = ocp.build() {
        let places = Places::of(&raw);
        let (line, column) = places.of_error(&e).map_or((0, 0), |at| line_col(text, at));
        return Err(FileError {
            file: file.to_string(),
            line,
            column,
            message: e.to_string(),
            model: Some(e),
        });
    }
    Ok(ProblemFile {
        ocp,
        solve: raw.solve,
    })
}

/// A guess whose values (not its interpolation) lie inside the variable's bounds.
fn guess_within(guess: Guess, name: &str, b: &Bounds) -> Result<Guess, String> {
    let values: Vec<f64> = match &guess {
        Guess::Constant(c) => vec![*c],
        Guess::Linear(a, z) => vec![*a, *z],
        Guess::Via(p) => p.iter().map(|p| p.1).collect(),
        Guess::Samples { v, .. } => v.clone(),
    };
    match values.iter().find(|&&x| x < b.lo || x > b.hi) {
        Some(x) => Err(format!(
            "the guess {x} of `{name}` is outside its bounds [{}, {}]",
            b.lo, b.hi
        )),
        None => Ok(guess),
    }
}

/// Where the things a model error can name stand in the file: variables, named constraints,
/// the costs and the times (byte offsets).
struct Places(Vec<(String, usize)>);

impl Places {
    fn of(raw: &Raw) -> Places {
        let mut p = Vec::new();
        for v in raw
            .states
            .iter()
            .chain(&raw.controls)
            .chain(&raw.parameters)
        {
            p.push((v.name.get_ref().clone(), v.name.span().start));
        }
        for (list, kind, prefix) in [
            (&raw.constraints, "path constraint", "c"),
            (&raw.boundary, "boundary constraint", "b"),
        ] {
            for (k, c) in list.iter().enumerate() {
                let name = c.name.clone().unwrap_or_else(|| format!("{prefix}{k}"));
                p.push((format!("{kind} {name}"), c.expr.span().start));
            }
        }
        for (name, at) in [
            ("Mayer cost", &raw.objective.mayer),
            ("Lagrange cost", &raw.objective.lagrange),
        ] {
            if let Some(at) = at {
                p.push((name.to_string(), at.span().start));
            }
        }
        p.push(("tf".to_string(), raw.time.tf.span().start));
        if let Some(t0) = &raw.time.t0 {
            p.push(("t0".to_string(), t0.span().start));
        }
        Places(p)
    }

    /// The place of what `e` is about: its subject ends with a known name (`initial value of
    /// x`, `the Mayer cost`, `guess of tf`), a parenthetical remark aside.
    fn of_error(&self, e: &ModelError) -> Option<usize> {
        let subject = match e {
            ModelError::InvalidGuess { variable, .. } => variable,
            ModelError::EmptyBounds { what, .. } | ModelError::NotFinite { what } => what,
            ModelError::UnknownSymbol { context, .. }
            | ModelError::TrajectoryInEndpointExpr { context, .. }
            | ModelError::TimeInEndpointExpr { context } => context,
            ModelError::FreeTimeUnbounded { which } => which,
            ModelError::TimeOrder { .. } => "tf",
            ModelError::DuplicateName(name) => name,
            _ => return None,
        };
        let subject = subject.split(" (").next().unwrap_or(subject);
        self.0
            .iter()
            .filter(|(name, _)| subject == name || subject.ends_with(&format!(" {name}")))
            .max_by_key(|(name, _)| name.len())
            .map(|&(_, at)| at)
    }
}

/// Byte offset of the value of `key = ...` at or after `from` (for error positions).
fn find_key_value(text: &str, from: usize, key: &str) -> Option<usize> {
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let end = offset + line.len();
        if end > from {
            let trimmed = line.trim_start();
            let k = trimmed
                .strip_prefix('"')
                .and_then(|r| r.strip_prefix(key))
                .and_then(|r| r.strip_prefix('"'))
                .or_else(|| trimmed.strip_prefix(key));
            if let Some(rest) = k {
                if let Some(v) = rest.trim_start().strip_prefix('=') {
                    let val = v.trim_start();
                    return Some(offset + line.len() - val.len());
                }
            }
        }
        offset = end;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const DI: &str = r#"
name = "double_integrator"
[time]
tf = { lower = 0.1, upper = 10.0, guess = 2.0 }

[[states]]
name = "x"
initial = 0.0
final = 1.0

[[states]]
name = "v"
initial = 0.0
final = 0.0

[[controls]]
name = "u"
lower = -1.0
upper = 1.0

[dynamics]
x = "v"
v = "u"

[objective]
mayer = "tf"
"#;

    #[test]
    fn loads_the_double_integrator() {
        let p = load_str(DI, "di.toml").unwrap();
        let m = p.ocp.build().unwrap();
        assert_eq!(m.states.len(), 2);
        assert_eq!(m.controls[0].bounds, Bounds::new(-1.0, 1.0));
        assert!(m.tf_kind.is_free());
    }

    fn err(text: &str) -> FileError {
        load_str(text, "bad.toml").unwrap_err()
    }

    #[test]
    fn expression_errors_point_into_the_file() {
        let e = err(&DI.replace("v = \"u\"", "v = \"u + w\""));
        assert_eq!(e.line, 23, "{e}");
        assert_eq!(e.column, 10, "{e}");
        assert!(e.message.contains("unknown name `w`"), "{e}");
        let e = err(&DI.replace("mayer = \"tf\"", "mayer = \"tf +\""));
        assert_eq!((e.line, e.column), (26, 14), "{e}");
    }

    #[test]
    fn toml_errors_have_line_and_column() {
        let e = err(&DI.replace("lower = -1.0", "lower = -1.0 x"));
        assert_eq!(e.line, 18, "{e}");
        let e = err(&DI.replace("name = \"u\"", "name = \"u\"\ncolour = 3"));
        assert_eq!(e.line, 18, "{e}");
        assert!(e.message.contains("colour"), "{e}");
    }

    #[test]
    fn special_functions_are_checked_where_they_are_used() {
        let with = |extra: &str| format!("{DI}{extra}");
        let e = err(&with("\n[[boundary]]\nexpr = \"der(x)\"\nequal = 0.0\n"));
        assert_eq!((e.line, e.column), (29, 9), "{e}");
        assert!(e.message.contains("path expression"), "{e}");
        let e = err(&with(
            "\n[[constraints]]\nexpr = \"final(x)\"\nupper = 1.0\n",
        ));
        assert!(e.message.contains("boundary constraints"), "{e}");
        let e = err(&with(
            "\n[[boundary]]\nexpr = \"final(x + v)\"\nequal = 0.0\n",
        ));
        assert!(e.message.contains("one variable name"), "{e}");
        // And used properly they load.
        let ok = with("\n[[define]]\nname = \"jerk\"\nexpr = \"der(u)\"\n\n[[constraints]]\nexpr = \"jerk\"\nequal = 0.0\nat = \"start\"\n\n[[boundary]]\nexpr = \"final(x) - initial(x)\"\nequal = 1.0\n");
        let m = load_str(&ok, "ok.toml").unwrap().ocp.build().unwrap();
        assert_eq!(m.der_vars.len(), 1);
        assert_eq!(m.boundary.len(), 1);
    }

    #[test]
    fn documented_variable_keys_load() {
        let text = DI
            .replace("initial = 0.0\nfinal = 1.0", "initial = 0.0\nfinal = [0.9, 1.1]\nguess = [0.0, 1.0]\nscale = 2.0")
            .replace("name = \"v\"\ninitial = 0.0", "name = \"v\"\nguess = { via = [[0.0, 0.0], [0.5, 1.0], [1.0, 0.0]] }\ninitial = 0.0")
            .replace("upper = 1.0\n", "upper = 1.0\nguess = 0.25\n");
        let m = load_str(&text, "keys.toml").unwrap().ocp.build().unwrap();
        let x = m.variable("x").unwrap();
        assert_eq!(x.final_, Bounds::new(0.9, 1.1));
        assert_eq!(x.guess, Some(Guess::Linear(0.0, 1.0)));
        assert_eq!(x.scale, 2.0);
        assert_eq!(
            m.variable("v").unwrap().guess,
            Some(Guess::Via(vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)]))
        );
        assert_eq!(m.variable("u").unwrap().guess, Some(Guess::Constant(0.25)));
    }

    #[test]
    fn loosely_typed_values_say_what_is_expected_at_their_line() {
        let e = err(&DI.replace(
            "tf = { lower = 0.1, upper = 10.0, guess = 2.0 }",
            "tf = { guess = 1.5 }",
        ));
        assert_eq!(e.line, 4, "{e}");
        assert!(
            e.message.contains("needs finite `lower` and `upper`"),
            "{e}"
        );
        let e = err(&DI.replace(
            "tf = { lower = 0.1, upper = 10.0, guess = 2.0 }",
            "tf = \"2\"",
        ));
        assert!(e.message.contains("not the string \"2\""), "{e}");
        let e = err(&DI.replace("final = 1.0", "final = [1.0, 2.0, 3.0]"));
        assert_eq!(e.line, 9, "{e}");
        assert!(e.message.contains("not an array of 3 values"), "{e}");
        let e = err(&DI.replace(
            "name = \"v\"\ninitial = 0.0",
            "name = \"v\"\ninitial = \"zero\"",
        ));
        assert_eq!(e.line, 13, "{e}");
        assert!(e.message.contains("`initial` of `v`"), "{e}");
        assert!(!e.message.contains("untagged"), "{e}");
    }

    #[test]
    fn guesses_outside_their_bounds_or_the_horizon_are_errors() {
        let e = err(&DI.replace("upper = 1.0\n", "upper = 1.0\nguess = 2.0\n"));
        assert_eq!(e.line, 20, "{e}");
        assert!(
            e.message
                .contains("guess 2 of `u` is outside its bounds [-1, 1]"),
            "{e}"
        );
        let e = err(&DI.replace(
            "upper = 1.0\n",
            "upper = 1.0\nguess = { via = [[0.0, 0.0], [1.5, 0.0]] }\n",
        ));
        assert!(e.message.contains("s = 1.5 is outside the horizon"), "{e}");
        // A model-level error: at the variable it names.
        assert_eq!(e.line, 17, "{e}");
    }

    #[test]
    fn model_errors_point_at_the_key_they_come_from() {
        let e = err(&DI.replace("mayer = \"tf\"", "mayer = \"x\""));
        assert_eq!(e.line, 26, "{e}");
        assert!(e.message.contains("final_value(&x)"), "{e}");
        let e = err(&DI.replace(
            "mayer = \"tf\"",
            "mayer = \"tf\"\n\n[[boundary]]\nname = \"rest\"\nexpr = \"t\"\nequal = 1.0",
        ));
        assert_eq!(e.line, 30, "{e}");
        assert!(e.message.contains("boundary constraint rest"), "{e}");
        let e = err(&DI.replace("mayer = \"tf\"", "mayer = \"tf + 1e400\""));
        assert!(e.message.contains("out of range"), "{e}");
        assert_eq!((e.line, e.column), (26, 15), "{e}");
    }

    #[test]
    fn semantic_errors_are_typed() {
        let e = err(&DI.replace("lower = -1.0", "lower = 2.0"));
        assert!(e.message.contains("lower = 2 > upper = 1"), "{e}");
        assert_eq!(e.line, 17);
        let e = err(&DI.replace("v = \"u\"\n", ""));
        assert!(e.message.contains("no entry in [dynamics]"), "{e}");
        let e = err(&DI.replace("x = \"v\"", "x = \"v\"\ny = \"v\""));
        assert!(e.message.contains("not a state"), "{e}");
        assert_eq!(e.line, 23);
        let e = err(&DI.replace("mayer = \"tf\"", "mayer = \"x\""));
        assert!(e.model.is_some(), "{e}");
    }
}
