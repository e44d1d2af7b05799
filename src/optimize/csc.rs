//! Building clarabel's compressed-sparse-column matrices from triplets.

use clarabel::algebra::CscMatrix;

/// Accumulates (row, col, value) entries; duplicates are summed.
#[derive(Debug, Clone, Default)]
pub struct Triplets {
    rows: usize,
    cols: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl Triplets {
    /// An empty rows x cols matrix.
    pub fn new(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            entries: Vec::new(),
        }
    }

    /// Adds `value` at (row, col); duplicates are summed.
    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        debug_assert!(row < self.rows && col < self.cols);
        if value != 0.0 {
            self.entries.push((row, col, value));
        }
    }

    /// The row count.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Grows the row count (rows are appended block by block).
    pub fn set_rows(&mut self, rows: usize) {
        self.rows = rows;
    }

    /// The matrix in clarabel's compressed-column form.
    pub fn into_csc(mut self) -> CscMatrix<f64> {
        self.entries.sort_unstable_by_key(|&(r, c, _)| (c, r));
        let mut colptr = vec![0usize; self.cols + 1];
        let mut rowval = Vec::with_capacity(self.entries.len());
        let mut nzval: Vec<f64> = Vec::with_capacity(self.entries.len());
        let mut last: Option<(usize, usize)> = None;
        for (r, c, v) in self.entries {
            if last == Some((r, c)) {
                *nzval.last_mut().expect("an entry precedes its duplicate") += v;
                continue;
            }
            rowval.push(r);
            nzval.push(v);
            colptr[c + 1] += 1;
            last = Some((r, c));
        }
        for c in 0..self.cols {
            colptr[c + 1] += colptr[c];
        }
        CscMatrix::new(self.rows, self.cols, colptr, rowval, nzval)
    }
}
