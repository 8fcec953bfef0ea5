//! The loosely typed values of a problem file (a number or a table, a number or a pair, a word
//! or a fraction), read with messages that say what was found and what is expected.

use toml::Value;

use crate::bounds::Bounds;
use crate::guess::Guess;
use crate::model::{At, Time};

/// What a value is, for messages: "the string \"2\"", "an array of 3 values", ...
fn found(v: &Value) -> String {
    match v {
        Value::String(s) => format!("the string \"{s}\""),
        Value::Integer(i) => format!("the integer {i}"),
        Value::Float(f) => format!("the number {f}"),
        Value::Boolean(b) => format!("the boolean {b}"),
        Value::Datetime(d) => format!("the date {d}"),
        Value::Array(a) => format!("an array of {} values", a.len()),
        Value::Table(_) => "a table".to_string(),
    }
}

/// A number (TOML integers count).
fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// A pair of numbers `[a, b]`.
fn pair(v: &Value) -> Option<[f64; 2]> {
    match v.as_array()?.as_slice() {
        [a, b] => Some([number(a)?, number(b)?]),
        _ => None,
    }
}

/// `t0` or `tf`: a number (fixed) or `{ lower, upper, guess }` (free).
pub(super) fn time(v: &Value, which: &str) -> Result<Time, String> {
    let example = format!("{which} = {{ lower = 0.1, upper = 10.0, guess = 1.5 }}");
    if let Some(t) = number(v) {
        return Ok(Time::Fixed(t));
    }
    let Some(table) = v.as_table() else {
        return Err(format!(
            "`{which}` must be a number (fixed) or a table (free, e.g. {example}), not {}",
            found(v)
        ));
    };
    if let Some(k) = table
        .keys()
        .find(|k| !["lower", "upper", "guess"].contains(&k.as_str()))
    {
        return Err(format!(
            "unknown key `{k}` in `{which}`: a free time has `lower`, `upper` and `guess`"
        ));
    }
    let entry = |key: &str| -> Result<Option<f64>, String> {
        table
            .get(key)
            .map(|x| {
                number(x).ok_or_else(|| {
                    format!("`{key}` of `{which}` must be a number, not {}", found(x))
                })
            })
            .transpose()
    };
    let (Some(lower), Some(upper)) = (entry("lower")?, entry("upper")?) else {
        return Err(format!(
            "a free `{which}` needs finite `lower` and `upper` bounds, e.g. {example}"
        ));
    };
    if lower > upper {
        return Err(format!("`{which}`: lower = {lower} > upper = {upper}"));
    }
    Ok(Time::Free {
        bounds: Bounds::new(lower, upper),
        guess: entry("guess")?.unwrap_or(0.5 * (lower + upper)),
    })
}

/// `initial` or `final` of a variable: a number or `[lower, upper]`.
pub(super) fn end(v: &Value, key: &str, name: &str) -> Result<Bounds, String> {
    if let Some(x) = number(v) {
        return Ok(Bounds::fixed(x));
    }
    match pair(v) {
        Some([a, b]) if a <= b => Ok(Bounds::new(a, b)),
        Some([a, b]) => Err(format!("`{key}` of `{name}`: lower = {a} > upper = {b}")),
        None => Err(format!(
            "`{key}` of `{name}` must be a number or a pair [lower, upper], not {}",
            found(v)
        )),
    }
}

/// `guess` of a variable: a number, `[initial, final]` or `{ via = [[s, value], ...] }`.
pub(super) fn guess(v: &Value, name: &str) -> Result<Guess, String> {
    let expected = "a number, a pair [initial, final] or { via = [[s, value], ...] } with s in \
                    [0, 1]";
    if let Some(x) = number(v) {
        return Ok(Guess::Constant(x));
    }
    if let Some([a, b]) = pair(v) {
        return Ok(Guess::Linear(a, b));
    }
    let via = v
        .as_table()
        .filter(|t| t.len() == 1)
        .and_then(|t| t.get("via"))
        .and_then(Value::as_array);
    let points: Option<Vec<(f64, f64)>> =
        via.and_then(|ps| ps.iter().map(|p| pair(p).map(|[s, x]| (s, x))).collect());
    points
        .map(Guess::Via)
        .ok_or_else(|| format!("`guess` of `{name}` must be {expected}, not {}", found(v)))
}

/// `at` of a constraint: "path", "initial", "final" (or the older "start", "end"), or the
/// fraction of the horizon in `[0, 1]`.
pub(super) fn at(v: &Value) -> Result<At, String> {
    let expected = "\"path\", \"initial\", \"final\" or a fraction of the horizon in [0, 1]";
    if let Some(s) = number(v) {
        return match s {
            0.0 => Ok(At::Initial),
            1.0 => Ok(At::Final),
            s if s > 0.0 && s < 1.0 => Ok(At::Point(s)),
            s => Err(format!(
                "`at = {s}`: a fraction of the horizon must lie in [0, 1]"
            )),
        };
    }
    match v.as_str() {
        Some("path") => Ok(At::Path),
        Some("initial" | "start") => Ok(At::Initial),
        Some("final" | "end") => Ok(At::Final),
        _ => Err(format!("`at` must be {expected}, not {}", found(v))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> Value {
        let t: toml::Table = toml::from_str(&format!("v = {text}")).unwrap();
        t["v"].clone()
    }

    #[test]
    fn messages_say_what_was_found_and_what_is_expected() {
        let e = time(&value("{ guess = 1.5 }"), "tf").unwrap_err();
        assert!(e.contains("needs finite `lower` and `upper`"), "{e}");
        let e = time(&value("\"2\""), "tf").unwrap_err();
        assert!(
            e.contains("not the string \"2\"") && e.contains("a number (fixed)"),
            "{e}"
        );
        let e = end(&value("[1.0, 2.0, 3.0]"), "final", "x").unwrap_err();
        assert!(
            e.contains("a pair [lower, upper], not an array of 3 values"),
            "{e}"
        );
        let e = end(&value("\"zero\""), "initial", "x").unwrap_err();
        assert!(
            e.contains("`initial` of `x`") && e.contains("\"zero\""),
            "{e}"
        );
        let e = guess(&value("{ via = [[0.0, 1.0], [1.0]] }"), "x").unwrap_err();
        assert!(e.contains("{ via = [[s, value], ...] }"), "{e}");
        let e = at(&value("\"middle\"")).unwrap_err();
        assert!(e.contains("\"initial\""), "{e}");
    }

    #[test]
    fn good_values_read_as_documented() {
        assert_eq!(time(&value("2"), "tf"), Ok(Time::Fixed(2.0)));
        assert_eq!(
            time(&value("{ lower = 1, upper = 3 }"), "tf"),
            Ok(Time::Free {
                bounds: Bounds::new(1.0, 3.0),
                guess: 2.0
            })
        );
        assert_eq!(
            end(&value("[0, 1]"), "final", "x"),
            Ok(Bounds::new(0.0, 1.0))
        );
        assert_eq!(guess(&value("[0, 1]"), "x"), Ok(Guess::Linear(0.0, 1.0)));
        assert_eq!(at(&value("0.25")), Ok(At::Point(0.25)));
        assert_eq!(at(&value("\"end\"")), Ok(At::Final));
    }
}
