//! lambda_2 and the Fiedler vector of large sparse undirected graphs.
//!
//! Shift-invert Lanczos: with A = L + sigma I (sigma = 1e-8 * max degree, so
//! A is safely positive definite and its Cholesky factor exists), the
//! largest eigenvalue of A^{-1} on the complement of 1 is 1 / (lambda_2 +
//! sigma), and Lanczos converges to it in a few dozen solves because the
//! inverse spreads the small end of the spectrum apart. faer's supernodal
//! sparse Cholesky (with its fill-reducing ordering) does the solves; the
//! Krylov basis is fully reorthogonalised (twice), and the final answer is
//! the Rayleigh quotient of L itself, accepted only when
//! ||L v - lambda_2 v|| <= 1e-10 ||L||_inf.

use faer::Side;
use rand::{Rng, SeedableRng};

use super::{
    combinatorial, disconnected_fiedler, normalize_with_sign, residual, zero_tolerance, Fiedler,
    Method, SpectralError, Spectrum,
};
use crate::deadline::Deadline;
use crate::graph::{matrices, Graph};

/// Krylov basis size before an explicit restart.
const BASIS: usize = 48;
/// Krylov basis size (for the cost model).
pub const BASIS_SIZE: usize = BASIS;
/// Total Lanczos steps before giving up.
const MAX_STEPS: usize = 1200;
/// Accepted ||L v - lambda v|| relative to ||L||_inf.
pub const RESIDUAL_TOL: f64 = 1e-10;

/// Partial spectrum: `eigenvalues` = [0, lambda_2] (`complete` is false).
pub fn spectrum(g: &Graph, deadline: &Deadline) -> Result<Spectrum, SpectralError> {
    let comb = combinatorial(g);
    let fiedler = if g.n() < 2 {
        None
    } else if comb.components > 1 {
        Some(disconnected_fiedler(&comb.labels))
    } else {
        Some(lanczos_fiedler(g, deadline)?)
    };
    let mut eigenvalues = vec![0.0];
    eigenvalues.extend(fiedler.as_ref().map(|f| f.lambda2));
    let convergence_rate = fiedler
        .as_ref()
        .filter(|_| comb.components == 1)
        .map(|f| f.lambda2);
    Ok(Spectrum {
        method: Method::Sparse,
        eigenvalues_imag: vec![0.0; eigenvalues.len()],
        eigenvalues,
        complete: false,
        eigenvectors: None,
        zero_tolerance: zero_tolerance(g),
        zero_multiplicity: comb.components,
        components: comb.components,
        connected: comb.components == 1,
        component_labels: comb.labels,
        fiedler,
        convergence_rate,
        balanced: None,
        roots: None,
    })
}

/// Nonzeros of the sparse Cholesky factor shift-invert Lanczos would
/// compute for `g` (faer's symbolic analysis with its fill-reducing
/// ordering: O(edges) work, no numeric values), for the cost model. Graphs
/// without local structure (random graphs, expanders) fill in almost
/// densely, which the edge count alone does not show.
pub fn factor_nonzeros(g: &Graph) -> Option<usize> {
    let a = matrices::laplacian_sparse(g, 1.0);
    faer::sparse::linalg::cholesky::factorize_symbolic_cholesky(
        a.symbolic(),
        Side::Lower,
        Default::default(),
        Default::default(),
    )
    .ok()
    .map(|s| s.len_val())
}

/// Graphs with at most this many edges get faer's symbolic analysis
/// whatever their envelope: its ordering (AMD) then takes at most about
/// 0.15 s, measured on random graphs (whose fill is the worst).
pub const ALWAYS_ANALYSED_EDGES: usize = 100_000;

/// The sparse factor's nonzeros, or why they are not computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fill {
    /// From faer's symbolic analysis.
    Exact(usize),
    /// The analysis was not run: the RCM envelope (this many nonzeros)
    /// exceeds `limit`, and AMD's time grows with the fill (4.8 s for a
    /// 100k-node random graph of 2M edges, 49 s at 1M nodes), which
    /// nothing cheaper bounds.
    Unbounded {
        /// The RCM envelope.
        envelope: f64,
    },
}

/// [`factor_nonzeros`] when its cost is bounded: the graph is small
/// ([`ALWAYS_ANALYSED_EDGES`]) or its RCM envelope, an upper bound on the
/// fill of one ordering computed in O(edges), is within `limit` nonzeros
/// (then AMD, which eliminates no worse on such graphs, stays cheap).
pub fn bounded_factor_nonzeros(g: &Graph, limit: f64) -> Option<Fill> {
    if g.m() > ALWAYS_ANALYSED_EDGES {
        let pos = crate::graph::ordering::reverse_cuthill_mckee(g);
        let envelope = crate::graph::ordering::envelope(g, &pos);
        if envelope > limit {
            return Some(Fill::Unbounded { envelope });
        }
    }
    factor_nonzeros(g).map(Fill::Exact)
}

/// Shift-invert Lanczos for a connected undirected graph with n >= 2.
pub fn lanczos_fiedler(g: &Graph, deadline: &Deadline) -> Result<Fiedler, SpectralError> {
    let n = g.n();
    let dmax = g.max_degree();
    let norm = 2.0 * dmax;
    let sigma = 1e-8 * dmax;
    let a = matrices::laplacian_sparse(g, sigma);
    let mut llt = super::factor::Factor::new(a.as_ref(), deadline)?;
    let mut solve = |x: &mut [f64]| {
        llt.solve_in_place(x);
        deflate(x);
    };
    let res_tol = RESIDUAL_TOL * norm;

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x00f1_ed1e);
    let mut start: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    deflate(&mut start);
    let mut steps = 0;
    let mut best = (f64::INFINITY, 0.0, start.clone());
    while steps < MAX_STEPS {
        normalize(&mut start);
        let mut q: Vec<Vec<f64>> = vec![start.clone()];
        let (mut alpha, mut beta) = (Vec::new(), Vec::new());
        loop {
            if deadline.expired() {
                return Err(SpectralError::TimedOut);
            }
            steps += 1;
            let j = q.len() - 1;
            let mut w = q[j].clone();
            solve(&mut w);
            let aj = dot(&w, &q[j]);
            alpha.push(aj);
            for _ in 0..2 {
                for qk in &q {
                    let c = dot(&w, qk);
                    axpy(&mut w, -c, qk);
                }
            }
            let bj = dot(&w, &w).sqrt();
            let (theta, s) = top_ritz(&alpha, &beta)?;
            let estimate = (bj * s[j]).abs() * (norm + sigma) / theta;
            let breakdown = bj <= 1e-13 * theta;
            let full = q.len() == BASIS || steps >= MAX_STEPS;
            if estimate <= res_tol || breakdown || full {
                let mut y = vec![0.0; n];
                for (qk, &sk) in q.iter().zip(&s) {
                    axpy(&mut y, sk, qk);
                }
                deflate(&mut y);
                normalize(&mut y);
                let lambda = rayleigh(g, &y);
                let r = residual(g, &y, lambda);
                if r <= res_tol {
                    normalize_with_sign(&mut y);
                    return Ok(Fiedler {
                        lambda2: lambda,
                        residual: r,
                        vector: y,
                        multiplicity: None,
                        iterations: steps,
                    });
                }
                if r < best.0 {
                    best = (r, lambda, y.clone());
                }
                if breakdown || full {
                    start = y;
                    break;
                }
            }
            scale(&mut w, 1.0 / bj);
            beta.push(bj);
            q.push(w);
        }
    }
    Err(SpectralError::NoConvergence(format!(
        "after {steps} Lanczos steps the best residual was {:.3e} (lambda_2 ~ {:.6e}), above the tolerance {res_tol:.3e}",
        best.0, best.1
    )))
}

/// Largest eigenpair of the Lanczos tridiagonal matrix. Fails (rather
/// than panics) when the recurrence produced non-finite entries, which
/// weights spanning hundreds of orders of magnitude can cause.
fn top_ritz(alpha: &[f64], beta: &[f64]) -> Result<(f64, Vec<f64>), SpectralError> {
    let k = alpha.len();
    if alpha.iter().chain(beta).any(|x| !x.is_finite()) {
        return Err(SpectralError::NoConvergence(
            "the Lanczos recurrence overflowed: the weights' range is too wide".into(),
        ));
    }
    let t = faer::Mat::<f64>::from_fn(k, k, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let evd = t
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| SpectralError::NoConvergence(format!("tridiagonal eigensolver: {e:?}")))?;
    let s = evd.U().col(k - 1).iter().copied().collect();
    Ok((evd.S().column_vector()[k - 1], s))
}

fn rayleigh(g: &Graph, y: &[f64]) -> f64 {
    g.edges()
        .iter()
        .zip(g.weights())
        .map(|(&[i, j], &w)| w * (y[i] - y[j]).powi(2))
        .sum::<f64>()
        / dot(y, y)
}

/// Removes the component along 1 (the null vector of L).
fn deflate(x: &mut [f64]) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter_mut().for_each(|v| *v -= mean);
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    y.iter_mut().zip(x).for_each(|(yi, xi)| *yi += a * xi);
}

fn normalize(x: &mut [f64]) {
    let inv = 1.0 / dot(x, x).sqrt();
    scale(x, inv);
}

fn scale(x: &mut [f64], a: f64) {
    x.iter_mut().for_each(|v| *v *= a);
}
