//! The Fiedler answer checked by the test itself: the residual
//! ||L v - lambda_2 v|| computed here from a Laplacian built here (not the
//! self-reported `fiedler_residual`), on connected and disconnected graphs,
//! and the path graph's closed form lambda_2 = 2 - 2 cos(pi/n),
//! v_i proportional to cos(pi (i + 1/2) / n).

use connctl::app::handle;
use connctl::config::Config;
use connctl::deadline::Deadline;
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

fn spectrum(body: Value) -> Value {
    let deadline = Deadline::after(std::time::Duration::from_secs(10));
    handle(
        "/v1/graph/spectrum",
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .unwrap()
    .expect("a 200")
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// ||L v - lambda v|| with L = D - A built from the edge list.
fn residual(n: usize, edges: &[[usize; 2]], weights: &[f64], v: &[f64], lambda: f64) -> f64 {
    let mut lv = vec![0.0; n];
    for (&[i, j], &w) in edges.iter().zip(weights) {
        lv[i] += w * (v[i] - v[j]);
        lv[j] += w * (v[j] - v[i]);
    }
    lv.iter()
        .zip(v)
        .map(|(a, b)| (a - lambda * b).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn path_fiedler_vector_is_the_first_cosine_mode() {
    for n in [2usize, 5, 7, 12] {
        let edges: Vec<[usize; 2]> = (0..n - 1).map(|i| [i, i + 1]).collect();
        let out = spectrum(json!({"n": n, "edges": edges}));
        let pi = std::f64::consts::PI;
        let l2 = out["algebraic_connectivity"].as_f64().unwrap();
        assert!(
            (l2 - (2.0 - 2.0 * (pi / n as f64).cos())).abs() < 1e-12,
            "n = {n}"
        );
        let v = vector(&out["fiedler_vector"]);
        let c: Vec<f64> = (0..n)
            .map(|i| (pi * (i as f64 + 0.5) / n as f64).cos())
            .collect();
        let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        // Unit length, first entry positive (the documented sign rule).
        for (a, b) in v.iter().zip(&c) {
            assert!((a - b / norm).abs() < 1e-9, "n = {n}: {v:?}");
        }
    }
}

#[test]
fn fiedler_residuals_computed_here_are_small_on_random_graphs() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for trial in 0..20 {
        let n = rng.random_range(3..40usize);
        let mut edges = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if rng.random::<f64>() < 0.25 {
                    edges.push([i, j]);
                }
            }
        }
        let w: Vec<f64> = edges.iter().map(|_| rng.random_range(0.1..3.0)).collect();
        let out = spectrum(json!({"n": n, "edges": edges, "weights": w}));
        let (Some(l2), Some(v)) = (
            out["algebraic_connectivity"].as_f64(),
            out.get("fiedler_vector"),
        ) else {
            panic!("trial {trial}: {out}");
        };
        let v = vector(v);
        let unit = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((unit - 1.0).abs() < 1e-12, "trial {trial}: unit length");
        let r = residual(n, &edges, &w, &v, l2);
        let scale = 2.0 * w.iter().fold(0.0f64, |a, &b| a.max(b)) * n as f64;
        assert!(r <= 1e-10 * scale, "trial {trial}: residual {r}");
        // The reported residual is the true one.
        let reported = out["fiedler_residual"].as_f64().unwrap();
        assert!(
            (reported - r).abs() <= 1e-10 * scale,
            "trial {trial}: reported {reported}, true {r}"
        );
        if out["connected"] == json!(false) {
            assert!(l2.abs() < 1e-9);
        }
    }
}

#[test]
fn disconnected_graphs_answer_lambda2_zero_with_a_true_null_vector() {
    // Two triangles: lambda_2 = 0 and the Fiedler vector lies in the null space.
    let edges = [[0, 1], [1, 2], [0, 2], [3, 4], [4, 5], [3, 5]];
    let out = spectrum(json!({"n": 6, "edges": edges}));
    assert_eq!(out["connected"], json!(false));
    assert_eq!(out["algebraic_connectivity"].as_f64().unwrap(), 0.0);
    let v = vector(&out["fiedler_vector"]);
    assert!(residual(6, &edges, &[1.0; 6], &v, 0.0) < 1e-14);
    // Orthogonal to the all-ones vector, unit length.
    assert!(v.iter().sum::<f64>().abs() < 1e-12);
    assert!((v.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
}
