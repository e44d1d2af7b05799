//! Every law refuses out-of-range parameters with a 422 at the parameter's
//! pointer, refuses a scene that lacks what it needs (a range, two agents,
//! a team within its agent limit), and accepts its documented defaults (a
//! bare kind name).

use connctl::app::{handle, ServiceError};
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

fn step(law: Value) -> Result<Value, ServiceError> {
    let mut body = in_radius(three(), law);
    body["goal"] = json!([2, 0]);
    body["formation"] = json!([[0, 0], [0.5, 0], [1, 0]]);
    step_in(&Config::default(), body)
}

fn three() -> Value {
    json!([[0, 0], [0.5, 0], [1.0, 0.2]])
}

fn step_in(config: &Config, body: Value) -> Result<Value, ServiceError> {
    let deadline = Deadline::after(std::time::Duration::from_secs(10));
    handle(
        "/v1/control/step",
        body.to_string().as_bytes(),
        config,
        &deadline,
    )
    .unwrap()
}

/// A step request: `law` on `positions` with a 1 m communication radius.
fn in_radius(positions: Value, law: Value) -> Value {
    json!({"positions": positions, "law": law, "graph": {"communication_radius": 1.0}})
}

/// The detail of the 422 at `pointer`, or a panic naming what came instead.
fn refusal(out: Result<Value, ServiceError>, pointer: &str, what: &str) -> String {
    match out {
        Err(ServiceError::Invalid(e)) => {
            e.0.iter()
                .find(|i| i.pointer == pointer)
                .unwrap_or_else(|| panic!("{what}: no 422 at {pointer}: {e}"))
                .detail
                .clone()
        }
        other => panic!("{what}: expected a 422 at {pointer}, got {other:?}"),
    }
}

/// The laws that act on the proximity graph at a range.
const RANGED: [&str; 5] = [
    "connectivity_potential",
    "hybrid_links",
    "lambda2_ascent",
    "lambda2_barrier",
    "lambda2_max",
];

#[test]
fn a_ranged_law_needs_a_range_from_itself_or_the_scene() {
    let two = json!([[0, 0], [0.5, 0]]);
    let edges = json!({"edges": [[0, 1]]});
    for kind in RANGED {
        let bare = json!({"positions": two, "law": kind, "graph": edges, "goal": [1, 0]});
        let detail = refusal(step_in(&Config::default(), bare), "/law", kind);
        assert!(detail.contains("range"), "{kind}: {detail}");
        // Its own range is enough on a graph without a radius.
        let own = json!({"positions": two, "law": {"kind": kind, "range": 1.0}, "graph": edges, "goal": [1, 0]});
        let out = step_in(&Config::default(), own).unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(out["status"], "ok", "{kind}: {out}");
    }
}

#[test]
fn laws_between_agents_need_two_of_them() {
    for kind in RANGED.iter().chain(&["cyclic_pursuit"]) {
        let one = in_radius(json!([[0, 0]]), json!(kind));
        let detail = refusal(step_in(&Config::default(), one), "/positions", kind);
        assert!(detail.contains("two agents"), "{kind}: {detail}");
    }
}

#[test]
fn a_law_is_refused_without_the_scene_part_it_needs() {
    let cases = [
        (json!("formation_displacement"), "/formation"),
        (json!("formation_distance"), "/formation"),
        (
            json!({"kind": "edge_tension", "formation": true}),
            "/formation",
        ),
        (json!("goal"), "/goal"),
    ];
    for (law, pointer) in cases {
        let body = in_radius(three(), law.clone());
        refusal(step_in(&Config::default(), body), pointer, &law.to_string());
    }
    // Without its formation flag, edge_tension needs none.
    let plain = in_radius(three(), json!("edge_tension"));
    assert!(step_in(&Config::default(), plain).is_ok());
}

#[test]
fn a_team_above_a_laws_agent_limit_is_refused_with_the_limits_name() {
    let config = Config {
        sdp_max_nodes: 3,
        dense_max_nodes: 3,
        ..Config::default()
    };
    let team = |n: usize| -> Value { (0..n).map(|i| json!([0.4 * i as f64, 0])).collect() };
    for (kind, limit) in [
        ("lambda2_max", "sdp_max_nodes"),
        ("connectivity_potential", "dense_max_nodes"),
    ] {
        let body = |n| in_radius(team(n), json!(kind));
        let at = step_in(&config, body(3)).unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(at["status"], "ok", "{kind}: {at}");
        let detail = refusal(step_in(&config, body(4)), "/positions", kind);
        assert!(
            detail.contains(limit) && detail.contains("at most 3"),
            "{kind}: {detail}"
        );
    }
    // A law without a limit is not held to them.
    let consensus = in_radius(team(4), json!("consensus"));
    assert!(step_in(&config, consensus).is_ok());
}

#[test]
fn out_of_range_parameters_are_refused_at_their_pointer() {
    let cases = [
        (json!({"kind": "consensus", "gain": -1}), "/law/gain"),
        (json!({"kind": "cyclic_pursuit", "gain": -0.5}), "/law/gain"),
        (
            json!({"kind": "formation_displacement", "gain": -2}),
            "/law/gain",
        ),
        (
            json!({"kind": "formation_distance", "gain": -2}),
            "/law/gain",
        ),
        (json!({"kind": "goal", "gain": -1}), "/law/gain"),
        (json!({"kind": "goal", "mode": "reach"}), "/law/distance"),
        (
            json!({"kind": "goal", "mode": "reach", "distance": 0}),
            "/law/distance",
        ),
        (
            json!({"kind": "goal", "mode": "leader", "leader": 3}),
            "/law",
        ),
        (json!({"kind": "goal", "distance": -1}), "/law/distance"),
        (
            json!({"kind": "obstacle_repulsion", "gain": -1}),
            "/law/gain",
        ),
        (
            json!({"kind": "obstacle_repulsion", "influence": 0}),
            "/law/influence",
        ),
        (json!({"kind": "tangent_cone", "band": -0.1}), "/law/band"),
        (json!({"kind": "lambda2_barrier", "gamma": 0}), "/law/gamma"),
        (
            json!({"kind": "lambda2_barrier", "min_lambda2": -1}),
            "/law/min_lambda2",
        ),
        (
            json!({"kind": "lambda2_barrier", "safety_distance": -1}),
            "/law/safety_distance",
        ),
        (json!({"kind": "lambda2_max", "tau": 0}), "/law/tau"),
        (
            json!({"kind": "lambda2_max", "trust_region": -1}),
            "/law/trust_region",
        ),
        (
            json!({"kind": "lambda2_max", "settings": {"max_iter": 0}}),
            "/law/settings/max_iter",
        ),
        (json!({"kind": "lambda2_ascent", "k2": 0}), "/law/k2"),
        (
            json!({"kind": "lambda2_ascent", "epsilon": -1}),
            "/law/epsilon",
        ),
        (json!({"kind": "lambda2_ascent", "sigma": 0}), "/law/sigma"),
        (
            json!({"kind": "edge_tension", "epsilon": 1.5, "delta": 1}),
            "/law/epsilon",
        ),
        (json!({"kind": "edge_tension", "gain": -1}), "/law/gain"),
        (
            json!({"kind": "connectivity_potential", "gain": -1}),
            "/law/gain",
        ),
        (
            json!({"kind": "connectivity_potential", "range": 0}),
            "/law/range",
        ),
        (
            json!({"kind": "hybrid_links", "range": 1, "add_radius": 1.2}),
            "/law/add_radius",
        ),
        (json!({"kind": "hybrid_links", "gain": -1}), "/law/gain"),
        (json!({"kind": "sum", "terms": []}), "/law/terms"),
        (
            json!({"kind": "sum", "terms": [{"kind": "consensus", "gain": -1}]}),
            "/law/terms/0/gain",
        ),
        (
            json!({"kind": "tangent_cone", "nominal": {"kind": "goal", "gain": -1}}),
            "/law/nominal/gain",
        ),
    ];
    for (law, pointer) in cases {
        refusal(step(law.clone()), pointer, &law.to_string());
    }
}

#[test]
fn a_nonnegative_parameter_may_be_zero() {
    // A zero gain switches its term off; a zero threshold is the plain
    // connectivity condition lambda_2 > 0.
    let mut cases: Vec<Value> = [
        "connectivity_potential",
        "consensus",
        "cyclic_pursuit",
        "edge_tension",
        "formation_displacement",
        "formation_distance",
        "goal",
        "hybrid_links",
        "lambda2_ascent",
        "obstacle_repulsion",
    ]
    .iter()
    .map(|k| json!({"kind": k, "gain": 0}))
    .collect();
    cases.push(json!({"kind": "lambda2_ascent", "epsilon": 0}));
    for law in cases {
        let out = step(law.clone()).unwrap_or_else(|e| panic!("{law}: {e}"));
        assert_eq!(out["status"], "ok", "{law}: {out}");
    }
}

#[test]
fn every_law_named_bare_takes_its_defaults() {
    // A bare name means the law object with every parameter at its default:
    // both answer, with the same controls, one finite pair per agent.
    for kind in connctl::control::KINDS.iter().filter(|&&k| k != "sum") {
        let bare = step(json!(kind)).unwrap_or_else(|e| panic!("{kind}: {e}"));
        let object = step(json!({"kind": kind})).unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!(bare["status"], "ok", "{kind}: {bare}");
        let controls = bare["controls"].as_array().expect("controls");
        assert_eq!(controls.len(), 3, "{kind}: {bare}");
        assert!(
            controls
                .iter()
                .flat_map(|c| c.as_array().unwrap())
                .all(|v| v.as_f64().is_some_and(f64::is_finite)),
            "{kind}: {bare}"
        );
        assert_eq!(bare["controls"], object["controls"], "{kind}");
    }
}
