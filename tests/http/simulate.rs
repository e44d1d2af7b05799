//! `/v1/simulate` and `/v1/compare` over HTTP: shapes, plots, time budgets
//! and errors.

use std::time::Duration;

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};

fn scenario(name: &str) -> Value {
    let path = format!(
        "{}/examples/scenarios/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Agent paths in a trajectory SVG: the 2-px polylines (axes and ticks are 1 px).
fn agent_paths(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("the SVG parses as XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .count()
}

#[test]
fn every_shipped_scenario_follows_the_schema() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_valid("Scenario", &v);
        count += 1;
    }
    assert!(count >= 6);
}

#[tokio::test]
async fn simulate_returns_a_sampled_trajectory_and_a_plot_with_a_path_per_agent() {
    let s = Server::start().await;
    let body = json!({"scenario": scenario("cyclic_pursuit_random"), "plot": true});
    let r = s.post("/v1/simulate", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SimulateResponse", &r.json);
    assert_eq!(r.json["ending"], "completed");
    assert_eq!(r.json["truncated"], false);
    let pos = r.json["trajectory"]["positions"].as_array().unwrap();
    // 500 periods thinned to every 3rd, plus the final configuration.
    assert_eq!(pos.len(), 168);
    assert!(pos.iter().all(|x| x.as_array().unwrap().len() == 4));
    assert_eq!(
        r.json["trajectory"]["t"].as_array().unwrap().len(),
        pos.len()
    );
    let svg = r.json["plot"].as_str().unwrap();
    assert_eq!(agent_paths(svg), 4);
    assert!(svg.contains("x (m)") && svg.contains("y (m)"));
}

#[tokio::test]
async fn compare_keeps_the_law_order_and_draws_every_figure() {
    let s = Server::start().await;
    let laws = json!(["formation_displacement", "lambda2_barrier", {"kind": "hybrid_links", "range": 1.2}, "lambda2_barrier"]);
    let body = json!({"scenario": scenario("stress_split"), "laws": laws, "plot": true});
    let r = s.post("/v1/compare", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("CompareResponse", &r.json);
    let names: Vec<&str> = r.json["table"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| row["law"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "formation_displacement",
            "lambda2_barrier",
            "hybrid_links",
            "lambda2_barrier#2"
        ]
    );
    let table = r.json["table"].as_array().unwrap();
    assert!(table[0]["metrics"]["time_disconnected"].as_f64().unwrap() > 0.0);
    assert_eq!(table[1]["metrics"]["time_disconnected"], 0.0);
    assert!(table[1]["metrics"]["solver_time_us_p50"].as_f64().unwrap() > 0.0);
    let plots = &r.json["plots"];
    assert_eq!(agent_paths(plots["trajectories"].as_str().unwrap()), 6 * 4);
    for key in ["lambda2", "min_distance"] {
        let svg = plots[key].as_str().unwrap();
        roxmltree::Document::parse(svg).unwrap();
        assert!(
            svg.contains("hybrid_links") && svg.contains("lambda2_barrier#2"),
            "{key} has a legend"
        );
    }
}

#[tokio::test]
async fn a_run_longer_than_the_time_budget_comes_back_truncated() {
    let config = connctl::config::Config {
        request_timeout: Duration::from_millis(400),
        ..connctl::config::Config::default()
    };
    let s = Server::with_config(config).await;
    let mut sc = scenario("stress_corridor");
    sc["horizon"] = json!(5000.0);
    let r = s
        .post(
            "/v1/simulate",
            &json!({"scenario": sc, "law": "lambda2_barrier"}),
        )
        .await;
    // A 200 at all (not a 504) means the run stopped itself before the budget.
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.json["truncated"], true);
    assert_eq!(r.json["ending"], "out_of_time", "{}", r.json["failure"]);
    assert!(r.json["periods"].as_u64().unwrap() < 100_000);
}

#[tokio::test]
async fn bad_scenarios_are_422s_naming_the_field() {
    let s = Server::start().await;
    let mut no_horizon = scenario("stress_split");
    no_horizon.as_object_mut().unwrap().remove("horizon");
    let mut too_long = scenario("stress_split");
    too_long["dt"] = json!(1e-6);
    let mut bad_law = scenario("stress_split");
    bad_law["law"] = json!("goal");
    let cases = [
        (
            "/v1/simulate",
            json!({"scenario": no_horizon}),
            "/scenario/horizon",
        ),
        (
            "/v1/simulate",
            json!({"scenario": too_long}),
            "/scenario/horizon",
        ),
        (
            "/v1/simulate",
            json!({"scenario": bad_law}),
            "/scenario/goal",
        ),
        (
            "/v1/compare",
            json!({"scenario": scenario("stress_split"), "laws": []}),
            "/laws",
        ),
        (
            "/v1/compare",
            json!({"scenario": scenario("stress_split"), "laws": ["goal"]}),
            "/scenario/goal",
        ),
        (
            "/v1/compare",
            json!({"scenario": scenario("stress_split"), "laws": ["nope"]}),
            "/laws/0",
        ),
    ];
    for (path, body, pointer) in cases {
        let r = s.post(path, &body).await;
        r.assert_problem(422);
        assert!(
            r.pointers().iter().any(|p| p.starts_with(pointer)),
            "{path} {pointer}: {:?}",
            r.pointers()
        );
    }
}
