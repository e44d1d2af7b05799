//! Robot models and teams in space driven by the simulator (`/v1/simulate`'s
//! engine): closed forms of the exact motion under the model's own filter,
//! invariance on random starts, and the identity that a planar team lifted
//! to a constant altitude flies the planar team's paths.

use connctl::app::scenario_wire::ScenarioWire;
use connctl::config::Config;
use connctl::deadline::Deadline;
use connctl::scenario::{self, Outcome};
use connctl::sim::Ending;
use serde_json::{json, Value};

fn build(doc: Value) -> connctl::scenario::Scenario {
    let wire: ScenarioWire = serde_json::from_value(doc).expect("a scenario document");
    wire.build(&Config::default()).expect("a valid scenario")
}

fn run_law(doc: Value, law: Option<Value>) -> Outcome {
    let sc = build(doc);
    let config = Config::default();
    let law = law.map(|l| {
        let spec = serde_json::from_value(l).expect("a law");
        let mut errs = connctl::validate::Invalids::default();
        connctl::app::scenario_wire::law_for(&config, &sc, "/law", spec, &mut errs)
            .unwrap_or_else(|| panic!("{errs:?}"))
    });
    let out = scenario::run(
        &sc,
        law.as_ref(),
        1,
        &Deadline::never(),
        &connctl::sim::admit_every_period,
        |_| {},
    )
    .unwrap();
    assert_eq!(out.ending, Ending::Completed, "{:?}", out.ending);
    out
}

fn run(doc: Value) -> Outcome {
    run_law(doc, None)
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

fn min_pair(out: &Outcome) -> f64 {
    let mut m = f64::INFINITY;
    for x in &out.trajectory.positions {
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                m = m.min(dist(&x[i], &x[j]));
            }
        }
    }
    m
}

/// Linear barrier, gain g, zero-order hold at dt: while the wall row binds,
/// v_k = f g gap_k and the unicycle drives straight, so the gap shrinks by
/// the factor (1 - f g dt) per period exactly, to X - D_s'/2 - l.
#[test]
fn a_unicycle_at_a_wall_closes_the_gap_geometrically_and_never_turns() {
    let (gamma, f, dt, l, ds, wall): (f64, f64, f64, f64, f64, f64) =
        (2.0, 0.5, 0.05, 0.05, 0.15, 1.0);
    let out = run(json!({
        "model": {"kind": "unicycle", "projection_distance": l, "v_max": 10.0},
        "initial": {"kind": "explicit", "poses": [[0.0, 0.0, 0.0]]},
        "goal": [5.0, 0.0],
        "law": {"kind": "goal", "mode": "all", "gain": 50.0},
        "filter": {"safety_distance": ds, "gamma": gamma, "barrier": "linear",
                   "wall_gain_factor": f, "workspace": {"min": [-2.0, -1.0], "max": [wall, 1.0]}},
        "horizon": 4.0, "dt": dt
    }));
    // The gap of the projection point to the wall's inner boundary.
    let stop = wall - (ds + 2.0 * l) / 2.0 - l;
    let gap0 = stop;
    for (k, x) in out.trajectory.positions.iter().enumerate() {
        let expect = stop - gap0 * (1.0 - f * gamma * dt).powi(k as i32);
        // The QP is solved to clarabel's 1e-8: the decay holds to that.
        assert!(
            (x[0][0] - expect).abs() < 1e-6,
            "period {k}: {} vs {expect}",
            x[0][0]
        );
        assert!(x[0][1].abs() < 1e-9, "it never leaves its line");
    }
    for u in out.trajectory.controls.iter().filter(|u| !u.is_empty()) {
        assert!(u[0][1].abs() < 1e-7, "omega stays 0: {}", u[0][1]);
    }
}

/// From h = 0 (d0 - D = v0^2 / (2 a_max)) the filter brakes fully, and the
/// agent comes to rest at D after v0 / a_max seconds, to O(dt).
#[test]
fn a_double_integrator_brakes_to_rest_at_the_obstacle() {
    let (a, v0, rho, ds, dt) = (1.0, 0.8, 0.4, 0.2, 0.005);
    let big_d = rho + ds / 2.0;
    let d0 = big_d + v0 * v0 / (2.0 * a);
    let out = run(json!({
        "model": {"kind": "double_integrator", "a_max": a, "velocity_gain": 2.0},
        "initial": {"kind": "explicit", "positions": [[-d0, 0.0]], "velocities": [[v0, 0.0]]},
        "goal": [5.0, 0.0],
        "law": {"kind": "goal", "mode": "all", "gain": 2.0},
        "u_max": v0,
        "obstacles": [{"center": [0.0, 0.0], "radius": rho}],
        "filter": {"safety_distance": ds},
        "horizon": 3.0, "dt": dt
    }));
    let xs: Vec<f64> = out.trajectory.positions.iter().map(|x| x[0][0]).collect();
    let closest = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(closest <= -big_d + 5.0 * dt * v0, "{closest} vs {}", -big_d);
    assert!(
        closest >= -big_d - 0.02,
        "it brakes no earlier than it must: {closest}"
    );
    // At rest (to O(dt)) from v0 / a_max on.
    let k = out
        .trajectory
        .t
        .iter()
        .position(|&t| t >= v0 / a + 0.05)
        .unwrap();
    assert!((xs[k] - closest).abs() < 0.01, "{} vs {closest}", xs[k]);
    // Held over a period, full braking lets h dip by O(dt^2) below 0; the
    // few periods that start there are relaxed and reported, never silent.
    let relaxed = out.metrics.infeasible_rate.unwrap();
    assert!(relaxed < 0.05, "{relaxed}");
}

fn random_team(n: usize, dim: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut pts: Vec<Vec<f64>> = Vec::new();
    while pts.len() < n {
        let p: Vec<f64> = (0..dim).map(|_| rng.random_range(-1.0..1.0)).collect();
        let far = pts.iter().all(|q| {
            p.iter()
                .zip(q)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
                > 0.35
        });
        if far {
            pts.push(p);
        }
    }
    let goals = pts.iter().map(|p| p.iter().map(|c| -c).collect()).collect();
    (pts, goals)
}

/// Every model's team, on random starts swapping to the antipodes, keeps
/// every pair apart (in 2-D and 3-D for integrators; unicycle centres keep
/// D_s, their projection points D_s + 2l) and out of a moving obstacle.
#[test]
fn every_model_keeps_its_team_apart_on_random_starts() {
    let ds = 0.2;
    for seed in 0..3 {
        for (model, dim) in [
            (json!({"kind": "single_integrator"}), 2),
            (json!({"kind": "single_integrator"}), 3),
            (
                json!({"kind": "unicycle", "v_max": 0.5, "omega_max": 4.0}),
                2,
            ),
            (json!({"kind": "double_integrator", "a_max": 2.0}), 2),
            (json!({"kind": "double_integrator", "a_max": 2.0}), 3),
        ] {
            let (pts, goals) = random_team(6, dim, seed);
            let kind = model["kind"].as_str().unwrap().to_string();
            let initial = if kind == "unicycle" {
                let poses: Vec<Vec<f64>> = pts
                    .iter()
                    .map(|p| vec![p[0], p[1], 0.3 * seed as f64])
                    .collect();
                json!({"kind": "explicit", "poses": poses})
            } else {
                json!({"kind": "explicit", "positions": pts})
            };
            let mut centre = vec![0.0; dim];
            centre[0] = 2.5;
            let mut velocity = vec![0.0; dim];
            velocity[0] = -0.4;
            let out = run(json!({
                "model": model, "initial": initial, "goal": goals,
                "law": {"kind": "goal", "mode": "all", "gain": 1.0}, "u_max": 0.5,
                "obstacles": [{"center": centre, "radius": 0.3, "velocity": velocity}],
                "filter": {"safety_distance": ds},
                "horizon": 8.0, "dt": 0.01
            }));
            let worst = min_pair(&out);
            assert!(
                worst >= ds - 5e-3,
                "{kind} {dim}-D seed {seed}: pairs {worst}"
            );
            let clear = out.metrics.min_obstacle_clearance.unwrap();
            assert!(
                clear >= ds / 2.0 - 5e-3,
                "{kind} {dim}-D seed {seed}: obstacle {clear}"
            );
            assert_eq!(out.metrics.collisions, 0, "{kind} {dim}-D seed {seed}");
        }
    }
}

/// A planar scenario lifted to a constant altitude: every law flies the
/// planar paths (x, y) and keeps z, to rounding; the laws are the same maps
/// in R^3 restricted to a plane.
#[test]
fn a_planar_team_lifted_to_an_altitude_flies_the_planar_paths() {
    let planar = json!({
        "initial": {"kind": "explicit", "positions": [[0.0, 0.0], [0.9, 0.1], [1.6, -0.2], [0.5, 0.8], [1.2, 0.9]]},
        "formation": [[0.0, 0.0], [0.8, 0.0], [1.6, 0.0], [0.4, 0.7], [1.2, 0.7]],
        "goal": [3.0, 2.0],
        "obstacles": [{"center": [2.0, 1.0], "radius": 0.3, "velocity": [0.0, -0.1]}],
        "graph": {"communication_radius": 1.2},
        "u_max": 1.0,
        "horizon": 3.0, "dt": 0.05
    });
    let lift = |v: &Value, z: f64| -> Value {
        let rows = v.as_array().unwrap().iter().map(|p| {
            let mut p = p.as_array().unwrap().clone();
            p.push(json!(z));
            Value::Array(p)
        });
        Value::Array(rows.collect())
    };
    let z = 1.5;
    let mut space = planar.clone();
    space["initial"]["positions"] = lift(&planar["initial"]["positions"], z);
    space["formation"] = lift(&planar["formation"], z);
    space["goal"] = json!([3.0, 2.0, z]);
    space["obstacles"] =
        json!([{"center": [2.0, 1.0, z], "radius": 0.3, "velocity": [0.0, -0.1, 0.0]}]);
    for law in [
        json!({"kind": "sum", "terms": [{"kind": "formation_displacement", "gain": 1.0}, {"kind": "goal", "mode": "centroid", "gain": 0.5}]}),
        json!({"kind": "formation_distance", "gain": 0.5}),
        json!({"kind": "cyclic_pursuit"}),
        json!({"kind": "edge_tension"}),
        json!({"kind": "hybrid_links"}),
        json!({"kind": "connectivity_potential"}),
        json!({"kind": "lambda2_barrier", "min_lambda2": 0.1}),
        json!({"kind": "lambda2_ascent"}),
        json!({"kind": "tangent_cone"}),
        json!({"kind": "obstacle_repulsion"}),
        json!({"kind": "lambda2_max"}),
    ] {
        let a = run_law(planar.clone(), Some(law.clone()));
        let b = run_law(space.clone(), Some(law.clone()));
        // Feedback laws are the same arithmetic (a zero third entry adds
        // exact zeros); the optimization-based ones are solved to clarabel's
        // tolerance (1e-8) in both runs, so their paths agree to that.
        // (The SDP's minimizer is flat along the proximal term, 1e-4: its
        // steps agree to about 1e-6 and accumulate over 60 periods.)
        let tol = match law["kind"].as_str().unwrap() {
            "lambda2_max" => 1e-4,
            "lambda2_barrier" => 1e-6,
            _ => 1e-12,
        };
        for (xa, xb) in a.trajectory.positions.iter().zip(&b.trajectory.positions) {
            for (p, q) in xa.iter().zip(xb) {
                assert_eq!(p[2], 0.0);
                assert!(
                    (q[2] - z).abs() <= tol,
                    "{}: z drifted to {}",
                    law["kind"],
                    q[2]
                );
                for k in 0..2 {
                    assert!(
                        (p[k] - q[k]).abs() <= tol * (1.0 + p[k].abs()),
                        "{}: {p:?} vs {q:?}",
                        law["kind"]
                    );
                }
            }
        }
        assert_eq!(a.trajectory.positions.len(), b.trajectory.positions.len());
    }
}

/// Two single integrators head-on along z (a vertical pair): the pair row
/// of the 3-D filter meets the closed form u = gamma (d^2 - D^2) / (4 d)
/// along the axis, and the flow y = d^2 - D^2 decays as exp(-gamma t).
#[test]
fn two_drones_head_on_vertically_slow_down_on_the_closed_form() {
    let (x0, gamma, ds, dt): (f64, f64, f64, f64) = (0.5, 1.0, 0.3, 0.001);
    let out = run(json!({
        "initial": {"kind": "explicit", "positions": [[0.0, 0.0, -x0], [0.0, 0.0, x0]]},
        "law": {"kind": "consensus", "gain": 5.0},
        "filter": {"safety_distance": ds, "gamma": gamma, "barrier": "linear"},
        "horizon": 1.0, "dt": dt
    }));
    let y0 = (2.0 * x0).powi(2) - ds * ds;
    for (t, x) in out.trajectory.t.iter().zip(&out.trajectory.positions) {
        let d = x[1][2] - x[0][2];
        let y = d * d - ds * ds;
        assert!(
            (y - y0 * (-gamma * t).exp()).abs() < 2e-3 * y0,
            "t = {t}: {y}"
        );
        assert!(x[0][0] == 0.0 && x[0][1] == 0.0, "it stays on the axis");
    }
}

/// A lone double integrator under a law that asks for rest (u = 0): the
/// tracking layer holds a = -k_v v over each period, so exactly
/// v_{k+1} = (1 - k_v dt) v_k and p_{k+1} = p_k + v_k dt (1 - k_v dt / 2).
#[test]
fn a_double_integrators_tracking_layer_moves_it_on_the_held_parabola() {
    let (kv, dt, v0): (f64, f64, f64) = (2.0, 0.1, 0.7);
    let out = run(json!({
        "model": {"kind": "double_integrator", "a_max": 10.0, "velocity_gain": kv},
        "initial": {"kind": "explicit", "positions": [[0.0, 0.0, 1.0]], "velocities": [[v0, 0.0, -v0]]},
        "law": "consensus",
        "horizon": 2.0, "dt": dt
    }));
    let (mut p, mut v) = (0.0, v0);
    for (k, x) in out.trajectory.positions.iter().enumerate() {
        assert!(
            (x[0][0] - p).abs() < 1e-12,
            "period {k}: {} vs {p}",
            x[0][0]
        );
        assert!(
            (x[0][2] - (1.0 - p)).abs() < 1e-12,
            "period {k}: z {}",
            x[0][2]
        );
        let a = -kv * v;
        assert!(
            out.trajectory.controls[k].is_empty()
                || (out.trajectory.controls[k][0][0] - a).abs() < 1e-12
        );
        p += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
    }
}
