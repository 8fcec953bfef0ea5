//! Kinematics: the URDF and DH models of the M-16iB agree, the flange is where
//! `models/README.md` says, the wafer ports map to their wafer centres, and the analytic Jacobians and point
//! accelerations equal finite differences.
#![allow(clippy::needless_range_loop)]

use robotics::kinematics::{
    angular_velocity_local, frame_pose, jacobian, link_motions, link_poses, point_acceleration,
    point_position,
};
use robotics::models::*;
use robotics::spatial::Transform;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn assert_pose_eq(a: &Transform<f64>, b: &Transform<f64>, tol: f64) {
    for i in 0..3 {
        assert!(close(a.pos[i], b.pos[i], tol), "pos {a:?} vs {b:?}");
        for j in 0..3 {
            assert!(
                close(a.rot.m[i][j], b.rot.m[i][j], tol),
                "rot {a:?} vs {b:?}"
            );
        }
    }
}

/// Deterministic pseudo-random configurations (a small LCG; no dependency needed).
fn configs(n: usize, dof: usize, scale: f64, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed;
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    (0..n)
        .map(|_| (0..dof).map(|_| scale * next()).collect())
        .collect()
}

#[test]
fn flange_at_zero_is_where_robot_models_says() {
    let chain = m16ib20().unwrap();
    let f = frame_pose(&chain, &[0.0; 6], "flange").unwrap();
    assert!(
        close(f.pos.x, 0.990, 1e-12) && close(f.pos.y, 0.0, 1e-12) && close(f.pos.z, 1.395, 1e-12)
    );
    // Every URDF joint has rpy = 0: at q = 0 the flange is parallel to base_link.
    assert_pose_eq(
        &f,
        &Transform::from_xyz_rpy([0.990, 0.0, 1.395], [0.0; 3]),
        1e-12,
    );
}

#[test]
fn urdf_and_dh_models_agree_on_the_flange_pose() {
    let urdf = m16ib20().unwrap();
    let dh = m16ib20_dh().unwrap();
    for q in configs(50, 6, 2.5, 7).into_iter().chain([vec![0.0; 6]]) {
        let a = frame_pose(&urdf, &q, "flange").unwrap();
        let b = frame_pose(&dh, &q, "flange").unwrap();
        assert_pose_eq(&a, &b, 1e-12);
        let t0 = frame_pose(&urdf, &q, "tool0").unwrap();
        let t1 = frame_pose(&dh, &q, "dh_tip").unwrap();
        assert_pose_eq(&t0, &t1, 1e-12);
    }
}

#[test]
fn wafer_ports_map_to_their_wafer_centres() {
    for (q, xy, heading) in [
        (WAFER_PORT_LOWER, [0.0, -0.25], -90.0f64),
        (WAFER_PORT_RIGHT, [0.50, 0.0], 0.0),
        (WAFER_PORT_LEFT, [-0.50, 0.0], 180.0),
    ] {
        let c = wafer_centre(&q).unwrap();
        // The ports are given to 4 decimals of a radian: 0.5 mm.
        assert!(
            close(c.x, xy[0], 5e-4) && close(c.y, xy[1], 5e-4),
            "{q:?} -> {c:?}"
        );
        let a: f64 = q.iter().sum();
        let dh = (a.to_degrees() - heading + 540.0).rem_euclid(360.0) - 180.0;
        assert!(dh.abs() < 0.01, "heading {a} vs {heading}");
    }
}

#[test]
fn jacobian_equals_finite_differences() {
    let chain = m16ib20().unwrap();
    let h = 1e-6;
    let p = [0.10, 0.02, -0.03];
    for q in configs(10, 6, 2.0, 11) {
        for link in 0..6 {
            let jac = jacobian(&chain, &q, link, p).unwrap();
            let poses = link_poses(&chain, &q).unwrap();
            for j in 0..6 {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[j] += h;
                qm[j] -= h;
                let xp = point_position(&chain, &qp, link, p).unwrap();
                let xm = point_position(&chain, &qm, link, p).unwrap();
                for k in 0..3 {
                    let fd = (xp[k] - xm[k]) / (2.0 * h);
                    assert!(close(fd, jac.linear[j][k], 1e-7), "linear {link} {j} {k}");
                }
                // Angular: (R(q+h) - R(q-h))/2h · Rᵀ = [J_ω]×.
                let rp = &link_poses(&chain, &qp).unwrap()[link].rot;
                let rm = &link_poses(&chain, &qm).unwrap()[link].rot;
                let r = &poses[link].rot;
                let mut w = [[0.0; 3]; 3];
                for a in 0..3 {
                    for b in 0..3 {
                        for c in 0..3 {
                            w[a][b] += (rp.m[a][c] - rm.m[a][c]) / (2.0 * h) * r.m[b][c];
                        }
                    }
                }
                let fd = [w[2][1], w[0][2], w[1][0]];
                for (k, fdk) in fd.iter().enumerate() {
                    assert!(close(*fdk, jac.angular[j][k], 1e-7), "angular {link} {j}");
                }
            }
        }
    }
}

#[test]
fn point_velocity_and_acceleration_equal_finite_differences_along_a_motion() {
    let chain = m16ib20().unwrap();
    let p = [0.10, 0.0, 0.0];
    // q(t) = a + b t + c t² + d t³.
    let coef = configs(4, 6, 1.0, 3);
    let at = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let q = (0..6)
            .map(|i| coef[0][i] + coef[1][i] * t + coef[2][i] * t * t + coef[3][i] * t * t * t)
            .collect();
        let qd = (0..6)
            .map(|i| coef[1][i] + 2.0 * coef[2][i] * t + 3.0 * coef[3][i] * t * t)
            .collect();
        let qdd = (0..6)
            .map(|i| 2.0 * coef[2][i] + 6.0 * coef[3][i] * t)
            .collect();
        (q, qd, qdd)
    };
    let h = 1e-4;
    for t in [0.0, 0.3, 0.9] {
        let (q, qd, qdd) = at(t);
        let m = &link_motions(&chain, &q, &qd, &qdd).unwrap()[5];
        let acc = point_acceleration(&chain, &q, &qd, &qdd, 5, p).unwrap();
        let xp = point_position(&chain, &at(t + h).0, 5, p).unwrap();
        let x0 = point_position(&chain, &q, 5, p).unwrap();
        let xm = point_position(&chain, &at(t - h).0, 5, p).unwrap();
        let v = m.point_velocity(p);
        for k in 0..3 {
            let fdv = (xp[k] - xm[k]) / (2.0 * h);
            let fda = (xp[k] - 2.0 * x0[k] + xm[k]) / (h * h);
            assert!(close(fdv, v[k], 1e-6), "velocity");
            assert!(
                close(fda, acc[k], 1e-4 * (1.0 + fda.abs())),
                "acc {fda} {:?}",
                acc
            );
        }
        // Tool-frame angular velocity: ω_local = Rᵀ ω with [ω]× = Ṙ Rᵀ.
        let wl = angular_velocity_local(&chain, &q, &qd, 5).unwrap();
        let w = m.pose.rot.mul_vec(&wl);
        let rp = &link_poses(&chain, &at(t + h).0).unwrap()[5].rot;
        let rm = &link_poses(&chain, &at(t - h).0).unwrap()[5].rot;
        let mut s = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                for c in 0..3 {
                    s[a][b] += (rp.m[a][c] - rm.m[a][c]) / (2.0 * h) * m.pose.rot.m[b][c];
                }
            }
        }
        for (k, fd) in [s[2][1], s[0][2], s[1][0]].iter().enumerate() {
            assert!(close(*fd, w[k], 1e-6), "omega");
        }
    }
}

#[test]
fn wafer_acceleration_is_the_second_derivative_of_the_wafer_centre() {
    let q0 = WAFER_PORT_LOWER;
    let v = [1.0, -0.5, 0.7];
    let a = [0.3, 0.2, -0.4];
    let at = |t: f64| -> Vec<f64> {
        (0..3)
            .map(|i| q0[i] + v[i] * t + 0.5 * a[i] * t * t)
            .collect()
    };
    let h = 1e-4;
    let acc = wafer_acceleration(&q0, &v, &a).unwrap();
    let (p, c, m) = (
        wafer_centre(&at(h)).unwrap(),
        wafer_centre(&at(0.0)).unwrap(),
        wafer_centre(&at(-h)).unwrap(),
    );
    for k in 0..2 {
        let fd = (p[k] - 2.0 * c[k] + m[k]) / (h * h);
        assert!(close(fd, acc[k], 1e-5), "{fd} vs {:?}", acc);
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let chain = m16ib20().unwrap();
    assert!(link_poses(&chain, &[0.0; 5]).is_err());
    assert!(frame_pose(&chain, &[0.0; 6], "no_such_frame").is_err());
    assert!(jacobian(&chain, &[0.0; 6], 6, [0.0; 3]).is_err());
    assert!(robotics::model::Chain::from_urdf_str("<robot", "tool0").is_err());
    assert!(robotics::model::Chain::from_urdf_str(M16IB20_URDF, "nowhere").is_err());
}

#[test]
fn inverse_kinematics_recovers_chapter_6_reference_poses() {
    use robotics::ik::{inverse_kinematics, IkTarget};
    let chain = m16ib20().unwrap();
    // Tool pointing down (flange normal, link 6's +x, along -z), tool X (link 6's +y) along +x.
    let down = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]];
    let q_init: Vec<f64> = [0.0, 20.0, -20.0, 0.0, -50.0, -90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    for (x, expect) in [
        (0.75, [0.0, 2.98, -46.13, 0.0, -40.89, -90.0]),
        (1.45, [0.0, 49.71, 24.64, 0.0, -64.93, -90.0]),
    ] {
        let target = IkTarget {
            link: 5,
            point: [0.10, 0.0, 0.0],
            position: [x, 0.0, 0.60],
            rotation: Some(down),
        };
        let q = inverse_kinematics(&chain, &target, &q_init, 1e-10, 200).unwrap();
        for (a, b) in q.iter().zip(expect) {
            // The example's angles are given to 0.01 deg.
            assert!(
                (a.to_degrees() - b).abs() < 0.01,
                "{:?} vs {expect:?}",
                q.iter().map(|v| v.to_degrees()).collect::<Vec<_>>()
            );
        }
        let p = point_position(&chain, &q, 5, [0.10, 0.0, 0.0]).unwrap();
        assert!(close(p.x, x, 1e-9) && close(p.y, 0.0, 1e-9) && close(p.z, 0.60, 1e-9));
    }
    // Out of reach: an error, not a panic.
    let far = IkTarget {
        link: 5,
        point: [0.0; 3],
        position: [5.0, 0.0, 0.0],
        rotation: None,
    };
    assert!(inverse_kinematics(&chain, &far, &q_init, 1e-10, 100).is_err());
}

#[test]
fn rotation_vector_inverts_rodrigues() {
    use robotics::ik::rotation_vector;
    use robotics::spatial::Mat3;
    for (axis, angle) in [
        ([0.0, 0.0, 1.0], 0.3),
        ([0.6, 0.0, 0.8], 2.0),
        ([0.0, 1.0, 0.0], std::f64::consts::PI - 1e-5),
        ([1.0, 0.0, 0.0], 1e-12),
        ([0.0, 0.0, -1.0], 4e-9),
        ([0.48, 0.6, 0.64], 2.5),
        ([0.0, 0.6, -0.8], 3.0),
    ] {
        let r = Mat3::rot_axis(axis.into(), angle);
        let v = rotation_vector(&r.m);
        for k in 0..3 {
            assert!(
                close(v[k], axis[k] * angle, 1e-6),
                "{v:?} vs {axis:?} * {angle}"
            );
        }
    }
}

#[test]
fn tool_motion_is_the_world_motion_in_tool_axes() {
    use robotics::kinematics::tool_motion;
    let chain = m16ib20().unwrap();
    let q = [0.2, 0.3, -0.4, 0.5, -0.6, 0.7];
    let qd = [0.5, -0.4, 0.3, -0.2, 0.6, -0.7];
    let qdd = [1.0, 0.5, -1.5, 2.0, -0.5, 0.3];
    let p = [0.10, 0.0, 0.0];
    let tm = tool_motion(&chain, &q, &qd, &qdd, 5, p).unwrap();
    let m = &link_motions(&chain, &q, &qd, &qdd).unwrap()[5];
    let a = point_acceleration(&chain, &q, &qd, &qdd, 5, p).unwrap();
    // Tool-frame components are projections on the tool axes (columns of the rotation).
    for k in 0..3 {
        let axis = m.pose.rot.column(k);
        assert!(close(tm.acceleration[k], axis.dot(&a), 1e-12));
        assert!(close(tm.velocity[k], axis.dot(&m.point_velocity(p)), 1e-12));
        assert!(close(tm.omega[k], axis.dot(&m.omega), 1e-12));
    }
    // Speed is frame-independent.
    assert!(close(tm.velocity.norm(), m.point_velocity(p).norm(), 1e-12));
}
