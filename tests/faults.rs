//! Limits and faults: too many agents, a solve past its time budget that
//! really stops, slow-loris bodies, and SIGTERM on the real binary with
//! requests in flight and a session's tick queued.

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::process::Command;
use std::time::{Duration, Instant};

use common::Server;
use connctl::config::Config;
use futures_util::{SinkExt, StreamExt};
use serde_json::json;
use tokio_tungstenite::tungstenite::Message;

fn chain(n: usize) -> Vec<[f64; 2]> {
    (0..n).map(|i| [0.3 * i as f64, 0.0]).collect()
}

#[tokio::test]
async fn too_many_agents_is_422_on_every_control_endpoint() {
    let s = Server::with_config(Config {
        max_agents: 10,
        ..Config::default()
    })
    .await;
    let x = chain(11);
    let step = s
        .post(
            "/v1/control/step",
            &json!({"positions": x, "law": "consensus"}),
        )
        .await;
    step.assert_problem(422);
    assert_eq!(step.pointers(), ["/positions"]);
    let nominal = vec![[0.0, 0.0]; 11];
    let qp = s
        .post(
            "/v1/control/safe-velocity",
            &json!({"positions": x, "nominal": nominal}),
        )
        .await;
    qp.assert_problem(422);
    let sim = s
        .post(
            "/v1/simulate",
            &json!({"scenario": {"initial": {"kind": "line", "n": 11, "start": [0, 0], "end": [3, 0]}, "horizon": 1}}),
        )
        .await;
    sim.assert_problem(422);
    assert_eq!(sim.pointers(), ["/scenario/initial/n"]);
}

#[tokio::test]
async fn a_solve_past_its_budget_is_504_and_frees_its_worker() {
    let s = Server::with_config(Config {
        request_timeout: Duration::from_millis(50),
        solve_workers: 1,
        max_pending: 1,
        ..Config::default()
    })
    .await;
    let n = 100_000;
    let big = json!({"n": n, "edges": (1..n).map(|i| [i - 1, i]).collect::<Vec<_>>(), "method": "sparse"});
    // The 504 itself says the deadline stopped the solve (a finished solve is a 200).
    s.post("/v1/graph/spectrum", &big).await.assert_problem(504);
    // The worker is released only when its blocking work returns: it must
    // read free within a second of the 504, the solve stopped by its deadline.
    let freed = Instant::now();
    while s.gauge("solve_workers_busy").await > 0.0 {
        assert!(
            freed.elapsed() < Duration::from_secs(1),
            "the worker is still busy 1 s after the 504"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // The single worker is free again: a small request is served, not refused with 503.
    let small = json!({"n": 3, "edges": [[0, 1], [1, 2]]});
    let r = s.post("/v1/graph/spectrum", &small).await;
    assert_eq!(r.status, 200, "{}", r.text);
}

#[tokio::test]
async fn a_slow_loris_body_is_cut_off() {
    let s = Server::with_config(Config {
        body_timeout: Duration::from_millis(300),
        ..Config::default()
    })
    .await;
    let addr = s.addr;
    let reply = tokio::task::spawn_blocking(move || {
        let mut tcp = TcpStream::connect(addr).unwrap();
        tcp.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let head = "POST /v1/graph/spectrum HTTP/1.1\r\nhost: 127.0.0.1\r\ncontent-type: application/json\r\ncontent-length: 100\r\n\r\n{\"n\":";
        tcp.write_all(head.as_bytes()).unwrap();
        let started = Instant::now();
        let mut buf = Vec::new();
        let _ = tcp.read_to_end(&mut buf);
        (started.elapsed(), String::from_utf8_lossy(&buf).to_string())
    })
    .await
    .unwrap();
    // The 408 is the server cutting the body off; the 5 s read timeout
    // above only keeps a broken server from hanging the test.
    let (_, text) = reply;
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("application/problem+json"), "{text}");
}

/// The real binary on a free loopback port, with `env` set.
struct Binary {
    child: std::process::Child,
    base: String,
}

impl Binary {
    fn start(env: &[(&str, &str)]) -> Self {
        let (child, port) = common::serve_binary(env);
        Self {
            child,
            base: format!("127.0.0.1:{port}"),
        }
    }

    fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.base)
    }

    async fn ready(&self, client: &reqwest::Client) {
        for _ in 0..100 {
            if client.get(self.url("/readyz")).send().await.is_ok() {
                return;
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        panic!("the server never became ready");
    }

    /// Starts the dense spectrum of a 2000-node path (about a second of
    /// one worker) and returns once a worker runs it.
    async fn hold_a_worker(&self, client: &reqwest::Client) -> tokio::task::JoinHandle<u16> {
        let n = 2000;
        let body = json!({"n": n, "edges": (1..n).map(|i| [i - 1, i]).collect::<Vec<_>>(), "method": "dense"});
        let (c, url) = (client.clone(), self.url("/v1/graph/spectrum"));
        let running = tokio::spawn(async move {
            let res = c
                .post(url)
                .header("content-type", "application/json")
                .body(body.to_string())
                .send()
                .await;
            res.unwrap().status().as_u16()
        });
        let started = Instant::now();
        loop {
            let text = client
                .get(self.url("/metrics"))
                .send()
                .await
                .unwrap()
                .text()
                .await
                .unwrap();
            if common::gauge_in(&text, "solve_workers_busy") >= 1.0 {
                return running;
            }
            assert!(
                started.elapsed() < Duration::from_secs(5),
                "the request never started"
            );
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
    }

    fn terminate(&self) {
        // The shell's builtin kill: no procps needed on the test machine.
        let killed = Command::new("sh")
            .args(["-c", &format!("kill -TERM {}", self.child.id())])
            .status()
            .unwrap();
        assert!(killed.success());
    }

    fn exits_cleanly(mut self) {
        let started = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                assert!(status.success(), "exit status {status}");
                return;
            }
            assert!(
                started.elapsed() < Duration::from_secs(10),
                "the server did not exit"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

#[test]
fn sigterm_drains_in_flight_requests_and_exits_cleanly() {
    let server = Binary::start(&[("CONNCTL_DRAIN_MS", "600")]);
    let client = reqwest::blocking_free_client();
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        server.ready(&client).await;
        // In flight, not yet answered: SIGTERM must find it running.
        let in_flight = server.hold_a_worker(&client).await;
        server.terminate();
        tokio::time::sleep(Duration::from_millis(100)).await;
        let ready = client.get(server.url("/readyz")).send().await.unwrap();
        assert_eq!(ready.status(), 503, "readiness goes false first");
        assert_eq!(
            in_flight.await.unwrap(),
            200,
            "the in-flight request finishes"
        );
    });
    server.exits_cleanly();
}

/// The next text message parsed, the close frame as `{"close": code}`, or
/// what broke.
async fn read(ws: &mut Ws) -> serde_json::Value {
    match tokio::time::timeout(Duration::from_secs(30), ws.next()).await {
        Ok(Some(Ok(Message::Text(t)))) => serde_json::from_str(&t).unwrap(),
        Ok(Some(Ok(Message::Close(f)))) => json!({"close": f.map(|f| u16::from(f.code))}),
        other => json!({"broken": format!("{other:?}")}),
    }
}

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

#[test]
fn sigterm_answers_a_sessions_queued_tick_then_closes_it_with_1001_before_exiting() {
    // One worker: the session's tick queues behind a held request and is
    // still to run when the HTTP side of the drain is done.
    let server = Binary::start(&[("CONNCTL_SOLVE_WORKERS", "1")]);
    let client = reqwest::blocking_free_client();
    let rt = tokio::runtime::Runtime::new().unwrap();
    rt.block_on(async {
        server.ready(&client).await;
        let url = format!("ws://{}/v1/control/session", server.base);
        let (mut ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
        // A filtered team above the inline size: its tick needs a worker.
        let n = 200;
        let positions: Vec<[f64; 2]> = (0..n).map(|i| [i as f64 * 0.5, 0.0]).collect();
        let edges: Vec<[usize; 2]> = (1..n).map(|i| [i - 1, i]).collect();
        let request = json!({"law": "consensus", "graph": {"edges": edges}, "dt": 0.05, "u_max": 1.0,
            "filter": {"safety_distance": 0.1}, "positions": positions});
        ws.send(Message::text(json!({"type": "open", "request": request}).to_string())).await.unwrap();
        assert_eq!(read(&mut ws).await["type"], "opened");
        let held = server.hold_a_worker(&client).await;
        let tick = json!({"type": "tick", "seq": 1, "positions": positions});
        ws.send(Message::text(tick.to_string())).await.unwrap();
        server.terminate();
        assert_eq!(held.await.unwrap(), 200, "the held request finishes");
        let controls = read(&mut ws).await;
        assert_eq!(controls["type"], "controls", "the queued tick is answered: {controls}");
        assert_eq!(controls["seq"], 1);
        let closed = read(&mut ws).await;
        assert_eq!(closed["type"], "closed", "{closed}");
        assert_eq!(closed["ticks"], 1);
        assert_eq!(read(&mut ws).await["close"], 1001);
    });
    server.exits_cleanly();
}

mod reqwest {
    pub use ::reqwest::*;

    /// A client without connection reuse, so a draining server's closed
    /// keep-alive connections never surface as spurious errors.
    pub fn blocking_free_client() -> Client {
        Client::builder().pool_max_idle_per_host(0).build().unwrap()
    }
}
