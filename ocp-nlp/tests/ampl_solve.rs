//! Every fixture solved to its known optimum (Hock-Schittkowski's published values, optima
//! known by construction for the larger models), from the .nl file's own starting point, text
//! and binary; the duals mapped back satisfy AMPL's stationarity convention.

use std::path::PathBuf;

use ocp_ad::Function;
use ocp_nlp::ampl::{read_nl_file, NlModel, ReadOptions};
use ocp_nlp::{Algorithm, Options, Status};
use serde_json::Value;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/nl")
        .join(name)
}

fn f_opt(name: &str) -> f64 {
    let text = std::fs::read_to_string(data("expected.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    v[name]["f_opt"].as_f64().unwrap()
}

fn read(file: &str) -> NlModel {
    read_nl_file(&data(file), &ReadOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn solve_file(file: &str, algorithm: Algorithm) -> (NlModel, ocp_nlp::Solution) {
    let model = read(file);
    let mut nlp = model.to_nlp(1).unwrap();
    let opts = Options {
        algorithm,
        ..Options::default()
    };
    let sol = ocp_nlp::solve(&mut nlp, &opts).unwrap();
    (model, sol)
}

fn check_optimum(name: &str, file: &str, algorithm: Algorithm, rtol: f64) -> usize {
    let (model, sol) = solve_file(file, algorithm);
    assert_eq!(sol.status, Status::Solved, "{file} ({algorithm:?})");
    let f = model.ampl_objective(1, &sol);
    let want = f_opt(name);
    assert!(
        (f - want).abs() <= rtol * (1.0 + want.abs()),
        "{file} ({algorithm:?}): f = {f}, known optimum {want}"
    );
    sol.stats.iterations
}

const HS: [&str; 6] = ["hs071", "hs071_max", "hs035", "hs100", "hs106", "hs113"];

#[test]
fn hock_schittkowski_fixtures_reach_their_published_optima() {
    for name in HS.into_iter().filter(|&n| n != "hs106") {
        for file in [format!("{name}.nl"), format!("{name}.bin.nl")] {
            let it = check_optimum(name, &file, Algorithm::InteriorPoint, 1e-7);
            eprintln!("{file}: ipm {it} iterations");
        }
    }
}

/// HS106 as every .nl writer states it, with the constants moved from the bodies into the
/// bounds (`x3 x8 - x3 x5 + 2500 x5 >= 1250000`). The interior-point solver measures the
/// constraint violation against the relaxed bounds (as Ipopt does) and solves it.
#[test]
fn hs106_with_the_interior_point() {
    for file in ["hs106.nl", "hs106.bin.nl"] {
        check_optimum("hs106", file, Algorithm::InteriorPoint, 1e-7);
    }
}

/// The same file with the SQP solver. Its QPs have rows with coefficients 5e3 and
/// right-hand sides 1e5 next to rows of 2.5e-3; clarabel stalled on them until the SQP
/// scaled each QP row to unit max-norm (`sqp/qp.rs`).
#[test]
fn hs106_with_sqp() {
    for file in ["hs106.nl", "hs106.bin.nl"] {
        check_optimum("hs106", file, Algorithm::Sqp, 1e-7);
    }
}

#[test]
fn hock_schittkowski_fixtures_with_sqp() {
    for name in HS.into_iter().filter(|&n| n != "hs106") {
        let file = format!("{name}.nl");
        let it = check_optimum(name, &file, Algorithm::Sqp, 1e-7);
        eprintln!("{file}: sqp {it} iterations");
    }
}

#[test]
fn larger_fixtures_with_sqp() {
    for name in ["opcodes", "circle_points"] {
        let file = format!("{name}.bin.nl");
        let it = check_optimum(name, &file, Algorithm::Sqp, 1e-7);
        eprintln!("{file}: sqp {it} iterations");
    }
}

#[test]
fn larger_fixtures_reach_their_constructed_optima() {
    for name in ["opcodes", "circle_points", "circle_small"] {
        for file in [format!("{name}.nl"), format!("{name}.bin.nl")] {
            let it = check_optimum(name, &file, Algorithm::InteriorPoint, 1e-7);
            eprintln!("{file}: ipm {it} iterations");
        }
    }
    // The largest fixture (n = 2000, 3998 defined variables) once: its binary twin is the
    // same problem (ampl_read.rs).
    let it = check_optimum(
        "rosen_chain",
        "rosen_chain.nl",
        Algorithm::InteriorPoint,
        1e-7,
    );
    eprintln!("rosen_chain.nl: ipm {it} iterations");
}

/// At a solution, `∇f = Σ y_i ∇g_i + z_L - z_U` with AMPL's duals `y` and the bound
/// multipliers, for a minimisation and for the same problem as a maximisation.
#[test]
fn duals_follow_the_ampl_convention() {
    for (file, sign) in [("hs071.nl", 1.0), ("hs071_max.nl", -1.0)] {
        let (model, sol) = solve_file(file, Algorithm::InteriorPoint);
        let y = model.ampl_duals(1, &sol);
        let f = &model.objectives[0].expr;
        let grad_f = ocp_ad::gradient(f, &model.x);
        let gf = Function::new("gf", &model.x, &grad_f)
            .unwrap()
            .eval(&sol.x)
            .unwrap();
        let jac = Function::new("g", &model.x, &model.constraints)
            .unwrap()
            .jacobian()
            .unwrap();
        let jv = jac.eval_dense(&sol.x).unwrap();
        for j in 0..model.n() {
            // Bound multipliers of the minimised problem (sign * f).
            let zb = sign * (sol.z_l[j] - sol.z_u[j]);
            let r = gf[j] - (0..model.m()).map(|i| y[i] * jv[i][j]).sum::<f64>() - zb;
            assert!(r.abs() < 1e-6, "{file}: stationarity residual {r} at x{j}");
        }
        // HS71's multipliers (Ipopt reports lambda = (-0.55229, 0.16147) for the minimisation).
        let expect = [0.552_293_66 * sign, -0.161_468_56 * sign];
        for i in 0..2 {
            assert!((y[i] - expect[i]).abs() < 1e-6, "{file}: y{i} = {}", y[i]);
        }
    }
}

/// The regression guard for the HS106 failure above: the same problem with the constants in
/// the bodies (scripts/pyomo_fixtures.py `constants_into_bodies`) is solved by the
/// interior-point solver. First check it is the same problem: `g - bound` agrees with Pyomo's
/// values recorded for hs106.
#[test]
fn hs106_with_constants_in_the_bodies() {
    let text = std::fs::read_to_string(data("expected.json")).unwrap();
    let exp: Value = serde_json::from_str(&text).unwrap();
    let m = read("hs106_body_constants.nl");
    let mut outs = vec![m.objectives[0].expr.clone()];
    outs.extend(m.constraints.iter().cloned());
    let fun = Function::new("hs106", &m.x, &outs).unwrap();
    for p in exp["hs106"]["points"].as_array().unwrap() {
        let x: Vec<f64> = p["x"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let v = fun.eval(&x).unwrap();
        for (i, g) in p["g_minus_bound"].as_array().unwrap().iter().enumerate() {
            let (ours, want) = (v[1 + i] - m.g_lower[i], g.as_f64().unwrap());
            assert!(
                (ours - want).abs() <= 1e-9 * (1.0 + want.abs()),
                "g{i}: {ours} vs {want}"
            );
        }
    }
    assert!(m.g_lower.iter().all(|&l| l == 0.0));
    let it = check_optimum(
        "hs106",
        "hs106_body_constants.nl",
        Algorithm::InteriorPoint,
        1e-7,
    );
    eprintln!("hs106_body_constants.nl: ipm {it} iterations");
}

/// `objno = 0` (AMPL's "no objective") gives the feasibility problem; an objective number past
/// the file's is an error naming the count.
#[test]
fn objno_zero_is_a_feasibility_problem() {
    let m = read("hs071.nl");
    let mut nlp = m.to_nlp(0).unwrap();
    let sol = ocp_nlp::solve(&mut nlp, &Options::default()).unwrap();
    assert_eq!(sol.status, Status::Solved);
    assert_eq!(sol.objective, 0.0);
    assert!(
        sol.g[0] >= 25.0 - 1e-7 && (sol.g[1] - 40.0).abs() < 1e-7,
        "{:?}",
        sol.g
    );
    let e = m.to_nlp(2).unwrap_err();
    assert!(e.to_string().contains("1 objectives"), "{e}");
}
