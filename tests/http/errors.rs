//! Wrong shapes and bad values are rejected: every error class, as problem+json naming the field.

use std::time::Duration;

use crate::common::Server;
use connctl::config::Config;
use serde_json::json;

const SPECTRUM: &str = "/v1/graph/spectrum";

async fn pointers_of(s: &Server, body: &str) -> Vec<String> {
    let r = s.post_raw(SPECTRUM, body).await;
    r.assert_problem(422);
    r.pointers()
}

#[tokio::test]
async fn malformed_json_is_400() {
    let s = Server::start().await;
    for body in ["{", "not json", "{\"n\": 3,}", ""] {
        s.post_raw(SPECTRUM, body).await.assert_problem(400);
    }
}

#[tokio::test]
async fn wrong_content_type_is_415() {
    let s = Server::start().await;
    for ct in [
        Some("text/plain"),
        Some("application/x-www-form-urlencoded"),
        None,
    ] {
        let mut req = s.client.post(s.url(SPECTRUM)).body(r#"{"n": 1}"#);
        if let Some(ct) = ct {
            req = req.header("content-type", ct);
        }
        let res = req.send().await.unwrap();
        assert_eq!(res.status(), 415);
        assert_eq!(res.headers()["content-type"], "application/problem+json");
    }
    // Parameters and +json suffixes are fine.
    let res = s
        .client
        .post(s.url(SPECTRUM))
        .header("content-type", "application/json; charset=utf-8")
        .body(r#"{"n": 1}"#)
        .send()
        .await
        .unwrap();
    assert_eq!(res.status(), 200);
}

#[tokio::test]
async fn body_too_large_is_413() {
    let s = Server::with_config(Config {
        max_body_bytes: 1024,
        ..Config::default()
    })
    .await;
    let edges: Vec<[usize; 2]> = (1..400).map(|i| [0, i]).collect();
    let body = json!({"n": 400, "edges": edges}).to_string();
    s.post_raw(SPECTRUM, &body).await.assert_problem(413);
}

#[tokio::test]
async fn shape_errors_name_the_field() {
    let s = Server::start().await;
    let cases = [
        (r#"{"n": 3, "edgez": []}"#, "/edgez"),
        (r#"{"n": 3, "edges": [[0, "a"]]}"#, "/edges/0/1"),
        (r#"{"n": 3, "edges": [[-1, 2]]}"#, "/edges/0/0"),
        (r#"{"n": 3, "edges": [[0, 1, 2]]}"#, "/edges/0"),
        (r#"{"n": 3, "edges": [[0.5, 1]]}"#, "/edges/0/0"),
        (r#"{"n": -3}"#, "/n"),
        (r#"{"n": 3, "method": "fast"}"#, "/method"),
        (r#"{"n": 3, "weights": [1e999]}"#, "/weights/0"),
        (
            r#"{"proximity": {"positions": [[0, 0]], "radius": 1, "colour": 1}}"#,
            "/proximity/colour",
        ),
        (r#"[1, 2]"#, ""),
    ];
    for (body, pointer) in cases {
        let got = pointers_of(&s, body).await;
        assert_eq!(got, [pointer], "body {body}");
    }
}

#[tokio::test]
async fn invalid_values_name_every_field() {
    let s = Server::start().await;
    let cases: [(&str, &[&str]); 13] = [
        (r#"{"edges": [[0, 1]]}"#, &["/n"]),
        (r#"{"n": 0}"#, &["/n"]),
        (
            r#"{"n": 3, "edges": [[0, 1], [1, 1], [0, 5], [1, 0]]}"#,
            &["/edges/1", "/edges/2/1", "/edges/3"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "weights": [-1]}"#,
            &["/weights/0"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "weights": [1, 2]}"#,
            &["/weights"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "weights": [1e13]}"#,
            &["/weights/0"],
        ),
        (
            r#"{"proximity": {"positions": [[0, 0], [1]], "radius": 1}}"#,
            &["/proximity/positions/1"],
        ),
        (
            r#"{"proximity": {"positions": [[0, 0, 0, 0]], "radius": 1}}"#,
            &["/proximity/positions/0"],
        ),
        (
            r#"{"proximity": {"positions": [[0, 0]], "radius": -1}}"#,
            &["/proximity/radius"],
        ),
        (
            r#"{"proximity": {"positions": [[0, 1e10]], "radius": 1}}"#,
            &["/proximity/positions/0/1"],
        ),
        (
            r#"{"n": 2, "proximity": {"positions": [[0, 0]], "radius": 1}}"#,
            &["/proximity"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "directed": true, "method": "sparse"}"#,
            &["/method"],
        ),
        (
            r#"{"n": 2, "edges": [[0, 1]], "directed": true, "gradient": true}"#,
            &["/gradient"],
        ),
    ];
    for (body, want) in cases {
        assert_eq!(pointers_of(&s, body).await, want, "body {body}");
    }
}

#[tokio::test]
async fn configured_limits_are_422() {
    let mut config = Config::default();
    config.graph.max_nodes = 50;
    config.dense_max_nodes = 10;
    config.matrix_max_nodes = 5;
    let s = Server::with_config(config).await;
    assert_eq!(pointers_of(&s, r#"{"n": 51}"#).await, ["/n"]);
    assert_eq!(
        pointers_of(&s, r#"{"n": 11, "directed": true}"#).await,
        ["/method"]
    );
    assert_eq!(
        pointers_of(&s, r#"{"n": 11, "method": "dense"}"#).await,
        ["/method"]
    );
    let r = s.post_raw("/v1/graph/laplacian", r#"{"n": 6}"#).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/n"]);
    // Proximity graphs count against the edge limit while they are built.
    let mut config = Config::default();
    config.graph.max_edges = 3;
    let s = Server::with_config(config).await;
    let body =
        r#"{"proximity": {"positions": [[0, 0], [0, 0.1], [0.1, 0], [0.1, 0.1]], "radius": 1}}"#;
    assert_eq!(pointers_of(&s, body).await, ["/proximity/positions"]);
}

#[tokio::test]
async fn fallbacks_are_problems() {
    let s = Server::start().await;
    s.get("/nope").await.assert_problem(404);
    let r = s.get(SPECTRUM).await;
    r.assert_problem(405);
    assert_eq!(r.headers["allow"], "POST");
}

#[tokio::test]
async fn full_solve_budget_is_503_with_retry_after() {
    let s = Server::with_config(Config {
        solve_workers: 1,
        max_pending: 1,
        ..Config::default()
    })
    .await;
    let body = json!({"n": 1500, "edges": (1..1500).map(|i| [i - 1, i]).collect::<Vec<_>>(), "method": "dense"});
    let replies = futures_join(&s, &body, 6).await;
    let busy: Vec<_> = replies.iter().filter(|r| r.status == 503).collect();
    assert!(
        !busy.is_empty(),
        "statuses: {:?}",
        replies.iter().map(|r| r.status).collect::<Vec<_>>()
    );
    assert!(replies.iter().all(|r| r.status == 200 || r.status == 503));
    for r in busy {
        r.assert_problem(503);
        assert_eq!(r.headers["retry-after"], "1");
    }
}

#[tokio::test]
async fn exceeding_the_time_budget_is_504() {
    let s = Server::with_config(Config {
        request_timeout: Duration::from_millis(1),
        ..Config::default()
    })
    .await;
    let n = 20_000;
    let body = json!({"n": n, "edges": (1..n).map(|i| [i - 1, i]).collect::<Vec<_>>(), "method": "sparse"});
    s.post(SPECTRUM, &body).await.assert_problem(504);
}

async fn futures_join(s: &Server, body: &serde_json::Value, k: usize) -> Vec<crate::common::Reply> {
    let mut set = tokio::task::JoinSet::new();
    for _ in 0..k {
        let (client, url, body) = (s.client.clone(), s.url(SPECTRUM), body.to_string());
        set.spawn(async move {
            let res = client
                .post(url)
                .header("content-type", "application/json")
                .body(body)
                .send()
                .await
                .unwrap();
            crate::common::Reply::read_pub(res).await
        });
    }
    let mut out = Vec::new();
    while let Some(r) = set.join_next().await {
        out.push(r.unwrap());
    }
    out
}

/// The 500 path, once: a handler that panics under the service's own
/// middleware answers a problem document, and the service keeps answering.
#[tokio::test]
async fn a_panicking_handler_is_a_500_problem_and_the_service_goes_on() {
    use axum::body::Body;
    use axum::http::Request;
    use tower::ServiceExt;
    let state = connctl::api::AppState::new(connctl::config::Config::default());
    let routes = axum::Router::new()
        .route(
            "/boom",
            axum::routing::get(|| async { panic!("planted") as &'static str }),
        )
        .route("/ok", axum::routing::get(|| async { "fine" }));
    let app = connctl::api::with_middleware(routes, state);
    let res = app
        .clone()
        .oneshot(Request::get("/boom").body(Body::empty()).unwrap())
        .await
        .unwrap();
    assert_eq!(res.status(), 500);
    assert_eq!(res.headers()["content-type"], "application/problem+json");
    let body = axum::body::to_bytes(res.into_body(), 1 << 16)
        .await
        .unwrap();
    let problem: serde_json::Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(problem["status"], 500);
    assert!(problem["detail"].as_str().unwrap().contains("bug"));
    let res = app
        .oneshot(Request::get("/ok").body(Body::empty()).unwrap())
        .await
        .unwrap();
    assert_eq!(res.status(), 200);
}
