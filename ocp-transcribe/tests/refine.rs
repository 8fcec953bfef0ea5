//! Verification, check points and the refinement loop; solutions as JSON and warm starts.

mod common;

use common::problem as model;
use ocp_transcribe::{
    solve, solve_warm, Method, OcpSolution, SolutionError, SolverOptions, Transcription,
};

/// The refinement loop with a dense tolerance of 1e-3, the other options their defaults.
fn refining() -> SolverOptions {
    SolverOptions {
        refine: true,
        tolerance: 1e-3,
        ..SolverOptions::default()
    }
}

#[test]
fn bang_bang_jerk_overshoots_between_knots_and_refinement_cures_it() {
    let m = model("double_integrator_der.toml");
    let tr = Transcription::chebyshev_lobatto(20);
    let plain = solve(&m, &tr, &SolverOptions::default()).unwrap();
    assert!(plain.status.is_success());
    // Every knot satisfies |jerk| <= 1, yet the interpolant overshoots by tens of percent.
    assert!(plain.verification.max_violation_knots < 1e-6);
    assert!(
        plain.verification.max_violation_dense > 0.1,
        "{:?}",
        plain.verification
    );
    let opts = refining();
    let refined = solve(&m, &tr, &opts).unwrap();
    assert!(refined.status.is_success());
    assert!(refined.rounds.len() > 1);
    assert!(
        refined.verification.max_violation_dense <= 1e-3,
        "{:?}",
        refined.rounds
    );
    // Feasible between the knots costs time: the polynomial motion is slower than bang-bang.
    assert!(refined.tf > plain.tf && refined.tf < 1.05 * 32f64.cbrt());
    assert!(!refined.check_points.is_empty());
    assert_eq!(
        refined.iterations,
        refined.rounds.iter().map(|r| r.iterations).sum::<usize>()
    );
}

#[test]
fn bound_tolerance_relative_to_the_scale_accepts_small_overshoots_in_fewer_rounds() {
    // The jerk is a bounded control here (a variable bound, where `bound_tolerance` applies).
    let m = model("triple_integrator_jerk.toml");
    let tr = Transcription::chebyshev_lobatto(20);
    let strict = refining();
    let loose = SolverOptions {
        bound_tolerance: 0.02,
        ..strict.clone()
    };
    let a = solve(&m, &tr, &strict).unwrap();
    let b = solve(&m, &tr, &loose).unwrap();
    assert!(a.status.is_success() && b.status.is_success());
    // |jerk| <= 1 with scale 1: 2 % of the limit is accepted, and the report stays the raw
    // violation on the dense samples.
    let jerk = m.variable("j").expect("the model has a jerk");
    let allowed = 0.02 * jerk.scale.abs();
    assert!(
        b.verification.max_violation_dense <= allowed.max(1e-3),
        "{:?}",
        b.rounds
    );
    assert!(a.verification.max_violation_dense <= 1e-3, "{:?}", a.rounds);
    assert!(
        b.rounds.len() <= a.rounds.len(),
        "{:?} vs {:?}",
        b.rounds,
        a.rounds
    );
    assert!(b.check_points.len() <= a.check_points.len());
}

#[test]
fn lesser_peaks_of_a_violated_bound_are_checked_in_the_same_round() {
    // A bang-bang jerk (a bounded control) overshoots between the knots in every interval of
    // its arcs, by different amounts: with `bound_peak_fraction` the peaks above a quarter of
    // the accepted level are imposed together with the violated ones.
    let m = model("triple_integrator_jerk.toml");
    let tr = Transcription::chebyshev_lobatto(20);
    let one_by_one = refining();
    let together = SolverOptions {
        bound_peak_fraction: 0.25,
        ..one_by_one.clone()
    };
    let a = solve(&m, &tr, &one_by_one).unwrap();
    let b = solve(&m, &tr, &together).unwrap();
    assert!(a.status.is_success() && b.status.is_success());
    for s in [&a, &b] {
        assert!(s.verification.max_violation_dense <= 1e-3, "{:?}", s.rounds);
    }
    // Check points imposed a round earlier, fewer rounds and iterations in all, the same
    // verified motion time.
    assert!(
        b.rounds
            .iter()
            .zip(&a.rounds)
            .any(|(x, y)| x.check_points > y.check_points),
        "{:?} vs {:?}",
        b.rounds,
        a.rounds
    );
    assert!(
        b.rounds.len() < a.rounds.len(),
        "{:?} vs {:?}",
        b.rounds,
        a.rounds
    );
    assert!(b.iterations < a.iterations);
    assert!((a.tf - b.tf).abs() < 1e-3 * a.tf, "{} vs {}", a.tf, b.tf);
}

#[test]
fn path_tolerances_apply_to_the_named_path_constraints_only() {
    // The jerk is a path constraint here (`der(a)`, named "jerk_limit"), where `tolerance`
    // or a matching `path_tolerances` entry applies.
    let m = model("double_integrator_der.toml");
    let tr = Transcription::chebyshev_lobatto(20);
    let strict = refining();
    let other = SolverOptions {
        path_tolerances: vec![("no such constraint".into(), 0.02)],
        ..strict.clone()
    };
    let loose = SolverOptions {
        path_tolerances: vec![("jerk".into(), 0.02)],
        ..strict.clone()
    };
    let a = solve(&m, &tr, &strict).unwrap();
    let o = solve(&m, &tr, &other).unwrap();
    let b = solve(&m, &tr, &loose).unwrap();
    assert!(a.status.is_success() && o.status.is_success() && b.status.is_success());
    assert!(a.verification.max_violation_dense <= 1e-3, "{:?}", a.rounds);
    // A prefix that names nothing changes nothing.
    assert_eq!(o.check_points.len(), a.check_points.len());
    assert_eq!(o.iterations, a.iterations);
    // 2 % of |jerk| <= 1 accepted: met, in at most as many rounds, but not the strict level
    // (or the loose stop would be pointless).
    let v = b.verification.max_violation_dense;
    assert!(v <= 0.02, "{:?}", b.rounds);
    assert!(
        b.rounds.len() <= a.rounds.len(),
        "{:?} vs {:?}",
        b.rounds,
        a.rounds
    );
    assert!(b.check_points.len() < a.check_points.len() || v > 1e-3);
}

#[test]
fn uniform_check_points_are_imposed_from_the_start() {
    let m = model("bryson_denham.toml");
    let tr = Transcription::chebyshev_lobatto(16);
    let opts = SolverOptions {
        check_points: 30,
        ..SolverOptions::default()
    };
    let a = solve(&m, &tr, &SolverOptions::default()).unwrap();
    let b = solve(&m, &tr, &opts).unwrap();
    assert_eq!(b.check_points.len(), 30);
    assert!(b.verification.max_violation_dense < a.verification.max_violation_dense);
    assert!(b.objective >= a.objective - 1e-9);
}

#[test]
fn resimulation_matches_a_smooth_solution() {
    let m = model("brachistochrone.toml");
    let sol = solve(
        &m,
        &Transcription::chebyshev_lobatto(24),
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(
        sol.verification.defect_resimulated < 1e-5,
        "{:?}",
        sol.verification
    );
    assert_eq!(sol.verification.defect_per_state.len(), 3);
}

#[test]
fn interpolation_reproduces_the_knots_and_is_smooth_between() {
    let m = model("brachistochrone.toml");
    for method in [
        Method::ChebyshevLobatto,
        Method::Trapezoidal,
        Method::HermiteSimpson,
    ] {
        let sol = solve(
            &m,
            &Transcription { method, knots: 15 },
            &SolverOptions::default(),
        )
        .unwrap();
        for (j, &t) in sol.times.iter().enumerate() {
            for tr in sol.states.iter().chain(&sol.controls) {
                let v = sol.value(&tr.name, t).unwrap();
                // Midpoints of Hermite–Simpson are matched up to the defect residual.
                assert!(
                    (v - tr.values[j]).abs() < 1e-6,
                    "{method:?} {} at {t}: {v} vs {}",
                    tr.name,
                    tr.values[j]
                );
            }
        }
        // x(t) at the middle against the cycloid's monotone growth: between its neighbours.
        let (ts, xs) = sol.sample("x", 101).unwrap();
        assert_eq!(ts.len(), 101);
        assert!(xs.windows(2).all(|w| w[1] >= w[0] - 1e-3), "{method:?}");
    }
}

#[test]
fn solutions_round_trip_through_json_and_warm_start() {
    let m = model("double_integrator_vlimit.toml");
    let tr = Transcription::hermite_simpson(21);
    let opts = SolverOptions::default();
    let sol = solve(&m, &tr, &opts).unwrap();
    let text = sol.to_json().unwrap();
    let back = OcpSolution::from_json(&text).unwrap();
    assert_eq!(back.states, sol.states);
    assert_eq!(back.tf, sol.tf);
    let warm = solve_warm(&m, &tr, &opts, &back).unwrap();
    assert!(warm.status.is_success());
    assert!((warm.tf - sol.tf).abs() < 1e-6);
    assert!(
        warm.iterations < sol.iterations,
        "warm {} vs cold {}",
        warm.iterations,
        sol.iterations
    );
    // A previous solution on another grid seeds the guess by interpolation.
    let finer = solve_warm(&m, &Transcription::hermite_simpson(41), &opts, &back).unwrap();
    assert!(finer.status.is_success());
    assert!((finer.tf - 2.5).abs() < 1e-2);
}

#[test]
fn multipliers_and_timings_are_reported() {
    let m = model("bryson_denham.toml");
    let sol = solve(
        &m,
        &Transcription::chebyshev_lobatto(20),
        &SolverOptions::default(),
    )
    .unwrap();
    assert_eq!(sol.multipliers.defects.len(), 2);
    assert_eq!(sol.multipliers.path[0].len(), 20);
    // The state constraint is active: some multipliers are nonzero, all have one sign.
    let lam = &sol.multipliers.path[0];
    assert!(lam.iter().any(|l| l.abs() > 1e-3));
    assert!(lam.iter().all(|&l| l >= -1e-6) || lam.iter().all(|&l| l <= 1e-6));
    let t = sol.timings;
    assert!(t.build_s > 0.0 && t.derivatives_s > 0.0 && t.solve_s > 0.0);
    assert!(t.total_s >= t.build_s + t.derivatives_s + t.solve_s - 1e-9);
}

#[test]
fn mesh_refinement_is_the_second_lever() {
    // Without check points the loop raises the number of segments until the dense check passes.
    let m = model("bryson_denham.toml");
    let opts = SolverOptions {
        points_per_round: 0,
        ..refining()
    };
    let sol = solve(&m, &Transcription::trapezoidal(6), &opts).unwrap();
    let knots: Vec<usize> = sol.rounds.iter().map(|r| r.knots).collect();
    assert!(
        knots.len() > 1 && knots.windows(2).all(|w| w[1] > w[0]),
        "{knots:?}"
    );
    assert!(
        sol.verification.max_violation_dense <= 1e-3,
        "{:?}",
        sol.rounds
    );
    assert_eq!(sol.times.len(), *knots.last().unwrap());
    // Feasible between the knots is not yet accurate: J approaches 4 from above (4.84 at 8).
    assert!(
        sol.objective > 4.0 && sol.objective < 5.0,
        "{:?}",
        sol.rounds
    );
}

#[test]
fn inconsistent_solution_files_are_rejected_not_panicked_on() {
    let m = model("double_integrator.toml");
    let sol = solve(
        &m,
        &Transcription::trapezoidal(11),
        &SolverOptions::default(),
    )
    .unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&sol.to_json().unwrap()).unwrap();
    v["states"][0]["values"] = serde_json::json!([0.0, 1.0]);
    let err = OcpSolution::from_json(&v.to_string()).unwrap_err();
    assert!(
        matches!(&err, SolutionError::TrajectoryLength { name, values: 2, .. } if name == "x"),
        "{err}"
    );
    assert!(OcpSolution::from_json("{").is_err());
    let mut bad = sol.clone();
    bad.mesh.clear();
    assert!(solve_warm(
        &m,
        &Transcription::trapezoidal(11),
        &SolverOptions::default(),
        &bad
    )
    .is_err());
}

#[test]
fn loose_rounds_end_with_a_polish_at_the_full_tolerance() {
    let m = model("triple_integrator_jerk.toml");
    let tr = Transcription::chebyshev_lobatto(20);
    let strict = refining();
    let loose = SolverOptions {
        round_tol: 1e-4,
        ..strict.clone()
    };
    let a = solve(&m, &tr, &strict).unwrap();
    let b = solve(&m, &tr, &loose).unwrap();
    assert!(a.status.is_success() && b.status.is_success());
    assert!(b.verification.max_violation_dense <= 1e-3, "{:?}", b.rounds);
    // The last round re-solves the verified one at the full tolerance: same grid, same check
    // points, and the optimum of the strict run (its check points may differ a little).
    let n = b.rounds.len();
    assert!(n >= 2, "{:?}", b.rounds);
    assert_eq!(b.rounds[n - 1].check_points, b.rounds[n - 2].check_points);
    assert_eq!(b.rounds[n - 1].knots, b.rounds[n - 2].knots);
    assert!((b.tf - a.tf).abs() < 1e-3 * a.tf, "{} vs {}", b.tf, a.tf);
    // Whether it saves iterations depends on the problem (the rounds' path is sensitive to
    // rounding): on the wafer robot it does (`robotics::wafer_options`), here it does not.
}
