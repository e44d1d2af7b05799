//! Operational endpoints, metrics, and graceful shutdown.

use std::time::Duration;

use crate::common::{assert_valid, Server};
use connctl::config::Config;

#[tokio::test]
async fn health_version_and_contract() {
    let s = Server::start().await;
    let r = s.get("/healthz").await;
    assert_eq!(r.status, 200);
    assert_valid("Status", &r.json);
    let r = s.get("/readyz").await;
    assert_eq!(r.status, 200);
    let r = s.get("/version").await;
    assert_eq!(r.status, 200);
    assert_valid("Version", &r.json);
    assert_eq!(
        r.json["limits"]["max_nodes"],
        Config::default().graph.max_nodes
    );
    let r = s.get("/openapi.yaml").await;
    assert_eq!(r.status, 200);
    assert_eq!(r.content_type, "application/yaml");
    assert_eq!(
        r.text,
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi.yaml")).unwrap()
    );
}

#[tokio::test]
async fn metrics_count_requests_by_route_and_status() {
    let s = Server::start().await;
    s.post_raw("/v1/graph/spectrum", r#"{"n": 2, "edges": [[0, 1]]}"#)
        .await;
    s.post_raw("/v1/graph/spectrum", r#"{"n": 0}"#).await;
    let r = s.get("/metrics").await;
    assert_eq!(r.status, 200);
    assert!(r.content_type.starts_with("text/plain"));
    let line = |status: u16| {
        format!(
            r#"connctl_http_requests_total{{method="POST",route="/v1/graph/spectrum",status="{status}"}} 1"#
        )
    };
    assert!(r.text.contains(&line(200)), "{}", r.text);
    assert!(r.text.contains(&line(422)), "{}", r.text);
    assert!(r
        .text
        .contains("connctl_http_request_duration_seconds_bucket"));
}

#[tokio::test]
async fn every_answer_carries_its_handling_time() {
    let s = Server::start().await;
    let started = std::time::Instant::now();
    let r = s
        .post_raw(
            "/v1/graph/spectrum",
            r#"{"n": 3, "edges": [[0, 1], [1, 2]]}"#,
        )
        .await;
    let wall_ms = started.elapsed().as_secs_f64() * 1e3;
    let timing = r.headers["server-timing"].to_str().unwrap().to_string();
    let ms: f64 = timing
        .strip_prefix("app;dur=")
        .expect(&timing)
        .parse()
        .unwrap();
    assert!(ms > 0.0 && ms <= wall_ms, "{timing} against {wall_ms} ms");
    // Problems carry it too.
    let bad = s.post_raw("/v1/graph/spectrum", r#"{"n": 0}"#).await;
    assert!(bad.headers.contains_key("server-timing"));
}

#[tokio::test]
async fn shutdown_turns_readiness_off_and_finishes_in_flight_requests() {
    let mut s = Server::with_config(Config {
        drain_delay: Duration::from_millis(800),
        ..Config::default()
    })
    .await;
    // Shutdown must find the request running, not yet parsed or already done.
    let in_flight = s.hold_a_worker().await;
    s.begin_shutdown();
    tokio::time::sleep(Duration::from_millis(50)).await;
    let r = s.get("/readyz").await;
    r.assert_problem(503);
    assert_eq!(
        s.gauge("requests_running").await,
        1.0,
        "in flight during the drain"
    );
    assert_eq!(in_flight.await.unwrap(), 200);
    tokio::time::timeout(Duration::from_secs(10), &mut s.handle)
        .await
        .expect("server stops after draining")
        .unwrap()
        .unwrap();
}
