//! Writes the Hock–Schittkowski problems as JSON (expressions as infix text) for
//! `scripts/ipopt_hs.py`, which solves the same problems with CasADi's Ipopt.
//!
//! `cargo run -p tests --bin hs_export > tests/data/hs_problems.json`

use serde_json::{json, Value};
use tests::hs::problems;

/// Infinite bounds as JSON `null`.
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

fn main() {
    let out: Vec<Value> = problems()
        .iter()
        .map(|p| {
            let (x, f, g, g_l, g_u) = p.constraints();
            json!({
                "name": p.name(),
                "number": p.number,
                "vars": x.iter().map(|v| v.name().unwrap_or_default()).collect::<Vec<_>>(),
                "x0": p.x0,
                "x_l": p.x_l.iter().map(|&v| num(v)).collect::<Vec<_>>(),
                "x_u": p.x_u.iter().map(|&v| num(v)).collect::<Vec<_>>(),
                "g_l": g_l.iter().map(|&v| num(v)).collect::<Vec<_>>(),
                "g_u": g_u.iter().map(|&v| num(v)).collect::<Vec<_>>(),
                "f": f.to_string(),
                "g": g.iter().map(|e| e.to_string()).collect::<Vec<_>>(),
                "f_star": p.f_star,
            })
        })
        .collect();
    match serde_json::to_string_pretty(&out) {
        Ok(s) => println!("{s}"),
        Err(e) => eprintln!("hs_export: {e}"),
    }
}
