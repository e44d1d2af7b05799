//! `POST /v1/graph/laplacian` and `POST /v1/graph/spectrum`.

use serde::{Deserialize, Serialize};

use super::graph_input::GraphSize;
use super::graph_input::{edges_of, EdgeWire, GraphFields, ProximityInput};
use super::ServiceError;
use crate::config::Config;
use crate::cost::{human_count, Cost};
use crate::deadline::Deadline;
use crate::graph::matrices::Normalization;
use crate::graph::{matrices, Graph};
use crate::spectral::{self, gradient, Method, SpectralError, SpectrumOptions};

/// The `LaplacianRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaplacianRequest {
    /// Node count.
    pub n: Option<usize>,
    /// Edges.
    pub edges: Option<Vec<EdgeWire>>,
    /// Edge weights (default 1).
    pub weights: Option<Vec<f64>>,
    /// Whether the edges are directed.
    #[serde(default)]
    pub directed: bool,
    /// A proximity graph over positions instead of `n` and `edges`.
    pub proximity: Option<ProximityInput>,
    /// Which Laplacian `laplacian` holds.
    #[serde(default)]
    pub normalization: NormalizationWire,
}

/// The `LaplacianResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct LaplacianResponse {
    /// Node count.
    pub n: usize,
    /// Whether the graph is directed.
    pub directed: bool,
    /// Edges.
    pub edges: Vec<[usize; 2]>,
    /// Edge weights.
    pub weights: Vec<f64>,
    /// Oriented incidence matrix (m x n: +1 tail, -1 head).
    pub incidence: Vec<Vec<f64>>,
    /// Adjacency matrix.
    pub adjacency: Vec<Vec<f64>>,
    /// Weighted (out-)degrees.
    pub degree: Vec<f64>,
    /// Which Laplacian `laplacian` is.
    pub normalization: &'static str,
    /// The Laplacian.
    pub laplacian: Vec<Vec<f64>>,
}

/// Which Laplacian a request asks for.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NormalizationWire {
    /// `L = D - A`.
    #[default]
    Combinatorial,
    /// `D^{-1/2} L D^{-1/2}` (undirected).
    Symmetric,
    /// `D^{-1} L` (out-degrees for digraphs).
    RandomWalk,
}

impl NormalizationWire {
    fn domain(self) -> Normalization {
        match self {
            Self::Combinatorial => Normalization::Combinatorial,
            Self::Symmetric => Normalization::Symmetric,
            Self::RandomWalk => Normalization::RandomWalk,
        }
    }

    /// The symmetric normalization needs an undirected graph.
    fn check(self, g: &Graph) -> Result<(), ServiceError> {
        if self == Self::Symmetric && g.is_directed() {
            return Err(ServiceError::invalid(
                "/normalization",
                "the symmetric normalization D^-1/2 L D^-1/2 is defined for undirected graphs; ask random_walk (D^-1 L) for a digraph",
            ));
        }
        Ok(())
    }
}

/// The eigensolver a request asks for.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MethodWire {
    /// Full dense spectrum.
    Dense,
    /// Shift-invert Lanczos: lambda_2 and the Fiedler vector.
    Sparse,
    /// Dense up to the dense limit, sparse above.
    #[default]
    Auto,
}

/// The `SpectrumRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectrumRequest {
    /// Node count.
    pub n: Option<usize>,
    /// Edges.
    pub edges: Option<Vec<EdgeWire>>,
    /// Edge weights (default 1).
    pub weights: Option<Vec<f64>>,
    /// Whether the edges are directed.
    #[serde(default)]
    pub directed: bool,
    /// A proximity graph over positions instead of `n` and `edges`.
    pub proximity: Option<ProximityInput>,
    /// Return eigenvectors (dense only).
    #[serde(default)]
    pub eigenvectors: bool,
    /// Which eigensolver.
    #[serde(default)]
    pub method: MethodWire,
    /// Return lambda_2 gradients.
    #[serde(default)]
    pub gradient: bool,
    /// Which Laplacian's spectrum.
    #[serde(default)]
    pub normalization: NormalizationWire,
}

/// lambda_2's gradients.
#[derive(Debug, Clone, Serialize)]
pub struct Lambda2Gradient {
    /// d lambda_2 / d w per edge (a supergradient when lambda_2 is not simple).
    pub weights: Vec<f64>,
    /// d lambda_2 / d x (n x d), for proximity graphs only.
    pub positions: Option<Vec<Vec<f64>>>,
    /// True when lambda_2 is simple, so these are true gradients.
    pub simple: bool,
}

/// The `SpectrumResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumResponse {
    /// `solved`, or `numerical_error`.
    pub status: &'static str,
    /// Why the eigensolver failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub status_detail: Option<String>,
    /// Node count.
    pub n: usize,
    /// Whether the graph is directed.
    pub directed: bool,
    /// The eigensolver that ran.
    pub method: &'static str,
    /// Which Laplacian the spectrum is of.
    pub normalization: &'static str,
    /// False when only the smallest eigenvalues were computed.
    pub complete: bool,
    /// Real parts, ascending.
    pub eigenvalues: Vec<f64>,
    /// Imaginary parts in the same order.
    pub eigenvalues_imag: Vec<f64>,
    /// Eigenvectors' real parts (columns).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eigenvectors: Option<Vec<Vec<f64>>>,
    /// Eigenvectors' imaginary parts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eigenvectors_imag: Option<Vec<Vec<f64>>>,
    /// Eigenvalues of modulus at most this are zero.
    pub zero_tolerance: f64,
    /// How many eigenvalues are zero.
    pub zero_multiplicity: Option<usize>,
    /// Connected (weak) components.
    pub components: usize,
    /// Component index of each node.
    pub component_labels: Vec<usize>,
    /// One component.
    pub connected: bool,
    /// lambda_2 (undirected).
    pub algebraic_connectivity: Option<f64>,
    /// The unit Fiedler vector.
    pub fiedler_vector: Option<Vec<f64>>,
    /// Eigenvalues within the zero tolerance of lambda_2.
    pub lambda2_multiplicity: Option<usize>,
    /// ||L v - lambda_2 v||.
    pub fiedler_residual: Option<f64>,
    /// Lanczos iterations (sparse).
    pub iterations: usize,
    /// Smallest nonzero real part: consensus's exponential rate.
    pub convergence_rate: Option<f64>,
    /// Digraphs: 1^T L = 0.
    pub balanced: Option<bool>,
    /// Digraphs: a rooted out-branching exists.
    pub rooted_out_branching: Option<bool>,
    /// Digraphs: its root set.
    pub roots: Option<Vec<usize>>,
    /// The edges and weights built from `proximity`, so gradients can be read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edges: Option<Vec<[usize; 2]>>,
    /// The weights built from `proximity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<f64>>,
    /// lambda_2's gradients (with `gradient`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gradient: Option<Lambda2Gradient>,
}

/// The laplacian endpoint without HTTP (also the CLI's `laplacian`).
pub fn laplacian_response(
    config: &Config,
    req: LaplacianRequest,
) -> Result<LaplacianResponse, ServiceError> {
    let fields = GraphFields {
        n: req.n,
        edges: edges_of(req.edges),
        weights: req.weights,
        directed: req.directed,
        proximity: req.proximity,
    };
    let g = fields.build(config)?;
    req.normalization.check(&g)?;
    if g.n() > config.matrix_max_nodes {
        return Err(ServiceError::invalid(
            "/n",
            format!(
                "dense matrices are returned for at most {} nodes; use /v1/graph/spectrum for larger graphs",
                config.matrix_max_nodes
            ),
        ));
    }
    Ok(LaplacianResponse {
        n: g.n(),
        directed: g.is_directed(),
        incidence: matrices::to_rows(&matrices::incidence(&g)),
        adjacency: matrices::to_rows(&matrices::adjacency(&g)),
        degree: matrices::degrees(&g),
        normalization: normalization_name(req.normalization.domain()),
        laplacian: matrices::to_rows(&matrices::laplacian_of(&g, req.normalization.domain())),
        edges: g.edges().to_vec(),
        weights: g.weights().to_vec(),
    })
}

/// The spectrum endpoint without HTTP (also the CLI's `spectrum`).
pub fn spectrum_response(
    config: &Config,
    req: SpectrumRequest,
    deadline: &Deadline,
) -> Result<SpectrumResponse, ServiceError> {
    let proximity = req.proximity.clone();
    let fields = GraphFields {
        n: req.n,
        edges: edges_of(req.edges),
        weights: req.weights,
        directed: req.directed,
        proximity: req.proximity,
    };
    let g = fields.build(config)?;
    if req.gradient && g.is_directed() {
        return Err(ServiceError::invalid(
            "/gradient",
            "lambda_2 gradients are defined for undirected graphs",
        ));
    }
    req.normalization.check(&g)?;
    let normalized = req.normalization != NormalizationWire::Combinatorial;
    if normalized && req.gradient {
        return Err(ServiceError::invalid(
            "/gradient",
            "lambda_2 gradients are given for the combinatorial Laplacian",
        ));
    }
    if normalized && req.method == MethodWire::Sparse {
        return Err(ServiceError::invalid(
            "/method",
            "normalized Laplacians are solved by the dense method",
        ));
    }
    if normalized && g.n() > config.dense_max_nodes {
        return Err(ServiceError::invalid(
            "/normalization",
            format!(
                "normalized Laplacians are solved densely, for at most {} nodes",
                config.dense_max_nodes
            ),
        ));
    }
    let opts = SpectrumOptions {
        eigenvectors: req.eigenvectors,
        method: match req.method {
            MethodWire::Dense => Method::Dense,
            MethodWire::Sparse => Method::Sparse,
            MethodWire::Auto => Method::Auto,
        },
        dense_max_nodes: config.dense_max_nodes,
        normalization: req.normalization.domain(),
    };
    if req.eigenvectors && opts.method == Method::Sparse {
        return Err(ServiceError::invalid(
            "/eigenvectors",
            "the sparse method computes only the Fiedler vector",
        ));
    }
    let s = match spectral::spectrum(&g, &opts, deadline) {
        Ok(s) => s,
        Err(SpectralError::TimedOut) => return Err(ServiceError::Timeout(config.request_timeout)),
        Err(SpectralError::Unsupported(msg)) => return Err(ServiceError::invalid("/method", msg)),
        Err(SpectralError::NoConvergence(msg)) => return Ok(unsolved(&g, &opts, msg)),
    };
    let all_finite = s
        .eigenvalues
        .iter()
        .chain(&s.eigenvalues_imag)
        .all(|x| x.is_finite())
        && s.fiedler
            .as_ref()
            .is_none_or(|f| f.vector.iter().all(|x| x.is_finite()));
    if !all_finite {
        return Ok(unsolved(
            &g,
            &opts,
            "the eigensolver produced non-finite values".into(),
        ));
    }
    let gradient = req.gradient.then(|| {
        let f = s.fiedler.as_ref();
        let v = f
            .map(|f| f.vector.clone())
            .unwrap_or_else(|| vec![0.0; g.n()]);
        Lambda2Gradient {
            weights: gradient::lambda2_weight_gradient(&g, &v),
            positions: proximity.as_ref().map(|p| {
                gradient::lambda2_position_gradient(&g, &p.positions, p.radius, p.weight.into(), &v)
            }),
            simple: f.is_some_and(|f| f.multiplicity.is_none_or(|m| m == 1) && s.connected),
        }
    });
    let (evec, evec_im) = match s.eigenvectors {
        Some(e) => (Some(e.re), e.im),
        None => (None, None),
    };
    let from_proximity = proximity.is_some();
    Ok(SpectrumResponse {
        status: "solved",
        status_detail: None,
        n: g.n(),
        directed: g.is_directed(),
        method: method_name(s.method),
        normalization: normalization_name(opts.normalization),
        complete: s.complete,
        eigenvalues: s.eigenvalues,
        eigenvalues_imag: s.eigenvalues_imag,
        eigenvectors: evec,
        eigenvectors_imag: evec_im,
        zero_tolerance: s.zero_tolerance,
        zero_multiplicity: Some(s.zero_multiplicity),
        components: s.components,
        component_labels: s.component_labels,
        connected: s.connected,
        algebraic_connectivity: s.fiedler.as_ref().map(|f| f.lambda2),
        lambda2_multiplicity: s.fiedler.as_ref().and_then(|f| f.multiplicity),
        fiedler_residual: s.fiedler.as_ref().map(|f| f.residual),
        iterations: s.fiedler.as_ref().map_or(0, |f| f.iterations),
        fiedler_vector: s.fiedler.map(|f| f.vector),
        convergence_rate: s.convergence_rate,
        balanced: s.balanced,
        rooted_out_branching: s.roots.as_ref().map(Option::is_some),
        roots: s.roots.flatten(),
        edges: from_proximity.then(|| g.edges().to_vec()),
        weights: from_proximity.then(|| g.weights().to_vec()),
        gradient,
    })
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Dense => "dense",
        Method::Sparse => "sparse",
        Method::Auto => "auto",
    }
}

fn normalization_name(n: Normalization) -> &'static str {
    match n {
        Normalization::Combinatorial => "combinatorial",
        Normalization::Symmetric => "symmetric",
        Normalization::RandomWalk => "random_walk",
    }
}

/// A structured failure: the combinatorial facts stand, the spectral ones are null.
fn unsolved(g: &Graph, opts: &SpectrumOptions, detail: String) -> SpectrumResponse {
    let (labels, count) = crate::graph::components::components(g);
    let directed = g.is_directed();
    let roots = directed.then(|| crate::graph::components::out_branching_roots(g));
    SpectrumResponse {
        status: "numerical_error",
        status_detail: Some(detail),
        n: g.n(),
        directed,
        method: method_name(opts.method),
        normalization: normalization_name(opts.normalization),
        complete: false,
        eigenvalues: Vec::new(),
        eigenvalues_imag: Vec::new(),
        eigenvectors: None,
        eigenvectors_imag: None,
        zero_tolerance: spectral::zero_tolerance(g),
        zero_multiplicity: None,
        components: count,
        component_labels: labels,
        connected: count == 1,
        algebraic_connectivity: None,
        fiedler_vector: None,
        lambda2_multiplicity: None,
        fiedler_residual: None,
        iterations: 0,
        convergence_rate: None,
        balanced: directed.then(|| crate::graph::components::is_balanced(g)),
        rooted_out_branching: roots.as_ref().map(Option::is_some),
        roots: roots.flatten(),
        edges: None,
        weights: None,
        gradient: None,
    }
}

/// `POST /v1/graph/laplacian`.
pub struct Laplacian;

impl super::UseCase for Laplacian {
    const PATH: &'static str = "/v1/graph/laplacian";
    type Request = LaplacianRequest;
    type Response = LaplacianResponse;

    fn cost(config: &Config, req: &LaplacianRequest) -> Result<Cost, ServiceError> {
        let g = GraphSize::of(
            req.n,
            req.edges.as_ref().map(Vec::len),
            req.directed,
            req.proximity.as_ref(),
        );
        // The incidence matrix is n x m, adjacency and Laplacian n x n.
        let (n, m) = (g.n as f64, g.edges);
        let numbers = n * m + 2.0 * n * n;
        let pointer = if req.proximity.is_some() {
            "/proximity"
        } else {
            "/edges"
        };
        super::admit(
            config,
            crate::cost::json_numbers(numbers).and(Cost::memory(8.0 * numbers)),
            pointer,
            format!(
                "{} nodes and {} edges mean dense matrices of {} numbers",
                g.n,
                human_count(m),
                human_count(numbers)
            ),
            "give fewer edges, or ask /v1/graph/spectrum, which needs no dense matrices",
        )
    }

    fn run(
        config: &Config,
        req: LaplacianRequest,
        _deadline: &Deadline,
    ) -> Result<LaplacianResponse, ServiceError> {
        laplacian_response(config, req)
    }
}

/// `POST /v1/graph/spectrum`.
pub struct Spectrum;

/// The graph's size and whether the dense path answers.
fn spectrum_path(config: &Config, req: &SpectrumRequest) -> (GraphSize, bool) {
    let g = GraphSize::of(
        req.n,
        req.edges.as_ref().map(Vec::len),
        req.directed,
        req.proximity.as_ref(),
    );
    let dense = match req.method {
        MethodWire::Dense => true,
        MethodWire::Sparse => false,
        MethodWire::Auto => {
            g.n <= config.dense_max_nodes
                || g.directed
                || req.normalization != NormalizationWire::Combinatorial
        }
    };
    (g, dense)
}

impl super::UseCase for Spectrum {
    const PATH: &'static str = "/v1/graph/spectrum";
    type Request = SpectrumRequest;
    type Response = SpectrumResponse;
    /// The sparse path of an explicit graph reads its fill off a symbolic
    /// factorisation (bounded: [`spectral::sparse::bounded_factor_nonzeros`]):
    /// AMD's quotient graph and the symbolic structure, a few hundred bytes
    /// per edge, and the RCM order beside it.
    fn estimate_price(config: &Config, req: &SpectrumRequest) -> Option<Cost> {
        let (g, dense) = spectrum_path(config, req);
        let m = req.edges.as_ref()?.len() as f64;
        (req.proximity.is_none() && !dense && !g.directed)
            .then(|| spectral::cost::symbolic(g.n, m as usize))
    }

    fn cost(config: &Config, req: &SpectrumRequest) -> Result<Cost, ServiceError> {
        let (g, dense) = spectrum_path(config, req);
        let n = g.n as f64;
        let out = if req.eigenvectors { n * n } else { 2.0 * n };
        let cost = spectral::cost::spectrum(&spectral::cost::Shape {
            n: g.n,
            edges: g.edges,
            directed: g.directed,
            dense,
        })
        .and(crate::cost::json_numbers(out));
        // An explicit graph's fill is read off faer's symbolic analysis
        // (proximity graphs have geometric separators and little fill).
        let fill = match (&req.edges, dense, g.directed) {
            (Some(e), false, false) if req.proximity.is_none() => {
                let edges = e.iter().map(|e| e.0).collect();
                let limit = config.max_request_memory as f64 / 16.0;
                Graph::new(g.n, edges, None, false, &config.graph)
                    .ok()
                    .and_then(|gr| spectral::cost::lanczos_factor(&gr, limit))
            }
            _ => None,
        };
        // The factor is held while Lanczos runs: it is reserved with the rest.
        let cost = match fill {
            Some((factor, z, what)) => super::admit(
                config,
                cost.and(factor),
                "/edges",
                format!(
                    "the sparse Cholesky factor of this {}-node graph {what} {} nonzeros",
                    g.n,
                    human_count(z)
                ),
                super::graph_input::SPARSE_ADVICE,
            )?,
            None => cost,
        };
        super::admit(
            config,
            cost,
            if req.proximity.is_some() {
                "/proximity"
            } else {
                "/n"
            },
            format!(
                "the {} eigensolve of {} nodes and {} edges",
                if dense { "dense" } else { "sparse" },
                g.n,
                human_count(g.edges)
            ),
            "give a smaller graph, or leave `eigenvectors` off",
        )
    }

    fn run(
        config: &Config,
        req: SpectrumRequest,
        deadline: &Deadline,
    ) -> Result<SpectrumResponse, ServiceError> {
        spectrum_response(config, req, deadline)
    }
}
