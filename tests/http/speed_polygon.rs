//! `speed_polygon` on `/v1/control/safe-velocity`: the Robotarium's octagon
//! answers its closed forms (the projection of a far nominal onto a facet
//! or a vertex), every row holds exactly, and rows that are no speed limit
//! are refused at the field.

use crate::common::{assert_valid, Server};
use serde_json::{json, Value};
use std::f64::consts::PI;

/// The Robotarium's octagon for magnitude limit m (rps barrier_certificates.py),
/// its +x facet at `first` (m in the wall-less certificate, else m cos(pi/8)).
fn octagon(m: f64, first: f64) -> Vec<[f64; 3]> {
    (0..8)
        .map(|k| {
            let t = k as f64 * PI / 4.0;
            [
                t.cos(),
                t.sin(),
                if k == 0 { first } else { m * (PI / 8.0).cos() },
            ]
        })
        .collect()
}

fn controls(r: &Value) -> Vec<[f64; 2]> {
    r["controls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| [u[0].as_f64().unwrap(), u[1].as_f64().unwrap()])
        .collect()
}

#[tokio::test]
async fn a_far_nominal_lands_on_the_facet_or_the_vertex_it_points_at() {
    let s = Server::start().await;
    let m = 0.2;
    let c8 = m * (PI / 8.0).cos();
    let cases = [
        // Straight at the +x facet: its foot, at the facet's offset.
        (octagon(m, c8), [1.0, 0.0], [c8, 0.0]),
        (octagon(m, m), [1.0, 0.0], [m, 0.0]),
        // Between the facets at 0 and pi/4: the vertex, on the circle of radius m.
        (
            octagon(m, c8),
            [(PI / 8.0).cos(), (PI / 8.0).sin()],
            [m * (PI / 8.0).cos(), m * (PI / 8.0).sin()],
        ),
        // Off-axis but still at the +x facet: the QP's projection keeps the
        // y component, which scaling the nominal into the polygon would not.
        (octagon(m, c8), [1.0, 0.05], [c8, 0.05]),
        // Inside: untouched.
        (octagon(m, c8), [0.05, -0.1], [0.05, -0.1]),
    ];
    for (rows, nominal, want) in cases {
        let r = s
            .post(
                "/v1/control/safe-velocity",
                &json!({"positions": [[0.0, 0.0]], "nominal": [nominal], "speed_polygon": rows}),
            )
            .await;
        assert_eq!(r.status, 200, "{}", r.text);
        assert_valid("SafeVelocityResponse", &r.json);
        assert_eq!(r.json["status"], "solved");
        let u = controls(&r.json)[0];
        assert!(
            (u[0] - want[0]).abs() < 1e-6 && (u[1] - want[1]).abs() < 1e-6,
            "{nominal:?}: {u:?} != {want:?}"
        );
        let bound = want != nominal;
        let speed_active = r.json["active_constraints"]
            .as_array()
            .unwrap()
            .iter()
            .any(|a| a["kind"] == "speed");
        assert_eq!(speed_active, bound, "{}", r.json["active_constraints"]);
    }
}

#[tokio::test]
async fn every_row_holds_exactly_in_a_crowd() {
    let s = Server::start().await;
    let rows = octagon(0.2, 0.2);
    let n = 30;
    let positions: Vec<[f64; 2]> = (0..n)
        .map(|i| [(i % 6) as f64 * 0.6, (i / 6) as f64 * 0.6])
        .collect();
    let nominal: Vec<[f64; 2]> = (0..n)
        .map(|i| [(i as f64).cos() * 0.5, (i as f64 * 1.7).sin() * 0.5])
        .collect();
    let r = s
        .post(
            "/v1/control/safe-velocity",
            &json!({"positions": positions, "nominal": nominal, "speed_polygon": rows}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_eq!(r.json["status"], "solved");
    let mut bound = 0;
    for u in controls(&r.json) {
        for row in &rows {
            assert!(
                row[0] * u[0] + row[1] * u[1] <= row[2],
                "{u:?} breaks {row:?}"
            );
        }
        bound += rows
            .iter()
            .any(|row| row[0] * u[0] + row[1] * u[1] > row[2] * (1.0 - 1e-6))
            as usize;
    }
    assert!(bound > n / 2, "{bound} of {n} at the limit");
}

#[tokio::test]
async fn rows_that_are_no_speed_limit_are_refused_at_the_field() {
    let s = Server::start().await;
    let one = json!({"positions": [[0.0, 0.0]], "nominal": [[0.1, 0.0]]});
    let half: Vec<[f64; 3]> = (0..4)
        .map(|k| {
            [
                (k as f64 * PI / 3.0).cos(),
                (k as f64 * PI / 3.0).sin(),
                1.0,
            ]
        })
        .collect();
    let mut bad = octagon(0.2, 0.2);
    bad[2][2] = -0.1;
    for rows in [half, bad, octagon(0.2, 0.2)[..2].to_vec()] {
        let mut body = one.clone();
        body["speed_polygon"] = json!(rows);
        let r = s.post("/v1/control/safe-velocity", &body).await;
        r.assert_problem(422);
        assert_eq!(r.pointers(), vec!["/speed_polygon"], "{}", r.text);
    }
    let mut space = json!({"positions": [[0.0, 0.0, 0.0]], "nominal": [[0.1, 0.0, 0.0]]});
    space["speed_polygon"] = json!(octagon(0.2, 0.2));
    let r = s.post("/v1/control/safe-velocity", &space).await;
    r.assert_problem(422);
    assert_eq!(r.pointers(), vec!["/speed_polygon"], "{}", r.text);
}
