//! What `verified` checks: the dynamics (a re-simulation of the interpolated control from the
//! initial state), the final conditions, and the constraints on dense samples.

mod common;

use ocp_transcribe::{solve, SolverOptions, Transcription};

fn raw() -> SolverOptions {
    SolverOptions {
        refine: false,
        ..SolverOptions::default()
    }
}

#[test]
fn a_raw_cart_pole_at_12_points_is_solved_but_not_verified() {
    let model = common::problem("cart_pole.toml");
    let sol = solve(&model, &Transcription::chebyshev_lobatto(12), &raw()).unwrap();
    assert!(sol.status.is_success(), "{:?}", sol.status);
    let v = &sol.verification;
    assert!(!v.verified);
    // The forward simulation of the control misses the knots by far more than the tolerance.
    assert!(
        v.max_defect_resimulated > 1e-3,
        "{}",
        v.max_defect_resimulated
    );
    assert!(v.reason.contains("re-simulated"), "{}", v.reason);
    let json = ocp_transcribe::report::summary_json(&sol);
    let text = serde_json::to_value(&json).unwrap();
    assert_eq!(text["verified"], false);
    assert!(text["max_defect_resimulated"].as_f64().unwrap() > 1e-3);
    assert_eq!(text["mesh"][0]["degree"], 11);
    assert_eq!(text["mesh_history"][0]["points"], 12);
}

#[test]
fn a_smooth_problem_on_a_fine_grid_is_verified() {
    let model = common::problem("lq_smooth.toml");
    let sol = solve(&model, &Transcription::chebyshev_lobatto(20), &raw()).unwrap();
    let v = &sol.verification;
    assert!(v.verified, "{}", v.reason);
    assert!(v.max_defect_resimulated < 1e-6);
    assert!(v.reason.is_empty());
}

#[test]
fn a_tighter_mesh_tolerance_than_the_grid_reaches_is_not_verified() {
    // The brachistochrone's dynamics are nonlinear in its control: 8 points do not reproduce
    // them to 1e-9.
    let model = common::problem("brachistochrone.toml");
    let opts = SolverOptions {
        mesh_tolerance: 1e-9,
        ..raw()
    };
    let sol = solve(&model, &Transcription::chebyshev_lobatto(8), &opts).unwrap();
    assert!(sol.status.is_success());
    assert!(!sol.verification.verified);
    assert!(sol.verification.max_defect_resimulated > 1e-9);
}
