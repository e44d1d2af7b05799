//! The safe-velocity QP checked from first principles: every barrier row is
//! rebuilt here from the positions with the formulas of laws.md (pairs,
//! obstacles with the margin r + D_s/2, walls, kept edges), never with the
//! code's row builder; optimality is checked by KKT on the rows found
//! active here; and two answers are known in closed form.

use connctl::app::handle;
use connctl::config::Config;
use connctl::deadline::Deadline;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

type P2 = [f64; 2];

fn solve(body: Value) -> Value {
    let deadline = Deadline::after(std::time::Duration::from_secs(20));
    handle(
        "/v1/control/safe-velocity",
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .unwrap()
    .expect("a 200")
}

fn points(v: &Value) -> Vec<P2> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
        .collect()
}

/// A row a^T u <= b over the stacked velocities.
struct Row {
    a: Vec<(usize, f64)>,
    b: f64,
}

fn alpha(cubic: bool, h: f64) -> f64 {
    if cubic {
        h * h * h
    } else {
        h
    }
}

#[allow(clippy::too_many_arguments)]
fn rows(
    x: &[P2],
    ds: f64,
    gamma: f64,
    cubic: bool,
    obstacles: &[(P2, f64)],
    workspace: Option<(P2, P2)>,
    keep: &[[usize; 2]],
    range: f64,
) -> Vec<Row> {
    let n = x.len();
    let mut out = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let d = [x[i][0] - x[j][0], x[i][1] - x[j][1]];
            let h = d[0] * d[0] + d[1] * d[1] - ds * ds;
            out.push(Row {
                a: vec![
                    (2 * i, -2.0 * d[0]),
                    (2 * i + 1, -2.0 * d[1]),
                    (2 * j, 2.0 * d[0]),
                    (2 * j + 1, 2.0 * d[1]),
                ],
                b: gamma * alpha(cubic, h),
            });
        }
        for &(c, r) in obstacles {
            let d = [x[i][0] - c[0], x[i][1] - c[1]];
            let m = r + ds / 2.0;
            out.push(Row {
                a: vec![(2 * i, -2.0 * d[0]), (2 * i + 1, -2.0 * d[1])],
                b: gamma * alpha(cubic, d[0] * d[0] + d[1] * d[1] - m * m),
            });
        }
        if let Some((lo, hi)) = workspace {
            let r = ds / 2.0;
            // Distance of the disc to each wall, h' = +-u.
            for (col, sign, h) in [
                (2 * i, 1.0, x[i][0] - r - lo[0]),
                (2 * i, -1.0, hi[0] - r - x[i][0]),
                (2 * i + 1, 1.0, x[i][1] - r - lo[1]),
                (2 * i + 1, -1.0, hi[1] - r - x[i][1]),
            ] {
                out.push(Row {
                    a: vec![(col, -sign)],
                    b: gamma * alpha(cubic, h),
                });
            }
        }
    }
    for &[i, j] in keep {
        let d = [x[i][0] - x[j][0], x[i][1] - x[j][1]];
        out.push(Row {
            a: vec![
                (2 * i, 2.0 * d[0]),
                (2 * i + 1, 2.0 * d[1]),
                (2 * j, -2.0 * d[0]),
                (2 * j + 1, -2.0 * d[1]),
            ],
            b: gamma * alpha(cubic, range * range - d[0] * d[0] - d[1] * d[1]),
        });
    }
    out
}

fn dot(a: &[(usize, f64)], u: &[f64]) -> f64 {
    a.iter().map(|&(k, v)| v * u[k]).sum()
}

#[test]
fn every_row_holds_and_kkt_holds_on_random_scenes() {
    for seed in 0..12u64 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let n = 6;
        let cubic = seed % 2 == 0;
        let (ds, gamma, u_max, range) = (0.2, if cubic { 40.0 } else { 3.0 }, 0.3, 1.4);
        // Agents spread so no row is violated at the start.
        let mut x: Vec<P2> = Vec::new();
        while x.len() < n {
            let p = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            let far = x
                .iter()
                .all(|q: &P2| (p[0] - q[0]).hypot(p[1] - q[1]) > 0.35);
            let clear = (p[0] - 0.1).hypot(p[1] + 0.1) > 0.3 + ds;
            if far && clear {
                x.push(p);
            }
        }
        let nominal: Vec<P2> = (0..n)
            .map(|_| [rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5)])
            .collect();
        let obstacles = [([0.1, -0.1], 0.15)];
        let workspace = ([-1.3, -1.3], [1.3, 1.3]);
        let keep: Vec<[usize; 2]> = (1..n)
            .map(|j| [0, j])
            .filter(|&[i, j]| (x[i][0] - x[j][0]).hypot(x[i][1] - x[j][1]) < range * 0.95)
            .collect();
        let out = solve(json!({
            "positions": x, "nominal": nominal, "safety_distance": ds, "gamma": gamma,
            "barrier": if cubic { "cubic" } else { "linear" }, "u_max": u_max,
            "obstacles": [{"center": obstacles[0].0, "radius": obstacles[0].1}],
            "workspace": {"min": workspace.0, "max": workspace.1},
            "keep_edges": keep, "range": range,
        }));
        assert_eq!(out["status"], "solved", "seed {seed}: {out}");
        let u: Vec<f64> = points(&out["controls"]).into_iter().flatten().collect();
        let all = rows(
            &x,
            ds,
            gamma,
            cubic,
            &obstacles,
            Some(workspace),
            &keep,
            range,
        );
        let tol = 1e-6;
        for (k, r) in all.iter().enumerate() {
            assert!(
                dot(&r.a, &u) <= r.b + tol * (1.0 + r.b.abs()),
                "seed {seed}: row {k} violated"
            );
        }
        for i in 0..n {
            assert!(
                u[2 * i].hypot(u[2 * i + 1]) <= u_max,
                "seed {seed}: speed limit"
            );
        }
        // KKT: u - u_nom = -sum_k mu_k a_k, mu >= 0, over the rows active here
        // (and the speed cones at their limit, normal u_i / ||u_i||).
        let mut normals: Vec<DVector<f64>> = Vec::new();
        for r in &all {
            if dot(&r.a, &u) >= r.b - 1e-5 * (1.0 + r.b.abs()) {
                let mut a = DVector::zeros(2 * n);
                r.a.iter().for_each(|&(k, v)| a[k] = v);
                normals.push(a);
            }
        }
        for i in 0..n {
            let s = u[2 * i].hypot(u[2 * i + 1]);
            if s >= u_max * (1.0 - 1e-6) {
                let mut a = DVector::zeros(2 * n);
                a[2 * i] = u[2 * i] / s;
                a[2 * i + 1] = u[2 * i + 1] / s;
                normals.push(a);
            }
        }
        let r = DVector::from_iterator(2 * n, (0..2 * n).map(|k| -(u[k] - nominal[k / 2][k % 2])));
        if normals.is_empty() {
            assert!(r.norm() < 1e-6, "seed {seed}: nothing active, so u = u_nom");
            continue;
        }
        let a = DMatrix::from_columns(&normals);
        let mu = a.clone().svd(true, true).solve(&r, 1e-12).unwrap();
        let residual = (&a * &mu - &r).norm();
        assert!(
            residual < 1e-4 * (1.0 + r.norm()),
            "seed {seed}: stationarity residual {residual}"
        );
        assert!(
            mu.iter().all(|&m| m > -1e-4),
            "seed {seed}: a negative multiplier {mu}"
        );
    }
}

#[test]
fn head_on_pair_meets_at_the_barrier_in_closed_form() {
    // Agents at (-d/2, 0) and (d/2, 0) driving at each other with speed v:
    // by symmetry u = (a, 0), (-a, 0) and the pair row 4 d a <= gamma h.
    let (d, v, ds, gamma) = (0.5, 1.0, 0.2, 2.0);
    let out = solve(json!({
        "positions": [[-d / 2.0, 0], [d / 2.0, 0]], "nominal": [[v, 0], [-v, 0]],
        "safety_distance": ds, "gamma": gamma, "barrier": "linear",
    }));
    let u = points(&out["controls"]);
    let a = gamma * (d * d - ds * ds) / (4.0 * d);
    assert!(a < v);
    assert!(
        (u[0][0] - a).abs() < 1e-7 && (u[1][0] + a).abs() < 1e-7,
        "{u:?} vs {a}"
    );
    assert!(u[0][1].abs() < 1e-7 && u[1][1].abs() < 1e-7);
    assert_eq!(out["active_constraints"][0]["kind"], "pair");
}

#[test]
fn agent_approaching_an_obstacle_slows_to_its_margin_r_plus_half_ds() {
    // An agent at distance rho from a disc obstacle of radius r driving at
    // its centre: 2 rho a <= gamma alpha(rho^2 - (r + D_s/2)^2).
    let (rho, r, ds, v) = (0.6, 0.2, 0.3, 2.0);
    for (barrier, gamma, cubic) in [("linear", 1.5, false), ("cubic", 30.0, true)] {
        let out = solve(json!({
            "positions": [[rho, 0]], "nominal": [[-v, 0]], "safety_distance": ds, "gamma": gamma,
            "barrier": barrier, "obstacles": [{"center": [0, 0], "radius": r}],
        }));
        let u = points(&out["controls"]);
        let m = r + ds / 2.0;
        let a = gamma * alpha(cubic, rho * rho - m * m) / (2.0 * rho);
        assert!(a < v);
        assert!((u[0][0] + a).abs() < 1e-7, "{barrier}: {u:?} vs {a}");
        // Backing out is never restricted.
        let out = solve(json!({
            "positions": [[rho, 0]], "nominal": [[v, 0]], "safety_distance": ds, "gamma": gamma,
            "barrier": barrier, "obstacles": [{"center": [0, 0], "radius": r}],
        }));
        assert!((points(&out["controls"])[0][0] - v).abs() < 1e-7);
    }
}

/// Pruning drops a pair only when its row cannot bind: under a box limit
/// u_max an agent's fastest speed is sqrt(d) u_max (the box's corner), so a
/// linear barrier's pair row 2 (p_i - p_j).(u_i - u_j) >= -gamma (d^2 - D^2)
/// can bind iff 2 d V > gamma (d^2 - D^2) with V = 2 sqrt(dim) u_max the
/// fastest closing speed, i.e. below d* = v + sqrt(v^2 + D^2), v = V /
/// gamma. A pair 3 % inside it is kept, 3 % outside it is pruned.
#[test]
fn a_box_limit_prunes_at_the_corner_speed_of_the_box() {
    let (ds, gamma, u_max) = (0.2_f64, 1.0_f64, 2.0_f64);
    for dim in [2_usize, 3] {
        let v = 2.0 * (dim as f64).sqrt() * u_max / gamma;
        let cutoff = v + (v * v + ds * ds).sqrt();
        for (factor, kept) in [(0.97, 1), (1.03, 0)] {
            let d = factor * cutoff;
            let mut far = vec![0.0; dim];
            far[0] = d;
            let r = solve(json!({
                "positions": [vec![0.0; dim], far],
                "nominal": [vec![0.0; dim], vec![0.0; dim]],
                "safety_distance": ds, "gamma": gamma, "barrier": "linear",
                "u_max": u_max, "speed_norm": "box",
            }));
            assert_eq!(
                r["pairs_considered"], kept,
                "{dim}-D pair at {factor} x the cutoff {cutoff:.3} m: {r}"
            );
        }
    }
}

/// One filtered `control/step` of two agents pulled apart by their own
/// goals, the graph's edge kept: the agents' x-velocities.
fn kept_graph_edge_step(gap: f64, range: f64, gamma: f64) -> (f64, f64) {
    let deadline = Deadline::after(std::time::Duration::from_secs(20));
    let body = json!({
        "law": {"kind": "goal", "mode": "all", "gain": 1.0},
        "positions": [[0.0, 0.0], [gap, 0.0]],
        "goal": [[-5.0, 0.0], [gap + 5.0, 0.0]],
        "graph": {"edges": [[0, 1]]},
        "filter": {"range": range, "keep_graph_edges": true, "gamma": gamma, "barrier": "linear"},
        "dt": 0.05,
    });
    let out = handle(
        "/v1/control/step",
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .unwrap()
    .expect("a 200");
    let u = points(&out["controls"]);
    assert!(u[0][1].abs() < 1e-7 && u[1][1].abs() < 1e-7, "{u:?}");
    (u[0][0], u[1][0])
}

#[test]
fn keep_graph_edges_keeps_the_edges_within_the_range_and_no_other() {
    // Within the range, the kept edge's row 2 d (u1 - u0) <= gamma (R^2 - d^2)
    // binds against the goals' pull of 10 m/s apart; by symmetry each agent
    // gives up half the excess. R = 1.5 tells R^2 from 2 R and from R / R.
    let (d, r, gamma) = (1.2, 1.5, 1.0);
    let (u0, u1) = kept_graph_edge_step(d, r, gamma);
    let apart = gamma * (r * r - d * d) / (2.0 * d);
    assert!((u1 - u0 - apart).abs() < 1e-6, "{} vs {apart}", u1 - u0);
    assert!((u0 + u1).abs() < 1e-6, "symmetric: {u0} {u1}");
    // Beyond the range (d^2 = 2.56 < 2 R = 3) the edge is not kept: the
    // goals' pull goes through untouched.
    let (u0, u1) = kept_graph_edge_step(1.6, r, gamma);
    assert!(
        (u0 + 5.0).abs() < 1e-6 && (u1 - 5.0).abs() < 1e-6,
        "{u0} {u1}"
    );
}
