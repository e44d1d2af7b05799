//! Admission by cost: a request whose estimate cannot fit is a 422 naming
//! the field to change, before any work; the memory budget makes a second
//! large request wait; a timed-out edge-weight solve answers certified weights.

use std::time::Duration;

use crate::common::Server;
use connctl::config::Config;
use serde_json::json;

/// n agents on a jittered grid with `spacing` m between neighbours.
fn grid(n: usize, spacing: f64) -> Vec<[f64; 2]> {
    let side = (n as f64).sqrt().ceil() as usize;
    (0..n)
        .map(|k| {
            let (i, j) = (k % side, k / side);
            let jitter = 0.01 * spacing * ((k * 7919) % 13) as f64 / 13.0;
            [i as f64 * spacing + jitter, j as f64 * spacing]
        })
        .collect()
}

#[tokio::test]
async fn a_crowd_without_a_speed_limit_is_a_422_at_u_max_and_fits_with_one() {
    let s = Server::start().await;
    // 1200 agents, no u_max: every one of the 719 400 pairs is a row.
    let x = grid(1200, 0.5);
    let body = json!({"positions": x, "nominal": vec![[0.1, 0.0]; 1200]});
    let r = s.post("/v1/control/safe-velocity", &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/u_max"], "{}", r.text);
    let detail = r.json["errors"][0]["detail"].as_str().unwrap();
    assert!(detail.contains("719k pair rows"), "{detail}");
    assert!(detail.contains("give u_max"), "{detail}");
    // The same team with a speed limit: distant pairs are pruned and it solves.
    let mut limited = body.clone();
    limited["u_max"] = json!(0.2);
    let r = s.post("/v1/control/safe-velocity", &limited).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.json["status"], "solved");
}

#[tokio::test]
async fn a_crowd_over_the_price_with_a_speed_limit_is_a_422_at_positions() {
    // 64 MiB per request: a crowd that would fit one with every pair pruned
    // by distance does not, and u_max is already there to give: the advice
    // is the team (fewer or less crowded agents), whichever limit it sent.
    let s = Server::with_config(Config {
        max_request_memory: 64 << 20,
        ..Config::default()
    })
    .await;
    let x = grid(3000, 0.05);
    let nominal = vec![[0.1, 0.0]; 3000];
    let octagon: Vec<[f64; 3]> = (0..8)
        .map(|k| {
            let t = k as f64 * std::f64::consts::FRAC_PI_4;
            [t.cos(), t.sin(), 0.2]
        })
        .collect();
    for (limit, body) in [
        (
            "u_max",
            json!({"positions": x, "nominal": nominal, "u_max": 0.2}),
        ),
        (
            "speed_polygon",
            json!({"positions": x, "nominal": nominal, "speed_polygon": octagon}),
        ),
    ] {
        let r = s.post("/v1/control/safe-velocity", &body).await;
        r.assert_problem(422);
        assert_eq!(r.pointers(), ["/positions"], "{limit}: {}", r.text);
        let detail = r.json["errors"][0]["detail"].as_str().unwrap();
        assert!(
            detail.contains("fewer or less crowded"),
            "{limit}: {detail}"
        );
    }
}

#[tokio::test]
async fn dense_matrices_of_a_complete_graph_are_a_422_at_edges() {
    let s = Server::start().await;
    let n = 600;
    let edges: Vec<[usize; 2]> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
        .collect();
    // The incidence matrix alone is 600 x 179 700 numbers.
    let r = s
        .post("/v1/graph/laplacian", &json!({"n": n, "edges": edges}))
        .await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/edges"], "{}", r.text);
    assert!(r.text.contains("/v1/graph/spectrum"), "{}", r.text);
}

#[tokio::test]
async fn the_kim_mesbahi_sdp_is_admitted_by_its_psd_block() {
    let s = Server::start().await;
    // 200 agents 0.25 m apart with a 1 m radius: the PSD block is of order
    // 199 at a wide bandwidth, gigabytes of KKT system.
    let x = grid(200, 0.25);
    let body =
        json!({"positions": x, "law": "lambda2_max", "graph": {"communication_radius": 1.0}});
    let r = s.post("/v1/control/step", &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/positions"], "{}", r.text);
    assert!(r.text.contains("lambda2_max"), "{}", r.text);
    // A small team is answered.
    let small = json!({"positions": grid(12, 0.4), "law": "lambda2_max", "graph": {"communication_radius": 1.0}});
    let r = s.post("/v1/control/step", &small).await;
    assert_eq!(r.status, 200, "{}", r.text);
}

/// A server with one solve worker, held by a long request, and no room to
/// wait: what is not answered inline is a 503.
async fn one_worker_held() -> (Server, tokio::task::JoinHandle<u16>) {
    let s = Server::with_config(Config {
        solve_workers: 1,
        max_pending: 1,
        ..Config::default()
    })
    .await;
    let running = s.hold_a_worker().await;
    (s, running)
}

/// Whatever a step's price reads (a two-agent `lambda2_max` prices its 1 x 1
/// PSD block at next to nothing), a law that is not local never runs on the
/// async thread: with the one worker busy and no room to wait, it is a 503.
#[tokio::test]
async fn a_two_agent_sdp_step_waits_for_the_budget_like_any_other() {
    let (s, running) = one_worker_held().await;
    let two = json!({"positions": [[0.0, 0.0], [0.5, 0.0]], "law": {"kind": "lambda2_max", "range": 1.0}});
    let r = s.post("/v1/control/step", &two).await;
    r.assert_problem(503);
    assert_eq!(running.await.unwrap(), 200);
    let r = s.post("/v1/control/step", &two).await;
    assert_eq!(r.status, 200, "{}", r.text);
}

/// The other side of the rule above: a small team under local laws is
/// answered on the async thread, so a full solve budget does not hold it
/// back (a price that reads "trivial" is not enough: the whole step's work
/// must be bounded, and here it is). A formation with its rows and a link
/// state counts its given rows, which a bound that lost them would read
/// as wrapped around (and refuse to run inline).
#[tokio::test]
async fn small_local_steps_are_answered_while_the_budget_is_full() {
    let (s, running) = one_worker_held().await;
    let consensus = json!({"positions": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], "law": "consensus",
                           "graph": {"communication_radius": 2.0}});
    let r = s.post("/v1/control/step", &consensus).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let formation = json!({"positions": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
                           "law": "formation_displacement",
                           "formation": [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]});
    let r = s.post("/v1/control/step", &formation).await;
    assert_eq!(r.status, 200, "{}", r.text);
    let links = json!({"positions": [[0.0, 0.0], [0.3, 0.0], [0.0, 0.3]], "law": "edge_tension"});
    let first = s.post("/v1/control/step", &links).await;
    assert_eq!(first.status, 200, "{}", first.text);
    assert!(
        !first.json["state"]["links"].as_array().unwrap().is_empty(),
        "{}",
        first.text
    );
    let mut again = links.clone();
    again["state"] = first.json["state"].clone();
    let r = s.post("/v1/control/step", &again).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(running.await.unwrap(), 200);
}

#[tokio::test]
async fn version_reports_the_cost_limits() {
    let s = Server::start().await;
    let r = s.get("/version").await;
    let c = Config::default();
    let l = &r.json["limits"];
    assert_eq!(l["max_request_memory_bytes"], c.max_request_memory);
    assert_eq!(l["memory_budget_bytes"], c.memory_budget);
    assert_eq!(l["max_step_ms"], c.max_step.as_millis() as u64);
    assert_eq!(l["drain_timeout_ms"], 20_000);
}

#[tokio::test]
async fn an_edge_weight_solve_under_a_tight_budget_answers_certified_weights() {
    // A 400 ms budget for the dual embedding on K_300: whether it ends
    // `max_time` or in time, it must answer feasible certified weights,
    // never zeros (what a timed-out solve answered before).
    let config = Config {
        request_timeout: Duration::from_millis(400),
        ..Config::default()
    };
    let s = Server::with_config(config).await;
    let n = 300usize;
    let edges: Vec<[usize; 2]> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
        .collect();
    let m = edges.len() as f64;
    let r = s
        .post(
            "/v1/optimize/edge-weights",
            &json!({"n": n, "edges": edges, "method": "dual_embedding"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    let w: Vec<f64> = serde_json::from_value(r.json["weights"].clone()).unwrap();
    // Feasible: nonnegative, summing to the budget 1.
    assert!(w.iter().all(|&x| x >= 0.0));
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    // lambda_2 of K_n with uniform weight 1/m is n/m, the smallest lower bound
    // the answer may carry; the optimum of K_n is also n/m (by symmetry), so
    // the bound can only be that value.
    let lower = r.json["lower_bound"].as_f64().unwrap();
    assert!((lower - n as f64 / m).abs() < 1e-9 * lower, "{lower}");
}
