//! `control/step` for teams in space and for robot models with their own
//! filter: a closed form in R^3, the model filter's answer against the
//! safe-velocity endpoint's for the same model, and one dimension per
//! request (mixing is a 422 at the offending row).

use connctl::app::{handle, ServiceError};
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

#[path = "common/mod.rs"]
mod common;
use common::rows;

fn call(path: &str, body: &Value) -> Result<Value, ServiceError> {
    handle(
        path,
        body.to_string().as_bytes(),
        &Config::default(),
        &Deadline::never(),
    )
    .expect("the endpoint exists")
}

fn step(body: Value) -> Result<Value, ServiceError> {
    call("/v1/control/step", &body)
}

fn pointers(e: ServiceError) -> Vec<String> {
    match e {
        ServiceError::Invalid(i) => {
            let mut p: Vec<String> = i.0.into_iter().map(|x| x.pointer).collect();
            p.sort();
            p
        }
        other => panic!("expected a 422, got {other:?}"),
    }
}

#[test]
fn consensus_in_space_is_the_laplacian_flow_in_every_axis() {
    let x = [[0.0, 0.0, 0.0], [1.0, 0.5, 2.0], [-0.5, 1.5, -1.0]];
    let k = 0.7;
    let r = step(json!({"positions": x, "law": {"kind": "consensus", "gain": k}})).unwrap();
    let u = rows(&r["controls"]);
    for i in 0..3 {
        assert_eq!(u[i].len(), 3);
        for c in 0..3 {
            let want: f64 = (0..3).map(|j| k * (x[j][c] - x[i][c])).sum();
            assert!(
                (u[i][c] - want).abs() < 1e-12,
                "{i} {c}: {} vs {want}",
                u[i][c]
            );
        }
    }
}

/// The step's request-level filter for a unicycle or double-integrator team
/// is the model's own filter: its controls are what the safe-velocity
/// endpoint returns for the same model with the mapped law as nominal,
/// mapped but not clamped (the filter's actuator rows hold the limits).
#[test]
fn a_steps_model_filter_is_the_safe_velocity_filter_of_that_model() {
    let poses: [[f64; 3]; 3] = [[0.0, 0.0, 0.0], [0.3, 0.02, 3.1], [-0.2, 0.6, -1.2]];
    let model = json!({"kind": "unicycle", "v_max": 0.3, "omega_max": 3.0});
    let base = json!({
        "model": model, "poses": poses,
        "goal": [[0.6, 0.0], [-0.4, 0.0], [0.0, -0.5]],
        "law": {"kind": "goal", "gain": 1.0},
        "obstacles": [{"center": [0.0, 0.3], "radius": 0.05, "velocity": [0.1, 0.0]}],
    });
    let bare = step(base.clone()).unwrap();
    let mut with = base.clone();
    with["filter"] = json!({"safety_distance": 0.15, "gamma": 20, "barrier": "linear"});
    let filtered = step(with).unwrap();
    // v = e . u, omega = e_perp . u / l of the law's point velocities.
    let l = bare["mapping"]["projection_distance"].as_f64().unwrap();
    let mapped: Vec<[f64; 2]> = rows(&bare["velocities"])
        .iter()
        .zip(poses)
        .map(|(u, p)| {
            let (c, s) = (p[2].cos(), p[2].sin());
            [c * u[0] + s * u[1], (-s * u[0] + c * u[1]) / l]
        })
        .collect();
    // The far goals ask for more than the limits: clamped, the nominal
    // would be another one.
    assert_ne!(rows(&bare["controls"])[1][..2], mapped[1]);
    let direct = call(
        "/v1/control/safe-velocity",
        &json!({
            "model": model, "poses": poses, "nominal": mapped,
            "safety_distance": 0.15, "gamma": 20, "barrier": "linear",
            "obstacles": [{"center": [0.0, 0.3], "radius": 0.05, "velocity": [0.1, 0.0]}],
        }),
    )
    .unwrap();
    let (a, b) = (rows(&filtered["controls"]), rows(&direct["controls"]));
    for (p, q) in a.iter().zip(&b) {
        for k in 0..2 {
            assert!((p[k] - q[k]).abs() < 1e-9, "{p:?} vs {q:?}");
        }
    }
    assert_ne!(a, rows(&bare["controls"]), "the filter acts here");
    assert_eq!(filtered["diagnostics"]["qp"]["model"], "unicycle");

    // The same for double integrators in space, with the model's braking gain.
    let x = [[0.0, 0.0, 1.0], [0.5, 0.0, 1.0]];
    let v = [[0.6, 0.0, 0.0], [-0.6, 0.0, 0.1]];
    let model = json!({"kind": "double_integrator", "a_max": 1.5, "gamma": 4});
    let base = json!({"model": model, "positions": x, "velocities": v,
                      "law": {"kind": "consensus", "gain": 1.0}});
    let bare = step(base.clone()).unwrap();
    let mut with = base.clone();
    with["filter"] = json!({"safety_distance": 0.2});
    let filtered = step(with).unwrap();
    let direct = call(
        "/v1/control/safe-velocity",
        &json!({"model": {"kind": "double_integrator", "a_max": 1.5}, "positions": x,
                "velocities": v, "nominal": bare["controls"], "safety_distance": 0.2, "gamma": 4}),
    )
    .unwrap();
    let (a, b) = (rows(&filtered["controls"]), rows(&direct["controls"]));
    for (p, q) in a.iter().zip(&b) {
        for k in 0..3 {
            assert!((p[k] - q[k]).abs() < 1e-9, "{p:?} vs {q:?}");
        }
    }
    assert_ne!(
        a,
        rows(&bare["controls"]),
        "closing at 1.2 m/s, the braking rows act"
    );
}

#[test]
fn one_dimension_per_request() {
    for (body, want) in [
        (
            json!({"positions": [[0, 0], [1, 0, 0]], "law": "consensus"}),
            vec!["/positions/1"],
        ),
        (
            json!({"positions": [[0, 0, 0, 0]], "law": "consensus"}),
            vec!["/positions/0"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "goal": [1, 2, 3], "law": "goal"}),
            vec!["/goal"],
        ),
        (
            json!({"positions": [[0, 0, 0], [1, 0, 0]], "formation": [[0, 0], [1, 0]], "law": "formation_displacement"}),
            vec!["/formation/0", "/formation/1"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "obstacles": [{"center": [5, 5, 5], "radius": 1}], "law": "consensus"}),
            vec!["/obstacles/0/center"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "obstacles": [{"center": [5, 5], "radius": 1, "velocity": [1, 0, 0]}], "law": "consensus"}),
            vec!["/obstacles/0/velocity"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "law": "consensus",
                   "filter": {"workspace": {"min": [-5, -5, -5], "max": [5, 5, 5]}}}),
            vec!["/filter/workspace/min"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "law": "consensus",
                   "filter": {"workspace": {"min": [-5, -5], "max": [-4.9, 5]}}}),
            vec!["/filter/workspace/max/0"],
        ),
        (
            json!({"positions": [[0, 0], [1, 0]], "law": "consensus",
                   "filter": {"workspace": {"min": [-5, -5], "max": [5, 5, 5]}}}),
            vec!["/filter/workspace/max"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0, 0]],
                   "velocities": [[0, 0]], "law": "consensus"}),
            vec!["/velocities/0"],
        ),
        (
            json!({"model": {"kind": "double_integrator", "a_max": 1}, "positions": [[0, 0], [1, 0]],
                   "velocities": [[0, 0], [0, 0]], "law": "consensus",
                   "filter": {"min_lambda2": 0.1, "range": 2}}),
            vec!["/filter"],
        ),
    ] {
        assert_eq!(pointers(step(body.clone()).unwrap_err()), want, "{body}");
    }
    // A scenario: unicycles are planar.
    let sim = call(
        "/v1/simulate",
        &json!({"scenario": {"model": {"kind": "unicycle"},
                             "initial": {"kind": "line", "n": 2, "start": [0, 0, 0], "end": [1, 0, 0]},
                             "horizon": 1}}),
    );
    assert_eq!(pointers(sim.unwrap_err()), vec!["/scenario/model"]);
    let sim = call(
        "/v1/simulate",
        &json!({"scenario": {"initial": {"kind": "random", "n": 3, "min": [0, 0], "max": [1, 1, 1]},
                             "horizon": 1}}),
    );
    assert_eq!(pointers(sim.unwrap_err()), vec!["/scenario/initial/max"]);
}

#[test]
fn a_3d_simulation_reports_its_dimension_and_an_altitude_plot() {
    let r = call(
        "/v1/simulate",
        &json!({"scenario": {"initial": {"kind": "line", "n": 3, "start": [0, 0, 0], "end": [2, 0, 1]},
                             "law": "consensus", "horizon": 1},
                "plot": true}),
    )
    .unwrap();
    assert_eq!(r["dim"], 3);
    assert_eq!(r["model"], "single_integrator");
    let last = rows(
        &r["trajectory"]["positions"]
            .as_array()
            .unwrap()
            .last()
            .unwrap()
            .clone(),
    );
    assert!(last.iter().all(|p| p.len() == 3));
    // Consensus keeps the average, z included: (0 + 0.5 + 1) / 3.
    let z: f64 = last.iter().map(|p| p[2]).sum::<f64>() / 3.0;
    assert!((z - 0.5).abs() < 1e-9, "{z}");
    assert!(r["altitude_plot"].as_str().unwrap().starts_with("<svg"));
    assert!(r["plot"].as_str().unwrap().starts_with("<svg"));
}

/// A step's filter takes a radius per agent and the decentralized mode: two
/// agents head-on keep r_1 + r_2 apart, on the closed form
/// u = gamma (d^2 - (r_1 + r_2)^2) / (4 d), centralized or decentralized
/// alike (the shared row is split in halves, and here both halves bind).
#[test]
fn a_steps_filter_keeps_a_radius_per_agent_centralized_or_not() {
    let (x0, gamma, r) = (0.5, 2.0, [0.1, 0.3]);
    for mode in ["centralized", "decentralized"] {
        let out = step(json!({
            "positions": [[-x0, 0.0, 1.0], [x0, 0.0, 1.0]],
            "law": {"kind": "consensus", "gain": 3.0},
            "filter": {"radii": r, "gamma": gamma, "barrier": "linear", "mode": mode},
        }))
        .unwrap();
        let u = rows(&out["controls"]);
        let d = 2.0 * x0;
        let want = gamma * (d * d - (r[0] + r[1]) * (r[0] + r[1])) / (4.0 * d);
        assert!(
            (u[0][0] - want).abs() < 1e-6,
            "{mode}: {} vs {want}",
            u[0][0]
        );
        assert!((u[1][0] + want).abs() < 1e-6, "{mode}: {}", u[1][0]);
        assert_eq!(out["diagnostics"]["qp"]["mode"], mode);
    }
    let bad = step(json!({"positions": [[0, 0], [1, 0]], "law": "consensus",
                          "filter": {"radii": [0.1, -0.2, 0.3]}}));
    assert_eq!(
        pointers(bad.unwrap_err()),
        vec!["/filter/radii", "/filter/radii/1"]
    );
    let short = step(json!({"positions": [[0, 0], [1, 0]], "law": "consensus",
                            "filter": {"radii": [0.1]}}));
    assert_eq!(pointers(short.unwrap_err()), vec!["/filter/radii"]);
}
