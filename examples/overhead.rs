//! Latency and throughput of POSTing one body to one URL over loopback
//! keep-alive connections, with microsecond resolution (`hey` reports to
//! 0.1 ms): what `api/load.sh` compares `control/step` against the bare axum
//! echo with.
//!
//! `cargo run --release --example overhead -- URL BODY_FILE REQUESTS CONNECTIONS`
//! prints `p50_us p99_us req_per_s`.

use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, url, file, requests, connections] = &args[..] else {
        eprintln!("usage: overhead URL BODY_FILE REQUESTS CONNECTIONS");
        std::process::exit(2);
    };
    let body = std::fs::read_to_string(file).expect("a readable body file");
    let requests: usize = requests.parse().expect("a request count");
    let connections: usize = connections.parse().expect("a connection count");
    let per = requests.div_ceil(connections);
    let post = |agent: &ureq::Agent| {
        let mut r = agent
            .post(url.as_str())
            .header("content-type", "application/json")
            .send(&body)
            .expect("a response");
        let _ = r.body_mut().read_to_string();
        assert_eq!(r.status().as_u16(), 200);
    };
    // Warm each connection and the server's caches first.
    let start = Instant::now();
    let mut latencies: Vec<f64> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..connections)
            .map(|_| {
                s.spawn(|| {
                    let agent = ureq::Agent::new_with_defaults();
                    (0..20).for_each(|_| post(&agent));
                    (0..per)
                        .map(|_| {
                            let t = Instant::now();
                            post(&agent);
                            t.elapsed().as_secs_f64() * 1e6
                        })
                        .collect::<Vec<f64>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a worker"))
            .collect()
    });
    let wall = start.elapsed().as_secs_f64();
    latencies.sort_by(f64::total_cmp);
    let q = |p: f64| latencies[((latencies.len() - 1) as f64 * p) as usize];
    let warm = (20 * connections) as f64;
    println!(
        "{:.0} {:.0} {:.0}",
        q(0.5),
        q(0.99),
        (latencies.len() as f64 + warm) / wall
    );
}
