//! The team's world as `control/step` and scenario documents spell it: the
//! goal, formation, obstacles and graph rule, and the validated law and
//! filter around them ([`controller_parts`]).

use serde::Deserialize;

use super::common::{rows_of, vector};
use super::graph_input::{edges_of, EdgeWire};
use super::obstacle_wire::{obstacles_of, ObstacleWire};
use super::row::Row;
use crate::config::Config;
use crate::control::filter::Filter;
use crate::control::laws::LawSpec;
use crate::control::model::Model;
use crate::control::period::team_law;
use crate::control::{Controller, GraphRule, Law, Scene, P3};
use crate::graph::{Graph, GraphLimits};
use crate::validate::{check_finite, Invalids, MAX_COORD};

/// The graph the task laws use: explicit edges, or a disk graph.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraphRuleWire {
    /// Explicit edges (directed [i, j]: i uses j).
    pub edges: Option<Vec<EdgeWire>>,
    /// Edge weights, parallel to `edges` (default 1).
    pub weights: Option<Vec<f64>>,
    /// Whether `edges` are directed.
    #[serde(default)]
    pub directed: bool,
    /// The disk graph of this radius (m), rebuilt from positions.
    pub communication_radius: Option<f64>,
}

/// The goal on the wire: one point for the team, or one per agent.
#[derive(Debug, Clone, PartialEq, serde::Serialize, Deserialize)]
#[serde(untagged)]
pub enum GoalWire {
    /// Every agent's (or the centroid's) goal.
    One(Vec<f64>),
    /// Agent i's goal is the i-th point.
    Each(Vec<Row>),
}

/// The scene fields shared by `/v1/control/step` and scenarios.
#[derive(Debug, Clone, Default)]
pub struct SceneWire {
    /// The goal: one point, or one per agent.
    pub goal: Option<GoalWire>,
    /// The target shape, one point per agent.
    pub formation: Option<Vec<Row>>,
    /// Obstacles (radius 0: points), optionally moving.
    pub obstacles: Vec<ObstacleWire>,
    /// The graph the task laws use (absent: complete).
    pub graph: Option<GraphRuleWire>,
    /// Speed limit (m/s).
    pub u_max: Option<f64>,
}

impl SceneWire {
    /// Validates the scene for `n` agents of a `dim`-D team (pointers at
    /// the request's top level).
    pub fn build(self, errs: &mut Invalids, n: usize, dim: usize, config: &Config) -> Scene {
        let why = format!("the team is {dim}-D");
        let (goal, goals) = match self.goal {
            None => (None, None),
            Some(GoalWire::One(g)) => (Some(vector(errs, "/goal", &g, dim, &why)), None),
            Some(GoalWire::Each(gs)) => {
                if gs.len() != n {
                    errs.push(
                        "/goal",
                        format!(
                            "has {} points; give one for the team or one per agent ({n})",
                            gs.len()
                        ),
                    );
                }
                let gs = rows_of(errs, "/goal", &gs, dim, &why);
                let m = gs.len().max(1) as f64;
                let c = gs
                    .iter()
                    .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, m));
                (Some(c), (gs.len() == n).then_some(gs))
            }
        };
        let formation = self
            .formation
            .as_ref()
            .map(|f| rows_of(errs, "/formation", f, dim, &why));
        let obstacles = obstacles_of(errs, &self.obstacles, dim);
        if let Some(u) = self.u_max {
            check_finite(errs, || "/u_max".into(), u, MAX_COORD);
            if u <= 0.0 {
                errs.push("/u_max", format!("must be positive, got {u}"));
            }
        }
        let graph = match self.graph {
            None => GraphRule::Complete,
            Some(g) => match (edges_of(g.edges), g.communication_radius) {
                (Some(_), Some(_)) => {
                    errs.push("/graph", "give `edges` or `communication_radius`, not both");
                    GraphRule::Complete
                }
                (Some(edges), None) => {
                    let limits = GraphLimits {
                        max_nodes: config.max_agents,
                        max_edges: config.graph.max_edges,
                    };
                    match Graph::new(n, edges, g.weights, g.directed, &limits) {
                        Ok(graph) => GraphRule::Edges(graph),
                        Err(e) => {
                            errs.0.extend(e.prefixed("/graph").0);
                            GraphRule::Complete
                        }
                    }
                }
                (None, Some(r)) => {
                    check_finite(errs, || "/graph/communication_radius".into(), r, MAX_COORD);
                    if r <= 0.0 {
                        errs.push(
                            "/graph/communication_radius",
                            format!("must be positive, got {r}"),
                        );
                    }
                    if g.weights.is_some() || g.directed {
                        errs.push(
                            "/graph",
                            "a communication_radius graph is undirected with unit weights",
                        );
                    }
                    GraphRule::Radius(r)
                }
                (None, None) => {
                    errs.push("/graph", "give `edges` or `communication_radius`");
                    GraphRule::Complete
                }
            },
        };
        Scene {
            dim,
            graph,
            goal,
            goals,
            formation,
            obstacles,
            u_max: self.u_max,
        }
    }
}

/// A validated law, the request-level filter to wrap around it, and the
/// controller of the filtered law in its scene.
pub struct Parts {
    /// The validated law, before the filter.
    pub law: Law,
    /// The request-level filter.
    pub filter: Option<Filter>,
    /// The controller of the filtered law in its scene.
    pub controller: Controller,
}

/// Checks a law against the team size limits and its scene and returns its
/// controller; pointers that Controller::new puts at `/law` are moved to
/// `at`, the scene's (`/goal`, `/formation`, `/positions`, ...) get
/// `scene_at` in front.
pub fn check_law(
    config: &Config,
    errs: &mut Invalids,
    n: usize,
    law: &Law,
    scene: &Scene,
    at: &str,
    scene_at: &str,
) -> Option<Controller> {
    law.visit(&mut |l: &Law| {
        let limit = l.behaviour().agent_limit(config);
        if let Some((name, max)) = limit.filter(|&(_, max)| n > max) {
            errs.push(
                format!("{scene_at}/positions"),
                format!("{} allows at most {max} agents ({name}), got {n}", l.kind()),
            );
        }
    });
    match Controller::new(law.clone(), scene.clone(), n) {
        Ok(c) => Some(c),
        Err(e) => {
            for mut i in e.0 {
                i.pointer = match i.pointer.strip_prefix("/law") {
                    Some(rest) => format!("{at}{rest}"),
                    None => format!("{scene_at}{}", i.pointer),
                };
                errs.push(i.pointer, i.detail);
            }
            None
        }
    }
}

/// Validates the agents, the law, the request-level filter and the scene
/// for a `dim`-D team of `model` at `positions` (where the law runs); the
/// controller runs [`team_law`].
#[allow(clippy::too_many_arguments)]
pub fn controller_parts(
    config: &Config,
    errs: &mut Invalids,
    positions: &[P3],
    dim: usize,
    spec: LawSpec,
    filter: Option<Filter>,
    model: &Model,
    scene: SceneWire,
) -> Option<Parts> {
    let n = positions.len();
    if n == 0 {
        errs.push("/positions", "needs at least one agent");
    }
    if n > config.max_agents {
        errs.push(
            "/positions",
            format!("{n} agents exceed the limit of {}", config.max_agents),
        );
    }
    let law = spec.validated("/law", errs);
    if let Some(f) = &filter {
        f.validate("/filter", errs);
    }
    let scene = scene.build(errs, n, dim, config);
    if let Some(f) = &filter {
        f.require("/filter", &scene, n, errs);
    }
    if !errs.is_empty() {
        return None;
    }
    let wrapped = team_law(model, law.clone(), filter.as_ref());
    let controller = check_law(config, errs, n, &wrapped, &scene, "/law", "")?;
    errs.is_empty().then_some(Parts {
        law,
        filter,
        controller,
    })
}

/// A model's filter: the model says which rows it cannot keep.
pub fn check_model_filter(errs: &mut Invalids, model: &Model, filter: Option<&Filter>, at: &str) {
    if let Some(why) = filter.and_then(|f| model.refuses(f)) {
        errs.push(at, why);
    }
}
