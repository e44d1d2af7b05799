//! The strict contract: objects are objects, errors name fields (never Rust
//! types), null reads as absent, the speed limit holds exactly, one obstacle
//! rule everywhere, every vertex in a rigid component. Run through the
//! application layer, as every adapter runs it.

use connctl::app::{handle, ServiceError};
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

fn call(path: &str, body: Value) -> Result<Value, ServiceError> {
    let deadline = Deadline::after(std::time::Duration::from_secs(10));
    handle(
        path,
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .expect("an endpoint")
}

/// The one invalid field's pointer and detail.
fn refused(path: &str, body: Value) -> (String, String) {
    match call(path, body) {
        Err(ServiceError::Invalid(e)) => {
            assert_eq!(e.0.len(), 1, "one error: {e}");
            (e.0[0].pointer.clone(), e.0[0].detail.clone())
        }
        other => panic!("expected a 422, got {other:?}"),
    }
}

fn assert_no_type_name(detail: &str) {
    for word in [
        "struct",
        "Wire",
        "enum ",
        "Settings",
        "Workspace",
        "Obstacle",
    ] {
        assert!(!detail.contains(word), "internal type name in {detail:?}");
    }
}

const SV: &str = "/v1/control/safe-velocity";

#[test]
fn arrays_in_place_of_objects_are_refused_at_their_pointer() {
    let base = || json!({"positions": [[0, 0], [1, 0]], "nominal": [[0.1, 0], [0, 0]]});
    let cases = [
        ("workspace", json!([[-1.6, -1], [1.6, 1]]), "/workspace"),
        ("obstacles", json!([[[0.25, 0.3], 0.1]]), "/obstacles/0"),
        ("settings", json!([1e-8, 1e-8, 200]), "/settings"),
    ];
    for (field, value, pointer) in cases {
        let mut body = base();
        body[field] = value;
        let (p, detail) = refused(SV, body);
        assert_eq!(p, pointer, "{field}: {detail}");
        assert!(detail.contains("object"), "{detail}");
        assert_no_type_name(&detail);
    }
}

#[test]
fn nested_law_fields_are_strict_with_full_pointers() {
    let step = "/v1/control/step";
    let x = json!([[0, 0], [0.5, 0], [1.0, 0]]);
    let (p, d) = refused(
        step,
        json!({"positions": x, "law": {"kind": "lambda2_max", "range": 1, "settings": [1e-8, 1e-8]}}),
    );
    assert_eq!(p, "/law/settings");
    assert_no_type_name(&d);
    let (p, d) = refused(
        step,
        json!({"positions": x, "law": {"kind": "tangent_cone", "nominal": {"kind": "lambda2_barrier", "workspace": [[0, 0], [1, 1]]}}}),
    );
    assert_eq!(p, "/law/nominal/workspace");
    assert_no_type_name(&d);
    let (p, _) = refused(
        step,
        json!({"positions": x, "law": {"kind": "sum", "terms": ["consensus", {"kind": "goal", "gian": 1}]}}),
    );
    assert_eq!(p, "/law/terms/1/gian");
    // The barrier reads its nominal apart from its filter fields; the
    // nominal's errors keep their place under it.
    let (p, _) = refused(
        step,
        json!({"positions": x, "law": {"kind": "lambda2_barrier", "nominal": {"kind": "goal", "gian": 1}}}),
    );
    assert_eq!(p, "/law/nominal/gian");
    let (p, _) = refused(
        step,
        json!({"positions": x, "law": {"kind": "lambda2_barrier", "nominal": {"kind": "tangent_cone", "nominal": {"kind": "goal", "gian": 1}}}}),
    );
    assert_eq!(p, "/law/nominal/nominal/gian");
}

#[test]
fn null_members_read_as_absent_and_nulls_in_arrays_are_refused() {
    let ok = call(
        SV,
        json!({"positions": [[0, 0]], "nominal": [[0.1, 0]], "u_max": null, "workspace": null}),
    )
    .expect("null members are absent");
    let u = ok["controls"][0][0].as_f64().expect("a control");
    assert!((u - 0.1).abs() < 1e-6, "{ok}");
    let (p, _) = refused(SV, json!({"positions": [null], "nominal": [[0, 0]]}));
    assert_eq!(p, "/positions/0");
}

#[test]
fn relaxed_answers_keep_the_speed_limit_exactly() {
    // The case found by a real simulator: 4e-9 above u_max before.
    let out = call(
        SV,
        json!({"positions": [[1.7, 0], [0, 0]], "nominal": [[0.1, 0], [0, 0]], "u_max": 0.2,
               "workspace": {"min": [-1.6, -1], "max": [1.6, 1]}}),
    )
    .unwrap();
    assert_eq!(out["status"], "infeasible_relaxed");
    for u in out["controls"].as_array().unwrap() {
        let (a, b) = (u[0].as_f64().unwrap(), u[1].as_f64().unwrap());
        assert!(a.hypot(b) <= 0.2, "{a}, {b}");
    }
    // The box norm clamps each component.
    let out = call(
        SV,
        json!({"positions": [[1.7, 0], [0, 0]], "nominal": [[0.5, 0.5], [0, 0]], "u_max": 0.2,
               "speed_norm": "box", "workspace": {"min": [-1.6, -1], "max": [1.6, 1]}}),
    )
    .unwrap();
    for v in out["controls"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|u| u.as_array().unwrap())
    {
        assert!(v.as_f64().unwrap().abs() <= 0.2);
    }
}

#[test]
fn one_obstacle_rule_on_every_endpoint() {
    let point = json!([{"center": [2, 0], "radius": 0}]);
    let negative = json!([{"center": [2, 0], "radius": -0.1}]);
    let sv = |o: &Value| json!({"positions": [[0, 0]], "nominal": [[0.1, 0]], "obstacles": o});
    let step =
        |o: &Value| json!({"positions": [[0, 0]], "law": "obstacle_repulsion", "obstacles": o});
    assert!(call(SV, sv(&point)).is_ok());
    assert!(call("/v1/control/step", step(&point)).is_ok());
    assert_eq!(refused(SV, sv(&negative)).0, "/obstacles/0/radius");
    assert_eq!(
        refused("/v1/control/step", step(&negative)).0,
        "/obstacles/0/radius"
    );
}

#[test]
fn every_vertex_lies_in_a_rigid_component() {
    let r = call(
        "/v1/graph/rigidity",
        json!({"n": 4, "edges": [[0, 1], [0, 2], [1, 2]], "dim": 2}),
    )
    .unwrap();
    assert_eq!(r["rigid_components"], json!([[0, 1, 2], [3]]));
    let r = call("/v1/graph/rigidity", json!({"n": 1, "edges": [], "dim": 2})).unwrap();
    assert_eq!(r["rigid"], json!(true));
    assert_eq!(r["rigid_components"], json!([[0]]));
}

#[test]
fn a_workspace_must_be_wider_than_its_widest_agent_on_every_axis() {
    // Agents 0.3 m across (safety_distance), or 0.4 m (radii 0.2): a box
    // 0.35 m wide in x holds the first and not the second; 0.25 m neither.
    let x = json!([[0.1, 0.2], [0.2, 0.8]]);
    let body = |max_x: f64, width: Value| {
        let mut b = json!({"positions": x, "nominal": [[0, 0], [0, 0]],
            "workspace": {"min": [0.0, 0.0], "max": [max_x, 1.0]}});
        for (k, v) in width.as_object().unwrap() {
            b[k] = v.clone();
        }
        b
    };
    let by_distance = json!({"safety_distance": 0.3});
    let by_radii = json!({"radii": [0.2, 0.2]});
    assert!(call(SV, body(0.35, by_distance.clone())).is_ok());
    for (max_x, width) in [(0.25, by_distance), (0.35, by_radii.clone())] {
        let (p, d) = refused(SV, body(max_x, width.clone()));
        assert_eq!(p, "/workspace/max/0", "{width}: {d}");
        assert!(d.contains("wider than the agents"), "{d}");
    }
    assert!(call(SV, body(0.45, by_radii)).is_ok());
}

#[test]
fn the_filter_checks_what_depends_on_the_team_at_each_field() {
    // Two agents in the plane: one radius each, a 2-D workspace, kept
    // edges between two distinct agents of the two.
    let base = || json!({"positions": [[0, 0], [1, 0]], "nominal": [[0, 0], [0, 0]], "range": 2.0});
    let cases = [
        ("radii", json!([0.1, 0.1, 0.1]), "/radii", "one per agent"),
        (
            "workspace",
            json!({"min": [-5, -5, -5], "max": [5, 5, 5]}),
            "/workspace/min",
            "the team is 2-D",
        ),
        (
            "keep_edges",
            json!([[0, 5]]),
            "/keep_edges/0",
            "distinct agents",
        ),
        (
            "keep_edges",
            json!([[5, 0]]),
            "/keep_edges/0",
            "distinct agents",
        ),
        (
            "keep_edges",
            json!([[1, 1]]),
            "/keep_edges/0",
            "distinct agents",
        ),
    ];
    for (field, value, pointer, says) in cases {
        let mut body = base();
        body[field] = value.clone();
        let (p, d) = refused(SV, body);
        assert_eq!(p, pointer, "{field} = {value}: {d}");
        assert!(d.contains(says), "{d}");
    }
    let mut fits = base();
    fits["radii"] = json!([0.1, 0.1]);
    fits["keep_edges"] = json!([[0, 1]]);
    assert!(call(SV, fits).is_ok());
}

#[test]
fn the_deadlock_rule_is_checked_at_its_fields_and_turns_a_standoff() {
    let step = "/v1/control/step";
    // Two agents head on, 0.3 m apart, each pulled to the other's place.
    let body = |deadlock: Value| {
        json!({"positions": [[-0.15, 0], [0.15, 0]], "goal": [[0.15, 0], [-0.15, 0]],
               "law": "goal", "u_max": 0.5, "filter": {"safety_distance": 0.2, "deadlock": deadlock}})
    };
    for (rule, pointer) in [
        (
            json!({"rule": "keep_right", "gain": 0}),
            "/filter/deadlock/gain",
        ),
        (
            json!({"rule": "keep_right", "reach": 0.5}),
            "/filter/deadlock/reach",
        ),
        (
            json!({"rule": "keep_right", "gain": 1e300}),
            "/filter/deadlock/gain",
        ),
    ] {
        let (p, d) = refused(step, body(rule.clone()));
        assert_eq!(p, pointer, "{rule}: {d}");
    }
    for rule in [
        json!({"rule": "keep_left"}),
        json!({"rule": "keep_right", "speed": 1}),
    ] {
        let (p, d) = refused(step, body(rule.clone()));
        assert!(p.starts_with("/filter/deadlock"), "{rule}: {p} {d}");
        assert_no_type_name(&d);
    }
    let plain = call(step, body(Value::Null)).unwrap();
    let turned = call(step, body(json!({"rule": "keep_right"}))).unwrap();
    let v = |r: &Value, i: usize, k: usize| r["controls"][i][k].as_f64().unwrap();
    // Without the rule the answer keeps the symmetry: no sideways motion.
    assert!(
        v(&plain, 0, 1).abs() < 1e-9 && v(&plain, 1, 1).abs() < 1e-9,
        "{plain}"
    );
    // With it each agent moves to its own right: agent 0 (heading +x) to
    // -y, agent 1 (heading -x) to +y.
    assert!(
        v(&turned, 0, 1) < -1e-3 && v(&turned, 1, 1) > 1e-3,
        "{turned}"
    );
}
