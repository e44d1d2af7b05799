//! `POST /v1/control/step` over HTTP: state round trips, events, and the
//! errors a simulator can provoke.

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};

const STEP: &str = "/v1/control/step";

/// An independent FNV-1a 64 of a state, as the API documents it.
fn digest(links: &[[u64; 2]], estimator: Option<&[Vec<f64>]>) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
    };
    if !links.is_empty() {
        eat(b"links");
        for l in links {
            eat(&l[0].to_le_bytes());
            eat(&l[1].to_le_bytes());
        }
    }
    if let Some(e) = estimator {
        eat(b"estimator");
        for v in e.iter().flatten() {
            eat(&v.to_bits().to_le_bytes());
        }
    }
    format!("{h:016x}")
}

fn chain(n: usize, spacing: f64) -> Value {
    json!((0..n)
        .map(|i| [spacing * i as f64, 0.0])
        .collect::<Vec<_>>())
}

#[tokio::test]
async fn hybrid_state_round_trips_and_deletes_one_link_per_step() {
    let s = Server::start().await;
    // Five agents 0.45 m apart, range 1: links to the second neighbour too
    // (0.9 m), all beyond the add radius 0.8 and so asking to be deleted.
    let mut body = json!({
        "positions": chain(5, 0.45),
        "law": {"kind": "hybrid_links", "range": 1.0},
    });
    let r = s.post(STEP, &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("StepResponse", &r.json);
    let links = r.json["state"]["links"].as_array().unwrap().len();
    assert_eq!(
        links, 6,
        "4 neighbour links + 3 second-neighbour links, minus the one deleted"
    );
    let events = r.json["events"].as_array().unwrap();
    let deleted: Vec<&Value> = events.iter().filter(|e| e["type"] == "deleted").collect();
    let denied: Vec<&Value> = events.iter().filter(|e| e["type"] == "denied").collect();
    assert_eq!(deleted.len(), 1);
    assert_eq!(denied.len(), 2, "{events:?}");
    assert!(denied.iter().all(|e| e["reason"]
        .as_str()
        .unwrap()
        .contains("another deletion was granted")));
    // The next step, with the state sent back, deletes another.
    body["state"] = r.json["state"].clone();
    let r2 = s.post(STEP, &body).await;
    assert_eq!(r2.status, 200, "{}", r2.text);
    assert_eq!(r2.json["state"]["links"].as_array().unwrap().len(), 5);
    // A neighbour link of the chain is never deleted: it would disconnect.
    let mut state = r2.json["state"].clone();
    for _ in 0..3 {
        body["state"] = state;
        let r = s.post(STEP, &body).await;
        state = r.json["state"].clone();
        for e in r.json["events"].as_array().unwrap() {
            if e["type"] == "deleted" {
                let (i, j) = (
                    e["edge"][0].as_u64().unwrap(),
                    e["edge"][1].as_u64().unwrap(),
                );
                assert_eq!(j - i, 2, "deleted a chain link {e}");
            }
        }
    }
    assert_eq!(state["links"].as_array().unwrap().len(), 4);
}

#[tokio::test]
async fn an_edited_state_is_rejected_by_its_digest() {
    let s = Server::start().await;
    let mut body = json!({"positions": chain(4, 0.5), "law": {"kind": "edge_tension"}});
    let r = s.post(STEP, &body).await;
    let mut state = r.json["state"].clone();
    state["links"] = json!([[0, 1]]);
    body["state"] = state;
    let r = s.post(STEP, &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), vec!["/state/digest"]);
}

#[tokio::test]
async fn a_state_of_the_wrong_size_is_rejected() {
    let s = Server::start().await;
    let est: Vec<Vec<f64>> = vec![vec![0.5, -0.5]; 5];
    let body = json!({
        "positions": chain(3, 0.5),
        "law": {"kind": "lambda2_ascent", "range": 1.0},
        "state": {
            "estimator": {"y": est[0], "z1": est[1], "w1": est[2], "z2": est[3], "w2": est[4]},
            "digest": digest(&[], Some(&est)),
        },
    });
    let r = s.post(STEP, &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), vec!["/state/estimator"]);
    // Links out of range, with a valid digest.
    let body = json!({
        "positions": chain(3, 0.5),
        "law": "edge_tension",
        "state": {"links": [[0, 7]], "digest": digest(&[[0, 7]], None)},
    });
    let r = s.post(STEP, &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), vec!["/state/links/0"]);
}

#[tokio::test]
async fn the_estimator_state_advances_and_its_estimates_are_reported() {
    let s = Server::start().await;
    let mut body = json!({
        "positions": [[0.0, 0.0], [0.5, 0.1], [0.9, 0.5], [0.4, 0.8]],
        "law": {"kind": "lambda2_ascent", "range": 1.0, "gain": 0.0},
        "dt": 0.5,
    });
    let mut r = s.post(STEP, &body).await;
    for _ in 0..60 {
        body["state"] = r.json["state"].clone();
        r = s.post(STEP, &body).await;
        assert_eq!(r.status, 200, "{}", r.text);
    }
    assert_valid("StepResponse", &r.json);
    let est = &r.json["diagnostics"]["estimator"];
    let truth = est["lambda2_true"].as_f64().unwrap();
    assert!(est["max_error"].as_f64().unwrap() < 0.01 * truth, "{est}");
}

#[tokio::test]
async fn laws_missing_their_scene_are_422s_naming_the_field() {
    let s = Server::start().await;
    let cases = [
        (json!({"positions": chain(3, 1.0), "law": "goal"}), "/goal"),
        (
            json!({"positions": chain(3, 1.0), "law": "formation_distance"}),
            "/formation",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "formation_displacement", "formation": [[0, 0]]}),
            "/formation",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "hybrid_links"}),
            "/law",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "no_such_law"}),
            "/law",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": {"kind": "goal", "gain": -1}, "goal": [0, 0]}),
            "/law/gain",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": {"kind": "sum", "terms": ["consensus", {"kind": "tangent_cone", "band": 0}]}}),
            "/law/terms/1/band",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "consensus", "filter": {"nominal": "goal"}}),
            "/filter/nominal",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "consensus", "dt": 0}),
            "/dt",
        ),
        (
            json!({"positions": chain(3, 1.0), "law": "consensus", "graph": {"edges": [[0, 5]]}}),
            "/graph/edges/0",
        ),
    ];
    for (body, pointer) in cases {
        let r = s.post(STEP, &body).await;
        r.assert_problem(422);
        assert!(
            r.pointers().iter().any(|p| p.starts_with(pointer)),
            "{body}: {:?}",
            r.pointers()
        );
    }
}

#[tokio::test]
async fn unknown_law_fields_are_rejected() {
    let s = Server::start().await;
    let r = s
        .post(
            STEP,
            &json!({"positions": chain(3, 1.0), "law": {"kind": "consensus", "gian": 2}}),
        )
        .await;
    r.assert_problem(422);
    assert!(r.text.contains("gian"), "{}", r.text);
}

#[tokio::test]
async fn the_sdp_law_is_bounded_by_the_sdp_size_limit() {
    let config = connctl::config::Config {
        sdp_max_nodes: 4,
        ..connctl::config::Config::default()
    };
    let s = Server::with_config(config).await;
    let r = s
        .post(
            STEP,
            &json!({"positions": chain(6, 0.3), "law": {"kind": "lambda2_max", "range": 1.0}}),
        )
        .await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), vec!["/positions"]);
}

#[tokio::test]
async fn a_distance_formation_on_a_flexible_graph_says_which_edge_to_add() {
    let s = Server::start().await;
    let body: Value = serde_json::from_str(include_str!(
        "../../api/examples/step_formation_distance.request.json"
    ))
    .unwrap();
    let r = s.post(STEP, &body).await;
    assert_eq!(r.status, 200);
    let d = &r.json["diagnostics"];
    assert_eq!(d["warnings"].as_array().unwrap().len(), 1);
    let e = &d["suggested_edges"][0];
    // The square 0-1-2-3 needs one diagonal.
    let pair = (e[0].as_u64().unwrap(), e[1].as_u64().unwrap());
    assert!(pair == (0, 2) || pair == (1, 3), "{e}");
}

#[tokio::test]
async fn the_speed_limit_holds_for_every_law() {
    let s = Server::start().await;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/api/examples");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if !name.starts_with("step_") || !name.ends_with(".request.json") {
            continue;
        }
        let mut body: Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        body["u_max"] = json!(0.1);
        let r = s.post(STEP, &body).await;
        assert_eq!(r.status, 200, "{name}: {}", r.text);
        assert_eq!(r.json["status"], "ok", "{name}: {}", r.text);
        // u_max bounds the law's velocities; other models report them apart
        // from their own inputs.
        let velocities = if r.json["model"] == "single_integrator" {
            &r.json["controls"]
        } else {
            &r.json["velocities"]
        };
        for u in velocities.as_array().unwrap() {
            let v = u[0].as_f64().unwrap().hypot(u[1].as_f64().unwrap());
            assert!(v <= 0.1 * (1.0 + 1e-6), "{name}: speed {v}");
        }
    }
}
