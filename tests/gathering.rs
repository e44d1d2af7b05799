//! A team that gathers is held to what its run was admitted for: its first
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
