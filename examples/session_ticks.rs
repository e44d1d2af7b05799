//! Per-tick round trips of a closed loop on loopback, the same ticks two
//! ways in one run: `POST /v1/control/step` on one keep-alive connection
//! (the state sent back each step), and one control session over a
//! WebSocket (`GET /v1/control/session`). The loop is paced at a rate, as a
//! simulator or robot ticks; each tick's latency is from just before its
//! request is encoded to its answer decoded, so the client's own JSON work
//! counts on both roads. The HTTP run drives the team and records its
//! states; the session then replays the same states, and the controls of
//! the two roads are compared (max difference printed). Then many sessions
//! at once, each paced, every tick answered or counted missing.
//!
//! `cargo run --release --example session_ticks -- URL TICKS RATE_HZ SESSIONS`
//! prints a markdown table.

use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use serde_json::{json, Map, Value};
use tokio_tungstenite::tungstenite::Message;

/// Points at about `spacing` apart in a square, seeded (the load runs' layout).
fn spread(n: usize, seed: u64, spacing: f64) -> Vec<[f64; 2]> {
    let mut s = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
    let mut next = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let side = (n as f64).sqrt() * spacing * 1.6;
    let mut pts: Vec<[f64; 2]> = Vec::new();
    while pts.len() < n {
        let p = [next() * side, next() * side];
        if pts
            .iter()
            .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > spacing * 0.6)
        {
            pts.push(p);
        }
    }
    pts
}

struct Scene {
    label: &'static str,
    scene: Map<String, Value>,
    start: Vec<[f64; 2]>,
}

fn scenes() -> Vec<Scene> {
    let obj = |v: Value| v.as_object().unwrap().clone();
    vec![
        Scene {
            label: "hybrid_links, n = 20",
            scene: obj(
                json!({"law": {"kind": "hybrid_links", "nominal": "goal"}, "goal": [5.0, 5.0],
                "graph": {"communication_radius": 0.6}, "u_max": 0.2, "dt": 0.01}),
            ),
            start: spread(20, 1, 0.35),
        },
        Scene {
            label: "lambda2_barrier QP, n = 50",
            scene: obj(
                json!({"law": {"kind": "lambda2_barrier", "nominal": "goal"}, "goal": [5.0, 5.0],
                "graph": {"communication_radius": 0.6}, "u_max": 0.2, "dt": 0.01}),
            ),
            start: spread(50, 2, 0.35),
        },
    ]
}

fn quantile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p) as usize]
}

fn controls(answer: &Value) -> Vec<[f64; 2]> {
    serde_json::from_value(answer["controls"].clone()).expect("controls")
}

/// Sleeps until the `k`-th period after `t0`.
async fn pace(t0: Instant, k: usize, period: Duration) {
    tokio::time::sleep_until(tokio::time::Instant::from_std(t0 + period * k as u32)).await;
}

/// One row per agent.
type Rows = Vec<[f64; 2]>;

/// What the HTTP closed loop saw.
struct HttpRun {
    /// Latencies (µs).
    lat: Vec<f64>,
    /// The states it drove through.
    states: Vec<Rows>,
    /// Its controls.
    controls: Vec<Rows>,
    /// Mean request bytes.
    bytes: f64,
}

/// The HTTP closed loop.
fn http_loop(url: &str, s: &Scene, ticks: usize, period: Duration) -> HttpRun {
    let agent = ureq::Agent::new_with_defaults();
    let dt = s.scene["dt"].as_f64().unwrap();
    let (mut x, mut state) = (s.start.clone(), Value::Null);
    let (mut lat, mut states, mut us, mut bytes) = (Vec::new(), Vec::new(), Vec::new(), 0usize);
    let t0 = Instant::now();
    for k in 0..ticks {
        let wake = t0 + period * k as u32;
        if let Some(d) = wake.checked_duration_since(Instant::now()) {
            std::thread::sleep(d);
        }
        let t = Instant::now();
        let mut req = s.scene.clone();
        req.insert("positions".into(), json!(x));
        if !state.is_null() {
            req.insert("state".into(), state.clone());
        }
        let body = Value::Object(req).to_string();
        bytes += body.len();
        let mut r = agent
            .post(&format!("{url}/v1/control/step"))
            .header("content-type", "application/json")
            .send(&body)
            .expect("a step");
        let answer: Value = serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap();
        lat.push(t.elapsed().as_secs_f64() * 1e6);
        let u = controls(&answer);
        state = answer["state"].clone();
        states.push(x.clone());
        for (p, v) in x.iter_mut().zip(&u) {
            p[0] += dt * v[0];
            p[1] += dt * v[1];
        }
        us.push(u);
    }
    HttpRun {
        lat,
        states,
        controls: us,
        bytes: bytes as f64 / ticks as f64,
    }
}

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

async fn open(url: &str, s: &Scene, at: &[[f64; 2]]) -> Ws {
    let ws_url = format!("{}/v1/control/session", url.replacen("http", "ws", 1));
    let (mut ws, _) = tokio_tungstenite::connect_async(ws_url)
        .await
        .expect("upgrade");
    let mut req = s.scene.clone();
    req.insert("positions".into(), json!(at));
    let msg = json!({"type": "open", "request": req});
    ws.send(Message::text(msg.to_string())).await.unwrap();
    let opened = next(&mut ws).await;
    assert_eq!(opened["type"], "opened", "{opened}");
    ws
}

async fn next(ws: &mut Ws) -> Value {
    loop {
        match ws.next().await.expect("open").expect("a frame") {
            Message::Text(t) => return serde_json::from_str(&t).unwrap(),
            Message::Close(f) => panic!("closed: {f:?}"),
            _ => {}
        }
    }
}

/// The session over the HTTP loop's states: latencies (µs), the largest
/// control difference, mean tick bytes, the latest answer past its period.
async fn session_loop(
    url: &str,
    s: &Scene,
    states: &[Vec<[f64; 2]>],
    http_u: &[Vec<[f64; 2]>],
    period: Duration,
) -> (Vec<f64>, f64, f64) {
    let mut ws = open(url, s, &states[0]).await;
    let (mut lat, mut diff, mut bytes) = (Vec::new(), 0.0f64, 0usize);
    let t0 = Instant::now();
    for (k, x) in states.iter().enumerate() {
        pace(t0, k, period).await;
        let t = Instant::now();
        let msg = json!({"type": "tick", "seq": k, "positions": x}).to_string();
        bytes += msg.len();
        ws.send(Message::text(msg)).await.unwrap();
        let answer = next(&mut ws).await;
        lat.push(t.elapsed().as_secs_f64() * 1e6);
        assert_eq!(answer["type"], "controls", "{answer}");
        for (a, b) in controls(&answer).iter().zip(&http_u[k]) {
            diff = diff.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
        }
    }
    (lat, diff, bytes as f64 / states.len() as f64)
}

/// `sessions` consensus sessions under the filter at n = 20, each paced:
/// latencies of all ticks, ticks answered, and the latest answer past the
/// end of its own period (µs).
async fn many(
    url: &str,
    sessions: usize,
    ticks: usize,
    period: Duration,
) -> (Vec<f64>, usize, f64) {
    let s = Scene {
        label: "consensus under the filter, n = 20",
        scene: json!({"law": "consensus", "graph": {"communication_radius": 0.6},
            "filter": {"safety_distance": 0.1}, "u_max": 0.2, "dt": 0.01})
        .as_object()
        .unwrap()
        .clone(),
        start: spread(20, 3, 0.35),
    };
    let runs: Vec<_> = (0..sessions)
        .map(|k| {
            let (url, scene, start) = (url.to_string(), s.scene.clone(), s.start.clone());
            tokio::spawn(async move {
                let s = Scene {
                    label: "",
                    scene,
                    start,
                };
                let mut ws = open(&url, &s, &s.start).await;
                let mut x = s.start.clone();
                let (mut lat, mut late, mut answered) = (Vec::new(), 0.0f64, 0usize);
                // Sessions start spread over one period, as clients would.
                let t0 = Instant::now() + period * k as u32 / sessions as u32;
                for i in 0..ticks {
                    pace(t0, i, period).await;
                    let t = Instant::now();
                    let msg = json!({"type": "tick", "seq": i, "positions": x}).to_string();
                    ws.send(Message::text(msg)).await.unwrap();
                    let answer = next(&mut ws).await;
                    let took = t.elapsed();
                    lat.push(took.as_secs_f64() * 1e6);
                    late = late.max(took.as_secs_f64() * 1e6 - period.as_secs_f64() * 1e6);
                    if answer["type"] == "controls" {
                        answered += 1;
                        for (p, v) in x.iter_mut().zip(controls(&answer)) {
                            p[0] += 0.01 * v[0];
                            p[1] += 0.01 * v[1];
                        }
                    }
                }
                (lat, answered, late)
            })
        })
        .collect();
    let (mut all, mut answered, mut late) = (Vec::new(), 0, f64::MIN);
    for r in runs {
        let (l, a, w) = r.await.expect("a session");
        all.extend(l);
        answered += a;
        late = late.max(w);
    }
    let _ = s.label;
    (all, answered, late)
}

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, url, ticks, rate, sessions] = &args[..] else {
        eprintln!("usage: session_ticks URL TICKS RATE_HZ SESSIONS");
        std::process::exit(2);
    };
    let ticks: usize = ticks.parse().expect("ticks");
    let rate: f64 = rate.parse().expect("a rate");
    let sessions: usize = sessions.parse().expect("sessions");
    let period = Duration::from_secs_f64(1.0 / rate);
    println!("| ticks of | road | p50 (µs) | p99 (µs) | max (µs) | bytes per tick | p99 / HTTP's | max control difference |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    for s in scenes() {
        let (url2, s2) = (
            url.clone(),
            Scene {
                label: s.label,
                scene: s.scene.clone(),
                start: s.start.clone(),
            },
        );
        let run = tokio::task::spawn_blocking(move || http_loop(&url2, &s2, ticks, period))
            .await
            .unwrap();
        let (mut h, hb) = (run.lat, run.bytes);
        let (mut w, diff, wb) = session_loop(url, &s, &run.states, &run.controls, period).await;
        let (hp99, wp99) = (quantile(&mut h, 0.99), quantile(&mut w, 0.99));
        println!(
            "| {} | POST control/step | {:.0} | {hp99:.0} | {:.0} | {hb:.0} | 1 | |",
            s.label,
            quantile(&mut h, 0.5),
            quantile(&mut h, 1.0)
        );
        println!(
            "| {} | session tick | {:.0} | {wp99:.0} | {:.0} | {wb:.0} | {:.2} | {diff:.1e} |",
            s.label,
            quantile(&mut w, 0.5),
            quantile(&mut w, 1.0),
            wp99 / hp99
        );
    }
    if sessions > 0 {
        let per = ticks.min(3000);
        let (mut all, answered, late) = many(url, sessions, per, period).await;
        println!();
        println!(
            "{sessions} sessions at {rate:.0} Hz, consensus under the filter at n = 20, {per} ticks each: \
             {answered} of {} ticks answered, p50 {:.0} µs, p99 {:.0} µs, max {:.0} µs; the latest answer \
             came {:.0} µs {} its period's end.",
            sessions * per,
            quantile(&mut all, 0.5),
            quantile(&mut all, 0.99),
            quantile(&mut all, 1.0),
            late.abs(),
            if late > 0.0 { "after" } else { "before" }
        );
    }
}
