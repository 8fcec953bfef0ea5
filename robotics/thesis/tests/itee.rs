//! The ITEE problem (6.18)-(6.22): solved at N+1 = 15 from the reference, verified between
//! the knots, and simulated.

use ocp_transcribe::{Solve, Transcription};
use robotics::flexible::{
    payload_inputs, simulate, JointTable, LineMotion, Payload, SCurve, SimSettings,
};
use robotics::itee::{itee_ocp, IteeSettings};
use robotics::models::m16ib20;
use thesis::ch6::joint_table;

#[test]
fn itee_at_15_knots_meets_every_constraint_between_knots_and_suppresses_vibration() {
    let chain = m16ib20().unwrap();
    let line = LineMotion::chapter6(chain.clone());
    let sc = SCurve::new(line.length(), 1.0, 10.0, 100.0).unwrap();
    let tf = sc.duration();
    let reference = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        0.01,
        tf,
    )
    .unwrap();
    let payload = Payload::default();
    let settings = SimSettings::default();
    let sim0 = simulate(&chain, &payload, |t| reference.at(t), tf, &settings).unwrap();
    let s = IteeSettings::nominal(payload, tf);
    let w = itee_ocp(&s, &reference, std::slice::from_ref(&sim0)).unwrap();
    let opts = thesis::ch6::itee_options();
    let t0 = std::time::Instant::now();
    let sol = w
        .ocp
        .solve(&Transcription::chebyshev_lobatto(15), &opts)
        .unwrap();
    let elapsed = t0.elapsed().as_secs_f64();
    println!(
        "status {:?}, J {:.4e}, iterations {}, {:.3} s, dense violation {:.2e}",
        sol.status, sol.objective, sol.iterations, elapsed, sol.verification.max_violation_dense
    );
    for r in &sol.rounds {
        println!(
            "  round: {} knots, {} check points, {:?}, {} iterations, J {:.4e}, dense {:.2e}",
            r.knots, r.check_points, r.status, r.iterations, r.objective, r.max_violation_dense
        );
    }
    assert!(sol.status.is_success(), "{:?}", sol.status);
    // Check points only: the mesh stays at the thesis's N+1 = 15.
    assert_eq!(sol.mesh.len(), 15);
    assert!(sol.verification.max_violation_dense <= 1e-3);
    // The optimum with check points: 1.3286e-2 from the unscaled solve at NLP tolerance 1e-6
    // (228 iterations); the scaled solve of `itee_options` lands within 0.1% of it (measured
    // 1.3281e-2, 100 iterations; the bound on the iterations guards the solve time).
    assert!(
        (sol.objective - 1.3286e-2).abs() <= 1e-3 * 1.3286e-2,
        "J {}",
        sol.objective
    );
    assert!(sol.iterations <= 150, "{} iterations", sol.iterations);
    let opt = joint_table(&sol, 0.005).unwrap();
    let sim1 = simulate(&chain, &payload, |t| opt.at(t), tf, &settings).unwrap();
    let peak = |tab: &JointTable| {
        (0..=900)
            .map(|k| payload_inputs(&chain, &tab.at(k as f64 * tf / 900.0)).unwrap()[0].abs())
            .fold(0.0, f64::max)
    };
    println!(
        "peak accel reference {:.3}, ITEE {:.3}; residual reference {:.3}, ITEE {:.5}",
        peak(&reference),
        peak(&opt),
        sim0.residual_tip_accel,
        sim1.residual_tip_accel
    );
    // The targets: residual below 1% of the reference's; the thesis's peak reduction
    // (10 -> about 7 m/s²).
    assert!(sim1.residual_tip_accel < 0.01 * sim0.residual_tip_accel);
    assert!(peak(&opt) < 0.8 * peak(&reference));
}

/// The robust variant at its default N+1 = 20: verified between the knots, within Table 5.2,
/// the nominal payload still quiet, and over ±20% of the model frequency a worst residual at
/// most a fifth of the nominal ITEE's, at the same motion time (measured 0.716 vs 7.57 m/s²).
#[test]
fn robust_itee_is_five_times_more_robust_than_itee_at_the_same_motion_time() {
    use robotics::itee::{chapter6_reference, robust_settings};
    use thesis::ch6::{
        itee_options, robust_options, solve_itee_with, MethodRun, ROBUST_KNOTS, STUDY_RATIOS,
    };
    let (_, sc, reference) = chapter6_reference(0.01).unwrap();
    let tf = sc.duration();
    let nominal = IteeSettings::nominal(Payload::default(), tf);
    let sol = solve_itee_with(&nominal, &reference, 15, &itee_options()).unwrap();
    let opts = robust_options();
    let rsol = solve_itee_with(&robust_settings(tf), &reference, ROBUST_KNOTS, &opts).unwrap();
    assert!(rsol.status.is_success(), "{:?}", rsol.status);
    assert!(rsol.verification.max_violation_dense <= 1e-3);
    assert_eq!(rsol.tf, sol.tf);
    let (itee, robust) = (
        MethodRun::of_solution("ITEE-optimal", &sol).unwrap(),
        MethodRun::of_solution("robust ITEE", &rsol).unwrap(),
    );
    assert!(robust.limits.within_limits, "{:?}", robust.limits);
    let r0 = MethodRun::new("reference", reference, tf).unwrap();
    assert!(robust.sim.residual_tip_accel < 0.01 * r0.sim.residual_tip_accel);
    let (a, b) = (
        itee.robustness(&STUDY_RATIOS).unwrap(),
        robust.robustness(&STUDY_RATIOS).unwrap(),
    );
    println!("ITEE {:?}\nrobust {:?}", a, b);
    assert!(b.worst(0.8, 1.2) <= 0.2 * a.worst(0.8, 1.2));
}

/// The ITEE cost after t_f of a freely ringing payload against a direct Runge–Kutta
/// integration of `∫ t ½ ω₀² r² dt`.
#[test]
fn tail_cost_is_the_ringing_payloads_itee_cost() {
    let p = Payload {
        f_hz: 2.0,
        zeta: 0.05,
    };
    let tf = 0.9;
    let [p11, p12, p22] = robotics::itee::tail_cost(&p, tf);
    let (k, c) = (p.stiffness(), p.damping());
    for (r0, v0) in [(0.01, 0.0), (0.0, 0.1), (-0.02, 0.3)] {
        // State (r, v, J); RK4 with a small step over 40 time constants.
        let f = |t: f64, x: [f64; 3]| [x[1], -c * x[1] - k * x[0], t * 0.5 * k * x[0] * x[0]];
        let (mut x, mut t, h) = ([r0, v0, 0.0], tf, 1e-4);
        while t < tf + 40.0 / (p.zeta * 2.0 * std::f64::consts::PI * p.f_hz) {
            let k1 = f(t, x);
            let s = |a: [f64; 3], b: [f64; 3], w: f64| std::array::from_fn(|i| a[i] + w * b[i]);
            let k2 = f(t + h / 2.0, s(x, k1, h / 2.0));
            let k3 = f(t + h / 2.0, s(x, k2, h / 2.0));
            let k4 = f(t + h, s(x, k3, h));
            x = std::array::from_fn(|i| {
                x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            t += h;
        }
        let form = p11 * r0 * r0 + 2.0 * p12 * r0 * v0 + p22 * v0 * v0;
        assert!((form - x[2]).abs() <= 1e-6 * x[2], "{form} vs {}", x[2]);
    }
}
