//! The 6-axis problem (5.37)-(5.43) solves at N + 1 = 12, μ = 0.3 from the intuitive start, and
//! its knots meet every constraint when checked with this crate's own f64 functions.

use ocp_transcribe::{Grid, Method, TranscribedNlp};
use robotics::models::*;
use robotics::sixaxis::*;
use thesis::sixaxis::check_solution;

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
    // The planner as `thesis sixaxis` runs it: its own acceptance rule holds (1e-3 in row
    // units, 0.2 % of the speed limits on the speeds).
    let s = SixAxisSettings::default();
    let run = thesis::sixaxis::solve_sixaxis(&s, 12, true).unwrap();
    let sol = &run.sol;
    assert!(sol.status.is_success(), "{:?}", sol.status);
    let model = sixaxis_ocp(&s).unwrap().ocp.build().unwrap();
    let opts = thesis::sixaxis::sixaxis_options(true);
    assert!(thesis::sixaxis::meets_tolerance(
        &model,
        &sol.verification,
        &opts
    ));
    assert!(sol.verification.max_violation_dense <= 2e-3 * 9.1);
    // Its own check agrees with a fresh one.
    let c = check_solution(&s, sol, 2000).unwrap();
    assert_eq!(c, run.check);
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

/// For the same N and initialisation, the μ = 0 optimum is no slower than μ = 0.3's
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

#[test]
fn table53_cell_raw_and_verified_at_8_knots() {
    let c = thesis::table53::table53_cell(8, 0.3, "intuitive", &Default::default());
    assert!(c.error.is_none(), "{:?}", c.error);
    assert!(c.status.starts_with("Solved"), "{}", c.status);
    assert!(c.verified_passes_dense, "{c:?}");
    // The verified motion is the raw one tightened where it was unsafe: never faster.
    assert!(c.verified_tf >= c.tf - 1e-3, "{c:?}");
    assert!(c.tf > 0.2 && c.tf < 10.0);
}

/// Samples of `f(t)` at the solution's knot times, as a guess.
fn samples(times: &[f64], f: impl Fn(f64) -> f64) -> ocp_core::Guess {
    ocp_core::Guess::Samples {
        t: times.to_vec(),
        v: times.iter().map(|&t| f(t)).collect(),
    }
}

#[test]
fn tau_control_and_qdd_control_reach_the_same_optimum_from_each_others_solution() {
    use ocp_transcribe::{Solve, SolverOptions, Transcription};
    let knots = 10;
    let s = SixAxisSettings::default();
    let tr = Transcription::chebyshev_lobatto(knots);
    let opts = SolverOptions {
        refine: false,
        ..Default::default()
    };
    let solved = |st: &ocp_nlp::Status| {
        matches!(
            st,
            ocp_nlp::Status::Solved | ocp_nlp::Status::SolvedToAcceptableLevel
        )
    };
    let chain = m16ib20().unwrap();
    let drives = m16ib20_drives().unwrap();
    let at = |sol: &ocp_transcribe::OcpSolution, v: &str, t: f64| -> Vec<f64> {
        (1..=6)
            .map(|i| sol.value(&format!("{v}{i}"), t).unwrap())
            .collect()
    };

    // q̈-control, cold (intuitive start).
    let a = sixaxis_ocp(&s).unwrap().ocp.solve(&tr, &opts).unwrap();
    assert!(solved(&a.status), "{:?}", a.status);

    // τ-control started from the q̈-control solution (τ and τ̇ by inverse dynamics).
    let mut w = sixaxis_tau_ocp(&s).unwrap();
    w.ocp.free_final_time((0.2, 10.0), a.tf);
    let times = a.times.clone();
    for i in 0..6 {
        let tau_i = |t: f64| {
            drives
                .scaled_motor_torque(&chain, &at(&a, "q", t), &at(&a, "qd", t), &at(&a, "qdd", t))
                .unwrap()[i]
        };
        let rate_i = |t: f64| {
            let x = |v| at(&a, v, t);
            drives
                .scaled_torque_rate(&chain, &x("q"), &x("qd"), &x("qdd"), &x("jerk"))
                .unwrap()[i]
        };
        let qi = |t: f64| at(&a, "q", t)[i];
        let qdi = |t: f64| at(&a, "qd", t)[i];
        w.ocp.guess(&w.q[i], samples(&times, qi));
        w.ocp.guess(&w.qd[i], samples(&times, qdi));
        w.ocp.guess(&w.torque[i], samples(&times, tau_i));
        w.ocp.guess(&w.torque_rate[i], samples(&times, rate_i));
    }
    let b = w.ocp.solve(&tr, &opts).unwrap();
    assert!(solved(&b.status), "{:?}", b.status);

    // q̈-control started from the τ-control solution (q̈ and q⃛ by forward dynamics, duals).
    let mut w = sixaxis_ocp(&s).unwrap();
    w.ocp.free_final_time((0.2, 10.0), b.tf);
    let times = b.times.clone();
    let fd = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let d = |x: Vec<f64>, y: Vec<f64>| -> Vec<ocp_ad::Dual> {
            x.iter()
                .zip(&y)
                .map(|(&u, &v)| ocp_ad::Dual::new(u, v))
                .collect()
        };
        let qdd = drives
            .forward_dynamics(&chain, &at(&b, "q", t), &at(&b, "qd", t), &at(&b, "tau", t))
            .unwrap();
        let dq = d(at(&b, "q", t), at(&b, "qd", t));
        let dqd = d(at(&b, "qd", t), qdd.clone());
        let dtau = d(at(&b, "tau", t), at(&b, "taud", t));
        let j = drives.forward_dynamics(&chain, &dq, &dqd, &dtau).unwrap();
        (qdd, j.iter().map(|x| x.du).collect())
    };
    for i in 0..6 {
        w.ocp.guess(&w.q[i], samples(&times, |t| at(&b, "q", t)[i]));
        w.ocp
            .guess(&w.qd[i], samples(&times, |t| at(&b, "qd", t)[i]));
        w.ocp.guess(&w.qdd[i], samples(&times, |t| fd(t).0[i]));
        w.ocp.guess(&w.jerk[i], samples(&times, |t| fd(t).1[i]));
    }
    let c = w.ocp.solve(&tr, &opts).unwrap();
    assert!(solved(&c.status), "{:?}", c.status);

    // The same optimum: started from each other's solution, each formulation lands where the
    // other did (the two discretisations differ only in which quantity is a polynomial).
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    assert!(rel(b.tf, a.tf) < 0.03, "t_f {} vs {}", b.tf, a.tf);
    assert!(
        rel(b.objective, a.objective) < 0.03,
        "J {} vs {}",
        b.objective,
        a.objective
    );
    assert!(rel(c.tf, a.tf) < 1e-3, "t_f {} vs {}", c.tf, a.tf);
    for k in 0..=20 {
        let t = a.tf * k as f64 / 20.0;
        let (qa, qb) = (at(&a, "q", t / a.tf * a.tf), at(&b, "q", t / a.tf * b.tf));
        for i in 0..6 {
            assert!(
                (qa[i] - qb[i]).abs() < 0.05,
                "q{} at s = {}: {} vs {}",
                i + 1,
                k,
                qa[i],
                qb[i]
            );
        }
    }
    eprintln!(
        "qdd-control t_f {:.4} J {:.4} ({} it); tau-control from it t_f {:.4} J {:.4} ({} it); qdd-control from that t_f {:.4} ({} it)",
        a.tf, a.objective, a.iterations, b.tf, b.objective, b.iterations, c.tf, c.iterations
    );
}

/// The intuitive start is a consistent rest-to-rest motion through q_mid: end points and the
/// middle point met, rates the derivatives of the positions (central differences), zero rate
/// and acceleration at both ends, and t_f where the fastest joint just reaches its speed limit.
#[test]
fn intuitive_guess_is_a_consistent_motion_through_the_middle_point() {
    let (q0, qf, mid) = (sixaxis_start(), sixaxis_target(), sixaxis_middle());
    let vmax = m16ib20_drives().unwrap().velocity_limits();
    let n = 2000;
    let (tf, joints) = intuitive_guess(&q0, &qf, &mid, &vmax, n);
    assert!(tf > 0.2 && tf < 10.0, "{tf}");
    let mut peak: f64 = 0.0;
    for (i, samples) in joints.iter().enumerate() {
        let first = samples[0].1;
        let last = samples[n].1;
        assert!((first[0] - q0[i]).abs() < 1e-12 && (last[0] - qf[i]).abs() < 1e-12);
        assert!((samples[n / 2].1[0] - mid[i]).abs() < 1e-12);
        for d in [first, last] {
            assert!(d[1].abs() < 1e-12 && d[2].abs() < 1e-12, "joint {i}: {d:?}");
        }
        let h = tf / n as f64;
        for k in 1..n {
            let (a, b, c) = (samples[k - 1].1, samples[k].1, samples[k + 1].1);
            for o in 0..3 {
                let fd = (c[o] - a[o]) / (2.0 * h);
                let scale = 1.0 + b[o + 1].abs();
                assert!(
                    (fd - b[o + 1]).abs() < 1e-3 * scale,
                    "joint {i} order {o} at {k}: {fd} vs {}",
                    b[o + 1]
                );
            }
            peak = peak.max(b[1].abs() / vmax[i]);
        }
    }
    assert!((peak - 1.0).abs() < 1e-3, "peak speed ratio {peak}");
}

/// A μ = 0 cell at N + 1 = 8: the raw solve succeeds and the verification, within its
/// iteration budget, passes the dense check; its t_f is no shorter than the raw one.
#[test]
fn table53_mu0_cell_at_8_knots_is_verified_within_its_budget() {
    let c = thesis::table53::table53_cell(8, 0.0, "intuitive", &Default::default());
    assert!(c.error.is_none(), "{:?}", c.error);
    assert!(c.status.starts_with("Solved"), "{}", c.status);
    assert!(c.verified_passes_dense, "{c:?}");
    assert!(c.verified_tf >= c.tf - 1e-3, "{c:?}");
    let budget = thesis::table53::CellBudget::default();
    assert!(c.verified_iterations <= (budget.mu0_rounds + 1) * budget.mu0_round_iter);
}
