//! Sparse symmetric indefinite `P A Pᵀ = L B Lᵀ` with Bunch–Kaufman pivoting inside the
//! supernodes (faer's intranode LBLᵀ) and static pivoting where a supernode cannot pivot;
//! inertia read from the 1x1 and 2x2 blocks of `B`.
//!
//! faer computes the AMD ordering and a supernodal symbolic factor once per pattern
//! ([`SparseLblt::analyze`]); small supernodes are amalgamated (faer's relaxation), so that
//! a constraint row eliminated before its variables usually shares a supernode with one of
//! them and the dense Bunch–Kaufman kernel of the supernode takes the 2x2 pivot that an
//! unpivoted LDLᵀ cannot. Pivots cannot leave their supernode (faer has no delayed pivots):
//! a 1x1 pivot that is still zero (at rounding level) is replaced statically, by adding
//! `±sqrt(eps)` times the largest entry of its row to its diagonal (the sign from
//! [`SymmetricSolver::set_pivot_signs`], else its own) and factorising again. The factor is
//! then that of a nearby matrix: each solve refines its solution against the given matrix
//! while the residual falls (and the caller's residual check rejects what did not converge,
//! e.g. on a singular matrix).

use super::SymmetricSolver;
use super::{block_inertia, inverse_permutation, FactorError, FactorInfo, LowerPattern};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::lblt::factor::LbltParams;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, supernodal::SupernodalIntranodeLbltRef, CholeskySymbolicParams,
    IntranodeLbltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side, Spec};

/// Rounds of static pivoting per factorisation (each perturbs all zero pivots found).
const STATIC_ROUNDS: usize = 8;

/// Most refinement steps of a solve after static pivoting.
const REFINEMENT_STEPS: usize = 10;

/// The residual ratio `|b - A x| / (|A| |x| + |b|)` (max norms) that a solve after static
/// pivoting must reach.
const REFINED_RATIO: f64 = 1e-12;

/// Sparse LBLᵀ with intranode Bunch–Kaufman pivoting and static pivoting: the analysis once
/// per pattern, the numeric factorisation per call, inertia from the block diagonal `B` (by
/// Sylvester's law of inertia; exact unless a pivot was perturbed statically).
#[derive(Default)]
pub struct SparseLblt {
    pattern: Option<LowerPattern>,
    state: Option<State>,
    signs: Vec<i8>,
    n_static: usize,
    first_static: usize,
    factored: bool,
}

/// The analysis and the numeric factor of the last call.
struct State {
    symbolic: SymbolicCholesky<usize>,
    /// `perm[new] = old` of the fill-reducing ordering.
    amd: Vec<usize>,
    /// The value slot of each index's diagonal entry, if the pattern has one.
    diag_slot: Vec<Option<usize>>,
    l_values: Vec<f64>,
    subdiag: Vec<f64>,
    perm_fwd: Vec<usize>,
    perm_inv: Vec<usize>,
    /// The matrix as given, and as factorised (with the static perturbations).
    given: Vec<f64>,
    values: Vec<f64>,
    diag: Vec<f64>,
    row_max: Vec<f64>,
    /// Residual and correction of the refinement.
    res: Vec<f64>,
    corr: Vec<f64>,
    work: MemBuffer,
}

impl SparseLblt {
    /// Number of supernodes of the analysed pattern (0 before [`SymmetricSolver::analyze`]).
    pub fn n_supernodes(&self) -> usize {
        match self.state.as_ref().map(|s| s.symbolic.raw()) {
            Some(SymbolicCholeskyRaw::Supernodal(s)) => s.n_supernodes(),
            _ => 0,
        }
    }

    /// Number of 2x2 pivots in the last factorisation.
    pub fn n_two_by_two(&self) -> usize {
        match (&self.state, self.factored) {
            (Some(s), true) => s.subdiag.iter().filter(|&&v| v != 0.0).count(),
            _ => 0,
        }
    }
}

impl SymmetricSolver for SparseLblt {
    fn analyze(&mut self, pattern: &LowerPattern) -> Result<(), FactorError> {
        self.factored = false;
        self.state = None;
        self.pattern = Some(pattern.clone());
        let n = pattern.dim;
        if n == 0 {
            // Nothing to factorise (faer's supernodal analysis wants a node).
            return Ok(());
        }
        let a =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_cholesky(a, Side::Lower, SymmetricOrdering::Amd, params)
            .map_err(|e| FactorError::Analysis(format!("{e:?}")))?;
        if !matches!(symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_)) {
            return Err(FactorError::Analysis(
                "faer chose a simplicial factor although a supernodal one was forced".into(),
            ));
        }
        let amd = match symbolic.perm() {
            Some(p) => p.arrays().0.to_vec(),
            None => (0..n).collect(),
        };
        inverse_permutation(&amd, n)?;
        let mut diag_slot = vec![None; n];
        for (j, slot) in diag_slot.iter_mut().enumerate() {
            let (s, e) = (pattern.col_ptr[j], pattern.col_ptr[j + 1]);
            *slot = pattern.row_idx[s..e]
                .iter()
                .position(|&r| r == j)
                .map(|k| s + k);
        }
        let lblt: Spec<LbltParams, f64> = Default::default();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_intranode_lblt_scratch::<f64>(Par::Seq, lblt),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        self.state = Some(State {
            amd,
            diag_slot,
            l_values: vec![0.0; symbolic.len_val()],
            subdiag: vec![0.0; n],
            perm_fwd: (0..n).collect(),
            perm_inv: (0..n).collect(),
            given: vec![0.0; pattern.nnz()],
            values: vec![0.0; pattern.nnz()],
            diag: vec![0.0; n],
            row_max: vec![0.0; n],
            res: vec![0.0; n],
            corr: vec![0.0; n],
            work: MemBuffer::new(req),
            symbolic,
        });
        Ok(())
    }

    fn factor(&mut self, values: &[f64], zero_tol: f64) -> Result<FactorInfo, FactorError> {
        self.factored = false;
        self.n_static = 0;
        let Some(pattern) = &self.pattern else {
            return Err(FactorError::NotFactored);
        };
        if pattern.dim == 0 && values.is_empty() {
            self.factored = true;
            return Ok(FactorInfo {
                inertia: Default::default(),
                nnz_factor: 0,
            });
        }
        let Some(st) = &mut self.state else {
            return Err(FactorError::NotFactored);
        };
        if values.len() != pattern.nnz() {
            return Err(FactorError::WrongLength {
                expected: pattern.nnz(),
                got: values.len(),
            });
        }
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            let col = pattern.col_ptr.partition_point(|&p| p <= k) - 1;
            return Err(FactorError::Singular { index: col });
        }
        st.values.copy_from_slice(values);
        st.given.copy_from_slice(values);
        st.row_max.fill(0.0);
        for j in 0..pattern.dim {
            for k in pattern.col_ptr[j]..pattern.col_ptr[j + 1] {
                let (i, a) = (pattern.row_idx[k], values[k].abs());
                st.row_max[i] = st.row_max[i].max(a);
                st.row_max[j] = st.row_max[j].max(a);
            }
        }
        for round in 0..=STATIC_ROUNDS {
            st.factor_numeric(pattern);
            // Zero 1x1 pivots (in the factor's order) and what they are in the matrix.
            let mut bad = Vec::new();
            let mut contaminated = false;
            let n = pattern.dim;
            let mut j = 0;
            while j < n {
                if st.subdiag[j] != 0.0 && j + 1 < n {
                    // Not finite after a zero pivot: its consequence.
                    let finite = st.diag[j].is_finite()
                        && st.diag[j + 1].is_finite()
                        && st.subdiag[j].is_finite();
                    if !finite && bad.is_empty() {
                        return Err(FactorError::Singular {
                            index: st.original(j),
                        });
                    }
                    j += 2;
                    continue;
                }
                let i = st.original(j);
                let tiny = 16.0 * f64::EPSILON * st.row_max[i];
                // Only the zero pivots themselves: the pivots after them that are not finite
                // are their consequences, and are judged in the next round.
                if st.diag[j].abs() <= tiny {
                    bad.push(i);
                } else if !st.diag[j].is_finite() {
                    contaminated = true;
                }
                j += 1;
            }
            if bad.is_empty() {
                if contaminated || st.l_values.iter().any(|v| !v.is_finite()) {
                    return Err(FactorError::Singular { index: 0 });
                }
                self.factored = true;
                return Ok(FactorInfo {
                    inertia: block_inertia(&st.diag, Some(&st.subdiag), zero_tol),
                    nnz_factor: st.l_values.len(),
                });
            }
            if round == STATIC_ROUNDS {
                return Err(FactorError::Singular { index: bad[0] });
            }
            for &i in &bad {
                let Some(slot) = st.diag_slot[i] else {
                    return Err(FactorError::Singular { index: i });
                };
                let sign = match self.signs.get(i) {
                    Some(&s) if s < 0 => -1.0,
                    Some(&s) if s > 0 => 1.0,
                    _ if st.values[slot] < 0.0 => -1.0,
                    _ => 1.0,
                };
                let scale = st.row_max[i].max(f64::MIN_POSITIVE.sqrt());
                st.values[slot] += sign * f64::EPSILON.sqrt() * scale;
                if self.n_static == 0 {
                    self.first_static = i;
                }
                self.n_static += 1;
            }
        }
        Err(FactorError::Singular { index: 0 })
    }

    fn solve(&mut self, rhs: &mut [f64]) -> Result<(), FactorError> {
        let (true, Some(pattern)) = (self.factored, &self.pattern) else {
            return Err(FactorError::NotFactored);
        };
        let n = pattern.dim;
        if rhs.len() != n {
            return Err(FactorError::WrongLength {
                expected: n,
                got: rhs.len(),
            });
        }
        let Some(st) = &mut self.state else {
            // Dimension zero.
            return Ok(());
        };
        if self.n_static == 0 {
            st.solve_factored(rhs);
            return Ok(());
        }
        // The factor is that of a perturbed matrix: iterative refinement against the given
        // one, while it converges; an error if it does not reach rounding level (a singular
        // matrix, which the static pivots hid).
        let b = rhs.to_vec();
        st.solve_factored(rhs);
        let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let a_max = max(&st.given);
        let mut last = f64::INFINITY;
        for step in 0..=REFINEMENT_STEPS {
            pattern.sym_matvec(&st.given, rhs, &mut st.res);
            for (r, b) in st.res.iter_mut().zip(&b) {
                *r = b - *r;
            }
            let norm = max(&st.res);
            let ratio = norm / (a_max * max(rhs) + max(&b)).max(f64::MIN_POSITIVE);
            if ratio <= REFINED_RATIO {
                return Ok(());
            }
            if norm.is_nan() || norm >= 0.5 * last || step == REFINEMENT_STEPS {
                break;
            }
            last = norm;
            st.corr.copy_from_slice(&st.res);
            let mut corr = std::mem::take(&mut st.corr);
            st.solve_factored(&mut corr);
            for (x, c) in rhs.iter_mut().zip(&corr) {
                *x += c;
            }
            st.corr = corr;
        }
        Err(FactorError::Singular {
            index: self.first_static,
        })
    }

    fn set_pivot_signs(&mut self, signs: &[i8]) {
        self.signs = signs.to_vec();
    }

    fn static_pivots(&self) -> usize {
        self.n_static
    }
}

impl State {
    /// `rhs <- F⁻¹ rhs` for the factor `F` of the last factorisation.
    fn solve_factored(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let perm = PermRef::new_checked(&self.perm_fwd, &self.perm_inv, n);
        let lblt = IntranodeLbltRef::new(&self.symbolic, &self.l_values, &self.subdiag, perm);
        lblt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.work),
        );
    }

    /// The matrix index of the factor's `j`-th pivot.
    fn original(&self, j: usize) -> usize {
        self.amd[self.perm_fwd[j]]
    }

    /// faer's numeric factorisation of `values` into `l_values`, `subdiag`, the pivoting
    /// permutation and `diag` (the diagonal of `B`).
    fn factor_numeric(&mut self, pattern: &LowerPattern) {
        let n = pattern.dim;
        let sym =
            SymbolicSparseColMatRef::new_checked(n, n, &pattern.col_ptr, None, &pattern.row_idx);
        let a = SparseColMatRef::new(sym, &self.values);
        self.symbolic.factorize_numeric_intranode_lblt(
            &mut self.l_values,
            &mut self.subdiag,
            &mut self.perm_fwd,
            &mut self.perm_inv,
            a,
            Side::Lower,
            Par::Seq,
            MemStack::new(&mut self.work),
            Default::default(),
        );
        if let SymbolicCholeskyRaw::Supernodal(s) = self.symbolic.raw() {
            let perm = PermRef::new_checked(&self.perm_fwd, &self.perm_inv, n);
            let l = SupernodalIntranodeLbltRef::new(s, &self.l_values, &self.subdiag, perm);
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
}

#[cfg(test)]
#[path = "lblt_tests.rs"]
mod tests;
