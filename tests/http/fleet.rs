//! A fleet in one request (issue 32, part 3): 10^5 agents, planar and in
//! space, filtered decentralized through the default server, every pair's
//! barrier condition checked on the answer by the lattice's own neighbours
//! (not the crate's grid).

use serde_json::json;

use crate::common::{rows, Server};

/// Lattice spacing (m): only the 4 (planar) or 6 (space) nearest neighbours
/// lie inside the pruning radius, (2 u + sqrt(4 u^2 + gamma^2 D^2)) / gamma =
/// 0.4 m; the check covers every lattice neighbour, diagonals too, and
/// pairs farther apart cannot break their condition at this speed.
const SPACING: f64 = 0.35;
const SAFETY: f64 = 0.2;
const U_MAX: f64 = 0.3;
const GAMMA: f64 = 4.0;
/// The default `max_fleet_agents`.
const FLEET: usize = 100_000;

/// The first 10^5 points of a jittered lattice with `side` points a side in
/// `dim` dimensions, and nominal velocities that send neighbours into each
/// other.
fn fleet(side: usize, dim: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut s = 11u64;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let n = FLEET;
    let mut x = Vec::with_capacity(n);
    let mut u = Vec::with_capacity(n);
    for k in 0..n {
        let cell: Vec<usize> = (0..dim).map(|a| k / side.pow(a as u32) % side).collect();
        x.push(
            cell.iter()
                .map(|&c| SPACING * c as f64 + 0.02 * rnd())
                .collect(),
        );
        // Alternate cells head for each other along the first axis.
        let sign = if cell[0] % 2 == 0 { 1.0 } else { -1.0 };
        let mut v = vec![0.0; dim];
        v[0] = sign * 0.25;
        v[1] = 0.05 * rnd();
        u.push(v);
    }
    (x, u)
}

/// The lattice neighbours of agent k (every offset in {-1, 0, 1}^dim, each
/// pair once), which hold every pair within 2 spacings' reach.
fn neighbours(k: usize, side: usize, dim: usize) -> Vec<usize> {
    let cell: Vec<i64> = (0..dim)
        .map(|a| (k / side.pow(a as u32) % side) as i64)
        .collect();
    let mut out = Vec::new();
    for o in 0..3usize.pow(dim as u32) {
        let d: Vec<i64> = (0..dim)
            .map(|a| (o / 3usize.pow(a as u32) % 3) as i64 - 1)
            .collect();
        let c: Vec<i64> = cell.iter().zip(&d).map(|(a, b)| a + b).collect();
        if c.iter().all(|&v| (0..side as i64).contains(&v)) {
            let j = c
                .iter()
                .enumerate()
                .map(|(a, &v)| v as usize * side.pow(a as u32))
                .sum();
            if j > k && j < FLEET {
                out.push(j);
            }
        }
    }
    out
}

/// Posts the fleet and checks the barrier condition of every lattice pair,
/// the speed limit of every agent, and that the filter did bind.
async fn filters_a_fleet(side: usize, dim: usize) {
    let server = Server::start().await;
    let (x, nominal) = fleet(side, dim);
    let n = x.len();
    let body = json!({
        "mode": "decentralized", "positions": x, "nominal": nominal,
        "u_max": U_MAX, "gamma": GAMMA, "barrier": "linear", "safety_distance": SAFETY,
    });
    let r = server.post("/v1/control/safe-velocity", &body).await;
    assert_eq!(
        r.status,
        200,
        "{}",
        r.text.chars().take(600).collect::<String>()
    );
    assert_eq!(r.json["mode"], "decentralized");
    assert_eq!(r.json["status"], "solved", "{}", r.json["method"]);
    let u = rows(&r.json["controls"]);
    assert_eq!(u.len(), n);
    let statuses = r.json["statuses"].as_array().unwrap();
    assert_eq!(statuses.len(), n);
    assert!(statuses.iter().all(|s| s == "solved"));
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let mut binding = 0;
    for i in 0..n {
        assert!(
            dot(&u[i], &u[i]).sqrt() <= U_MAX * (1.0 + 1e-7),
            "agent {i}"
        );
        for j in neighbours(i, side, dim) {
            let xij: Vec<f64> = x[i].iter().zip(&x[j]).map(|(a, b)| a - b).collect();
            let uij: Vec<f64> = u[i].iter().zip(&u[j]).map(|(a, b)| a - b).collect();
            let h = dot(&xij, &xij) - SAFETY * SAFETY;
            // d/dt h + gamma h >= 0 with d/dt h = 2 x_ij . u_ij.
            let slack = 2.0 * dot(&xij, &uij) + GAMMA * h;
            assert!(slack >= -1e-7, "pair ({i}, {j}): {slack}");
            if slack < 1e-6 {
                binding += 1;
            }
        }
    }
    assert!(
        binding > n / 10,
        "only {binding} pairs bind: the test would not see a wrong split"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_planar_fleet_of_a_hundred_thousand_keeps_every_pair_apart() {
    filters_a_fleet(317, 2).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_fleet_in_space_of_a_hundred_thousand_keeps_every_pair_apart() {
    filters_a_fleet(47, 3).await;
}

#[tokio::test]
async fn a_decentralized_request_takes_the_fleet_limit_and_a_centralized_one_the_team_limit() {
    let server = Server::with_config(connctl::config::Config {
        max_agents: 10,
        max_fleet_agents: 50,
        ..Default::default()
    })
    .await;
    let post = |n: usize, mode: &'static str| {
        let body = json!({
            "mode": mode, "u_max": U_MAX,
            "positions": (0..n).map(|i| [i as f64, 0.0]).collect::<Vec<_>>(),
            "nominal": vec![[0.1, 0.0]; n],
        });
        let server = &server;
        async move { server.post("/v1/control/safe-velocity", &body).await }
    };
    assert_eq!(post(10, "centralized").await.status, 200);
    let over = post(11, "centralized").await;
    assert_eq!(over.status, 422);
    assert_eq!(over.json["errors"][0]["pointer"], "/positions");
    assert!(over.text.contains("limit of 10"), "{}", over.text);
    assert_eq!(post(50, "decentralized").await.status, 200);
    let over = post(51, "decentralized").await;
    assert_eq!(over.status, 422);
    assert!(over.text.contains("limit of 50"), "{}", over.text);
}
