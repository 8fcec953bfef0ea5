//! Sparse LDLᵀ (no pivoting, fill-reducing AMD ordering) from faer, inertia read from `D`.

use super::{block_inertia, FactorError, FactorInfo, LowerPattern, SymmetricSolver};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef, CholeskySymbolicParams, LdltRef,
    SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

/// faer's sparse LDLᵀ: one symbolic analysis per pattern, a numeric factorisation per call.
///
/// Without pivoting the factorisation exists for quasi-definite matrices in any order; for
/// general KKT matrices a tiny pivot may appear, which the caller detects through the residual
/// of the solve (and answers with regularisation).
#[derive(Default)]
pub struct SparseLdlt {
    pattern: Option<LowerPattern>,
    symbolic: Option<SymbolicCholesky<usize>>,
    l_values: Vec<f64>,
    values: Vec<f64>,
    work: Option<MemBuffer>,
    diag: Vec<f64>,
    factored: bool,
}

impl SparseLdlt {
    /// Whether the analysed pattern is factorised by faer's supernodal kernel (else simplicial).
    pub fn is_supernodal(&self) -> bool {
        matches!(
            self.symbolic.as_ref().map(|s| s.raw()),
            Some(SymbolicCholeskyRaw::Supernodal(_))
        )
    }
}

impl SymmetricSolver for SparseLdlt {
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError> {
        let n = pattern.dim;
        let a =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let symbolic = factorize_symbolic_cholesky(
            a,
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| FactorError::Analysis(format!("{e:?}")))?;
        let params: Spec<LdltParams, f64> = Default::default();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, params),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        self.work = Some(MemBuffer::new(req));
        self.l_values = vec![0.0; symbolic.len_val()];
        self.diag = vec![0.0; n];
        self.symbolic = Some(symbolic);
        self.pattern = Some(pattern.clone());
        self.values = vec![0.0; pattern.nnz()];
        self.factored = false;
        Ok(())
    }

    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError> {
        self.factored = false;
        let (Some(pattern), Some(symbolic), Some(work)) =
            (&self.pattern, &self.symbolic, &mut self.work)
        else {
            return Err(FactorError::NotFactored);
        };
        if values.len() != pattern.nnz() {
            return Err(FactorError::WrongLength {
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        self.values.copy_from_slice(values);
        let n = pattern.dim;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let a = SparseColMatRef::new(sym, &self.values);
        let stack = MemStack::new(work);
        symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                Side::Lower,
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
        let n = rhs.len();
        let ldlt = LdltRef::new(symbolic, &self.l_values);
        let stack = MemStack::new(work);
        ldlt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            stack,
        );
        Ok(())
    }
}
