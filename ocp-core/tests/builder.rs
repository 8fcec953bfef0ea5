//! The builder API: vector variables, per-state equations, integer bounds, point constraints,
//! fixed parameters, constraint handles, trajectory guesses.

use ocp_ad::Expr;
use ocp_core::{At, Bounds, Guess, GuessError, ModelError, Ocp};

/// A double integrator written with `ode`, integer bounds and a waypoint.
fn double_integrator() -> (Ocp, [Expr; 3]) {
    let mut ocp = Ocp::new("double_integrator");
    let [x, v] = ocp.states(["x", "v"]);
    let u = ocp.control("u");
    let tf = ocp.free_final_time(0.1..=10.0, 2.0);
    ocp.ode(&v, u.clone());
    ocp.ode(&x, v.clone());
    ocp.bounds(&u, -1..=1);
    ocp.initial([(&x, 0), (&v, 0)]);
    ocp.final_([(&x, 1.0), (&v, 0.0)]);
    ocp.minimize(tf);
    (ocp, [x, v, u])
}

#[test]
fn ode_orders_the_equations_by_state() {
    let (ocp, [_, v, u]) = double_integrator();
    let m = ocp.build().unwrap();
    assert_eq!(m.dynamics, vec![v, u]);
    assert_eq!(m.controls[0].bounds, Bounds::new(-1.0, 1.0));
    assert_eq!(m.states[0].initial, Bounds::fixed(0.0));
}

#[test]
fn a_missing_or_duplicate_equation_names_the_state() {
    let mut ocp = Ocp::new("p");
    let [x, y] = ocp.states(["x", "y"]);
    ocp.fixed_final_time(1.0);
    ocp.ode(&x, y.clone());
    let e = ocp.build().unwrap_err();
    assert_eq!(e, ModelError::MissingOde { state: "y".into() });
    assert!(e.to_string().contains("ocp.ode(&y, rhs)"), "{e}");
    ocp.ode(&y, x.clone());
    ocp.ode(&x, x.clone());
    assert_eq!(
        ocp.build().unwrap_err(),
        ModelError::DuplicateOde { state: "x".into() }
    );
    let mut ocp = Ocp::new("p");
    let x = ocp.state("x");
    let u = ocp.control("u");
    ocp.fixed_final_time(1.0);
    ocp.ode(&u, x.clone());
    assert!(matches!(
        ocp.build().unwrap_err(),
        ModelError::NotAState { name, .. } if name == "u"
    ));
    let (mut ocp, [x, v, _]) = double_integrator();
    ocp.dynamics([&v, &x]);
    assert_eq!(ocp.build().unwrap_err(), ModelError::MixedDynamics);
}

#[test]
fn state_vec_and_control_vec_name_their_entries() {
    let mut ocp = Ocp::new("arm");
    let q = ocp.state_vec("q", 3);
    let u = ocp.control_vec("u", 3);
    ocp.fixed_final_time(1.0);
    for (qi, ui) in q.iter().zip(&u) {
        ocp.ode(qi, ui.clone());
    }
    let m = ocp.build().unwrap();
    let names: Vec<&str> = m.states.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["q[0]", "q[1]", "q[2]"]);
    assert_eq!(m.controls[2].name, "u[2]");
}

#[test]
fn integer_bounds_read_as_real_ones() {
    let (mut ocp, [x, v, _]) = double_integrator();
    ocp.bounds(&x, ..=2);
    ocp.bounds(&v, 0..);
    let m = ocp.build().unwrap();
    assert_eq!(m.states[0].bounds, Bounds::new(f64::NEG_INFINITY, 2.0));
    assert_eq!(m.states[1].bounds, Bounds::new(0.0, f64::INFINITY));
}

#[test]
fn point_constraints_hold_at_their_fraction_and_the_ends_are_initial_and_final() {
    let (mut ocp, [x, v, u]) = double_integrator();
    ocp.point(0.5, &x, 0.5).named("waypoint");
    ocp.point(0.0, &(&v + &u), 0.0);
    ocp.point(1.0, &u, -1..=1);
    ocp.final_([(&(&v - &u), ..=0.0)]);
    let m = ocp.build().unwrap();
    let at: Vec<At> = m.path.iter().map(|c| c.at).collect();
    assert_eq!(at, [At::Point(0.5), At::Initial, At::Final, At::Final]);
    assert_eq!(m.path[0].name, "waypoint");
    for s in [-0.1, 1.5, f64::NAN] {
        let (mut ocp, [x, ..]) = double_integrator();
        ocp.point(s, &x, 0.5);
        let e = ocp.build().unwrap_err();
        assert!(matches!(e, ModelError::InvalidPoint { .. }), "{e}");
    }
}

#[test]
fn fixed_parameters_are_values_not_variables() {
    let (mut ocp, [x, v, u]) = double_integrator();
    let mass = ocp.fixed_parameter("mass", 2.0);
    ocp.path(&(&mass * &u), -2.0..=2.0).named("force");
    let m = ocp.build().unwrap();
    assert!(m.parameters.is_empty());
    assert_eq!(m.fixed_parameters.len(), 1);
    assert_eq!(m.fixed_parameter("mass").unwrap().value, 2.0);
    assert_eq!(m.fixed_parameter_values(), vec![2.0]);
    assert_eq!(m.path_symbols().last(), Some(&mass));
    assert_eq!(m.dynamics_symbols().last(), Some(&mass));
    assert_eq!(m.boundary_symbols().last(), Some(&mass));
    assert_eq!(m.path[0].name, "force");
    // A fixed parameter has no bounds, guess or endpoints; its value must be finite.
    let (mut ocp, _) = double_integrator();
    let mass = ocp.fixed_parameter("mass", 2.0);
    ocp.bounds(&mass, 1.0..=3.0);
    let e = ocp.build().unwrap_err();
    assert!(matches!(e, ModelError::FixedParameterMisuse { .. }), "{e}");
    assert!(e.to_string().contains("set_parameter"), "{e}");
    let (mut ocp, _) = double_integrator();
    ocp.fixed_parameter("mass", f64::NAN);
    assert!(matches!(ocp.build(), Err(ModelError::NotFinite { .. })));
    let _ = (x, v);
}

#[test]
fn a_trajectory_guess_from_arrays() {
    let (mut ocp, [x, v, _]) = double_integrator();
    let t = [0.0, 1.0, 2.0];
    ocp.guess_trajectory(&t, [(&x, vec![0.0, 0.5, 1.0]), (&v, vec![0.0, 1.0, 0.0])]);
    let m = ocp.build().unwrap();
    assert_eq!(
        m.states[0].guess,
        Some(Guess::samples(&t, &[0.0, 0.5, 1.0]))
    );
    let g = m.states[1].guess.as_ref().unwrap();
    assert_eq!(g.value(0.0, 0.5), 0.5);
    // Mismatched arrays and times that go back are typed errors naming the variable.
    let (mut ocp, [x, ..]) = double_integrator();
    ocp.guess_trajectory(&t, [(&x, [0.0, 1.0])]);
    assert_eq!(
        ocp.build().unwrap_err(),
        ModelError::InvalidGuess {
            variable: "x".into(),
            reason: GuessError::Lengths {
                abscissae: 3,
                values: 2
            }
        }
    );
    let (mut ocp, [x, ..]) = double_integrator();
    ocp.guess_trajectory(&[0.0, 2.0, 1.0], [(&x, [0.0, 1.0, 2.0])]);
    let e = ocp.build().unwrap_err();
    assert!(e.to_string().contains("entry 2 is 1 after 2"), "{e}");
}

#[test]
fn problem_files_place_constraints_by_word_or_fraction() {
    let text = r#"
name = "di"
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
[[constraints]]
name = "waypoint"
expr = "x"
equal = 0.5
at = 0.5
[[constraints]]
expr = "v + u"
upper = 1.0
at = "initial"
[[constraints]]
expr = "u"
upper = 1.0
at = "end"
"#;
    let f = ocp_core::load_str(text, "di.toml").unwrap_or_else(|e| panic!("{e}"));
    let m = f.ocp.build().unwrap();
    let at: Vec<At> = m.path.iter().map(|c| c.at).collect();
    assert_eq!(at, [At::Point(0.5), At::Initial, At::Final]);
    let bad = text.replace("at = 0.5", "at = 1.5");
    let e = ocp_core::load_str(&bad, "di.toml").unwrap_err();
    assert!(e.to_string().contains("`at = 1.5`"), "{e}");
}
