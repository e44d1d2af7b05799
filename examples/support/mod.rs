//! Shared by the examples: loading shipped scenarios and writing figures.
#![allow(dead_code)]

use std::path::PathBuf;

use connctl::app::scenario_wire::{law_for, ScenarioWire};
use connctl::config::Config;
use connctl::control::laws::LawSpec;
use connctl::deadline::Deadline;
use connctl::scenario::{run, Outcome, Scenario};

pub fn load(name: &str) -> Scenario {
    let path = format!(
        "{}/examples/scenarios/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("a shipped scenario");
    let wire: ScenarioWire = serde_json::from_str(&text).expect("valid JSON");
    wire.build(&Config::default()).expect("a valid scenario")
}

/// Runs `law` (a kind name, with the scenario's law as nominal where it takes one).
pub fn go(sc: &Scenario, law: Option<&str>) -> Outcome {
    let law = law.map(|l| {
        let mut errs = Default::default();
        law_for(
            &Config::default(),
            sc,
            "/law",
            LawSpec::named(l).expect("a law"),
            &mut errs,
        )
        .expect("a known law")
    });
    run(
        sc,
        law.as_ref(),
        1,
        &Deadline::never(),
        &connctl::sim::admit_every_period,
        |_| {},
    )
    .expect("runs")
}

/// The output directory: the first argument, or target/figures.
pub fn out_dir() -> PathBuf {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/target/figures")));
    std::fs::create_dir_all(&dir).expect("an output directory");
    dir
}

pub fn save(name: &str, svg: &str) {
    let path = out_dir().join(name);
    std::fs::write(&path, svg).expect("writable");
    println!("wrote {}", path.display());
}
