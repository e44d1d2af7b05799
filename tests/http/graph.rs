//! The graph endpoints over a real socket, every response checked against openapi.yaml.

use crate::common::{assert_close, assert_valid, Server};
use serde_json::{json, Value};

const FIG1: &str = r#"{"n": 5, "edges": [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]]}"#;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[tokio::test]
async fn laplacian_of_fig1_is_the_problem_sets() {
    let s = Server::start().await;
    let r = s.post_raw("/v1/graph/laplacian", FIG1).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.content_type, "application/json");
    assert_valid("LaplacianResponse", &r.json);
    assert_eq!(
        r.json["laplacian"],
        json!([
            [2.0, -1.0, 0.0, 0.0, -1.0],
            [-1.0, 3.0, -1.0, -1.0, 0.0],
            [0.0, -1.0, 2.0, -1.0, 0.0],
            [0.0, -1.0, -1.0, 3.0, -1.0],
            [-1.0, 0.0, 0.0, -1.0, 2.0]
        ])
    );
    assert_eq!(r.json["incidence"][3], json!([0.0, 1.0, 0.0, -1.0, 0.0]));
    assert_eq!(r.json["degree"], json!([2.0, 3.0, 2.0, 3.0, 2.0]));
}

#[tokio::test]
async fn spectrum_of_fig1_and_cyclic_pursuit() {
    let s = Server::start().await;
    let r = s.post_raw("/v1/graph/spectrum", FIG1).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SpectrumResponse", &r.json);
    for (a, b) in floats(&r.json["eigenvalues"])
        .iter()
        .zip([0.0, 1.3820, 2.3820, 3.6180, 4.6180])
    {
        assert_close(*a, b, 5e-5);
    }
    assert_eq!(r.json["method"], "dense");
    assert_eq!(r.json["connected"], true);
    assert_close(
        r.json["algebraic_connectivity"].as_f64().unwrap(),
        1.381966011250105,
        1e-12,
    );

    let cp = json!({"n": 4, "edges": [[0, 1], [1, 2], [2, 3], [3, 0]], "directed": true, "eigenvectors": true});
    let r = s.post("/v1/graph/spectrum", &cp).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SpectrumResponse", &r.json);
    let (re, im) = (
        floats(&r.json["eigenvalues"]),
        floats(&r.json["eigenvalues_imag"]),
    );
    for (k, (a, b)) in [(0.0, 0.0), (1.0, -1.0), (1.0, 1.0), (2.0, 0.0)]
        .iter()
        .enumerate()
    {
        assert_close(re[k], *a, 1e-12);
        assert_close(im[k], *b, 1e-12);
    }
    assert_eq!(r.json["balanced"], true);
    assert_eq!(r.json["rooted_out_branching"], true);
    assert_eq!(r.json["algebraic_connectivity"], Value::Null);
    assert!(r.json["eigenvectors_imag"].is_array());
}

#[tokio::test]
async fn proximity_graph_returns_its_edges_and_gradients() {
    let s = Server::start().await;
    let body = json!({"proximity": {"positions": [[0, 0], [1, 0], [1.8, 0.6], [0.9, 1.4]], "radius": 1.5, "weight": "smooth"}, "gradient": true});
    let r = s.post("/v1/graph/spectrum", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SpectrumResponse", &r.json);
    let m = r.json["edges"].as_array().unwrap().len();
    assert_eq!(r.json["gradient"]["weights"].as_array().unwrap().len(), m);
    assert_eq!(r.json["gradient"]["positions"].as_array().unwrap().len(), 4);
    assert_eq!(r.json["gradient"]["simple"], true);
}

#[tokio::test]
async fn sparse_and_dense_agree_over_http() {
    let s = Server::start().await;
    // A 40 x 40 grid graph: lambda_2 = 2 - 2 cos(pi / 40), multiplicity 2.
    let k = 40;
    let mut edges = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let v = i * k + j;
            if j + 1 < k {
                edges.push([v, v + 1]);
            }
            if i + 1 < k {
                edges.push([v, v + k]);
            }
        }
    }
    let want = 2.0 - 2.0 * (std::f64::consts::PI / k as f64).cos();
    for method in ["dense", "sparse"] {
        let r = s
            .post(
                "/v1/graph/spectrum",
                &json!({"n": k * k, "edges": edges, "method": method}),
            )
            .await;
        assert_eq!(r.status, 200, "{}", r.text);
        assert_valid("SpectrumResponse", &r.json);
        assert_eq!(r.json["method"], method);
        assert_close(
            r.json["algebraic_connectivity"].as_f64().unwrap(),
            want,
            1e-10,
        );
    }
}

/// Every documented example is schema-valid and answered. Where a
/// `*.response.json` exists the answer must still equal it: that comparison
/// is a regression snapshot of the documented output, not evidence of
/// correctness. The values it pins are backed by closed forms elsewhere: the
/// Fig. 1 spectrum and cyclic-pursuit eigenvalues in
/// `tests/spectrum_problem_set.rs`, the problem set's incidence rows in
/// this file's first test, and its rigidity rank 6 < 7 with edge 14 or 25
/// to add in `tests/rigidity.rs`.
#[tokio::test]
async fn shipped_examples_are_valid_and_answered() {
    let s = Server::start().await;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/api/examples");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let Some(stem) = name.strip_suffix(".request.json") else {
            continue;
        };
        let (endpoint, schema) = match stem.split('_').next().unwrap() {
            "laplacian" => ("/v1/graph/laplacian", "Laplacian"),
            "spectrum" => ("/v1/graph/spectrum", "Spectrum"),
            "rigidity" => ("/v1/graph/rigidity", "Rigidity"),
            "safe" => ("/v1/control/safe-velocity", "SafeVelocity"),
            "edge" => ("/v1/optimize/edge-weights", "EdgeWeights"),
            "add" => ("/v1/optimize/add-edges", "AddEdges"),
            "step" => ("/v1/control/step", "Step"),
            "simulate" => ("/v1/simulate", "Simulate"),
            "compare" => ("/v1/compare", "Compare"),
            other => panic!("example {name} names no endpoint ({other})"),
        };
        let body: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_valid(&format!("{schema}Request"), &body);
        let r = s.post(endpoint, &body).await;
        assert_eq!(r.status, 200, "{name}: {}", r.text);
        assert_valid(&format!("{schema}Response"), &r.json);
        let expected = path.with_file_name(format!("{stem}.response.json"));
        if expected.exists() {
            // Regression snapshot (see the test's docs).
            let want: Value =
                serde_json::from_str(&std::fs::read_to_string(&expected).unwrap()).unwrap();
            assert_valid(&format!("{schema}Response"), &want);
            assert_json_close(&r.json, &want, &name);
        }
        seen += 1;
    }
    assert!(seen >= 8, "examples directory has {seen} requests");
}

/// Equal up to 1e-9 in every number (eigensolvers may differ in the last bits).
fn assert_json_close(a: &Value, b: &Value, ctx: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{ctx}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{ctx}");
            x.iter()
                .zip(y)
                .for_each(|(p, q)| assert_json_close(p, q, ctx));
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{ctx}"
            );
            x.iter()
                .for_each(|(k, v)| assert_json_close(v, &y[k], &format!("{ctx}.{k}")));
        }
        _ => assert_eq!(a, b, "{ctx}"),
    }
}

#[tokio::test]
async fn normalized_laplacians_of_fig1() {
    let s = Server::start().await;
    let degree = [2.0, 3.0, 2.0, 3.0, 2.0];
    let edges = [[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]];
    let adjacent = |i: usize, j: usize| edges.contains(&[i, j]) || edges.contains(&[j, i]);
    let r = s
        .post(
            "/v1/graph/laplacian",
            &json!({"n": 5, "edges": edges, "normalization": "random_walk"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("LaplacianResponse", &r.json);
    assert_eq!(r.json["normalization"], "random_walk");
    for (i, di) in degree.iter().enumerate() {
        for j in 0..5 {
            let want = if i == j {
                1.0
            } else if adjacent(i, j) {
                -1.0 / di
            } else {
                0.0
            };
            assert_close(r.json["laplacian"][i][j].as_f64().unwrap(), want, 1e-15);
        }
    }
    let r = s
        .post(
            "/v1/graph/spectrum",
            &json!({"n": 5, "edges": edges, "normalization": "symmetric"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SpectrumResponse", &r.json);
    let values = floats(&r.json["eigenvalues"]);
    // Trace of D^-1/2 L D^-1/2 is n; its eigenvalues lie in [0, 2).
    assert_close(values.iter().sum(), 5.0, 1e-12);
    assert_close(values[0], 0.0, 1e-12);
    assert!(
        values[4] < 2.0 - 1e-6,
        "Fig. 1 has a triangle, so it is not bipartite"
    );
    let v = floats(&r.json["fiedler_vector"]);
    let l2 = r.json["algebraic_connectivity"].as_f64().unwrap();
    for (i, (vi, di)) in v.iter().zip(degree).enumerate() {
        let mv: f64 = vi
            - (0..5)
                .filter(|&j| adjacent(i, j))
                .map(|j| v[j] / (di * degree[j]).sqrt())
                .sum::<f64>();
        assert_close(mv, l2 * vi, 1e-12);
    }
    let r = s
        .post(
            "/v1/graph/spectrum",
            &json!({"n": 3, "edges": [[0, 1], [1, 2]], "directed": true, "normalization": "symmetric"}),
        )
        .await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/normalization"]);
    let r = s
        .post(
            "/v1/graph/spectrum",
            &json!({"n": 3, "edges": [[0, 1], [1, 2]], "normalization": "random_walk", "gradient": true}),
        )
        .await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/gradient"]);
}
