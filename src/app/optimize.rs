//! `POST /v1/control/safe-velocity` and `POST /v1/optimize/edge-weights`.

use serde::{Deserialize, Serialize};

use super::graph_input::{edges_of, EdgeWire, MAX_COORD};
use super::ServiceError;
use crate::config::Config;
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::crowding::Crowding;
use crate::graph::Graph;
use crate::optimize::qp_cost::{QpShape, QpSize};
use crate::optimize::safe_velocity::{self as sv, Barrier, Obstacle, Row, SpeedNorm, Workspace};
use crate::optimize::{edge_weights as ew, RunInfo, Settings};
use crate::validate::{check_finite, points, Invalids};

/// The `SafeVelocityRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafeVelocityRequest {
    /// Agent positions (m).
    pub positions: Vec<[f64; 2]>,
    /// Desired velocities (m/s).
    pub nominal: Vec<[f64; 2]>,
    /// Centre-to-centre safety distance D_s (m).
    #[serde(default = "default_ds")]
    pub safety_distance: f64,
    /// Barrier gain gamma.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// alpha(h) in the barrier condition.
    #[serde(default)]
    pub barrier: Barrier,
    /// Obstacles (radius 0: points).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// Speed limit (m/s); absent leaves speeds free.
    pub u_max: Option<f64>,
    /// The norm of the speed limit.
    #[serde(default)]
    pub speed_norm: SpeedNorm,
    /// Rectangle the agents' discs stay in.
    pub workspace: Option<Workspace>,
    /// Links that must stay within `range`.
    #[serde(default)]
    pub keep_edges: Vec<EdgeWire>,
    /// Communication range R (m).
    pub range: Option<f64>,
    /// Keep lambda_2 of the smooth proximity graph above this.
    pub min_lambda2: Option<f64>,
    /// Solver settings.
    #[serde(default)]
    pub settings: Settings,
}

fn default_ds() -> f64 {
    sv::DEFAULT_SAFETY_DISTANCE
}

fn default_gamma() -> f64 {
    sv::DEFAULT_GAMMA
}

/// A barrier row on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct ActiveWire {
    /// `pair`, `obstacle`, `workspace`, `keep_edge`, `lambda2` or `speed`.
    pub kind: &'static str,
    /// The agents in the row.
    pub agents: Vec<usize>,
    /// The obstacle's index.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<usize>,
    /// The wall (`x_min`, `x_max`, `y_min`, `y_max`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<&'static str>,
}

/// A relaxed row and its slack.
#[derive(Debug, Clone, Serialize)]
pub struct SlackWire {
    /// The row.
    #[serde(flatten)]
    pub row: ActiveWire,
    /// By how much it is relaxed.
    pub slack: f64,
}

/// The `SafeVelocityResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct SafeVelocityResponse {
    /// How the solve ended.
    pub status: &'static str,
    /// The safe velocities (m/s), or null.
    pub controls: Option<Vec<[f64; 2]>>,
    /// ||u - nominal||^2.
    pub objective: Option<f64>,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Solve time (us).
    pub solve_time_us: u64,
    /// Rows that hold with equality.
    pub active_constraints: Vec<ActiveWire>,
    /// Relaxed rows (status infeasible_relaxed).
    pub slacks: Vec<SlackWire>,
    /// Pair rows after pruning.
    pub pairs_considered: usize,
    /// lambda_2 of the smooth proximity graph (with min_lambda2).
    pub lambda2: Option<f64>,
}

pub(crate) fn row_wire(r: Row) -> ActiveWire {
    const WALLS: [&str; 4] = ["x_min", "x_max", "y_min", "y_max"];
    let (kind, agents, obstacle, wall) = match r {
        Row::Pair(i, j) => ("pair", vec![i, j], None, None),
        Row::Obstacle { agent, obstacle } => ("obstacle", vec![agent], Some(obstacle), None),
        Row::Workspace { agent, wall } => ("workspace", vec![agent], None, Some(WALLS[wall])),
        Row::KeepEdge(i, j) => ("keep_edge", vec![i, j], None, None),
        Row::Lambda2 => ("lambda2", Vec::new(), None, None),
        Row::Speed(i) => ("speed", vec![i], None, None),
    };
    ActiveWire {
        kind,
        agents,
        obstacle,
        wall,
    }
}

pub(crate) fn positive(errs: &mut Invalids, pointer: &str, x: f64) {
    check_finite(errs, || pointer.to_string(), x, MAX_COORD);
    if x <= 0.0 {
        errs.push(pointer, format!("must be positive, got {x}"));
    }
}

/// Validates a safe-velocity request into the numerics problem.
pub fn safe_velocity_problem(
    config: &Config,
    req: SafeVelocityRequest,
) -> Result<(sv::Problem, Settings), ServiceError> {
    let mut errs = Invalids::default();
    let n = req.positions.len();
    if n == 0 {
        errs.push("/positions", "needs at least one agent");
    }
    if n > config.max_agents {
        errs.push(
            "/positions",
            format!("{n} agents exceed the limit of {}", config.max_agents),
        );
    }
    if req.nominal.len() != n {
        errs.push(
            "/nominal",
            format!(
                "has {} rows, expected one per agent ({n})",
                req.nominal.len()
            ),
        );
    }
    points(&mut errs, "/positions", &req.positions);
    points(&mut errs, "/nominal", &req.nominal);
    positive(&mut errs, "/safety_distance", req.safety_distance);
    positive(&mut errs, "/gamma", req.gamma);
    for (k, o) in req.obstacles.iter().enumerate() {
        o.validate(&format!("/obstacles/{k}"), &mut errs);
    }
    if let Some(u) = req.u_max {
        positive(&mut errs, "/u_max", u);
    }
    if let Some(w) = &req.workspace {
        sv::check_workspace(&mut errs, "/workspace", w, req.safety_distance);
    }
    let keep = edges_of(Some(req.keep_edges)).unwrap_or_default();
    for (k, &[i, j]) in keep.iter().enumerate() {
        if i >= n || j >= n || i == j {
            errs.push(
                format!("/keep_edges/{k}"),
                format!("[{i}, {j}] is not a pair of distinct agents in 0..{n}"),
            );
        }
    }
    if let Some(r) = req.range {
        positive(&mut errs, "/range", r);
    } else if !keep.is_empty() || req.min_lambda2.is_some() {
        errs.push("/range", "needed by keep_edges and min_lambda2");
    }
    if let Some(e) = req.min_lambda2 {
        check_finite(&mut errs, || "/min_lambda2".into(), e, MAX_COORD);
        if e < 0.0 {
            errs.push("/min_lambda2", format!("must be nonnegative, got {e}"));
        }
    }
    req.settings.validate("/settings", &mut errs);
    let settings = req.settings;
    errs.into_result()?;
    let problem = sv::Problem {
        positions: req.positions,
        nominal: req.nominal,
        safety_distance: req.safety_distance,
        gamma: req.gamma,
        barrier: req.barrier,
        obstacles: req.obstacles,
        u_max: req.u_max,
        speed_norm: req.speed_norm,
        workspace: req.workspace,
        keep_edges: keep,
        range: req.range,
        min_lambda2: req.min_lambda2,
    };
    Ok((problem, settings))
}

/// The safe-velocity endpoint without HTTP.
pub fn safe_velocity_response(
    config: &Config,
    req: SafeVelocityRequest,
    deadline: &Deadline,
) -> Result<SafeVelocityResponse, ServiceError> {
    let (problem, settings) = safe_velocity_problem(config, req)?;
    Ok(outcome_wire(sv::solve(&problem, &settings, deadline)))
}

/// The wire form of a safe-velocity outcome (finite numbers only).
pub(crate) fn outcome_wire(out: sv::Outcome) -> SafeVelocityResponse {
    let finite = out
        .controls
        .as_ref()
        .is_none_or(|c| c.iter().flatten().all(|x| x.is_finite()));
    SafeVelocityResponse {
        status: if finite {
            out.info.status.name()
        } else {
            "numerical_error"
        },
        controls: out.controls.filter(|_| finite),
        objective: out.objective.filter(|x| x.is_finite()),
        iterations: out.info.iterations,
        solve_time_us: micros(&out.info),
        active_constraints: out.active.into_iter().map(row_wire).collect(),
        slacks: out
            .slacks
            .into_iter()
            .map(|(r, s)| SlackWire {
                row: row_wire(r),
                slack: s,
            })
            .collect(),
        pairs_considered: out.pairs_considered,
        lambda2: out.lambda2.filter(|x| x.is_finite()),
    }
}

pub(crate) fn micros(info: &RunInfo) -> u64 {
    info.solve_time.as_micros().min(u128::from(u64::MAX)) as u64
}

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

/// `POST /v1/control/safe-velocity`.
pub struct SafeVelocity;

impl super::UseCase for SafeVelocity {
    fn cost(config: &Config, req: &SafeVelocityRequest) -> Result<Cost, ServiceError> {
        if req.positions.len() > config.max_agents {
            // Validation names the agent limit before anything is built.
            return Ok(Cost::default());
        }
        let shape = QpShape {
            safety_distance: req.safety_distance,
            gamma: req.gamma,
            barrier: req.barrier,
            u_max: req.u_max,
            speed_norm: req.speed_norm,
            obstacles: req.obstacles.len(),
            workspace: req.workspace.is_some(),
            keep_edges: req.keep_edges.len(),
        };
        let size = QpSize::of(&req.positions, &shape);
        let mut cost = size.cost();
        if let (Some(_), Some(r)) = (req.min_lambda2, req.range) {
            let edges = Crowding::of(&req.positions, r).pairs;
            cost = cost.and(crate::spectral::cost::fiedler(
                req.positions.len(),
                edges,
                config.dense_max_nodes,
            ));
        }
        let (pointer, advice) = if req.u_max.is_none() {
            (
                "/u_max",
                "give u_max so distant pairs can be pruned, or send fewer agents",
            )
        } else {
            (
                "/positions",
                "a smaller u_max prunes more pairs; or send fewer or less crowded agents",
            )
        };
        super::admit(config, cost, pointer, size.describe(), advice)
    }

    const PATH: &'static str = "/v1/control/safe-velocity";
    type Request = SafeVelocityRequest;
    type Response = SafeVelocityResponse;

    fn run(
        config: &Config,
        req: SafeVelocityRequest,
        deadline: &Deadline,
    ) -> Result<SafeVelocityResponse, ServiceError> {
        safe_velocity_response(config, req, deadline)
    }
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
    fn cost(config: &Config, req: &EdgeWeightsRequest) -> Result<Cost, ServiceError> {
        let m = req.edges.len() as f64;
        let linear = Cost::memory(250.0 * m + 64.0 * req.n as f64);
        let method = req.method.resolve(req.n, config.sdp_max_nodes);
        if method != EdgeWeightMethod::InteriorPoint || req.n > config.sdp_max_nodes || req.n < 2 {
            return Ok(linear);
        }
        let edges = req.edges.iter().map(|e| e.0).collect();
        let Ok(g) = Graph::new(req.n, edges, None, false, &config.graph) else {
            return Ok(linear);
        };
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

impl super::UseCase for AddEdges {
    const PATH: &'static str = "/v1/optimize/add-edges";
    type Request = AddEdgesRequest;
    type Response = AddEdgesResponse;

    fn run(
        config: &Config,
        req: AddEdgesRequest,
        deadline: &Deadline,
    ) -> Result<AddEdgesResponse, ServiceError> {
        add_edges_response(config, req, deadline)
    }
}
