//! Progress as server-sent events (`Accept: text/event-stream` on
//! `/v1/simulate` and `/v1/compare`): reports while the runs go, then the
//! very answer the JSON request gets; a refused request keeps its status.

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};

fn scenario(name: &str) -> Value {
    let path = format!(
        "{}/examples/scenarios/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The response's chunks as they arrived, and its content type.
async fn stream(s: &Server, path: &str, body: &Value) -> (u16, String, Vec<String>) {
    let mut res = s
        .client
        .post(s.url(path))
        .header("content-type", "application/json")
        .header("accept", "application/json;q=0.5, text/event-stream")
        .body(body.to_string())
        .send()
        .await
        .expect("request");
    let status = res.status().as_u16();
    let kind = res.headers()["content-type"].to_str().unwrap().to_string();
    let mut chunks = Vec::new();
    while let Some(c) = res.chunk().await.expect("chunk") {
        chunks.push(String::from_utf8(c.to_vec()).expect("utf-8"));
    }
    (status, kind, chunks)
}

/// (event name, data) pairs of an event stream.
fn events(text: &str) -> Vec<(String, Value)> {
    text.split("\n\n")
        .filter(|e| !e.is_empty())
        .map(|e| {
            let (mut name, mut data) = (String::new(), String::new());
            for line in e.lines() {
                if let Some(v) = line.strip_prefix("event: ") {
                    name = v.to_string();
                } else if let Some(v) = line.strip_prefix("data: ") {
                    data.push_str(v);
                } else {
                    panic!("not an event line: {line:?}");
                }
            }
            (name, serde_json::from_str(&data).expect("data is JSON"))
        })
        .collect()
}

fn without_solver_times(mut v: Value) -> Value {
    for row in v["table"].as_array_mut().unwrap() {
        let m = row["metrics"].as_object_mut().unwrap();
        m.retain(|k, _| !k.starts_with("solver_time"));
    }
    v
}

#[tokio::test]
async fn a_comparison_reports_its_periods_then_answers_what_the_json_request_answers() {
    let s = Server::start().await;
    let sc = scenario("stress_split");
    let laws = ["consensus", "connectivity_potential", "hybrid_links"];
    let body = json!({"scenario": sc, "laws": laws});
    let (status, kind, chunks) = stream(&s, "/v1/compare", &body).await;
    assert_eq!(status, 200);
    assert_eq!(kind, "text/event-stream");
    // The stream opens with a report, long before the answer exists.
    assert!(chunks[0].starts_with("event: progress"), "{:?}", &chunks[0]);
    let all = events(&chunks.concat());
    let (last, reports) = all.split_last().unwrap();
    assert_eq!(last.0, "result");
    let periods = (sc["horizon"].as_f64().unwrap() / sc["dt"].as_f64().unwrap()).round() as u64;
    let mut seen = (0, 0);
    for (name, p) in reports {
        assert_eq!(name, "progress");
        assert_eq!(p["runs"], laws.len());
        assert_eq!(p["periods"], periods);
        let at = (p["run"].as_u64().unwrap(), p["period"].as_u64().unwrap());
        assert!(
            at >= seen && at.0 < laws.len() as u64 && at.1 <= periods,
            "{at:?} after {seen:?}"
        );
        seen = at;
    }
    assert_eq!(reports[0].1["run"], 0);
    assert!(reports.len() >= 2, "{} reports", reports.len());
    assert_valid("CompareResponse", &last.1);
    let plain = s.post("/v1/compare", &body).await;
    assert_eq!(plain.status, 200);
    assert_eq!(
        without_solver_times(last.1.clone()),
        without_solver_times(plain.json)
    );
}

#[tokio::test]
async fn a_simulation_reports_one_run_and_a_refused_request_keeps_its_status() {
    let s = Server::start().await;
    let body = json!({"scenario": scenario("cyclic_pursuit_random")});
    let (status, _, chunks) = stream(&s, "/v1/simulate", &body).await;
    assert_eq!(status, 200);
    let all = events(&chunks.concat());
    let (last, reports) = all.split_last().unwrap();
    assert_eq!(last.0, "result");
    assert_valid("SimulateResponse", &last.1);
    assert!(!reports.is_empty());
    assert!(reports
        .iter()
        .all(|(n, p)| n == "progress" && p["run"] == 0 && p["runs"] == 1));

    // Refused before its first period: the usual status and problem.
    let mut bad = body.clone();
    bad["scenario"]["dt"] = json!(-1.0);
    let (status, kind, chunks) = stream(&s, "/v1/simulate", &bad).await;
    assert_eq!(status, 422);
    assert_eq!(kind, "application/problem+json");
    let problem: Value = serde_json::from_str(&chunks.concat()).unwrap();
    assert_eq!(problem["errors"][0]["pointer"], "/scenario/dt");

    // Without the header, JSON as always.
    let r = s.post("/v1/simulate", &body).await;
    assert_eq!(r.status, 200);
    assert_eq!(r.content_type, "application/json");
}
