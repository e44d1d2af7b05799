//! Test support: a real server on 127.0.0.1:0, an HTTP client, and
//! validation of every response against `openapi.yaml`.
#![allow(dead_code)]

use std::net::SocketAddr;
use std::sync::OnceLock;

use connctl::config::Config;
use serde_json::Value;
use tokio::net::TcpListener;
use tokio::sync::oneshot;

pub struct Server {
    pub addr: SocketAddr,
    pub client: reqwest::Client,
    stop: Option<oneshot::Sender<()>>,
    pub handle: tokio::task::JoinHandle<std::io::Result<()>>,
}

impl Server {
    pub async fn start() -> Self {
        Self::with_config(Config::default()).await
    }

    pub async fn with_config(config: Config) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0")
            .await
            .expect("bind loopback");
        let addr = listener.local_addr().unwrap();
        let (tx, rx) = oneshot::channel();
        let handle = tokio::spawn(connctl::api::serve(listener, config, async {
            let _ = rx.await;
        }));
        Self {
            addr,
            client: reqwest::Client::new(),
            stop: Some(tx),
            handle,
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{}", self.addr, path)
    }

    /// POSTs a raw JSON text; returns status, content type and parsed body.
    pub async fn post_raw(&self, path: &str, body: &str) -> Reply {
        let res = self
            .client
            .post(self.url(path))
            .header("content-type", "application/json")
            .body(body.to_string())
            .send()
            .await
            .expect("request");
        Reply::read(res).await
    }

    pub async fn post(&self, path: &str, body: &Value) -> Reply {
        self.post_raw(path, &body.to_string()).await
    }

    pub async fn get(&self, path: &str) -> Reply {
        let res = self
            .client
            .get(self.url(path))
            .send()
            .await
            .expect("request");
        Reply::read(res).await
    }

    /// One unlabelled sample of `/metrics` (`connctl_` + `name`).
    pub async fn gauge(&self, name: &str) -> f64 {
        gauge_in(&self.get("/metrics").await.text, name)
    }

    /// Starts a dense spectrum of a 2000-node path (about a second of one
    /// worker's time) and returns once a worker runs it; the handle gives
    /// its status.
    pub async fn hold_a_worker(&self) -> tokio::task::JoinHandle<u16> {
        let n = 2000;
        let body = serde_json::json!({"n": n, "edges": (1..n).map(|i| [i - 1, i]).collect::<Vec<_>>(), "method": "dense"});
        let req = self
            .client
            .post(self.url("/v1/graph/spectrum"))
            .header("content-type", "application/json")
            .body(body.to_string());
        let running = tokio::spawn(async move { req.send().await.unwrap().status().as_u16() });
        let started = std::time::Instant::now();
        while self.gauge("solve_workers_busy").await < 1.0 {
            assert!(
                started.elapsed().as_secs() < 5,
                "the long request never started"
            );
            tokio::time::sleep(std::time::Duration::from_millis(5)).await;
        }
        running
    }

    /// Starts graceful shutdown (as SIGTERM would).
    pub fn begin_shutdown(&mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
    }
}

/// A JSON array of number arrays (controls, positions) as rows.
pub fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// The value of the unlabelled sample `connctl_<name>` in a `/metrics` text.
pub fn gauge_in(text: &str, name: &str) -> f64 {
    let key = format!("connctl_{name} ");
    text.lines()
        .find_map(|l| l.strip_prefix(&key))
        .unwrap_or_else(|| panic!("no {key}in /metrics"))
        .trim()
        .parse()
        .unwrap()
}

#[derive(Debug)]
pub struct Reply {
    pub status: u16,
    pub content_type: String,
    pub headers: reqwest::header::HeaderMap,
    pub text: String,
    pub json: Value,
}

impl Reply {
    pub async fn read_pub(res: reqwest::Response) -> Self {
        Self::read(res).await
    }

    async fn read(res: reqwest::Response) -> Self {
        let status = res.status().as_u16();
        let headers = res.headers().clone();
        let content_type = headers
            .get("content-type")
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let text = res.text().await.expect("body");
        let json = serde_json::from_str(&text).unwrap_or(Value::Null);
        Self {
            status,
            content_type,
            headers,
            text,
            json,
        }
    }

    /// Asserts an RFC 9457 problem with this status, valid against the schema.
    pub fn assert_problem(&self, status: u16) -> &Value {
        assert_eq!(self.status, status, "body: {}", self.text);
        assert_eq!(
            self.content_type, "application/problem+json",
            "body: {}",
            self.text
        );
        assert_valid("Problem", &self.json);
        assert_eq!(self.json["status"], status);
        &self.json
    }

    /// The pointers of a 422's `errors`.
    pub fn pointers(&self) -> Vec<String> {
        self.json["errors"]
            .as_array()
            .map(|a| {
                a.iter()
                    .map(|e| e["pointer"].as_str().unwrap().to_string())
                    .collect()
            })
            .unwrap_or_default()
    }
}

fn openapi() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi.yaml"))
            .expect("openapi.yaml");
        serde_yaml::from_str(&text).expect("openapi.yaml is YAML")
    })
}

/// Validates `value` against `#/components/schemas/{name}` of openapi.yaml.
pub fn assert_valid(name: &str, value: &Value) {
    let mut root = openapi().clone();
    let obj = root.as_object_mut().unwrap();
    obj.insert(
        "$schema".into(),
        "https://json-schema.org/draft/2020-12/schema".into(),
    );
    obj.insert("$ref".into(), format!("#/components/schemas/{name}").into());
    let validator = jsonschema::validator_for(&root).expect("schemas compile");
    let errors: Vec<String> = validator
        .iter_errors(value)
        .map(|e| format!("{} at {}", e, e.instance_path))
        .collect();
    assert!(
        errors.is_empty(),
        "response does not match {name}: {errors:#?}\n{value}"
    );
}

/// A shipped scenario document (`examples/scenarios/{name}.json`).
pub fn scenario_doc(name: &str) -> Value {
    let path = format!(
        "{}/examples/scenarios/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The fields a step request shares with a scenario document (the world
/// and the team's set-up), without the state rows, and the `also` fields.
pub fn step_fields(doc: &Value, also: &[&str]) -> serde_json::Map<String, Value> {
    let shared = [
        "model",
        "law",
        "goal",
        "formation",
        "graph",
        "u_max",
        "filter",
        "dt",
    ];
    shared
        .iter()
        .chain(also)
        .filter_map(|k| doc.get(*k).map(|v| (k.to_string(), v.clone())))
        .collect()
}

pub fn assert_close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} != {b} (tol {tol})");
}

/// Geometry helpers shared by the simulation tests, for points in the
/// plane or in space.
pub mod geom {
    pub type P2 = [f64; 2];

    pub fn centroid<const N: usize>(x: &[[f64; N]]) -> [f64; N] {
        let n = x.len() as f64;
        x.iter().fold([0.0; N], |mut a, p| {
            for k in 0..N {
                a[k] += p[k] / n;
            }
            a
        })
    }

    pub fn dist<const N: usize>(a: [f64; N], b: [f64; N]) -> f64 {
        (0..N).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
    }

    /// The largest pairwise distance.
    pub fn diameter<const N: usize>(x: &[[f64; N]]) -> f64 {
        x.iter()
            .flat_map(|a| x.iter().map(move |b| dist(*a, *b)))
            .fold(0.0, f64::max)
    }
}

/// `connctl serve`, the real binary, on a free loopback port with `env`
/// set and its output discarded; the child and its port.
pub fn serve_binary(env: &[(&str, &str)]) -> (std::process::Child, u16) {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args(["serve", "--bind", &format!("127.0.0.1:{port}")])
        .envs(env.iter().copied())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    (child, port)
}
