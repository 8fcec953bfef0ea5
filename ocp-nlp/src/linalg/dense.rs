//! Dense Bunch–Kaufman `P A P' = L B L'` from faer, for small systems; inertia read from `B`.

use super::{block_inertia, FactorError, FactorInfo, LowerPattern, SymmetricSolver};
use faer::linalg::solvers::{Lblt, SolveCore};
use faer::{Conj, Mat, MatMut, Side};

/// Dense symmetric indefinite factorisation with Bunch–Kaufman pivoting (stable for any
/// nonsingular matrix), for KKT systems small enough that a dense matrix is cheap.
#[derive(Default)]
pub struct DenseBunchKaufman {
    pattern: Option<LowerPattern>,
    a: Option<Mat<f64>>,
    lblt: Option<Lblt<f64>>,
}

impl SymmetricSolver for DenseBunchKaufman {
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError> {
        self.pattern = Some(pattern.clone());
        self.a = Some(Mat::zeros(pattern.dim, pattern.dim));
        self.lblt = None;
        Ok(())
    }

    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError> {
        self.lblt = None;
        let (Some(pattern), Some(a)) = (&self.pattern, &mut self.a) else {
            return Err(FactorError::NotFactored);
        };
        if values.len() != pattern.nnz() {
            return Err(FactorError::WrongLength {
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        let n = pattern.dim;
        a.fill(0.0);
        for j in 0..n {
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                a[(pattern.row_idx[k], j)] = values[k];
            }
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(FactorError::Singular { index: 0 });
        }
        let lblt = Lblt::new(a.as_ref(), Side::Lower);
        let diag: Vec<f64> = (0..n).map(|i| lblt.B_diag()[i]).collect();
        let sub: Vec<f64> = (0..n)
            .map(|i| if i + 1 < n { lblt.B_subdiag()[i] } else { 0.0 })
            .collect();
        let inertia = block_inertia(&diag, Some(&sub), zero_tol);
        self.lblt = Some(lblt);
        Ok(FactorInfo {
            inertia,
            nnz_factor: n * (n + 1) / 2,
        })
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), FactorError> {
        let (Some(lblt), Some(pattern)) = (&self.lblt, &self.pattern) else {
            return Err(FactorError::NotFactored);
        };
        let n = rhs.len();
        if n != pattern.dim {
            return Err(FactorError::WrongLength {
                expected: pattern.dim,
                got: n,
            });
        }
        lblt.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(rhs, n, 1));
        Ok(())
    }
}
