//! Scenario metrics against values known in closed form: a single agent's
//! goal effort and time to goal, a receding pair's one link break and its
//! time disconnected, one collision, and the invasiveness of a tangent cone
//! that stops an agent dead, and each model's effort in its own metric.
//! Each would move if a metric's definition (the
//! docs of `scenario::metrics::Metrics`) or its scale changed.

use connctl::app::handle;
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

fn simulate(scenario: Value) -> Value {
    run(json!({"scenario": scenario}))["metrics"].clone()
}

/// A `/v1/simulate` answer that completed.
fn run(body: Value) -> Value {
    let deadline = Deadline::after(std::time::Duration::from_secs(30));
    let out = handle(
        "/v1/simulate",
        body.to_string().as_bytes(),
        &Config::default(),
        &deadline,
    )
    .unwrap()
    .expect("a 200");
    assert_eq!(out["ending"], "completed", "{out}");
    out
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, got {v}"))
}

#[test]
fn goal_effort_and_time_to_goal_of_one_agent() {
    // x(t) = g + (x0 - g) e^{-kt}: at the period starts t_m = m dt (RK4 with
    // many substeps is exact to ~1e-12 here), ||u||^2 = k^2 D^2 e^{-2k t_m}.
    let (k, dt, steps, d0, tol) = (0.8, 0.1, 60usize, 2.0, 0.37);
    let m = simulate(json!({
        "initial": {"kind": "explicit", "positions": [[d0, 0]]},
        "goal": [0, 0], "law": {"kind": "goal", "gain": k},
        "dt": dt, "horizon": dt * steps as f64, "substeps": 50, "goal_tolerance": tol,
    }));
    let q = (-2.0 * k * dt).exp();
    let effort = k * k * d0 * d0 * dt * (1.0 - q.powi(steps as i32)) / (1.0 - q);
    assert!(
        (f(&m["control_effort"]) - effort).abs() < 1e-8 * effort,
        "{m}"
    );
    // The first sample with D e^{-k t} <= tol.
    let first = ((d0 / tol).ln() / (k * dt)).ceil();
    assert!((f(&m["time_to_goal"]) - first * dt).abs() < 1e-9, "{m}");
    assert_eq!(m["periods"], steps);
}

#[test]
fn a_receding_pair_breaks_one_link_and_is_disconnected_until_the_end() {
    // Agent 1 is pulled to (3, 0) from (0.5, 0), agent 0 stays: the distance
    // d(t) = 3 - 2.5 e^{-kt} passes the range R = 1 once.
    let (k, dt, steps, r) = (0.5, 0.05, 80usize, 1.0);
    let m = simulate(json!({
        "initial": {"kind": "explicit", "positions": [[0, 0], [0.5, 0]]},
        "goal": [3, 0], "law": {"kind": "goal", "mode": "leader", "leader": 1, "gain": k},
        "graph": {"communication_radius": r},
        "dt": dt, "horizon": dt * steps as f64, "substeps": 20,
    }));
    assert_eq!(m["link_breaks"], 1);
    // The first period start with d > R: 2.5 e^{-kt} < 2.
    let m_break = ((2.5f64 / 2.0).ln() / (k * dt)).ceil();
    let expect = (steps as f64 - m_break) * dt;
    assert!(
        (f(&m["time_disconnected"]) - expect).abs() < 1e-9,
        "{m} vs {expect}"
    );
    assert_eq!(m["collisions"], 0);
}

#[test]
fn two_agents_meeting_collide_once() {
    let m = simulate(json!({
        "initial": {"kind": "explicit", "positions": [[-1, 0], [1, 0]]},
        "goal": [0, 0], "law": {"kind": "goal", "gain": 1.5},
        "dt": 0.05, "horizon": 4.0, "safety_distance": 0.2,
    }));
    assert_eq!(m["collisions"], 1, "{m}");
    assert!(f(&m["min_pairwise_distance"]) < 0.2);
}

#[test]
fn a_tangent_cone_that_stops_the_agent_measures_the_whole_nominal() {
    // The goal lies straight behind the obstacle and the agent starts inside
    // the band: the projection removes all of u_nom, so u = 0, the agent
    // stays, invasiveness = N dt ||u_nom|| and the effort is 0.
    let (k, dt, steps) = (0.7, 0.05, 40usize);
    let m = simulate(json!({
        "initial": {"kind": "explicit", "positions": [[0.6, 0]]},
        "goal": [-2, 0], "obstacles": [{"center": [0, 0], "radius": 0.5}],
        "law": {"kind": "tangent_cone", "band": 0.2, "nominal": {"kind": "goal", "gain": k}},
        "dt": dt, "horizon": dt * steps as f64,
    }));
    let expect = steps as f64 * dt * k * 2.6;
    assert!(
        (f(&m["invasiveness"]) - expect).abs() < 1e-9,
        "{m} vs {expect}"
    );
    assert!(f(&m["control_effort"]).abs() < 1e-20);
    assert!((f(&m["min_obstacle_clearance"]) - 0.1).abs() < 1e-12);
}

#[test]
fn a_converged_estimator_adds_no_error() {
    // Two agents held still (ascent gain 0): the Gaussian graph is one edge
    // of weight a = exp(-d^2 / (2 sigma^2)), so lambda_2 = 2a, and Yang et
    // al.'s estimates (k3 / k2)(1 - z2_i) converge to it (k3 > k2 lambda_2).
    // The metric is the mean over periods of the worst agent's
    // |estimate - lambda_2|: once converged, a period adds nothing, so a run
    // twice as long has the same sum N m.
    let (d, sigma, dt): (f64, f64, f64) = (1.2, 0.8, 0.1);
    let run = |periods: usize| {
        let m = simulate(json!({
            "initial": {"kind": "explicit", "positions": [[0, 0], [d, 0]]},
            "law": {"kind": "lambda2_ascent", "gain": 0, "range": 2.0, "sigma": sigma,
                    "k1": 6, "k2": 0.5, "k3": 12, "gamma": 20, "kp": 30, "ki": 100},
            "dt": dt, "horizon": dt * periods as f64, "substeps": 20,
        }));
        assert_eq!(m["periods"], periods, "{m}");
        f(&m["estimator_error"]) * periods as f64
    };
    let (short, long) = (run(150), run(300));
    let lambda2 = 2.0 * (-d * d / (2.0 * sigma * sigma)).exp();
    // The transient is real: the first estimates are off by a fair part of lambda_2.
    assert!(short > 0.1 * lambda2 * dt, "{short}");
    assert!((long - short).abs() < 1e-6, "{short} then {long}");
}

#[test]
fn a_saturated_double_integrator_spends_a_max_squared_per_second() {
    // Far from its goal the tracking layer's demand k_v (k (g - x) - v) is
    // far above a_max, so every period applies |a| = a_max exactly and the
    // effort sum_m |a_m|^2 dt is a_max^2 T; nothing filters it, so it moved
    // nothing. Two agents, one bound each.
    let (a0, a1, dt, steps) = (0.5_f64, 0.2_f64, 0.05, 40usize);
    let m = simulate(json!({
        "model": {"kind": "double_integrator", "a_max": [a0, a1]},
        "initial": {"kind": "explicit", "positions": [[0, 0], [0, 5]],
                    "velocities": [[0, 0], [0, 0]]},
        "goal": [1000, 0], "law": {"kind": "goal", "gain": 1.0},
        "dt": dt, "horizon": dt * steps as f64,
    }));
    let effort = (a0 * a0 + a1 * a1) * dt * steps as f64;
    assert!(
        (f(&m["control_effort"]) - effort).abs() < 1e-9 * effort,
        "{m}"
    );
    assert_eq!(m["periods"], steps);
}

#[test]
fn a_unicycle_teams_effort_is_the_projection_points_speed_squared() {
    // A unicycle's effort is measured as its projection point's speed,
    // v^2 + l^2 omega^2, over what it applied: rebuilt here from the
    // trajectory's [v, omega] of every period. Two robots turn towards a
    // goal off their headings, so both terms are non-zero.
    let (l, dt, steps) = (0.1_f64, 0.05, 40usize);
    let body = json!({"scenario": {
        "model": {"kind": "unicycle", "projection_distance": l, "v_max": 0.3, "omega_max": 2.0},
        "initial": {"kind": "explicit", "poses": [[0, 0, 0], [0, 2, 1.2]]},
        "goal": [3, 1], "law": {"kind": "goal", "gain": 1.0},
        "dt": dt, "horizon": dt * steps as f64,
    }, "sample_every": 1});
    let out = run(body);
    let traj = &out["trajectory"];
    let (mut effort, mut turned, mut periods) = (0.0, 0.0_f64, 0);
    for (t, controls) in traj["t"]
        .as_array()
        .unwrap()
        .iter()
        .zip(traj["controls"].as_array().unwrap())
    {
        if f(t) > dt * (steps as f64 - 0.5) {
            break;
        }
        periods += 1;
        for u in controls.as_array().unwrap() {
            let (v, w) = (f(&u[0]), f(&u[1]));
            effort += (v * v + l * l * w * w) * dt;
            turned = turned.max(w.abs());
        }
    }
    assert_eq!(periods, steps);
    assert!(
        turned > 0.5,
        "the robots must turn: largest |omega| {turned}"
    );
    let m = &out["metrics"];
    assert!(
        (f(&m["control_effort"]) - effort).abs() < 1e-9 * effort,
        "{} against {effort}",
        m["control_effort"]
    );
}
