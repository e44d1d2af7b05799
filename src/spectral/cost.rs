//! What a spectral computation costs before it runs (see [`crate::cost`]),
//! by the method [`super::spectrum`] would choose.

use super::sparse;
use crate::cost::{dense_eigen, Cost};

/// Bytes per stored edge of the sparse Laplacian (row, column, value, both
/// triangles) and its symbolic structures.
const EDGE_BYTES: f64 = 40.0;

/// The shape of a spectral request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// Nodes.
    pub n: usize,
    /// Edges (an upper estimate).
    pub edges: f64,
    /// Whether edges are directed (the dense nonsymmetric solver).
    pub directed: bool,
    /// Whether the dense solver runs (else shift-invert Lanczos).
    pub dense: bool,
}

/// Memory and the longest step of the eigensolve.
pub fn spectrum(s: &Shape) -> Cost {
    let graph = Cost::memory(EDGE_BYTES * s.edges);
    if s.dense {
        // The Fiedler vector comes out of a full decomposition today
        // (values and vectors); a nonsymmetric one costs about twice that.
        let eig = dense_eigen(s.n, true);
        let eig = if s.directed { eig.and(eig) } else { eig };
        graph.and(eig)
    } else {
        let basis = Cost::memory(8.0 * s.n as f64 * (2 * sparse::BASIS_SIZE) as f64);
        graph
            .and(basis)
            .and(Cost::memory(4.0 * EDGE_BYTES * s.edges))
    }
}

/// The Fiedler vector of an undirected graph as connectivity laws ask for it.
pub fn fiedler(n: usize, edges: f64, dense_max_nodes: usize) -> Cost {
    spectrum(&Shape {
        n,
        edges,
        directed: false,
        dense: n <= dense_max_nodes,
    })
}

/// The numeric sparse Cholesky factorisation with `nonzeros` in its factor:
/// the factor's values and indices, and its flops, at most those of a dense
/// factor of the same size ((2 nnz)^1.5 / 3), on the dense rate (faer's
/// supernodal kernels are BLAS-3).
pub fn sparse_factor(nonzeros: usize) -> Cost {
    Cost::dense(16.0 * nonzeros as f64, sparse_factor_flops(nonzeros))
}

/// The flops of [`sparse_factor`]: at most a dense factor's of the same size.
pub fn sparse_factor_flops(nonzeros: usize) -> f64 {
    (2.0 * nonzeros as f64).powf(1.5) / 3.0
}

/// Bytes per edge of the symbolic analysis that reads a sparse factor's
/// fill (AMD's workspace is about 1.2 (2 nnz + n) integers, faer's
/// `order_scratch`; the structure it returns is bounded by the envelope
/// check of [`sparse::bounded_factor_nonzeros`]), plus the RCM order.
const SYMBOLIC_EDGE_BYTES: f64 = 160.0;

/// Bytes per edge of the graph the symbolic analysis reads, built from the
/// request while the estimate runs: the edge list taken from the request,
/// the validated graph's edges and weights, and the sort that finds
/// duplicates (measured: an edge-weights estimate of the conformance suite held
/// 14.0 MiB where the analysis alone was priced at 13).
const GRAPH_EDGE_BYTES: f64 = 64.0;

/// The symbolic analysis of a graph of `n` nodes and `m` edges, and the
/// graph it reads, priced before it runs: it is work of its own, admitted
/// by the solve budget.
pub fn symbolic(n: usize, m: usize) -> Cost {
    Cost::memory((SYMBOLIC_EDGE_BYTES + GRAPH_EDGE_BYTES) * m as f64 + 128.0 * n as f64)
}

/// The sparse factor shift-invert Lanczos would compute for `g`, priced
/// from its fill when that is bounded within `limit` nonzeros
/// ([`sparse::bounded_factor_nonzeros`]): the cost, the nonzeros counted,
/// and whether they are exact ("holds") or an upper bound ("may hold up
/// to"). `None` when the factorisation fails symbolically.
pub fn lanczos_factor(g: &crate::graph::Graph, limit: f64) -> Option<(Cost, f64, &'static str)> {
    let (z, what) = match sparse::bounded_factor_nonzeros(g, limit)? {
        sparse::Fill::Exact(z) => (z as f64, "holds"),
        sparse::Fill::Unbounded { envelope } => (envelope, "may hold up to"),
    };
    Some((sparse_factor(z as usize), z, what))
}
