//! The safety filters of every robot model (`dynamics.md` §4), through the
//! request path: closed forms, limits that hold exactly, invariance in closed
//! loop under the filter's own answers, the Robotarium's unicycle
//! certificate rebuilt row by row, and bad input with pointers.

use connctl::app::{handle, ServiceError};
use connctl::config::Config;
use connctl::deadline::Deadline;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

fn filter(body: Value) -> Result<Value, ServiceError> {
    handle(
        "/v1/control/safe-velocity",
        body.to_string().as_bytes(),
        &Config::default(),
        &Deadline::never(),
    )
    .expect("the endpoint exists")
}

fn ok(body: Value) -> Value {
    let r = filter(body.clone()).unwrap_or_else(|e| panic!("{e:?} for {body}"));
    assert!(r["controls"].is_array(), "{r}");
    r
}

fn controls(r: &Value) -> Vec<Vec<f64>> {
    r["controls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| {
            u.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn pointers(e: ServiceError) -> Vec<String> {
    match e {
        ServiceError::Invalid(i) => i.0.into_iter().map(|x| x.pointer).collect(),
        other => panic!("expected a 422, got {other:?}"),
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn two_single_integrators_head_on_in_space_meet_the_closed_form() {
    // Along the unit direction e = (1, 2, 2) / 3: p = -+ x0 e, u^ = +- V e.
    let e = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    let (x0, v, ds, gamma) = (0.5, 1.0, 0.15, 3.0);
    for (barrier, alpha) in [("linear", 1.0_f64), ("cubic", 3.0)] {
        let at = |s: f64| e.map(|c| s * c);
        let r = ok(json!({
            "positions": [at(-x0), at(x0)], "nominal": [at(v), at(-v)],
            "safety_distance": ds, "gamma": gamma, "barrier": barrier,
        }));
        assert_eq!(r["dim"], 3);
        let d = 2.0 * x0;
        let h = d * d - ds * ds;
        let a = gamma * h.powf(alpha);
        assert!(
            4.0 * d * v > a,
            "the row must be active for the check to mean anything"
        );
        let speed = a / (4.0 * d);
        let u = controls(&r);
        for k in 0..3 {
            assert!((u[0][k] - speed * e[k]).abs() < 1e-7, "{barrier}: {u:?}");
            assert!((u[1][k] + speed * e[k]).abs() < 1e-7, "{barrier}: {u:?}");
        }
    }
}

#[test]
fn heterogeneous_radii_keep_the_sum_of_the_radii() {
    // Radii 0.1 and 0.3: D = 0.4, not 2 x either.
    let (x0, v, gamma) = (0.5, 1.0, 2.0);
    let r = ok(json!({
        "positions": [[-x0, 0.0], [x0, 0.0]], "nominal": [[v, 0.0], [-v, 0.0]],
        "radii": [0.1, 0.3], "gamma": gamma, "barrier": "linear",
    }));
    let d = 2.0 * x0;
    let speed = gamma * (d * d - 0.16) / (4.0 * d);
    let u = controls(&r);
    assert!(
        (u[0][0] - speed).abs() < 1e-7 && (u[1][0] + speed).abs() < 1e-7,
        "{u:?}"
    );
    let both = filter(
        json!({"positions": [[0, 0]], "nominal": [[0, 0]], "radii": [0.1], "safety_distance": 0.2}),
    );
    assert_eq!(pointers(both.unwrap_err()), ["/radii"]);
}

#[test]
fn a_moving_obstacle_shifts_the_row_by_its_velocity() {
    // Agent at the origin wanting +x, obstacle at (1, 0) coming at w = (-0.5, 0):
    // -2 (p - c) . u <= gamma (|p - c|^2 - m^2) - 2 (p - c) . w, p - c = (-1, 0).
    let (gamma, rho, ds) = (1.0, 0.3, 0.2);
    let m = rho + ds / 2.0;
    let r = ok(json!({
        "positions": [[0.0, 0.0]], "nominal": [[2.0, 0.0]], "safety_distance": ds,
        "gamma": gamma, "barrier": "linear",
        "obstacles": [{"center": [1.0, 0.0], "radius": rho, "velocity": [-0.5, 0.0]}],
    }));
    // 2 u_x <= gamma (1 - m^2) - 2 * 0.5: u_x = (gamma (1 - m^2) - 1) / 2.
    let want = (gamma * (1.0 - m * m) - 1.0) / 2.0;
    let u = controls(&r);
    assert!(
        (u[0][0] - want).abs() < 1e-7 && u[0][1].abs() < 1e-7,
        "{u:?} vs {want}"
    );
}

#[test]
fn a_unicycle_facing_a_wall_stops_at_the_barriers_boundary() {
    // theta = 0 toward x = X: v = min(v^, f gamma (X - D'/2 - x - l)), omega = 0.
    let (big_x, l, ds, gamma, f) = (1.0, 0.05, 0.15, 2.0, 0.4);
    let ds2 = ds + 2.0 * l;
    for x in [0.0, 0.5, 0.7] {
        let r = ok(json!({
            "model": {"kind": "unicycle", "projection_distance": l},
            "poses": [[x, 0.0, 0.0]], "nominal": [[1.0, 0.0]],
            "safety_distance": ds, "gamma": gamma, "barrier": "linear", "wall_gain_factor": f,
            "workspace": {"min": [-5.0, -5.0], "max": [big_x, 5.0]},
        }));
        assert_eq!(r["model"], "unicycle");
        let g = big_x - ds2 / 2.0 - x - l;
        let u = controls(&r);
        assert!(
            (u[0][0] - (1.0f64).min(f * gamma * g)).abs() < 1e-7,
            "x = {x}: {u:?}"
        );
        assert!(u[0][1].abs() < 1e-9, "{u:?}");
    }
    // In closed loop with exact unicycle kinematics the centre settles at
    // X - D'/2 - l (X - 0.175 m at the defaults) and never passes it.
    let (mut x, dt) = (0.0f64, 1e-2);
    for _ in 0..2000 {
        let r = ok(json!({
            "model": {"kind": "unicycle"}, "poses": [[x, 0.0, 0.0]], "nominal": [[0.5, 0.0]],
            "barrier": "linear", "gamma": 2.0, "workspace": {"min": [-5.0, -5.0], "max": [big_x, 5.0]},
        }));
        x += controls(&r)[0][0] * dt;
        assert!(x <= big_x - 0.175 + 1e-9, "passed the boundary: {x}");
    }
    assert!((x - (big_x - 0.175)).abs() < 1e-3, "settled at {x}");
}

#[test]
fn robotarium_wheels_cap_a_spin_and_every_answer_fits_the_wheels() {
    let wheel = json!({"radius": 0.016, "base_length": 0.11, "max_speed": 12.5});
    let r = ok(json!({
        "model": {"kind": "unicycle", "wheel": wheel}, "poses": [[0.0, 0.0, 0.3]], "nominal": [[0.0, 10.0]],
    }));
    let u = controls(&r);
    assert!(
        u[0][0].abs() < 1e-7 && (u[0][1] - 0.2 / 0.055).abs() < 1e-6,
        "{u:?}"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    for _ in 0..40 {
        let n = 6;
        let poses: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                [
                    i as f64 * 0.4 + rng.random_range(-0.05..0.05),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(-4.0..4.0),
                ]
            })
            .collect();
        let nominal: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.random_range(-0.5..0.5), rng.random_range(-8.0..8.0)])
            .collect();
        let r = ok(json!({
            "model": {"kind": "unicycle", "wheel": wheel, "v_max": 0.15, "omega_max": 3.0},
            "poses": poses, "nominal": nominal,
        }));
        for u in controls(&r) {
            assert!(u[0].abs() <= 0.15 && u[1].abs() <= 3.0, "{u:?}");
            assert!(u[0].abs() + 0.055 * u[1].abs() <= 0.016 * 12.5, "{u:?}");
        }
    }
}

/// rps `create_unicycle_barrier_certificate_with_boundary`, rebuilt: the
/// single-integrator rows with boundary at the projection points, safety
/// radius D + 2l, pairs gamma h^3, walls 0.4 gamma (gap - D'/2)^3.
fn robotarium_rows(poses: &[[f64; 3]], nominal: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let (gamma, radius, l) = (150.0, 0.12 + 2.0 * 0.03, 0.03);
    let (bx, by) = ([-1.6, 1.6], [-1.0, 1.0]);
    let pts: Vec<[f64; 2]> = poses
        .iter()
        .map(|p| [p[0] + l * p[2].cos(), p[1] + l * p[2].sin()])
        .collect();
    let dxi: Vec<f64> = poses
        .iter()
        .zip(nominal)
        .flat_map(|(p, u)| {
            let (c, s) = (p[2].cos(), p[2].sin());
            [c * u[0] - l * s * u[1], s * u[0] + l * c * u[1]]
        })
        .collect();
    let n = poses.len();
    // Rows a x <= b over the 2n projection-point velocities.
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    let row = |cols: &[(usize, f64)], b: f64| {
        let mut a = vec![0.0; 2 * n];
        cols.iter().for_each(|&(c, v)| a[c] = v);
        (a, b)
    };
    for i in 0..n {
        for j in i + 1..n {
            let e = [pts[i][0] - pts[j][0], pts[i][1] - pts[j][1]];
            let h = e[0] * e[0] + e[1] * e[1] - radius * radius;
            rows.push(row(
                &[
                    (2 * i, -2.0 * e[0]),
                    (2 * i + 1, -2.0 * e[1]),
                    (2 * j, 2.0 * e[0]),
                    (2 * j + 1, 2.0 * e[1]),
                ],
                gamma * h.powi(3),
            ));
        }
        let k = 0.4 * gamma;
        for (col, sign, gap) in [
            (2 * i + 1, 1.0, by[1] - radius / 2.0 - pts[i][1]),
            (2 * i + 1, -1.0, -by[0] - radius / 2.0 + pts[i][1]),
            (2 * i, 1.0, bx[1] - radius / 2.0 - pts[i][0]),
            (2 * i, -1.0, -bx[0] - radius / 2.0 + pts[i][0]),
        ] {
            rows.push(row(&[(col, sign)], k * gap.powi(3)));
        }
    }
    let x = nearest_by_active_sets(&dxi, &rows);
    (0..n)
        .map(|i| {
            let (c, s) = (poses[i][2].cos(), poses[i][2].sin());
            [
                c * x[2 * i] + s * x[2 * i + 1],
                (-s * x[2 * i] + c * x[2 * i + 1]) / l,
            ]
        })
        .collect()
}

/// argmin ||x - x0||^2 subject to a_k x <= b_k, by a method the crate does
/// not use: enumerate active sets S by size, solve the equality-constrained
/// KKT system (A_S A_S^T) lambda = A_S x0 - b_S, x = x0 - A_S^T lambda, and
/// take the first with lambda >= 0 that meets every row. For this strictly
/// convex program the KKT conditions are sufficient, so that point is the
/// unique minimiser (a set with linearly dependent rows is skipped; some
/// independent subset of the optimal active set has the same solution).
fn nearest_by_active_sets(x0: &[f64], rows: &[(Vec<f64>, f64)]) -> Vec<f64> {
    let (m, d) = (rows.len(), x0.len());
    let x0v = DVector::from_column_slice(x0);
    let meets = |x: &DVector<f64>| {
        rows.iter()
            .all(|(a, b)| DVector::from_column_slice(a).dot(x) <= b + 1e-9 * (1.0 + b.abs()))
    };
    if meets(&x0v) {
        return x0.to_vec();
    }
    let mut subset: Vec<usize> = Vec::new();
    for size in 1..=m.min(d) {
        // Lexicographic k-subsets of 0..m.
        subset.clear();
        subset.extend(0..size);
        loop {
            let a = DMatrix::from_fn(size, d, |r, c| rows[subset[r]].0[c]);
            let rhs = DVector::from_fn(size, |r, _| {
                DVector::from_column_slice(&rows[subset[r]].0).dot(&x0v) - rows[subset[r]].1
            });
            if let Some(chol) = (&a * a.transpose()).cholesky() {
                let lambda = chol.solve(&rhs);
                let x = &x0v - a.transpose() * &lambda;
                if lambda.iter().all(|&l| l >= -1e-12) && meets(&x) {
                    return x.iter().copied().collect();
                }
            }
            // Next subset: bump the last index that can move.
            let Some(k) = (0..size).rev().find(|&k| subset[k] < m - size + k) else {
                break;
            };
            subset[k] += 1;
            for t in k + 1..size {
                subset[t] = subset[t - 1] + 1;
            }
        }
    }
    panic!("no active set satisfies the KKT conditions: the rows are infeasible");
}

#[test]
fn the_active_set_reference_finds_a_closed_form_projection() {
    // Onto {x1 + x2 <= 1, x1 <= 0.2} from (1, 1): the corner (0.2, 0.8) has
    // multipliers (0.2, 0.6) >= 0; the half-plane alone gives (0.5, 0.5),
    // which breaks x1 <= 0.2.
    let rows = vec![(vec![1.0, 1.0], 1.0), (vec![1.0, 0.0], 0.2)];
    let x = nearest_by_active_sets(&[1.0, 1.0], &rows);
    assert!(
        (x[0] - 0.2).abs() < 1e-12 && (x[1] - 0.8).abs() < 1e-12,
        "{x:?}"
    );
    let free = nearest_by_active_sets(&[0.1, 0.1], &rows);
    assert_eq!(free, vec![0.1, 0.1]);
}

#[test]
fn the_unicycle_filter_agrees_with_the_robotarium_formulation() {
    let mut rng = ChaCha8Rng::seed_from_u64(2017);
    let (mut binding, mut compared, mut worst) = (0, 0, 0.0f64);
    for _ in 0..300 {
        let n = 3;
        // Near the top-right corner, headed into it: walls and pairs bind.
        let poses: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    rng.random_range(1.0..1.45),
                    rng.random_range(0.5..0.85),
                    rng.random_range(-0.5..2.0),
                ]
            })
            .collect();
        let pt = |p: &[f64; 3]| [p[0] + 0.03 * p[2].cos(), p[1] + 0.03 * p[2].sin()];
        let safe = (0..n).all(|i| {
            let a = pt(&poses[i]);
            a[0] < 1.6 - 0.095
                && a[1] < 1.0 - 0.095
                && (i + 1..n).all(|j| {
                    let b = pt(&poses[j]);
                    (a[0] - b[0]).hypot(a[1] - b[1]) > 0.19
                })
        });
        if !safe {
            continue;
        }
        // Nominals with ||u|| < 0.185: rps's magnitude threshold and octagon stay inactive.
        let nominal: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.random_range(0.05..0.15), rng.random_range(-1.0..1.0)])
            .collect();
        let want = robotarium_rows(&poses, &nominal);
        let r = ok(json!({
            "model": {"kind": "unicycle", "projection_distance": 0.03},
            "poses": poses, "nominal": nominal, "safety_distance": 0.12, "gamma": 150.0,
            "wall_gain_factor": 0.4, "workspace": {"min": [-1.6, -1.0], "max": [1.6, 1.0]},
        }));
        binding += r["active_constraints"].as_array().unwrap().len();
        compared += 1;
        // Compared where the QP lives, in projection-point velocities
        // (v, l omega): the exact reference against an interior-point
        // solve to its tolerance (measured worst 7e-7 on nominals ~0.1).
        for (u, w) in controls(&r).iter().zip(&want) {
            let err = (u[0] - w[0]).hypot(0.03 * (u[1] - w[1]));
            worst = worst.max(err);
            assert!(err < 5e-6, "{u:?} vs {w:?}");
        }
    }
    assert!(
        compared >= 20 && binding >= 10,
        "{compared} states, {binding} binding rows: too few to compare"
    );
    eprintln!("{compared} states, {binding} binding rows, worst difference {worst:.1e}");
}

fn di(positions: Value, velocities: Value, nominal: Value, extra: Value) -> Value {
    let mut body = json!({
        "model": {"kind": "double_integrator", "a_max": 1.0},
        "positions": positions, "velocities": velocities, "nominal": nominal,
    });
    for (k, v) in extra.as_object().unwrap() {
        body[k] = v.clone();
    }
    body
}

/// Runs one agent toward an obstacle under the braking filter with a
/// zero-order hold; returns (smallest gap, final speed toward it, statuses).
fn brake_run(d0: f64, v0: f64, w: f64, dt: f64) -> (f64, f64, Vec<String>) {
    let (rho, r, a_max) = (0.3, 0.1, 1.0);
    let (mut p, mut v, mut c) = (d0, -v0, 0.0);
    let mut gap = f64::INFINITY;
    let mut statuses = Vec::new();
    for _ in 0..((4.0 * v0 / a_max + 1.0) / dt) as usize {
        let res = ok(json!({
            "model": {"kind": "double_integrator", "a_max": a_max},
            "positions": [[p, 0.0]], "velocities": [[v, 0.0]], "nominal": [[0.0, 0.0]],
            "radii": [r], "barrier": "linear", "gamma": 5.0,
            "obstacles": [{"center": [c, 0.0], "radius": rho, "velocity": [w, 0.0]}],
        }));
        statuses.push(res["status"].as_str().unwrap().to_string());
        let a = controls(&res)[0][0];
        p += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
        c += w * dt;
        gap = gap.min(p - c - (rho + r));
    }
    (gap, v - w, statuses)
}

#[test]
fn a_double_integrator_brakes_to_rest_at_the_braking_distance() {
    let (a_max, v0) = (1.0, 0.8);
    // From h = 0 (gap = v0^2 / 2 a_max) the filter asks for full braking.
    let d0 = 0.4 + v0 * v0 / (2.0 * a_max);
    let r = ok(di(
        json!([[d0, 0.0]]),
        json!([[-v0, 0.0]]),
        json!([[0.0, 0.0]]),
        json!({"radii": [0.1], "barrier": "linear", "obstacles": [{"center": [0.0, 0.0], "radius": 0.3}]}),
    ));
    let a = controls(&r)[0].clone();
    assert!((a[0] - a_max).abs() < 1e-6 && a[1].abs() < 1e-6, "{a:?}");
    assert_eq!(r["status"], "solved");
    // In closed loop it stops at the boundary, to O(dt), and the gap shrinks with dt.
    let coarse = brake_run(d0, v0, 0.0, 1e-2);
    let fine = brake_run(d0, v0, 0.0, 1e-3);
    assert!(fine.0 > -5e-3 && fine.0 < 1e-2, "gap {}", fine.0);
    assert!(
        fine.0.abs() <= coarse.0.abs() + 1e-9,
        "{} vs {}",
        fine.0,
        coarse.0
    );
    assert!(fine.1.abs() < 1e-2, "still moving at {}", fine.1);
    assert!(fine.2.iter().all(|s| s == "solved"), "{:?}", fine.2);
    // From farther it never comes closer than the boundary.
    let far = brake_run(d0 + 0.5, v0, 0.0, 1e-3);
    assert!(far.0 >= -1e-3, "{}", far.0);
    // Before a moving obstacle (slower, same way) the relative speed counts.
    let w = -0.3;
    let d_rel = 0.4 + (v0 + w).powi(2) / (2.0 * a_max);
    let moving = brake_run(d_rel, v0, w, 1e-3);
    assert!(
        moving.0 > -5e-3 && moving.1.abs() < 2e-2,
        "{:?}",
        (moving.0, moving.1)
    );
    // From inside the braking distance it cannot be saved, and says so.
    let r = ok(di(
        json!([[0.4 + 0.5 * v0 * v0 / (2.0 * a_max), 0.0]]),
        json!([[-v0, 0.0]]),
        json!([[0.0, 0.0]]),
        json!({"radii": [0.1], "barrier": "linear", "obstacles": [{"center": [0.0, 0.0], "radius": 0.3}]}),
    ));
    assert_eq!(r["status"], "infeasible_relaxed", "{r}");
    assert!(!r["slacks"].as_array().unwrap().is_empty());
    let a = controls(&r)[0].clone();
    assert!(norm(&a) <= a_max, "{a:?}");
}

/// Random teams of every model in closed loop on their own answers: the
/// smallest pair distance stays above its bound to O(dt).
#[test]
fn every_model_keeps_its_team_apart_in_closed_loop() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let ds = 0.2;
    for (model, dim) in [
        ("single_integrator", 2),
        ("single_integrator", 3),
        ("unicycle", 2),
        ("double_integrator", 2),
        ("double_integrator", 3),
    ] {
        let n = 6;
        let dt = 1e-2;
        let mut x: Vec<Vec<f64>> = Vec::new();
        while x.len() < n {
            let p: Vec<f64> = (0..dim).map(|_| rng.random_range(-0.6..0.6)).collect();
            if x.iter()
                .all(|q| norm(&p.iter().zip(q).map(|(a, b)| a - b).collect::<Vec<_>>()) > ds + 0.15)
            {
                x.push(p);
            }
        }
        let mut theta: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let mut vel = vec![vec![0.0; dim]; n];
        // Everybody heads for the centre: the filter must keep them apart.
        let mut worst = f64::INFINITY;
        for _ in 0..150 {
            let towards: Vec<Vec<f64>> = x.iter().map(|p| p.iter().map(|c| -c).collect()).collect();
            let body = match model {
                "single_integrator" => {
                    json!({"positions": x, "nominal": towards, "safety_distance": ds, "u_max": 1.0})
                }
                "unicycle" => {
                    let poses: Vec<[f64; 3]> =
                        (0..n).map(|i| [x[i][0], x[i][1], theta[i]]).collect();
                    let nominal: Vec<[f64; 2]> = (0..n)
                        .map(|i| {
                            [
                                0.5 * (towards[i][0] * theta[i].cos()
                                    + towards[i][1] * theta[i].sin()),
                                1.0,
                            ]
                        })
                        .collect();
                    json!({"model": {"kind": "unicycle", "v_max": 0.5, "omega_max": 4.0}, "poses": poses, "nominal": nominal, "safety_distance": ds})
                }
                _ => {
                    let nominal: Vec<Vec<f64>> = (0..n)
                        .map(|i| {
                            (0..dim)
                                .map(|k| 2.0 * (towards[i][k] - vel[i][k]))
                                .collect()
                        })
                        .collect();
                    json!({"model": {"kind": "double_integrator", "a_max": 2.0}, "positions": x, "velocities": vel, "nominal": nominal, "safety_distance": ds})
                }
            };
            let r = ok(body);
            let u = controls(&r);
            for i in 0..n {
                match model {
                    "single_integrator" => (0..dim).for_each(|k| x[i][k] += u[i][k] * dt),
                    "unicycle" => {
                        // Exact unicycle kinematics over the hold.
                        let (v, w) = (u[i][0], u[i][1]);
                        let t0 = theta[i];
                        if w.abs() > 1e-12 {
                            x[i][0] += v / w * ((t0 + w * dt).sin() - t0.sin());
                            x[i][1] -= v / w * ((t0 + w * dt).cos() - t0.cos());
                        } else {
                            x[i][0] += v * dt * t0.cos();
                            x[i][1] += v * dt * t0.sin();
                        }
                        theta[i] += w * dt;
                    }
                    _ => (0..dim).for_each(|k| {
                        x[i][k] += vel[i][k] * dt + 0.5 * u[i][k] * dt * dt;
                        vel[i][k] += u[i][k] * dt;
                    }),
                }
            }
            for i in 0..n {
                for j in i + 1..n {
                    worst = worst.min(norm(
                        &x[i]
                            .iter()
                            .zip(&x[j])
                            .map(|(a, b)| a - b)
                            .collect::<Vec<_>>(),
                    ));
                }
            }
        }
        assert!(worst >= ds - 1e-2, "{model} {dim}-D: came within {worst}");
    }
}

#[test]
fn accelerations_stay_within_their_bounds_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..30 {
        let n = 5;
        let pos: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                [
                    i as f64 * 0.5,
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                ]
            })
            .collect();
        let vel: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                ]
            })
            .collect();
        let nom: Vec<[f64; 3]> = (0..n)
            .map(|_| {
                [
                    rng.random_range(-9.0..9.0),
                    rng.random_range(-9.0..9.0),
                    0.0,
                ]
            })
            .collect();
        let bounds: Vec<f64> = (0..n).map(|_| rng.random_range(0.5..3.0)).collect();
        for form in ["braking", "ecbf"] {
            let r = ok(json!({
                "model": {"kind": "double_integrator", "a_max": bounds, "v_max": 1.5, "barrier": form},
                "positions": pos, "velocities": vel, "nominal": nom,
            }));
            for (a, m) in controls(&r).iter().zip(&bounds) {
                assert!(norm(a) <= *m, "{form}: ||a|| = {} > {m}", norm(a));
            }
        }
    }
}

#[test]
fn bad_model_input_names_the_field() {
    let cases = [
        (
            json!({"model": {"kind": "unicycle"}, "poses": [[0, 0, 0], [1, 0]], "nominal": [[0, 0], [0, 0]]}),
            vec!["/poses/1"],
        ),
        (
            json!({"model": {"kind": "unicycle"}, "positions": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/poses", "/positions"],
        ),
        (
            json!({"model": {"kind": "unicycle"}, "poses": [[0, 0, 1e12]], "nominal": [[0, 0]]}),
            vec!["/poses/0/2"],
        ),
        (
            json!({"model": {"kind": "unicycle", "v_max": 0, "omega_max": -1}, "poses": [[0, 0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/v_max", "/model/omega_max"],
        ),
        (
            json!({"model": {"kind": "unicycle", "wheel": {"radius": 0, "base_length": 0.1, "max_speed": 1}}, "poses": [[0, 0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/wheel/radius"],
        ),
        (
            json!({"model": {"kind": "unicycle"}, "poses": [[0, 0, 0]], "nominal": [[0, 0]], "u_max": 1}),
            vec!["/u_max"],
        ),
        (
            di(
                json!([[0, 0]]),
                json!([[0, 0, 0]]),
                json!([[0, 0]]),
                json!({}),
            ),
            vec!["/velocities/0"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/velocities"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": [1, -1]}, "positions": [[0, 0], [1, 1]], "velocities": [[0, 0], [0, 0]], "nominal": [[0, 0], [0, 0]]}),
            vec!["/model/a_max/1"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 0}, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/a_max"],
        ),
        // One model form on every endpoint: the step's tracking gain means
        // nothing to a filter whose nominal is already an acceleration, and
        // the barrier gain is given once.
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1, "velocity_gain": 2}, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/velocity_gain"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1, "gamma": 3}, "gamma": 3, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/gamma"],
        ),
        // Poles belong to the ECBF, and are rates (1/s), so positive; a
        // double integrator's speed is bounded by its v_max, not u_max.
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1, "poles": [2, 2]}, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/poles"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1, "barrier": "ecbf", "poles": [0, -1]}, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]]}),
            vec!["/model/poles/0", "/model/poles/1"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0]], "velocities": [[0, 0]], "nominal": [[0, 0]], "u_max": 1}),
            vec!["/u_max"],
        ),
        // Kept edges and the lambda_2 barrier are rows on velocities, which a
        // double integrator does not choose: refused, at the field that asks.
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0], [1, 0]], "velocities": [[0, 0], [0, 0]], "nominal": [[0, 0], [0, 0]], "range": 2, "min_lambda2": 0.1}),
            vec!["/min_lambda2"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0], [1, 0]], "velocities": [[0, 0], [0, 0]], "nominal": [[0, 0], [0, 0]], "range": 2, "keep_edges": [[0, 1]]}),
            vec!["/keep_edges"],
        ),
        (
            json!({"positions": [[0, 0, 0]], "nominal": [[0, 0, 0]], "obstacles": [{"center": [1, 1], "radius": 0.1}]}),
            vec!["/obstacles/0/center"],
        ),
        (
            json!({"positions": [[0, 0]], "nominal": [[0, 0]], "obstacles": [{"center": [1, 1], "radius": 0.1, "velocity": [1, 0, 0]}]}),
            vec!["/obstacles/0/velocity"],
        ),
        (
            json!({"positions": [[0, 0]], "nominal": [[0, 0]], "vertical_scale": 0.5, "wall_gain_factor": 0}),
            vec!["/vertical_scale", "/wall_gain_factor"],
        ),
    ];
    for (body, want) in cases {
        let mut got = pointers(filter(body.clone()).unwrap_err());
        got.sort();
        let mut want: Vec<String> = want.into_iter().map(String::from).collect();
        want.sort();
        assert_eq!(got, want, "{body}");
    }
}

fn pair_rows_hold(x: &[Vec<f64>], u: &[Vec<f64>], ds: f64, gamma: f64) -> f64 {
    // Worst -2 p_ij . (u_i - u_j) - gamma (|p_ij|^2 - D^2) (linear alpha).
    let mut worst = f64::NEG_INFINITY;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let p: Vec<f64> = x[i].iter().zip(&x[j]).map(|(a, b)| a - b).collect();
            let du: Vec<f64> = u[i].iter().zip(&u[j]).map(|(a, b)| a - b).collect();
            let lhs: f64 = -2.0 * p.iter().zip(&du).map(|(a, b)| a * b).sum::<f64>();
            worst = worst.max(lhs - gamma * (p.iter().map(|a| a * a).sum::<f64>() - ds * ds));
        }
    }
    worst
}

#[test]
fn decentralized_filters_split_each_row_and_keep_it() {
    let base = |mode: &str, nominal: Value| {
        json!({"positions": [[-0.5, 0.0], [0.5, 0.0]], "nominal": nominal, "safety_distance": 0.15,
               "gamma": 3.0, "barrier": "linear", "mode": mode})
    };
    // Symmetric head-on: each agent's half is what the joint answer gives it.
    let sym = json!([[1.0, 0.0], [-1.0, 0.0]]);
    let c = controls(&ok(base("centralized", sym.clone())));
    let r = ok(base("decentralized", sym));
    assert_eq!(r["mode"], "decentralized");
    assert_eq!(r["statuses"].as_array().unwrap().len(), 2);
    for (a, b) in controls(&r).iter().zip(&c) {
        assert!(
            (a[0] - b[0]).abs() < 1e-7 && (a[1] - b[1]).abs() < 1e-7,
            "{a:?} vs {b:?}"
        );
    }
    // Only one agent moving: the split differs from the joint optimum, the row still holds.
    let one = json!([[1.0, 0.0], [0.0, 0.0]]);
    let c = controls(&ok(base("centralized", one.clone())));
    let d = controls(&ok(base("decentralized", one)));
    assert!((c[0][0] - d[0][0]).abs() > 1e-3, "{c:?} vs {d:?}");
    let x = vec![vec![-0.5, 0.0], vec![0.5, 0.0]];
    assert!(pair_rows_hold(&x, &d, 0.15, 3.0) <= 1e-7);
    // A crowd in 3-D: every pair row holds when each agent applies its own answer.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let n = 30;
    let mut x: Vec<Vec<f64>> = Vec::new();
    while x.len() < n {
        let p: Vec<f64> = (0..3).map(|_| rng.random_range(-1.0..1.0)).collect();
        if x.iter()
            .all(|q| norm(&p.iter().zip(q).map(|(a, b)| a - b).collect::<Vec<_>>()) > 0.2)
        {
            x.push(p);
        }
    }
    let nominal: Vec<Vec<f64>> = x
        .iter()
        .map(|p| p.iter().map(|c| -2.0 * c).collect())
        .collect();
    let r = ok(
        json!({"positions": x, "nominal": nominal, "safety_distance": 0.15, "gamma": 3.0,
                      "barrier": "linear", "mode": "decentralized"}),
    );
    assert!(pair_rows_hold(&x, &controls(&r), 0.15, 3.0) <= 1e-6);
    // Agents that share no row: decentralized is centralized.
    let apart = json!({"positions": [[0.0, 0.0], [50.0, 0.0]], "nominal": [[1.0, 0.2], [-0.3, 1.0]], "u_max": 1.0,
                       "obstacles": [{"center": [0.6, 0.0], "radius": 0.2}, {"center": [50.0, 0.7], "radius": 0.3}]});
    let mut dec = apart.clone();
    dec["mode"] = json!("decentralized");
    for (a, b) in controls(&ok(dec)).iter().zip(&controls(&ok(apart))) {
        assert!(
            (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6,
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn decentralized_braking_splits_by_braking_authority() {
    // Two double integrators closing head-on, a_max 1 and 3: the shares of the
    // row are 1/4 and 3/4, and the row holds when both apply their answers.
    let r = ok(json!({
        "model": {"kind": "double_integrator", "a_max": [1.0, 3.0]},
        "positions": [[-0.5, 0.0], [0.5, 0.0]], "velocities": [[1.2, 0.0], [-1.2, 0.0]],
        "nominal": [[0.0, 0.0], [0.0, 0.0]], "safety_distance": 0.15, "barrier": "linear", "gamma": 5.0,
        "mode": "decentralized",
    }));
    let a = controls(&r);
    // The row: -n . (a_1 - a_2) <= b with n = (-1, 0) (p_1 - p_2 points to -x).
    let (d, s, big_a, gamma) = (1.0f64, -2.4f64, 4.0f64, 5.0f64);
    let root = (2.0 * big_a * (d - 0.15)).sqrt();
    let b = gamma * (root + s) + big_a * s / root;
    let lhs = a[0][0] - a[1][0];
    assert!(lhs <= b + 1e-7, "{lhs} > {b}");
    // Closing this fast the row binds (b < 0), and each agent takes exactly its share.
    assert!(b < 0.0);
    assert!((a[0][0] - 0.25 * b).abs() < 1e-6, "{a:?} vs {}", 0.25 * b);
    assert!((-a[1][0] - 0.75 * b).abs() < 1e-6, "{a:?} vs {}", 0.75 * b);
}

fn step(body: Value) -> Result<Value, ServiceError> {
    handle(
        "/v1/control/step",
        body.to_string().as_bytes(),
        &Config::default(),
        &Deadline::never(),
    )
    .expect("the endpoint exists")
}

#[test]
fn a_law_drives_unicycles_through_the_projection_point() {
    // goal (k = 0.8) at the projection point p = (x, y) + l e: u = k (g - p),
    // then v = e . u, omega = e_perp . u / l.
    let (l, k, g) = (0.05, 0.8, [1.0, 0.5]);
    let poses: [[f64; 3]; 2] = [[0.0, 0.0, 0.3], [0.4, -0.2, -2.0]];
    let r = step(json!({
        "model": {"kind": "unicycle", "projection_distance": l},
        "poses": poses, "goal": g, "law": {"kind": "goal", "gain": k},
    }))
    .unwrap();
    assert_eq!(r["model"], "unicycle");
    assert_eq!(r["mapping"]["kind"], "near_identity");
    let u = controls(&r);
    for (i, p) in poses.iter().enumerate() {
        let (c, s) = (p[2].cos(), p[2].sin());
        let q = [p[0] + l * c, p[1] + l * s];
        let w = [k * (g[0] - q[0]), k * (g[1] - q[1])];
        let (v, om) = (c * w[0] + s * w[1], (-s * w[0] + c * w[1]) / l);
        assert!(
            (u[i][0] - v).abs() < 1e-12 && (u[i][1] - om).abs() < 1e-10,
            "{i}: {:?} vs {:?}",
            u[i],
            [v, om]
        );
    }
    // With limits, the same direction scaled into them.
    let r = step(json!({
        "model": {"kind": "unicycle", "v_max": 0.1, "omega_max": 1.0,
                  "wheel": {"radius": 0.016, "base_length": 0.11, "max_speed": 12.5}},
        "poses": poses, "goal": g, "law": {"kind": "goal", "gain": k},
    }))
    .unwrap();
    for u in controls(&r) {
        assert!(
            u[0].abs() <= 0.1 && u[1].abs() <= 1.0 && u[0].abs() + 0.055 * u[1].abs() <= 0.2,
            "{u:?}"
        );
    }
}

#[test]
fn a_law_drives_double_integrators_by_velocity_tracking() {
    // a = k_v (k (g - x) - v), scaled into ||a|| <= a_max.
    let (kv, k, g) = (3.0, 0.5, [2.0, 0.0]);
    let (x, v) = ([[0.0, 0.0], [1.0, 1.0]], [[0.1, 0.0], [0.0, -0.3]]);
    let r = step(json!({
        "model": {"kind": "double_integrator", "a_max": [10.0, 0.5], "velocity_gain": kv},
        "positions": x, "velocities": v, "goal": g, "law": {"kind": "goal", "gain": k},
    }))
    .unwrap();
    assert_eq!(r["mapping"]["velocity_gain"], kv);
    let a = controls(&r);
    let want0 = [
        kv * (k * (g[0] - x[0][0]) - v[0][0]),
        kv * (k * (g[1] - x[0][1]) - v[0][1]),
    ];
    assert!(
        (a[0][0] - want0[0]).abs() < 1e-12 && (a[0][1] - want0[1]).abs() < 1e-12,
        "{:?}",
        a[0]
    );
    // Agent 1's demand exceeds 0.5: same direction, norm 0.5.
    let want1 = [
        kv * (k * (g[0] - x[1][0]) - v[1][0]),
        kv * (k * (g[1] - x[1][1]) - v[1][1]),
    ];
    let n1 = norm(&want1);
    assert!(n1 > 0.5 && (norm(&a[1]) - 0.5).abs() < 1e-12, "{:?}", a[1]);
    assert!((a[1][0] * n1 / 0.5 - want1[0]).abs() < 1e-9, "{:?}", a[1]);
    // The law's own velocities are reported.
    let w = r["velocities"].as_array().unwrap();
    assert!((w[0][0].as_f64().unwrap() - k * 2.0).abs() < 1e-12);
}

#[test]
fn a_step_with_a_model_names_the_missing_state() {
    for (body, want) in [
        (
            json!({"model": {"kind": "unicycle"}, "positions": [[0, 0]], "law": "consensus"}),
            vec!["/poses", "/positions"],
        ),
        (
            json!({"model": {"kind": "unicycle"}, "poses": [[0, 0]], "law": "consensus"}),
            vec!["/poses/0"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0]], "law": "consensus"}),
            vec!["/velocities"],
        ),
        (
            json!({"positions": [[0, 0]], "velocities": [[0, 0]], "law": "consensus"}),
            vec!["/velocities"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": -1, "velocity_gain": 0}, "positions": [[0, 0]], "velocities": [[0, 0]], "law": "consensus"}),
            vec!["/model/a_max", "/model/velocity_gain"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0], [1, 0]], "velocities": [[0, 0], [0, 0]], "law": "consensus", "filter": {"min_lambda2": 0.1, "range": 2}}),
            vec!["/filter"],
        ),
    ] {
        let mut got = pointers(step(body.clone()).unwrap_err());
        got.sort();
        assert_eq!(got, want, "{body}");
    }
}

#[test]
fn per_agent_goals_pull_each_agent_to_its_own() {
    let x = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let g = [[2.0, 2.0], [-1.0, 0.5], [0.0, -3.0]];
    let k = 0.7;
    let r = step(json!({"positions": x, "goal": g, "law": {"kind": "goal", "gain": k}})).unwrap();
    let u = controls(&r);
    for i in 0..3 {
        for c in 0..2 {
            assert!((u[i][c] - k * (g[i][c] - x[i][c])).abs() < 1e-12, "{u:?}");
        }
    }
    // The centroid mode drives the centroid to the goals' centroid.
    let r = step(
        json!({"positions": x, "goal": g, "law": {"kind": "goal", "gain": k, "mode": "centroid"}}),
    )
    .unwrap();
    let (cx, cg) = ([1.0 / 3.0, 1.0 / 3.0], [1.0 / 3.0, -1.0 / 6.0]);
    for ui in controls(&r) {
        assert!(
            (ui[0] - k * (cg[0] - cx[0])).abs() < 1e-12
                && (ui[1] - k * (cg[1] - cx[1])).abs() < 1e-12
        );
    }
    let bad = step(json!({"positions": x, "goal": [[1.0, 1.0], [2.0, 2.0]], "law": "goal"}));
    assert_eq!(pointers(bad.unwrap_err()), ["/goal"]);
}

#[test]
fn a_step_filter_scales_its_wall_rows_apart_from_its_pairs() {
    // One agent heading at the wall x = 1 under a goal law: u_x = min(u^, f gamma (1 - D/2 - x)).
    let (x, f, gamma, ds): (f64, f64, f64, f64) = (0.5, 0.4, 2.0, 0.2);
    let body = |f: f64| {
        json!({"positions": [[x, 0.0]], "goal": [5.0, 0.0], "law": {"kind": "goal", "gain": 1.0},
               "filter": {"safety_distance": ds, "gamma": gamma, "barrier": "linear", "wall_gain_factor": f,
                          "workspace": {"min": [-5.0, -5.0], "max": [1.0, 5.0]}}})
    };
    for f in [1.0, f] {
        let u = controls(&step(body(f)).unwrap());
        let want = (5.0 - x).min(f * gamma * (1.0 - ds / 2.0 - x));
        assert!((u[0][0] - want).abs() < 1e-7, "f = {f}: {u:?} vs {want}");
    }
}

/// The double integrator's one wire form: its gain gamma in the model means
/// what the filter's `gamma` beside it means, and the braking row is active
/// at the closed form of `docs/dynamics.md` §2.3 for that gamma.
#[test]
fn a_double_integrators_gamma_reads_the_same_in_the_model_and_beside_it() {
    // Two agents closing head on at 0.6 m/s each, d - D_s = 2 m, equal
    // bounds a_max = 1 (A = 2), zero nominal.
    let scene = |model: Value, extra: Value| {
        let mut b = json!({
            "model": model,
            "positions": [[0.0, 0.0], [2.15, 0.0]],
            "velocities": [[0.6, 0.0], [-0.6, 0.0]],
            "nominal": [[0.0, 0.0], [0.0, 0.0]],
            "safety_distance": 0.15,
        });
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        controls(&ok(b))
    };
    let base = json!({"kind": "double_integrator", "a_max": 1});
    let mut in_model = base.clone();
    in_model["gamma"] = json!(0.5);
    let a = scene(in_model, json!({}));
    let b = scene(base.clone(), json!({"gamma": 0.5}));
    assert_eq!(a, b);
    // h = sqrt(2 A (d - D_s)) + s = 1.628 with s = -1.2; dv lies along n,
    // so the pair row is -n.(a_0 - a_1) <= gamma h + A s / sqrt(2 A (d - D_s)).
    let (d, s, big_a) = (2.0_f64, -1.2_f64, 2.0_f64);
    let h = (2.0 * big_a * d).sqrt() + s;
    let rhs = |gamma: f64| gamma * h + big_a * s / (2.0 * big_a * d).sqrt();
    for (gamma, u) in [(0.5, &a), (5.0, &scene(base.clone(), json!({})))] {
        // n = (p_0 - p_1)/d = -x, so -n.(a_0 - a_1) = a_0x - a_1x; symmetric
        // braking a_0x = -a_1x = -b with 2b = -rhs when the row binds.
        let want = (rhs(gamma) / 2.0).min(0.0);
        assert!(
            (u[0][0] - want).abs() < 1e-6 && (u[1][0] + want).abs() < 1e-6,
            "gamma {gamma}: {u:?}, want +-{want}"
        );
    }
}

/// One filter: for every model, a step's filter on the model's inputs is
/// the safe-velocity endpoint on the same inputs (the step without its
/// filter gives them), row parameters, obstacles and walls alike.
#[test]
fn the_step_filter_and_safe_velocity_are_one_filter_for_every_model() {
    // The wall x = 0.75 binds for every team (f gamma (0.75 - 0.1 - x) is
    // below the goal law's pull), and so do the pairs and the obstacle.
    let obstacles = json!([{"center": [0.45, 0.45], "radius": 0.05}]);
    let workspace = json!({"min": [-2.0, -2.0], "max": [0.75, 2.0]});
    let teams = [
        (
            json!(null),
            json!({"positions": [[0.0, 0.0], [0.3, 0.05], [0.2, 0.5]]}),
        ),
        (
            json!({"kind": "unicycle", "projection_distance": 0.05}),
            json!({"poses": [[0.0, 0.0, 0.2], [0.3, 0.05, 3.0], [0.2, 0.5, -1.0]]}),
        ),
        (
            json!({"kind": "double_integrator", "a_max": 2.0, "gamma": 3.0}),
            json!({"positions": [[0.0, 0.0], [0.3, 0.05], [0.2, 0.5]],
                   "velocities": [[0.4, 0.0], [-0.4, 0.1], [0.0, -0.3]]}),
        ),
    ];
    for (model, state) in teams {
        let mut req = state.clone();
        req["goal"] = json!([1.0, 0.3]);
        req["law"] = json!({"kind": "goal", "gain": 1.5});
        req["obstacles"] = obstacles.clone();
        if !model.is_null() {
            req["model"] = model.clone();
        }
        let nominal = controls(&step(req.clone()).unwrap());
        req["filter"] = json!({"safety_distance": 0.2, "barrier": "linear", "gamma": 4.0,
                               "wall_gain_factor": 0.5, "workspace": workspace});
        let stepped = controls(&step(req).unwrap());
        let mut direct = state.clone();
        direct["nominal"] = json!(nominal);
        direct["obstacles"] = obstacles.clone();
        direct["safety_distance"] = json!(0.2);
        direct["wall_gain_factor"] = json!(0.5);
        direct["workspace"] = workspace.clone();
        // A double integrator's rows take the model's gain and alpha; the
        // step's first-order gamma and barrier do not apply to it.
        if model.is_null() || model["kind"] == "unicycle" {
            direct["gamma"] = json!(4.0);
            direct["barrier"] = json!("linear");
        }
        if !model.is_null() {
            direct["model"] = model.clone();
        }
        let filtered = controls(&ok(direct));
        assert_ne!(
            stepped, nominal,
            "{model}: the rows must bind for the check to mean anything"
        );
        for (a, b) in stepped.iter().zip(&filtered) {
            let gap = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(gap < 1e-9, "{model}: step {a:?} vs safe-velocity {b:?}");
        }
    }
}

/// The report of a model's own filter gives the inputs the step applied,
/// in the model's input space ([v, omega] for unicycles), not the
/// projection points' velocities its program solved for.
#[test]
fn a_unicycle_filters_report_holds_the_applied_wheel_inputs() {
    let r = step(json!({
        "model": {"kind": "unicycle"},
        "poses": [[0.0, 0.0, 0.0], [0.4, 0.0, std::f64::consts::PI]],
        "goal": [[2.0, 0.0], [-2.0, 0.0]],
        "law": {"kind": "goal", "gain": 1.0},
        "filter": {"safety_distance": 0.2},
    }))
    .unwrap();
    assert_eq!(r["status"], "ok", "{r}");
    let qp = &r["diagnostics"]["qp"];
    assert_eq!(qp["model"], "unicycle", "{qp}");
    assert!(
        !qp["active_constraints"].as_array().unwrap().is_empty(),
        "{qp}"
    );
    assert_eq!(qp["controls"], r["controls"], "{r}");
}

#[test]
fn a_model_filter_that_finds_no_inputs_says_so_and_sends_none() {
    // Two double integrators closing on each other; their filter is given
    // one interior-point iteration, which cannot finish.
    let body = |max_iter: u32| {
        json!({
            "model": {"kind": "double_integrator", "a_max": 1.0},
            "positions": [[0.0, 0.0], [0.5, 0.0]],
            "velocities": [[0.5, 0.0], [-0.5, 0.0]],
            "goal": [[2.0, 0.0], [-2.0, 0.0]],
            "law": {"kind": "goal", "gain": 1.0},
            "filter": {"settings": {"max_iter": max_iter}},
        })
    };
    let r = step(body(1)).unwrap();
    assert_eq!(r["status"], "max_iterations", "{r}");
    assert!(r["controls"].is_null(), "{r}");
    assert_eq!(r["diagnostics"]["qp"]["status"], "max_iterations");
    assert!(r["diagnostics"]["qp"]["controls"].is_null());
    // Given its iterations, the same filter answers.
    let r = step(body(200)).unwrap();
    assert_eq!(r["status"], "ok", "{r}");
    assert_eq!(controls(&r).len(), 2);
}
