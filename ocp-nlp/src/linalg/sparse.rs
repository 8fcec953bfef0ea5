//! Sparse LDLᵀ (no pivoting, fill-reducing AMD ordering) from faer, inertia read from `D`.

use super::{block_inertia, FactorError, FactorInfo, LowerPattern, SymmetricSolver};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef, CholeskySymbolicParams, LdltRef,
    SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

/// faer's sparse LDLᵀ: one symbolic analysis per pattern, a numeric factorisation per call.
///
/// Without pivoting the factorisation exists for quasi-definite matrices in any order; for
/// general KKT matrices a tiny pivot may appear, which the caller detects through the residual
/// of the solve (and answers with regularisation).
///
/// The fill-reducing permutation is applied once, to the pattern: each factorisation scatters
/// the values straight into the permuted triangle faer's kernel reads (upper for the
/// simplicial, lower for the supernodal one), where faer's own entry point would permute the
/// whole matrix on every call.
#[derive(Default)]
pub struct SparseLdlt {
    dim: usize,
    nnz: usize,
    /// `perm[new] = old` (AMD).
    perm: Vec<usize>,
    /// Permuted triangle: column pointers, row indices, and `map[k]`, the slot of entry `k`
    /// of the caller's lower pattern.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    map: Vec<usize>,
    side: Option<Side>,
    symbolic: Option<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    values: Vec<f64>,
    work: Option<MemBuffer>,
    diag: Vec<f64>,
    rhs: Vec<f64>,
    factored: bool,
}

/// The triangle `side` of `P A Pᵀ` (`inv[old] = new`) from the lower pattern of `A`, rows
/// sorted in each column, and where each entry of `A` lands.
fn permuted_triangle(
    pattern: &LowerPattern,
    inv: &[usize],
    side: Side,
) -> (Vec<usize>, Vec<usize>, Vec<usize>) {
    let n = pattern.dim;
    let entries: Vec<(usize, usize)> = (0..n)
        .flat_map(|j| {
            pattern.row_idx[pattern.col_ptr[j]..pattern.col_ptr[j + 1]]
                .iter()
                .map(move |&i| (i, j))
        })
        .map(|(i, j)| {
            let (a, b) = (inv[i], inv[j]);
            // (row, column) in the permuted triangle.
            match side {
                Side::Lower => (a.max(b), a.min(b)),
                Side::Upper => (a.min(b), a.max(b)),
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_unstable_by_key(|&k| (entries[k].1, entries[k].0));
    let mut col_ptr = vec![0; n + 1];
    for &(_, c) in &entries {
        col_ptr[c + 1] += 1;
    }
    for c in 0..n {
        col_ptr[c + 1] += col_ptr[c];
    }
    let mut row_idx = vec![0; entries.len()];
    let mut map = vec![0; entries.len()];
    for (slot, &k) in order.iter().enumerate() {
        row_idx[slot] = entries[k].0;
        map[k] = slot;
    }
    (col_ptr, row_idx, map)
}

impl SparseLdlt {
    /// Whether the analysed pattern is factorised by faer's supernodal kernel (else simplicial).
    pub fn is_supernodal(&self) -> bool {
        self.side == Some(Side::Lower)
    }
}

impl SymmetricSolver for SparseLdlt {
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError> {
        let n = pattern.dim;
        let a =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let err = |e| FactorError::Analysis(format!("{e:?}"));
        // The ordering and the simplicial/supernodal choice come from faer's analysis of A;
        // the factorisation itself is analysed again on the permuted pattern, unpermuted.
        let ordered = factorize_symbolic_cholesky(
            a,
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(err)?;
        let perm: Vec<usize> = match ordered.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let (side, threshold) = match ordered.raw() {
            SymbolicCholeskyRaw::Simplicial(_) => {
                (Side::Upper, SupernodalThreshold::FORCE_SIMPLICIAL)
            }
            SymbolicCholeskyRaw::Supernodal(_) => {
                (Side::Lower, SupernodalThreshold::FORCE_SUPERNODAL)
            }
        };
        let mut inv = vec![0; n];
        for (new, &old) in perm.iter().enumerate() {
            inv[old] = new;
        }
        // faer reads the pattern as its upper triangle when no ordering is asked for; the
        // numeric kernel reads the triangle `side`.
        let (up_ptr, up_idx, up_map) = permuted_triangle(pattern, &inv, Side::Upper);
        let ap = SymbolicSparseColMatRef::new_checked(n, n, &up_ptr, None, &up_idx);
        let symbolic = factorize_symbolic_cholesky(
            ap,
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: threshold,
                ..Default::default()
            },
        )
        .map_err(err)?;
        let (col_ptr, row_idx, map) = match side {
            Side::Upper => (up_ptr, up_idx, up_map),
            Side::Lower => permuted_triangle(pattern, &inv, Side::Lower),
        };
        let params: Spec<LdltParams, f64> = Default::default();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, params),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        self.work = Some(MemBuffer::new(req));
        self.l_values = vec![0.0; symbolic.len_val()];
        self.diag = vec![0.0; n];
        self.rhs = vec![0.0; n];
        self.values = vec![0.0; map.len()];
        self.symbolic = Some(symbolic);
        self.dim = n;
        self.nnz = pattern.nnz();
        self.perm = perm;
        self.col_ptr = col_ptr;
        self.row_idx = row_idx;
        self.map = map;
        self.side = Some(side);
        self.factored = false;
        Ok(())
    }

    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError> {
        self.factored = false;
        let (Some(side), Some(symbolic), Some(work)) = (self.side, &self.symbolic, &mut self.work)
        else {
            return Err(FactorError::NotFactored);
        };
        if values.len() != self.nnz {
            return Err(FactorError::WrongLength {
                expected: self.nnz,
                got: values.len(),
            });
        }
        for (&slot, &v) in self.map.iter().zip(values) {
            self.values[slot] = v;
        }
        let n = self.dim;
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        let a = SparseColMatRef::new(sym, &self.values);
        let stack = MemStack::new(work);
        symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                side,
                LdltRegularization::default(),
                Par::Seq,
                stack,
                Default::default(),
            )
            .map_err(|e| match e {
                faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                    FactorError::Singular { index }
                }
            })?;
        // D: the first entry of each column (simplicial) or the diagonal of each supernode.
        match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => {
                let cp = s.col_ptr();
                for j in 0..n {
                    self.diag[j] = self.l_values[cp[j]];
                }
            }
            SymbolicCholeskyRaw::Supernodal(s) => {
                let l = SupernodalLdltRef::new(s, &self.l_values);
                for sn in 0..s.n_supernodes() {
                    let node = l.supernode(sn);
                    let start = node.start();
                    let val = node.val();
                    for j in 0..val.ncols() {
                        self.diag[start + j] = val[(j, j)];
                    }
                }
            }
        }
        self.factored = true;
        Ok(FactorInfo {
            inertia: block_inertia(&self.diag, None, zero_tol),
            nnz_factor: self.l_values.len(),
        })
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), FactorError> {
        let (true, Some(symbolic), Some(work)) = (self.factored, &self.symbolic, &mut self.work)
        else {
            return Err(FactorError::NotFactored);
        };
        let n = self.dim;
        if rhs.len() != n {
            return Err(FactorError::WrongLength {
                expected: n,
                got: rhs.len(),
            });
        }
        for (p, &old) in self.rhs.iter_mut().zip(&self.perm) {
            *p = rhs[old];
        }
        let ldlt = LdltRef::new(symbolic, &self.l_values);
        let stack = MemStack::new(work);
        ldlt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut self.rhs, n, 1),
            Par::Seq,
            stack,
        );
        for (&p, &old) in self.rhs.iter().zip(&self.perm) {
            rhs[old] = p;
        }
        Ok(())
    }
}
