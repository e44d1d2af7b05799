//! Step values over HTTP: each law at non-default parameters on a small
//! configuration, against its formula from laws.md written out here (the
//! in-process closed forms are in `tests/law_closed_forms.rs`; these check
//! that the wire form carries every parameter to the law and back).

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};

type P2 = [f64; 2];

async fn controls(s: &Server, body: Value) -> (Vec<P2>, Value) {
    let r = s.post("/v1/control/step", &body).await;
    assert_eq!(r.status, 200, "{}", r.json);
    assert_valid("StepResponse", &r.json);
    let u = r.json["controls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect();
    (u, r.json)
}

fn close(a: &[P2], b: &[P2], tol: f64) {
    for (p, q) in a.iter().zip(b) {
        assert!(
            (p[0] - q[0]).abs() <= tol && (p[1] - q[1]).abs() <= tol,
            "{a:?} vs {b:?}"
        );
    }
    assert_eq!(a.len(), b.len());
}

const X: [P2; 3] = [[0.0, 0.0], [0.6, 0.2], [0.3, 0.7]];

#[tokio::test]
async fn task_laws_carry_their_parameters_over_http() {
    let s = Server::start().await;
    let x = X.to_vec();
    // consensus on an explicit weighted path 0-1-2: u = -k L x.
    let (k, w) = (0.7, [2.0, 0.5]);
    let (u, _) = controls(
        &s,
        json!({"positions": x, "law": {"kind": "consensus", "gain": k},
               "graph": {"edges": [[0, 1], [1, 2]], "weights": w}}),
    )
    .await;
    let e01 = [x[0][0] - x[1][0], x[0][1] - x[1][1]];
    let e12 = [x[1][0] - x[2][0], x[1][1] - x[2][1]];
    let expect = [
        [-k * w[0] * e01[0], -k * w[0] * e01[1]],
        [
            k * w[0] * e01[0] - k * w[1] * e12[0],
            k * w[0] * e01[1] - k * w[1] * e12[1],
        ],
        [k * w[1] * e12[0], k * w[1] * e12[1]],
    ];
    close(&u, &expect, 1e-12);
    // cyclic pursuit: u_i = k (x_{i+1} - x_i).
    let k = 1.3;
    let (u, j) = controls(
        &s,
        json!({"positions": x, "law": {"kind": "cyclic_pursuit", "gain": k}}),
    )
    .await;
    let expect: Vec<P2> = (0..3)
        .map(|i| {
            [
                k * (x[(i + 1) % 3][0] - x[i][0]),
                k * (x[(i + 1) % 3][1] - x[i][1]),
            ]
        })
        .collect();
    close(&u, &expect, 1e-12);
    assert_eq!(j["directed"], json!(true));
    // goal, reach mode with d*: k (||x - g||^2 - d*^2)(g - x), then the speed limit.
    let (k, d, g, umax) = (2.0, 0.3, [1.0, 1.0], 0.5);
    let (u, j) = controls(
        &s,
        json!({"positions": x, "goal": g, "u_max": umax,
               "law": {"kind": "goal", "gain": k, "mode": "reach", "distance": d}}),
    )
    .await;
    let expect: Vec<P2> = x
        .iter()
        .map(|p| {
            let e = (p[0] - g[0]).powi(2) + (p[1] - g[1]).powi(2) - d * d;
            let v = [k * e * (g[0] - p[0]), k * e * (g[1] - p[1])];
            let s = (umax / v[0].hypot(v[1])).min(1.0);
            [v[0] * s, v[1] * s]
        })
        .collect();
    close(&u, &expect, 1e-12);
    assert!(j["diagnostics"]["saturated"].as_u64().unwrap() >= 1);
    // repulsion, inverse square within the influence only.
    let (k, reach) = (0.9, 0.35);
    let (u, _) = controls(
        &s,
        json!({"positions": x, "obstacles": [{"center": [0.6, 0.0], "radius": 0.1}],
               "law": {"kind": "obstacle_repulsion", "gain": k, "influence": reach, "falloff": "inverse_square"}}),
    )
    .await;
    let expect: Vec<P2> = x
        .iter()
        .map(|p| {
            let v = [p[0] - 0.6, p[1]];
            let r = v[0].hypot(v[1]);
            if r > 0.1 + reach {
                [0.0, 0.0]
            } else {
                [k * v[0] / (r * r), k * v[1] / (r * r)]
            }
        })
        .collect();
    assert!(expect[1] != [0.0, 0.0] && expect[0] == [0.0, 0.0]);
    close(&u, &expect, 1e-12);
}

#[tokio::test]
async fn connectivity_laws_carry_their_parameters_over_http() {
    let s = Server::start().await;
    let x = X.to_vec();
    // edge tension: u_i = -k sum (2 delta - d)/(delta - d)^2 x_ij on the
    // links within delta - eps (here all three pairs).
    let (delta, eps, k) = (1.1, 0.2, 0.45);
    let (u, j) = controls(
        &s,
        json!({"positions": x, "law": {"kind": "edge_tension", "delta": delta, "epsilon": eps, "gain": k}}),
    )
    .await;
    assert_eq!(j["state"]["links"], json!([[0, 1], [0, 2], [1, 2]]));
    let mut expect = vec![[0.0; 2]; 3];
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let xij = [x[i][0] - x[j][0], x[i][1] - x[j][1]];
        let d = xij[0].hypot(xij[1]);
        let c = k * (2.0 * delta - d) / (delta - d).powi(2);
        for t in 0..2 {
            expect[i][t] -= c * xij[t];
            expect[j][t] += c * xij[t];
        }
    }
    close(&u, &expect, 1e-12);
    // hybrid links with a nominal consensus: u = u_nom - k grad psi, psi
    // zero on links shorter than the add radius: here u = u_nom.
    let (u, j) = controls(
        &s,
        json!({"positions": x, "law": {"kind": "hybrid_links", "range": 2.0, "add_radius": 1.5, "gain": 3.0,
               "nominal": {"kind": "consensus", "gain": 0.2}}}),
    )
    .await;
    let c = [
        (x[0][0] + x[1][0] + x[2][0]) / 3.0,
        (x[0][1] + x[1][1] + x[2][1]) / 3.0,
    ];
    // Complete-graph consensus: u_i = -k sum_j (x_i - x_j) = -k n (x_i - c).
    let expect: Vec<P2> = x
        .iter()
        .map(|p| [-0.2 * 3.0 * (p[0] - c[0]), -0.2 * 3.0 * (p[1] - c[1])])
        .collect();
    close(&u, &expect, 1e-12);
    assert_eq!(j["state"]["links"], json!([[0, 1], [0, 2], [1, 2]]));
    // lambda2_max: speeds within rho / tau, and the SDP's t reported.
    let (rho, tau) = (0.03, 0.6);
    let (u, j) = controls(
        &s,
        json!({"positions": x, "law": {"kind": "lambda2_max", "range": 1.0, "trust_region": rho, "tau": tau, "min_separation": 0.1}}),
    )
    .await;
    assert!(u
        .iter()
        .all(|v| v[0].hypot(v[1]) <= rho / tau * (1.0 + 1e-6)));
    assert!(u.iter().any(|v| v[0].hypot(v[1]) > 0.5 * rho / tau));
    assert_eq!(j["diagnostics"]["sdp"]["status"], "solved");
    // Three agents: the subspace is the whole complement of 1 (order 2).
    assert_eq!(j["diagnostics"]["sdp"]["method"], "subspace");
    assert_eq!(j["diagnostics"]["sdp"]["subspace_order"], 2);
    assert!(
        j["diagnostics"]["sdp"]["lambda2_linearized"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}
