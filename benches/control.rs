//! `/v1/control/step` for every law at n = 10, 50, 200 agents, in process
//! (JSON value -> validated law -> step -> wire response) and over HTTP on
//! loopback (target: the heaviest law at n = 50 in <= 5 ms end to end).
//! Agents sit in a square at about six neighbours per agent within the
//! 1 m communication radius, with a goal, a spread target formation and two
//! obstacles, so every law has work to do. Last, a 10-agent, 1000-period
//! simulation per law.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};
use std::hint::black_box;
use std::time::Duration;

use connctl::app::control::{step_response, StepRequest};
use connctl::config::Config;
use connctl::control::KINDS;
use connctl::deadline::Deadline;

const SIZES: [usize; 3] = [10, 50, 200];

fn request(kind: &str, n: usize) -> Value {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(n as u64);
    // Six neighbours on average within R = 1: density 6 / (pi R^2).
    let side = (n as f64 * std::f64::consts::PI / 6.0).sqrt();
    let mut positions: Vec<[f64; 2]> = Vec::new();
    while positions.len() < n {
        let p = [rng.random_range(0.0..side), rng.random_range(0.0..side)];
        if positions
            .iter()
            .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.2)
        {
            positions.push(p);
        }
    }
    let formation: Vec<[f64; 2]> = positions.iter().map(|p| [1.5 * p[0], 1.5 * p[1]]).collect();
    let law = match kind {
        "tangent_cone"
        | "lambda2_barrier"
        | "lambda2_ascent"
        | "connectivity_potential"
        | "hybrid_links" => {
            json!({"kind": kind, "nominal": "formation_displacement"})
        }
        other => json!(other),
    };
    json!({
        "positions": positions,
        "law": law,
        "goal": [side, side],
        "formation": formation,
        "obstacles": [{"center": [side / 3.0, side / 2.0], "radius": 0.2},
                      {"center": [2.0 * side / 3.0, side / 2.0], "radius": 0.2}],
        "graph": {"communication_radius": 1.0},
        "u_max": 0.5,
    })
}

fn in_process(c: &mut Criterion) {
    let config = Config::default();
    let mut group = c.benchmark_group("control_step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for &n in &SIZES {
        for kind in KINDS.iter().copied().filter(|&k| k != "sum") {
            let body = request(kind, n);
            group.bench_with_input(BenchmarkId::new(kind, n), &body, |b, body| {
                b.iter(|| {
                    let req: StepRequest = serde_json::from_value(body.clone()).unwrap();
                    let r = step_response(&config, req, &Deadline::never()).unwrap();
                    assert_eq!(r.status, "ok");
                    black_box(r)
                })
            });
        }
    }
    group.finish();
}

/// A server on a loopback port, a runtime to drive it and the step URL.
fn step_server() -> (tokio::runtime::Runtime, reqwest::Client, String) {
    let rt = tokio::runtime::Runtime::new().unwrap();
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .unwrap();
    let addr = listener.local_addr().unwrap();
    rt.spawn(connctl::api::serve(
        listener,
        Config::default(),
        std::future::pending(),
    ));
    (
        rt,
        reqwest::Client::new(),
        format!("http://{addr}/v1/control/step"),
    )
}

/// One step over HTTP; panics unless it is a 200.
fn post(
    rt: &tokio::runtime::Runtime,
    client: &reqwest::Client,
    url: &str,
    body: &str,
) -> bytes::Bytes {
    rt.block_on(async {
        let r = client
            .post(url)
            .header("content-type", "application/json")
            .body(body.to_string())
            .send()
            .await
            .unwrap();
        let status = r.status();
        let bytes = r.bytes().await.unwrap();
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&bytes));
        bytes
    })
}

fn over_http(c: &mut Criterion) {
    let (rt, client, url) = step_server();
    let mut group = c.benchmark_group("control_step_http");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    for &n in &SIZES {
        for kind in KINDS.iter().copied().filter(|&k| k != "sum") {
            let body = request(kind, n).to_string();
            group.bench_with_input(BenchmarkId::new(kind, n), &body, |b, body| {
                b.iter(|| black_box(post(&rt, &client, &url, body)))
            });
        }
    }
    group.finish();
}

/// The same 20-robot step as a single-integrator, unicycle and
/// double-integrator team over HTTP (target: unicycles within 1.5x of the
/// single integrators, same run).
fn models_over_http(c: &mut Criterion) {
    let (rt, client, url) = step_server();
    let mut group = c.benchmark_group("control_step_models_http");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    for kind in ["consensus", "hybrid_links"] {
        let si = request(kind, 20);
        let positions = si["positions"].as_array().unwrap().clone();
        let mut uni = si.clone();
        uni.as_object_mut().unwrap().remove("positions");
        uni["poses"] = positions
            .iter()
            .enumerate()
            .map(|(i, p)| json!([p[0], p[1], 0.3 * i as f64]))
            .collect();
        uni["model"] = json!({"kind": "unicycle", "wheel": {"radius": 0.016, "base_length": 0.11, "max_speed": 12.5}});
        let mut di = si.clone();
        di["velocities"] = json!(vec![[0.05, -0.02]; 20]);
        di["model"] = json!({"kind": "double_integrator", "a_max": 1.0});
        for (model, body) in [
            ("single_integrator", si),
            ("unicycle", uni),
            ("double_integrator", di),
        ] {
            let body = body.to_string();
            group.bench_with_input(BenchmarkId::new(model, kind), &body, |b, body| {
                b.iter(|| black_box(post(&rt, &client, &url, body)))
            });
        }
    }
    group.finish();
}

/// A 10-agent, 1000-period simulation per law (dt = 0.01 s, RK4): the
/// scenario of the stress tests, a team pulled apart by its formation.
fn simulate_runs(c: &mut Criterion) {
    use connctl::app::scenario_wire::{law_for, ScenarioWire};
    let config = Config::default();
    let wire: ScenarioWire = serde_json::from_value(json!({
        "initial": {"kind": "line", "n": 10, "start": [0, 0], "end": [4.5, 0]},
        "formation": (0..10).map(|i| [if i < 5 { 0.5 * i as f64 } else { 6.0 + 0.5 * i as f64 }, 0.0]).collect::<Vec<_>>(),
        "goal": [3.0, 3.0],
        "obstacles": [{"center": [2.0, 1.5], "radius": 0.3}],
        "graph": {"communication_radius": 1.2},
        "u_max": 0.5,
        "law": {"kind": "formation_displacement", "gain": 0.5},
        "horizon": 10.0,
        "dt": 0.01,
    }))
    .unwrap();
    let sc = wire.build(&config).unwrap();
    let mut group = c.benchmark_group("simulate_10_agents_1000_steps");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(2));
    for kind in KINDS.iter().copied().filter(|&k| k != "sum") {
        let mut errs = Default::default();
        let law = law_for(
            &config,
            &sc,
            "/law",
            connctl::control::laws::LawSpec::named(kind).expect("a law"),
            &mut errs,
        )
        .unwrap();
        group.bench_function(kind, |b| {
            b.iter(|| {
                let out = connctl::scenario::run(
                    &sc,
                    Some(&law),
                    10,
                    &Deadline::never(),
                    &connctl::sim::admit_every_period,
                    |_| {},
                )
                .unwrap();
                black_box(out.steps)
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    in_process,
    over_http,
    models_over_http,
    simulate_runs
);
criterion_main!(benches);
