//! `POST /v1/optimize/edge-weights` and `POST /v1/optimize/add-edges`.

use serde::{Deserialize, Serialize};

use super::common::positive;
use super::graph_input::{edges_of, EdgeWire};
use super::ServiceError;
use crate::config::Config;
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::optimize::{edge_weights as ew, Settings};
use crate::validate::Invalids;

/// The `EdgeWeightsRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EdgeWeightsRequest {
    /// Node count.
    pub n: usize,
    /// Candidate edges; they must connect the graph.
    pub edges: Vec<EdgeWire>,
    /// Total weight (or cost, with `costs`).
    #[serde(default = "one")]
    pub budget: f64,
    /// Per-edge costs.
    pub costs: Option<Vec<f64>>,
    /// Upper bound on each weight.
    pub max_weight: Option<f64>,
    /// Which method.
    #[serde(default)]
    pub method: EdgeWeightMethod,
    /// Solver settings (interior point).
    #[serde(default)]
    pub settings: Settings,
}

pub use crate::optimize::weights_method::Method as EdgeWeightMethod;

fn one() -> f64 {
    1.0
}

/// The `EdgeWeightsResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct EdgeWeightsResponse {
    /// How the solve ended.
    pub status: &'static str,
    /// The weights, one per candidate edge.
    pub weights: Option<Vec<f64>>,
    /// The method's lambda_2 value.
    pub lambda2: Option<f64>,
    /// lambda_2 of L(w) from the spectral module.
    pub lambda2_check: Option<f64>,
    /// Gap of the certificate.
    pub duality_gap: Option<f64>,
    /// Iterations.
    pub iterations: u32,
    /// Solve time (ms).
    pub solve_time_ms: f64,
    /// Bandwidth of the PSD block (interior point).
    pub bandwidth: Option<usize>,
    /// Certified bracket of the optimum: lambda_2 of the returned weights,
    /// and a bound no weighting exceeds (for interior point, the SDP value).
    pub lower_bound: Option<f64>,
    /// No weighting within the budget exceeds this.
    pub upper_bound: Option<f64>,
    /// The method that ran.
    pub method: &'static str,
}

/// The edge-weights endpoint without HTTP.
pub fn edge_weights_response(
    config: &Config,
    req: EdgeWeightsRequest,
    deadline: &Deadline,
) -> Result<EdgeWeightsResponse, ServiceError> {
    let mut errs = Invalids::default();
    let method = req.method.resolve(req.n, config.sdp_max_nodes);
    if method == EdgeWeightMethod::InteriorPoint && req.n > config.sdp_max_nodes {
        errs.push(
            "/method",
            format!(
                "the interior-point SDP accepts at most {} nodes; use \"dual_embedding\"",
                config.sdp_max_nodes
            ),
        );
    }
    positive(&mut errs, "/budget", req.budget);
    if let Some(w) = req.max_weight {
        positive(&mut errs, "/max_weight", w);
    }
    if let Some(c) = &req.costs {
        if c.len() != req.edges.len() {
            errs.push(
                "/costs",
                format!(
                    "has {} entries but there are {} edges",
                    c.len(),
                    req.edges.len()
                ),
            );
        }
        for (k, &x) in c.iter().enumerate() {
            positive(&mut errs, &format!("/costs/{k}"), x);
        }
    }
    req.settings.validate("/settings", &mut errs);
    let settings = req.settings;
    errs.into_result()?;
    let g = Graph::new(
        req.n,
        edges_of(Some(req.edges)).unwrap_or_default(),
        None,
        false,
        &config.graph,
    )?;
    if g.n() < 2 || crate::graph::components::components(&g).1 > 1 {
        return Err(ServiceError::invalid("/edges", "the candidate edges must connect all n >= 2 nodes, or lambda_2 is 0 for every weighting"));
    }
    let p = ew::Problem {
        graph: g,
        budget: req.budget,
        costs: req.costs,
        max_weight: req.max_weight,
    };
    // A tenth of the time is kept for certifying and encoding the answer of
    // a solve that runs out of time (millions of weights for a large graph).
    let out = crate::optimize::weights_method::solve(method, &p, &settings, &deadline.early(0.9))
        .map_err(|e| spectral_error(config, e))?;
    Ok(EdgeWeightsResponse {
        status: out.status.name(),
        weights: out.weights,
        lambda2: out.lambda2,
        lambda2_check: out.lower_bound,
        duality_gap: out.duality_gap,
        iterations: out.iterations,
        solve_time_ms: out.solve_time_ms,
        bandwidth: out.bandwidth,
        lower_bound: out.lower_bound,
        upper_bound: out.upper_bound,
        method: out.method.name(),
    })
}

/// Spectral failures inside an optimisation: out of time is a 504; the
/// rest cannot come from valid input and are reported as internal.
fn spectral_error(config: &Config, e: crate::spectral::SpectralError) -> ServiceError {
    match e {
        crate::spectral::SpectralError::TimedOut => ServiceError::Timeout(config.request_timeout),
        other => ServiceError::Internal(other.to_string()),
    }
}

/// The `AddEdgesRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddEdgesRequest {
    /// Node count.
    pub n: usize,
    /// The graph's edges.
    pub edges: Vec<EdgeWire>,
    /// Their weights (default 1).
    pub weights: Option<Vec<f64>>,
    /// Distinct non-edges to choose from.
    pub candidate_edges: Vec<EdgeWire>,
    /// How many to add.
    pub k: usize,
    /// Solver settings.
    #[serde(default)]
    pub settings: Settings,
}

/// A choice of edges on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct ChoiceWire {
    /// The added edges.
    pub edges: Vec<[usize; 2]>,
    /// lambda_2 with them.
    pub lambda2: f64,
}

/// The `AddEdgesResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct AddEdgesResponse {
    /// How the SDP ended.
    pub status: &'static str,
    /// The better choice's edges.
    pub edges: Vec<[usize; 2]>,
    /// `sdp_rounding` or `greedy`.
    pub chosen_by: &'static str,
    /// lambda_2 before adding.
    pub lambda2_before: f64,
    /// lambda_2 after adding the chosen edges.
    pub lambda2_after: f64,
    /// The relaxation's value: no choice of k exceeds it.
    pub upper_bound: Option<f64>,
    /// upper_bound - lambda2_after.
    pub gap: Option<f64>,
    /// The greedy's choice.
    pub greedy: ChoiceWire,
    /// The rounding's choice.
    pub sdp_rounding: Option<ChoiceWire>,
    /// The relaxation's edge values.
    pub relaxation: Option<Vec<f64>>,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Solve time (ms).
    pub solve_time_ms: f64,
}

/// The add-edges endpoint without HTTP.
pub fn add_edges_response(
    config: &Config,
    req: AddEdgesRequest,
    deadline: &Deadline,
) -> Result<AddEdgesResponse, ServiceError> {
    let mut errs = Invalids::default();
    if req.n > config.sdp_max_nodes {
        errs.push(
            "/n",
            format!(
                "the SDP relaxation accepts at most {} nodes",
                config.sdp_max_nodes
            ),
        );
    }
    req.settings.validate("/settings", &mut errs);
    let settings = req.settings;
    errs.into_result()?;
    let mut errs = Invalids::default();
    let base = Graph::new(
        req.n,
        edges_of(Some(req.edges)).unwrap_or_default(),
        req.weights,
        false,
        &config.graph,
    )?;
    let present: std::collections::HashSet<[usize; 2]> = base
        .edges()
        .iter()
        .map(|&[i, j]| [i.min(j), i.max(j)])
        .collect();
    let mut seen = std::collections::HashSet::new();
    let candidates = edges_of(Some(req.candidate_edges)).unwrap_or_default();
    for (k, &[i, j]) in candidates.iter().enumerate() {
        let key = [i.min(j), i.max(j)];
        if i >= req.n || j >= req.n || i == j {
            errs.push(
                format!("/candidate_edges/{k}"),
                format!("[{i}, {j}] is not a pair of distinct nodes in 0..{}", req.n),
            );
        } else if present.contains(&key) {
            errs.push(
                format!("/candidate_edges/{k}"),
                format!("[{i}, {j}] is already an edge"),
            );
        } else if !seen.insert(key) {
            errs.push(
                format!("/candidate_edges/{k}"),
                format!("duplicate candidate [{i}, {j}]"),
            );
        }
    }
    if req.k == 0 || req.k > candidates.len() {
        errs.push(
            "/k",
            format!("must be between 1 and the {} candidates", candidates.len()),
        );
    }
    if base.n() < 2 {
        errs.push("/n", "needs at least 2 nodes");
    }
    errs.into_result()?;
    let p = crate::optimize::add_edges::Problem {
        base,
        candidates,
        k: req.k,
    };
    let out = crate::optimize::add_edges::solve(&p, &settings, deadline)
        .map_err(|e| spectral_error(config, e))?;
    let wire = |c: &crate::optimize::add_edges::Choice| ChoiceWire {
        edges: c.edges.clone(),
        lambda2: c.lambda2,
    };
    Ok(AddEdgesResponse {
        status: out.info.status.name(),
        edges: out.chosen.edges.clone(),
        chosen_by: out.chosen_by,
        lambda2_before: out.lambda2_before,
        lambda2_after: out.chosen.lambda2,
        gap: out.upper_bound.map(|u| (u - out.chosen.lambda2).max(0.0)),
        upper_bound: out.upper_bound,
        greedy: wire(&out.greedy),
        sdp_rounding: out.rounded.as_ref().map(wire),
        relaxation: out.relaxation,
        iterations: out.info.iterations,
        solve_time_ms: out.info.solve_time.as_secs_f64() * 1e3,
    })
}

/// `POST /v1/optimize/edge-weights`.
pub struct EdgeWeights;

impl super::UseCase for EdgeWeights {
    const PATH: &'static str = "/v1/optimize/edge-weights";
    type Request = EdgeWeightsRequest;
    type Response = EdgeWeightsResponse;

    /// The interior point's PSD block at the candidate graph's bandwidth;
    /// the first-order methods hold a few vectors per edge, the graphs they
    /// certify, and the sparse Laplacian (about 250 bytes per edge measured
    /// on K2000, allocator included).
    /// The large-scale methods evaluate lambda_2 by shift-invert Lanczos
    /// from [`crate::spectral::LAMBDA2_DENSE_BELOW`] nodes on: its factor's
    /// fill is read off a symbolic analysis, admitted at its price.
    fn estimate_price(_: &Config, req: &EdgeWeightsRequest) -> Option<Cost> {
        (req.n >= crate::spectral::LAMBDA2_DENSE_BELOW)
            .then(|| crate::spectral::cost::symbolic(req.n, req.edges.len()))
    }

    fn cost(config: &Config, req: &EdgeWeightsRequest) -> Result<Cost, ServiceError> {
        let m = req.edges.len() as f64;
        // The weighted graphs and the iterates per edge; each lambda_2's
        // Lanczos basis per node (measured: 2.2 MiB at 400 nodes and 1200
        // edges, where the nodes dominate).
        let linear = Cost::memory(LINEAR_EDGE_BYTES * m + LINEAR_NODE_BYTES * req.n as f64);
        let edges = req.edges.iter().map(|e| e.0).collect();
        let Ok(g) = Graph::new(req.n, edges, None, false, &config.graph) else {
            return Ok(linear);
        };
        let method = req.method.resolve(req.n, config.sdp_max_nodes);
        if method != EdgeWeightMethod::InteriorPoint || req.n > config.sdp_max_nodes || req.n < 2 {
            if req.n < crate::spectral::LAMBDA2_DENSE_BELOW {
                return Ok(linear);
            }
            let limit = config.max_request_memory as f64 / 16.0;
            let Some((factor, z, what)) = crate::spectral::cost::lanczos_factor(&g, limit) else {
                return Ok(linear);
            };
            return super::admit(
                config,
                factor.and(linear),
                "/edges",
                format!(
                    "lambda_2 of each iterate is a sparse Cholesky factorisation, and the factor of this {}-node graph {what} {} nonzeros",
                    req.n,
                    crate::cost::human_count(z)
                ),
                super::graph_input::SPARSE_ADVICE,
            );
        }
        let pos = crate::graph::ordering::reverse_cuthill_mckee(&g);
        let b = crate::graph::ordering::bandwidth(&g, &pos);
        let cost = crate::optimize::laplacian_sdp::cost(req.n - 1, b, g.m() + 1).and(linear);
        super::admit(
            config,
            cost,
            "/method",
            format!(
                "the interior-point SDP over {} nodes at bandwidth {b}",
                req.n
            ),
            "use \"dual_embedding\", which holds a few vectors per edge",
        )
    }

    fn run(
        config: &Config,
        req: EdgeWeightsRequest,
        deadline: &Deadline,
    ) -> Result<EdgeWeightsResponse, ServiceError> {
        edge_weights_response(config, req, deadline)
    }
}

/// `POST /v1/optimize/add-edges`.
pub struct AddEdges;

/// Bytes per edge of the large-scale edge-weight methods beyond the factor.
const LINEAR_EDGE_BYTES: f64 = 230.0;

/// Bytes per node of the same (the Lanczos bases of every lambda_2).
const LINEAR_NODE_BYTES: f64 = 6000.0;

impl super::UseCase for AddEdges {
    const PATH: &'static str = "/v1/optimize/add-edges";
    type Request = AddEdgesRequest;
    type Response = AddEdgesResponse;

    /// The relaxation's PSD block of order n - 1 at the bandwidth of the
    /// base graph with every candidate (the coupling the block sees), its
    /// candidates as variables, and the greedy's graphs; invalid input costs
    /// its copies (validation names it).
    fn cost(config: &Config, req: &AddEdgesRequest) -> Result<Cost, ServiceError> {
        let c = req.candidate_edges.len();
        let m = req.edges.len() + c;
        let linear = Cost::memory(250.0 * m as f64 + 64.0 * req.n as f64);
        if req.n < 2 || req.n > config.sdp_max_nodes {
            return Ok(linear);
        }
        let union = req.edges.iter().chain(&req.candidate_edges).map(|e| e.0);
        let Ok(g) = Graph::new(req.n, union.collect(), None, false, &config.graph) else {
            return Ok(linear);
        };
        let pos = crate::graph::ordering::reverse_cuthill_mckee(&g);
        let b = crate::graph::ordering::bandwidth(&g, &pos);
        let cost = crate::optimize::laplacian_sdp::cost(req.n - 1, b, c + 1).and(linear);
        super::admit(
            config,
            cost,
            "/candidate_edges",
            format!(
                "the SDP relaxation over {} nodes with {} candidates at bandwidth {b}",
                req.n,
                crate::cost::human_count(c as f64)
            ),
            "offer fewer candidate edges (those between the parts a Fiedler vector separates)",
        )
    }

    fn run(
        config: &Config,
        req: AddEdgesRequest,
        deadline: &Deadline,
    ) -> Result<AddEdgesResponse, ServiceError> {
        add_edges_response(config, req, deadline)
    }
}
