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

use super::common::{optional_positive, positive, rows_of, vector};
use super::filter_report::{Report, SafeVelocityResponse};
use super::graph_input::{edges_of, EdgeWire, MAX_COORD};
use super::model_wire::{prepare, StateRows, Team as Prepared};
use super::obstacle_wire::{obstacles_of, ObstacleWire};
use super::row::Row as WireRow;
use super::ServiceError;
use crate::config::Config;
use crate::control::filter::Workspace;
use crate::control::model::{Body, Model, State};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::crowding::Crowding;
use crate::optimize::decentralized::Mode;
use crate::optimize::double_integrator as di;
use crate::optimize::qp_cost::{QpShape, QpSize};
use crate::optimize::rows::{self as sv, Barrier, SpeedNorm};
use crate::optimize::speed_polygon::SpeedPolygon;
use crate::optimize::team::{Team, P3};
use crate::optimize::Settings;
use crate::validate::{check_finite, Invalids};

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

/// A validated request, ready to solve: the model, the rows' parameters
/// and the team's state, the nominal inputs.
struct Filter {
    model: Model,
    team: Team,
    body: Body,
    nominal: Vec<P3>,
}

fn validate(config: &Config, req: SafeVelocityRequest) -> Result<(Filter, Settings), ServiceError> {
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
    } = prepare(
        &mut errs,
        Some(&model),
        StateRows {
            positions: req.positions.as_deref().map(|r| ("/positions", r)),
            poses: req.poses.as_deref().map(|r| ("/poses", r)),
            velocities: req.velocities.as_deref().map(|r| ("/velocities", r)),
        },
    );
    let n = body.x.len();
    if n > config.max_agents {
        errs.push(
            if layout == State::Poses {
                "/poses"
            } else {
                "/positions"
            },
            format!("{n} agents exceed the limit of {}", config.max_agents),
        );
    }
    let input = model.input_width(d);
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
    let nominal = rows_of(&mut errs, "/nominal", &req.nominal, input, &what);
    let radii = match (&req.radii, req.safety_distance) {
        (Some(_), Some(_)) => {
            errs.push("/radii", "give radii or safety_distance, not both");
            vec![0.0; n]
        }
        (Some(r), None) => {
            if r.len() != n {
                errs.push(
                    "/radii",
                    format!("has {} entries, expected one per agent ({n})", r.len()),
                );
            }
            for (i, &x) in r.iter().enumerate() {
                positive(&mut errs, &format!("/radii/{i}"), x);
            }
            r.clone()
        }
        (None, ds) => {
            let ds = ds.unwrap_or(sv::DEFAULT_SAFETY_DISTANCE);
            positive(&mut errs, "/safety_distance", ds);
            vec![ds / 2.0; n]
        }
    };
    let (gamma_default, barrier_default) = match &model {
        Model::DoubleIntegrator(m) => {
            if let (Some(_), Some(_)) = (m.gamma, req.gamma) {
                errs.push("/model/gamma", "give gamma once: in the model or beside it");
            }
            if m.velocity_gain.is_some() {
                errs.push(
                    "/model/velocity_gain",
                    "is the tracking layer of control/step and scenarios; the nominal here is already an acceleration",
                );
            }
            (m.gamma.unwrap_or(di::DEFAULT_GAMMA), di::DEFAULT_BARRIER)
        }
        _ => (sv::DEFAULT_GAMMA, Barrier::Cubic),
    };
    let gamma = req.gamma.unwrap_or(gamma_default);
    positive(&mut errs, "/gamma", gamma);
    let obstacles = obstacles_of(&mut errs, &req.obstacles, d);
    let workspace = req.workspace.as_ref().map(|w| {
        let why = format!("the team is {d}-D");
        let lo = vector(&mut errs, "/workspace/min", &w.min, d, &why);
        let hi = vector(&mut errs, "/workspace/max", &w.max, d, &why);
        let widest = 2.0 * radii.iter().copied().fold(0.0, f64::max);
        for k in 0..d {
            if hi[k] - lo[k] <= widest {
                errs.push(
                    format!("/workspace/max/{k}"),
                    "the workspace must be wider than the agents",
                );
            }
        }
        (lo, hi)
    });
    positive(&mut errs, "/wall_gain_factor", req.wall_gain_factor);
    check_finite(
        &mut errs,
        || "/vertical_scale".into(),
        req.vertical_scale,
        MAX_COORD,
    );
    if req.vertical_scale < 1.0 {
        errs.push(
            "/vertical_scale",
            format!("must be at least 1, got {}", req.vertical_scale),
        );
    }
    let keep = edges_of(Some(req.keep_edges.clone())).unwrap_or_default();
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
    let speed_polygon = req.speed_polygon.clone().and_then(|rows| {
        if layout != State::Positions || d != 2 {
            errs.push(
                "/speed_polygon",
                format!(
                    "bounds the velocities of single integrators in the plane; this team is {d}-D {}",
                    model.name()
                ),
            );
            return None;
        }
        SpeedPolygon::new(rows)
            .map_err(|why| errs.push("/speed_polygon", why))
            .ok()
    });
    let team = Team {
        dim: d,
        positions: body.x.clone(),
        nominal: nominal.clone(),
        radii,
        gamma,
        barrier: req.barrier.unwrap_or(barrier_default),
        obstacles,
        workspace,
        wall_gain_factor: req.wall_gain_factor,
        vertical_scale: req.vertical_scale,
        u_max: req.u_max,
        speed_norm: req.speed_norm,
        speed_polygon,
        speed_bound: None,
        keep_edges: keep,
        range: req.range,
        min_lambda2: req.min_lambda2,
        mode: req.mode,
    };
    match model.speed_limit() {
        Ok(()) => optional_positive(&mut errs, "/u_max", req.u_max),
        Err(instead) => absent(&mut errs, "/u_max", &req.u_max, &model, instead),
    }
    if layout == State::PositionsAndVelocities
        && (!team.keep_edges.is_empty() || team.min_lambda2.is_some())
    {
        errs.push(
            if team.min_lambda2.is_some() { "/min_lambda2" } else { "/keep_edges" },
            "kept edges and the lambda_2 barrier are first-order rows: filter velocities (a single-integrator or unicycle team), not accelerations",
        );
    }
    let filter = Filter {
        model,
        team,
        body,
        nominal,
    };
    errs.into_result()?;
    Ok((filter, req.settings))
}

/// The safe-velocity endpoint without HTTP.
pub fn safe_velocity_response(
    config: &Config,
    req: SafeVelocityRequest,
    deadline: &Deadline,
) -> Result<SafeVelocityResponse, ServiceError> {
    let (f, settings) = validate(config, req)?;
    let d = f.team.dim;
    let input = f.model.input_width(d);
    let safe = f
        .model
        .filter(f.team, &f.body, &f.nominal, &settings, deadline);
    let controls = safe.inputs.map(|c| super::row::rows(&c, input));
    Ok(Report::of_team(f.model.name(), d, controls, safe.objective, safe.outcome).wire())
}

/// `POST /v1/control/safe-velocity`.
pub struct SafeVelocity;

impl super::UseCase for SafeVelocity {
    fn cost(config: &Config, req: &SafeVelocityRequest) -> Result<Cost, ServiceError> {
        let layout = req.model.as_ref().map_or(State::Positions, |m| m.state());
        let Some(state) = (match layout {
            State::Poses => req.poses.as_ref(),
            _ => req.positions.as_ref(),
        }) else {
            return Ok(Cost::default());
        };
        if state.len() > config.max_agents {
            // Validation names the agent limit before anything is built.
            return Ok(Cost::default());
        }
        let widest = match (&req.radii, req.safety_distance) {
            (Some(r), _) => {
                2.0 * r
                    .iter()
                    .copied()
                    .filter(|x| x.is_finite())
                    .fold(0.0, f64::max)
            }
            (None, ds) => ds.unwrap_or(sv::DEFAULT_SAFETY_DISTANCE),
        };
        // Pruning only under a single integrator's speed limit; the other
        // models are counted with every pair, an upper bound. A speed
        // polygon prunes at its farthest vertex, as a disc of that radius.
        let polygon = req
            .speed_polygon
            .clone()
            .and_then(|rows| SpeedPolygon::new(rows).ok());
        let polygon_rows = polygon.as_ref().map_or(0, |p| p.rows().len());
        let (u_max, speed_norm) = match (req.u_max, polygon) {
            _ if layout != State::Positions => (None, req.speed_norm),
            (None, Some(p)) => (Some(p.radius()), SpeedNorm::Euclidean),
            (u, _) => (u, req.speed_norm),
        };
        let shape = QpShape {
            safety_distance: widest,
            gamma: req.gamma.unwrap_or(sv::DEFAULT_GAMMA),
            barrier: req.barrier.unwrap_or_default(),
            u_max,
            polygon_rows,
            speed_norm,
            obstacles: req.obstacles.len(),
            workspace: req.workspace.is_some(),
            keep_edges: req.keep_edges.len(),
        };
        let size = QpSize::of(state, &shape);
        let mut cost = size.cost();
        if let (Some(_), Some(r)) = (req.min_lambda2, req.range) {
            let edges = Crowding::of(state, r).pairs;
            cost = cost.and(crate::spectral::cost::fiedler(
                state.len(),
                edges,
                config.dense_max_nodes,
            ));
        }
        let (pointer, advice) = if u_max.is_none() {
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
