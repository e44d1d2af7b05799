//! The convex-program endpoints over a real socket, validated against openapi.yaml.

use crate::common::{assert_valid, Server};
use serde_json::json;

#[tokio::test]
async fn safe_velocity_solves_and_reports_active_rows() {
    let s = Server::start().await;
    let body = json!({"positions": [[0, 0], [0.5, 0]], "nominal": [[1, 0], [-1, 0]], "gamma": 1, "barrier": "linear"});
    let r = s.post("/v1/control/safe-velocity", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SafeVelocityResponse", &r.json);
    assert_eq!(r.json["status"], "solved");
    assert_eq!(r.json["active_constraints"][0]["kind"], "pair");
    let closing =
        r.json["controls"][0][0].as_f64().unwrap() - r.json["controls"][1][0].as_f64().unwrap();
    assert!((closing - (0.25 - 0.0225) / 1.0).abs() < 1e-7, "{closing}");
}

#[tokio::test]
async fn safe_velocity_infeasible_is_relaxed_with_slacks() {
    let s = Server::start().await;
    let body =
        json!({"positions": [[0, 0], [0.05, 0]], "nominal": [[0, 0], [0, 0]], "u_max": 0.001});
    let r = s.post("/v1/control/safe-velocity", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("SafeVelocityResponse", &r.json);
    assert_eq!(r.json["status"], "infeasible_relaxed");
    assert!(r.json["slacks"][0]["slack"].as_f64().unwrap() > 0.0);
    assert!(r.json["controls"].is_array());
}

#[tokio::test]
async fn edge_weights_of_k5_are_uniform() {
    let s = Server::start().await;
    let edges: Vec<[usize; 2]> = (0..5)
        .flat_map(|i| (i + 1..5).map(move |j| [i, j]))
        .collect();
    let r = s
        .post(
            "/v1/optimize/edge-weights",
            &json!({"n": 5, "edges": edges}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("EdgeWeightsResponse", &r.json);
    assert!((r.json["lambda2"].as_f64().unwrap() - 0.5).abs() < 1e-6);
    assert!((r.json["lambda2_check"].as_f64().unwrap() - 0.5).abs() < 1e-6);
}

#[tokio::test]
async fn convex_program_rejections_name_the_field() {
    let s = Server::start().await;
    let cases: [(&str, &str, &[&str]); 12] = [
        // No agents: the state's own error, not one per-agent error per filter field.
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [], "nominal": [], "radii": [0.5], "keep_edges": [[0, 1]], "range": 1}"#,
            &["/positions"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0]], "nominal": []}"#,
            &["/nominal"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0]], "nominal": [[0, 0]], "gamma": -1}"#,
            &["/gamma"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0]], "nominal": [[0, 0]], "obstacles": [{"center": [0, 0], "radius": -0.1}]}"#,
            &["/obstacles/0/radius"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0], [1, 1]], "nominal": [[0, 0], [0, 0]], "keep_edges": [[0, 1]]}"#,
            &["/range"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0]], "nominal": [[0, 0]], "settings": {"eps_abs": 2}}"#,
            &["/settings/eps_abs"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0, 0, 0]], "nominal": [[0, 0]]}"#,
            &["/positions/0", "/nominal/0"],
        ),
        // One dimension per request: a 3-D row in a 2-D team, a 2-D nominal for a 3-D team.
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0], [1, 0, 0]], "nominal": [[0, 0], [0, 0]]}"#,
            &["/positions/1"],
        ),
        (
            "/v1/control/safe-velocity",
            r#"{"positions": [[0, 0, 0]], "nominal": [[0, 0]]}"#,
            &["/nominal/0"],
        ),
        (
            "/v1/optimize/edge-weights",
            r#"{"n": 3, "edges": [[0, 1]]}"#,
            &["/edges"],
        ),
        (
            "/v1/optimize/edge-weights",
            r#"{"n": 3, "edges": [[0, 1], [1, 2]], "costs": [1]}"#,
            &["/costs"],
        ),
        (
            "/v1/optimize/edge-weights",
            r#"{"n": 3, "edges": [[0, 1], [1, 2]], "budget": 0}"#,
            &["/budget"],
        ),
    ];
    for (path, body, want) in cases {
        let r = s.post_raw(path, body).await;
        r.assert_problem(422);
        assert_eq!(r.pointers(), want, "{path} {body}");
    }
}

#[tokio::test]
async fn too_many_agents_is_422() {
    let s = Server::with_config(connctl::config::Config {
        max_agents: 3,
        ..Default::default()
    })
    .await;
    let body = json!({"positions": [[0, 0], [1, 0], [2, 0], [3, 0]], "nominal": [[0, 0], [0, 0], [0, 0], [0, 0]]});
    let r = s.post("/v1/control/safe-velocity", &body).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), ["/positions"]);
}

#[tokio::test]
async fn large_scale_methods_bracket_the_optimum() {
    for method in ["supergradient", "dual_embedding"] {
        large_scale_bracket(method).await;
    }
}

async fn large_scale_bracket(method: &str) {
    let s = Server::start().await;
    let edges: Vec<[usize; 2]> = (0..5)
        .flat_map(|i| (i + 1..5).map(move |j| [i, j]))
        .collect();
    let r = s
        .post(
            "/v1/optimize/edge-weights",
            &json!({"n": 5, "edges": edges, "method": method}),
        )
        .await;
    assert_eq!(r.json["method"], method);
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("EdgeWeightsResponse", &r.json);
    let (lo, hi) = (
        r.json["lower_bound"].as_f64().unwrap(),
        r.json["upper_bound"].as_f64().unwrap(),
    );
    assert!(lo <= 0.5 + 1e-9 && 0.5 <= hi + 1e-9, "[{lo}, {hi}]");
    // K5's optimum 0.5 (uniform weights 1/10, lambda_2 = 5/10): [0, inf]
    // would bracket it too. Both methods certify the optimal weights; the
    // dual embedding closes the gap to 1e-3, the supergradient's rank-one
    // dual stays above (K5's lambda_2 is 4-fold), within 3x.
    assert!(lo >= 0.5 * (1.0 - 1e-3), "{method}: [{lo}, {hi}]");
    let width = if method == "dual_embedding" {
        1e-3 * hi
    } else {
        1.0
    };
    assert!(hi - lo <= width, "{method}: [{lo}, {hi}]");
}
