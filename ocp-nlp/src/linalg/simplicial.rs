//! A simplicial (up-looking) LDLᵀ numeric kernel on faer's symbolic analysis.
//!
//! faer computes the fill-reducing ordering and the pattern of `L`; everything the numeric
//! factorisation would otherwise rediscover per call is precomputed here once per pattern:
//! the permuted upper triangle of the matrix (with the slot of each entry in the caller's value
//! array) and the row patterns of `L` (with the slot of each entry in its column). The
//! factorisation is then a fixed sequence of sparse scatter-updates: no elimination-tree
//! reach, no permutation of the matrix, no allocation. On the KKT matrices of the robot
//! problems this takes about a third of the instructions of faer's general simplicial kernel.

use super::{block_inertia, FactorError, FactorInfo, LowerPattern};

/// The factor `P A Pᵀ = L D Lᵀ` (unit lower `L` stored without its diagonal, by columns).
pub(super) struct Simplicial {
    /// `perm[new] = old`.
    perm: Vec<usize>,
    /// Upper triangle of `P A Pᵀ` by columns: rows `<= col`, and the slot in the value array.
    a_ptr: Vec<usize>,
    a_row: Vec<usize>,
    a_slot: Vec<usize>,
    /// Strictly lower part of `L` by columns, rows ascending.
    l_ptr: Vec<usize>,
    l_row: Vec<usize>,
    l_val: Vec<f64>,
    /// Rows of `L`: for row `k`, its columns `i < k` (ascending) and the slot of `L[k, i]`.
    r_ptr: Vec<usize>,
    r_col: Vec<usize>,
    r_slot: Vec<usize>,
    d: Vec<f64>,
    /// Dense work vector, all zero between calls.
    y: Vec<f64>,
}

impl Simplicial {
    /// Builds the kernel from the lower-triangle `pattern`, the permutation `perm[new] = old`
    /// and the pattern of `L` by columns (`l_col_ptr`, `l_row_idx`, in the permuted order,
    /// the diagonal included or not).
    pub(super) fn new(
        pattern: &LowerPattern,
        perm: Vec<usize>,
        l_col_ptr: &[usize],
        l_row_idx: &[usize],
    ) -> Result<Simplicial, FactorError> {
        let n = pattern.dim;
        let bad =
            |what: &str| FactorError::Analysis(format!("inconsistent symbolic factor: {what}"));
        if perm.len() != n || l_col_ptr.len() != n + 1 {
            return Err(bad("dimensions"));
        }
        let mut inv = vec![usize::MAX; n];
        for (new, &old) in perm.iter().enumerate() {
            if old >= n || inv[old] != usize::MAX {
                return Err(bad("permutation"));
            }
            inv[old] = new;
        }
        // Upper triangle of P A Pᵀ by columns (counting sort on the permuted column).
        let mut a_ptr = vec![0usize; n + 1];
        let inv = &inv;
        let entries = || {
            (0..n).flat_map(move |c| {
                (pattern.col_ptr[c]..pattern.col_ptr[c + 1]).map(move |s| {
                    let (i, j) = (inv[pattern.row_idx[s]], inv[c]);
                    (i.min(j), i.max(j), s)
                })
            })
        };
        for (_, col, _) in entries() {
            a_ptr[col + 1] += 1;
        }
        for k in 0..n {
            a_ptr[k + 1] += a_ptr[k];
        }
        let mut next = a_ptr.clone();
        let mut a_row = vec![0usize; pattern.nnz()];
        let mut a_slot = vec![0usize; pattern.nnz()];
        for (row, col, s) in entries() {
            a_row[next[col]] = row;
            a_slot[next[col]] = s;
            next[col] += 1;
        }
        // Strictly lower L by columns, rows ascending.
        let mut l_ptr = vec![0usize; n + 1];
        let mut l_row = Vec::with_capacity(l_row_idx.len());
        for j in 0..n {
            let (start, end) = (l_col_ptr[j], l_col_ptr[j + 1]);
            if start > end || end > l_row_idx.len() {
                return Err(bad("column pointers"));
            }
            let first = l_row.len();
            for &r in &l_row_idx[start..end] {
                if r >= n || r < j {
                    return Err(bad("row index"));
                }
                if r > j {
                    l_row.push(r);
                }
            }
            l_row[first..].sort_unstable();
            l_ptr[j + 1] = l_row.len();
        }
        // Rows of L, columns ascending (a transpose by counting sort).
        let mut r_ptr = vec![0usize; n + 1];
        for &r in &l_row {
            r_ptr[r + 1] += 1;
        }
        for k in 0..n {
            r_ptr[k + 1] += r_ptr[k];
        }
        let mut next = r_ptr.clone();
        let mut r_col = vec![0usize; l_row.len()];
        let mut r_slot = vec![0usize; l_row.len()];
        for j in 0..n {
            for p in l_ptr[j]..l_ptr[j + 1] {
                let r = l_row[p];
                r_col[next[r]] = j;
                r_slot[next[r]] = p;
                next[r] += 1;
            }
        }
        // The up-looking recurrence needs the pattern of each row of L to contain the
        // pattern of the matrix's row (it is its reach in the elimination tree).
        let mut mark = vec![usize::MAX; n];
        for k in 0..n {
            for q in r_ptr[k]..r_ptr[k + 1] {
                mark[r_col[q]] = k;
            }
            for p in a_ptr[k]..a_ptr[k + 1] {
                let i = a_row[p];
                if i < k && mark[i] != k {
                    return Err(bad("the pattern of L misses an entry of the matrix"));
                }
            }
        }
        let nnz_l = l_row.len();
        Ok(Simplicial {
            perm,
            a_ptr,
            a_row,
            a_slot,
            l_ptr,
            l_row,
            l_val: vec![0.0; nnz_l],
            r_ptr,
            r_col,
            r_slot,
            d: vec![0.0; n],
            y: vec![0.0; n],
        })
    }

    /// Numeric factorisation of the matrix with `values` in the analysed lower pattern's
    /// slots (length checked by the caller).
    pub(super) fn factor(
        &mut self,
        values: &[f64],
        zero_tol: f64,
    ) -> Result<FactorInfo, FactorError> {
        let n = self.d.len();
        let y = &mut self.y;
        for k in 0..n {
            for p in self.a_ptr[k]..self.a_ptr[k + 1] {
                y[self.a_row[p]] += values[self.a_slot[p]];
            }
            let mut dk = y[k];
            y[k] = 0.0;
            // Row k of L from the triangular solve L[..k, ..k] D z = A[..k, k], in ascending
            // (hence topological) order: column i updates only rows i < r < k of row k's reach.
            for q in self.r_ptr[k]..self.r_ptr[k + 1] {
                let (i, slot) = (self.r_col[q], self.r_slot[q]);
                let zi = y[i];
                y[i] = 0.0;
                let start = self.l_ptr[i];
                let rows = &self.l_row[start..slot];
                let vals = &self.l_val[start..slot];
                for t in 0..rows.len() {
                    // SAFETY: `t < rows.len() == vals.len()`, and every row index of L is
                    // below `n == y.len()` (checked in `new`).
                    unsafe {
                        let r = *rows.get_unchecked(t);
                        *y.get_unchecked_mut(r) -= *vals.get_unchecked(t) * zi;
                    }
                }
                let lki = zi / self.d[i];
                dk -= lki * zi;
                self.l_val[slot] = lki;
            }
            if dk == 0.0 || !dk.is_finite() {
                // Leave the work vector clean for the next call.
                y.iter_mut().for_each(|v| *v = 0.0);
                return Err(FactorError::Singular { index: k });
            }
            self.d[k] = dk;
        }
        Ok(FactorInfo {
            inertia: block_inertia(&self.d, None, zero_tol),
            nnz_factor: n + self.l_row.len(),
        })
    }

    /// Overwrites `rhs` with `A⁻¹ rhs` for the last factorised matrix.
    pub(super) fn solve(&mut self, rhs: &mut [f64]) {
        let x = &mut self.y;
        for (xi, &old) in x.iter_mut().zip(&self.perm) {
            *xi = rhs[old];
        }
        for j in 0..x.len() {
            let xj = x[j];
            let (s, e) = (self.l_ptr[j], self.l_ptr[j + 1]);
            for (&r, &l) in self.l_row[s..e].iter().zip(&self.l_val[s..e]) {
                x[r] -= l * xj;
            }
        }
        for (xi, d) in x.iter_mut().zip(&self.d) {
            *xi /= d;
        }
        for j in (0..x.len()).rev() {
            let (s, e) = (self.l_ptr[j], self.l_ptr[j + 1]);
            let dot: f64 = self.l_row[s..e]
                .iter()
                .zip(&self.l_val[s..e])
                .map(|(&r, &l)| l * x[r])
                .sum();
            x[j] -= dot;
        }
        for (xi, &old) in x.iter_mut().zip(&self.perm) {
            rhs[old] = *xi;
            *xi = 0.0;
        }
    }
}
