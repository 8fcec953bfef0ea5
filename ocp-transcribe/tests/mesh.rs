//! hp mesh refinement with the defaults of `ocp solve`: the examples with known optima end
//! verified and within 1e-6 (relative) of the analytic optimum, the bang-bang ones included.

mod common;

use ocp_transcribe::{solve, Method, SolverOptions, Transcription};

/// `ocp solve`'s defaults: hp refinement from N + 1 = 20 at mesh tolerance 1e-6.
fn refined(file: &str) -> ocp_transcribe::OcpSolution {
    let opts = SolverOptions {
        refine: true,
        adaptive_mesh: true,
        ..SolverOptions::default()
    };
    let model = common::problem(file);
    solve(&model, &Transcription::chebyshev_lobatto(20), &opts).unwrap()
}

fn assert_optimum(file: &str, optimum: f64) {
    let sol = refined(file);
    let v = &sol.verification;
    assert!(v.verified, "{file}: {}", v.reason);
    assert!(v.max_defect_resimulated <= 1e-6);
    let rel = (sol.objective - optimum).abs() / optimum.abs();
    assert!(
        rel <= 1e-6,
        "{file}: J = {} against {optimum} ({rel:.2e})",
        sol.objective
    );
    // The history ends at the returned mesh.
    let last = sol.mesh_history.last().unwrap();
    assert_eq!(last.points, sol.s.len());
    assert_eq!(sol.mesh_intervals().len(), last.intervals);
}

#[test]
fn double_integrator_reaches_tf_2() {
    assert_optimum("double_integrator.toml", 2.0);
}

#[test]
fn bryson_denham_reaches_4() {
    assert_optimum("bryson_denham.toml", 4.0);
}

#[test]
fn velocity_limited_double_integrator_reaches_2_5() {
    assert_optimum("double_integrator_vlimit.toml", 2.5);
}

#[test]
fn jerk_limited_triple_integrator_reaches_its_cube_root() {
    assert_optimum("triple_integrator_jerk.toml", 32f64.cbrt());
}

#[test]
fn jerk_limit_as_a_derivative_reaches_the_same_optimum() {
    assert_optimum("double_integrator_der.toml", 32f64.cbrt());
}

#[test]
fn brachistochrone_reaches_the_cycloid_time() {
    // phi_f = 3.5083687685 solves (phi - sin phi) / (1 - cos phi) = 2; R = 1 / (1 - cos phi_f).
    assert_optimum("brachistochrone.toml", 0.805_563_829_516_398_8);
}

#[test]
fn a_bang_bang_switch_lands_on_a_mesh_boundary() {
    let sol = refined("double_integrator.toml");
    assert_eq!(sol.method, Method::Mesh);
    let mid = 0.5 * sol.tf;
    let nearest = sol
        .mesh_intervals()
        .iter()
        .map(|iv| (iv.t0 - mid).abs())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-5, "{nearest}");
}

#[test]
fn the_refined_cart_pole_is_verified() {
    let sol = refined("cart_pole.toml");
    assert!(sol.verification.verified, "{}", sol.verification.reason);
    assert!(sol.mesh_history.len() > 1);
}

#[test]
fn a_spent_mesh_budget_is_reported() {
    let opts = SolverOptions {
        refine: true,
        adaptive_mesh: true,
        max_meshes: 1,
        ..SolverOptions::default()
    };
    let model = common::problem("cart_pole.toml");
    let sol = solve(&model, &Transcription::chebyshev_lobatto(12), &opts).unwrap();
    assert!(!sol.verification.verified);
    assert!(
        sol.verification.reason.contains("mesh budget"),
        "{}",
        sol.verification.reason
    );
    assert_eq!(sol.mesh_history.len(), 2);
}
