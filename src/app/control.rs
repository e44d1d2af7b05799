//! `POST /v1/control/step`: one control step of any law, stateless on the
//! server (the law's state travels in the request and response).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::common::FailureWire;
use super::filter_report::{team_wire, SafeVelocityResponse};
use super::model_wire::{mapping_wire, prepare, MappingWire, StateRows, Team};
use super::obstacle_wire::ObstacleWire;
use super::period_price::{admit_step, task_graph_edges};
use super::row::Row;
use super::scene_wire::{check_model_filter, controller_parts, GoalWire, GraphRuleWire, SceneWire};
use super::ServiceError;
use crate::config::Config;
use crate::control::estimator::EstimatorState;
use crate::control::filter::Filter;
use crate::control::laws::{CostScene, EstimatorReport, LawSpec, SdpReport};
use crate::control::model::Model;
use crate::control::period::{period, Drive};
use crate::control::StepError;
use crate::control::{ControlError, Controller, Event, LawState, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::validate::{check_finite, Invalids};

/// A law's state as the server hands it out: send it back unchanged. Each
/// section belongs to the law that writes it (`links`: the link laws,
/// `estimator`: `lambda2_ascent`), and is that law's own type.
#[derive(Debug, Clone, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StateWire {
    /// The link set (sorted pairs i < j).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub links: Option<Vec<[usize; 2]>>,
    /// The estimator's variables.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimator: Option<EstimatorState>,
    /// The filter's rows active at the last answer ([`super::warm_wire`]):
    /// the next step's warm start.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub filter: Option<Vec<String>>,
    /// FNV-1a 64 of the contents: catches edits and corruption (not a
    /// security feature: any replica must be able to verify it).
    pub digest: String,
}

impl StateWire {
    /// The wire form of a state, with its digest.
    pub fn from_state(s: &LawState) -> Self {
        Self {
            links: s.links.clone(),
            estimator: s.estimator.clone(),
            filter: s
                .filter
                .as_ref()
                .map(|f| f.iter().map(super::warm_wire::name).collect()),
            digest: s.digest(),
        }
    }

    /// Checks the digest and values (sizes are checked against the law later).
    pub fn into_state(self, errs: &mut Invalids) -> LawState {
        let estimator = self.estimator;
        if let Some(e) = &estimator {
            for (k, v) in e.to_vec().iter().enumerate() {
                check_finite(errs, || format!("/state/estimator/{k}"), *v, 1e12);
            }
        }
        let filter = self.filter.map(|names| {
            names
                .iter()
                .enumerate()
                .filter_map(|(k, s)| {
                    let key = super::warm_wire::parse(s);
                    if key.is_none() {
                        errs.push(
                            format!("/state/filter/{k}"),
                            format!("{s:?} names no filter row (e.g. \"pair:0:1\", \"speed:3#2\")"),
                        );
                    }
                    key
                })
                .collect()
        });
        let state = LawState {
            links: self.links,
            estimator,
            filter,
        };
        if state.digest() != self.digest {
            errs.push(
                "/state/digest",
                "does not match the state: send the state back exactly as the server returned it",
            );
        }
        state
    }
}

/// The `StepRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRequest {
    /// The robot model (default single integrator).
    pub model: Option<Model>,
    /// Agent positions (m), one row of 2 or 3 per agent (not for unicycles).
    pub positions: Option<Vec<Row>>,
    /// Unicycles: poses [x, y, theta].
    pub poses: Option<Vec<Row>>,
    /// Double integrators: velocities (m/s).
    pub velocities: Option<Vec<Row>>,
    /// The law, an object or a bare kind name.
    pub law: LawSpec,
    /// The goal: one point for the team, or one per agent.
    pub goal: Option<GoalWire>,
    /// The target shape, one point per agent.
    pub formation: Option<Vec<Row>>,
    /// Obstacles (radius 0: points), optionally moving.
    #[serde(default)]
    pub obstacles: Vec<ObstacleWire>,
    /// The graph the task laws use (absent: complete).
    pub graph: Option<GraphRuleWire>,
    /// Speed limit (m/s) every output is scaled into.
    pub u_max: Option<f64>,
    /// The safety filter: the safe-velocity QP on the law's output for
    /// single integrators, the model's own filter on its inputs otherwise.
    pub filter: Option<Filter>,
    /// The state the previous step returned.
    pub state: Option<StateWire>,
    /// Time until the next step (s): how far the estimator advances.
    #[serde(default = "default_dt")]
    pub dt: f64,
}

fn default_dt() -> f64 {
    0.05
}

/// What a step reports besides the controls. Each section belongs to what
/// writes it and is its type: `qp` the filter (or `lambda2_barrier`), `sdp`
/// `lambda2_max`, `estimator` `lambda2_ascent`, `potential`
/// `connectivity_potential`, `projected` `tangent_cone`, `saturated` the
/// speed limit, `suggested_edges` `formation_distance`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct DiagnosticsWire {
    /// The last safe-velocity QP solved (the spec's `SafeVelocityResponse`,
    /// which has its own checks).
    #[schemars(with = "Option<serde_json::Value>")]
    pub qp: Option<SafeVelocityResponse>,
    /// The Kim & Mesbahi SDP.
    pub sdp: Option<SdpReport>,
    /// The estimator's report.
    pub estimator: Option<EstimatorReport>,
    /// The connectivity potential's value.
    pub potential: Option<f64>,
    /// Agents whose control the tangent cone projected.
    pub projected: usize,
    /// Agents whose control the speed limit scaled.
    pub saturated: usize,
    /// Warnings for the caller.
    pub warnings: Vec<String>,
    /// Edges that would make a distance formation's graph rigid.
    pub suggested_edges: Vec<[usize; 2]>,
    /// The solve that produced no control, if any.
    pub failure: Option<FailureWire>,
}

/// A link event on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct EventWire {
    /// `added`, `deleted`, `denied` or `lost`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The link.
    pub edge: [usize; 2],
    /// Why a deletion was denied.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<&'static str>,
}

impl From<&Event> for EventWire {
    fn from(e: &Event) -> Self {
        let (kind, edge, reason) = match *e {
            Event::Added(e) => ("added", e, None),
            Event::Deleted(e) => ("deleted", e, None),
            Event::Denied(e, r) => ("denied", e, Some(r)),
            Event::Lost(e) => ("lost", e, None),
        };
        Self { kind, edge, reason }
    }
}

/// The `StepResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct StepResponse {
    /// "ok", or the status of the solve that produced no control.
    pub status: &'static str,
    /// The model's inputs (velocities, [v, omega] or accelerations), or null
    /// when a solve produced none.
    pub controls: Option<Vec<Row>>,
    /// The model (`single_integrator`, `unicycle`, `double_integrator`).
    pub model: &'static str,
    /// How the law's velocities became `controls` (other models than single
    /// integrators).
    pub mapping: Option<MappingWire>,
    /// The law's velocities before the mapping (unicycles: at the projection
    /// points), other models than single integrators.
    pub velocities: Option<Vec<Row>>,
    /// The graph the law used.
    pub edges: Vec<[usize; 2]>,
    /// Whether `edges` are directed.
    pub directed: bool,
    /// lambda_2 of `edges` (unit weights); null for directed graphs.
    pub lambda2: Option<f64>,
    /// What the step reports besides the controls.
    pub diagnostics: DiagnosticsWire,
    /// The discrete update's link events.
    pub events: Vec<EventWire>,
    /// The state to send back with the next step (always sent by
    /// `control/step`; a session sends it when its client asked).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub state: Option<StateWire>,
}

/// Validated step input.
pub struct StepInput {
    /// The controller of the law (single integrators: filtered).
    pub controller: Controller,
    /// The team: dimension, model and state.
    pub team: Team,
    /// The model and the filter on its own inputs.
    pub drive: Drive,
    /// The state sent back, checked.
    pub state: LawState,
    /// Time until the next step (s).
    pub dt: f64,
}

fn step_input(
    config: &Config,
    req: StepRequest,
    resume: Option<LawState>,
) -> Result<StepInput, ServiceError> {
    let mut errs = Invalids::default();
    check_finite(&mut errs, || "/dt".into(), req.dt, 1e6);
    if req.dt <= 0.0 {
        errs.push("/dt", format!("must be positive, got {}", req.dt));
    }
    if matches!(req.model, Some(Model::DoubleIntegrator(_))) && req.velocities.is_none() {
        errs.push("/velocities", "is required by the double_integrator model");
    }
    let team = prepare(&mut errs, req.model.as_ref(), state_rows(&req));
    if !errs.is_empty() {
        // The model's state is wrong: the law has nothing to run on.
        return Err(ServiceError::Invalid(errs));
    }
    // A session's state never left the server: its digest holds by construction.
    let state = match resume {
        Some(state) => state,
        None => req
            .state
            .map(|s| s.into_state(&mut errs))
            .unwrap_or_default(),
    };
    let scene = SceneWire {
        goal: req.goal,
        formation: req.formation,
        obstacles: req.obstacles,
        graph: req.graph,
        u_max: req.u_max,
    };
    check_model_filter(&mut errs, &team.model, req.filter.as_ref(), "/filter");
    let points = team.model.points(&team.body);
    let parts = controller_parts(
        config,
        &mut errs,
        &points,
        team.dim,
        req.law,
        req.filter,
        &team.model,
        scene,
    );
    errs.into_result()?;
    let parts = parts.expect("no errors");
    Ok(StepInput {
        drive: Drive::new(team.model.clone(), parts.filter, &parts.controller),
        controller: parts.controller,
        team,
        state,
        dt: req.dt,
    })
}

/// The request's state rows with their pointers.
fn state_rows(req: &StepRequest) -> StateRows<'_> {
    StateRows {
        positions: Some(("/positions", req.positions.as_deref().unwrap_or_default())),
        poses: req.poses.as_deref().map(|p| ("/poses", p)),
        velocities: req.velocities.as_deref().map(|v| ("/velocities", v)),
    }
}

/// Maps a law's refusal to the API error.
pub fn control_error(config: &Config, e: ControlError) -> ServiceError {
    match e {
        ControlError::OutOfTime => ServiceError::Timeout(config.request_timeout),
        ControlError::Invalid(e) => ServiceError::Invalid(e),
        ControlError::Numerical(m) => ServiceError::invalid("/law", m),
    }
}

fn finite_rows(rows: &[P3], width: usize) -> Option<Vec<Row>> {
    rows.iter()
        .flat_map(|r| &r[..width])
        .all(|v| v.is_finite())
        .then(|| super::row::rows(rows, width))
}

/// The step endpoint without HTTP.
pub fn step_response(
    config: &Config,
    req: StepRequest,
    deadline: &Deadline,
) -> Result<StepResponse, ServiceError> {
    step_from(config, req, None, deadline).map(|(res, _)| res)
}

/// Validates a step request as [`step_response`] would, without running
/// it: the team's size, dimension and model name.
pub fn validate_step(
    config: &Config,
    req: StepRequest,
) -> Result<(usize, usize, &'static str), ServiceError> {
    let input = step_input(config, req, None)?;
    let team = &input.team;
    Ok((team.body.x.len(), team.dim, team.model.name()))
}

/// One step from `resume` (instead of the request's `state`, which is then
/// ignored): the answer and the law's new state.
pub fn step_from(
    config: &Config,
    req: StepRequest,
    resume: Option<LawState>,
    deadline: &Deadline,
) -> Result<(StepResponse, LawState), ServiceError> {
    let input = step_input(config, req, resume)?;
    let (model, dim) = (&input.team.model, input.team.dim);
    let p = period(
        &input.controller,
        &input.drive,
        &input.team.body,
        input.state,
        input.dt,
        deadline,
    )
    .map_err(|e| match e {
        StepError::State(errs) => ServiceError::Invalid(errs),
        StepError::Dt(m) => ServiceError::invalid("/dt", m),
        StepError::Control(c) => control_error(config, c),
    })?;
    let x = &p.points;
    let step = p.step;
    let lambda2 = if step.directed {
        None
    } else {
        let g = Graph::from_parts_unchecked(
            x.len(),
            step.edges.clone(),
            vec![1.0; step.edges.len()],
            false,
        );
        crate::control::lambda2_of(&g, deadline)
            .map_err(|e| control_error(config, e))?
            .into()
    };
    let eval = step.eval;
    let d = eval.diagnostics;
    let estimator = d
        .lambda2_estimates
        .map(|est| EstimatorReport::new(est, input.controller.estimator_truth(x, deadline)));
    let velocities = p.velocities;
    let input_width = model.input_width(dim);
    // The model's own filter, when it ran, else the law's.
    let mut qp =
        d.qp.map(|o| team_wire(&Model::default(), dim, dim, o, None));
    let inputs = p.driven.and_then(|driven| {
        let refused = driven.refused();
        if let Some(outcome) = driven.filter {
            let applied = (!refused).then(|| driven.inputs.clone());
            qp = Some(team_wire(model, dim, input_width, outcome, applied));
        }
        (!refused).then_some(driven.inputs)
    });
    let controls = inputs.as_deref().and_then(|c| finite_rows(c, input_width));
    let failure = p
        .failure
        .or_else(|| controls.is_none().then_some(("law", "numerical_error")));
    let moved = model.mapping().is_some();
    let res = StepResponse {
        status: failure.map_or("ok", |f| f.1),
        model: model.name(),
        mapping: mapping_wire(model),
        controls,
        velocities: velocities
            .as_deref()
            .filter(|_| moved)
            .and_then(|u| finite_rows(u, dim)),
        edges: step.edges,
        directed: step.directed,
        lambda2: lambda2.filter(|v: &f64| v.is_finite()),
        diagnostics: DiagnosticsWire {
            qp,
            sdp: d.sdp.as_ref().map(SdpReport::new),
            estimator,
            potential: d.potential.filter(|v| v.is_finite()),
            projected: d.projected,
            saturated: d.saturated,
            warnings: d.warnings,
            suggested_edges: d.suggested_edges,
            failure: failure.map(|(law, status)| FailureWire { law, status }),
        },
        events: step.events.iter().map(EventWire::from).collect(),
        state: Some(StateWire::from_state(&step.state)),
    };
    Ok((res, step.state))
}

/// The most agents a step may have to run inline.
pub const INLINE_AGENTS: usize = 32;

/// A bound on the scalar operations of a whole step, for a small team whose
/// laws are all [`Behaviour::local`](crate::control::laws::Behaviour::local)
/// and which has no filter: each law visits every agent pair, agent-obstacle
/// pair and given edge, formation row and link at most once (at
/// [`crate::cost::PAIR_OPS`] each), the report's lambda_2 is one dense
/// eigensolve of order n (at most 10 n^3), and a distance formation's
/// rigidity warning (a pebble game and a greedy augmentation over the
/// non-edges) at most 100 n^3. `None` for everything else.
///
/// `links` is the size of the link set the step starts from (the request's
/// `state`, or a session's).
pub fn inline_work(req: &StepRequest, links: usize) -> Option<f64> {
    let rows = |r: &Option<Vec<Row>>| r.as_ref().map_or(0, Vec::len);
    let n = rows(&req.positions)
        .max(rows(&req.poses))
        .max(rows(&req.velocities));
    if n > INLINE_AGENTS || req.filter.is_some() {
        return None;
    }
    let laws = req.law.law.local_nodes()? as f64;
    let edges = req
        .graph
        .as_ref()
        .and_then(|g| g.edges.as_ref())
        .map_or(0, Vec::len);
    let given = (edges + links + rows(&req.formation)) as f64;
    let n = n as f64;
    let pairs = n * n + n * req.obstacles.len() as f64 + given;
    let mut rigidity = false;
    req.law
        .law
        .visit(&mut |l| rigidity |= l.behaviour().needs_rigidity());
    let rigidity = if rigidity { 100.0 * n.powi(3) } else { 0.0 };
    Some(laws * crate::cost::PAIR_OPS * pairs + 10.0 * n.powi(3) + rigidity)
}

/// `POST /v1/control/step`.
pub struct Step;

impl super::UseCase for Step {
    fn inline_work(_: &Config, req: &StepRequest) -> Option<f64> {
        let links = req
            .state
            .as_ref()
            .and_then(|s| s.links.as_ref())
            .map_or(0, Vec::len);
        inline_work(req, links)
    }

    fn cost(config: &Config, req: &StepRequest) -> Result<Cost, ServiceError> {
        // The points the law runs at; a bad model state costs nothing here.
        let team = prepare(
            &mut Invalids::default(),
            req.model.as_ref(),
            state_rows(req),
        );
        let points = team.model.points(&team.body);
        if points.len() > config.max_agents {
            // Validation names the agent limit before anything is built.
            return Ok(Cost::default());
        }
        let scene = CostScene {
            dim: team.dim,
            range: req.graph.as_ref().and_then(|g| g.communication_radius),
            u_max: req.u_max,
            obstacles: req.obstacles.len(),
        };
        // A model's own filter costs what the same rows cost at the points.
        let law = req.law.law.clone().filtered(req.filter.as_ref());
        let edges = task_graph_edges(&points, req.graph.as_ref());
        admit_step(config, "/positions", &points, &law, &scene, edges)
    }

    const PATH: &'static str = "/v1/control/step";
    type Request = StepRequest;
    type Response = StepResponse;

    fn run(
        config: &Config,
        req: StepRequest,
        deadline: &Deadline,
    ) -> Result<StepResponse, ServiceError> {
        step_response(config, req, deadline)
    }
}
