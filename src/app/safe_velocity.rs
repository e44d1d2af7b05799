//! `POST /v1/control/safe-velocity`: the safety filter of every robot model
//! (`docs/dynamics.md`; wire form `docs/api.md` "Robot models"): single integrators in
//! 2-D or 3-D (the default), unicycles (poses in, (v, omega) out) and double
//! integrators (positions and velocities in, accelerations out).
//!
//! The dimension is the width of the first state row; every per-agent vector
//! in the request must have it (a 3-D velocity for a 2-D team is a 422 at
//! its pointer). Defaults that differ by model (gamma, alpha) are filled in
//! here from the model's module, where each is declared once.

use serde::Deserialize;

use super::common::{optional_positive, rows_of};
use super::filter_report::{Report, SafeVelocityResponse};
use super::graph_input::{edges_of, EdgeWire};
use super::model_wire::{prepare, StateRows, Team as Prepared};
use super::obstacle_wire::{obstacles_of, ObstacleWire};
use super::row::Row as WireRow;
use super::ServiceError;
use crate::config::Config;
use crate::control::filter::{Fallback, Filter, Workspace};
use crate::control::model::{Body, Model, State};
use crate::control::{CostScene, Scene, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::optimize::decentralized::Mode;
use crate::optimize::rows::{self as sv, Barrier, SpeedNorm};
use crate::optimize::speed_polygon::SpeedPolygon;
use crate::optimize::Settings;
use crate::validate::Invalids;

/// The `SafeVelocityRequest` document.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafeVelocityRequest {
    /// The robot model (default single integrator).
    pub model: Option<Model>,
    /// Positions (m), n x d: integrators.
    pub positions: Option<Vec<WireRow>>,
    /// Poses [x, y, theta] (m, rad): unicycles.
    pub poses: Option<Vec<WireRow>>,
    /// Velocities (m/s), n x d: double integrators.
    pub velocities: Option<Vec<WireRow>>,
    /// Desired inputs in the model's input space.
    pub nominal: Vec<WireRow>,
    /// Centre-to-centre safety distance D_s (m).
    pub safety_distance: Option<f64>,
    /// Per-agent radii (m): pairs keep r_i + r_j apart.
    pub radii: Option<Vec<f64>>,
    /// Barrier gain gamma.
    pub gamma: Option<f64>,
    /// alpha(h) in the barrier condition.
    pub barrier: Option<Barrier>,
    /// Obstacles.
    #[serde(default)]
    pub obstacles: Vec<ObstacleWire>,
    /// Speed limit (m/s), single integrators.
    pub u_max: Option<f64>,
    /// The norm of the speed limit.
    #[serde(default)]
    pub speed_norm: SpeedNorm,
    /// A planar speed polygon, rows [a_x, a_y, b]: a_x u_x + a_y u_y <= b
    /// for every agent (single integrators in the plane).
    pub speed_polygon: Option<Vec<[f64; 3]>>,
    /// Box the agents stay in.
    pub workspace: Option<Workspace>,
    /// Links that must stay within `range`.
    #[serde(default)]
    pub keep_edges: Vec<EdgeWire>,
    /// Communication range R (m).
    pub range: Option<f64>,
    /// Keep lambda_2 of the smooth proximity graph above this.
    pub min_lambda2: Option<f64>,
    /// f: wall rows use f gamma.
    #[serde(default = "one")]
    pub wall_gain_factor: f64,
    /// c_z >= 1: the pair keep-out is c_z times taller (3-D).
    #[serde(default = "one")]
    pub vertical_scale: f64,
    /// One QP for the team (default) or one per agent.
    #[serde(default)]
    pub mode: Mode,
    /// Solver settings.
    #[serde(default)]
    pub settings: Settings,
}

fn one() -> f64 {
    1.0
}

fn absent<T>(errs: &mut Invalids, at: &str, v: &Option<T>, model: &Model, instead: &str) {
    if v.is_some() {
        errs.push(
            at,
            format!("is not used by the {} model; {instead}", model.name()),
        );
    }
}

/// The request's filter in the one description every endpoint solves; the
/// gains a request leaves out are the model's, and `polygon` is the speed
/// polygon once read.
fn filter_of(req: &SafeVelocityRequest, model: &Model, polygon: Option<SpeedPolygon>) -> Filter {
    let (gamma, barrier) = model.filter_gains();
    Filter {
        safety_distance: req.safety_distance.unwrap_or(sv::DEFAULT_SAFETY_DISTANCE),
        gamma: req.gamma.unwrap_or(gamma),
        barrier: req.barrier.unwrap_or(barrier),
        speed_norm: req.speed_norm,
        workspace: req.workspace.clone(),
        min_lambda2: req.min_lambda2,
        range: req.range,
        keep_graph_edges: false,
        wall_gain_factor: req.wall_gain_factor,
        radii: req.radii.clone(),
        mode: req.mode,
        // The client's nominal is the model's own inputs, which the rule,
        // on velocities at the law's points, does not turn.
        deadlock: None,
        settings: req.settings,
        vertical_scale: req.vertical_scale,
        speed_polygon: polygon,
        keep_edges: edges_of(Some(req.keep_edges.clone())).unwrap_or_default(),
        // The answer says how the solve ended; the client chooses.
        fallback: Fallback::Relaxed,
    }
}

/// The team's state rows as the request names them.
fn state_rows(req: &SafeVelocityRequest) -> StateRows<'_> {
    StateRows {
        positions: req.positions.as_deref().map(|r| ("/positions", r)),
        poses: req.poses.as_deref().map(|r| ("/poses", r)),
        velocities: req.velocities.as_deref().map(|r| ("/velocities", r)),
    }
}

/// A validated request, ready to solve.
struct Parts {
    model: Model,
    filter: Filter,
    scene: Scene,
    body: Body,
    nominal: Vec<P3>,
}

fn validate(config: &Config, req: SafeVelocityRequest) -> Result<Parts, ServiceError> {
    let mut errs = Invalids::default();
    let model = req.model.clone().unwrap_or_default();
    let layout = model.state();
    if layout == State::PositionsAndVelocities && req.velocities.is_none() {
        errs.push("/velocities", "is required by the double_integrator model");
    }
    let Prepared {
        dim: d,
        model,
        body,
    } = prepare(&mut errs, Some(&model), state_rows(&req));
    let n = body.x.len();
    let limit = agent_limit(config, req.mode);
    if n > limit {
        let at = if layout == State::Poses {
            "/poses"
        } else {
            "/positions"
        };
        errs.push(at, format!("{n} agents exceed the limit of {limit}"));
    }
    // Without a state (n = 0) its own error says enough.
    if req.nominal.len() != n && n > 0 {
        errs.push(
            "/nominal",
            format!(
                "has {} rows, expected one per agent ({n})",
                req.nominal.len()
            ),
        );
    }
    let what = match layout {
        State::Positions => format!("a {d}-D velocity"),
        State::Poses => "[v, omega]".to_string(),
        State::PositionsAndVelocities => format!("a {d}-D acceleration"),
    };
    let nominal = rows_of(
        &mut errs,
        "/nominal",
        &req.nominal,
        model.input_width(d),
        &what,
    );
    if let (Some(_), Some(_)) = (&req.radii, req.safety_distance) {
        errs.push("/radii", "give radii or safety_distance, not both");
    }
    model.check_direct(&mut errs, "/model", req.gamma);
    let polygon = req.speed_polygon.clone().and_then(|rows| {
        if layout != State::Positions || d != 2 {
            let why = format!(
                "bounds the velocities of single integrators in the plane; this team is {d}-D {}",
                model.name()
            );
            errs.push("/speed_polygon", why);
            return None;
        }
        SpeedPolygon::new(rows)
            .map_err(|why| errs.push("/speed_polygon", why))
            .ok()
    });
    let filter = filter_of(&req, &model, polygon);
    filter.validate("", &mut errs);
    if req.range.is_none() && filter.needs_range() {
        errs.push("/range", "needed by keep_edges and min_lambda2");
    }
    if let Some(why) = model.refuses(&filter) {
        let at = if filter.min_lambda2.is_some() {
            "/min_lambda2"
        } else {
            "/keep_edges"
        };
        errs.push(at, why);
    }
    match model.speed_limit() {
        Ok(()) => optional_positive(&mut errs, "/u_max", req.u_max),
        Err(instead) => absent(&mut errs, "/u_max", &req.u_max, &model, instead),
    }
    let scene = Scene {
        dim: d,
        obstacles: obstacles_of(&mut errs, &req.obstacles, d),
        u_max: req.u_max,
        ..Scene::default()
    };
    // Without a state (n = 0) its own error says enough.
    if n > 0 {
        filter.require("", &scene, n, &mut errs);
    }
    errs.into_result()?;
    Ok(Parts {
        model,
        filter,
        scene,
        body,
        nominal,
    })
}

/// The safe-velocity endpoint without HTTP.
pub fn safe_velocity_response(
    config: &Config,
    req: SafeVelocityRequest,
    deadline: &Deadline,
) -> Result<SafeVelocityResponse, ServiceError> {
    let p = validate(config, req)?;
    let d = p.scene.dim;
    let points = p.model.points(&p.body);
    let team = p.filter.team(&p.scene, &points, &p.nominal, p.filter.range);
    let safe = p
        .model
        .filter(team, &p.body, &p.nominal, &p.filter.settings, deadline);
    let input = p.model.input_width(d);
    let controls = safe.inputs.map(|c| super::row::rows(&c, input));
    Ok(Report::of_team(p.model.name(), d, controls, safe.objective, safe.outcome).wire())
}

/// Most agents a request of `mode` may send: a decentralized filter's work
/// and memory are linear in the team, so it takes fleets the coupled
/// program cannot.
fn agent_limit(config: &Config, mode: Mode) -> usize {
    match mode {
        Mode::Centralized => config.max_agents,
        Mode::Decentralized => config.max_fleet_agents,
    }
}

/// `POST /v1/control/safe-velocity`.
pub struct SafeVelocity;

impl super::UseCase for SafeVelocity {
    fn cost(config: &Config, req: &SafeVelocityRequest) -> Result<Cost, ServiceError> {
        let model = req.model.clone().unwrap_or_default();
        let layout = model.state();
        let Some(state) = (match layout {
            State::Poses => req.poses.as_ref(),
            _ => req.positions.as_ref(),
        }) else {
            return Ok(Cost::default());
        };
        if state.len() > agent_limit(config, req.mode) {
            // Validation names the agent limit before anything is built.
            return Ok(Cost::default());
        }
        // Pruning only under a single integrator's speed limit; the other
        // models are counted with every pair, an upper bound.
        let first_order = layout == State::Positions;
        let polygon = req
            .speed_polygon
            .clone()
            .filter(|_| first_order)
            .and_then(|rows| SpeedPolygon::new(rows).ok());
        let filter = filter_of(req, &model, polygon);
        let scene = CostScene {
            dim: state.first().map_or(2, |r| r.entries().len()),
            range: req.range,
            u_max: req.u_max.filter(|_| first_order),
            obstacles: req.obstacles.len(),
        };
        let (cost, size) = filter.cost_and_size(state, &scene, config.dense_max_nodes);
        let (pointer, advice) = if scene.u_max.is_none() && filter.speed_polygon.is_none() {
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
