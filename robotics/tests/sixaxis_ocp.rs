//! The 6-axis problem (5.37)-(5.43) solves at N + 1 = 12, μ = 0.3 from the intuitive start, and
//! its knots meet every constraint when checked with this crate's own f64 functions.

use ocp_transcribe::{Grid, Method, TranscribedNlp};
use robotics::models::*;
use robotics::sixaxis::*;

#[test]
fn sixaxis_problem_solves_at_12_knots_within_every_limit_at_the_knots() {
    let s = SixAxisSettings::default();
    let model = sixaxis_ocp(&s).unwrap().ocp.build().unwrap();
    assert_eq!((model.states.len(), model.controls.len()), (18, 6));
    let grid = Grid::new(Method::ChebyshevLobatto, 12).unwrap();
    let mut nlp = TranscribedNlp::new(&model, grid, &[], None).unwrap();
    let res = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default()).unwrap();
    assert!(
        matches!(
            res.status,
            ocp_nlp::Status::Solved | ocp_nlp::Status::SolvedToAcceptableLevel
        ),
        "{:?}",
        res.status
    );
    let lay = nlp.layout;
    let tf = nlp.physical(&res.x, lay.tf_col.unwrap());
    let chain = m16ib20().unwrap();
    let drives = m16ib20_drives().unwrap();
    let spheres = m16ib20_spheres();
    let (qmin, qmax) = drives.position_limits();
    let vmax = drives.velocity_limits();
    let tmax = drives.torque_limits();
    let rmax = drives.torque_rate_limits();
    let mut peak_v: f64 = 0.0;
    let mut peak_t: f64 = 0.0;
    for j in 0..lay.n_points {
        let v = |k: usize| nlp.physical(&res.x, lay.col(j, k));
        let q: Vec<f64> = (0..6).map(v).collect();
        let qd: Vec<f64> = (6..12).map(v).collect();
        let qdd: Vec<f64> = (12..18).map(v).collect();
        let jerk: Vec<f64> = (18..24).map(v).collect();
        let tau = drives.scaled_motor_torque(&chain, &q, &qd, &qdd).unwrap();
        let rate = drives
            .scaled_torque_rate(&chain, &q, &qd, &qdd, &jerk)
            .unwrap();
        let tol = 1e-6;
        for i in 0..6 {
            assert!(q[i] >= qmin[i] - tol && q[i] <= qmax[i] + tol);
            assert!(qd[i].abs() <= vmax[i] * (1.0 + tol));
            assert!(
                tau[i].abs() <= 0.8 * tmax[i] * (1.0 + tol),
                "torque {i} at knot {j}"
            );
            assert!(
                rate[i].abs() <= 0.8 * rmax[i] * (1.0 + tol),
                "rate {i} at knot {j}"
            );
            peak_v = peak_v.max(qd[i].abs() / vmax[i]);
            peak_t = peak_t.max(tau[i].abs() / (0.8 * tmax[i]));
        }
        let cl = spheres.clearances(&chain, &q).unwrap();
        assert!(cl.min() >= spheres.epsilon - 1e-6, "knot {j}: {cl:?}");
    }
    println!(
        "N+1 = 12, mu = 0.3, intuitive: tf = {tf:.4} s, {} iterations, peak speed {peak_v:.3}, peak torque {peak_t:.3}",
        res.stats.iterations
    );
    // Time-optimal: some limit is active (a joint speed or a motor torque, as in the thesis).
    assert!(peak_v.max(peak_t) > 0.99);
    assert!(tf > 0.2 && tf < 10.0);
}

/// The verified setting (check points until the dense violation is at most 1e-3) meets every
/// enforced limit within 2 % between the knots and stays out of every sphere (at most 1 mm in),
/// checked with this crate's own dense sampling, torque rate by dual numbers.
#[test]
fn verified_sixaxis_solution_is_safe_between_knots() {
    use ocp_transcribe::{Solve, SolverOptions, Transcription};
    let s = SixAxisSettings::default();
    let w = sixaxis_ocp(&s).unwrap();
    let opts = SolverOptions {
        refine: true,
        tolerance: 1e-3,
        ..Default::default()
    };
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(12), &opts)
        .unwrap();
    assert!(sol.status.is_success(), "{:?}", sol.status);
    let c = check_solution(&s, &sol, 2000).unwrap();
    println!("verified: tf {:.4}, {c:?}", sol.tf);
    for r in c
        .joint_velocity_ratio
        .iter()
        .chain(&c.motor_torque_ratio)
        .chain(&c.torque_rate_ratio)
    {
        assert!(*r <= 1.02, "{c:?}");
    }
    assert!(c.position_violation <= 1e-3);
    assert!(c.min_clearance_m >= -1e-3, "{c:?}");
}

/// Issue 6: for the same N and initialisation, the μ = 0 optimum is no slower than μ = 0.3's
/// (the jerk penalty can only lengthen the motion), raw knot setting.
#[test]
fn jerk_penalty_only_lengthens_the_motion() {
    let tf = |mu: f64| -> f64 {
        let s = SixAxisSettings {
            mu,
            ..Default::default()
        };
        let model = sixaxis_ocp(&s).unwrap().ocp.build().unwrap();
        let grid = Grid::new(Method::ChebyshevLobatto, 10).unwrap();
        let mut nlp = TranscribedNlp::new(&model, grid, &[], None).unwrap();
        let res = ocp_nlp::solve(&mut nlp, &ocp_nlp::Options::default()).unwrap();
        assert!(res.status.is_success(), "mu {mu}: {:?}", res.status);
        nlp.physical(&res.x, nlp.layout.tf_col.unwrap())
    };
    let (t0, t3) = (tf(0.0), tf(0.3));
    println!("N+1 = 10: tf(mu = 0) = {t0:.4} s, tf(mu = 0.3) = {t3:.4} s");
    assert!(t0 <= t3 + 1e-6);
}
