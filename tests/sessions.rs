//! Control sessions (`GET /v1/control/session`) against the stateless
//! step: every tick of a session answers what `POST /v1/control/step`
//! answers for the same rows and the previous answer's `state`, to 1e-12,
//! for every law and every robot model, and a session resumed on another
//! server from its last state goes on as if nothing happened. Then the
//! faults: a bad tick, protocol violations and their close codes, the size
//! limit, the idle timeout, the session limit, a full solve budget, a client
//! that stops reading, shutdown, and tokens on the upgrade.

#[path = "common/mod.rs"]
mod common;

use std::time::Duration;

use common::{scenario_doc, Server};
use connctl::app::control::{step_response, StepRequest};
use connctl::config::Config;
use connctl::deadline::Deadline;
use futures_util::{SinkExt, StreamExt};
use serde_json::{json, Map, Value};
use tokio::net::TcpStream;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::{MaybeTlsStream, WebSocketStream};

type Ws = WebSocketStream<MaybeTlsStream<TcpStream>>;

const PATH: &str = "/v1/control/session";

fn ws_url(s: &Server) -> String {
    format!("ws://{}{PATH}", s.addr)
}

async fn connect(s: &Server) -> Ws {
    let (ws, res) = tokio_tungstenite::connect_async(ws_url(s))
        .await
        .expect("upgrade");
    assert_eq!(res.status().as_u16(), 101);
    ws
}

async fn send(ws: &mut Ws, v: &Value) {
    ws.send(Message::text(v.to_string())).await.expect("send");
}

/// The next message (a text frame, parsed), or the close frame's code and
/// reason as `{"close": code, "reason": ...}`.
async fn recv(ws: &mut Ws) -> Value {
    loop {
        let next = tokio::time::timeout(Duration::from_secs(30), ws.next())
            .await
            .expect("an answer within 30 s");
        match next {
            Some(Ok(Message::Text(t))) => return serde_json::from_str(&t).expect("JSON"),
            Some(Ok(Message::Close(f))) => {
                let (code, reason) = f.map_or((1005, String::new()), |f| {
                    (u16::from(f.code), f.reason.to_string())
                });
                return json!({"close": code, "reason": reason});
            }
            Some(Ok(_)) => continue,
            Some(Err(e)) => return json!({"broken": e.to_string()}),
            None => return json!({"broken": "end of stream"}),
        }
    }
}

/// Reads until the close frame; its code.
async fn close_code(ws: &mut Ws) -> (u16, String) {
    loop {
        let m = recv(ws).await;
        if let Some(c) = m.get("close") {
            return (
                c.as_u64().unwrap() as u16,
                m["reason"].as_str().unwrap().into(),
            );
        }
        assert!(m.get("broken").is_none(), "no close frame: {m}");
    }
}

/// A team's rows, advanced by the controls each tick (any deterministic
/// rule does: both roads see the same rows).
#[derive(Clone, Debug)]
struct Rows {
    positions: Option<Vec<Vec<f64>>>,
    poses: Option<Vec<Vec<f64>>>,
    velocities: Option<Vec<Vec<f64>>>,
}

impl Rows {
    fn of(doc: &Value) -> Self {
        let get = |k: &str| {
            doc["initial"]
                .get(k)
                .map(|v| serde_json::from_value::<Vec<Vec<f64>>>(v.clone()).unwrap())
        };
        let (positions, poses) = (get("positions"), get("poses"));
        let velocities = get("velocities").or_else(|| {
            (doc["model"]["kind"] == "double_integrator").then(|| {
                positions
                    .as_ref()
                    .unwrap()
                    .iter()
                    .map(|p| vec![0.0; p.len()])
                    .collect()
            })
        });
        Self {
            positions,
            poses,
            velocities,
        }
    }

    fn insert(&self, m: &mut Map<String, Value>) {
        for (k, v) in [
            ("positions", &self.positions),
            ("poses", &self.poses),
            ("velocities", &self.velocities),
        ] {
            if let Some(v) = v {
                m.insert(k.into(), json!(v));
            }
        }
    }

    fn advance(&mut self, controls: &[Vec<f64>], dt: f64) {
        if let Some(poses) = &mut self.poses {
            for (p, u) in poses.iter_mut().zip(controls) {
                p[0] += dt * u[0] * p[2].cos();
                p[1] += dt * u[0] * p[2].sin();
                p[2] += dt * u[1];
            }
        } else if let Some(v) = &mut self.velocities {
            let x = self.positions.as_mut().unwrap();
            for ((p, v), u) in x.iter_mut().zip(v.iter_mut()).zip(controls) {
                for k in 0..p.len() {
                    p[k] += dt * v[k];
                    v[k] += dt * u[k];
                }
            }
        } else {
            for (p, u) in self.positions.as_mut().unwrap().iter_mut().zip(controls) {
                for k in 0..p.len() {
                    p[k] += dt * u[k];
                }
            }
        }
    }
}

/// The scene of a step request: the scenario's fields without the rows,
/// `law` instead of its own when given.
fn scene(doc: &Value, law: Option<&Value>) -> Map<String, Value> {
    let mut m = common::step_fields(doc, &["obstacles"]);
    if let Some(law) = law {
        m.insert("law".into(), law.clone());
    }
    m
}

/// Moving obstacles after `k` periods, sent with each tick.
fn obstacles_at(doc: &Value, k: usize) -> Option<Value> {
    let dt = doc["dt"].as_f64().unwrap();
    let obs = doc.get("obstacles")?.as_array()?;
    if !obs.iter().any(|o| o.get("velocity").is_some()) {
        return None;
    }
    Some(
        obs.iter()
            .map(|o| {
                let mut o = o.clone();
                if let Some(w) = o.get("velocity").cloned() {
                    let w: Vec<f64> = serde_json::from_value(w).unwrap();
                    let mut c: Vec<f64> = serde_json::from_value(o["center"].clone()).unwrap();
                    for (c, w) in c.iter_mut().zip(&w) {
                        *c += k as f64 * dt * w;
                    }
                    o["center"] = json!(c);
                }
                o
            })
            .collect(),
    )
}

/// The stateless step, in process (the code `POST /v1/control/step` runs).
fn stateless(req: Map<String, Value>) -> Result<Value, String> {
    let req: StepRequest = serde_json::from_value(Value::Object(req)).map_err(|e| e.to_string())?;
    step_response(&Config::default(), req, &Deadline::never())
        .map(|r| serde_json::to_value(r).unwrap())
        .map_err(|e| format!("{e:?}"))
}

/// Controls rows of an answer (`None` when it sent none).
fn controls(answer: &Value) -> Option<Vec<Vec<f64>>> {
    serde_json::from_value(answer["controls"].clone()).ok()
}

fn assert_same_step(k: usize, session: &Value, reference: &Value) {
    assert_eq!(session["type"], "controls", "tick {k}: {session}");
    assert_eq!(session["seq"], k as u64, "tick {k}");
    assert_eq!(session["status"], reference["status"], "tick {k}");
    assert_eq!(session["edges"], reference["edges"], "tick {k}");
    assert_eq!(session["events"], reference["events"], "tick {k}");
    match (controls(session), controls(reference)) {
        (Some(a), Some(b)) => {
            assert_eq!(a.len(), b.len(), "tick {k}");
            for (i, (a, b)) in a.iter().zip(&b).enumerate() {
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= 1e-12,
                        "tick {k}, agent {i}: the session answers {a:?}, the step {b:?}"
                    );
                }
            }
        }
        (None, None) => {}
        (a, b) => panic!("tick {k}: session controls {a:?}, step controls {b:?}"),
    }
}

/// A session and the chain of stateless steps from the same rows: `ticks`
/// ticks, starting at tick `from` of a chain whose state is `state`. Returns
/// the last state (the stateless chain's) and the rows after the last tick.
async fn run_both(
    ws: &mut Ws,
    doc: &Value,
    scene: &Map<String, Value>,
    rows: &mut Rows,
    ticks: std::ops::Range<usize>,
    mut state: Value,
) -> Value {
    let dt = doc["dt"].as_f64().unwrap();
    for k in ticks {
        let mut tick = Map::new();
        tick.insert("type".into(), json!("tick"));
        tick.insert("seq".into(), json!(k));
        rows.insert(&mut tick);
        let mut req = scene.clone();
        rows.insert(&mut req);
        if let Some(obs) = obstacles_at(doc, k) {
            tick.insert("obstacles".into(), obs.clone());
            req.insert("obstacles".into(), obs);
        }
        if !state.is_null() {
            req.insert("state".into(), state.clone());
        }
        send(ws, &Value::Object(tick)).await;
        let reference = stateless(req).unwrap_or_else(|e| panic!("tick {k}: {e}"));
        let answer = recv(ws).await;
        if k == 0 || k % 50 == 0 {
            common::assert_valid("SessionControls", &answer);
        }
        assert_same_step(k, &answer, &reference);
        assert_eq!(answer["state"], reference["state"], "tick {k}");
        state = reference["state"].clone();
        if let Some(u) = controls(&reference) {
            rows.advance(&u, dt);
        }
    }
    state
}

/// Opens a session on `scene` at `rows`, resuming from `state` when given.
async fn open(
    ws: &mut Ws,
    scene: &Map<String, Value>,
    rows: &Rows,
    state: Option<&Value>,
) -> Value {
    let mut req = scene.clone();
    rows.insert(&mut req);
    let mut msg = json!({"type": "open", "request": req});
    if let Some(s) = state {
        msg["state"] = s.clone();
    }
    send(ws, &msg).await;
    recv(ws).await
}

/// Runs `doc` (with `law` instead of its own when given) for `ticks` ticks
/// through a session and the stateless chain; `false` when the law does not
/// apply to the scene (the stateless step refuses it).
async fn equivalent(s: &Server, doc: &Value, law: Option<&Value>, ticks: usize) -> bool {
    let scene = scene(doc, law);
    let mut rows = Rows::of(doc);
    let mut first = scene.clone();
    rows.insert(&mut first);
    if stateless(first).is_err() {
        return false;
    }
    let mut ws = connect(s).await;
    let opened = open(&mut ws, &scene, &rows, None).await;
    assert_eq!(opened["type"], "opened", "{opened}");
    let n = rows
        .positions
        .as_ref()
        .or(rows.poses.as_ref())
        .unwrap()
        .len();
    assert_eq!(opened["n"], n);
    run_both(&mut ws, doc, &scene, &mut rows, 0..ticks, Value::Null).await;
    send(&mut ws, &json!({"type": "close"})).await;
    let closed = recv(&mut ws).await;
    assert_eq!(closed["type"], "closed", "{closed}");
    assert_eq!(closed["ticks"], ticks);
    assert_eq!(close_code(&mut ws).await.0, 1000);
    true
}

/// The shipped scenarios whose team starts at explicit rows.
const SCENARIOS: [&str; 4] = [
    "formation_obstacles",
    "unicycle_swap",
    "double_integrator_braking",
    "drones_3d",
];

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_models_scenario_ticks_through_a_session_as_through_the_stateless_step() {
    let s = Server::start().await;
    for name in SCENARIOS {
        let doc = scenario_doc(name);
        assert!(
            equivalent(&s, &doc, None, 200).await,
            "{name}: its own law must run"
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_law_ticks_through_a_session_as_through_the_stateless_step() {
    let s = Server::start().await;
    let laws = s.get("/v1/laws").await.json["laws"].clone();
    let kinds: Vec<String> = laws
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["kind"].as_str().unwrap().to_string())
        .collect();
    assert!(kinds.len() >= 13, "{kinds:?}");
    let mut unplaced = Vec::new();
    for kind in &kinds {
        // A composition needs its terms; every other law runs on defaults.
        let law = match kind.as_str() {
            "sum" => {
                json!({"kind": "sum", "terms": [{"kind": "goal"}, {"kind": "obstacle_repulsion"}]})
            }
            k => json!({"kind": k}),
        };
        let mut ran = false;
        for name in SCENARIOS {
            if equivalent(&s, &scenario_doc(name), Some(&law), 200).await {
                ran = true;
                break;
            }
        }
        if !ran {
            unplaced.push(kind.clone());
        }
    }
    assert!(
        unplaced.is_empty(),
        "laws no shipped scene runs: {unplaced:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_session_resumed_on_another_server_from_its_last_state_loses_and_repeats_no_step() {
    // hybrid_links keeps its link set in the state: a lost or repeated tick
    // would change the links and so the controls.
    let doc = scenario_doc("unicycle_swap");
    let law = json!({"kind": "hybrid_links", "nominal": {"kind": "goal", "mode": "all"}});
    let scene = scene(&doc, Some(&law));
    let (a, b) = (Server::start().await, Server::start().await);
    let mut rows = Rows::of(&doc);
    let mut ws = connect(&a).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    let state = run_both(&mut ws, &doc, &scene, &mut rows, 0..60, Value::Null).await;
    // The replica dies: the connection is gone without a close.
    drop(ws);
    let mut ws = connect(&b).await;
    assert_eq!(
        open(&mut ws, &scene, &rows, Some(&state)).await["type"],
        "opened"
    );
    let last = run_both(&mut ws, &doc, &scene, &mut rows, 60..150, state).await;
    assert!(
        last["links"].as_array().is_some_and(|l| !l.is_empty()),
        "the law kept links: {last}"
    );
}

fn consensus_scene(n: usize) -> (Map<String, Value>, Rows) {
    let positions: Vec<Vec<f64>> = (0..n)
        .map(|i| vec![i as f64 * 0.5, (i % 3) as f64 * 0.2])
        .collect();
    let edges: Vec<[usize; 2]> = (1..n).map(|i| [i - 1, i]).collect();
    let scene = json!({"law": "consensus", "graph": {"edges": edges}, "dt": 0.05});
    let rows = Rows {
        positions: Some(positions),
        poses: None,
        velocities: None,
    };
    (scene.as_object().unwrap().clone(), rows)
}

/// A server with one solve worker and one pending place: a held worker
/// fills its budget.
async fn one_worker() -> Server {
    Server::with_config(Config {
        solve_workers: 1,
        max_pending: 1,
        ..Config::default()
    })
    .await
}

fn tick(seq: u64, rows: &Rows) -> Value {
    let mut m = Map::new();
    m.insert("type".into(), json!("tick"));
    m.insert("seq".into(), json!(seq));
    rows.insert(&mut m);
    Value::Object(m)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_bad_tick_gets_an_error_with_pointers_and_the_session_goes_on() {
    let s = Server::start().await;
    let (scene, rows) = consensus_scene(4);
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    // Three rows for a team of four.
    let short = Rows {
        positions: Some(rows.positions.clone().unwrap()[..3].to_vec()),
        ..rows.clone()
    };
    send(&mut ws, &tick(1, &short)).await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["seq"], 1);
    assert_eq!(e["problem"]["status"], 422);
    assert_eq!(e["problem"]["errors"][0]["pointer"], "/positions", "{e}");
    common::assert_valid("SessionError", &e);
    // A value the step refuses, with the step's own pointer.
    let mut bad = rows.clone();
    bad.positions.as_mut().unwrap()[2][1] = 1e300;
    send(&mut ws, &tick(2, &bad)).await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error", "{e}");
    let pointers: Vec<&str> = e["problem"]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect();
    assert!(
        pointers.iter().any(|p| p.starts_with("/positions/2")),
        "{e}"
    );
    // A member of the wrong type names itself.
    send(
        &mut ws,
        &json!({"type": "tick", "seq": 3, "positions": "here"}),
    )
    .await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["seq"], 3);
    // The session goes on; a refused tick did not use its seq up.
    send(&mut ws, &tick(2, &rows)).await;
    let c = recv(&mut ws).await;
    assert_eq!(c["type"], "controls", "{c}");
    assert_eq!(c["seq"], 2);
    assert!(c["server_us"].as_u64().is_some());
    // seq must increase.
    send(&mut ws, &tick(2, &rows)).await;
    let e = recv(&mut ws).await;
    assert_eq!(e["problem"]["errors"][0]["pointer"], "/seq", "{e}");
    // A bad open request points into it and opens nothing.
    let mut ws = connect(&s).await;
    let mut bad_scene = scene.clone();
    bad_scene.insert("dt".into(), json!(-1.0));
    let e = open(&mut ws, &bad_scene, &rows, None).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["problem"]["errors"][0]["pointer"], "/request/dt", "{e}");
    send(&mut ws, &tick(1, &rows)).await;
    assert_eq!(close_code(&mut ws).await.0, 1008);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn protocol_violations_close_with_their_codes_and_say_why() {
    let s = Server::with_config(Config {
        session_max_message: 4096,
        ..Config::default()
    })
    .await;
    let (scene, rows) = consensus_scene(3);
    let mut ws = connect(&s).await;
    ws.send(Message::binary(vec![1u8, 2, 3])).await.unwrap();
    let (code, reason) = close_code(&mut ws).await;
    assert_eq!(code, 1003, "{reason}");
    assert!(reason.contains("binary"), "{reason}");

    for text in ["not json", r#"{"type": "dance"}"#, r#"{"seq": 1}"#] {
        let mut ws = connect(&s).await;
        ws.send(Message::text(text)).await.unwrap();
        let (code, reason) = close_code(&mut ws).await;
        assert_eq!(code, 1007, "{text}: {reason}");
        assert!(!reason.is_empty());
    }

    let mut ws = connect(&s).await;
    send(&mut ws, &tick(1, &rows)).await;
    let (code, reason) = close_code(&mut ws).await;
    assert_eq!(code, 1008);
    assert!(reason.contains("before open"), "{reason}");

    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "closed");
    assert_eq!(close_code(&mut ws).await.0, 1008);

    let mut ws = connect(&s).await;
    let big = json!({"type": "tick", "seq": 1, "positions": vec![[0.125, 0.25]; 400]});
    assert!(big.to_string().len() > 4096);
    send(&mut ws, &big).await;
    let (code, reason) = close_code(&mut ws).await;
    assert_eq!(code, 1009, "{reason}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_silent_session_is_closed_after_the_idle_timeout() {
    let s = Server::with_config(Config {
        session_idle: Duration::from_millis(200),
        ..Config::default()
    })
    .await;
    let (scene, rows) = consensus_scene(3);
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    let started = std::time::Instant::now();
    // The session's state comes first, so the client can resume.
    let closed = recv(&mut ws).await;
    assert_eq!(closed["type"], "closed", "{closed}");
    let (code, reason) = close_code(&mut ws).await;
    assert_eq!(code, 1008);
    assert!(reason.contains("idle"), "{reason}");
    assert!(started.elapsed() >= Duration::from_millis(150));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn past_the_session_limit_an_upgrade_is_a_503_and_a_closed_session_frees_its_place() {
    let s = Server::with_config(Config {
        max_sessions: 2,
        ..Config::default()
    })
    .await;
    let mut a = connect(&s).await;
    let _b = connect(&s).await;
    assert_eq!(s.gauge("sessions_open").await, 2.0);
    match tokio_tungstenite::connect_async(ws_url(&s)).await {
        Err(tokio_tungstenite::tungstenite::Error::Http(res)) => {
            assert_eq!(res.status().as_u16(), 503);
            assert!(res.headers().get("retry-after").is_some());
            let body: Value = serde_json::from_slice(res.body().as_deref().unwrap()).unwrap();
            assert!(body["detail"]
                .as_str()
                .unwrap()
                .contains("2 control sessions"));
        }
        other => panic!("a third session was let in: {other:?}"),
    }
    send(&mut a, &json!({"type": "close"})).await;
    assert_eq!(close_code(&mut a).await.0, 1000);
    drop(a);
    let started = std::time::Instant::now();
    while s.gauge("sessions_open").await > 1.0 {
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "the place was never freed"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let _c = connect(&s).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_tick_over_a_full_solve_budget_is_a_503_error_with_a_retry_hint_not_a_drop() {
    let s = one_worker().await;
    // Above the inline size: the tick goes through the budget.
    let (scene, rows) = consensus_scene(40);
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    let held = s.hold_a_worker().await;
    send(&mut ws, &tick(1, &rows)).await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["seq"], 1);
    assert_eq!(e["problem"]["status"], 503);
    assert!(e["retry_after_ms"].as_u64().is_some_and(|ms| ms > 0), "{e}");
    common::assert_valid("SessionError", &e);
    assert_eq!(held.await.unwrap(), 200);
    send(&mut ws, &tick(1, &rows)).await;
    assert_eq!(recv(&mut ws).await["type"], "controls");
    let metrics = s.get("/metrics").await.text;
    assert!(
        metrics.contains("connctl_session_ticks_total{outcome=\"overloaded\"} 1"),
        "{metrics}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_open_without_an_inline_bound_waits_for_the_budget() {
    let s = one_worker().await;
    // Three agents under a filter: a filter's work has no inline bound, so
    // validating it is the budget's.
    let (mut scene, rows) = consensus_scene(3);
    scene.insert("filter".into(), json!({"safety_distance": 0.1}));
    let held = s.hold_a_worker().await;
    let mut ws = connect(&s).await;
    let e = open(&mut ws, &scene, &rows, None).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["problem"]["status"], 503, "{e}");
    assert_eq!(held.await.unwrap(), 200);
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    // Unfiltered and small, the same open is answered inline, while the
    // worker is still held (about a second), not after it.
    let (plain, rows) = consensus_scene(3);
    let held = s.hold_a_worker().await;
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &plain, &rows, None).await["type"], "opened");
    assert!(!held.is_finished(), "the open waited for the held worker");
    // So is its tick, within the same inline bound.
    send(&mut ws, &tick(1, &rows)).await;
    assert_eq!(recv(&mut ws).await["type"], "controls");
    assert!(!held.is_finished(), "the tick waited for the held worker");
    assert_eq!(held.await.unwrap(), 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_open_above_the_inline_size_waits_for_the_budget_though_priced_trivially() {
    let s = one_worker().await;
    // Forty agents under consensus: no solver and little memory (a trivial
    // price), but above the inline size, where the work is not bounded by
    // construction: validating it is the budget's, not the async thread's.
    let (scene, rows) = consensus_scene(40);
    let held = s.hold_a_worker().await;
    let mut ws = connect(&s).await;
    let e = open(&mut ws, &scene, &rows, None).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["problem"]["status"], 503, "{e}");
    assert_eq!(held.await.unwrap(), 200);
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_tick_is_priced_as_its_step_and_refused_when_it_can_never_fit() {
    let s = Server::with_config(Config {
        max_request_memory: 2 << 20,
        ..Config::default()
    })
    .await;
    // A small filtered team opens; a tick that brings thousands of
    // obstacles is a step that can never fit in 2 MiB: a 422 for the
    // tick, and the session goes on.
    let (mut scene, rows) = consensus_scene(3);
    scene.insert("filter".into(), json!({"safety_distance": 0.1}));
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    let mut t = tick(1, &rows);
    t["obstacles"] = (0..8000)
        .map(|i| json!({"center": [0.3 * (i % 100) as f64, 5.0 + 0.3 * (i / 100) as f64], "radius": 0.1}))
        .collect();
    send(&mut ws, &t).await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["problem"]["status"], 422, "{e}");
    send(&mut ws, &tick(2, &rows)).await;
    assert_eq!(recv(&mut ws).await["type"], "controls");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_stops_reading_is_disconnected_not_buffered_for() {
    let s = Server::with_config(Config {
        session_send_timeout: Duration::from_millis(300),
        ..Config::default()
    })
    .await;
    // A client whose socket takes little: the server's answers back up soon.
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let stream = socket.connect(s.addr).await.unwrap();
    let (ws, _) = tokio_tungstenite::client_async(ws_url(&s), MaybeTlsStream::Plain(stream))
        .await
        .unwrap();
    let (mut sink, _never_read) = ws.split();
    let (scene, rows) = consensus_scene(400);
    let mut req = scene.clone();
    rows.insert(&mut req);
    sink.send(Message::text(
        json!({"type": "open", "request": req}).to_string(),
    ))
    .await
    .unwrap();
    assert_eq!(s.gauge("sessions_open").await, 1.0);
    let writer = tokio::spawn(async move {
        for seq in 1..100_000u64 {
            if sink
                .send(Message::text(tick(seq, &rows).to_string()))
                .await
                .is_err()
            {
                return seq;
            }
        }
        u64::MAX
    });
    let started = std::time::Instant::now();
    while s.gauge("sessions_open").await > 0.0 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "a client that reads nothing still holds its session"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let answered = s.get("/metrics").await.text;
    writer.abort();
    assert!(answered.contains("connctl_session_ticks_total{outcome=\"controls\"}"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn shutdown_closes_sessions_with_1001_after_their_closed_message() {
    let mut s = Server::start().await;
    let (scene, rows) = consensus_scene(3);
    let mut ws = connect(&s).await;
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
    send(&mut ws, &tick(1, &rows)).await;
    let c = recv(&mut ws).await;
    assert_eq!(c["type"], "controls");
    s.begin_shutdown();
    let closed = recv(&mut ws).await;
    assert_eq!(closed["type"], "closed", "{closed}");
    assert_eq!(closed["ticks"], 1);
    common::assert_valid("SessionClosed", &closed);
    assert_eq!(closed["state"], c["state"]);
    let (code, reason) = close_code(&mut ws).await;
    assert_eq!(code, 1001);
    assert!(reason.contains("shutting down"), "{reason}");
    drop(ws);
    tokio::time::timeout(Duration::from_secs(5), &mut s.handle)
        .await
        .expect("the server returns once its sessions closed")
        .unwrap()
        .unwrap();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_upgrade_needs_a_token_as_every_endpoint_does() {
    const TOKEN: &str = "a-session-token-0123456789";
    let s = Server::with_config(Config {
        tokens: vec![TOKEN.into()],
        ..Config::default()
    })
    .await;
    match tokio_tungstenite::connect_async(ws_url(&s)).await {
        Err(tokio_tungstenite::tungstenite::Error::Http(res)) => {
            assert_eq!(res.status().as_u16(), 401)
        }
        other => panic!("an upgrade without a token was let in: {other:?}"),
    }
    let mut req = ws_url(&s).into_client_request().unwrap();
    req.headers_mut()
        .insert("authorization", format!("Bearer {TOKEN}").parse().unwrap());
    let (mut ws, _) = tokio_tungstenite::connect_async(req).await.unwrap();
    let (scene, rows) = consensus_scene(3);
    assert_eq!(open(&mut ws, &scene, &rows, None).await["type"], "opened");
}

const EXCHANGE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/api/examples/session_exchange.json"
);

/// The example exchange's client messages: four GRITS-bot-sized agents
/// under `hybrid_links`, two ticks, a bad tick, a third tick, close.
fn exchange_sends() -> Vec<Value> {
    let open = json!({"type": "open", "send_state": "every", "request": {
        "law": {"kind": "hybrid_links", "nominal": {"kind": "goal", "mode": "all"}},
        "goal": [[1.0, 0.0], [1.0, 0.4], [0.0, 0.4], [0.0, 0.0]],
        "graph": {"communication_radius": 0.6},
        "filter": {"safety_distance": 0.15},
        "u_max": 0.2,
        "dt": 0.033,
        "positions": [[0.0, 0.0], [0.4, 0.0], [0.4, 0.4], [0.0, 0.4]]
    }});
    let tick = |seq: u64, x: f64| {
        json!({"type": "tick", "seq": seq,
        "positions": [[x, 0.0], [0.4 + x, 0.0], [0.4 - x, 0.4], [0.0, 0.4 - x]]})
    };
    vec![
        open,
        tick(1, 0.0),
        tick(2, 0.005),
        json!({"type": "tick", "seq": 3, "positions": [[0.0, 0.0], [0.4, 0.0], [0.4, 0.4]]}),
        tick(3, 0.01),
        json!({"type": "close"}),
    ]
}

/// The schema of a server message, by its type.
fn message_schema(msg: &Value) -> String {
    let kind = msg["type"].as_str().unwrap_or_else(|| panic!("{msg}"));
    let mut c = kind.chars();
    format!("Session{}{}", c.next().unwrap().to_uppercase(), c.as_str())
}

/// Plays `sends`, each answered by one message; returns the pairs.
async fn play(s: &Server, sends: &[Value]) -> Vec<(Value, Value)> {
    let mut ws = connect(s).await;
    let mut out = Vec::new();
    for m in sends {
        send(&mut ws, m).await;
        out.push((m.clone(), recv(&mut ws).await));
    }
    assert_eq!(close_code(&mut ws).await.0, 1000);
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_shipped_exchange_replays_and_every_message_has_its_schema() {
    let s = Server::start().await;
    let sends = exchange_sends();
    let pairs = play(&s, &sends).await;
    let shipped: Value = if std::env::var_os("CONNCTL_WRITE_EXCHANGE").is_some() {
        let v = json!({
            "description": "A whole control session: open, two ticks, a bad tick (the session goes on), a third tick, close. Each entry is a client message and the server's answer to it.",
            "exchange": pairs.iter().map(|(c, s)| json!({"client": c, "server": s})).collect::<Vec<_>>(),
        });
        std::fs::write(EXCHANGE, serde_json::to_string_pretty(&v).unwrap() + "\n").unwrap();
        v
    } else {
        serde_json::from_str(&std::fs::read_to_string(EXCHANGE).unwrap()).unwrap()
    };
    let shipped = shipped["exchange"].as_array().unwrap();
    assert_eq!(shipped.len(), pairs.len());
    let mut state = Value::Null;
    let mut scene = Map::new();
    for (k, ((sent, got), doc)) in pairs.iter().zip(shipped).enumerate() {
        assert_eq!(&doc["client"], sent, "entry {k}: the client message");
        for m in [got, &doc["server"]] {
            common::assert_valid(&message_schema(m), m);
            assert_eq!(m["type"], doc["server"]["type"], "entry {k}");
            assert_eq!(m["seq"], doc["server"]["seq"], "entry {k}");
        }
        common::assert_valid(&message_schema(sent), sent);
        match sent["type"].as_str().unwrap() {
            "open" => scene = sent["request"].as_object().unwrap().clone(),
            "tick" if got["type"] == "controls" => {
                // The shipped answer is the stateless step's, as the live one is.
                let mut req = scene.clone();
                req.insert("positions".into(), sent["positions"].clone());
                if !state.is_null() {
                    req.insert("state".into(), state.clone());
                }
                let reference = stateless(req).unwrap();
                assert_same_step(sent["seq"].as_u64().unwrap() as usize, got, &reference);
                assert_same_step(
                    sent["seq"].as_u64().unwrap() as usize,
                    &doc["server"],
                    &reference,
                );
                state = reference["state"].clone();
            }
            _ => {}
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_open_request_that_can_never_fit_is_refused_by_its_price_before_it_is_validated() {
    // The step's own admission: 1 MiB of request memory cannot hold a
    // filtered team of 400 with every pair's row.
    let s = Server::with_config(Config {
        max_request_memory: 1 << 20,
        memory_budget: 1 << 20,
        ..Config::default()
    })
    .await;
    let (mut scene, rows) = consensus_scene(400);
    scene.insert("filter".into(), json!({"safety_distance": 0.1}));
    let mut ws = connect(&s).await;
    let e = open(&mut ws, &scene, &rows, None).await;
    assert_eq!(e["type"], "error", "{e}");
    assert_eq!(e["problem"]["status"], 422, "{e}");
    let pointer = e["problem"]["errors"][0]["pointer"].as_str().unwrap();
    assert!(pointer.starts_with("/request/"), "{e}");
    // The same request through control/step is refused at the same field.
    let mut req = scene.clone();
    rows.insert(&mut req);
    let r = s.post("/v1/control/step", &Value::Object(req)).await;
    assert_eq!(r.status, 422, "{}", r.text);
    assert_eq!(format!("/request{}", r.pointers()[0]), pointer);
}
