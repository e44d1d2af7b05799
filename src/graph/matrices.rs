//! Incidence, adjacency, degree and Laplacian matrices.
//!
//! Conventions (the problem set's): the oriented incidence matrix B is m x n,
//! row-edge column-vertex, +1 at the edge's tail (its first node) and -1 at
//! its head. Undirected: L = B^T W B = D - A. Directed: L = D_out - A with
//! A[i][j] = w for the edge `[i, j]` (i pursues j), so L 1 = 0 always and
//! 1^T L = 0 exactly when the digraph is balanced.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::Mat;

use super::Graph;

/// Oriented incidence matrix (m x n).
pub fn incidence(g: &Graph) -> Mat<f64> {
    let mut b = Mat::zeros(g.m(), g.n());
    for (k, &[i, j]) in g.edges().iter().enumerate() {
        b[(k, i)] = 1.0;
        b[(k, j)] = -1.0;
    }
    b
}

/// Weighted adjacency (symmetric when undirected; A[i][j] = w for `[i, j]` when directed).
pub fn adjacency(g: &Graph) -> Mat<f64> {
    let mut a = Mat::zeros(g.n(), g.n());
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        a[(i, j)] += w;
        if !g.is_directed() {
            a[(j, i)] += w;
        }
    }
    a
}

/// Weighted degrees (out-degrees when directed).
pub fn degrees(g: &Graph) -> Vec<f64> {
    let mut d = vec![0.0; g.n()];
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        d[i] += w;
        if !g.is_directed() {
            d[j] += w;
        }
    }
    d
}

/// Weighted in-degrees (equal to [`degrees`] when undirected).
pub fn in_degrees(g: &Graph) -> Vec<f64> {
    if !g.is_directed() {
        return degrees(g);
    }
    let mut d = vec![0.0; g.n()];
    for (&[_, j], &w) in g.edges().iter().zip(g.weights()) {
        d[j] += w;
    }
    d
}

/// Dense Laplacian, built entry by entry (not as a product) so its entries are exact.
pub fn laplacian(g: &Graph) -> Mat<f64> {
    let mut l = Mat::zeros(g.n(), g.n());
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        l[(i, i)] += w;
        l[(i, j)] -= w;
        if !g.is_directed() {
            l[(j, j)] += w;
            l[(j, i)] -= w;
        }
    }
    l
}

/// Which Laplacian: the combinatorial `L = D - A`, or one scaled by the degrees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normalization {
    /// `L = D - A`.
    #[default]
    Combinatorial,
    /// `D^{-1/2} L D^{-1/2}` (undirected only): symmetric, spectrum in [0, 2].
    Symmetric,
    /// `D^{-1} L = I - D^{-1} A`, with out-degrees for digraphs: the
    /// generator of the random walk.
    RandomWalk,
}

/// `D^{-1/2}` or `D^{-1}` of the (out-)degrees, 0 where the degree is 0: an
/// isolated node keeps a zero row (NetworkX's convention), so it adds a zero
/// eigenvalue as it does to `L`.
fn inverse_degree_powers(g: &Graph, power: f64) -> Vec<f64> {
    degrees(g)
        .into_iter()
        .map(|d| if d > 0.0 { d.powf(-power) } else { 0.0 })
        .collect()
}

/// The Laplacian with the given normalization (dense). Callers refuse the
/// symmetric normalization of a digraph before (it is not defined by `D`
/// alone there).
pub fn laplacian_of(g: &Graph, normalization: Normalization) -> Mat<f64> {
    let l = laplacian(g);
    match normalization {
        Normalization::Combinatorial => l,
        Normalization::Symmetric => {
            let s = inverse_degree_powers(g, 0.5);
            Mat::from_fn(g.n(), g.n(), |i, j| s[i] * l[(i, j)] * s[j])
        }
        Normalization::RandomWalk => {
            let s = inverse_degree_powers(g, 1.0);
            Mat::from_fn(g.n(), g.n(), |i, j| s[i] * l[(i, j)])
        }
    }
}

/// `D^{-1/2}` of the degrees (0 where the degree is 0): maps eigenvectors of
/// the symmetric normalization to those of the random-walk one.
pub fn inverse_sqrt_degrees(g: &Graph) -> Vec<f64> {
    inverse_degree_powers(g, 0.5)
}

/// Sparse Laplacian in compressed-column form, plus `shift` on the diagonal.
///
/// Built straight into its columns (a count, a scatter and a sort of each
/// column's rows) rather than from triplets: faer's triplet constructor sorts
/// all 4m + n of them globally, and on a complete graph of 2000 nodes that
/// took a second that cannot poll a deadline (this takes tens of ms).
pub fn laplacian_sparse(g: &Graph, shift: f64) -> SparseColMat<usize, f64> {
    let n = g.n();
    let undirected = !g.is_directed();
    // Column c holds its diagonal and row i of every entry L[i][c] = -w.
    let mut count = vec![1usize; n];
    for &[i, j] in g.edges() {
        count[j] += 1;
        if undirected {
            count[i] += 1;
        }
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0usize);
    for c in &count {
        col_ptr.push(col_ptr[col_ptr.len() - 1] + c);
    }
    let mut entries = vec![(0usize, 0.0f64); col_ptr[n]];
    let mut next = col_ptr[..n].to_vec();
    let mut put = |row: usize, col: usize, v: f64| {
        entries[next[col]] = (row, v);
        next[col] += 1;
    };
    let mut diag = vec![shift; n];
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        diag[i] += w;
        put(i, j, -w);
        if undirected {
            diag[j] += w;
            put(j, i, -w);
        }
    }
    for (c, &d) in diag.iter().enumerate() {
        put(c, c, d);
    }
    // Sorted rows: a graph's edges are distinct, so each row appears once
    // in a column (new_checked verifies it).
    for c in 0..n {
        entries[col_ptr[c]..col_ptr[c + 1]].sort_unstable_by_key(|e| e.0);
    }
    let (rows, vals): (Vec<usize>, Vec<f64>) = entries.into_iter().unzip();
    let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
    SparseColMat::new(symbolic, vals)
}

/// y = L x without forming L; O(n + m).
pub fn laplacian_apply(g: &Graph, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        let d = w * (x[i] - x[j]);
        y[i] += d;
        if !g.is_directed() {
            y[j] -= d;
        }
    }
}

/// Converts a faer matrix to row-major nested vectors (the wire format).
pub fn to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::GraphLimits;

    /// The problem set's Fig. 1 graph: edges 12, 23, 34, 24, 45, 15 (1-based).
    fn fig1() -> Graph {
        let edges = vec![[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]];
        Graph::new(5, edges, None, false, &GraphLimits::default()).unwrap()
    }

    #[test]
    fn fig1_incidence_and_laplacian_match_the_problem_set() {
        let h = [
            [1., -1., 0., 0., 0.],
            [0., 1., -1., 0., 0.],
            [0., 0., 1., -1., 0.],
            [0., 1., 0., -1., 0.],
            [0., 0., 0., 1., -1.],
            [1., 0., 0., 0., -1.],
        ];
        let l = [
            [2., -1., 0., 0., -1.],
            [-1., 3., -1., -1., 0.],
            [0., -1., 2., -1., 0.],
            [0., -1., -1., 3., -1.],
            [-1., 0., 0., -1., 2.],
        ];
        let g = fig1();
        assert_eq!(to_rows(&incidence(&g)), h.map(|r| r.to_vec()).to_vec());
        assert_eq!(to_rows(&laplacian(&g)), l.map(|r| r.to_vec()).to_vec());
        // L = H^T H and L = D - A, as the problem set notes.
        let b = incidence(&g);
        assert_eq!(
            to_rows(&(b.transpose() * &b)),
            l.map(|r| r.to_vec()).to_vec()
        );
        let d = degrees(&g);
        let a = adjacency(&g);
        let lap = laplacian(&g);
        for i in 0..5 {
            for j in 0..5 {
                let dij = if i == j { d[i] } else { 0.0 };
                assert_eq!(lap[(i, j)], dij - a[(i, j)]);
            }
        }
    }

    #[test]
    fn cyclic_pursuit_laplacian_is_eq5() {
        let g = crate::graph::builders::directed_cycle(4);
        let l = [
            [1., -1., 0., 0.],
            [0., 1., -1., 0.],
            [0., 0., 1., -1.],
            [-1., 0., 0., 1.],
        ];
        assert_eq!(to_rows(&laplacian(&g)), l.map(|r| r.to_vec()).to_vec());
    }

    #[test]
    fn sparse_and_matrix_free_agree_with_dense() {
        let g = fig1();
        let dense = laplacian(&g);
        let sparse = laplacian_sparse(&g, 0.0).to_dense();
        assert_eq!(to_rows(&dense), to_rows(&sparse));
        let x = [0.3, -1.0, 2.0, 0.5, 4.0];
        let mut y = [0.0; 5];
        laplacian_apply(&g, &x, &mut y);
        for i in 0..5 {
            let yi: f64 = (0..5).map(|j| dense[(i, j)] * x[j]).sum();
            assert!((yi - y[i]).abs() < 1e-14);
        }
    }

    #[test]
    fn sparse_laplacian_is_the_dense_one_plus_its_shift_weighted_and_directed() {
        // Edges listed high node first and out of order, weights distinct,
        // so a misplaced or unsorted entry changes the matrix.
        let edges = vec![[3, 0], [1, 2], [4, 1], [0, 2], [2, 4], [4, 3]];
        let weights = vec![0.5, 2.0, 1.5, 3.0, 0.25, 4.0];
        for directed in [false, true] {
            let g = Graph::new(
                5,
                edges.clone(),
                Some(weights.clone()),
                directed,
                &GraphLimits::default(),
            )
            .unwrap();
            let sparse = laplacian_sparse(&g, 0.75);
            let s = sparse.to_dense();
            let d = laplacian(&g);
            for i in 0..5 {
                for j in 0..5 {
                    let want = d[(i, j)] + if i == j { 0.75 } else { 0.0 };
                    assert_eq!(s[(i, j)], want, "({i}, {j}), directed {directed}");
                }
            }
            // Every stored entry is a distinct sorted row: the nonzeros of L
            // and the n diagonal entries, nothing else.
            let expected = 5 + if directed { 6 } else { 12 };
            assert_eq!(sparse.compute_nnz(), expected);
        }
    }
}
