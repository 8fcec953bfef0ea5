//! The KKT linear solver: a symmetric indefinite factorisation that reports its inertia.
//!
//! All calls into faer live in this module (with our simplicial numeric kernel beside faer's
//! supernodal one), behind the [`SymmetricSolver`] trait: symbolic
//! analysis once per pattern ([`SymmetricSolver::analyze`]), numeric factorisation per
//! iteration ([`SymmetricSolver::factor`], returning the inertia read from the block-diagonal
//! factor by Sylvester's law of inertia), and solves with the current factor.

mod dense;
mod lblt;
mod simplicial;
mod sparse;

pub use dense::DenseBunchKaufman;
pub use lblt::SparseLblt;
pub use sparse::SparseLdlt;

use thiserror::Error;

/// A symmetric sparsity pattern: the lower triangle (`row >= col`) in compressed columns.
#[derive(Debug, Clone, PartialEq)]
pub struct LowerPattern {
    /// Matrix dimension.
    pub dim: usize,
    /// Column pointers, length `dim + 1`.
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column, `row >= col`.
    pub row_idx: Vec<usize>,
}

impl LowerPattern {
    /// Builds a pattern from `(row, col)` pairs (either triangle; mirrored into the lower one,
    /// duplicates merged). Returns the pattern and, for every input pair, its slot in the
    /// value array, so that values given in input order can be scattered (and summed).
    pub fn from_pairs(dim: usize, pairs: &[(usize, usize)]) -> (LowerPattern, Vec<usize>) {
        let lower = |&(r, c): &(usize, usize)| if r >= c { (r, c) } else { (c, r) };
        // Sorted by (col, row) with two stable counting sorts (by row, then by column): the
        // analysis runs once per NLP, and a comparison sort of the pairs was a tenth of it.
        let (_, by_row) = counting_sort(dim, (0..pairs.len()).map(|k| (lower(&pairs[k]).0, k)));
        let (_, order) = counting_sort(dim, by_row.iter().map(|&k| (lower(&pairs[k]).1, k)));
        let mut col_ptr = vec![0usize; dim + 1];
        let mut row_idx = Vec::with_capacity(order.len());
        let mut slot = vec![0usize; pairs.len()];
        let mut last: Option<(usize, usize)> = None;
        for &k in &order {
            let (r, c) = lower(&pairs[k]);
            if last != Some((c, r)) {
                row_idx.push(r);
                col_ptr[c + 1] += 1;
                last = Some((c, r));
            }
            slot[k] = row_idx.len() - 1;
        }
        for j in 0..dim {
            col_ptr[j + 1] += col_ptr[j];
        }
        (
            LowerPattern {
                dim,
                col_ptr,
                row_idx,
            },
            slot,
        )
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// `y = A x` for the symmetric matrix with this lower pattern and `values`.
    pub fn sym_matvec(&self, values: &[f64], x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.dim {
            for k in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[k];
                let a = values[k];
                y[i] += a * x[j];
                if i != j {
                    y[j] += a * x[i];
                }
            }
        }
    }
}

/// Stable counting sort of `(key, item)` pairs with keys below `n_keys`: where each key's run
/// starts (`n_keys + 1` pointers, as compressed columns) and the items in key order.
fn counting_sort<T: Copy + Default>(
    n_keys: usize,
    pairs: impl Iterator<Item = (usize, T)> + Clone,
) -> (Vec<usize>, Vec<T>) {
    let mut start = vec![0usize; n_keys + 1];
    for (key, _) in pairs.clone() {
        start[key + 1] += 1;
    }
    for k in 0..n_keys {
        start[k + 1] += start[k];
    }
    let mut next = start.clone();
    let mut sorted = vec![T::default(); start[n_keys]];
    for (key, item) in pairs {
        sorted[next[key]] = item;
        next[key] += 1;
    }
    (start, sorted)
}

/// Inertia of a symmetric matrix: the numbers of positive, negative and zero eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Inertia {
    /// Positive eigenvalues.
    pub positive: usize,
    /// Negative eigenvalues.
    pub negative: usize,
    /// Zero (numerically singular) eigenvalues.
    pub zero: usize,
}

/// What a numeric factorisation found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorInfo {
    /// The inertia read from the block-diagonal factor.
    pub inertia: Inertia,
    /// Nonzeros in the factor `L` (a measure of fill-in).
    pub nnz_factor: usize,
}

/// A failed analysis or factorisation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FactorError {
    /// The symbolic analysis failed (e.g. out of memory, index overflow).
    #[error("symbolic analysis failed: {0}")]
    Analysis(String),
    /// A pivot was exactly zero or not finite: the matrix is (numerically) singular.
    #[error("singular matrix (pivot {index})")]
    Singular {
        /// The failing pivot, informative only.
        index: usize,
    },
    /// The values do not match the analysed pattern.
    #[error("expected {expected} values, got {got}")]
    WrongLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// `factor` was not called (successfully) before `solve`.
    #[error("no factorisation available")]
    NotFactored,
}

/// A direct solver for symmetric indefinite systems that reports inertia.
pub trait SymmetricSolver {
    /// Symbolic analysis of the pattern (ordering, elimination tree); once per pattern.
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError>;
    /// Numeric factorisation of the matrix with the analysed pattern and these values.
    /// Pivots (or 2x2 block eigenvalues) of magnitude at most `zero_tol` count as zero
    /// eigenvalues in the reported inertia.
    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError>;
    /// Overwrites `rhs` with the solution of `A x = rhs` for the last factorised matrix.
    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), FactorError>;
    /// The indices whose pivot is their bare diagonal entry, whatever the values: those the
    /// analysed ordering eliminates before all of their neighbours (none for a pivoting
    /// factorisation). A zero diagonal there is a zero pivot.
    fn bare_pivots(&self) -> &[usize] {
        &[]
    }
    /// The expected sign of each index's pivot (`+1` for the primal, `-1` for the dual rows
    /// of a KKT matrix): where a factorisation pivots statically, it perturbs a zero pivot in
    /// this direction. The others ignore it.
    fn set_pivot_signs(&mut self, _signs: &[i8]) {}
    /// Pivots perturbed statically in the last factorisation (their solves need the
    /// caller's iterative refinement against the unperturbed matrix).
    fn static_pivots(&self) -> usize {
        0
    }
}

/// The inverse of the ordering `perm` (`perm[new] = old`): `inv[old] = new`; an error if
/// `perm` is not a permutation of `0..n`.
fn inverse_permutation(perm: &[usize], n: usize) -> Result<Vec<usize>, FactorError> {
    let bad = || FactorError::Analysis("the ordering is not a permutation".into());
    if perm.len() != n {
        return Err(bad());
    }
    let mut inv = vec![usize::MAX; n];
    for (new, &old) in perm.iter().enumerate() {
        if old >= n || inv[old] != usize::MAX {
            return Err(bad());
        }
        inv[old] = new;
    }
    Ok(inv)
}

/// The indices of `pattern` that the ordering with inverse `inv` ([`inverse_permutation`])
/// eliminates before all of their neighbours.
fn bare_pivots(pattern: &LowerPattern, inv: &[usize]) -> Vec<usize> {
    let mut bare = vec![true; pattern.dim];
    for c in 0..pattern.dim {
        for &r in &pattern.row_idx[pattern.col_ptr[c]..pattern.col_ptr[c + 1]] {
            if r != c {
                // The later of the two has an earlier neighbour.
                bare[if inv[r] > inv[c] { r } else { c }] = false;
            }
        }
    }
    (0..pattern.dim).filter(|&i| bare[i]).collect()
}

/// Counts the inertia of the block-diagonal `B` of `P A P' = L B L'` given as 1x1 pivots
/// `diag[i]` (with `subdiag[i] == 0`) and 2x2 blocks `[diag[i] sub[i]; sub[i] diag[i+1]]`.
/// A pivot of magnitude at most `tiny` is counted as zero.
fn block_inertia(diag: &[f64], subdiag: Option<&[f64]>, tiny: f64) -> Inertia {
    let mut inertia = Inertia::default();
    let count = |d: f64, inertia: &mut Inertia| {
        if !d.is_finite() || d.abs() <= tiny {
            inertia.zero += 1;
        } else if d > 0.0 {
            inertia.positive += 1;
        } else {
            inertia.negative += 1;
        }
    };
    let n = diag.len();
    let mut i = 0;
    while i < n {
        let s = subdiag.map_or(0.0, |s| s[i]);
        if s != 0.0 && i + 1 < n {
            let (a, c) = (diag[i], diag[i + 1]);
            let det = a * c - s * s;
            // Eigenvalues of the 2x2 block.
            let h = 0.5 * (a + c);
            let r = (0.25 * (a - c) * (a - c) + s * s).sqrt();
            let (l1, l2) = if det < 0.0 {
                (h + r, h - r)
            } else {
                // Same sign: the smaller one from the determinant, without cancellation.
                let big = if h >= 0.0 { h + r } else { h - r };
                (big, if big != 0.0 { det / big } else { 0.0 })
            };
            count(l1, &mut inertia);
            count(l2, &mut inertia);
            i += 2;
        } else {
            count(diag[i], &mut inertia);
            i += 1;
        }
    }
    inertia
}

/// Which factorisation the interior-point solver uses (see `Options::linear_solver`).
pub fn new_solver(dense: bool) -> Box<dyn SymmetricSolver> {
    new_solver_of(if dense {
        SolverKind::DenseBunchKaufman
    } else {
        SolverKind::SparseLdlt
    })
}

/// The factorisations behind [`SymmetricSolver`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// [`DenseBunchKaufman`].
    DenseBunchKaufman,
    /// [`SparseLdlt`] (no pivoting).
    SparseLdlt,
    /// [`SparseLblt`] (Bunch–Kaufman pivoting inside supernodes).
    SparseLblt,
}

/// A new, unanalysed solver of this kind.
pub fn new_solver_of(kind: SolverKind) -> Box<dyn SymmetricSolver> {
    match kind {
        SolverKind::DenseBunchKaufman => Box::new(DenseBunchKaufman::default()),
        SolverKind::SparseLdlt => Box::new(SparseLdlt::default()),
        SolverKind::SparseLblt => Box::new(SparseLblt::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// `max |a - b|`.
    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    /// `max |A x - b|` for the symmetric matrix of `pat` and `v`.
    fn residual(pat: &LowerPattern, v: &[f64], x: &[f64], b: &[f64]) -> f64 {
        let mut ax = vec![0.0; b.len()];
        pat.sym_matvec(v, x, &mut ax);
        max_diff(&ax, b)
    }

    /// The values given per input pair, in the pattern's slots (duplicates summed).
    fn scatter(pat: &LowerPattern, slot: &[usize], vals: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; pat.nnz()];
        for (k, &s) in slot.iter().enumerate() {
            v[s] += vals[k];
        }
        v
    }

    proptest! {
        /// The pattern holds each pair once, mirrored into the lower triangle, sorted; every
        /// input pair's slot holds its (lower) position.
        #[test]
        fn from_pairs_mirrors_merges_and_sorts(
            dim in 1usize..12,
            raw in proptest::collection::vec((0usize..12, 0usize..12), 0..60),
        ) {
            let pairs: Vec<(usize, usize)> = raw.iter().map(|&(r, c)| (r % dim, c % dim)).collect();
            let (pat, slot) = LowerPattern::from_pairs(dim, &pairs);
            let want: std::collections::BTreeSet<(usize, usize)> =
                pairs.iter().map(|&(r, c)| (r.min(c), r.max(c))).collect();
            let got: Vec<(usize, usize)> = (0..dim)
                .flat_map(|c| pat.row_idx[pat.col_ptr[c]..pat.col_ptr[c + 1]].iter().map(move |&r| (c, r)))
                .collect();
            prop_assert_eq!(got.clone(), want.into_iter().collect::<Vec<_>>());
            for (k, &(r, c)) in pairs.iter().enumerate() {
                prop_assert_eq!(got[slot[k]], (r.min(c), r.max(c)));
            }
        }
    }

    /// A small indefinite KKT matrix [[2, 0, 1], [0, -1, 1], [1, 1, 0]] via both backends.
    fn check(solver: &mut dyn SymmetricSolver) {
        let pairs = [(0, 0), (1, 1), (2, 0), (2, 1), (2, 2)];
        let vals = [2.0, -1.0, 1.0, 1.0, 0.0];
        let (pat, slot) = LowerPattern::from_pairs(3, &pairs);
        let v = scatter(&pat, &slot, &vals);
        solver.analyze(&pat).unwrap();
        let info = solver.factor(&v, 1e-14).unwrap();
        let mut x = vec![1.0, 2.0, 3.0];
        let b = x.clone();
        solver.solve(&mut x).unwrap();
        assert!(residual(&pat, &v, &x, &b) < 1e-12);
        // H = diag(2, -1) is positive on the null space (1, -1) of J = [1 1]: inertia (2, 1, 0).
        assert_eq!(
            info.inertia,
            Inertia {
                positive: 2,
                negative: 1,
                zero: 0
            }
        );
    }

    #[test]
    fn sparse_and_dense_agree_on_inertia_and_solution() {
        check(&mut SparseLdlt::default());
        check(&mut DenseBunchKaufman::default());
    }

    /// The quasi-definite `[[H, Jᵀ], [J, -I]]` with `H` = `n x n` positive definite, dense
    /// when `dense` (faer then picks its supernodal kernel) and tridiagonal otherwise
    /// (our simplicial kernel), `J` = `m x n` banded: the sparse solve against a dense one,
    /// inertia (n, m).
    fn check_kkt(n: usize, m: usize, dense: bool) {
        let mut pairs = Vec::new();
        let mut vals = Vec::new();
        for j in 0..n {
            for i in j..n {
                if dense || i - j <= 1 {
                    pairs.push((i, j));
                    // Diagonally dominant, with a pseudo-random off-diagonal part.
                    vals.push(if i == j {
                        2.0 * n as f64
                    } else {
                        ((i * 7 + j * 13) % 11) as f64 / 11.0 - 0.5
                    });
                }
            }
        }
        for r in 0..m {
            for c in [r, r + 1, (3 * r) % n] {
                pairs.push((n + r, c));
                vals.push(1.0 + (r + c) as f64 * 0.01);
            }
            pairs.push((n + r, n + r));
            vals.push(-1.0);
        }
        let dim = n + m;
        let (pat, slot) = LowerPattern::from_pairs(dim, &pairs);
        let v = scatter(&pat, &slot, &vals);
        let mut probe = SparseLdlt::default();
        probe.analyze(&pat).unwrap();
        assert_eq!(probe.is_supernodal(), dense, "kernel choice");
        let b: Vec<f64> = (0..dim).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut solutions = Vec::new();
        for solver in [
            &mut SparseLdlt::default() as &mut dyn SymmetricSolver,
            &mut DenseBunchKaufman::default(),
        ] {
            solver.analyze(&pat).unwrap();
            let info = solver.factor(&v, 1e-14).unwrap();
            assert_eq!((info.inertia.positive, info.inertia.negative), (n, m));
            let mut x = b.clone();
            solver.solve(&mut x).unwrap();
            let res = residual(&pat, &v, &x, &b);
            assert!(res < 1e-10, "residual {res}");
            solutions.push(x);
        }
        let diff = max_diff(&solutions[0], &solutions[1]);
        assert!(diff < 1e-10, "sparse and dense solutions differ by {diff}");
    }

    #[test]
    fn sparse_ldlt_solves_kkt_systems_on_both_kernels() {
        check_kkt(120, 40, false);
        check_kkt(160, 60, true);
    }

    /// A long sparse chain (tridiagonal, indefinite) attached to a dense block of 48 or 45
    /// indices (with negative pivots among them; 45 leaves a partial group of block rows): the
    /// block is factorised densely, and the solution and inertia agree with the dense
    /// Bunch–Kaufman factorisation's.
    #[test]
    fn sparse_ldlt_factorises_a_trailing_dense_block() {
        for block in [48usize, 45] {
            trailing_dense_block(300, block);
        }
    }

    fn trailing_dense_block(chain: usize, block: usize) {
        let dim = chain + block;
        let mut pairs = Vec::new();
        let mut vals = Vec::new();
        for i in 0..chain {
            pairs.push((i, i));
            vals.push(if i % 3 == 0 { -4.0 } else { 4.0 });
            if i + 1 < chain {
                pairs.push((i + 1, i));
                vals.push(1.0);
            }
            // Every chain index touches the block: the block is eliminated last.
            pairs.push((chain + i % block, i));
            vals.push(0.5);
        }
        for j in chain..dim {
            for i in j..dim {
                pairs.push((i, j));
                let sign = if (j - chain) % 4 == 1 { -1.0 } else { 1.0 };
                vals.push(if i == j {
                    sign * 3.0 * block as f64
                } else {
                    ((i * 5 + j * 3) % 7) as f64 / 7.0 - 0.5
                });
            }
        }
        let (pat, slot) = LowerPattern::from_pairs(dim, &pairs);
        let v = scatter(&pat, &slot, &vals);
        let mut sparse = SparseLdlt::default();
        sparse.analyze(&pat).unwrap();
        assert!(!sparse.is_supernodal());
        assert!(
            sparse.dense_block_dim() >= block,
            "{}",
            sparse.dense_block_dim()
        );
        let mut dense = DenseBunchKaufman::default();
        dense.analyze(&pat).unwrap();
        let (si, di) = (
            sparse.factor(&v, 1e-14).unwrap(),
            dense.factor(&v, 1e-14).unwrap(),
        );
        assert_eq!(si.inertia, di.inertia);
        assert_eq!(si.inertia.negative, chain / 3 + (block + 2) / 4);
        let b: Vec<f64> = (0..dim).map(|i| (i as f64 * 0.61).cos()).collect();
        let (mut xs, mut xd) = (b.clone(), b.clone());
        sparse.solve(&mut xs).unwrap();
        dense.solve(&mut xd).unwrap();
        let res = residual(&pat, &v, &xs, &b);
        assert!(res < 1e-12, "residual {res}");
        let diff = max_diff(&xs, &xd);
        assert!(diff < 1e-12, "sparse and dense differ by {diff}");
    }

    /// An ordering that is not a permutation is an analysis error; one that is has its inverse,
    /// and the pivots eliminated before all their neighbours are the bare ones.
    #[test]
    fn orderings_are_checked_and_bare_pivots_found() {
        assert_eq!(inverse_permutation(&[2, 0, 1], 3), Ok(vec![1, 2, 0]));
        for bad in [&[0, 0, 1][..], &[0, 3, 1], &[0, 1]] {
            assert!(matches!(
                inverse_permutation(bad, 3),
                Err(FactorError::Analysis(_))
            ));
        }
        // Pairs (1, 0) and (2, 1): eliminating 1 first leaves 0 and 2 with a neighbour before
        // them; eliminating 0 first makes 0 bare, then 1 and 2 have earlier neighbours.
        let (pat, _) = LowerPattern::from_pairs(3, &[(0, 0), (1, 1), (2, 2), (1, 0), (2, 1)]);
        let inv = inverse_permutation(&[1, 0, 2], 3).unwrap();
        assert_eq!(bare_pivots(&pat, &inv), vec![1]);
        let inv = inverse_permutation(&[0, 1, 2], 3).unwrap();
        assert_eq!(bare_pivots(&pat, &inv), vec![0]);
    }

    /// An exactly zero pivot is an error naming it, values or a right-hand side of the wrong
    /// length are errors, and the solver stays usable: the next factorisation is right.
    #[test]
    fn sparse_ldlt_reports_a_zero_pivot_and_recovers() {
        // Pattern: a 2x2 block on {0, 2} and an isolated index 1.
        let pairs = [(0, 0), (1, 1), (2, 2), (2, 0)];
        let (pat, slot) = LowerPattern::from_pairs(3, &pairs);
        let mut solver = SparseLdlt::default();
        solver.analyze(&pat).unwrap();
        assert!(!solver.is_supernodal());
        let values = |vals: [f64; 4]| scatter(&pat, &slot, &vals);
        // The isolated index 1 has a zero diagonal: singular.
        let err = solver.factor(&values([2.0, 0.0, -1.0, 1.0]), 1e-14);
        assert!(matches!(err, Err(FactorError::Singular { .. })), "{err:?}");
        let mut x = vec![1.0; 3];
        assert_eq!(solver.solve(&mut x), Err(FactorError::NotFactored));
        assert!(matches!(
            solver.factor(&[1.0; 3], 1e-14),
            Err(FactorError::WrongLength {
                expected: 4,
                got: 3
            })
        ));
        // [[2, 0, 1], [0, 3, 0], [1, 0, -1]]: inertia (2, 1, 0), solution checked.
        let v = values([2.0, 3.0, -1.0, 1.0]);
        let info = solver.factor(&v, 1e-14).unwrap();
        assert_eq!((info.inertia.positive, info.inertia.negative), (2, 1));
        assert_eq!(
            solver.solve(&mut [0.0; 2]),
            Err(FactorError::WrongLength {
                expected: 3,
                got: 2
            })
        );
        let b = vec![1.0, 2.0, 3.0];
        let mut x = b.clone();
        solver.solve(&mut x).unwrap();
        assert!(residual(&pat, &v, &x, &b) < 1e-14);
    }
}
