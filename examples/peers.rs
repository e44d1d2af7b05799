//! The connctl half of the peer comparison (`make bench` runs it, then
//! `benches/peers/compare.py` times the Python tools on the same instances
//! in the same run): writes each instance and connctl's time and answer to
//! `DIR/instances.json`.
//!
//! `cargo run --release --example peers -- DIR`

use std::time::Instant;

use serde_json::{json, Value};

use connctl::deadline::Deadline;
use connctl::graph::builders::random_geometric;
use connctl::graph::Graph;
use connctl::optimize::{edge_weights, Settings};
use connctl::rigidity::pebble::PebbleGame;
use connctl::spectral::{lapack, spectrum, Method, SpectrumOptions};
use connctl::workloads::planar as safe_velocity;
use connctl::workloads::{laman, qp_instance, random_2n};

/// Best wall time of `reps` runs (s) and the last answer.
fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps {
        let t = Instant::now();
        out = Some(f());
        best = best.min(t.elapsed().as_secs_f64());
    }
    (best, out.expect("at least one run"))
}

fn graph_json(g: &Graph) -> Value {
    json!({"n": g.n(), "edges": g.edges()})
}

/// Sizes of the dense rows: the peers table's n >= 200 and the default answer.
const DENSE_SIZES: [usize; 4] = [200, 500, 1000, 2000];

/// connctl's dense spectra at 1 and at all cores' LAPACK threads, in process.
fn dense_times(g: &Graph, vectors: bool) -> (f64, f64, Vec<f64>) {
    let opts = SpectrumOptions {
        eigenvectors: vectors,
        method: Method::Dense,
        ..Default::default()
    };
    let reps = if g.n() <= 500 { 7 } else { 3 };
    let run = || spectrum(g, &opts, &Deadline::never()).unwrap();
    lapack::set_max_threads(1);
    let (one, s) = time(reps, run);
    lapack::set_max_threads(usize::MAX);
    let (all, _) = time(reps, run);
    lapack::set_max_threads(1);
    (one, all, s.eigenvalues)
}

/// The default spectrum request (all eigenvalues and the Fiedler vector)
/// over loopback HTTP to a server in this process, best of `reps`, in the
/// server's default configuration (single-threaded LAPACK).
fn over_http(g: &Graph, reps: usize) -> f64 {
    let rt = tokio::runtime::Runtime::new().expect("a runtime");
    let listener = rt
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .expect("bind loopback");
    let addr = listener.local_addr().expect("an address");
    let config = connctl::config::Config::default();
    rt.spawn(connctl::api::serve(
        listener,
        config,
        std::future::pending(),
    ));
    let url = format!("http://{addr}/v1/graph/spectrum");
    let body = serde_json::to_string(&graph_json(g)).expect("serializable");
    let agent = ureq::Agent::new_with_defaults();
    let (t, status) = time(reps, || {
        let mut r = agent
            .post(&url)
            .header("content-type", "application/json")
            .send(&body)
            .expect("a response");
        let _ = r.body_mut().read_to_string();
        r.status().as_u16()
    });
    assert_eq!(status, 200);
    t
}

fn spectra() -> Vec<Value> {
    let mut out = Vec::new();
    for (k, n) in DENSE_SIZES.into_iter().enumerate() {
        let (_, g) = random_geometric(n, 8.0, 11 + k as u64);
        let (one, all, values) = dense_times(&g, true);
        out.push(json!({"kind": "dense_spectrum", "graph": graph_json(&g), "seconds": one, "seconds_threads": all, "eigenvalues": values}));
        let (one, all, values) = dense_times(&g, false);
        let http = over_http(&g, if n <= 500 { 7 } else { 3 });
        // NetworkX is timed on the n = 1000 instance (and the sparse one).
        let networkx = n == 1000;
        out.push(json!({"kind": "default_spectrum", "graph": graph_json(&g), "seconds": one, "seconds_threads": all, "seconds_http": http, "eigenvalues": values, "networkx": networkx}));
    }
    let (_, g) = random_geometric(100_000, 8.0, 2);
    let opts = SpectrumOptions {
        method: Method::Sparse,
        ..Default::default()
    };
    let (t, s) = time(1, || spectrum(&g, &opts, &Deadline::never()).unwrap());
    let l2 = s.fiedler.map(|f| f.lambda2);
    out.push(
        json!({"kind": "sparse_lambda2", "graph": graph_json(&g), "seconds": t, "lambda2": l2}),
    );
    out
}

fn rigidity() -> Vec<Value> {
    let mut out = Vec::new();
    for (name, n, edges) in [
        ("laman", 1000, laman(1000, 3)),
        ("random_2n", 1000, random_2n(1000, 4)),
        ("laman", 200, laman(200, 5)),
    ] {
        let (t, rank) = time(5, || {
            let mut game = PebbleGame::new(n);
            for &[u, v] in &edges {
                game.add(u, v);
            }
            game.rank()
        });
        let rigid = rank == 2 * n - 3;
        out.push(json!({"kind": "rigidity", "family": name, "graph": {"n": n, "edges": edges}, "seconds": t, "rigid": rigid, "rank": rank}));
    }
    out
}

fn qps() -> Vec<Value> {
    let settings = Settings::default();
    [50, 100]
        .into_iter()
        .map(|n| {
            let p = qp_instance(n, n as u64);
            let (t, out) = time(5, || safe_velocity::solve(&p, &settings, &Deadline::never()));
            json!({
                "kind": "safe_velocity", "n": n, "positions": p.positions, "nominal": p.nominal,
                "obstacles": p.obstacles.iter().map(|o| json!({"center": o.center, "radius": o.radius})).collect::<Vec<_>>(),
                "safety_distance": p.safety_distance, "gamma": p.gamma, "u_max": p.u_max,
                "seconds": t, "status": out.info.status.name(), "controls": out.controls, "objective": out.objective,
            })
        })
        .collect()
}

fn sdps() -> Vec<Value> {
    [(20, 5), (60, 6)]
        .into_iter()
        .map(|(n, seed)| {
            let (_, g) = random_geometric(n, 6.0, seed);
            let p = edge_weights::Problem {
                graph: g.clone(),
                budget: 1.0,
                costs: None,
                max_weight: None,
            };
            let (t, out) = time(3, || edge_weights::solve(&p, &Settings::default(), &Deadline::never()));
            json!({"kind": "edge_weights", "graph": graph_json(&g), "seconds": t, "lambda2": out.lambda2, "status": out.info.status.name()})
        })
        .collect()
}

fn main() {
    let dir = std::path::PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "target/peers".into()),
    );
    std::fs::create_dir_all(&dir).expect("an output directory");
    let mut all = Vec::new();
    for (what, items) in [
        ("spectra", spectra()),
        ("rigidity", rigidity()),
        ("qp", qps()),
        ("sdp", sdps()),
    ] {
        eprintln!("connctl: {what} done");
        all.extend(items);
    }
    let path = dir.join("instances.json");
    std::fs::write(&path, serde_json::to_string(&all).expect("serializable")).expect("writable");
    eprintln!("wrote {}", path.display());
}
