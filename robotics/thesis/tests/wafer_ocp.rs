//! The wafer problem builds into a valid model with the thesis's sizes.

use robotics::wafer::{wafer_case, wafer_ocp};

#[test]
fn wafer_problem_builds_with_the_thesis_sizes() {
    for case in [1, 2] {
        let (q0, qf) = wafer_case(case).unwrap();
        let w = wafer_ocp(q0, qf, 0.0).unwrap();
        let m = w.ocp.build().unwrap();
        assert_eq!(m.states.len(), 9);
        assert_eq!(m.controls.len(), 3);
        // States and controls per knot, plus t_f: 20 knots -> 241 (the thesis's count).
        assert_eq!((m.states.len() + m.controls.len()) * 20 + 1, 241);
        // 2 wafer-acceleration rows, 8 spheres x 2 workspace axes, 8 x 4 corners.
        assert_eq!(m.path.len(), 2 + 16 + 32);
    }
    assert!(wafer_case(3).is_err());
    let (q0, qf) = wafer_case(1).unwrap();
    assert!(wafer_ocp(q0, qf, 1.5).is_err());
}

/// Solves the raw thesis setting (N + 1 = 20 Chebyshev–Lobatto knots, no refinement) through
/// the public transcription and NLP APIs, and checks the knots with this crate's own f64
/// functions: within every limit, clear of the corners, rest to rest, no faster than the
/// jerk-only bound, and faster than the path-velocity-decomposition baseline.
#[test]
fn wafer_problem_solves_at_20_knots_and_beats_the_baseline() {
    use ocp_transcribe::{Grid, Method, TranscribedNlp};
    use robotics::models::*;
    use robotics::pvd::wafer_baseline;
    let chain = wafer_robot();
    let spheres = wafer_spheres();
    for case in [1, 2] {
        let (q0, qf) = wafer_case(case).unwrap();
        let model = wafer_ocp(q0, qf, 0.0).unwrap().ocp.build().unwrap();
        let grid = Grid::new(Method::ChebyshevLobatto, 20).unwrap();
        let mut nlp = TranscribedNlp::new(&model, grid, &[], None).unwrap();
        let res = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default()).unwrap();
        assert!(
            matches!(
                res.status,
                ocp_nlp::Status::Solved | ocp_nlp::Status::SolvedToAcceptableLevel
            ),
            "case {case}: {:?}",
            res.status
        );
        let lay = nlp.layout;
        let tf = nlp.physical(&res.x, lay.tf_col.unwrap());
        let lim = WAFER_LIMITS;
        let tol = 1e-6;
        for j in 0..lay.n_points {
            let v = |k: usize| nlp.physical(&res.x, lay.col(j, k));
            let q: Vec<f64> = (0..3).map(v).collect();
            let qd: Vec<f64> = (3..6).map(v).collect();
            let qdd: Vec<f64> = (6..9).map(v).collect();
            let jerk: Vec<f64> = (9..12).map(v).collect();
            for i in 0..3 {
                assert!(qd[i].abs() <= lim.velocity[i] + tol);
                assert!(qdd[i].abs() <= lim.acceleration[i] + tol);
                assert!(jerk[i].abs() <= lim.jerk[i] + tol);
                if j == 0 || j + 1 == lay.n_points {
                    let target = if j == 0 { q0[i] } else { qf[i] };
                    assert!((q[i] - target).abs() < tol && qd[i].abs() < tol && qdd[i].abs() < tol);
                }
            }
            let a = wafer_acceleration(&q, &qd, &qdd).unwrap();
            assert!(a.x.abs().max(a.y.abs()) <= lim.wafer_acceleration + tol);
            let cl = spheres.clearances(&chain, &q).unwrap();
            assert!(
                cl.min() >= spheres.epsilon - tol,
                "case {case} knot {j}: {cl:?}"
            );
        }
        let base = wafer_baseline(&q0, &qf).unwrap();
        println!(
            "case {case}: tf = {tf:.4} s, {} iterations; baseline {:.4} s; jerk bound {:.4} s",
            res.stats.iterations, base.tf, base.jerk_lower_bound
        );
        assert!(tf >= base.jerk_lower_bound - 1e-6);
        assert!(
            tf < base.tf,
            "the trajectory optimisation should beat the fixed-path baseline"
        );
    }
}

/// The default (verified) setting: check points until the dense violation is small; then this
/// crate's own dense sampling finds every limit met within 2 % and the spheres clear by ε
/// (the report allows at most 1 mm into a sphere).
#[test]
fn verified_wafer_solution_is_safe_between_knots() {
    use ocp_transcribe::{Solve, SolverOptions, Transcription};
    use thesis::wafer::check_solution;
    let (q0, qf) = wafer_case(1).unwrap();
    let w = wafer_ocp(q0, qf, 0.0).unwrap();
    let opts = SolverOptions {
        refine: true,
        tolerance: 1e-3,
        ..Default::default()
    };
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(20), &opts)
        .unwrap();
    assert!(sol.status.is_success(), "{:?}", sol.status);
    let raw = {
        let opts = SolverOptions::default();
        w.ocp
            .solve(&Transcription::chebyshev_lobatto(20), &opts)
            .unwrap()
    };
    let c = check_solution(&sol, 4000).unwrap();
    let r = check_solution(&raw, 4000).unwrap();
    println!(
        "verified: tf {:.4} peaks {:?} clearance {:.4}; raw: tf {:.4} peaks {:?}",
        sol.tf, c.peak, c.min_clearance_m, raw.tf, r.peak
    );
    let p = c.peak;
    for v in [
        p.joint_velocity_ratio,
        p.joint_acceleration_ratio,
        p.joint_jerk_ratio,
        p.wafer_acceleration_ratio,
    ] {
        assert!(v <= 1.02, "{p:?}");
    }
    assert!(c.min_clearance_m >= -1e-3);
    // The raw knot solution overshoots the jerk limit between knots (bang-bang jerk), and the
    // verified one pays for safety with a slightly longer motion.
    assert!(r.peak.joint_jerk_ratio > 1.05, "{:?}", r.peak);
    assert!(sol.tf >= raw.tf - 1e-9);
}

/// The `thesis` command's options (`wafer_options`: 1 % of every limit, the wafer acceleration
/// included, as the stopping rule) on both cases: the independent dense check still finds every
/// limit met within 2 % and at most 1 mm into any sphere.
#[test]
fn thesis_options_give_verified_wafer_solutions() {
    use ocp_transcribe::{Solve, Transcription};
    use thesis::wafer::{check_solution, wafer_options};
    for case in [1u8, 2] {
        let (q0, qf) = wafer_case(case).unwrap();
        let w = wafer_ocp(q0, qf, 0.0).unwrap();
        let sol = w
            .ocp
            .solve(&Transcription::chebyshev_lobatto(20), &wafer_options(true))
            .unwrap();
        assert!(sol.status.is_success(), "case {case}: {:?}", sol.status);
        let c = check_solution(&sol, 4000).unwrap();
        let p = c.peak;
        for v in [
            p.joint_velocity_ratio,
            p.joint_acceleration_ratio,
            p.joint_jerk_ratio,
            p.wafer_acceleration_ratio,
        ] {
            assert!(v <= 1.02, "case {case}: {p:?}");
        }
        assert!(
            c.min_clearance_m >= -1e-3,
            "case {case}: {}",
            c.min_clearance_m
        );
        assert!(
            sol.rounds.len() > 1,
            "case {case}: the raw solution is not safe"
        );
    }
}
