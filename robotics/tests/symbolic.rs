//! The same generic robot code on `Expr` (compiled with ocp-ad) and on dual numbers gives the
//! `f64` numbers and their exact derivatives.
#![allow(clippy::needless_range_loop)]

use ocp_ad::{Dual, Expr, Function};
use robotics::dynamics::{inverse_dynamics, mass_matrix};
use robotics::kinematics::{jacobian, point_position};
use robotics::models::*;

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
fn compiled_symbolic_inverse_dynamics_equals_the_numeric_one() {
    let chain = m16ib20().unwrap();
    let q = Expr::symbols("q", 6);
    let qd = Expr::symbols("qd", 6);
    let qdd = Expr::symbols("qdd", 6);
    let tau = inverse_dynamics(&chain, &q, &qd, &qdd).unwrap();
    let inputs: Vec<Expr> = q.iter().chain(&qd).chain(&qdd).cloned().collect();
    let f = Function::new("rnea", &inputs, &tau).unwrap();
    let m_expr = mass_matrix(&chain, &q).unwrap();
    let m_flat: Vec<Expr> = m_expr.into_iter().flatten().collect();
    let fm = Function::new("crba", &q, &m_flat).unwrap();
    for ((a, b), c) in configs(5, 6, 2.0, 1)
        .iter()
        .zip(configs(5, 6, 1.5, 2))
        .zip(configs(5, 6, 3.0, 3))
    {
        let x: Vec<f64> = a.iter().chain(&b).chain(&c).copied().collect();
        let sym = f.eval(&x).unwrap();
        let num = inverse_dynamics(&chain, a, &b, &c).unwrap();
        for (s, n) in sym.iter().zip(&num) {
            assert!((s - n).abs() < 1e-9 * (1.0 + n.abs()), "{s} vs {n}");
        }
        let ms = fm.eval(a).unwrap();
        let mn: Vec<f64> = mass_matrix(&chain, a)
            .unwrap()
            .into_iter()
            .flatten()
            .collect();
        for (s, n) in ms.iter().zip(&mn) {
            assert!((s - n).abs() < 1e-10 * (1.0 + n.abs()));
        }
    }
}

#[test]
fn symbolic_jacobian_of_forward_kinematics_equals_the_geometric_jacobian() {
    let chain = m16ib20().unwrap();
    let q = Expr::symbols("q", 6);
    let p = [0.10, 0.0, 0.0];
    let x = point_position(&chain, &q, 5, p).unwrap();
    let jac = ocp_ad::jacobian(&[x.x, x.y, x.z], &q);
    let vals: Vec<Expr> = jac.entries.iter().map(|e| e.2.clone()).collect();
    let f = Function::new("jac", &q, &vals).unwrap();
    for qv in configs(5, 6, 2.0, 4) {
        let v = f.eval(&qv).unwrap();
        let j = jacobian(&chain, &qv, 5, p).unwrap();
        for ((r, c, _), val) in jac.entries.iter().zip(&v) {
            let expect = j.linear[*c][*r];
            assert!((val - expect).abs() < 1e-10, "({r},{c}) {val} vs {expect}");
        }
    }
}

#[test]
fn dual_torque_rate_equals_finite_differences_of_the_motor_torque() {
    let chain = m16ib20().unwrap();
    let drives = m16ib20_drives().unwrap();
    let c = configs(4, 6, 1.0, 8);
    let at = |t: f64| -> [Vec<f64>; 4] {
        let q = (0..6)
            .map(|i| c[0][i] + c[1][i] * t + c[2][i] * t * t + c[3][i] * t * t * t)
            .collect();
        let qd = (0..6)
            .map(|i| c[1][i] + 2.0 * c[2][i] * t + 3.0 * c[3][i] * t * t)
            .collect();
        let qdd = (0..6).map(|i| 2.0 * c[2][i] + 6.0 * c[3][i] * t).collect();
        let qddd = (0..6).map(|i| 6.0 * c[3][i]).collect();
        [q, qd, qdd, qddd]
    };
    let h = 1e-5;
    for t in [0.0, 0.5, 1.0] {
        let [q, qd, qdd, qddd] = at(t);
        let rate = drives
            .scaled_torque_rate(&chain, &q, &qd, &qdd, &qddd)
            .unwrap();
        let [qp, qdp, qddp, _] = at(t + h);
        let [qm, qdm, qddm, _] = at(t - h);
        let tp = drives
            .scaled_motor_torque(&chain, &qp, &qdp, &qddp)
            .unwrap();
        let tm = drives
            .scaled_motor_torque(&chain, &qm, &qdm, &qddm)
            .unwrap();
        for i in 0..6 {
            let fd = (tp[i] - tm[i]) / (2.0 * h);
            assert!(
                (fd - rate[i]).abs() < 1e-5 * (1.0 + fd.abs()),
                "joint {i}: {fd} vs {}",
                rate[i]
            );
        }
    }
    // Dual numbers also give Ṁ exactly: M(q + q̇ ε) has dual part Ṁ.
    let q: Vec<Dual> = c[0]
        .iter()
        .zip(&c[1])
        .map(|(a, b)| Dual::new(*a, *b))
        .collect();
    let md = mass_matrix(&chain, &q).unwrap();
    let mp = mass_matrix(&chain, &at(h)[0]).unwrap();
    let mm = mass_matrix(&chain, &at(-h)[0]).unwrap();
    for i in 0..6 {
        for j in 0..6 {
            let fd = (mp[i][j] - mm[i][j]) / (2.0 * h);
            assert!((fd - md[i][j].du).abs() < 1e-5 * (1.0 + fd.abs()));
        }
    }
}

#[test]
fn symbolic_torque_rate_equals_the_dual_one() {
    let chain = m16ib20().unwrap();
    let drives = m16ib20_drives().unwrap();
    let q = Expr::symbols("q", 6);
    let qd = Expr::symbols("qd", 6);
    let qdd = Expr::symbols("qdd", 6);
    let qddd = Expr::symbols("qddd", 6);
    let rate = drives
        .scaled_torque_rate_expr(&chain, &q, &qd, &qdd, &qddd)
        .unwrap();
    let inputs: Vec<Expr> = q
        .iter()
        .chain(&qd)
        .chain(&qdd)
        .chain(&qddd)
        .cloned()
        .collect();
    let f = Function::new("rate", &inputs, &rate).unwrap();
    let c = configs(4, 6, 1.5, 30);
    let x: Vec<f64> = c.iter().flatten().copied().collect();
    let sym = f.eval(&x).unwrap();
    let num = drives
        .scaled_torque_rate(&chain, &c[0], &c[1], &c[2], &c[3])
        .unwrap();
    for (s, n) in sym.iter().zip(&num) {
        assert!((s - n).abs() < 1e-9 * (1.0 + n.abs()), "{s} vs {n}");
    }
    // Non-symbol states are rejected.
    let q2: Vec<Expr> = q.iter().map(|x| x.clone() * 2.0).collect();
    assert!(drives
        .scaled_torque_rate_expr(&chain, &q2, &qd, &qdd, &qddd)
        .is_err());
}
