//! The dual embedding (`optimize::embedding`) at n = 1000 on ten seeds of
//! random geometric graphs with mean degree 10 and a unit budget: time to a
//! certified relative gap of 1e-3, per seed and the worst (issue goal: every
//! seed within 2 s).
//!
//! `cargo run --release --example embedding_seeds [n]`

use std::time::Instant;

use connctl::deadline::Deadline;
use connctl::graph::builders;
use connctl::optimize::{edge_weights, embedding};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    println!("| seed | edges | time | status | lower | upper | relative gap | descent steps |");
    println!("| --- | --- | --- | --- | --- | --- | --- | --- |");
    let mut worst: f64 = 0.0;
    for seed in 1..=10u64 {
        let (_, graph) = builders::random_geometric(n, 10.0, seed);
        let m = graph.m();
        let p = edge_weights::Problem {
            graph,
            budget: 1.0,
            costs: None,
            max_weight: None,
        };
        let t = Instant::now();
        let out = embedding::solve(&p, &Default::default(), &Deadline::never());
        let secs = t.elapsed().as_secs_f64();
        worst = worst.max(secs);
        match out {
            Ok(o) => println!(
                "| {seed} | {m} | {secs:.2} s | {} | {:.6e} | {:.6e} | {:.1e} | {} |",
                o.status.name(),
                o.lower_bound,
                o.upper_bound,
                (o.upper_bound - o.lower_bound) / o.upper_bound,
                o.iterations
            ),
            Err(e) => println!("| {seed} | {m} | {secs:.2} s | error: {e} | | | | |"),
        }
    }
    println!();
    println!("Worst seed: {worst:.2} s.");
}
