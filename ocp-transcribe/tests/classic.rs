//! Classic optimal control problems against their known optima, for every transcription.

mod common;

use common::{double_integrator, problem as model, DoubleIntegrator};
use ocp_core::{Model, Ocp};
use ocp_transcribe::{solve, Method, OcpSolution, SolverOptions, Transcription};

fn run(m: &Model, tr: Transcription) -> OcpSolution {
    let sol = solve(m, &tr, &SolverOptions::default()).unwrap();
    assert!(
        sol.status.is_success(),
        "{} {:?}: {:?} after {} iterations",
        m.name,
        tr.method,
        sol.status,
        sol.iterations
    );
    sol
}

const ALL: [(Method, usize); 3] = [
    (Method::ChebyshevLobatto, 24),
    (Method::Trapezoidal, 61),
    (Method::HermiteSimpson, 31),
];

fn tr(method: Method, knots: usize) -> Transcription {
    Transcription { method, knots }
}

/// Solves `m` with every transcription of [`ALL`] and checks its `tf` against `exact`.
fn tf_on_all(m: &Model, exact: f64, tol: f64) {
    for (method, knots) in ALL {
        let sol = run(m, tr(method, knots));
        assert!(
            (sol.tf - exact).abs() < tol,
            "{method:?}: tf = {} vs {exact}",
            sol.tf
        );
    }
}

#[test]
fn minimum_time_double_integrator() {
    // Rest to rest over d = 1 with |u| <= 1: tf = 2 sqrt(d) = 2.
    let m = model("double_integrator.toml");
    for (method, knots) in ALL {
        let sol = run(&m, tr(method, knots));
        assert!((sol.tf - 2.0).abs() < 2e-2, "{method:?}: tf = {}", sol.tf);
        assert!(sol.verification.max_violation_knots < 1e-6);
    }
}

#[test]
fn bryson_denham_with_active_state_constraint() {
    // J* = 4 / (9 l) = 4 at l = 1/9.
    let m = model("bryson_denham.toml");
    for (method, knots) in ALL {
        let sol = run(&m, tr(method, knots));
        assert!(
            (sol.objective - 4.0).abs() < 2e-2,
            "{method:?}: J = {}",
            sol.objective
        );
        // The bound is active: x touches 1/9 at the knots.
        let xmax = sol.states[0]
            .values
            .iter()
            .cloned()
            .fold(f64::MIN, f64::max);
        assert!(
            (xmax - 1.0 / 9.0).abs() < 1e-6,
            "{method:?}: max x = {xmax}"
        );
    }
}

#[test]
fn velocity_limited_double_integrator() {
    // v <= 1/2 is active on the cruise arc: tf = 2.5.
    let m = model("double_integrator_vlimit.toml");
    for (method, knots) in ALL {
        let sol = run(&m, tr(method, knots));
        assert!((sol.tf - 2.5).abs() < 2e-2, "{method:?}: tf = {}", sol.tf);
    }
}

fn brachistochrone_tf() -> f64 {
    // Cycloid through (2, 1): (phi - sin phi) / (1 - cos phi) = 2, R = 1 / (1 - cos phi).
    let f = |p: f64| (p - p.sin()) / (1.0 - p.cos()) - 2.0;
    let (mut a, mut b) = (0.1, 2.0 * std::f64::consts::PI - 0.01);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if f(c) > 0.0 {
            b = c;
        } else {
            a = c;
        }
    }
    let phi = 0.5 * (a + b);
    let r = 1.0 / (1.0 - phi.cos());
    phi * (r / 9.81).sqrt()
}

#[test]
fn brachistochrone() {
    let exact = brachistochrone_tf();
    assert!((exact - 0.805564).abs() < 1e-5);
    let m = model("brachistochrone.toml");
    for (method, knots) in ALL {
        let sol = run(&m, tr(method, knots));
        assert!(
            (sol.tf - exact).abs() < 1e-3,
            "{method:?}: tf = {} vs {exact}",
            sol.tf
        );
        assert!(sol.verification.defect_resimulated < 1e-2, "{method:?}");
    }
}

#[test]
fn jerk_limited_triple_integrator() {
    // Jerk +1, -1, +1 on quarters: d = T^3 / 32, T = 32^(1/3).
    tf_on_all(&model("triple_integrator_jerk.toml"), 32f64.cbrt(), 3e-2);
}

#[test]
fn jerk_limit_through_der_matches_the_triple_integrator() {
    // The control is the acceleration; der(a) is bounded and a = 0 at both ends.
    tf_on_all(&model("double_integrator_der.toml"), 32f64.cbrt(), 3e-2);
}

#[test]
fn the_builder_api_solves_the_double_integrator() {
    use ocp_transcribe::Solve;
    let sol = double_integrator("double_integrator")
        .ocp
        .solve(
            &Transcription::chebyshev_lobatto(20),
            &SolverOptions::default(),
        )
        .unwrap();
    assert!((sol.tf - 2.0).abs() < 2e-2, "tf = {}", sol.tf);
    assert!(sol.timings.total_s >= sol.timings.solve_s);
}

#[test]
fn der_of_a_nonlinear_torque_expression() {
    // A pendulum driven by its acceleration a: q'' = a, torque tau = a + sin(q). The torque rate
    // der(tau) is bounded and zero at both ends. The der values must be the time derivative of
    // the torque along the solution, for every transcription.
    let mut ocp = Ocp::new("torque_rate");
    let [q, w] = ocp.states(["q", "w"]);
    let a = ocp.control("a");
    let tf = ocp.free_final_time(0.5..=10.0, 3.0);
    ocp.dynamics([&w, &a]);
    let tau = &a + q.sin();
    let dtau = ocp.der(&tau);
    ocp.bounds(&dtau, -4.0..=4.0);
    ocp.bounds(&a, -2.0..=2.0);
    ocp.initial([(&q, 0.0), (&w, 0.0), (&dtau, 0.0)]);
    ocp.final_([(&q, 1.0), (&w, 0.0), (&dtau, 0.0)]);
    ocp.minimize(tf.clone());
    let m = ocp.build().unwrap();
    for (method, knots) in ALL {
        let sol = run(&m, tr(method, knots));
        let d = &sol.derivatives[0].values;
        assert!(
            d[0].abs() < 1e-6 && d[d.len() - 1].abs() < 1e-6,
            "{method:?}"
        );
        assert!(d.iter().all(|v| v.abs() <= 4.0 + 1e-6));
        // Compare with a central difference of tau(t) = a(t) + sin(q(t)) along the solution.
        let tau_at = |t: f64| sol.value("a", t).unwrap() + sol.value("q", t).unwrap().sin();
        let h = 1e-4 * sol.tf;
        let mut worst = 0.0f64;
        for (j, &t) in sol.times.iter().enumerate() {
            // Hermite-Simpson: at the midpoints, where the interpolant is smooth.
            let kink = method == Method::HermiteSimpson && j % 2 == 0;
            if t - h < 0.0 || t + h > sol.tf || kink {
                continue;
            }
            let fd = (tau_at(t + h) - tau_at(t - h)) / (2.0 * h);
            worst = worst.max((fd - d[j]).abs());
        }
        // Measured: 4.7e-5 (CGL), 9.1e-4 (trapezoidal), 6.7e-4 (Hermite-Simpson midpoints).
        let tol = if method == Method::ChebyshevLobatto {
            1e-3
        } else {
            1e-2
        };
        assert!(worst < tol, "{method:?}: der(tau) off by {worst}");
        assert!(sol.tf > 1.0 && sol.tf < 6.0, "{method:?}: tf = {}", sol.tf);
    }
}

#[test]
fn path_expressions_evaluate_along_the_solution() {
    let DoubleIntegrator { ocp, x, v, .. } = double_integrator("di");
    let m = ocp.build().unwrap();
    let sol = run(&m, Transcription::hermite_simpson(21));
    // Energy-like expression: x + v^2 / 2 at the knots equals the knot values.
    let e = &x + 0.5 * v.square();
    let vals = sol.evaluate(&m, &[e], &sol.times).unwrap();
    let xs = sol.values("x").unwrap();
    let vs = sol.values("v").unwrap();
    for (j, row) in vals.iter().enumerate() {
        assert!((row[0] - (xs[j] + 0.5 * vs[j] * vs[j])).abs() < 1e-6);
    }
    assert!(sol.values("nope").is_none());
}

#[test]
fn solution_json_lists_states_and_controls_in_declaration_order() {
    // Declared b, a (not alphabetical), their equations in the other order.
    let mut ocp = Ocp::new("order");
    let [b, a] = ocp.states(["b", "a"]);
    let [w, c] = ocp.controls(["w", "c"]);
    ocp.fixed_final_time(1.0);
    ocp.ode(&a, c.clone());
    ocp.ode(&b, &a + &w);
    ocp.initial([(&b, 0.0), (&a, 0.0)]);
    ocp.final_([(&b, 1.0)]);
    ocp.minimize_integral(w.square() + c.square());
    let sol = run(&ocp.build().unwrap(), Transcription::chebyshev_lobatto(8));
    let names = |ts: &[ocp_transcribe::solution::Trajectory]| -> Vec<String> {
        ts.iter().map(|t| t.name.clone()).collect()
    };
    assert_eq!(names(&sol.states), ["b", "a"]);
    assert_eq!(names(&sol.controls), ["w", "c"]);
    let text = sol.to_json().unwrap();
    let at = |key: &str| text.find(&format!("\"name\": \"{key}\"")).unwrap();
    assert!(at("b") < at("a") && at("a") < at("w") && at("w") < at("c"));
}
