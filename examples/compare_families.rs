//! The three connectivity-control families of the Zavlanos-Egerstedt-Pappas
//! survey on the split stress scenario, against the naive task law:
//! `cargo run --release --example compare_families [OUT_DIR]`.

mod support;

use connctl::config::Config;
use connctl::deadline::Deadline;

fn main() {
    let scenario: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/examples/scenarios/stress_split.json"
        ))
        .unwrap(),
    )
    .unwrap();
    let laws = [
        "formation_displacement", // naive
        "lambda2_barrier",        // optimization-based, centralized
        "lambda2_ascent",         // optimization-based, distributed
        "connectivity_potential", // continuous feedback
        "edge_tension",           // continuous feedback (rendezvous)
        "hybrid_links",           // hybrid
    ];
    let req: connctl::app::simulate::CompareRequest = serde_json::from_value(
        serde_json::json!({"scenario": scenario, "laws": laws, "plot": true}),
    )
    .unwrap();
    let (sc, names, outs, _) = connctl::app::simulate::compare_runs(
        &Config::default(),
        req,
        &Deadline::never(),
        |_, _, _| {},
    )
    .expect("a valid comparison");
    println!(
        "{:<24} {:>10} {:>8} {:>12} {:>12} {:>12}",
        "law", "lambda2min", "breaks", "t_disc (s)", "invasive", "effort"
    );
    for (n, o) in names.iter().zip(&outs) {
        let m = &o.metrics;
        println!(
            "{n:<24} {:>10.4} {:>8} {:>12.2} {:>12} {:>12.3}",
            m.lambda2_min,
            m.link_breaks,
            m.time_disconnected,
            m.invasiveness.map_or("-".into(), |v| format!("{v:.3}")),
            m.control_effort
        );
    }
    let plots = connctl::app::simulate::compare_plots(&sc, &names, &outs);
    support::save("families_trajectories.svg", &plots.trajectories);
    support::save("families_lambda2.svg", &plots.lambda2);
    support::save("families_min_distance.svg", &plots.min_distance);
}
