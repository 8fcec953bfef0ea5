//! Sphere models: the ports are collision-free, the straight joint-space lines between them run
//! into the corner spheres / the obstacle (as the thesis's initial guesses do), and the
//! constraint rows agree with the clearances.
#![allow(clippy::needless_range_loop)]

use robotics::collision::SphereModel;
use robotics::model::Chain;
use robotics::models::*;

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

/// Smallest clearance along the straight line, and whether the constraint rows agree with the
/// clearances at every sample.
fn sweep(chain: &Chain, model: &SphereModel, a: &[f64], b: &[f64]) -> f64 {
    let mut worst = f64::INFINITY;
    for k in 0..=200 {
        let q = lerp(a, b, k as f64 / 200.0);
        let cl = model.clearances(chain, &q).unwrap();
        let rows = model.constraints(chain, &q).unwrap();
        // The rows hold exactly when every clearance is at least ε.
        let ok_rows = rows.max_violation() <= 1e-12;
        let ok_cl = cl.min() >= model.epsilon - 1e-12;
        assert_eq!(
            ok_rows,
            ok_cl,
            "rows {} vs clearance {:?} at {q:?}",
            rows.max_violation(),
            cl
        );
        worst = worst.min(cl.min());
    }
    worst
}

#[test]
fn wafer_ports_are_clear_and_the_straight_lines_collide() {
    let chain = wafer_robot();
    let model = wafer_spheres();
    model.validate(&chain).unwrap();
    for q in [WAFER_PORT_LOWER, WAFER_PORT_RIGHT, WAFER_PORT_LEFT] {
        let rows = model.constraints(&chain, &q).unwrap();
        assert_eq!(rows.len(), 8 * 4 + 8 * 2);
        assert!(
            rows.max_violation() == 0.0,
            "port {q:?} violates {}",
            rows.max_violation()
        );
    }
    for target in [WAFER_PORT_RIGHT, WAFER_PORT_LEFT] {
        let worst = sweep(&chain, &model, &WAFER_PORT_LOWER, &target);
        assert!(
            worst < 0.0,
            "the straight line should hit a corner sphere (clearance {worst})"
        );
    }
}

#[test]
fn six_axis_start_and_target_are_clear_and_the_straight_line_hits_the_obstacle() {
    let chain = m16ib20().unwrap();
    let model = m16ib20_spheres();
    model.validate(&chain).unwrap();
    let deg = std::f64::consts::PI / 180.0;
    let q0: Vec<f64> = [-59.04, 41.64, -13.55, 0.0, -34.81, 59.04]
        .iter()
        .map(|d| d * deg)
        .collect();
    let qf: Vec<f64> = [59.04, 41.64, -13.55, 0.0, -34.81, -59.04]
        .iter()
        .map(|d| d * deg)
        .collect();
    for q in [&q0, &qf] {
        let cl = model.clearances(&chain, q).unwrap();
        assert!(cl.min() >= model.epsilon, "{cl:?}");
        // Tool pointing down at (0.6, ∓1.0, 0.35): TCP 0.10 m beyond the flange.
        let tcp = robotics::kinematics::point_position(&chain, q, 5, [0.10, 0.0, 0.0]).unwrap();
        assert!(
            (tcp.x - 0.6).abs() < 0.01
                && (tcp.y.abs() - 1.0).abs() < 0.01
                && (tcp.z - 0.35).abs() < 0.01,
            "{tcp:?}"
        );
    }
    let worst = sweep(&chain, &model, &q0, &qf);
    assert!(
        worst < 0.0,
        "the straight line should hit the obstacle (clearance {worst})"
    );
    // Through the intuitive middle point both halves are clear of the obstacle.
    let qm: Vec<f64> = [0.0, 0.0, -20.0, 0.0, -70.0, 0.0]
        .iter()
        .map(|d| d * deg)
        .collect();
    assert!(model.clearances(&chain, &qm).unwrap().obstacle > model.epsilon);
}

#[test]
fn invalid_sphere_models_are_rejected() {
    let chain = wafer_robot();
    let mut m = wafer_spheres();
    m.robot[0].link = 7;
    assert!(m.validate(&chain).is_err());
    let mut m = wafer_spheres();
    m.self_pairs.push((0, 0));
    assert!(m.constraints(&chain, &[0.0; 3]).is_err());
}
