//! The path-velocity-decomposition baseline of the wafer robot: collision-free, within every
//! limit of Table 5.1 on a dense sampling, rest to rest, and no faster than the jerk-only
//! lower bound.
#![allow(clippy::needless_range_loop)]

use robotics::models::*;
use robotics::pvd::{wafer_baseline, SCurve};

fn check_case(qf: [f64; 3]) -> f64 {
    let q0 = WAFER_PORT_LOWER;
    let b = wafer_baseline(&q0, &qf).unwrap();
    let chain = wafer_robot();
    let model = wafer_spheres();
    let lim = WAFER_LIMITS;
    let n = 20_000;
    let mut peak = [0.0f64; 4];
    let mut min_cl = f64::INFINITY;
    for k in 0..=n {
        let t = b.tf * k as f64 / n as f64;
        let [q, qd, qdd, qddd] = b.sample(t);
        for i in 0..3 {
            peak[0] = peak[0].max(qd[i].abs() / lim.velocity[i]);
            peak[1] = peak[1].max(qdd[i].abs() / lim.acceleration[i]);
            peak[2] = peak[2].max(qddd[i].abs() / lim.jerk[i]);
        }
        let a = wafer_acceleration(&q, &qd, &qdd).unwrap();
        peak[3] = peak[3].max(a.x.abs().max(a.y.abs()) / lim.wafer_acceleration);
        if k % 10 == 0 {
            min_cl = min_cl.min(model.clearances(&chain, &q).unwrap().min());
        }
    }
    println!(
        "case to {qf:?}: tf = {:.4} s (jerk bound {:.4} s), via {:?}, peaks v/a/j/wafer = {peak:.4?}, clearance {min_cl:.4} m",
        b.tf,
        b.jerk_lower_bound,
        b.path.via(),
    );
    for (k, p) in peak.iter().enumerate() {
        assert!(*p <= 1.0 + 1e-3, "limit {k} exceeded: ratio {p}");
    }
    // Time-optimal within its family: some limit is active.
    assert!(peak.iter().cloned().fold(0.0, f64::max) > 0.999);
    assert!(min_cl >= model.epsilon - 1e-6, "clearance {min_cl}");
    assert!(b.tf >= b.jerk_lower_bound);
    // Rest to rest from q0 to qf.
    let [qs, vs, as_, _] = b.sample(0.0);
    let [qe, ve, ae, _] = b.sample(b.tf);
    for i in 0..3 {
        assert!((qs[i] - q0[i]).abs() < 1e-12 && (qe[i] - qf[i]).abs() < 1e-9);
        assert!(
            vs[i].abs() < 1e-9 && ve[i].abs() < 1e-9 && as_[i].abs() < 1e-9 && ae[i].abs() < 1e-9
        );
    }
    b.tf
}

#[test]
fn baseline_case_1_is_safe_and_within_limits() {
    let tf = check_case(WAFER_PORT_RIGHT);
    assert!(tf < 10.0);
}

#[test]
fn baseline_case_2_is_safe_and_within_limits() {
    let tf = check_case(WAFER_PORT_LEFT);
    assert!(tf < 10.0);
}

#[test]
fn s_curve_is_rest_to_rest_from_0_to_1() {
    let s = SCurve::new([0.1, 0.05, 0.2, 0.15, 0.0]).unwrap();
    let end = s.eval(1.0);
    assert!((end[0] - 1.0).abs() < 1e-12 && end[1].abs() < 1e-12 && end[2].abs() < 1e-12);
    // Velocity is the integral of acceleration: check by the trapezoid rule.
    let n = 10_000;
    let mut v = 0.0;
    for k in 0..n {
        let (a0, a1) = (
            s.eval(k as f64 / n as f64)[2],
            s.eval((k + 1) as f64 / n as f64)[2],
        );
        v += 0.5 * (a0 + a1) / n as f64;
        let vk = s.eval((k + 1) as f64 / n as f64)[1];
        assert!((v - vk).abs() < 1e-6);
    }
    assert!(SCurve::new([0.0, 0.1, 0.1, 0.1, 0.1]).is_none());
}
