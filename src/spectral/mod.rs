//! Laplacian spectra: eigenvalues, Fiedler vectors, connectivity indices.
//!
//! - [`dense`]: full spectra of the combinatorial, normalized and
//!   random-walk Laplacians. Symmetric ones go to LAPACK ([`lapack`]:
//!   `dsyevd`, or every eigenvalue plus the Fiedler vector for the price of
//!   the eigenvalues), faer's self-adjoint solver standing by; directed ones
//!   use faer's general (real Schur) eigensolver, so complex eigenvalues stay
//!   complex.
//! - [`sparse`]: lambda_2 and the Fiedler vector of large undirected graphs
//!   by shift-invert Lanczos on a sparse Cholesky factor, never forming a
//!   dense matrix.
//! - [`gradient`]: d lambda_2 / d w and d lambda_2 / d x for proximity graphs.
//!
//! # Zero tolerance
//! An eigenvalue counts as zero when its modulus is at most
//! `ZERO_TOL_FACTOR * n * eps * ||L||_inf` (see [`zero_tolerance`]). Backward
//! stable eigensolvers return eigenvalues with errors of order
//! `n * eps * ||L||`; the factor 1000 leaves room for the conditioning of
//! directed Laplacians. A graph whose true lambda_2 is below the tolerance
//! (weights spanning more than ~10^10) is reported with a larger zero
//! multiplicity than its component count: numerically it is disconnected.
//!
//! # Fiedler vector convention
//! Unit length, orthogonal to 1, and its first entry with magnitude above
//! `1e-8 * max|v_i|` is positive. For a disconnected graph (lambda_2 = 0) the
//! vector is the canonical one from the components: proportional to the
//! indicator of component 0 minus its mean, identical in both methods.

pub mod cost;
pub mod dense;
pub mod factor;
pub mod gradient;
pub mod lapack;
pub mod sparse;

use crate::deadline::Deadline;
use crate::graph::matrices::Normalization;
use crate::graph::{components, Graph};

/// Safety factor over `n * eps * ||L||` in [`zero_tolerance`].
pub const ZERO_TOL_FACTOR: f64 = 1e3;

/// Which algorithm computes the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Full dense eigendecomposition.
    Dense,
    /// Sparse shift-invert Lanczos: lambda_2 and the Fiedler vector only.
    Sparse,
    /// Dense up to [`SpectrumOptions::dense_max_nodes`] nodes, sparse above
    /// (undirected graphs only).
    #[default]
    Auto,
}

/// Options of [`spectrum`]; the defaults fit interactive use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectrumOptions {
    /// Return eigenvectors (dense method) as well. Default false.
    pub eigenvectors: bool,
    /// Default [`Method::Auto`].
    pub method: Method,
    /// Largest graph the dense method accepts (and `Auto` sends to it).
    /// Default 2000: a dense n = 2000 decomposition takes about a second.
    pub dense_max_nodes: usize,
    /// Which Laplacian. Default combinatorial; the normalized ones are
    /// solved densely.
    pub normalization: Normalization,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            eigenvectors: false,
            method: Method::Auto,
            dense_max_nodes: 2000,
            normalization: Normalization::Combinatorial,
        }
    }
}

/// Why a spectrum could not be computed. Bad requests are rejected before.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectralError {
    /// The deadline passed.
    #[error("the computation ran out of its time budget")]
    TimedOut,
    /// The request asks for something this method cannot do.
    #[error("{0}")]
    Unsupported(String),
    /// The eigensolver did not converge.
    #[error("the eigensolver did not converge: {0}")]
    NoConvergence(String),
}

/// Eigenvectors as row-major n x k matrices (column k pairs with eigenvalue k).
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenvectors {
    /// Real parts, one column per eigenvalue.
    pub re: Vec<Vec<f64>>,
    /// Imaginary parts; `None` for symmetric Laplacians (real eigenvectors).
    pub im: Option<Vec<Vec<f64>>>,
}

/// Everything the spectrum endpoint reports about one Laplacian.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// The method that ran (never `Auto`).
    pub method: Method,
    /// Real parts, ascending; ties by imaginary part.
    pub eigenvalues: Vec<f64>,
    /// Imaginary parts in the same order (zeros for symmetric Laplacians).
    pub eigenvalues_imag: Vec<f64>,
    /// False when only the smallest eigenvalues were computed (sparse method).
    pub complete: bool,
    /// Eigenvectors, when asked for.
    pub eigenvectors: Option<Eigenvectors>,
    /// Eigenvalues at most this are zero: 1000 n eps ||L||_inf.
    pub zero_tolerance: f64,
    /// Eigenvalues with modulus <= `zero_tolerance` (dense); the component
    /// count, which equals it for undirected graphs (sparse).
    pub zero_multiplicity: usize,
    /// Component count (weak components for digraphs), from the edge list.
    pub components: usize,
    /// Component index of each node.
    pub component_labels: Vec<usize>,
    /// One component.
    pub connected: bool,
    /// Undirected only.
    pub fiedler: Option<Fiedler>,
    /// Smallest real part over the nonzero eigenvalues; `None` when all are zero.
    pub convergence_rate: Option<f64>,
    /// Digraphs only: 1^T L = 0.
    pub balanced: Option<bool>,
    /// Digraphs only: the root set of a rooted out-branching, if one exists.
    pub roots: Option<Option<Vec<usize>>>,
}

/// lambda_2 with its unit Fiedler vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Fiedler {
    /// lambda_2.
    pub lambda2: f64,
    /// Its unit Fiedler vector (first significant entry positive).
    pub vector: Vec<f64>,
    /// How many eigenvalues lie within the zero tolerance of lambda_2 (dense);
    /// 1 means the gradient formulas apply. `None` from the sparse method.
    pub multiplicity: Option<usize>,
    /// ||L v - lambda_2 v||.
    pub residual: f64,
    /// Lanczos iterations (sparse method); 0 for dense.
    pub iterations: usize,
}

/// The tolerance below which an eigenvalue counts as zero (module docs).
pub fn zero_tolerance(g: &Graph) -> f64 {
    let (dout, din) = (
        crate::graph::matrices::degrees(g),
        crate::graph::matrices::in_degrees(g),
    );
    let norm = dout
        .iter()
        .zip(&din)
        .map(|(a, b)| a + b)
        .fold(0.0, f64::max);
    ZERO_TOL_FACTOR * g.n() as f64 * f64::EPSILON * norm.max(f64::MIN_POSITIVE)
}

/// Computes the spectrum of `g`'s Laplacian.
pub fn spectrum(
    g: &Graph,
    opts: &SpectrumOptions,
    deadline: &Deadline,
) -> Result<Spectrum, SpectralError> {
    let normalized = opts.normalization != Normalization::Combinatorial;
    if opts.normalization == Normalization::Symmetric && g.is_directed() {
        return Err(SpectralError::Unsupported(
            "the symmetric normalization D^-1/2 L D^-1/2 is defined for undirected graphs; \
             digraphs have the random-walk Laplacian D^-1 L"
                .into(),
        ));
    }
    if normalized && opts.method == Method::Sparse {
        return Err(SpectralError::Unsupported(
            "normalized Laplacians are solved by the dense method".into(),
        ));
    }
    let method = match opts.method {
        Method::Auto if g.n() <= opts.dense_max_nodes => Method::Dense,
        Method::Auto if normalized => {
            return Err(SpectralError::Unsupported(format!(
                "normalized Laplacians are solved densely, for at most {} nodes",
                opts.dense_max_nodes
            )))
        }
        Method::Auto if g.is_directed() => {
            return Err(SpectralError::Unsupported(format!(
                "directed graphs above {} nodes have no sparse spectrum path",
                opts.dense_max_nodes
            )))
        }
        Method::Auto => Method::Sparse,
        m => m,
    };
    match method {
        Method::Dense if g.n() > opts.dense_max_nodes => Err(SpectralError::Unsupported(format!(
            "the dense method accepts at most {} nodes; use \"sparse\"",
            opts.dense_max_nodes
        ))),
        Method::Sparse if g.is_directed() => Err(SpectralError::Unsupported(
            "the sparse method computes lambda_2 of undirected graphs only".into(),
        )),
        Method::Sparse => sparse::spectrum(g, deadline),
        _ => dense::spectrum_of(g, opts.normalization, opts.eigenvectors, deadline),
    }
}

/// lambda_2 and the Fiedler vector of an undirected graph, by the method
/// `Auto` would choose. The building block of connectivity laws.
pub fn fiedler(g: &Graph, deadline: &Deadline) -> Result<Fiedler, SpectralError> {
    let s = spectrum(g, &SpectrumOptions::default(), deadline)?;
    s.fiedler.ok_or_else(|| {
        SpectralError::Unsupported("lambda_2 is defined for undirected graphs".into())
    })
}

/// Below this many nodes [`lambda2`] uses dense eigenvalues.
pub const LAMBDA2_DENSE_BELOW: usize = 64;

/// lambda_2 alone, as cheaply as the graph allows: 0 with no eigensolve
/// when union-find finds the graph disconnected, dense eigenvalues for small
/// graphs, shift-invert Lanczos above (and dense eigenvalues again, up to
/// 2000 nodes, should Lanczos not reach its residual). Control laws and
/// metrics call this every step.
pub fn lambda2(g: &Graph, deadline: &Deadline) -> Result<f64, SpectralError> {
    if g.is_directed() {
        return Err(SpectralError::Unsupported(
            "lambda_2 is defined for undirected graphs".into(),
        ));
    }
    if g.n() < 2 || components::components(g).1 > 1 {
        return Ok(0.0);
    }
    let dense = |g: &Graph| -> Result<f64, SpectralError> {
        let flops = crate::cost::dense_eigen_flops(g.n(), false, false);
        let (vals, _, _) = crate::cost::observed_dense(flops, || {
            dense::symmetric(&crate::graph::matrices::laplacian(g), false)
        })?;
        Ok(vals[1].max(0.0))
    };
    if g.n() < LAMBDA2_DENSE_BELOW {
        return dense(g);
    }
    match sparse::lanczos_fiedler(g, deadline) {
        Ok(f) => Ok(f.lambda2),
        Err(SpectralError::TimedOut) => Err(SpectralError::TimedOut),
        Err(e) if g.n() > 2000 => Err(e),
        // The fallback cannot poll, and on up to 2000 nodes it is seconds
        // of work on a loaded machine (a complete graph's lambda_2 has
        // multiplicity n - 1, which Lanczos may not resolve): it starts only
        // when it fits in the time left at the rate this machine has shown.
        Err(_) if !deadline.allows(crate::cost::dense_eigen_seconds(g.n(), false, false)) => {
            Err(SpectralError::TimedOut)
        }
        Err(_) => dense(g),
    }
}

/// Canonical lambda_2 = 0 vector of a disconnected graph (module docs).
pub(crate) fn disconnected_fiedler(labels: &[usize]) -> Fiedler {
    let n = labels.len() as f64;
    let c0 = labels.iter().filter(|&&c| c == 0).count() as f64;
    let mut v: Vec<f64> = labels
        .iter()
        .map(|&c| f64::from(u8::from(c == 0)) - c0 / n)
        .collect();
    normalize_with_sign(&mut v);
    Fiedler {
        lambda2: 0.0,
        vector: v,
        multiplicity: None,
        residual: 0.0,
        iterations: 0,
    }
}

/// Scales `v` to unit length and applies the sign convention (module docs).
pub(crate) fn normalize_with_sign(v: &mut [f64]) {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm > 0.0 {
        v.iter_mut().for_each(|x| *x /= norm);
    }
    let big = v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
    if let Some(first) = v.iter().find(|x| x.abs() > 1e-8 * big) {
        if *first < 0.0 {
            v.iter_mut().for_each(|x| *x = -*x);
        }
    }
}

/// Fields every method shares, computed combinatorially.
pub(crate) struct Combinatorial {
    pub labels: Vec<usize>,
    pub components: usize,
    pub balanced: Option<bool>,
    pub roots: Option<Option<Vec<usize>>>,
}

pub(crate) fn combinatorial(g: &Graph) -> Combinatorial {
    let (labels, count) = components::components(g);
    let directed = g.is_directed();
    Combinatorial {
        labels,
        components: count,
        balanced: directed.then(|| components::is_balanced(g)),
        roots: directed.then(|| components::out_branching_roots(g)),
    }
}

/// ||L v - lambda v|| without forming L.
pub(crate) fn residual(g: &Graph, v: &[f64], lambda: f64) -> f64 {
    let mut lv = vec![0.0; v.len()];
    crate::graph::matrices::laplacian_apply(g, v, &mut lv);
    lv.iter()
        .zip(v)
        .map(|(a, b)| (a - lambda * b).powi(2))
        .sum::<f64>()
        .sqrt()
}
