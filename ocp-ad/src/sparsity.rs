//! Sparsity patterns of derivative matrices: triplets in column-major order.

/// A sparsity pattern as triplets in column-major order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sparsity {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Row index of each structural nonzero.
    pub rows: Vec<usize>,
    /// Column index of each structural nonzero.
    pub cols: Vec<usize>,
}

impl Sparsity {
    /// Number of structural nonzeros.
    pub fn nnz(&self) -> usize {
        self.rows.len()
    }
    /// Compressed-column pointers (`ncols + 1` entries; entries are sorted by column).
    pub fn col_ptrs(&self) -> Vec<usize> {
        let mut p = vec![0; self.ncols + 1];
        // Entries with a column out of range (only in hand-built patterns) are not counted.
        for &c in self.cols.iter().filter(|&&c| c < self.ncols) {
            p[c + 1] += 1;
        }
        for j in 0..self.ncols {
            p[j + 1] += p[j];
        }
        p
    }
    /// Position of entry `(row, col)` in the pattern, if structurally nonzero. Binary search
    /// in the column-major order this crate produces (a linear scan if the pattern was built
    /// unsorted by hand).
    pub fn position(&self, row: usize, col: usize) -> Option<usize> {
        let n = self.rows.len().min(self.cols.len());
        let key = |k: usize| (self.cols[k], self.rows[k]);
        let (mut lo, mut hi) = (0, n);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if key(mid) < (col, row) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        if lo < n && key(lo) == (col, row) {
            return Some(lo);
        }
        let sorted = (1..n).all(|k| key(k - 1) < key(k));
        if sorted {
            None
        } else {
            (0..n).find(|&k| key(k) == (col, row))
        }
    }
}
