//! A simplicial (up-looking) LDLᵀ numeric kernel on faer's symbolic analysis.
//!
//! faer computes the fill-reducing ordering and the pattern of `L`; everything the numeric
//! factorisation would otherwise rediscover per call is precomputed here once per pattern:
//! the permuted upper triangle of the matrix (with the slot of each entry in the caller's value
//! array) and the row patterns of `L` (with the slot of each entry in its column). The
//! factorisation is then a fixed sequence of sparse scatter-updates: no elimination-tree
//! reach, no permutation of the matrix, no allocation. On the KKT matrices of the robot
//! problems this takes about a third of the instructions of faer's general simplicial kernel.
//!
//! A trailing block of columns is stored dense: the largest run of consecutive columns whose
//! rows in `L` are exactly the later columns of the run (a root supernode of the elimination
//! tree, e.g. the columns the pseudospectral differentiation matrix couples all together),
//! grown by the half-dense columns before it whose rows stay inside it. Its part of each
//! row's solve runs the same operations in the same order as the sparse loop (so the results
//! are those of the sparse kernel), on contiguous columns, with no row indices to load, four
//! rows at a time (each column segment loaded once for the four). On the wafer robot's KKT
//! matrices it holds 80-85 % of the updates.
//! (faer's blocked dense LDLᵀ on the block's Schur complement was as fast, but less accurate
//! on the nearly singular matrices of wafer case 1: residuals 3.5x larger on average.)

use super::{block_inertia, counting_sort, FactorError, FactorInfo, LowerPattern};

/// The smallest block worth dense storage.
const MIN_DENSE_BLOCK: usize = 32;

/// Rows of the dense block solved together.
const BLOCK_ROWS: usize = 4;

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
    /// The dense block: its first column, its size `t`, and its columns of `L` (`t x t`,
    /// column-major, below the diagonal); their entries are not in the sparse storage.
    block_start: usize,
    block_dim: usize,
    block: Vec<f64>,
    /// Rows of the block waiting for `block_rows`: their Schur complement rows and pivots.
    zbuf: Vec<f64>,
    dk_buf: [f64; BLOCK_ROWS],
}

impl Simplicial {
    /// Builds the kernel from the lower-triangle `pattern`, the permutation `perm[new] = old`
    /// with its inverse `inv` (checked by [`super::inverse_permutation`]) and the pattern of
    /// `L` by columns (`l_col_ptr`, `l_row_idx`, in the permuted order,
    /// the diagonal included or not).
    pub(super) fn new(
        pattern: &LowerPattern,
        perm: Vec<usize>,
        inv: &[usize],
        l_col_ptr: &[usize],
        l_row_idx: &[usize],
    ) -> Result<Simplicial, FactorError> {
        let n = pattern.dim;
        let bad =
            |what: &str| FactorError::Analysis(format!("inconsistent symbolic factor: {what}"));
        if perm.len() != n || inv.len() != n || l_col_ptr.len() != n + 1 {
            return Err(bad("dimensions"));
        }
        // Upper triangle of P A Pᵀ by columns.
        let entries = (0..n).flat_map(|c| {
            (pattern.col_ptr[c]..pattern.col_ptr[c + 1]).map(move |s| {
                let (i, j) = (inv[pattern.row_idx[s]], inv[c]);
                (i.max(j), (i.min(j), s))
            })
        });
        let (a_ptr, upper) = counting_sort(n, entries);
        let (a_row, a_slot): (Vec<usize>, Vec<usize>) = upper.into_iter().unzip();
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
        let (block_start, block_dim) = dense_block(&l_ptr, &l_row);
        if block_dim > 0 {
            // Its columns leave the sparse storage.
            let (p, e) = (block_start, block_start + block_dim);
            let removed = l_ptr[e] - l_ptr[p];
            l_row.drain(l_ptr[p]..l_ptr[e]);
            for j in p..e {
                l_ptr[j + 1] = l_ptr[p];
            }
            for ptr in &mut l_ptr[e + 1..] {
                *ptr -= removed;
            }
        }
        // Rows of L, columns ascending (the transpose).
        let (lp, lr) = (&l_ptr, &l_row);
        let by_row = (0..n).flat_map(|j| (lp[j]..lp[j + 1]).map(move |p| (lr[p], (j, p))));
        let (r_ptr, rows) = counting_sort(n, by_row);
        let (r_col, r_slot): (Vec<usize>, Vec<usize>) = rows.into_iter().unzip();
        // The up-looking recurrence needs the pattern of each row of L to contain the
        // pattern of the matrix's row (it is its reach in the elimination tree).
        let mut mark = vec![usize::MAX; n];
        for k in 0..n {
            for q in r_ptr[k]..r_ptr[k + 1] {
                mark[r_col[q]] = k;
            }
            let in_block = |i: usize| (block_start..block_start + block_dim).contains(&i);
            for p in a_ptr[k]..a_ptr[k + 1] {
                let i = a_row[p];
                if i < k && mark[i] != k && !(in_block(i) && in_block(k)) {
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
            block_start,
            block_dim,
            block: vec![0.0; block_dim * block_dim],
            zbuf: vec![0.0; BLOCK_ROWS * block_dim],
            dk_buf: [0.0; BLOCK_ROWS],
        })
    }

    /// Numeric factorisation of the matrix with `values` in the analysed lower pattern's
    /// slots (length checked by the caller).
    pub(super) fn factor(
        &mut self,
        values: &[f64],
        zero_tol: f64,
    ) -> Result<FactorInfo, FactorError> {
        // The work vector apart, so that the rows of the dense block can borrow `self`.
        let mut y = std::mem::take(&mut self.y);
        let rows = self.factor_rows(values, &mut y);
        self.y = y;
        rows?;
        Ok(FactorInfo {
            inertia: block_inertia(&self.d, None, zero_tol),
            nnz_factor: self.d.len() + self.l_row.len(),
        })
    }

    /// The rows of the factorisation, into `l_val`, `block` and `d` (`y`: the zero work
    /// vector, left zero).
    fn factor_rows(&mut self, values: &[f64], y: &mut [f64]) -> Result<(), FactorError> {
        let n = self.d.len();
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
            let (p, t) = (self.block_start, self.block_dim);
            if (p..p + t).contains(&k) {
                // The block's part of the solve: y[p..k] holds row k of the Schur complement.
                // The rows are buffered and solved BLOCK_ROWS at a time (`block_rows`).
                let kk = k - p;
                let j = kk % BLOCK_ROWS;
                self.zbuf[j * t..j * t + kk].copy_from_slice(&y[p..k]);
                y[p..k].fill(0.0);
                self.dk_buf[j] = dk;
                if j == BLOCK_ROWS - 1 || kk == t - 1 {
                    self.block_rows(kk - j, j + 1)?;
                }
                continue;
            }
            if dk == 0.0 || !dk.is_finite() {
                // Leave the work vector clean for the next call.
                y.iter_mut().for_each(|v| *v = 0.0);
                return Err(FactorError::Singular { index: k });
            }
            self.d[k] = dk;
        }
        Ok(())
    }

    /// Rows `first..first + m` of the block (`m <= BLOCK_ROWS`), their Schur complement
    /// rows in `zbuf` and pivots so far in `dk_buf`: the rest of their solve, in lockstep
    /// over the block's columns, each column segment loaded once for all the rows. Every
    /// entry sees the same operations in the same order as in the sparse loop (ascending
    /// columns; a row's entry in an earlier row's column after that row's multiplier is
    /// known), so the results are the sparse kernel's.
    fn block_rows(&mut self, first: usize, m: usize) -> Result<(), FactorError> {
        let (p, t) = (self.block_start, self.block_dim);
        let Simplicial {
            zbuf,
            dk_buf,
            block,
            d,
            ..
        } = self;
        let mut dk = *dk_buf;
        let (z0, rest) = zbuf.split_at_mut(t);
        let (z1, rest) = rest.split_at_mut(t);
        let (z2, z3) = rest.split_at_mut(t);
        let mut z: [&mut [f64]; BLOCK_ROWS] = [z0, z1, z2, z3];
        let finish = |j: usize, d: &mut [f64], dk: f64| {
            if dk == 0.0 || !dk.is_finite() {
                return Err(FactorError::Singular {
                    index: p + first + j,
                });
            }
            d[p + first + j] = dk;
            Ok(())
        };
        let last = first + m - 1;
        for ii in 0..last {
            if ii >= first {
                // Row ii is complete: its pivot is needed from here on.
                finish(ii - first, d, dk[ii - first])?;
            }
            let mut zi = [0.0; BLOCK_ROWS];
            for j in 0..m {
                if ii < first + j {
                    zi[j] = z[j][ii];
                    z[j][ii] = 0.0;
                }
            }
            let col = &block[ii * t..(ii + 1) * t];
            if ii + 1 < first {
                let [a, b, c, e] = &mut z;
                let r = ii + 1..first;
                for ((((ya, yb), yc), ye), &l) in a[r.clone()]
                    .iter_mut()
                    .zip(&mut b[r.clone()])
                    .zip(&mut c[r.clone()])
                    .zip(&mut e[r.clone()])
                    .zip(&col[r])
                {
                    *ya -= l * zi[0];
                    *yb -= l * zi[1];
                    *yc -= l * zi[2];
                    *ye -= l * zi[3];
                }
            }
            let piv = d[p + ii];
            for j in 0..m {
                if ii < first + j {
                    let lki = zi[j] / piv;
                    dk[j] -= lki * zi[j];
                    block[ii * t + first + j] = lki;
                }
            }
            // The rows' entries in the columns of the rows before them, now known.
            for j in 1..m {
                for r in (ii + 1).max(first)..first + j {
                    z[j][r] -= block[ii * t + r] * zi[j];
                }
            }
        }
        finish(m - 1, d, dk[m - 1])
    }

    /// Columns factorised densely (0: none).
    pub(super) fn dense_block_dim(&self) -> usize {
        self.block_dim
    }

    /// Overwrites `rhs` with `A⁻¹ rhs` for the last factorised matrix.
    pub(super) fn solve(&mut self, rhs: &mut [f64]) {
        let x = &mut self.y;
        for (xi, &old) in x.iter_mut().zip(&self.perm) {
            *xi = rhs[old];
        }
        let n = x.len();
        let (p, t) = (self.block_start, self.block_dim);
        let forward = |x: &mut [f64], j: usize| {
            let xj = x[j];
            let (s, e) = (self.l_ptr[j], self.l_ptr[j + 1]);
            for (&r, &l) in self.l_row[s..e].iter().zip(&self.l_val[s..e]) {
                x[r] -= l * xj;
            }
        };
        (0..p).for_each(|j| forward(x, j));
        // The block's columns update only its own rows.
        let xb = &mut x[p..p + t];
        for j in 0..t {
            let xj = xb[j];
            let col = &self.block[j * t + j + 1..(j + 1) * t];
            for (xi, &l) in xb[j + 1..].iter_mut().zip(col) {
                *xi -= l * xj;
            }
        }
        (p + t..n).for_each(|j| forward(x, j));
        for (xi, d) in x.iter_mut().zip(&self.d) {
            *xi /= d;
        }
        let backward = |x: &mut [f64], j: usize| {
            let (s, e) = (self.l_ptr[j], self.l_ptr[j + 1]);
            let dot: f64 = self.l_row[s..e]
                .iter()
                .zip(&self.l_val[s..e])
                .map(|(&r, &l)| l * x[r])
                .sum();
            x[j] -= dot;
        };
        (p + t..n).rev().for_each(|j| backward(x, j));
        let xb = &mut x[p..p + t];
        for j in (0..t).rev() {
            let col = &self.block[j * t + j + 1..(j + 1) * t];
            let dot: f64 = col.iter().zip(&xb[j + 1..]).map(|(l, x)| l * x).sum();
            xb[j] -= dot;
        }
        (0..p).rev().for_each(|j| backward(x, j));
        for (xi, &old) in x.iter_mut().zip(&self.perm) {
            rhs[old] = *xi;
            *xi = 0.0;
        }
    }
}

/// The largest run of consecutive columns `p..p + t` whose rows in `L` (strictly lower, by
/// columns) are exactly the later columns of the run, if it has at least
/// [`MIN_DENSE_BLOCK`] columns, grown by the half-dense columns before it that it closes;
/// else `(n, 0)`.
fn dense_block(l_ptr: &[usize], l_row: &[usize]) -> (usize, usize) {
    let n = l_ptr.len() - 1;
    // The end of the run that column j can belong to: its rows are j + 1 ..= last, contiguous.
    let closes = |j: usize| {
        let rows = &l_row[l_ptr[j]..l_ptr[j + 1]];
        match (rows.first(), rows.last()) {
            (Some(&a), Some(&b)) => (a == j + 1 && b - a + 1 == rows.len()).then_some(b + 1),
            _ => Some(j + 1),
        }
    };
    let mut best = (n, 0);
    let mut j = 0;
    while j < n {
        let Some(e) = closes(j) else {
            j += 1;
            continue;
        };
        let mut k = j;
        while k < e && closes(k) == Some(e) {
            k += 1;
        }
        if k == e && e - j > best.1 {
            best = (j, e - j);
        }
        j = k.max(j + 1);
    }
    if best.1 < MIN_DENSE_BLOCK {
        return (n, 0);
    }
    // Grown downwards by the columns before it whose rows stay inside it and fill at least
    // half of their part of it (zeros are cheap in the dense kernel; a sparse column is not).
    let (mut p, e) = (best.0, best.0 + best.1);
    while p > 0 {
        let j = p - 1;
        let rows = &l_row[l_ptr[j]..l_ptr[j + 1]];
        let inside = rows.last().is_none_or(|&r| r < e);
        if !(inside && 2 * rows.len() >= e - 1 - j) {
            break;
        }
        p = j;
    }
    (p, e - p)
}
