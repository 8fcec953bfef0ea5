//! The flexible payload model, the Chapter 6 reference and the residual-vibration simulator.

use robotics::flexible::{
    payload_inputs, simulate, JointTable, LineMotion, Payload, SCurve, SimSettings,
};
use robotics::models::m16ib20;
use robotics::shaping::{shape_path, Shaper, ShapingMode};

fn reference() -> (LineMotion, SCurve) {
    let line = LineMotion::chapter6(m16ib20().unwrap());
    let sc = SCurve::new(line.length(), 1.0, 10.0, 100.0).unwrap();
    (line, sc)
}

#[test]
fn s_curve_is_the_issue_profile() {
    let (_, sc) = reference();
    assert!((sc.duration() - 0.90).abs() < 1e-9, "{}", sc.duration());
    let peak = (0..=900)
        .map(|k| sc.eval(k as f64 * 1e-3)[2].abs())
        .fold(0.0, f64::max);
    assert!((peak - 10.0).abs() < 1e-6, "{peak}");
    let end = sc.eval(sc.duration());
    assert!((end[0] - 0.70).abs() < 1e-12 && end[1].abs() < 1e-12 && end[2].abs() < 1e-9);
    // Short moves do not reach the speed limit but stay within the bounds.
    let short = SCurve::new(0.05, 1.0, 10.0, 100.0).unwrap();
    let vmax = (0..=1000)
        .map(|k| short.eval(k as f64 * short.duration() / 1000.0)[1])
        .fold(0.0, f64::max);
    assert!(vmax < 1.0 && (short.eval(short.duration())[0] - 0.05).abs() < 1e-9);
    assert!(SCurve::new(-1.0, 1.0, 1.0, 1.0).is_err());
}

#[test]
fn joint_reference_reproduces_the_cartesian_line() {
    let (line, sc) = reference();
    let st0 = line.joint_state([0.0, 0.0, 0.0], &line.q_init).unwrap();
    let expect = [0.0, 2.98, -46.13, 0.0, -40.89, -90.0];
    for (a, b) in st0.0.iter().zip(expect) {
        assert!((a.to_degrees() - b).abs() < 0.01);
    }
    let chain = m16ib20().unwrap();
    let mut guess = line.q_init;
    for k in 1..30 {
        let t = k as f64 * 0.03;
        let s = sc.eval(t);
        let st = line.joint_state([s[0], s[1], s[2]], &guess).unwrap();
        guess = st.0;
        let [a, w2, g] = payload_inputs(&chain, &st).unwrap();
        // Tool X is along the motion: its acceleration is the path acceleration.
        assert!((a - s[2]).abs() < 1e-7, "t = {t}: {a} vs {}", s[2]);
        assert!(w2 < 1e-12 && g.abs() < 1e-9);
    }
}

#[test]
fn simulator_conserves_energy_on_an_undamped_payload() {
    let (line, sc) = reference();
    let chain = m16ib20().unwrap();
    let table = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        0.01,
        sc.duration(),
    )
    .unwrap();
    let payload = Payload {
        f_hz: 2.55,
        zeta: 0.0,
    };
    let settings = SimSettings {
        rtol: 1e-10,
        atol: 1e-12,
        after: 1.5,
        ..SimSettings::default()
    };
    let sim = simulate(&chain, &payload, |t| table.at(t), table.end(), &settings).unwrap();
    let k = payload.stiffness();
    let energy: Vec<f64> = sim
        .r
        .iter()
        .zip(&sim.v)
        .zip(&sim.t)
        .filter(|(_, t)| **t >= table.end())
        .map(|((r, v), _)| 0.5 * v * v + 0.5 * k * r * r)
        .collect();
    let e0 = energy[0];
    assert!(e0 > 1e-4, "the motion excites the payload: {e0}");
    let drift = energy.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-7 * e0, "energy drift {drift} of {e0}");
    // Undamped: the residual never settles.
    assert!(sim.residual_tip_accel > 1.0);
}

#[test]
fn zvd_shaped_reference_suppresses_the_residual_vibration() {
    let (line, sc) = reference();
    let chain = m16ib20().unwrap();
    let payload = Payload::default();
    let l = line.length();
    let tf = sc.duration();
    let raw = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        0.005,
        tf,
    )
    .unwrap();
    let settings = SimSettings::default();
    let r0 = simulate(&chain, &payload, |t| raw.at(t), tf, &settings).unwrap();
    let zvd = Shaper::zvd(payload.f_hz, payload.zeta).unwrap();
    let p = shape_path(
        |t| sc.eval(t)[0] / l,
        tf,
        &zvd,
        ShapingMode::Conventional,
        payload.f_hz,
        payload.zeta,
        1e-4,
        tf + zvd.delay(),
    )
    .unwrap();
    // Shaping is linear: shape s, ṡ and s̈ alike.
    let shaped = |t: f64| {
        let e = |i: usize| zvd.apply(|x| sc.eval(x)[i], t);
        [e(0), e(1), e(2)]
    };
    assert!((shaped(0.5)[0] / l - p.at(0.5)).abs() < 1e-6);
    let tab = JointTable::from_line(&line, shaped, 0.005, p.motion_time).unwrap();
    let r1 = simulate(&chain, &payload, |t| tab.at(t), p.motion_time, &settings).unwrap();
    println!(
        "reference residual {:.3} m/s², settling {:.2} s; ZVD {:.4} m/s², settling {:.2} s",
        r0.residual_tip_accel, r0.settling_time, r1.residual_tip_accel, r1.settling_time
    );
    assert!(r0.residual_tip_accel > 1.0);
    assert!(r1.residual_tip_accel < 0.02 * r0.residual_tip_accel);
    assert!(r1.settling_time < r0.settling_time);
}

#[test]
fn joint_table_jerk_is_the_derivative_of_its_acceleration() {
    let (line, sc) = reference();
    let table = JointTable::from_line(
        &line,
        |t| {
            let s = sc.eval(t);
            [s[0], s[1], s[2]]
        },
        0.01,
        sc.duration(),
    )
    .unwrap();
    let h = 1e-6;
    for t in [0.0123, 0.2345, 0.5555, 0.8421] {
        let j = table.with_jerk(t)[3];
        let (a, b) = (table.at(t - h).2, table.at(t + h).2);
        for i in 0..6 {
            let fd = (b[i] - a[i]) / (2.0 * h);
            assert!(
                (j[i] - fd).abs() <= 1e-4 * (1.0 + fd.abs()),
                "{t} {i}: {} vs {fd}",
                j[i]
            );
        }
    }
}
