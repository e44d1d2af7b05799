//! `POST /v1/graph/rigidity` over a real socket, and its rejections.

use crate::common::{assert_valid, Server};
use serde_json::json;

const PATH: &str = "/v1/graph/rigidity";
const FIG1: &str = "[[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]]";

#[tokio::test]
async fn problem_set_graph_over_http() {
    let s = Server::start().await;
    let r = s
        .post_raw(PATH, &format!(r#"{{"n": 5, "edges": {FIG1}}}"#))
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["rank"], 6);
    assert_eq!(r.json["max_rank"], 7);
    assert_eq!(r.json["rigid"], false);
    assert_eq!(r.json["infinitesimally_rigid"], serde_json::Value::Null);
    assert_eq!(r.json["method"], "pebble_game");
    assert_eq!(r.json["suggested_edges"].as_array().unwrap().len(), 1);
    assert_eq!(r.json["augmentation"]["complete"], true);
    // Adding the problem set's edge (1, 4) makes it rigid.
    let r = s
        .post_raw(
            PATH,
            &format!(
                r#"{{"n": 5, "edges": {}, [0, 3]]}}"#,
                &FIG1[..FIG1.len() - 1]
            ),
        )
        .await;
    assert_eq!(r.json["rigid"], true, "{}", r.text);
    assert_eq!(r.json["minimally_rigid"], true);
    assert_eq!(r.json["suggested_edges"], json!([]));
}

#[tokio::test]
async fn positions_ranges_and_3d() {
    let s = Server::start().await;
    let p = json!([[0, 0], [1, 0], [2, 0.5], [1, 1], [0, 1.2]]);
    let body = json!({"n": 5, "edges": serde_json::from_str::<serde_json::Value>(FIG1).unwrap(), "positions": p, "max_length": 1.0});
    let r = s.post(PATH, &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["augmentation"]["complete"], false);
    assert_eq!(r.json["augmentation"]["deficit"], 1);
    let tet: Vec<[usize; 2]> = vec![[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]];
    let r = s.post(PATH, &json!({"n": 4, "edges": tet, "dim": 3})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["minimally_rigid"], true);
    assert_eq!(r.json["rigid_components"], json!([[0, 1, 2, 3]]));
    assert_eq!(r.json["method"], "generic_rank_mod_p");
}

#[tokio::test]
async fn rigidity_rejections_name_the_field() {
    let s = Server::start().await;
    let cases: [(&str, &[&str]); 8] = [
        (r#"{"n": 3, "edges": [[0, 1]], "dim": 13}"#, &["/dim"]),
        (
            r#"{"n": 3, "edges": [[0, 1]], "positions": [[0, 0], [1, 0]]}"#,
            &["/positions"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "positions": [[0, 0], [1, 0, 0]]}"#,
            &["/positions/1"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "positions": [[1, 1], [1, 1]]}"#,
            &["/edges/0"],
        ),
        (
            r#"{"n": 3, "edges": [[0, 1]], "max_length": 2}"#,
            &["/max_length"],
        ),
        (
            r#"{"n": 3, "edges": [[0, 1]], "candidate_edges": [[1, 1]]}"#,
            &["/candidate_edges/0"],
        ),
        (r#"{"n": 3, "edges": [[0, 3]]}"#, &["/edges/0/1"]),
        (r#"{"edges": []}"#, &["/n"]),
    ];
    for (body, want) in cases {
        let r = s.post_raw(PATH, body).await;
        r.assert_problem(422);
        assert_eq!(r.pointers(), want, "body {body}");
    }
    let big = json!({"n": connctl::app::rigidity::MAX_3D_NODES + 1, "dim": 3});
    let r = s.post(PATH, &big).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/n"]);
}

/// Above 2000 nodes with no candidates the augmentation is skipped, said so,
/// and every other answer stands; given candidates, it is searched.
#[tokio::test]
async fn large_graph_without_candidates_skips_only_the_augmentation() {
    let s = Server::start().await;
    let n = connctl::app::rigidity::MAX_ALL_PAIRS_NODES + 1;
    let path: Vec<[usize; 2]> = (0..n - 1).map(|i| [i, i + 1]).collect();
    let r = s.post(PATH, &json!({"n": n, "edges": path})).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["rank"], n - 1);
    assert_eq!(r.json["rigid"], false);
    assert!(r.json["augmentation"]["skipped"].is_string());
    assert_eq!(r.json["augmentation"]["complete"], false);
    assert_eq!(r.json["augmentation"]["deficit"], 2 * n - 3 - (n - 1));
    assert_eq!(r.json["suggested_edges"].as_array().unwrap().len(), 0);
    // The chords i -> i + 2 make the path a chain of triangles: rigid.
    let chords: Vec<[usize; 2]> = (0..n - 2).map(|i| [i, i + 2]).collect();
    let r = s
        .post(
            PATH,
            &json!({"n": n, "edges": path, "candidate_edges": chords}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["augmentation"]["skipped"], serde_json::Value::Null);
    assert_eq!(r.json["augmentation"]["complete"], true);
    assert_eq!(r.json["suggested_edges"].as_array().unwrap().len(), n - 2);
}

#[tokio::test]
async fn rigidity_in_one_and_four_dimensions() {
    let s = Server::start().await;
    let r = s
        .post(
            "/v1/graph/rigidity",
            &json!({"n": 4, "dim": 1, "edges": [[0, 1], [2, 3]]}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    assert_eq!(r.json["rank"], 2);
    assert_eq!(r.json["method"], "connected_components");
    assert_eq!(r.json["rigid_components"], json!([[0, 1], [2, 3]]));
    // One edge joins the two components: the closing edge of a path.
    assert_eq!(r.json["suggested_edges"].as_array().unwrap().len(), 1);
    let k6: Vec<[usize; 2]> = (0..6)
        .flat_map(|i| (i + 1..6).map(move |j| [i, j]))
        .collect();
    let r = s
        .post(
            "/v1/graph/rigidity",
            &json!({"n": 6, "dim": 4, "edges": k6}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("RigidityResponse", &r.json);
    // 4 * 6 - 10 = 14 of K_6's 15 edges.
    assert_eq!(
        (r.json["rank"].as_u64(), r.json["max_rank"].as_u64()),
        (Some(14), Some(14))
    );
    assert_eq!(r.json["redundant_edges"].as_array().unwrap().len(), 1);
    for dim in [0, 13] {
        let r = s
            .post(
                "/v1/graph/rigidity",
                &json!({"n": 3, "dim": dim, "edges": [[0, 1]]}),
            )
            .await;
        r.assert_problem(422);
        assert_eq!(r.pointers(), ["/dim"]);
    }
}
