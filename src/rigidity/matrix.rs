//! The rigidity matrix and its numeric rank.
//!
//! R(p) is m x dn: the row of edge (i, j) holds (p_i - p_j)^T in i's columns
//! and (p_j - p_i)^T in j's columns, so R(p) v = 0 exactly for the
//! infinitesimal motions v that keep every edge length to first order.

use faer::Mat;
use rand::{Rng, SeedableRng};

/// Rigidity matrix of `edges` at `positions` (n x d).
pub fn rigidity_matrix(positions: &[Vec<f64>], edges: &[[usize; 2]]) -> Mat<f64> {
    let d = positions.first().map_or(0, Vec::len);
    let n = positions.len();
    let mut r = Mat::zeros(edges.len(), d * n);
    for (k, &[i, j]) in edges.iter().enumerate() {
        for c in 0..d {
            let diff = positions[i][c] - positions[j][c];
            r[(k, d * i + c)] = diff;
            r[(k, d * j + c)] = -diff;
        }
    }
    r
}

/// Relative tolerance on singular values: a singular value counts when it
/// exceeds `max(m, dn) * eps * sigma_max` (LAPACK's and numpy's
/// `matrix_rank` default), the size of rounding in a backward-stable SVD.
pub fn rank_tolerance(rows: usize, cols: usize, sigma_max: f64) -> f64 {
    rows.max(cols) as f64 * f64::EPSILON * sigma_max
}

/// Numeric rank from the singular values of R (see [`rank_tolerance`]).
pub fn numeric_rank(r: &Mat<f64>) -> usize {
    if r.nrows() == 0 || r.ncols() == 0 {
        return 0;
    }
    let s = singular_values(r);
    let tol = rank_tolerance(r.nrows(), r.ncols(), s.first().copied().unwrap_or(0.0));
    s.iter().filter(|&&x| x > tol).count()
}

/// Numeric rank and rigidity eigenvalue from one SVD (see [`numeric_rank`]
/// and [`rigidity_eigenvalue`]).
pub fn rank_and_eigenvalue(r: &Mat<f64>, max_rank: usize) -> (usize, f64) {
    if r.nrows() == 0 || r.ncols() == 0 {
        return (0, 0.0);
    }
    let s = singular_values(r);
    let tol = rank_tolerance(r.nrows(), r.ncols(), s.first().copied().unwrap_or(0.0));
    let rank = s.iter().filter(|&&x| x > tol).count();
    let eig = match max_rank {
        0 => 0.0,
        k => s.get(k - 1).map_or(0.0, |x| x * x),
    };
    (rank, eig)
}

/// Memory of the dense rigidity matrix of `m` edges in dimension `d` over
/// `n` nodes and its SVD workspace (see [`crate::cost`]).
pub fn cost(m: usize, n: usize, d: usize) -> crate::cost::Cost {
    let (a, b) = (m as f64, (d * n) as f64);
    // faer's SVD scratch, values only: 4.1 MB at 480 x 480, 151 MB at
    // 3000 x 3000 (`svd_scratch`), about 18 bytes per entry of the square
    // of the shorter side.
    crate::cost::Cost::memory(2.0 * 8.0 * a * b + 20.0 * a.min(b).powi(2))
}

/// Seconds of the singular values of an m x dn rigidity matrix
/// (bidiagonalisation, about 4 m k^2 flops with k the smaller side).
pub fn svd_seconds(m: usize, n: usize, d: usize) -> f64 {
    let (a, b) = (m as f64, (d * n) as f64);
    let (long, short) = if a >= b { (a, b) } else { (b, a) };
    4.0 * long * short * short / crate::cost::dense_rate()
}

/// Singular values, descending. Computed on the smaller Gram side's
/// dimension by taking the SVD of R or R^T, whichever is wide.
pub fn singular_values(r: &Mat<f64>) -> Vec<f64> {
    let mut s = if r.nrows() >= r.ncols() {
        r.singular_values()
    } else {
        r.transpose().to_owned().singular_values()
    }
    .unwrap_or_else(|_| vec![f64::NAN; r.nrows().min(r.ncols())]);
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// The rigidity eigenvalue: the (t + 1)-th smallest eigenvalue of R^T R,
/// t = dn - max_rank the number of trivial motions (d(d+1)/2 when n > d).
/// Positive exactly when the framework is infinitesimally rigid. Computed
/// as the squared (max_rank)-th largest singular value of R, which avoids
/// forming R^T R.
pub fn rigidity_eigenvalue(r: &Mat<f64>, max_rank: usize) -> f64 {
    if max_rank == 0 {
        return 0.0;
    }
    let s = singular_values(r);
    s.get(max_rank - 1).map_or(0.0, |x| x * x)
}

/// Seeded random positions in the unit cube of dimension d (ChaCha8).
pub fn generic_positions(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| (0..d).map(|_| rng.random::<f64>()).collect())
        .collect()
}
