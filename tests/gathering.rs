//! A run is priced by its periods: the task graph and the metrics' pairs
//! of its start are admitted (or refused, naming the field), and a team
//! that gathers is held to what its run was admitted for: its first
//! period's price with headroom. Pairs within the radius are counted here
//! pair by pair, independently of the service's crowding estimate.

use connctl::app::handle;
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

const RADIUS: f64 = 1.5;

/// A side x side unit lattice, all pulled to its centre.
fn gather(config: &Config, side: usize) -> Value {
    let positions: Vec<[f64; 2]> = (0..side * side)
        .map(|k| [(k % side) as f64, (k / side) as f64])
        .collect();
    let c = (side - 1) as f64 / 2.0;
    let body = json!({"scenario": {
        "initial": {"kind": "explicit", "positions": positions},
        "law": {"kind": "goal", "gain": 1.0},
        "goal": [c, c],
        "graph": {"communication_radius": RADIUS},
        "dt": 0.1, "horizon": 20.0,
    }});
    let deadline = Deadline::after(std::time::Duration::from_secs(60));
    handle(
        "/v1/simulate",
        body.to_string().as_bytes(),
        config,
        &deadline,
    )
    .unwrap()
    .expect("a 200")
}

/// Pairs within `r` of the run's sample `k`, one by one.
fn pairs(out: &Value, k: usize) -> usize {
    let x: Vec<(f64, f64)> = out["trajectory"]["positions"][k]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let mut count = 0;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            if (x[i].0 - x[j].0).hypot(x[i].1 - x[j].1) <= RADIUS {
                count += 1;
            }
        }
    }
    count
}

fn last(out: &Value) -> usize {
    out["trajectory"]["positions"].as_array().unwrap().len() - 1
}

#[test]
fn a_team_that_gathers_past_its_allowance_stops_crowded() {
    // 400 agents gathered to a point hold 80k pairs, tens of MiB of graph
    // and metrics: past four times the start and past the default floor.
    let out = gather(&Config::default(), 20);
    assert_eq!(out["ending"], "crowded", "{}", out["detail"]);
    assert_eq!(out["truncated"], true);
    assert!(
        out["detail"].as_str().unwrap().contains("gathered"),
        "{}",
        out["detail"]
    );
    let periods = out["periods"].as_u64().unwrap();
    assert!((1..200).contains(&periods), "{periods} periods");
    // It stopped because the team closed ranks, not at its start.
    let (first, end) = (pairs(&out, 0), pairs(&out, last(&out)));
    assert!(
        end > 4 * first,
        "{first} pairs at the start, {end} at the end"
    );
}

#[test]
fn a_small_team_gathers_completely_within_the_floor() {
    let out = gather(&Config::default(), 10);
    assert_eq!(out["ending"], "completed", "{}", out["detail"]);
    assert_eq!(pairs(&out, last(&out)), 100 * 99 / 2);
}

/// A 3000-agent lattice at 0.2 m spacing, simulated for one period.
fn dense_team(extra: serde_json::Value) -> Result<Value, connctl::app::ServiceError> {
    let side = 55;
    let positions: Vec<[f64; 2]> = (0..side * side)
        .map(|k| [0.2 * (k % side) as f64, 0.2 * (k / side) as f64])
        .collect();
    let mut scenario = json!({
        "initial": {"kind": "explicit", "positions": positions},
        "law": "consensus",
        "dt": 0.1, "horizon": 0.1,
    });
    for (k, v) in extra.as_object().unwrap() {
        scenario[k] = v.clone();
    }
    let body = json!({"scenario": scenario});
    let deadline = Deadline::after(std::time::Duration::from_secs(60));
    handle(
        "/v1/simulate",
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .unwrap()
}

fn refused_at(r: Result<Value, connctl::app::ServiceError>) -> Vec<String> {
    match r {
        Err(connctl::app::ServiceError::Invalid(e)) => {
            e.0.iter().map(|i| i.pointer.clone()).collect()
        }
        other => panic!("expected a 422, got {other:?}"),
    }
}

#[test]
fn the_task_graph_and_the_metrics_pairs_of_the_start_are_priced_each() {
    // 3025 agents within 11 m of each other: 4.6M pairs. As the task graph
    // (a 12 m radius) that is over 1 GiB a period; as the metrics' pairs
    // (a 12 m safety distance, a 0.3 m radius) over 700 MiB.
    assert!(dense_team(json!({"graph": {"communication_radius": 0.3}})).is_ok());
    assert_eq!(
        refused_at(dense_team(json!({"graph": {"communication_radius": 12.0}}))),
        ["/scenario/initial"]
    );
    assert_eq!(
        refused_at(dense_team(json!({
            "graph": {"communication_radius": 0.3},
            "safety_distance": 12.0
        }))),
        ["/scenario/safety_distance"]
    );
}
