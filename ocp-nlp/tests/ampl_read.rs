//! The .nl reader against Pyomo: every fixture, text and binary, evaluates to the values Pyomo
//! computed for the same model (scripts/pyomo_fixtures.py), and both encodings give the same
//! problem.

use std::path::PathBuf;

use ocp_ad::Function;
use ocp_nlp::ampl::{read_nl_file, NlModel, ObjectiveSense, ReadOptions};
use serde_json::Value;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nl")
        .join(name)
}

fn expected() -> Value {
    let text = std::fs::read_to_string(data("expected.json")).expect("expected.json");
    serde_json::from_str(&text).expect("valid JSON")
}

const FIXTURES: [&str; 10] = [
    "hs071",
    "hs071_max",
    "hs035",
    "hs100",
    "hs106",
    "hs113",
    "opcodes",
    "rosen_chain",
    "circle_points",
    "circle_small",
];

fn read(name: &str, binary: bool) -> NlModel {
    let file = if binary {
        format!("{name}.bin.nl")
    } else {
        format!("{name}.nl")
    };
    read_nl_file(&data(&file), &ReadOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-10 * (1.0 + a.abs().max(b.abs()))
}

/// f and g - bound at the recorded points match Pyomo's own evaluation.
fn check_against_pyomo(name: &str, model: &NlModel, exp: &Value) {
    assert_eq!(model.n(), exp["n"].as_u64().unwrap() as usize, "{name}: n");
    assert_eq!(model.m(), exp["m"].as_u64().unwrap() as usize, "{name}: m");
    let sense = if exp["sense"] == "max" {
        ObjectiveSense::Maximize
    } else {
        ObjectiveSense::Minimize
    };
    assert_eq!(model.objectives[0].sense, sense, "{name}: sense");
    let mut outs = vec![model.objectives[0].expr.clone()];
    outs.extend(model.constraints.iter().cloned());
    let fun = Function::new(name, &model.x, &outs).expect("compiles");
    for (k, p) in exp["points"].as_array().unwrap().iter().enumerate() {
        let x = floats(&p["x"]);
        let v = fun.eval(&x).expect("evaluates");
        let f = p["f"].as_f64().unwrap();
        assert!(
            close(v[0], f),
            "{name} point {k}: f = {} vs Pyomo {f}",
            v[0]
        );
        for (i, g) in floats(&p["g_minus_bound"]).iter().enumerate() {
            let b = if model.g_lower[i].is_finite() {
                model.g_lower[i]
            } else {
                model.g_upper[i]
            };
            let ours = v[1 + i] - b;
            assert!(
                close(ours, *g),
                "{name} point {k}: g{i} - bound = {ours} vs Pyomo {g}"
            );
        }
    }
    // The starting point is the first recorded point (Pyomo's initial values).
    let x0 = floats(&exp["points"][0]["x"]);
    assert_eq!(model.x0, x0, "{name}: x0");
}

#[test]
fn every_fixture_evaluates_as_in_pyomo_text_and_binary() {
    let exp = expected();
    for name in FIXTURES {
        for binary in [false, true] {
            let model = read(name, binary);
            check_against_pyomo(name, &model, &exp[name]);
        }
    }
}

#[test]
fn text_and_binary_give_identical_problems() {
    for name in FIXTURES {
        let t = read(name, false);
        let b = read(name, true);
        assert_eq!(t.header.n_vars, b.header.n_vars);
        assert_eq!(t.header.nzc, b.header.nzc);
        assert_eq!(t.x_lower, b.x_lower, "{name}");
        assert_eq!(t.x_upper, b.x_upper, "{name}");
        assert_eq!(t.g_lower, b.g_lower, "{name}");
        assert_eq!(t.g_upper, b.g_upper, "{name}");
        assert_eq!(t.x0, b.x0, "{name}");
        assert_eq!(t.defined.len(), b.defined.len(), "{name}");
        // Same symbol names on both sides, so structurally equal expressions print alike when
        // each is read on a fresh thread (a fresh interner: same node creation order).
        let show = |binary: bool| {
            std::thread::spawn(move || {
                let m = read(name, binary);
                let mut s: Vec<String> = m.objectives.iter().map(|o| o.expr.to_string()).collect();
                s.extend(m.constraints.iter().map(|g| g.to_string()));
                s
            })
            .join()
            .unwrap()
        };
        if t.n() < 100 {
            assert_eq!(show(false), show(true), "{name}: expressions differ");
        }
        // And the derivative structure agrees.
        let fun = |m: &NlModel| {
            let mut outs = vec![m.objectives[0].expr.clone()];
            outs.extend(m.constraints.iter().cloned());
            Function::new(name, &m.x, &outs).unwrap()
        };
        let (ft, fb) = (fun(&t), fun(&b));
        assert_eq!(
            ft.jacobian().unwrap().pattern,
            fb.jacobian().unwrap().pattern,
            "{name}"
        );
        assert_eq!(
            ft.hessian_of_weighted_sum().unwrap().pattern,
            fb.hessian_of_weighted_sum().unwrap().pattern,
            "{name}"
        );
    }
}

#[test]
fn defined_variables_are_shared_subexpressions() {
    let m = read("circle_points", false);
    assert_eq!(m.defined.len(), 500);
    // Constraint i is r2[i] == 1: its body is the defined variable itself (same node).
    for i in [0, 17, 499] {
        assert_eq!(m.constraints[i], m.defined[i]);
    }
    // The whole model is a DAG: far fewer nodes than the printed tree would have.
    let mut roots = m.constraints.clone();
    roots.push(m.objectives[0].expr.clone());
    let nodes = ocp_ad::Expr::dag_size(&roots);
    assert!(nodes < 20 * 1000, "{nodes} nodes");
}

#[test]
fn jacobian_sparsity_matches_the_k_segment() {
    // The file's k segment lists per-column Jacobian counts; ocp-ad's structural pattern of the
    // constraints must have exactly as many entries (Pyomo lists each variable of a row once).
    for name in [
        "hs071",
        "hs100",
        "hs106",
        "hs113",
        "opcodes",
        "circle_points",
    ] {
        let m = read(name, false);
        let g = Function::new(name, &m.x, &m.constraints).unwrap();
        let jac = g.jacobian().unwrap();
        assert_eq!(jac.pattern.nnz(), m.header.nzc, "{name}");
    }
}

#[test]
fn crlf_line_ends_and_short_header_lines_read_alike() {
    let text = std::fs::read_to_string(data("hs071.nl")).unwrap();
    // AMPL itself writes header line 3 with two numbers only.
    let variant = text
        .replacen(" 2 1 0 0 0 0\t#", " 2 1\t#", 1)
        .replace('\n', "\r\n");
    let a = read("hs071", false);
    let b = ocp_nlp::ampl::read_nl(variant.as_bytes(), &ReadOptions::default()).unwrap();
    assert_eq!(a.x_lower, b.x_lower);
    assert_eq!(a.g_upper, b.g_upper);
    assert_eq!(a.x0, b.x0);
    let outs = |m: &NlModel| {
        let mut o = vec![m.objectives[0].expr.clone()];
        o.extend(m.constraints.iter().cloned());
        Function::new("f", &m.x, &o)
            .unwrap()
            .eval(&[1.5, 2.5, 3.5, 4.5])
            .unwrap()
    };
    assert_eq!(outs(&a), outs(&b));
}
