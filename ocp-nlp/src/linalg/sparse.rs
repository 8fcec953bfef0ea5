//! Sparse LDLᵀ (no pivoting, fill-reducing AMD ordering), inertia read from `D`.

use super::simplicial::Simplicial;
use super::{
    bare_pivots, block_inertia, inverse_permutation, FactorError, FactorInfo, LowerPattern,
    SymmetricSolver,
};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::{LdltParams, LdltRegularization};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalLdltRef, CholeskySymbolicParams, LdltRef,
    SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

/// Sparse LDLᵀ: faer's ordering and symbolic analysis; for the numeric factorisation faer's
/// supernodal kernel where faer chooses it (dense enough factors), else our simplicial one
/// (the row patterns of `L` and the permuted matrix precomputed per pattern).
///
/// Without pivoting the factorisation exists for quasi-definite matrices in any order; for
/// general KKT matrices a tiny pivot may appear, which the caller detects through the residual
/// of the solve (and answers with regularisation).
#[derive(Default)]
pub struct SparseLdlt {
    pattern: Option<LowerPattern>,
    bare_pivots: Vec<usize>,
    kernel: Option<Kernel>,
    factored: bool,
}

enum Kernel {
    Supernodal(Supernodal),
    Simplicial(Simplicial),
}

/// faer's supernodal numeric factorisation and its workspace.
struct Supernodal {
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    values: Vec<f64>,
    work: MemBuffer,
    diag: Vec<f64>,
}

impl SparseLdlt {
    /// Whether the analysed pattern is factorised by faer's supernodal kernel (else by the
    /// simplicial one).
    pub fn is_supernodal(&self) -> bool {
        matches!(self.kernel, Some(Kernel::Supernodal(_)))
    }

    /// How many trailing columns the simplicial kernel factorises as one dense block.
    pub fn dense_block_dim(&self) -> usize {
        match &self.kernel {
            Some(Kernel::Simplicial(k)) => k.dense_block_dim(),
            _ => 0,
        }
    }
}

impl SymmetricSolver for SparseLdlt {
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError> {
        self.factored = false;
        self.kernel = None;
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
        let perm = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        let inv = inverse_permutation(&perm, n)?;
        self.bare_pivots = bare_pivots(pattern, &inv);
        let kernel = match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) => Kernel::Simplicial(Simplicial::new(
                pattern,
                perm,
                &inv,
                s.col_ptr(),
                s.row_idx(),
            )?),
            SymbolicCholeskyRaw::Supernodal(_) => {
                let params: Spec<LdltParams, f64> = Default::default();
                let req = StackReq::any_of(&[
                    symbolic.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, params),
                    symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
                ]);
                Kernel::Supernodal(Supernodal {
                    work: MemBuffer::new(req),
                    l_values: vec![0.0; symbolic.len_val()],
                    values: vec![0.0; pattern.nnz()],
                    diag: vec![0.0; n],
                    symbolic,
                })
            }
        };
        self.kernel = Some(kernel);
        self.pattern = Some(pattern.clone());
        Ok(())
    }

    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError> {
        self.factored = false;
        let (Some(pattern), Some(kernel)) = (&self.pattern, &mut self.kernel) else {
            return Err(FactorError::NotFactored);
        };
        if values.len() != pattern.nnz() {
            return Err(FactorError::WrongLength {
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        let info = match kernel {
            Kernel::Simplicial(k) => k.factor(values, zero_tol)?,
            Kernel::Supernodal(k) => k.factor(pattern, values, zero_tol)?,
        };
        self.factored = true;
        Ok(info)
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), FactorError> {
        let (true, Some(kernel), Some(pattern)) = (self.factored, &mut self.kernel, &self.pattern)
        else {
            return Err(FactorError::NotFactored);
        };
        if rhs.len() != pattern.dim {
            return Err(FactorError::WrongLength {
                expected: pattern.dim,
                got: rhs.len(),
            });
        }
        match kernel {
            Kernel::Simplicial(k) => k.solve(rhs),
            Kernel::Supernodal(k) => k.solve(rhs),
        }
        Ok(())
    }

    fn bare_pivots(&self) -> &[usize] {
        &self.bare_pivots
    }
}

impl Supernodal {
    fn factor(
        &mut self,
        pattern: &LowerPattern,
        values: &[f64],
        zero_tol: f64,
    ) -> Result<FactorInfo, FactorError> {
        self.values.copy_from_slice(values);
        let n = pattern.dim;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let a = SparseColMatRef::new(sym, &self.values);
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                Side::Lower,
                LdltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut self.work),
                Default::default(),
            )
            .map_err(|e| match e {
                faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                    FactorError::Singular { index }
                }
            })?;
        // D: the diagonal of each supernode's diagonal block.
        if let SymbolicCholeskyRaw::Supernodal(s) = self.symbolic.raw() {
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
        Ok(FactorInfo {
            inertia: block_inertia(&self.diag, None, zero_tol),
            nnz_factor: self.l_values.len(),
        })
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let ldlt = LdltRef::new(&self.symbolic, &self.l_values);
        ldlt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
    }
}
