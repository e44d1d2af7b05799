//! The problem set's cyclic pursuit figures (2-6) as SVGs:
//! `cargo run --release --example cyclic_pursuit [OUT_DIR]`.
//!
//! Fig. 2/4: trajectories from random starts; Fig. 3: x and y over time
//! (rendezvous at the initial average); Fig. 5: the square stays a square;
//! Fig. 6: with the added edge (1,3) the spread shrinks faster.

mod support;

use connctl::plot::{series, trajectories, Panel};

fn panel<'a>(title: &'a str, o: &'a connctl::scenario::Outcome) -> Panel<'a> {
    Panel {
        title,
        t: &o.trajectory.t,
        positions: &o.trajectory.positions,
    }
}

fn main() {
    let random = support::load("cyclic_pursuit_random");
    let square = support::load("cyclic_pursuit_square");
    let added = support::load("cyclic_pursuit_added_edge");
    let (a, s, b) = (
        support::go(&random, None),
        support::go(&square, None),
        support::go(&added, None),
    );
    support::save(
        "fig4_pursuit_random.svg",
        &trajectories(&[panel("cyclic pursuit", &a)], &[], None),
    );
    let coords: Vec<(String, Vec<(f64, f64)>)> = (0..4)
        .flat_map(|i| {
            let t = &a.trajectory;
            [0, 1].map(|k| {
                let name = format!("{} of robot {}", ["x", "y"][k], i + 1);
                (
                    name,
                    t.t.iter()
                        .zip(&t.positions)
                        .map(|(t, x)| (*t, x[i][k]))
                        .collect(),
                )
            })
        })
        .collect();
    support::save(
        "fig3_rendezvous_xy.svg",
        &series("rendezvous (x and y)", "position (m)", &coords),
    );
    support::save(
        "fig5_pursuit_square.svg",
        &trajectories(&[panel("square stays a square", &s)], &[], None),
    );
    support::save(
        "fig6_added_edge.svg",
        &trajectories(
            &[panel("cycle", &a), panel("cycle + edge (1,3)", &b)],
            &[],
            None,
        ),
    );
    let spread = |o: &connctl::scenario::Outcome| -> Vec<(f64, f64)> {
        let t = &o.trajectory;
        t.t.iter()
            .zip(&t.positions)
            .map(|(t, x)| {
                let d = x
                    .iter()
                    .flat_map(|p| x.iter().map(move |q| (p[0] - q[0]).hypot(p[1] - q[1])))
                    .fold(0.0, f64::max);
                (*t, d.max(1e-12).log10())
            })
            .collect()
    };
    support::save(
        "fig6_spread.svg",
        &series(
            "spread (log10 of the diameter)",
            "log10 diameter (m)",
            &[
                ("cycle".into(), spread(&a)),
                ("cycle + (1,3)".into(), spread(&b)),
            ],
        ),
    );
}
