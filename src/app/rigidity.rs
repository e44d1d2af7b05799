//! `POST /v1/graph/rigidity`: generic and infinitesimal rigidity, and which edges to add.

use serde::{Deserialize, Serialize};

use super::graph_input::{check_positions, edges_of, EdgeWire, MAX_COORD};
use super::ServiceError;
use crate::config::Config;
use crate::cost::{human_count, Cost};
use crate::deadline::Deadline;
use crate::rigidity::{self, augment};
use crate::validate::{check_finite, Invalids};

/// The `RigidityRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidityRequest {
    /// Node count.
    pub n: usize,
    /// Edges.
    #[serde(default)]
    pub edges: Vec<EdgeWire>,
    /// Dimension, 1 to 12.
    #[serde(default = "two")]
    pub dim: usize,
    /// Positions (n x dim) for infinitesimal rigidity.
    pub positions: Option<Vec<Vec<f64>>>,
    /// Pairs the augmentation may add.
    pub candidate_edges: Option<Vec<EdgeWire>>,
    /// Only pairs at most this far apart (needs positions).
    pub max_length: Option<f64>,
}

fn two() -> usize {
    2
}

/// The augmentation on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct AugmentationWire {
    /// True when the graph plus `suggested_edges` is rigid.
    pub complete: bool,
    /// Generic rank after adding.
    pub rank_after: usize,
    /// How far the rank stays short of `max_rank` after adding.
    pub deficit: usize,
    /// Candidate pairs ranked.
    pub candidates_considered: usize,
    /// Why no augmentation was searched; None when it was.
    pub skipped: Option<String>,
}

/// The `RigidityResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct RigidityResponse {
    /// Node count.
    pub n: usize,
    /// Dimension.
    pub dim: usize,
    /// Generic rank of the rigidity matrix.
    pub rank: usize,
    /// The rank of a rigid framework.
    pub max_rank: usize,
    /// Generically rigid.
    pub rigid: bool,
    /// Infinitesimally rigid at `positions`.
    pub infinitesimally_rigid: Option<bool>,
    /// Numeric rank at `positions`.
    pub positions_rank: Option<usize>,
    /// Rigid with exactly max_rank edges.
    pub minimally_rigid: bool,
    /// No redundant edge.
    pub independent: bool,
    /// Edges dependent on those before them.
    pub redundant_edges: Vec<[usize; 2]>,
    /// Maximal rigid vertex sets; every vertex lies in one (null from 3-D
    /// on above the work limit of [`rigidity::implied`]).
    pub rigid_components: Option<Vec<Vec<usize>>>,
    /// Rigidity eigenvalue at `positions`.
    pub rigidity_eigenvalue: Option<f64>,
    /// Fewest edges that make the graph rigid.
    pub suggested_edges: Vec<[usize; 2]>,
    /// How the suggestion was searched.
    pub augmentation: AugmentationWire,
    /// How the generic rank was found.
    pub method: &'static str,
}

/// Largest 3-D framework. Its generic rank is sparse elimination over F_p
/// (80 ms for 1000 nodes and 3n edges, `benches/rigidity.rs`); fill can make
/// it cubic on dense graphs, so the request deadline bounds it as well.
pub const MAX_3D_NODES: usize = 5000;

pub use crate::rigidity::augment::MAX_ALL_PAIRS_NODES;

/// Bytes per edge of the generic rank's bookkeeping (measured about 100).
const GENERIC_EDGE_BYTES: f64 = 160.0;

/// Bytes per candidate edge the augmentation ranks (measured 42: 1.28M
/// pairs of a 1600-node graph held 54 MiB).
const CANDIDATE_BYTES: f64 = 64.0;

/// The rigidity endpoint without HTTP (also the CLI's `rigidity`).
pub fn rigidity_response(
    config: &Config,
    req: RigidityRequest,
    deadline: &Deadline,
) -> Result<RigidityResponse, ServiceError> {
    let (n, d) = (req.n, req.dim);
    let edges = edges_of(Some(req.edges)).unwrap_or_default();
    check_limits(config, n, d, edges.len(), req.positions.is_some())?;
    if let Some(p) = &req.positions {
        check_positions("/positions", p, Some(d))?;
    }
    rigidity::validate(n, d, &edges, req.positions.as_deref())?;
    let candidates = edges_of(req.candidate_edges);
    if let Some(c) = &candidates {
        let mut errs = Invalids::default();
        for (k, &[i, j]) in c.iter().enumerate() {
            if i >= n || j >= n || i == j {
                errs.push(
                    format!("/candidate_edges/{k}"),
                    format!("[{i}, {j}] is not a pair of distinct nodes in 0..{n}"),
                );
            }
        }
        errs.into_result()?;
    }
    if let Some(r) = req.max_length {
        let mut errs = Invalids::default();
        check_finite(&mut errs, || "/max_length".into(), r, MAX_COORD);
        if r <= 0.0 {
            errs.push("/max_length", format!("must be positive, got {r}"));
        }
        if req.positions.is_none() {
            errs.push("/max_length", "needs `positions` to measure lengths");
        }
        errs.into_result()?;
    }
    let report = rigidity::analyze_until(n, d, &edges, req.positions.as_deref(), deadline)
        .ok_or(ServiceError::Timeout(config.request_timeout))?;
    let cand = augment::Candidates {
        edges: candidates.as_deref(),
        positions: req.positions.as_deref(),
        max_length: req.max_length,
    };
    let plan = augment::Plan::new(report.rigid, n, cand, config.graph.max_edges)?;
    let (aug, skipped) = plan
        .run((n, d, &edges), &report, deadline)
        .ok_or(ServiceError::Timeout(config.request_timeout))?;
    let at = report.at_positions.as_ref();
    Ok(RigidityResponse {
        n,
        dim: d,
        rank: report.rank,
        max_rank: report.max_rank,
        rigid: report.rigid,
        infinitesimally_rigid: at.map(|a| a.infinitesimally_rigid),
        positions_rank: at.map(|a| a.rank),
        minimally_rigid: report.minimally_rigid,
        independent: report.independent,
        redundant_edges: report.redundant_edges,
        rigid_components: report.rigid_components,
        rigidity_eigenvalue: at.map(|a| a.rigidity_eigenvalue).filter(|x| x.is_finite()),
        suggested_edges: aug.added,
        augmentation: AugmentationWire {
            complete: aug.complete,
            rank_after: aug.rank_after,
            deficit: aug.deficit,
            candidates_considered: aug.candidates,
            skipped,
        },
        method: report.method.name(),
    })
}

/// Size limits: dense SVDs at positions, and the 3-D row basis, are cubic.
fn check_limits(
    config: &Config,
    n: usize,
    d: usize,
    m: usize,
    positions: bool,
) -> Result<(), ServiceError> {
    let mut errs = Invalids::default();
    if !(1..=rigidity::MAX_DIM).contains(&d) {
        errs.push(
            "/dim",
            format!("must be 1 to {}, got {d}", rigidity::MAX_DIM),
        );
    }
    if n == 0 {
        errs.push("/n", "a graph needs at least one node");
    }
    if n > config.graph.max_nodes {
        errs.push(
            "/n",
            format!("{n} nodes exceed the limit of {}", config.graph.max_nodes),
        );
    }
    if m > config.graph.max_edges {
        errs.push(
            "/edges",
            format!("{m} edges exceed the limit of {}", config.graph.max_edges),
        );
    }
    if d >= 3 && n * d > 3 * MAX_3D_NODES {
        errs.push(
            "/n",
            format!(
                "rigidity in {d}-D is computed for at most {} nodes (n x dim at most {})",
                3 * MAX_3D_NODES / d,
                3 * MAX_3D_NODES
            ),
        );
    } else if positions && n > config.rigidity_dense_max_nodes {
        errs.push(
            "/n",
            format!(
                "the rank at given positions is a dense SVD, computed for at most {} nodes",
                config.rigidity_dense_max_nodes
            ),
        );
    }
    errs.into_result().map_err(Into::into)
}

/// `POST /v1/graph/rigidity`.
pub struct Rigidity;

impl super::UseCase for Rigidity {
    const PATH: &'static str = "/v1/graph/rigidity";
    type Request = RigidityRequest;
    type Response = RigidityResponse;

    /// The dense rigidity matrix at the given positions and its SVD.
    fn cost(config: &Config, req: &RigidityRequest) -> Result<Cost, ServiceError> {
        let m = req.edges.len();
        // The generic game: its copies of the edges, the adjacency (both
        // ways), the pairs covered by components (a hash set) and the
        // per-node pebbles and scratch; it polls the deadline between edges.
        let generic = Cost::memory(GENERIC_EDGE_BYTES * m as f64 + 96.0 * req.n as f64);
        // The augmentation ranks its candidates: those given, the pairs
        // within max_length (at most the edge limit), or every pair.
        let n = req.n as f64;
        let all_pairs = n * (n - 1.0) / 2.0;
        let candidates = match (&req.candidate_edges, req.max_length) {
            (Some(c), _) => c.len() as f64,
            (None, Some(_)) => all_pairs.min(config.graph.max_edges as f64),
            (None, None) if req.n <= MAX_ALL_PAIRS_NODES => all_pairs,
            (None, None) => 0.0,
        };
        let generic = generic.and(Cost::memory(CANDIDATE_BYTES * candidates));
        if req.positions.is_none() {
            return Ok(generic);
        }
        super::admit(
            config,
            rigidity::matrix::cost(m, req.n, req.dim).and(generic),
            "/edges",
            format!(
                "the rigidity matrix of {} edges over {} nodes in {}-D is {} x {} dense",
                human_count(m as f64),
                req.n,
                req.dim,
                m,
                req.dim * req.n
            ),
            "give fewer edges at positions, or leave positions out for the generic answer",
        )
    }

    fn run(
        config: &Config,
        req: RigidityRequest,
        deadline: &Deadline,
    ) -> Result<RigidityResponse, ServiceError> {
        rigidity_response(config, req, deadline)
    }
}
