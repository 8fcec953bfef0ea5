//! The ITEE problem (6.18)-(6.22): solved at N+1 = 15 from the reference, verified between
//! the knots, and simulated.

use ocp_transcribe::{Solve, SolverOptions, Transcription};
use robotics::flexible::{
    payload_inputs, simulate, JointTable, LineMotion, Payload, SCurve, SimSettings,
};
use robotics::itee::{itee_ocp, joint_table, IteeSettings};
use robotics::models::m16ib20;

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
    let opts = SolverOptions {
        refine: true,
        tolerance: 1e-3,
        // The NLP to 1e-6 (the dense verification to 1e-3 is the check that matters): the
        // default 1e-8 costs ~600 more iterations for the 4th digit of J.
        nlp: ocp_nlp::Options {
            tol: 1e-6,
            ..Default::default()
        },
        ..Default::default()
    };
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
    // Issue 7's targets: residual below 1% of the reference's; the thesis's peak reduction
    // (10 -> about 7 m/s²).
    assert!(sim1.residual_tip_accel < 0.01 * sim0.residual_tip_accel);
    assert!(peak(&opt) < 0.8 * peak(&reference));
}
