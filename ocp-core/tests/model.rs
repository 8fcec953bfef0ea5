//! Model validation: every mistake is a typed error that names the problem.

use ocp_ad::Expr;
use ocp_core::{load, load_str, Guess, ModelError, Ocp};

fn double_integrator() -> (Ocp, [Expr; 3]) {
    let mut ocp = Ocp::new("double_integrator");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let tf = ocp.free_final_time(0.1..=10.0, 2.0);
    ocp.dynamics([&v, &u]);
    ocp.bounds(&u, -1.0..=1.0);
    ocp.initial([(&x, 0.0), (&v, 0.0)]);
    ocp.final_([(&x, 1.0), (&v, 0.0)]);
    ocp.minimize(tf);
    (ocp, [x, v, u])
}

#[test]
fn the_double_integrator_builds() {
    let (ocp, _) = double_integrator();
    let m = ocp.build().unwrap();
    assert_eq!((m.states.len(), m.controls.len()), (2, 1));
    assert_eq!(m.states[0].initial.lo, 0.0);
    assert_eq!(m.states[0].final_.hi, 1.0);
}

#[test]
fn unknown_symbol_is_named() {
    let (mut ocp, [_, v, _]) = double_integrator();
    let stranger = Expr::symbol("stranger");
    ocp.dynamics([&v, &stranger]);
    match ocp.build() {
        Err(ModelError::UnknownSymbol { context, detail }) => {
            assert_eq!(context, "dynamics");
            assert!(detail.contains("stranger"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_state_in_the_mayer_cost_is_rejected_with_the_fix() {
    let (mut ocp, [x, ..]) = double_integrator();
    ocp.minimize(x.clone());
    let e = ocp.build().unwrap_err();
    assert_eq!(
        e,
        ModelError::TrajectoryInEndpointExpr {
            context: "the Mayer cost".into(),
            variable: "x".into()
        }
    );
    let msg = e.to_string();
    assert!(
        msg.contains("final_value(&x)") && msg.contains("initial_value(&x)"),
        "{msg}"
    );
    // The same slip in a boundary constraint, and `t` where `tf` is meant.
    let (mut ocp, [_, v, _]) = double_integrator();
    ocp.boundary(&v, 0.0).named("rest");
    let msg = ocp.build().unwrap_err().to_string();
    assert!(
        msg.contains("boundary constraint rest") && msg.contains("final_value(&v)"),
        "{msg}"
    );
    let (mut ocp, _) = double_integrator();
    let t = ocp.time();
    ocp.minimize(t);
    let msg = ocp.build().unwrap_err().to_string();
    assert!(msg.contains("final_time()"), "{msg}");
}

#[test]
fn dynamics_of_wrong_length() {
    let (mut ocp, [_, v, _]) = double_integrator();
    ocp.dynamics([&v]);
    assert_eq!(
        ocp.build().unwrap_err(),
        ModelError::DynamicsLength {
            expected: 2,
            got: 1
        }
    );
}

#[test]
fn empty_bounds() {
    let (mut ocp, [_, _, u]) = double_integrator();
    ocp.bounds(&u, 1.0..=-1.0);
    match ocp.build() {
        Err(ModelError::EmptyBounds { what, lo, hi }) => {
            assert_eq!((what.as_str(), lo, hi), ("u", 1.0, -1.0));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn free_time_without_bounds() {
    let (mut ocp, _) = double_integrator();
    ocp.free_final_time(0.1.., 2.0);
    assert_eq!(
        ocp.build().unwrap_err(),
        ModelError::FreeTimeUnbounded { which: "tf".into() }
    );
}

#[test]
fn nan_constants() {
    let (mut ocp, [x, ..]) = double_integrator();
    ocp.bounds(&x, f64::NAN..=1.0);
    assert!(matches!(ocp.build(), Err(ModelError::NotFinite { .. })));
    let (mut ocp, [x, ..]) = double_integrator();
    ocp.guess(&x, Guess::Constant(f64::NAN));
    assert!(matches!(ocp.build(), Err(ModelError::InvalidGuess { .. })));
    let (mut ocp, _) = double_integrator();
    ocp.fixed_final_time(f64::NAN);
    assert!(matches!(ocp.build(), Err(ModelError::NotFinite { .. })));
}

#[test]
fn bounds_on_an_expression_is_an_error() {
    let (mut ocp, [x, v, _]) = double_integrator();
    ocp.bounds(&(&x + &v), 0.0..=1.0);
    assert!(matches!(ocp.build(), Err(ModelError::NotAVariable { .. })));
}

#[test]
fn duplicate_and_reserved_names() {
    let (mut ocp, _) = double_integrator();
    ocp.state("x");
    assert_eq!(
        ocp.build().unwrap_err(),
        ModelError::DuplicateName("x".into())
    );
    let mut ocp = Ocp::new("p");
    ocp.state("tf");
    assert!(matches!(ocp.build(), Err(ModelError::DuplicateName(_))));
}

#[test]
fn time_order() {
    let (mut ocp, _) = double_integrator();
    ocp.fixed_initial_time(20.0);
    assert!(matches!(ocp.build(), Err(ModelError::TimeOrder { .. })));
}

#[test]
fn derivatives_in_dynamics_are_rejected() {
    let (mut ocp, [_, v, u]) = double_integrator();
    let du = ocp.der(&u);
    ocp.dynamics([&v, &du]);
    assert!(matches!(ocp.build(), Err(ModelError::UnknownSymbol { .. })));
}

#[test]
fn der_is_shared_and_usable_everywhere_a_path_symbol_is() {
    let (mut ocp, [_, v, u]) = double_integrator();
    let j = ocp.der(&u);
    assert_eq!(ocp.der(&u), j);
    let jj = ocp.der(&(&j * &v));
    ocp.path(&(&jj + &j), -1.0..=1.0);
    ocp.bounds(&j, -2.0..=2.0);
    ocp.initial([(&j, 0.0)]);
    ocp.minimize_integral(j.square());
    let m = ocp.build().unwrap();
    assert_eq!(m.der_vars.len(), 2);
    assert_eq!(m.der_vars[0].initial.hi, 0.0);
}

#[test]
fn every_example_problem_file_loads() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/problems");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let f = load(&p).unwrap_or_else(|e| panic!("{e}"));
            f.ocp.build().unwrap();
            n += 1;
        }
    }
    assert!(n >= 6);
}

#[test]
fn file_errors_name_file_line_and_column() {
    let text =
        "name = \"x\"\n[time]\ntf = 1.0\n[[states]]\nname = \"x\"\n[dynamics]\nx = \"sin(x\"\n";
    let e = load_str(text, "p.toml").unwrap_err();
    assert_eq!(e.file, "p.toml");
    assert_eq!((e.line, e.column), (7, 11), "{e}");
    assert!(e.to_string().starts_with("p.toml:7:11:"), "{e}");
    let e = load_str("[time\n", "q.toml").unwrap_err();
    assert_eq!(e.line, 1, "{e}");
}
