//! An external simulator that posts every tick to `control/step` and
//! applies the answer sees the inputs of the server's own run of the same
//! team: for unicycles and double integrators (which hold their inputs over
//! a period), with their own filters, moving obstacles and a law whose link
//! state goes out and comes back each tick, the controls agree to 1e-12 at
//! every sample of a whole scenario.
//!
//! Single integrators are not in this identity by design: a server-side
//! run flows their law inside the period (RK4), a step holds it.

#[path = "common/mod.rs"]
mod common;

use common::{scenario_doc, step_fields};
use connctl::app::control::{step_response, StepRequest};
use connctl::app::scenario_wire::ScenarioWire;
use connctl::config::Config;
use connctl::deadline::Deadline;
use connctl::scenario::{self, Outcome};
use connctl::sim::Ending;
use serde_json::{json, Value};

fn run(doc: &Value) -> Outcome {
    let wire: ScenarioWire = serde_json::from_value(doc.clone()).expect("a scenario document");
    let sc = wire.build(&Config::default()).expect("a valid scenario");
    let out = scenario::run(
        &sc,
        None,
        1,
        &Deadline::never(),
        &connctl::sim::admit_every_period,
        |_| {},
    )
    .unwrap();
    assert_eq!(out.ending, Ending::Completed, "{:?}", out.ending);
    out
}

/// The obstacles after `k` periods, moved as the simulator moves them.
fn obstacles_at(doc: &Value, k: usize) -> Value {
    let dt = doc["dt"].as_f64().unwrap();
    let Some(obs) = doc.get("obstacles").and_then(Value::as_array) else {
        return json!([]);
    };
    obs.iter()
        .map(|o| {
            let mut c: Vec<f64> = serde_json::from_value(o["center"].clone()).unwrap();
            if let Some(w) = o.get("velocity") {
                let w: Vec<f64> = serde_json::from_value(w.clone()).unwrap();
                for _ in 0..k {
                    for (c, w) in c.iter_mut().zip(&w) {
                        *c += dt * w;
                    }
                }
            }
            let mut o = o.clone();
            o["center"] = json!(c);
            o
        })
        .collect()
}

fn ticks_agree_with_the_run(doc: Value) -> usize {
    let out = run(&doc);
    let traj = &out.trajectory;
    let unicycle = doc["model"]["kind"] == "unicycle";
    let dim = doc["initial"]["positions"]
        .get(0)
        .map_or(2, |p| p.as_array().unwrap().len());
    let width = if unicycle { 2 } else { dim };
    let mut state = Value::Null;
    let mut checked = 0;
    for k in 0..traj.t.len() - 1 {
        let mut req = step_fields(&doc, &[]);
        let x = &traj.positions[k];
        if unicycle {
            let poses: Vec<[f64; 3]> = x
                .iter()
                .zip(&traj.headings[k])
                .map(|(p, &th)| [p[0], p[1], th])
                .collect();
            req.insert("poses".into(), json!(poses));
        } else {
            let rows = |v: &[[f64; 3]]| -> Value {
                json!(v.iter().map(|p| p[..dim].to_vec()).collect::<Vec<_>>())
            };
            req.insert("positions".into(), rows(x));
            req.insert("velocities".into(), rows(&traj.velocities[k]));
        }
        req.insert("obstacles".into(), obstacles_at(&doc, k));
        if !state.is_null() {
            req.insert("state".into(), state.clone());
        }
        let req: StepRequest = serde_json::from_value(Value::Object(req)).expect("a step");
        let answer = step_response(&Config::default(), req, &Deadline::never())
            .unwrap_or_else(|e| panic!("tick {k}: {e:?}"));
        let answer = serde_json::to_value(answer).unwrap();
        assert_eq!(answer["status"], "ok", "tick {k}: {answer}");
        let controls: Vec<Vec<f64>> = serde_json::from_value(answer["controls"].clone()).unwrap();
        for (i, (got, ran)) in controls.iter().zip(&traj.controls[k]).enumerate() {
            for c in 0..width {
                assert!(
                    (got[c] - ran[c]).abs() <= 1e-12,
                    "tick {k}, agent {i}: the step answers {got:?}, the run applied {ran:?}"
                );
            }
        }
        assert_eq!(controls.len(), traj.controls[k].len());
        state = answer["state"].clone();
        checked += 1;
    }
    checked
}

#[test]
fn a_unicycle_team_posting_every_tick_applies_the_runs_inputs() {
    let mut doc = scenario_doc("unicycle_swap");
    doc["horizon"] = json!(3.0);
    // Link state that must come back each tick: hybrid_links keeps the
    // links it formed (and the filter its walls, the wheels their rows).
    doc["law"] = json!({"kind": "hybrid_links", "nominal": {"kind": "goal", "mode": "all"}});
    assert!(ticks_agree_with_the_run(doc) >= 90);
}

#[test]
fn a_double_integrator_team_before_a_moving_obstacle_applies_the_runs_inputs() {
    let mut doc = scenario_doc("double_integrator_braking");
    doc["horizon"] = json!(4.0);
    assert!(ticks_agree_with_the_run(doc) >= 199);
}
