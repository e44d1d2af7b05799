//! Property fuzzing of every endpoint's request path (the same code the
//! handlers and the cargo-fuzz target run): arbitrary JSON, and the shipped
//! examples with one subtree replaced or removed, must give a 2xx answer or
//! a 4xx / 503 / 504 problem; never a panic and never a 500.

use std::time::Duration;

use connctl::app::{endpoints, handle};
use connctl::config::Config;
use connctl::deadline::Deadline;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use serde_json::Value;

/// Small limits keep every generated solve short.
fn config() -> Config {
    Config {
        max_agents: 40,
        sdp_max_nodes: 20,
        max_sim_steps: 400,
        dense_max_nodes: 200,
        matrix_max_nodes: 100,
        rigidity_dense_max_nodes: 100,
        request_timeout: Duration::from_millis(300),
        ..Config::default()
    }
}

const KEYS: &[&str] = &[
    "n",
    "edges",
    "weights",
    "directed",
    "positions",
    "law",
    "kind",
    "nominal",
    "goal",
    "formation",
    "obstacles",
    "center",
    "radius",
    "graph",
    "communication_radius",
    "u_max",
    "state",
    "links",
    "estimator",
    "digest",
    "dt",
    "scenario",
    "initial",
    "horizon",
    "laws",
    "gain",
    "range",
    "proximity",
    "dim",
    "budget",
    "k",
    "candidate_edges",
    "settings",
    "filter",
    "terms",
    "min_lambda2",
];

fn json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        (-5i64..50).prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1e300),
            Just(-1e-300),
            Just(0.5),
            Just(1e9)
        ]
        .prop_map(Value::from),
        (-1e3f64..1e3).prop_map(Value::from),
        prop_oneof![
            Just("consensus"),
            Just("hybrid_links"),
            Just("lambda2_max"),
            Just("lambda2_ascent"),
            Just("sum"),
            Just("random"),
            Just("line"),
            Just("dormand_prince"),
            Just(""),
            Just("\u{0}")
        ]
        .prop_map(|s| Value::String(s.into())),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS), inner), 0..6).prop_map(|kv| {
                Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            }),
        ]
    })
}

fn examples() -> Vec<(String, Value)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/api/examples");
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let Some(stem) = name.strip_suffix(".request.json") else {
            continue;
        };
        let endpoint = match stem.split('_').next().unwrap() {
            "laplacian" => "/v1/graph/laplacian",
            "spectrum" => "/v1/graph/spectrum",
            "rigidity" => "/v1/graph/rigidity",
            "safe" => "/v1/control/safe-velocity",
            "step" => "/v1/control/step",
            "edge" => "/v1/optimize/edge-weights",
            "add" => "/v1/optimize/add-edges",
            "simulate" => "/v1/simulate",
            "compare" => "/v1/compare",
            other => panic!("{other}"),
        };
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        out.push((endpoint.to_string(), v));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.to_string().cmp(&b.1.to_string())));
    out
}

/// Every node of a document, as a path of keys / indices.
fn paths(v: &Value, at: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(at.clone());
    match v {
        Value::Array(a) => {
            for (k, x) in a.iter().enumerate() {
                at.push(Value::from(k));
                paths(x, at, out);
                at.pop();
            }
        }
        Value::Object(m) => {
            for (k, x) in m {
                at.push(Value::String(k.clone()));
                paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

/// Replaces (or, with `None`, removes) the node at `path`.
fn mutate(doc: &mut Value, path: &[Value], with: Option<Value>) {
    let Some((last, parent)) = path.split_last() else {
        if let Some(w) = with {
            *doc = w;
        }
        return;
    };
    let mut node = doc;
    for p in parent {
        node = match (node, p) {
            (Value::Array(a), Value::Number(k)) => &mut a[k.as_u64().unwrap() as usize],
            (Value::Object(m), Value::String(k)) => m.get_mut(k).unwrap(),
            _ => unreachable!(),
        };
    }
    match (node, last, with) {
        (Value::Array(a), Value::Number(k), Some(w)) => a[k.as_u64().unwrap() as usize] = w,
        (Value::Array(a), Value::Number(k), None) => {
            a.remove(k.as_u64().unwrap() as usize);
        }
        (Value::Object(m), Value::String(k), Some(w)) => {
            m.insert(k.clone(), w);
        }
        (Value::Object(m), Value::String(k), None) => {
            m.remove(k);
        }
        _ => unreachable!(),
    }
}

fn check(endpoint: &str, body: &[u8]) -> Result<(), TestCaseError> {
    let deadline = Deadline::after(Duration::from_millis(300));
    let out = handle(endpoint, body, &config(), &deadline).expect("a known endpoint");
    if let Err(e) = out {
        let s = connctl::api::ApiError::from(e.clone()).status().as_u16();
        prop_assert!(
            (400..500).contains(&s) || s == 503 || s == 504,
            "{endpoint}: {s} {e} for {}",
            String::from_utf8_lossy(body)
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_json_is_answered_or_refused(v in json(), e in 0..9usize) {
        check(endpoints()[e].path, v.to_string().as_bytes())?;
    }

    #[test]
    fn arbitrary_bytes_are_refused_cleanly(bytes in prop::collection::vec(any::<u8>(), 0..64), e in 0..9usize) {
        check(endpoints()[e].path, &bytes)?;
    }

    #[test]
    fn mutated_examples_are_answered_or_refused(
        which in any::<prop::sample::Index>(),
        node in any::<prop::sample::Index>(),
        replacement in prop::option::of(json()),
    ) {
        let all = examples();
        let (endpoint, mut doc) = all[which.index(all.len())].clone();
        let mut ps = Vec::new();
        paths(&doc, &mut Vec::new(), &mut ps);
        let path = ps[node.index(ps.len())].clone();
        mutate(&mut doc, &path, replacement);
        check(&endpoint, doc.to_string().as_bytes())?;
    }
}
