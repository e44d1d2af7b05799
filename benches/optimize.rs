//! Convex-program benchmarks (issue targets, 2-core machine): the safe-velocity
//! QP with 5 obstacles at n = 10..1000 agents (targets: n = 100 in <= 2 ms,
//! n = 1000 in <= 50 ms), against the unpruned all-pairs QP (the
//! Robotarium's formulation) solved by the same clarabel in the same run;
//! the edge-weight SDP at n = 20, 60, 100 (targets: 60 in <= 0.3 s, 100 in
//! <= 1 s); the dual embedding at n = 100, 300, 1000 (target: 1000 within
//! 1e-3 relative, certified, in <= 2 s), with the interior point at n = 100
//! as the in-run baseline.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

use connctl::deadline::Deadline;
use connctl::graph::builders;
use connctl::optimize::safe_velocity::{solve, solve_all_pairs};
use connctl::optimize::{edge_weights, Settings};
use connctl::workloads::qp_instance;

fn safe_velocity(c: &mut Criterion) {
    let mut group = c.benchmark_group("safe_velocity_qp");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    let settings = Settings::default();
    for n in [10, 50, 100, 200, 1000] {
        let p = qp_instance(n, n as u64);
        group.bench_with_input(BenchmarkId::new("pruned", n), &p, |b, p| {
            b.iter(|| solve(black_box(p), &settings, &Deadline::never()))
        });
        if n <= 200 {
            group.bench_with_input(BenchmarkId::new("all_pairs_baseline", n), &p, |b, p| {
                b.iter(|| solve_all_pairs(black_box(p), &settings))
            });
        }
    }
    group.finish();
}

/// The seeded random geometric graph (mean degree 10) with unit budget.
fn unit_budget_rgg(n: usize) -> edge_weights::Problem {
    let (_, graph) = builders::random_geometric(n, 10.0, 5);
    edge_weights::Problem {
        graph,
        budget: 1.0,
        costs: None,
        max_weight: None,
    }
}

fn edge_weight_sdp(c: &mut Criterion) {
    let mut group = c.benchmark_group("edge_weight_sdp");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for n in [20, 60, 100] {
        let p = unit_budget_rgg(n);
        group.bench_with_input(BenchmarkId::new("interior_point", n), &p, |b, p| {
            b.iter(|| edge_weights::solve(black_box(p), &Settings::default(), &Deadline::never()))
        });
    }
    group.finish();
}

fn edge_weight_large(c: &mut Criterion) {
    use connctl::optimize::embedding;
    let mut group = c.benchmark_group("edge_weight_large");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(10));
    for n in [100, 300, 1000] {
        let p = unit_budget_rgg(n);
        group.bench_with_input(BenchmarkId::new("dual_embedding", n), &p, |b, p| {
            b.iter(|| embedding::solve(black_box(p), &Default::default(), &Deadline::never()))
        });
        if n == 100 {
            group.bench_with_input(
                BenchmarkId::new("interior_point_baseline", n),
                &p,
                |b, p| {
                    b.iter(|| {
                        edge_weights::solve(black_box(p), &Settings::default(), &Deadline::never())
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, safe_velocity, edge_weight_sdp, edge_weight_large);
criterion_main!(benches);
