//! Dynamics: the mass matrix is symmetric positive definite and agrees with RNEA, forward and
//! inverse dynamics are inverse to each other, Ṁ - 2C is skew-symmetric, energy is conserved in
//! a free simulation, gravity is the gradient of the potential, the URDF and DH models have the
//! same dynamics, and RNEA and CRBA match Pinocchio's reference values.
#![allow(clippy::needless_range_loop)]

use robotics::drives::Drives;
use robotics::dynamics::*;
use robotics::model::Chain;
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

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Smallest eigenvalue of a symmetric matrix by Jacobi rotations (test-only, small n).
fn min_eigenvalue(m: &[Vec<f64>]) -> f64 {
    let n = m.len();
    let mut a: Vec<Vec<f64>> = m.to_vec();
    for _ in 0..100 {
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    (0..n).map(|i| a[i][i]).fold(f64::INFINITY, f64::min)
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_equals_rnea_columns() {
    let chain = m16ib20().unwrap();
    for q in configs(20, 6, 2.5, 1) {
        let m = mass_matrix(&chain, &q).unwrap();
        let g = gravity_torques(&chain, &q).unwrap();
        for j in 0..6 {
            let mut e = vec![0.0; 6];
            e[j] = 1.0;
            let col = inverse_dynamics(&chain, &q, &[0.0; 6], &e).unwrap();
            for i in 0..6 {
                assert!((m[i][j] - m[j][i]).abs() < 1e-12, "symmetry");
                assert!((m[i][j] - (col[i] - g[i])).abs() < 1e-10, "CRBA vs RNEA");
            }
        }
        assert!(
            min_eigenvalue(&m) > 1e-3,
            "M(q) not positive definite at {q:?}"
        );
    }
}

#[test]
fn inverse_dynamics_of_forward_dynamics_is_identity() {
    let chain = m16ib20().unwrap();
    let drives = m16ib20_drives().unwrap();
    let qs = configs(20, 6, 2.5, 2);
    let qds = configs(20, 6, 2.0, 3);
    let taus = configs(20, 6, 300.0, 4);
    for ((q, qd), tau) in qs.iter().zip(&qds).zip(&taus) {
        let qdd = forward_dynamics(&chain, q, qd, tau).unwrap();
        let back = inverse_dynamics(&chain, q, qd, &qdd).unwrap();
        assert!(
            max_abs_diff(&back, tau) < 1e-9 * 300.0,
            "{back:?} vs {tau:?}"
        );
        // With the drives: R τ_m -> q̈ -> R τ_m.
        let qdd = drives.forward_dynamics(&chain, q, qd, tau).unwrap();
        let back = drives.scaled_motor_torque(&chain, q, qd, &qdd).unwrap();
        assert!(max_abs_diff(&back, tau) < 1e-9 * 300.0);
    }
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric_along_a_trajectory() {
    let chain = m16ib20().unwrap();
    let coef = configs(3, 6, 1.0, 5);
    let q_at = |t: f64| -> Vec<f64> {
        (0..6)
            .map(|i| coef[0][i] + coef[1][i] * t + coef[2][i] * t * t)
            .collect()
    };
    let qd_at =
        |t: f64| -> Vec<f64> { (0..6).map(|i| coef[1][i] + 2.0 * coef[2][i] * t).collect() };
    let h = 1e-5;
    for t in [0.0, 0.4, 1.1, 2.0] {
        let (q, qd) = (q_at(t), qd_at(t));
        let mp = mass_matrix(&chain, &q_at(t + h)).unwrap();
        let mm = mass_matrix(&chain, &q_at(t - h)).unwrap();
        let c = coriolis_matrix(&chain, &q, &qd).unwrap();
        // C q̇ is the Coriolis vector.
        let cv = coriolis_torques(&chain, &q, &qd).unwrap();
        let cqd: Vec<f64> = (0..6)
            .map(|i| (0..6).map(|j| c[i][j] * qd[j]).sum())
            .collect();
        assert!(max_abs_diff(&cv, &cqd) < 1e-10);
        let mut scale: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for i in 0..6 {
            for j in 0..6 {
                let n = |a: usize, b: usize| (mp[a][b] - mm[a][b]) / (2.0 * h) - 2.0 * c[a][b];
                scale = scale.max(n(i, j).abs());
                worst = worst.max((n(i, j) + n(j, i)).abs());
            }
        }
        assert!(scale > 1.0, "the test must see a nonzero Ṁ - 2C");
        assert!(
            worst < 1e-6 * scale,
            "Ṁ - 2C not skew: {worst} (scale {scale})"
        );
    }
}

/// Classical RK4 step of ẋ = f(x) (test-only; the transcription crate has the adaptive one).
fn rk4(x: &[f64], h: f64, f: &dyn Fn(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let add = |a: &[f64], b: &[f64], s: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + s * y).collect()
    };
    let k1 = f(x);
    let k2 = f(&add(x, &k1, h / 2.0));
    let k3 = f(&add(x, &k2, h / 2.0));
    let k4 = f(&add(x, &k3, h));
    (0..x.len())
        .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

fn simulate_energy_drift(chain: &Chain, drives: Option<&Drives>) -> (f64, f64) {
    let n = chain.dof();
    let energy = |x: &[f64]| -> f64 {
        let (q, qd) = x.split_at(n);
        let mut e = kinetic_energy(chain, q, qd).unwrap() + potential_energy(chain, q).unwrap();
        if let Some(d) = drives {
            for (r2j, v) in d.reflected_inertia().iter().zip(qd) {
                e += 0.5 * r2j * v * v;
            }
        }
        e
    };
    let f = |x: &[f64]| -> Vec<f64> {
        let (q, qd) = x.split_at(n);
        let zero = vec![0.0; n];
        let qdd = match drives {
            Some(d) => d.forward_dynamics(chain, q, qd, &zero).unwrap(),
            None => forward_dynamics(chain, q, qd, &zero).unwrap(),
        };
        qd.iter().chain(&qdd).copied().collect()
    };
    let mut x: Vec<f64> = vec![
        0.3, -0.2, 0.4, 0.5, -0.7, 0.2, 0.8, -0.5, 0.6, -1.0, 1.2, 2.0,
    ];
    let e0 = energy(&x);
    let mut ke_max: f64 = 0.0;
    let mut drift: f64 = 0.0;
    for _ in 0..1000 {
        x = rk4(&x, 1e-3, &f);
        drift = drift.max((energy(&x) - e0).abs());
        ke_max = ke_max.max(kinetic_energy(chain, &x[..n], &x[n..]).unwrap());
    }
    (drift, ke_max)
}

#[test]
fn energy_is_conserved_in_a_free_frictionless_simulation() {
    let chain = m16ib20().unwrap();
    // Falling under gravity for 1 s from a moving start: kinetic energy of hundreds of J
    // traded with potential energy, total conserved to RK4's accuracy.
    let (drift, ke) = simulate_energy_drift(&chain, None);
    assert!(ke > 50.0, "the motion must exchange energy (max KE {ke})");
    assert!(drift < 1e-6 * ke, "energy drift {drift} J (max KE {ke} J)");
    let drives = m16ib20_drives().unwrap();
    let (drift, ke) = simulate_energy_drift(&chain, Some(&drives));
    assert!(
        drift < 1e-6 * ke.max(1.0),
        "energy drift with rotors {drift} J"
    );
}

#[test]
fn gravity_torque_is_the_gradient_of_the_potential_energy() {
    let chain = m16ib20().unwrap();
    let h = 1e-6;
    for q in configs(5, 6, 2.0, 9) {
        let g = gravity_torques(&chain, &q).unwrap();
        for j in 0..6 {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[j] += h;
            qm[j] -= h;
            let fd = (potential_energy(&chain, &qp).unwrap()
                - potential_energy(&chain, &qm).unwrap())
                / (2.0 * h);
            assert!((fd - g[j]).abs() < 1e-5, "joint {j}: {fd} vs {}", g[j]);
        }
    }
}

#[test]
fn urdf_and_dh_models_have_the_same_dynamics() {
    let urdf = m16ib20().unwrap();
    let dh = m16ib20_dh().unwrap();
    let qs = configs(10, 6, 2.5, 21);
    let qds = configs(10, 6, 2.0, 22);
    let qdds = configs(10, 6, 3.0, 23);
    for ((q, qd), qdd) in qs.iter().zip(&qds).zip(&qdds) {
        let a = inverse_dynamics(&urdf, q, qd, qdd).unwrap();
        let b = inverse_dynamics(&dh, q, qd, qdd).unwrap();
        assert!(max_abs_diff(&a, &b) < 1e-9, "{a:?} vs {b:?}");
    }
}

/// Reference values from Pinocchio 4.1.0 (`pip install pin`), `buildModelFromUrdf` on the
/// shipped `models/m16ib20.urdf` (payload included, gravity (0, 0, -9.81)), `pin.rnea` and
/// `pin.crba`, computed while developing this crate.
#[test]
fn rnea_and_crba_match_pinocchio() {
    let chain = m16ib20().unwrap();
    struct Case {
        q: [f64; 6],
        qd: [f64; 6],
        qdd: [f64; 6],
        tau: [f64; 6],
        m: [[f64; 6]; 6],
    }
    let cases = [
        Case {
            q: [0.0; 6],
            qd: [0.0; 6],
            qdd: [0.0; 6],
            tau: [
                0.0,
                -161.67861000000002,
                161.67861000000002,
                0.0,
                21.47409,
                0.0,
            ],
            m: [
                [24.225879999999993, 0.0, 0.0, 0.0, 0.0, 0.0],
                [
                    0.0,
                    61.157799999999995,
                    -18.478329999999996,
                    0.0,
                    -2.13679,
                    0.0,
                ],
                [
                    0.0,
                    -18.478329999999996,
                    14.797729999999998,
                    0.0,
                    2.13679,
                    0.0,
                ],
                [0.0, 0.0, 0.0, 0.15825000000000006, 0.0, 0.10075],
                [0.0, -2.13679, 2.13679, 0.0, 0.51693, 0.0],
                [0.0, 0.0, 0.0, 0.10075, 0.0, 0.10075],
            ],
        },
        Case {
            q: [0.3, -0.4, 0.5, 0.7, -0.6, 0.9],
            qd: [0.5, -0.3, 0.8, -1.0, 0.6, 1.2],
            qdd: [1.0, 0.5, -0.8, 2.0, -1.5, 0.3],
            tau: [
                1.8916089641582636,
                172.1035629300471,
                50.450405918990484,
                5.25030286304051,
                14.034452914104397,
                0.19415467667767292,
            ],
            m: [
                [
                    7.450647873081502,
                    1.1331270471556043,
                    -0.568409782478193,
                    -0.5369363496633144,
                    0.47680123283797093,
                    -0.03808930658295634,
                ],
                [
                    1.1331270471556043,
                    70.05666048934597,
                    -22.52362377625186,
                    -1.0066455549223883,
                    -0.9691997821341225,
                    0.03664808133391696,
                ],
                [
                    -0.568409782478193,
                    -22.52362377625186,
                    13.989457063157754,
                    0.7127020695941929,
                    1.294308684298341,
                    -0.03664808133391696,
                ],
                [
                    -0.5369363496633144,
                    -1.0066455549223883,
                    0.7127020695941929,
                    0.2893747513694169,
                    0.0,
                    0.0831525632021501,
                ],
                [
                    0.47680123283797093,
                    -0.9691997821341225,
                    1.294308684298341,
                    0.0,
                    0.51693,
                    0.0,
                ],
                [
                    -0.03808930658295634,
                    0.03664808133391696,
                    -0.03664808133391696,
                    0.0831525632021501,
                    0.0,
                    0.10075,
                ],
            ],
        },
        Case {
            q: [-1.0, 0.8, -0.3, 1.5, 1.1, -2.0],
            qd: [-0.7, 0.4, 0.2, 0.9, -1.3, 0.5],
            qdd: [0.2, -1.1, 0.6, -0.4, 0.9, 1.7],
            tau: [
                -6.717514325432157,
                -568.4520413010979,
                124.87343138747518,
                -9.57023642994594,
                20.619394402412553,
                0.3251437122323573,
            ],
            m: [
                [
                    57.465207457399494,
                    0.28857102371569254,
                    -1.3325120505485044,
                    0.5930331734226921,
                    1.3502545574467086,
                    0.03784702114424518,
                ],
                [
                    0.28857102371569254,
                    52.01082904015285,
                    -12.872327592343952,
                    1.1630519068411236,
                    -1.7027092844731317,
                    -0.08956421852385607,
                ],
                [
                    -1.3325120505485044,
                    -12.872327592343952,
                    12.732696144535062,
                    -1.6058575578459238,
                    0.2836264956321791,
                    0.08956421852385607,
                ],
                [
                    0.5930331734226921,
                    1.1630519068411236,
                    -1.6058575578459238,
                    0.4849093697523894,
                    0.0,
                    0.04569980923362692,
                ],
                [
                    1.3502545574467086,
                    -1.7027092844731317,
                    0.2836264956321791,
                    0.0,
                    0.51693,
                    0.0,
                ],
                [
                    0.03784702114424518,
                    -0.08956421852385607,
                    0.08956421852385607,
                    0.04569980923362692,
                    0.0,
                    0.10075,
                ],
            ],
        },
    ];
    for c in &cases {
        let tau = inverse_dynamics(&chain, &c.q, &c.qd, &c.qdd).unwrap();
        assert!(max_abs_diff(&tau, &c.tau) < 1e-9, "{tau:?} vs {:?}", c.tau);
        let m = mass_matrix(&chain, &c.q).unwrap();
        for i in 0..6 {
            assert!(
                max_abs_diff(&m[i], &c.m[i]) < 1e-10,
                "row {i}: {:?} vs {:?}",
                m[i],
                c.m[i]
            );
        }
    }
}

#[test]
fn drive_data_carries_table_5_2_and_the_reflected_inertias() {
    let chain = m16ib20().unwrap();
    let d = m16ib20_drives().unwrap();
    d.check(&chain).unwrap();
    assert_eq!(
        d.torque_limits(),
        vec![1396.5, 1402.3, 382.7, 45.2, 44.6, 32.5]
    );
    // Every torque-rate limit is 15 x its torque limit (`models/README.md`).
    for (r, t) in d.torque_rate_limits().iter().zip(d.torque_limits()) {
        assert!((r - 15.0 * t).abs() < 1e-9);
    }
    let r2j = d.reflected_inertia();
    for (a, b) in r2j.iter().zip([27.3, 27.3, 9.4, 0.48, 0.50, 0.11]) {
        // `models/README.md` prints them to two significant digits.
        assert!(
            (a - b).abs() / b < 0.05,
            "R²J_m {a} vs models/README.md {b}"
        );
    }
    // The URDF's speed limits are Table 5.2's.
    for (j, v) in chain.joints.iter().zip(d.velocity_limits()) {
        assert!((j.limits.velocity - v).abs() < 1e-4);
    }
    // (6.2): R τ_m - τ = R J_m R q̈.
    let q = [0.1, 0.2, -0.3, 0.4, 0.5, -0.6];
    let qd = [0.3; 6];
    let qdd = [1.0, -2.0, 3.0, -1.0, 0.5, 2.0];
    let s = d.scaled_motor_torque(&chain, &q, &qd, &qdd).unwrap();
    let tau = inverse_dynamics(&chain, &q, &qd, &qdd).unwrap();
    for i in 0..6 {
        assert!((s[i] - tau[i] - r2j[i] * qdd[i]).abs() < 1e-9);
    }
    assert!(Drives::from_toml_str("[[drive]]\njoint = 1").is_err());
    let mut other = chain.clone();
    other.joints[0].name = "renamed".into();
    assert!(d.check(&other).is_err());
}
