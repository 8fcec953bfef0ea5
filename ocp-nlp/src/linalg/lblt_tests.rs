//! Tests of [`SparseLblt`]: residuals and inertia against dense references.

use super::super::{DenseBunchKaufman, FactorError, Inertia, LowerPattern, SparseLdlt};
use super::*;
use faer::Mat;
use proptest::prelude::*;

/// The pattern and values of the symmetric matrix given by `(row, col, value)` triplets.
fn assemble(dim: usize, entries: &[(usize, usize, f64)]) -> (LowerPattern, Vec<f64>) {
    let pairs: Vec<(usize, usize)> = entries.iter().map(|&(r, c, _)| (r, c)).collect();
    let (pat, slot) = LowerPattern::from_pairs(dim, &pairs);
    let mut v = vec![0.0; pat.nnz()];
    for (k, &s) in slot.iter().enumerate() {
        v[s] += entries[k].2;
    }
    (pat, v)
}

/// The inertia from a dense symmetric eigen-decomposition (eigenvalues within `tol` of zero
/// count as zero).
fn dense_inertia(pat: &LowerPattern, v: &[f64], tol: f64) -> Inertia {
    let n = pat.dim;
    let mut a = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for k in pat.col_ptr[j]..pat.col_ptr[j + 1] {
            let i = pat.row_idx[k];
            a[(i, j)] = v[k];
            a[(j, i)] = v[k];
        }
    }
    let eig = a.self_adjoint_eigenvalues(Side::Lower).unwrap();
    let mut inertia = Inertia::default();
    for e in eig {
        if e.abs() <= tol {
            inertia.zero += 1;
        } else if e > 0.0 {
            inertia.positive += 1;
        } else {
            inertia.negative += 1;
        }
    }
    inertia
}

/// `max |A x - b| / (max |A| max |x| + max |b|)`.
fn residual_ratio(pat: &LowerPattern, v: &[f64], x: &[f64], b: &[f64]) -> f64 {
    let mut ax = vec![0.0; b.len()];
    pat.sym_matvec(v, x, &mut ax);
    let max = |s: &[f64]| s.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let r: Vec<f64> = ax.iter().zip(b).map(|(a, b)| a - b).collect();
    max(&r) / (max(v) * max(x) + max(b))
}

/// Factorises, checks the inertia against the eigenvalues and the solve's residual.
fn check(pat: &LowerPattern, v: &[f64]) -> Result<SparseLblt, TestCaseError> {
    let mut s = SparseLblt::default();
    s.analyze(pat).unwrap();
    let info = s.factor(v, 0.0).unwrap();
    prop_assert_eq!(info.inertia, dense_inertia(pat, v, 0.0));
    let b: Vec<f64> = (0..pat.dim).map(|i| (i as f64 * 0.7).sin() + 0.1).collect();
    let mut x = b.clone();
    s.solve(&mut x).unwrap();
    let r = residual_ratio(pat, v, &x, &b);
    prop_assert!(r < 1e-10, "residual ratio {}", r);
    Ok(s)
}

/// A KKT matrix `[[H, Jᵀ], [J, 0]]` with `H` diagonal (`h`, zeros allowed), `J` given by
/// `(row, col, value)` and the constraint block exactly zero.
fn kkt(h: &[f64], m: usize, jac: &[(usize, usize, f64)]) -> (LowerPattern, Vec<f64>) {
    let n = h.len();
    let mut e: Vec<(usize, usize, f64)> = h.iter().enumerate().map(|(i, &d)| (i, i, d)).collect();
    e.extend((n..n + m).map(|i| (i, i, 0.0)));
    e.extend(jac.iter().map(|&(r, c, a)| (n + r, c, a)));
    assemble(n + m, &e)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Random sparse symmetric indefinite matrices (a random diagonal of either sign, zeros
    /// included, and random off-diagonal entries): the residual of the solve is at rounding
    /// level and the inertia is the eigenvalues' signs.
    #[test]
    fn random_indefinite_matrices_are_solved_with_their_inertia(
        dim in 2usize..40,
        diag in proptest::collection::vec(-3i32..4, 40),
        off in proptest::collection::vec((0usize..40, 0usize..40, -2.0f64..2.0), 0..120),
    ) {
        let mut e: Vec<(usize, usize, f64)> =
            (0..dim).map(|i| (i, i, f64::from(diag[i]))).collect();
        // A chain keeps it connected (so that the eliminations interact).
        e.extend((1..dim).map(|i| (i, i - 1, 1.0)));
        e.extend(off.iter().map(|&(r, c, a)| (r % dim, c % dim, a)).filter(|&(r, c, _)| r != c));
        let (pat, v) = assemble(dim, &e);
        // Skip the (measure-zero, but possible with integer diagonals) singular draws.
        let n = pat.dim;
        let mut a = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for k in pat.col_ptr[j]..pat.col_ptr[j + 1] {
                a[(pat.row_idx[k], j)] = v[k];
                a[(j, pat.row_idx[k])] = v[k];
            }
        }
        let eig = a.self_adjoint_eigenvalues(Side::Lower).unwrap();
        let smallest = eig.iter().fold(f64::INFINITY, |m, e| m.min(e.abs()));
        prop_assume!(smallest > 1e-6);
        check(&pat, &v)?;
    }

    /// Random KKT matrices with a zero constraint block and a Hessian diagonal with zeros
    /// (variables that appear only linearly): the unpivoted LDLᵀ meets exact zero pivots on
    /// many of them; the pivoting one solves all nonsingular ones with inertia (n, m, 0).
    #[test]
    fn random_kkt_matrices_with_zero_diagonals(
        n in 2usize..25,
        h in proptest::collection::vec(0i32..3, 25),
        jac in proptest::collection::vec((0usize..25, 0usize..25, 0.5f64..2.0), 1..60),
    ) {
        let m = (n / 2).max(1);
        let mut j: Vec<(usize, usize, f64)> =
            jac.iter().map(|&(r, c, a)| (r % m, c % n, a)).collect();
        // Row r has the variable r: J has full row rank structurally.
        j.extend((0..m).map(|r| (r, r, 1.0)));
        let h: Vec<f64> = h[..n].iter().map(|&d| f64::from(d)).collect();
        let (pat, v) = kkt(&h, m, &j);
        let want = dense_inertia(&pat, &v, 1e-9);
        prop_assume!(want.zero == 0);
        let mut s = check(&pat, &v)?;
        let info = s.factor(&v, 0.0).unwrap();
        prop_assert_eq!(info.inertia.negative, want.negative);
    }
}

/// `[[0, 1], [1, 0]]` (and the same 2x2 inside a larger KKT matrix whose Hessian is zero):
/// every diagonal pivot is zero, so only a 2x2 pivot factorises it. The unpivoted LDLᵀ
/// fails on it; the pivoting one reports one positive and one negative eigenvalue per pair.
#[test]
fn zero_diagonals_need_two_by_two_pivots() {
    let (pat, v) = assemble(2, &[(0, 0, 0.0), (1, 1, 0.0), (1, 0, 1.0)]);
    let mut ldlt = SparseLdlt::default();
    ldlt.analyze(&pat).unwrap();
    assert!(matches!(
        ldlt.factor(&v, 0.0),
        Err(FactorError::Singular { .. })
    ));
    let s = check(&pat, &v).unwrap();
    assert_eq!(s.n_two_by_two(), 1);
    // min x1 + x2 + x3 subject to x1 + x2 = 1, x2 + x3 = 1: H = 0, J has full rank.
    let (pat, v) = kkt(
        &[0.0, 0.0, 0.0],
        2,
        &[(0, 0, 1.0), (0, 1, 1.0), (1, 1, 1.0), (1, 2, 1.0)],
    );
    assert_eq!(
        dense_inertia(&pat, &v, 1e-12),
        Inertia {
            positive: 2,
            negative: 2,
            zero: 1
        }
    );
    // Singular (H vanishes on the null space (1, -1, 1) of J): an error, a zero eigenvalue,
    // or pivots perturbed statically and a solve whose residual shows that a right-hand side
    // outside the range has no solution; never a silently wrong answer.
    let mut s = SparseLblt::default();
    s.analyze(&pat).unwrap();
    match s.factor(&v, 1e-12) {
        Err(FactorError::Singular { .. }) => {}
        Ok(info) if info.inertia.zero > 0 => {}
        Ok(_) => {
            assert!(s.static_pivots() > 0);
            let b = [1.0, -1.0, 1.0, 0.0, 0.0];
            let mut x = b.to_vec();
            assert!(matches!(s.solve(&mut x), Err(FactorError::Singular { .. })));
        }
        Err(e) => panic!("{e}"),
    }
    // With H = diag(1, 0, 1) it is nonsingular with inertia (3, 2, 0).
    let (pat, v) = kkt(
        &[1.0, 0.0, 1.0],
        2,
        &[(0, 0, 1.0), (0, 1, 1.0), (1, 1, 1.0), (1, 2, 1.0)],
    );
    let s = check(&pat, &v).unwrap();
    assert!(s.n_supernodes() >= 1);
}

/// Values of the wrong length, non-finite values and a solve before a factorisation are
/// errors; the solver stays usable afterwards.
#[test]
fn bad_input_is_an_error_and_the_solver_recovers() {
    let (pat, v) = assemble(3, &[(0, 0, 2.0), (1, 1, -1.0), (2, 0, 1.0), (2, 2, 0.0)]);
    let mut s = SparseLblt::default();
    let mut x = vec![1.0; 3];
    assert_eq!(s.factor(&v, 0.0), Err(FactorError::NotFactored));
    s.analyze(&pat).unwrap();
    assert_eq!(s.solve(&mut x), Err(FactorError::NotFactored));
    assert_eq!(
        s.factor(&v[..2], 0.0),
        Err(FactorError::WrongLength {
            expected: v.len(),
            got: 2
        })
    );
    let mut nan = v.clone();
    nan[1] = f64::NAN;
    assert!(matches!(
        s.factor(&nan, 0.0),
        Err(FactorError::Singular { .. })
    ));
    let info = s.factor(&v, 0.0).unwrap();
    assert_eq!(info.inertia, dense_inertia(&pat, &v, 0.0));
    assert_eq!(
        s.solve(&mut [0.0; 2]),
        Err(FactorError::WrongLength {
            expected: 3,
            got: 2
        })
    );
    s.solve(&mut x).unwrap();
    assert!(residual_ratio(&pat, &v, &x, &[1.0; 3]) < 1e-14);
}

/// The dense KKT test matrices of the module agree with the dense Bunch–Kaufman solution.
#[test]
fn agrees_with_dense_bunch_kaufman() {
    let mut e = Vec::new();
    let n = 30;
    for i in 0..n {
        e.push((
            i,
            i,
            if i % 3 == 0 {
                0.0
            } else {
                1.0 + i as f64 * 0.1
            },
        ));
        if i + 1 < n {
            e.push((i + 1, i, 0.3));
        }
    }
    for r in 0..10 {
        e.push((n + r, n + r, 0.0));
        for c in [r, 3 * r % n, (7 * r + 2) % n] {
            e.push((n + r, c, 1.0 + 0.05 * c as f64));
        }
    }
    let (pat, v) = assemble(n + 10, &e);
    let mut dense = DenseBunchKaufman::default();
    dense.analyze(&pat).unwrap();
    let di = dense.factor(&v, 0.0).unwrap();
    let mut s = check(&pat, &v).unwrap();
    let si = s.factor(&v, 0.0).unwrap();
    assert_eq!(si.inertia, di.inertia);
    let b: Vec<f64> = (0..n + 10).map(|i| i as f64).collect();
    let (mut xs, mut xd) = (b.clone(), b.clone());
    s.solve(&mut xs).unwrap();
    dense.solve(&mut xd).unwrap();
    let diff = xs
        .iter()
        .zip(&xd)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(diff < 1e-9, "{diff}");
}

/// The KKT matrix of a real problem: the double integrator `x' = v, v' = u` by explicit
/// Euler over `N` stages, minimising `h sum u²` from rest at 0 to rest at 1. The states
/// have zero curvature (the Hessian is `2h` on the controls only) and the constraint block
/// is zero, so most diagonal pivots vanish. The pivoting factorisation gives the inertia
/// `(n, m, 0)` of the eigenvalues and an accurate (refined) solve, at several sizes.
#[test]
fn double_integrator_kkt_matrix() {
    for stages in [5usize, 40, 300] {
        let h = 1.0 / stages as f64;
        // Variables per stage k: x_k, v_k (k = 0..=N), u_k (k < N).
        let (x, v, u) = (|k: usize| 3 * k, |k: usize| 3 * k + 1, |k: usize| 3 * k + 2);
        let n = 3 * stages + 2;
        let mut hess = vec![0.0; n];
        for k in 0..stages {
            hess[u(k)] = 2.0 * h;
        }
        let mut jac = Vec::new();
        let mut row = 0;
        for k in 0..stages {
            // x_{k+1} - x_k - h v_k = 0 and v_{k+1} - v_k - h u_k = 0.
            jac.extend([(row, x(k + 1), 1.0), (row, x(k), -1.0), (row, v(k), -h)]);
            jac.extend([
                (row + 1, v(k + 1), 1.0),
                (row + 1, v(k), -1.0),
                (row + 1, u(k), -h),
            ]);
            row += 2;
        }
        for var in [x(0), v(0), x(stages), v(stages)] {
            jac.push((row, var, 1.0));
            row += 1;
        }
        let (pat, vals) = kkt(&hess, row, &jac);
        let want = dense_inertia(&pat, &vals, 1e-12);
        assert_eq!((want.positive, want.negative, want.zero), (n, row, 0));
        let mut s = check(&pat, &vals).unwrap();
        let info = s.factor(&vals, 0.0).unwrap();
        assert_eq!(info.inertia, want, "N = {stages}");
    }
}
