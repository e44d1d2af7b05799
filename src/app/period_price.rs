//! What one control period of a law costs, admitted against the limits: a
//! step's price, and each period's of a run.

use super::scene_wire::GraphRuleWire;
use super::ServiceError;
use crate::config::Config;
use crate::control::laws::CostScene;
use crate::control::{Law, P3};
use crate::cost::{human_count, Cost};
use crate::graph::crowding::Crowding;

/// Bytes per edge of a task graph rebuilt each step (edge list, weights,
/// adjacency in both directions).
const GRAPH_EDGE_BYTES: f64 = 256.0;

/// Edges of the task graph at `x` under the wire rule (absent: complete).
pub fn task_graph_edges(x: &[P3], rule: Option<&GraphRuleWire>) -> f64 {
    match rule {
        Some(GraphRuleWire { edges: Some(e), .. }) => e.len() as f64,
        Some(GraphRuleWire {
            communication_radius: Some(r),
            ..
        }) => Crowding::of(x, *r).pairs,
        _ => Crowding::all(x.len()).pairs,
    }
}

/// What one step of `law` costs at `x`, with a task graph of `graph_edges`
/// edges, admitted against the configured limits (a 422 at `at`, the
/// positions' pointer, that names the law and how to make the step smaller).
pub fn admit_step(
    config: &Config,
    at: &str,
    x: &[P3],
    law: &Law,
    scene: &CostScene,
    graph_edges: f64,
) -> Result<Cost, ServiceError> {
    super::admit(
        config,
        step_price(config, x, law, scene, graph_edges),
        at,
        format!(
            "one step of {} over {} agents and a task graph of {} edges",
            law.kind(),
            x.len(),
            human_count(graph_edges)
        ),
        "give fewer agents, a smaller communication radius, or a u_max that lets distant pairs be pruned",
    )
}

/// One step of `law` at `x` with a task graph of `graph_edges` edges.
pub fn step_price(
    config: &Config,
    x: &[P3],
    law: &Law,
    scene: &CostScene,
    graph_edges: f64,
) -> Cost {
    law.cost(x, scene, config)
        .and(Cost::memory(GRAPH_EDGE_BYTES * graph_edges))
}
